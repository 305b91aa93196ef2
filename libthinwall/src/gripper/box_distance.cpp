// Box-triangle distance: when no separating axis exists among the 13 of the box-triangle test
// (Akenine-Moller) they overlap; otherwise the nearest pair of two disjoint convex polytopes is
// a vertex-face or an edge-edge pair, so the least over triangle corners vs the box, box corners
// vs the triangle and box edges vs triangle edges is exact; a pair whose boxes lie farther apart
// than the best so far, or whose box corner or edge lies farther from the triangle's plane, cannot
// be nearer and is skipped, and a triangle that an edge axis separates from the box by more than
// the best so far is skipped before its pairs. The grid search measures a seed face first
// (the caller's hint, else the face of the least lower bound: centroid to box minus the face's
// reach), then the faces whose lower bound beats the best in order of it, and grows its reach
// until every face that could be nearer than the best found lies inside it. A convex element is
// searched the same way through its bounding box, each face then measured by GJK.
#include "gripper/box_distance.hpp"

#include <algorithm>
#include <utility>

#include "gripper/convex_distance.hpp"
#include "gripper/distance_field.hpp"

namespace tw::gripper {
namespace {

// True when one of the 9 edge axes (box edges x triangle edges) of the separating-axis test
// shows a gap wider than `by` (>= 0) between the box and the triangle. Along u_i x e, the
// triangle's corners project to (e x v)_i: the two ends of e alike, the third corner apart.
bool separated_by_edge_axes(const Eigen::Vector3d& half, const Eigen::Vector3d v[3], double by) {
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d edge = v[(e + 1) % 3] - v[e];
    const Eigen::Array3d ends = edge.cross(v[e]).array(), third = edge.cross(v[(e + 2) % 3]).array();
    const Eigen::Array3d magnitude = edge.cwiseAbs().array();
    const Eigen::Array3d radius(half.y() * magnitude.z() + half.z() * magnitude.y(),
                                half.z() * magnitude.x() + half.x() * magnitude.z(),
                                half.x() * magnitude.y() + half.y() * magnitude.x());
    const Eigen::Array3d squared_axis(edge.y() * edge.y() + edge.z() * edge.z(), edge.z() * edge.z() + edge.x() * edge.x(),
                                      edge.x() * edge.x() + edge.y() * edge.y());
    const Eigen::Array3d apart = (ends.min(third) - radius).max(-radius - ends.max(third));
    if ((apart > 0 && apart * apart > by * by * squared_axis).any()) return true;
  }
  return false;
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

// Squared distance from the point p (box frame) to the box.
double point_box_squared_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& p) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).squaredNorm();
}

}  // namespace

