// The paper's grasp score components and their product (DESIGN.md §6, docs/scores.md).
#include "score/scores.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "base/per_thread.hpp"
#include "mesh/neighbours.hpp"

namespace tw::score {
namespace {

double clip01(double value) { return std::isnan(value) ? 0.0 : std::clamp(value, 0.0, 1.0); }

// Undirected edge adjacency of the mesh as CSR (each neighbour listed once).
void vertex_adjacency(const Mesh& mesh, std::vector<int64_t>& offsets, std::vector<int32_t>& ids) {
  const int32_t nv = mesh.vertex_count();
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(static_cast<size_t>(mesh.face_count()) * 6);
  for (int32_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  offsets.assign(static_cast<size_t>(nv) + 1, 0);
  for (const auto& e : edges) ++offsets[static_cast<size_t>(e.first) + 1];
  for (int32_t v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  ids.resize(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) ids[i] = edges[i].second;
}

// Weighted least-squares normal equations of the quadric of Quadric in the tangent frame of x,
// accumulated as the 15 moments of (u, v) up to degree 4 and the 6 moments of z.
class QuadricFit {
 public:
  // scale: a length of the patch's size; coordinates are divided by it to keep the system well scaled.
  QuadricFit(const Eigen::Vector3d& x, const Eigen::Vector3d& n, double scale)
      : x_(x), n_(n), scale_(scale), inverse_scale_(1.0 / scale) {
    // Tangent basis (t1, t2, n); the principal values do not depend on its rotation about n.
    const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    t1_ = n.cross(helper).normalized();
    t2_ = n.cross(t1_);
  }

  // Adds point p with weight w (points of weight 0 carry no information).
  void add(const Eigen::Vector3d& p, double w) {
    if (!(w > 0)) return;
    ++points_;
    const Eigen::Vector3d q = (p - x_) * inverse_scale_;
    const double u = q.dot(t1_), v = q.dot(t2_), z = q.dot(n_);
    const double uu = u * u, uv = u * v, vv = v * v;
    const double m[15] = {uu * uu, uu * uv, uu * vv, uv * vv, vv * vv, uu * u, uu * v, uv * v,
                          vv * v,  uu,      uv,      vv,      u,       v,      1.0};
    for (int k = 0; k < 15; ++k) moments_[k] += w * m[k];
    const double b[6] = {uu, uv, vv, u, v, 1.0};
    for (int k = 0; k < 6; ++k) rhs_[k] += w * z * b[k];
  }

  // Solves for the coefficients (lengths in units of curvature_unit) and principal values.
  Quadric solve(double curvature_unit) const {
    Quadric q;
    q.points = points_;
    if (points_ < 6 || !(scale_ > 0)) return q;
    // Moment index of row_i * row_j for row = (u^2, uv, v^2, u, v, 1).
    static constexpr int index[6][6] = {{0, 1, 2, 5, 6, 9},   {1, 2, 3, 6, 7, 10}, {2, 3, 4, 7, 8, 11},
                                        {5, 6, 7, 9, 10, 12}, {6, 7, 8, 10, 11, 13}, {9, 10, 11, 12, 13, 14}};
    Eigen::Matrix<double, 6, 6> ata;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) ata(i, j) = moments_[index[i][j]];
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> atb(rhs_);
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-10)) return q;
    const Eigen::Matrix<double, 6, 1> a = ldlt.solve(atb);
    // Z = a20 U^2 + ... with U = u/r, Z = z/r  =>  z = (a20 / r) u^2 + ... + a10 u + ... + a00 r.
    const double r_unit = scale_ / curvature_unit;
    q.p20 = a[0] / r_unit;
    q.p11 = a[1] / r_unit;
    q.p02 = a[2] / r_unit;
    q.p10 = a[3];
    q.p01 = a[4];
    q.p00 = a[5] * r_unit;
    const double mean = 0.5 * (q.p20 + q.p02);
    const double radius = std::hypot(0.5 * (q.p20 - q.p02), 0.5 * q.p11);
    q.k_min = mean - radius;
    q.k_max = mean + radius;
    q.valid = std::isfinite(q.k_min) && std::isfinite(q.k_max);
    return q;
  }

 private:
  Eigen::Vector3d x_, n_, t1_, t2_;
  double scale_, inverse_scale_;
  double moments_[15] = {};
  double rhs_[6] = {};
  int32_t points_ = 0;
};

}  // namespace

double deformation_score(double deformation, const ScoreOptions& o) {
  return clip01(0.5 - 0.5 * std::tanh(o.w_d * (deformation / o.delta_max - 1.0)));
}

double contact_score(const Eigen::Vector3d& mean_normal, const Eigen::Vector3d& outward, double overlap,
                     const ScoreOptions& o) {
  return clip01(o.w_n * overlap * outward.dot(mean_normal));
}

double curvature_score(const Quadric& quadric, const ScoreOptions& o) {
  return quadric.valid ? clip01(1.0 + o.w_c * quadric.k_min) : 1.0;
}

double height_score(double height, double h_min, double h_max, const ScoreOptions& o) {
  const double t = h_max > h_min ? (height - h_min) / (h_max - h_min) : 0.5;
  return clip01((1.0 - o.w_h) + o.w_h * t);
}

Quadric fit_quadric(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Vertices& points,
                    const int32_t* ids, const double* weights, int32_t count, double curvature_unit) {
  double r = 0;
  for (int32_t k = 0; k < count; ++k) r = std::max(r, (points.row(ids[k]).transpose() - x).norm());
  QuadricFit fit(x, n, r);
  for (int32_t k = 0; k < count; ++k) fit.add(points.row(ids[k]).transpose(), weights ? weights[k] : 1.0);
  return fit.solve(curvature_unit);
}

