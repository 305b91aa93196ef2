// Box-triangle distance: when no separating axis exists among the 13 of the box-triangle test
// (Akenine-Moller) they overlap; otherwise the nearest pair of two disjoint convex polytopes is
// a vertex-face or an edge-edge pair, so the least over triangle corners vs the box, box corners
// vs the triangle and box edges vs triangle edges is exact. The grid search measures faces in
// order of a lower bound (centroid to box minus the face's reach) and grows its reach until every
// face that could be nearer than the best found lies inside it.
#include "gripper/box_distance.hpp"

#include <algorithm>
#include <utility>

#include "gripper/distance_field.hpp"

namespace tw::gripper {
namespace {

// False when one of the 13 axes (box faces, triangle normal, box edges x triangle edges) separates.
bool overlaps(const Eigen::Vector3d& half, const Eigen::Vector3d v[3]) {
  for (int i = 0; i < 3; ++i)
    if (std::min({v[0][i], v[1][i], v[2][i]}) > half[i] || std::max({v[0][i], v[1][i], v[2][i]}) < -half[i]) return false;
  auto separates = [&](const Eigen::Vector3d& axis) {
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double radius = half.dot(axis.cwiseAbs());
    return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
  };
  if (separates((v[1] - v[0]).cross(v[2] - v[0]))) return false;
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d edge = v[(e + 1) % 3] - v[e];
    for (int i = 0; i < 3; ++i)
      if (separates(Eigen::Vector3d::Unit(i).cross(edge))) return false;
  }
  return true;
}

// Nearest points of the segments p1 q1 and p2 q2 (Ericson 5.1.9).
std::pair<Eigen::Vector3d, Eigen::Vector3d> nearest_on_segments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                                                const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  constexpr double tiny = 1e-300;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= tiny && e <= tiny) {
  } else if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denominator = a * e - b * b;
      s = denominator > 0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {p1 + s * d1, p2 + t * d2};
}

// Distance from the point p (box frame) to the box.
double point_box_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& p) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

}  // namespace

BoxNearest box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c, double beyond) {
  const Eigen::Vector3d v[3] = {a, b, c};
  BoxNearest out;
  // Lower bounds: the triangle's own box against the box, and its plane against the box.
  const Eigen::Vector3d gap = (a.cwiseMin(b).cwiseMin(c) - half).cwiseMax(-half - a.cwiseMax(b).cwiseMax(c)).cwiseMax(0.0);
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  const double length = normal.norm();
  const double plane = length > 0 ? (std::fabs(normal.dot(a)) - half.dot(normal.cwiseAbs())) / length : 0.0;
  out.distance = std::max(gap.norm(), plane);
  if (out.distance >= beyond) return out;
  if (overlaps(half, v)) {
    out.distance = 0;
    out.on_object = closest_point_on_triangle(Eigen::Vector3d::Zero(), a, b, c);
    out.on_box = out.on_object.cwiseMax(-half).cwiseMin(half);
    return out;
  }
  double best = INFINITY;  // squared
  auto consider = [&](const Eigen::Vector3d& on_box, const Eigen::Vector3d& on_object) {
    const double d = (on_box - on_object).squaredNorm();
    if (d < best) best = d, out.on_box = on_box, out.on_object = on_object;
  };
  for (const auto& p : v) consider(p.cwiseMax(-half).cwiseMin(half), p);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
    consider(corner, closest_point_on_triangle(corner, a, b, c));
  }
  for (int i = 0; i < 3; ++i) {  // the 4 box edges along axis i
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (int s = 0; s < 4; ++s) {
      Eigen::Vector3d from;
      from[i] = -half[i];
      from[j] = s & 1 ? half[j] : -half[j];
      from[k] = s & 2 ? half[k] : -half[k];
      Eigen::Vector3d to = from;
      to[i] = half[i];
      for (int e = 0; e < 3; ++e) {
        const auto nearest = nearest_on_segments(from, to, v[e], v[(e + 1) % 3]);
        consider(nearest.first, nearest.second);
      }
    }
  }
  out.distance = std::sqrt(best);
  return out;
}

