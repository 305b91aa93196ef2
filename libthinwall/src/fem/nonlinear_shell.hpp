// The geometrically nonlinear shell over a triangle mesh: every face an EICR corotational
// triangle (fem/corotational.hpp), the state nodal translations and finite rotations, the
// internal force and the symmetric part of the consistent tangent in the reduced equations.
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
  // (its pattern is the same for every state), and the full (unsymmetric) element tangents
  // when element_tangents is not null.
  Eigen::VectorXd evaluate(const ShellState& state, LowerCsc* tangent,
                           std::vector<Matrix18>* element_tangents = nullptr) const;
  // The symmetric part of the tangent assembled from element tangents of evaluate.
  LowerCsc symmetric_tangent(const std::vector<Matrix18>& element_tangents) const;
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
};

}  // namespace tw::fem
