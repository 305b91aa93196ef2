// The stiffness map: s(x) = F / |u_x| of every vertex under its paired pinch load (DESIGN.md §5).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fem/model.hpp"
#include "mesh/mesh.hpp"

namespace tw::fem {

// How the map is computed (values of tw_map_method).
enum MapMethod : int { kMapAuto = 0, kMapSelectedInversion = 1, kMapBlockedSolves = 2 };

// Settings of the map (defaults of tw_stiffness_options).
struct StiffnessOptions {
  double force = 10;          // grasp force F (N) of the paired load
  int method = kMapAuto;
  int block_size = 32;        // right-hand sides per block for kMapBlockedSolves
  int threads = 0;            // 0 = all cores
};

// Plain per-vertex arrays (row-major), owned with the mesh they live on.
struct StiffnessMap {
  MeshPtr mesh;
  double force = 10.0;
  std::vector<double> stiffness;             // nv, N/m; +inf on clamped vertices
  std::vector<double> displacement;          // nv x 3, u_x
  std::vector<double> partner_displacement;  // nv x 3, u_y (zero when no partner)
  std::vector<int32_t> partner;              // nv, -1 none
  std::vector<int32_t> rule;                 // nv, AntipodeRule
  std::vector<int32_t> flags;                // nv, MapFlag bits
  std::vector<double> compliance;            // nv x 9, G_xx
  std::string provenance_json;               // attached by capi (io/provenance.hpp)
};

using StiffnessMapPtr = std::shared_ptr<const StiffnessMap>;

// The method a requested one resolves to (auto: selected inversion).
int map_method(int requested);

// Computes the map from the model's one factorization (selected inversion, or blocked solves).
std::shared_ptr<StiffnessMap> compute_stiffness_map(const Model& model, const StiffnessOptions& options,
                                      ProgressFn progress, void* user);

// A map from per-vertex stiffness s (N/m, checked by the caller: > 0, +inf = clamped) and
// partners (empty = none): u = -(F / s) n, G = (1 / s) n n^T, e.g. from an external FEM result.
std::shared_ptr<StiffnessMap> map_from_stiffness(const MeshPtr& mesh, const std::vector<double>& stiffness,
                                   const std::vector<int32_t>& partner, double force);

}  // namespace tw::fem
