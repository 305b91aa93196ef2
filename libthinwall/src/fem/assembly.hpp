// Assembly of the shell stiffness over a triangle mesh straight into compressed columns (lower
// triangle, sorted rows), with constrained DOFs eliminated, and consistent surface loads.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "fem/cholesky.hpp"
#include "fem/shell_element.hpp"
#include "mesh/mesh.hpp"

namespace tw::fem {

// Equation number of every vertex DOF (6 per vertex: ux uy uz rx ry rz), -1 where eliminated.
// Equations are numbered in increasing (vertex, dof) order. A "pinned" DOF keeps its equation but
// is decoupled from all others (identity row and column): its solution is zero for a zero load.
struct DofNumbering {
  std::vector<int32_t> equation;  // 6 nv
  std::vector<char> pinned;       // 6 nv, or empty when nothing is pinned
  int32_t count = 0;
};

// Numbers the DOFs of nv vertices; fixed (6 nv entries, or empty = none) marks eliminated DOFs.
DofNumbering number_dofs(int32_t vertex_count, const std::vector<char>& fixed);

// The 18x18 global matrix of face f (symmetric; its lower triangle is assembled). May throw
// tw::Error for a face without area; the assembly then names the face.
using ElementMatrix = std::function<Matrix18(Eigen::Index face)>;

// Assembles element matrices over the faces into the lower triangle (pattern and pinned DOFs as
// assemble_stiffness below). element is called from several threads at once.
LowerCsc assemble_elements(int32_t vertex_count, const Faces& faces, const DofNumbering& dofs,
                           const ElementMatrix& element, double pinned_diagonal = 1.0, int threads = 0);

// Global stiffness of the shell over the mesh (faces as vertex triples, thickness per vertex,
// each element taking the mean of its corners). Pinned DOFs get the diagonal pinned_diagonal
// (<= 0: the mean diagonal of the coupled translations, for conditioning).
// Threads: 0 = all cores. Throws TW_ERR_MESH naming a face without area.
LowerCsc assemble_stiffness(const Vertices& vertices, const Faces& faces, const std::vector<double>& thickness,
                            const Isotropic& material, const DofNumbering& dofs, double pinned_diagonal = 1.0,
                            int threads = 0);

// Nodal forces (6 nv) of a uniform traction per unit area (e.g. gravity 90/area downwards): one
// third of each face's resultant to each corner's translations, the consistent load of a linear field.
std::vector<double> area_load(const Vertices& vertices, const Faces& faces, const Eigen::Vector3d& traction);

// Nodal forces (6 nv) of a uniform pressure p along each face's normal (positive along it).
std::vector<double> pressure_load(const Vertices& vertices, const Faces& faces, double pressure);

// The reduced right-hand side (dofs.count) of a full load vector (6 nv); pinned DOFs get zero.
Eigen::VectorXd reduce_load(const DofNumbering& dofs, const std::vector<double>& full);

// The full displacement vector (6 nv, zero where eliminated) of a reduced solution.
std::vector<double> expand_solution(const DofNumbering& dofs, const Eigen::VectorXd& reduced);

}  // namespace tw::fem