FaceGrid::FaceGrid(const Mesh& mesh) {
  const auto& vertices = mesh.vertices;
  const auto& faces = mesh.faces;
  const Eigen::Index count = faces.rows();
  const Eigen::Vector3d lo = vertices.colwise().minCoeff().transpose(), hi = vertices.colwise().maxCoeff().transpose();
  // Cells about twice the mean face reach, at most about 2 million of them.
  std::vector<Eigen::Vector3d> centroids(static_cast<size_t>(count));
  std::vector<double> reaches(static_cast<size_t>(count));
  double mean_reach = 0;
  for (Eigen::Index t = 0; t < count; ++t) {
    Eigen::Vector3d corner[3];
    for (int k = 0; k < 3; ++k) corner[k] = vertices.row(faces(t, k)).transpose();
    centroids[t] = (corner[0] + corner[1] + corner[2]) / 3;
    reaches[t] = std::max({(corner[0] - centroids[t]).norm(), (corner[1] - centroids[t]).norm(), (corner[2] - centroids[t]).norm()});
    mean_reach += reaches[t] / std::max<Eigen::Index>(count, 1);
    max_reach_ = std::max(max_reach_, reaches[t]);
  }
  const Eigen::Array3d sizes = (hi - lo).array().max(1e-9);
  h_ = std::max({2 * mean_reach, std::cbrt(sizes.prod() / 2e6), 1e-6});
  // A flat object of small faces would still ask for too many cells: widen them until it does not.
  while (((sizes / h_).floor() + 1).prod() > 4e6) h_ *= 1.26;
  origin_ = lo;
  n_ = (sizes / h_).floor().cast<int>() + 1;
  auto cell_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Array3i c = ((p - origin_).array() / h_).floor().cast<int>().max(0).min(n_ - 1);
    return (size_t(c.z()) * n_.y() + c.y()) * n_.x() + c.x();
  };
  cell_start_.assign(size_t(n_.prod()) + 1, 0);
  for (Eigen::Index t = 0; t < count; ++t) ++cell_start_[cell_of(centroids[t]) + 1];
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  std::vector<int32_t> next(cell_start_.begin(), cell_start_.end() - 1);
  face_.resize(size_t(count));
  corner_.resize(3 * size_t(count));
  centroid_.resize(size_t(count));
  reach_.resize(size_t(count));
  for (Eigen::Index t = 0; t < count; ++t) {
    const int32_t slot = next[cell_of(centroids[t])]++;
    face_[slot] = static_cast<int32_t>(t);
    for (int k = 0; k < 3; ++k) corner_[3 * size_t(slot) + k] = vertices.row(faces(t, k)).transpose();
    centroid_[slot] = centroids[t];
    reach_[slot] = reaches[t];
  }
}

BoxNearest FaceGrid::box_distance(const Eigen::Vector3d& half, const Eigen::Isometry3d& placed) const {
  const Eigen::Matrix3d to_box = placed.linear().transpose();
  const Eigen::Vector3d centre = placed.translation();
  const double radius = half.norm();
  BoxNearest best;
  std::vector<std::pair<double, int32_t>> candidates;  // (lower bound, slot)
  for (double covered = h_;;) {  // every face nearer than `covered` to the box is in the range
    const double reach = (radius + max_reach_ + covered) * (1 + 1e-12);
    const Eigen::Array3d lo = (centre.array() - reach - origin_.array()) / h_, hi = (centre.array() + reach - origin_.array()) / h_;
    const Eigen::Array3i from = lo.floor().cast<int>().max(0), to = hi.floor().cast<int>().min(n_ - 1);
    const bool everything = (lo < 0).all() && (hi >= n_.cast<double>()).all();
    candidates.clear();
    for (int k = from.z(); k <= to.z(); ++k)
      for (int j = from.y(); j <= to.y(); ++j) {
        const size_t row = (size_t(k) * n_.y() + j) * n_.x();
        for (int32_t slot = cell_start_[row + from.x()]; from.x() <= to.x() && slot < cell_start_[row + to.x() + 1]; ++slot)
          candidates.push_back({point_box_distance(half, to_box * (centroid_[slot] - centre)) - reach_[slot], slot});
      }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [bound, slot] : candidates) {
      if (bound >= best.distance) break;
      const Eigen::Vector3d* corner = &corner_[3 * size_t(slot)];
      BoxNearest here = box_triangle_distance(half, to_box * (corner[0] - centre), to_box * (corner[1] - centre),
                                              to_box * (corner[2] - centre), best.distance);
      if (here.distance < best.distance) best = here, best.face = face_[slot];
      if (best.distance == 0) break;
    }
    // A face nearer than `covered` has its centroid within radius + covered + its reach.
    if (best.distance <= covered || everything) break;
    covered = std::isfinite(best.distance) ? best.distance : 2 * covered;
  }
  best.on_box = placed * best.on_box;
  best.on_object = placed * best.on_object;
  return best;
}

}  // namespace tw::gripper
