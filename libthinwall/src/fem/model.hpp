// The thin-shell finite element model of a mesh: material, thickness, fixture, assembled and
// factored stiffness (DESIGN.md §5).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Dense>

#include "fem/assembly.hpp"
#include "fem/cholesky.hpp"
#include "mesh/mesh.hpp"
#include "mesh/raycast.hpp"

namespace tw::fem {

// How the model is held (values of tw_fixture).
enum Fixture : int { kFixtureBase = 0, kFixtureFree = 1 };

// Flags of a stiffness-map vertex (values of the C ABI's TW_MAP_*).
enum MapFlag : int32_t { kMapPaired = 1, kMapSingle = 2, kMapClamped = 4, kMapInner = 8, kMapSolid = 16 };

// Material, thickness and fixture of a model (defaults of tw_model_options; the surface choice is
// fem/surface_model.hpp's SurfaceSettings).
struct ModelOptions {
  std::string material = "pet";            // preset name (case-insensitive)
  double youngs_modulus = 0;               // Pa; > 0 overrides the preset
  double poisson_ratio = -1;               // -1 = the preset's; else in [0, 0.5), only with youngs_modulus
  double thickness = 3.5e-4;               // metres, used where thickness_field is null
  const double* thickness_field = nullptr; // per-vertex thickness (nv values), borrowed for the call
  int fixture = kFixtureBase;
  double up[3] = {0, 0, 1};
  double base_tolerance = 0;               // metres; 0 = 1e-3 x extent along up
  AntipodeOptions antipodes;               // how each vertex's load partner is found
  int threads = 0;                         // 0 = all cores
};

// Sizes and timings of a model (the fields of tw_model_info, in its order).
struct ModelInfo {
  int32_t vertices = 0, dofs = 0, clamped_vertices = 0;
  int64_t nnz_stiffness = 0;  // nonzeros of the assembled lower triangle
  int64_t nnz_factor = 0;     // nonzeros of the Cholesky factor
  double assembly_seconds = 0, symbolic_seconds = 0, numeric_seconds = 0;
  double youngs_modulus = 0, poisson_ratio = 0, min_thickness = 0, max_thickness = 0;
  int32_t surface = 0;          // SurfaceChoice that was modelled (as-is or mid-surface)
  int32_t inner_vertices = 0;   // vertices of the mesh flagged kMapInner
  double wall_median = 0;       // measured wall over the outer face (m); 0 on a single surface
  double wall_share = 0;        // area share of the mesh in solid walls
  double self_pinch_share = 0;  // as-is model: share of the paired area pinching a wall against itself
  double factor_flops = 0;      // flops of the numeric factorization
  double inversion_flops = 0;   // flops of the selected inversion a stiffness map runs
  int32_t paired_vertices = 0;  // load pairs (vertex, partner), both free, in the factor's pattern
  int32_t reused_analysis = 0;  // 1: the symbolic analysis came from an earlier model
};

// E (Pa), nu, density (kg/m^3) of a named preset; throws TW_ERR_INVALID_ARGUMENT listing names.
struct Material {
  std::string name;
  double youngs_modulus, poisson_ratio, density;
};
Material material_preset(const std::string& name);
// Comma-separated preset names.
const char* material_names();

// Free fixture by inertia relief: the model is supported statically determinately (3-2-1) and
// every compliance is projected, G_free = P G_c P^T with P = I - R A^-1 R^T M, where R holds the
// six rigid-body modes (translational rows [I, -[x - centre]x]), M the lumped translational mass
// (vertex area x thickness) and A = R^T M R. Q = G_c M R costs six solves; then every block is
// local: G_free_ij = G_c_ij - R_i A^-1 Q_j^T - Q_i A^-1 R_j^T + R_i A^-1 B A^-1 R_j^T, B = R^T M Q.
// The six support DOFs keep their equations but are decoupled (identity rows, zero load), so
// every vertex has six equations; G_c is zero on them, which project_block applies.
struct RigidModes {
  std::vector<double> q;            // nv x 3 x 6, row-major per vertex: translational rows of Q
  Eigen::Matrix<double, 6, 6> a_inv;
  Eigen::Matrix<double, 6, 6> b;
  Eigen::Vector3d centre;
  std::vector<double> mass;         // nv lumped translational masses (vertex area x thickness)
  std::vector<char> support;        // nv: bit k set when translation k is held by the 3-2-1 support
  std::array<int32_t, 3> support_vertices{};
};

// The way from a model on a mid-surface back to the mesh the user gave (issue 15): the stiffness
// map lives on the user's mesh, each outer-face vertex loaded at the model vertex beneath it.
struct SurfaceTransfer {
  MeshPtr user_mesh;
  std::vector<int32_t> anchor;   // per user vertex: the model vertex beneath it (-1: not a contact)
  std::vector<int32_t> partner;  // per user vertex: its outer-face partner across the object (-1 none)
  std::vector<int32_t> rule;     // AntipodeRule of each partner
  std::vector<int32_t> flags;    // per user vertex: kMapInner (and kMapSolid) bits, else 0
};

// Vertex pairs (of the model's mesh) loaded together, given instead of the model's own antipodes.
using LoadPairs = std::vector<std::pair<int32_t, int32_t>>;

struct Model {
  MeshPtr mesh;
  Material material;
  std::vector<double> thickness;  // per vertex, metres
  int fixture = kFixtureBase;
  Eigen::Vector3d up{0, 0, 1};
  std::vector<char> clamped;       // per vertex
  double base_tolerance = 0;       // clamp band used (m): the resolved option, 0 for the free fixture
  // First of the six equation numbers (ux uy uz rx ry rz) of each vertex in the reduced system,
  // -1 for a clamped vertex. Translation k of vertex v is equation dof_start[v] + k.
  std::vector<int32_t> dof_start;
  std::vector<int32_t> partner;    // antipode partner of each vertex (-1 none), in the pattern
  std::vector<int32_t> rule;       // AntipodeRule of each partner
  std::unique_ptr<SparseCholesky> factor;
  std::optional<RigidModes> rigid; // set for the free fixture only
  ModelInfo info;
  std::string provenance_json;     // attached by capi (io/provenance.hpp): inputs, options, version
  std::shared_ptr<const SurfaceTransfer> transfer;  // set when the model lives on a mid-surface

