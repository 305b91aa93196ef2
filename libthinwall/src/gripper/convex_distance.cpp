// GJK on the Minkowski difference hull - triangle (Gilbert, Johnson, Keerthi 1988; van den Bergen's
// termination by the duality gap |v|^2 - v.w, which bounds the error). The simplex's nearest point
// to the origin by trying each of its at most 15 faces' affine minimizers and keeping the nearest
// whose barycentric weights are all non-negative (Johnson's subalgorithm, brute force). The
// triangle's plane is tried first as a separating plane.
#include "gripper/convex_distance.hpp"

#include <Eigen/Dense>

namespace tw::gripper {
namespace {

struct Vertex {
  Eigen::Vector3d on_hull = Eigen::Vector3d::Zero(), on_triangle = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();  // on_hull - on_triangle
};

// At most four vertices, on the stack (no allocation per face).
struct Simplex {
  Vertex vertex[4];
  int size = 0;
};

// The weights of the point of the affine hull of the simplex's vertices index[0..N] nearest the
// origin: minimize |w0 + E mu| over mu, (E^T E) mu = -E^T w0. False for a degenerate face.
template <int N>
bool affine_minimizer(const Simplex& simplex, const int index[4], double weights[4]) {
  Eigen::Matrix<double, 3, N> e;
  for (int i = 1; i <= N; ++i) e.col(i - 1) = simplex.vertex[index[i]].w - simplex.vertex[index[0]].w;
  const Eigen::Matrix<double, N, N> gram = e.transpose() * e;
  Eigen::FullPivLU<Eigen::Matrix<double, N, N>> lu(gram);
  lu.setThreshold(1e-12);
  if (lu.rank() < N) return false;
  const Eigen::Matrix<double, N, 1> mu = lu.solve(-e.transpose() * simplex.vertex[index[0]].w);
  weights[0] = 1 - mu.sum();
  for (int i = 1; i <= N; ++i) weights[i] = mu[i - 1];
  return true;
}

// Nearest point of the simplex's hull to the origin; the simplex keeps only its support vertices.
// False when the origin lies inside a full tetrahedron (overlap).
bool reduce(Simplex& simplex, Eigen::Vector3d& v, Eigen::Vector3d& on_hull, Eigen::Vector3d& on_triangle) {
  const int m = simplex.size;
  double best = INFINITY;
  int best_set = 0;
  double best_weights[4] = {0, 0, 0, 0};
  for (int set = 1; set < (1 << m); ++set) {
    int index[4], count = 0;
    for (int i = 0; i < m; ++i)
      if (set & (1 << i)) index[count++] = i;
    double weights[4] = {1, 0, 0, 0};
    const bool solved = count == 1 || (count == 2 ? affine_minimizer<1>(simplex, index, weights)
                                       : count == 3 ? affine_minimizer<2>(simplex, index, weights)
                                                    : affine_minimizer<3>(simplex, index, weights));
    if (!solved) continue;  // degenerate face
    bool inside = true;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < count; ++i) {
      inside = inside && weights[i] >= 0;
      p += weights[i] * simplex.vertex[index[i]].w;
    }
    if (!inside) continue;
    if (count == 4) return false;  // the origin inside the tetrahedron
    if (p.squaredNorm() < best) {
      best = p.squaredNorm(), best_set = set;
      for (int i = 0; i < 4; ++i) best_weights[i] = weights[i];
    }
  }
  Simplex kept;
  v.setZero(), on_hull.setZero(), on_triangle.setZero();
  for (int i = 0, k = 0; i < m; ++i)
    if (best_set & (1 << i)) {
      const double weight = best_weights[k++];
      const Vertex& x = simplex.vertex[i];
      v += weight * x.w, on_hull += weight * x.on_hull, on_triangle += weight * x.on_triangle;
      kept.vertex[kept.size++] = x;
    }
  simplex = kept;
  return true;
}

}  // namespace

bool is_convex(const Vertices& v, const Faces& f) {
  if (v.rows() < 4 || f.rows() < 4) return false;
  const double size = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
  const Eigen::RowVector3d centre = v.colwise().mean();
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::RowVector3d a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    const Eigen::RowVector3d cross = (b - a).cross(c - a);
    if (!(cross.norm() > 0)) continue;
    Eigen::RowVector3d normal = cross.normalized();
    if (normal.dot(centre - a) > 0) normal = -normal;  // outward, whatever the winding
    if (((v.rowwise() - a) * normal.transpose()).maxCoeff() > 1e-9 * size) return false;
  }
  return true;
}

BoxNearest hull_triangle_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c, double beyond) {
  const Eigen::Vector3d corner[3] = {a, b, c};
  BoxNearest out;
  // The triangle's plane first (one pass over the points): a gap beyond `beyond` between it and
  // the hull bounds the distance (with a margin: faces tied at the nearest point are measured).
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  if (std::isfinite(beyond) && normal.squaredNorm() > 0) {
    double low = INFINITY, high = -INFINITY;
    for (const auto& p : points) {
      const double height = normal.dot(p);
      low = std::min(low, height), high = std::max(high, height);
    }
    const double at = normal.dot(a);
    if (std::max(low - at, at - high) > beyond * (1 + 1e-9) * normal.norm()) {
      out.distance = beyond;
      return out;
    }
  }
  auto support = [&](const Eigen::Vector3d& d) {  // the vertex of hull - triangle farthest along d
    Vertex s;
    double far = -INFINITY;
    for (const auto& p : points)
      if (p.dot(d) > far) far = p.dot(d), s.on_hull = p;
    far = INFINITY;
    for (const auto& p : corner)
      if (p.dot(d) < far) far = p.dot(d), s.on_triangle = p;
    s.w = s.on_hull - s.on_triangle;
    return s;
  };
  Simplex simplex;
  simplex.vertex[simplex.size++] = support(a - points.front());
  Eigen::Vector3d v = simplex.vertex[0].w;
  out.on_box = simplex.vertex[0].on_hull, out.on_object = simplex.vertex[0].on_triangle;
  for (int iteration = 0; iteration < 64; ++iteration) {
    const double vv = v.squaredNorm();
    if (vv == 0) break;
    const Vertex s = support(-v);
    const double vw = v.dot(s.w);
    if (vw > 0 && vw * vw >= beyond * beyond * vv) {  // a separating plane at least beyond away
      out.distance = vw / std::sqrt(vv);
      return out;
    }
    bool known = false;
    for (int i = 0; i < simplex.size; ++i) known = known || simplex.vertex[i].w == s.w;
    if (known || vv - vw <= 1e-13 * vv) break;  // converged: the gap bounds the error
    simplex.vertex[simplex.size++] = s;
    if (!reduce(simplex, v, out.on_box, out.on_object)) {
      v.setZero();
      break;
    }
  }
  out.distance = v.norm();
  return out;
}

}  // namespace tw::gripper
