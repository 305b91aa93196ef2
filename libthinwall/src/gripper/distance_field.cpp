// The field: nodes within kBand spacings of a triangle's box get exact distances (capped at that
// band: triangles whose grown box misses a node are farther). Any surface point's nearest node (at
// most h sqrt(3)/2 away) is a surface node, one of exact distance <= h sqrt(3)/2, so a node at
// Euclidean distance e from every surface node is at least e - h sqrt(3)/2 from the surface; e
// comes from an exact distance transform (Felzenszwalb and Huttenlocher's lower envelope of
// parabolas, one axis at a time). A query at p subtracts |p - node|.
#include "gripper/distance_field.hpp"

#include <algorithm>
#include <cmath>

namespace tw::gripper {
namespace {
constexpr int kBand = 3;  // nodes

// In place along n values `stride` apart: f_q becomes min_p (q - p)^2 + f_p (infinite: no source).
void squared_distance_transform(double* f, size_t stride, int n) {
  thread_local std::vector<double> in, boundary;
  thread_local std::vector<int> apex;  // the parabolas of the lower envelope, left to right
  in.resize(size_t(n));
  apex.clear();
  boundary.clear();
  for (int q = 0; q < n; ++q) {
    in[q] = f[size_t(q) * stride];
    if (!std::isfinite(in[q])) continue;
    double s = -INFINITY;  // where parabola q starts to lie below the envelope's last
    while (!apex.empty()) {
      const int p = apex.back();
      s = ((in[q] + double(q) * q) - (in[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > boundary.back()) break;
      apex.pop_back();
      boundary.pop_back();
      s = -INFINITY;
    }
    apex.push_back(q);
    boundary.push_back(s);
  }
  for (int q = 0, k = 0; q < n && !apex.empty(); ++q) {
    while (k + 1 < int(apex.size()) && boundary[k + 1] < q) ++k;
    f[size_t(q) * stride] = double(q - apex[k]) * (q - apex[k]) + in[apex[k]];
  }
}
}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = 1 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).norm();
}

DistanceField::DistanceField(const Mesh& mesh, double spacing, double padding) : h_(spacing) {
  box_ = Eigen::AlignedBox3d(mesh.vertices.colwise().minCoeff().transpose(), mesh.vertices.colwise().maxCoeff().transpose());
  origin_ = box_.min() - Eigen::Vector3d::Constant(padding);
  n_ = ((box_.sizes().array() + 2 * padding) / h_).ceil().cast<int>() + 1;
  const size_t nodes = size_t(n_.x()) * n_.y() * n_.z();
  auto index = [&](int i, int j, int k) { return (size_t(k) * n_.y() + j) * n_.x() + i; };
  // Exact distances next to the surface.
  std::vector<double> exact(nodes, INFINITY);
  for (Eigen::Index t = 0; t < mesh.faces.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(t, 0)), b = mesh.vertices.row(mesh.faces(t, 1)),
                          c = mesh.vertices.row(mesh.faces(t, 2));
    const Eigen::Array3d lo = (a.cwiseMin(b).cwiseMin(c) - origin_).array() / h_ - kBand,
                         hi = (a.cwiseMax(b).cwiseMax(c) - origin_).array() / h_ + kBand;
    const Eigen::Array3i from = lo.ceil().cast<int>().max(0), to = hi.floor().cast<int>().min(n_ - 1);
    for (int k = from.z(); k <= to.z(); ++k)
      for (int j = from.y(); j <= to.y(); ++j)
        for (int i = from.x(); i <= to.x(); ++i) {
          double& d = exact[index(i, j, k)];
          d = std::min(d, point_triangle_distance(origin_ + h_ * Eigen::Vector3d(i, j, k), a, b, c));
        }
  }
  // Squared distances (in node spacings) to the nearest surface node, one axis at a time.
  const double half_diagonal = 0.5 * std::sqrt(3.0) * h_;
  std::vector<double> squared(nodes);
  for (size_t v = 0; v < nodes; ++v) squared[v] = exact[v] <= half_diagonal ? 0.0 : INFINITY;
  const size_t stride[3] = {1, size_t(n_.x()), size_t(n_.x()) * n_.y()};
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int j = 0; j < n_[b]; ++j)
      for (int i = 0; i < n_[a]; ++i)
        squared_distance_transform(&squared[size_t(i) * stride[a] + size_t(j) * stride[b]], stride[axis], n_[axis]);
  }
  bound_.resize(nodes);
  const double band = kBand * h_;
  for (size_t v = 0; v < nodes; ++v) {
    const double bound = std::max(std::min(exact[v], band), h_ * std::sqrt(squared[v]) - half_diagonal);
    float rounded = static_cast<float>(bound);  // floats halve the field (cache); rounded down, still a bound
    if (rounded > bound) rounded = std::nextafter(rounded, -INFINITY);
    bound_[v] = rounded;
  }
}

double DistanceField::lower_bound(const Eigen::Vector3d& p) const {
  const double outside = box_.exteriorDistance(p);
  const Eigen::Array3d q = (p - origin_).array() / h_;
  const Eigen::Array3i node = (q + 0.5).floor().cast<int>();  // the nearest node (any node gives a bound)
  if ((node < 0).any() || (node >= n_).any()) return outside;
  const Eigen::Vector3d at = origin_ + h_ * node.cast<double>().matrix();
  const double here = bound_[(size_t(node.z()) * n_.y() + node.y()) * n_.x() + node.x()] - (p - at).norm();
  return std::max({here, outside, 0.0});
}

}  // namespace tw::gripper