  int32_t equations() const { return factor ? factor->size() : 0; }
};

using ModelPtr = std::shared_ptr<const Model>;

// The model's equation numbering: clamped vertices eliminated, the free fixture's 3-2-1 support
// translations pinned (model.clamped and model.rigid->support set).
DofNumbering model_dofs(const Model& model);

// Assembles the DKT + membrane-with-drilling shell model, finds antipodes (or takes the given load
// pairs into the factor's pattern instead, leaving partner at -1), factors once.
// Throws TW_ERR_SINGULAR (nothing clamped, disconnected piece, zero thickness) or
// TW_ERR_INVALID_ARGUMENT (bad material or thickness), naming the cause.
std::shared_ptr<Model> build_model(MeshPtr mesh, const ModelOptions& options, ProgressFn progress, void* user,
                                   const LoadPairs* load_pairs = nullptr);

// Translational compliance block between vertices i and j as the fixture defines it: gc_ij itself
// for the base fixture, the rigid-mode projection above for the free fixture (gc_ij as read from
// the factor: its rows and columns of support DOFs are zeroed first).
Eigen::Matrix3d project_block(const Model& model, int32_t i, int32_t j, const Eigen::Matrix3d& gc_ij);

// Displacements (nv x 3, row-major) under point forces (k x 3) at vertices ids; a force on a
// clamped vertex goes into the fixture. Free fixture: balanced by inertia relief, rigid modes removed.
std::vector<double> solve_contacts(const Model& model, const std::vector<int32_t>& ids,
                                   const std::vector<double>& forces);

// Coupling matrix of k contacts at vertices ids with unit directions (k x 3): normal part
// C_ij = d_i^T G_ij d_j (k x k, row-major) and, when block is not null, the 3k x 3k block of G_ij.
void coupling(const Model& model, const std::vector<int32_t>& ids, const std::vector<double>& directions,
              double* normal, double* block);

// k points, point p the weighted sum of the vertices ids[p] (a force at p spread over them by
// the weights, its displacement interpolated).
struct PointGroup {
  std::vector<std::array<int32_t, 3>> ids;
  std::vector<std::array<double, 3>> weights;
};

// Translational compliance (3k x 3k, row-major, into blocks[g]) between the k points of each group
// g: one forward solve Y = L^-1 P B per point and axis (the block is Y^T Y, half a full solve),
// all groups' columns together in multi-right-hand-side solves of at most 384 columns (BLAS-3),
// each group's result the same to rounding as solved alone. The
// base fixture's compliance (gc; for the free fixture use coupling(), whose rigid-mode projection
// is per vertex pair).
void point_compliance(const Model& model, const std::vector<PointGroup>& groups, const std::vector<double*>& blocks);

}  // namespace tw::fem