SurfaceFeatures surface_features(const Mesh& mesh, const ScoreOptions& o) {
  const int32_t nv = mesh.vertex_count();
  if (mesh.normals.rows() != nv)
    throw Error(Status::mesh, "surface_features: mesh " + mesh.source + " has " + std::to_string(mesh.normals.rows()) +
                                 " normals for " + std::to_string(nv) + " vertices");
  SurfaceFeatures features;
  features.mean_normal.assign(nv, Eigen::Vector3d::Zero());
  features.quadric.assign(nv, Quadric{});
  features.neighbours.assign(nv, 0);
  const double d = o.radius, inverse_d2 = 1.0 / (d * d);

  NeighbourTable ball;
  std::vector<int64_t> adjacency_offsets;
  std::vector<int32_t> adjacency;
  if (o.neighbourhood == kNeighbourhoodBall)
    ball = radius_neighbours(mesh, d, o.threads);
  else
    vertex_adjacency(mesh, adjacency_offsets, adjacency);

  struct Scratch {
    std::vector<int32_t> stamp, ids;
  };
  PerThread<Scratch> scratch;
  parallel_blocks(nv, o.threads, int32_t(256), [&](int32_t begin, int32_t end) {
    Scratch& s = scratch.local();
    for (int32_t x = begin; x < end; ++x) {
      const Eigen::Vector3d px = mesh.vertices.row(x).transpose();
      const int32_t* ids;
      int32_t count;
      if (o.neighbourhood == kNeighbourhoodBall) {
        ids = ball.ids.data() + ball.offsets[x];
        count = static_cast<int32_t>(ball.offsets[x + 1] - ball.offsets[x]);
      } else {
        // Breadth-first search through edges, never leaving the ball of radius d around x.
        if (s.stamp.empty()) s.stamp.assign(nv, -1);
        s.ids.clear();
        s.ids.push_back(x);
        s.stamp[x] = x;
        for (size_t head = 0; head < s.ids.size(); ++head) {
          const int32_t v = s.ids[head];
          for (int64_t e = adjacency_offsets[v]; e < adjacency_offsets[v + 1]; ++e) {
            const int32_t w = adjacency[e];
            if (s.stamp[w] == x) continue;
            s.stamp[w] = x;
            if ((mesh.vertices.row(w).transpose() - px).squaredNorm() <= d * d) s.ids.push_back(w);
          }
        }
        ids = s.ids.data();
        count = static_cast<int32_t>(s.ids.size());
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double total = 0;
      const Eigen::Vector3d nx = mesh.normals.row(x).transpose();
      QuadricFit fit(px, nx, d);
      for (int32_t k = 0; k < count; ++k) {
        const int32_t xi = ids[k];
        const Eigen::Vector3d p = mesh.vertices.row(xi).transpose();
        const double w = std::max(0.0, 1.0 - std::sqrt(std::sqrt((p - px).squaredNorm() * inverse_d2)));
        sum += w * mesh.normals.row(xi).transpose();
        total += w;
        fit.add(p, w);
      }
      features.mean_normal[x] = total > 0 ? Eigen::Vector3d(sum / total) : nx;
      features.neighbours[x] = count;
      features.quadric[x] = fit.solve(o.curvature_unit);
    }
  });
  return features;
}

void height_range(const Mesh& mesh, const Eigen::Vector3d& up, double& h_min, double& h_max) {
  h_min = std::numeric_limits<double>::infinity();
  h_max = -h_min;
  for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
    const double h = mesh.vertices.row(v).dot(up);
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }
}

ScoreMaps score_maps(const Mesh& mesh, const std::vector<double>& stiffness, const ScoreOptions& o) {
  const int32_t nv = mesh.vertex_count();
  if (static_cast<int64_t>(stiffness.size()) != nv)
    throw Error(Status::invalid_argument, "score_maps: " + std::to_string(stiffness.size()) +
                                             " stiffness values for a mesh of " + std::to_string(nv) + " vertices");
  const SurfaceFeatures features = surface_features(mesh, o);
  const Eigen::Vector3d up = Eigen::Vector3d(o.up[0], o.up[1], o.up[2]).stableNormalized();
  double h_min, h_max;
  height_range(mesh, up, h_min, h_max);
  ScoreMaps maps;
  for (auto* m : {&maps.S_d, &maps.S_n, &maps.S_c, &maps.S_h, &maps.S_G}) m->resize(nv);
  parallel_blocks(nv, o.threads, int32_t(256), [&](int32_t begin, int32_t end) {
    for (int32_t x = begin; x < end; ++x) {
      // Linear model: |u| at F_G is F_G / s (0 on a rigid vertex, NaN scores 0 when s is unknown).
      const double s = stiffness[x];
      maps.S_d[x] = std::isnan(s) || s <= 0 ? 0.0 : deformation_score(o.force / s, o);
      maps.S_n[x] = contact_score(features.mean_normal[x], mesh.normals.row(x).transpose(), 1.0, o);
      maps.S_c[x] = curvature_score(features.quadric[x], o);
      maps.S_h[x] = height_score(mesh.vertices.row(x).dot(up), h_min, h_max, o);
      maps.S_G[x] = maps.S_d[x] * maps.S_n[x] * maps.S_c[x] * maps.S_h[x];
    }
  });
  return maps;
}

ScoreMaps score_maps(const fem::StiffnessMap& map, const ScoreOptions& o) {
  if (!map.mesh) throw Error(Status::invalid_argument, "score_maps: the stiffness map has no mesh");
  return score_maps(*map.mesh, map.stiffness, o);
}

}  // namespace tw::score
