// The paper's grasp score (DESIGN.md §6): deformation S_d, contact S_n, curvature S_c, height S_h
// and their product S_G, per vertex and as the building blocks of multi-contact grasp scores.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fem/stiffness_map.hpp"
#include "mesh/mesh.hpp"

namespace tw::score {

// Which points form the neighbourhood N_d(x) (values of tw_neighbourhood).
enum Neighbourhood : int {
  kNeighbourhoodPatch = 0,  // vertices within d reachable from x through mesh edges inside the ball
  kNeighbourhoodBall = 1    // every vertex within d (the paper's literal definition)
};

// Weights and parameters of the paper's grasp score (docs/scores.md); defaults are the paper's
// (and tw_score_options').
struct ScoreOptions {
  double force = 10;            // grasp force F_G (N)
  double w_d = 5;               // deformation weight (transition sharpness of the tanh)
  double w_n = 1;               // contact weight
  double w_c = 5;               // curvature weight (per 1/curvature_unit)
  double w_h = 0.5;             // height-bias weight
  double delta_max = 0.005;     // acceptable deformation at F_G (m)
  double radius = 0.01;         // neighbourhood radius d (m)
  double up[3] = {0, 0, 1};     // up axis of the height bias (normalised where used)
  double curvature_unit = 1e-3; // length unit of the fitted quadric's coefficients (m)
  int neighbourhood = kNeighbourhoodPatch;
  int threads = 0;              // 0 = all cores
};

// Least-squares quadric z = p20 u^2 + p11 uv + p02 v^2 + p10 u + p01 v + p00 of a neighbourhood in
// the frame where n(x) is +z, weighted by the contact kernel 1 - sqrt(|xi - x| / d) (lengths in units of curvature_unit), with the principal values of
// its Hessian form [[p20, p11/2], [p11/2, p02]] (rotation-invariant in the tangent plane).
struct Quadric {
  double p20 = 0, p11 = 0, p02 = 0, p10 = 0, p01 = 0, p00 = 0;
  double k_min = 0, k_max = 0;  // eigenvalues of [[p20, p11/2], [p11/2, p02]], k_min <= k_max
  int32_t points = 0;           // neighbours that entered the fit
  bool valid = false;           // false when the points do not determine the quadric
};

// What the neighbourhood N_d(x) of every vertex says about the surface there.
struct SurfaceFeatures {
  // Weighted mean of n(xi) over N_d(x) with weights 1 - sqrt(|xi - x| / d), divided by the weight
  // sum: S_n(x) for an outward direction a is then w_n a . mean_normal (the sum is linear in a).
  std::vector<Eigen::Vector3d> mean_normal;
  std::vector<Quadric> quadric;
  std::vector<int32_t> neighbours;  // |N_d(x)|
};

// Per-vertex score maps, each clipped to [0, 1]; S_G is their product.
struct ScoreMaps {
  std::vector<double> S_d, S_n, S_c, S_h, S_G;
};

// S_d = 1/2 - 1/2 tanh(w_d (deformation / delta_max - 1)), clipped; deformation in metres at F_G.
double deformation_score(double deformation, const ScoreOptions& options);
// S_n = w_n overlap (a . mean_normal) for a contact pushed along -a (a: unit outward direction).
double contact_score(const Eigen::Vector3d& mean_normal, const Eigen::Vector3d& outward,
                     double overlap, const ScoreOptions& options);
// S_c = 1 + w_c k_min, clipped (k_min in 1/curvature_unit; 1 when the fit is not valid).
double curvature_score(const Quadric& quadric, const ScoreOptions& options);
// S_h = (1 - w_h) + w_h (h - h_min) / (h_max - h_min), clipped (1 - w_h/2 when h_max == h_min).
double height_score(double height, double h_min, double h_max, const ScoreOptions& options);

// Fits the quadric of points[ids] around x (n: unit outward normal at x) as described for Quadric,
// by least squares weighted with weights[k] (NULL: unweighted); valid needs 6 weighted points.
Quadric fit_quadric(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Vertices& points,
                    const int32_t* ids, const double* weights, int32_t count, double curvature_unit);

// Mean normal and quadric of every vertex's N_d(x), on all cores (options.threads).
SurfaceFeatures surface_features(const Mesh& mesh, const ScoreOptions& options);

// Range of the vertices' heights along the unit up axis.
void height_range(const Mesh& mesh, const Eigen::Vector3d& up, double& h_min, double& h_max);

// Score maps of a mesh from per-vertex stiffness (N/m; +inf = rigid, NaN = unknown scores 0).
ScoreMaps score_maps(const Mesh& mesh, const std::vector<double>& stiffness,
                     const ScoreOptions& options);
// Score maps of a stiffness map.
ScoreMaps score_maps(const fem::StiffnessMap& map, const ScoreOptions& options);

}  // namespace tw::score