BoxNearest box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c, double beyond) {
  const Eigen::Vector3d v[3] = {a, b, c};
  BoxNearest out;
  // Lower bounds: the triangle's own box against the box, and its plane against the box; either
  // positive separates them (the 4 face axes of the separating-axis test).
  const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const Eigen::Vector3d gap = (lo - half).cwiseMax(-half - hi).cwiseMax(0.0);
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  const double length = normal.norm();
  const double plane = length > 0 ? (std::fabs(normal.dot(a)) - half.dot(normal.cwiseAbs())) / length : 0.0;
  out.distance = std::max(gap.norm(), plane);
  if (out.distance >= beyond) return out;
  if (out.distance <= 0 && !separated_by_edge_axes(half, v, 0)) {
    out.distance = 0;
    out.on_object = closest_point_on_triangle(Eigen::Vector3d::Zero(), a, b, c);
    out.on_box = out.on_object.cwiseMax(-half).cwiseMin(half);
    return out;
  }
  // An edge axis's gap beyond `beyond` bounds the distance too (with a margin: faces tied at the
  // nearest edge are measured).
  if (std::isfinite(beyond) && separated_by_edge_axes(half, v, beyond * (1 + 1e-9))) {
    out.distance = beyond;
    return out;
  }
  // Disjoint: the least over the feature pairs, each skipped when a lower bound of its distance
  // cannot beat the best so far (or reach below `beyond`): the gap between the pair's boxes, and
  // for a box corner or edge its distance to the triangle's plane (the triangle's edges lie in it).
  double best = INFINITY;  // squared
  const double limit = beyond * beyond;
  auto consider = [&](const Eigen::Vector3d& on_box, const Eigen::Vector3d& on_object) {
    const double d = (on_box - on_object).squaredNorm();
    if (d < best) best = d, out.on_box = on_box, out.on_object = on_object;
  };
  auto hopeless = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& low,
                      const Eigen::Vector3d& high, double off_plane) {
    // The plane's bound with a margin against the best so far: pairs tied with it (a box face
    // parallel to the triangle) are measured, as by the boxes' gap alone.
    const double enough = std::min(best, limit);
    return off_plane * off_plane >= std::min(best * (1 + 1e-9), limit) ||
           (low - to).cwiseMax(from - high).cwiseMax(0.0).squaredNorm() >= enough;
  };
  // Signed distances of the box corners to the triangle's plane (0 for a degenerate triangle).
  const Eigen::Vector3d unit_normal = length > 0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::Zero();
  const double offset = unit_normal.dot(a);
  double above[8];
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k) {
    corner[k] = Eigen::Vector3d(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
    above[k] = unit_normal.dot(corner[k]) - offset;
  }
  for (const auto& p : v) consider(p.cwiseMax(-half).cwiseMin(half), p);
  for (int k = 0; k < 8; ++k)
    if (!hopeless(corner[k], corner[k], lo, hi, above[k])) consider(corner[k], closest_point_on_triangle(corner[k], a, b, c));
  for (int i = 0; i < 3; ++i) {  // the 4 box edges along axis i, from corner k to corner k + (1 << i)
    for (int k = 0; k < 8; ++k) {
      if (k & (1 << i)) continue;
      const int l = k | (1 << i);
      const Eigen::Vector3d& from = corner[k];
      const Eigen::Vector3d& to = corner[l];
      const double off_plane = above[k] * above[l] > 0 ? std::min(std::fabs(above[k]), std::fabs(above[l])) : 0.0;
      if (hopeless(from, to, lo, hi, off_plane)) continue;
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d& p = v[e];
        const Eigen::Vector3d& q = v[(e + 1) % 3];
        if (hopeless(from, to, p.cwiseMin(q), p.cwiseMax(q), off_plane)) continue;
        const auto nearest = nearest_on_segments(from, to, p, q);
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
  slot_of_face_.resize(size_t(count));
  for (Eigen::Index t = 0; t < count; ++t) {
    const int32_t slot = next[cell_of(centroids[t])]++;
    face_[slot] = static_cast<int32_t>(t);
    for (int k = 0; k < 3; ++k) corner_[3 * size_t(slot) + k] = vertices.row(faces(t, k)).transpose();
    centroid_[slot] = centroids[t];
    reach_[slot] = reaches[t];
    slot_of_face_[size_t(t)] = slot;
  }
}

template <class MeasureTriangle>
BoxNearest FaceGrid::search(const Eigen::Vector3d& half, const Eigen::Isometry3d& placed, int hint,
                            const MeasureTriangle& measure_triangle) const {
  const Eigen::Matrix3d to_box = placed.linear().transpose();
  const Eigen::Vector3d centre = placed.translation();
  const Eigen::Array3d extent = (placed.linear().cwiseAbs() * half).array();  // the box's own box, mesh frame
  BoxNearest best;
  auto measure = [&](int32_t slot) {
    const Eigen::Vector3d* corner = &corner_[3 * size_t(slot)];
    const BoxNearest here = measure_triangle(to_box * (corner[0] - centre), to_box * (corner[1] - centre),
                                             to_box * (corner[2] - centre), best.distance);
    if (here.distance < best.distance) best = here, best.face = face_[slot];
  };
  const int32_t seed = hint >= 0 && size_t(hint) < slot_of_face_.size() ? slot_of_face_[size_t(hint)] : -1;
  if (seed >= 0) measure(seed);
  thread_local std::vector<std::pair<double, int32_t>> candidates;  // (lower bound, slot)
  // Every face nearer than `covered` to the box is in the range: its centroid lies within
  // covered + its reach of the box's own box.
  for (double covered = std::isfinite(best.distance) ? best.distance : h_; best.distance > 0;) {
    const Eigen::Array3d reach = extent + (max_reach_ + covered) * (1 + 1e-12);
    const Eigen::Array3d lo = (centre.array() - reach - origin_.array()) / h_, hi = (centre.array() + reach - origin_.array()) / h_;
    const Eigen::Array3i from = lo.floor().cast<int>().max(0), to = hi.floor().cast<int>().min(n_ - 1);
    const bool everything = (lo < 0).all() && (hi >= n_.cast<double>()).all();
    candidates.clear();
    for (int k = from.z(); k <= to.z(); ++k)
      for (int j = from.y(); j <= to.y(); ++j) {
        const size_t row = (size_t(k) * n_.y() + j) * n_.x();
        for (int32_t slot = cell_start_[row + from.x()]; from.x() <= to.x() && slot < cell_start_[row + to.x() + 1]; ++slot) {
          // The square root only for the faces that pass the squared test (a hair looser: the
          // test of the bound itself decides).
          const double squared = point_box_squared_distance(half, to_box * (centroid_[slot] - centre));
          const double within = best.distance + reach_[slot];
          if (!(squared < within * within * (1 + 1e-12)) || slot == seed) continue;
          const double bound = std::sqrt(squared) - reach_[slot];
          if (bound < best.distance) candidates.push_back({bound, slot});
        }
      }
    // Without a seed, the face of the least bound first: its distance prunes the rest before sorting.
    if (!std::isfinite(best.distance) && !candidates.empty()) {
      auto first = std::min_element(candidates.begin(), candidates.end());
      measure(first->second);
      *first = candidates.back();
      candidates.pop_back();
      candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                      [&](const std::pair<double, int32_t>& c) { return c.first >= best.distance; }),
                       candidates.end());
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [bound, slot] : candidates) {
      if (bound >= best.distance || best.distance == 0) break;
      measure(slot);
    }
    if (best.distance <= covered || everything) break;
    covered = std::isfinite(best.distance) ? best.distance : 2 * covered;
  }
  best.on_box = placed * best.on_box;
  best.on_object = placed * best.on_object;
  return best;
}

BoxNearest FaceGrid::box_distance(const Eigen::Vector3d& half, const Eigen::Isometry3d& placed, int hint) const {
  return search(half, placed, hint, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double beyond) {
    return box_triangle_distance(half, a, b, c, beyond);
  });
}

BoxNearest FaceGrid::convex_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& half,
                                     const Eigen::Isometry3d& placed, int hint) const {
  return search(half, placed, hint, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double beyond) {
    // The triangle's box against the hull's box bounds the distance before GJK.
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    BoxNearest out;
    out.distance = (lo - half).cwiseMax(-half - hi).cwiseMax(0.0).norm();
    return out.distance >= beyond ? out : hull_triangle_distance(points, a, b, c, beyond);
  });
}

}  // namespace tw::gripper
