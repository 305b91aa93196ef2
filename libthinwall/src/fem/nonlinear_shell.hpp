// The geometrically nonlinear shell over a triangle mesh: every face an EICR corotational
// triangle (fem/corotational.hpp), the state nodal translations and finite rotations, the
// internal force and the symmetric part of the consistent tangent in the reduced equations.
// Elements run on the shell's threads; forces, tangents and products are gathered per vertex over
// its faces in face order, so every result is the same on any number of threads.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fem/assembly.hpp"
#include "fem/corotational.hpp"

namespace tw::fem {

// Translation and rotation (a rotation matrix, identity at the start) of every vertex.
struct ShellState {
  std::vector<Eigen::Vector3d> displacement;
  std::vector<Eigen::Matrix3d> rotation;
};

class NonlinearShell {
 public:
  // The shell of the mesh (thickness per vertex, each face the mean of its corners) with the
  // given equation numbering (eliminated DOFs stay zero). Throws TW_ERR_MESH naming a flat face.
  NonlinearShell(const Vertices& vertices, const Faces& faces, const std::vector<double>& thickness,
                 const Isotropic& material, DofNumbering dofs, int threads);

  // The undeformed state.
  ShellState initial_state() const;
  // Internal force in the reduced equations; the symmetric part of the tangent when not null
  // (its pattern is the same for every state: a tangent of an earlier call keeps its structure
  // and gets new values), and the full (unsymmetric) element tangents when element_tangents is
  // not null.
  Eigen::VectorXd evaluate(const ShellState& state, LowerCsc* tangent,
                           std::vector<Matrix18>* element_tangents = nullptr) const;
  // The symmetric part of the tangent assembled from element tangents of evaluate (into
  // `tangent`, whose structure is kept when it has the shell's pattern).
  void symmetric_tangent(const std::vector<Matrix18>& element_tangents, LowerCsc& tangent) const;
  // K x in the reduced equations for element tangents of evaluate.
  Eigen::VectorXd multiply(const std::vector<Matrix18>& element_tangents, const Eigen::VectorXd& x) const;
  // Adds a reduced increment: translations add, rotations compose as exp([dw]x) R.
  void update(ShellState& state, const Eigen::VectorXd& increment) const;
  // The full displacement vector (6 nv; rotations as rotation vectors) of a state.
  std::vector<double> full_displacement(const ShellState& state) const;

  const DofNumbering& dofs() const { return dofs_; }
  int32_t equations() const { return dofs_.count; }
  int threads() const { return threads_; }

 private:
  Vertices vertices_;
  Faces faces_;
  DofNumbering dofs_;
  std::vector<CorotationalTriangle> elements_;
  int threads_;
  // Faces of each vertex (increasing): incidence_[incidence_start_[v] ..] holds 3 f + corner.
  std::vector<int64_t> incidence_start_;
  std::vector<int64_t> incidence_;
  // The tangent's pattern, and per incidence (3 f + i) and corner j and DOF a of the column
  // vertex: the value index of row equation r in that column is offset + r (the smallest int64:
  // no column, or a row vertex before the column's).
  LowerCsc pattern_;
  std::vector<int64_t> column_offset_;  // 18 per incidence: 6 j + a

  void build_pattern();
  // sum over the faces of each vertex, in face order: out[eq of (v, d)] += part(3 f + i)[d].
  template <class Part>
  Eigen::VectorXd gather(const Part& part) const;
};

}  // namespace tw::fem
