// Element-independent corotational (EICR) form of the flat DKT + ANDES shell triangle (Felippa &
// Haugen 2005, "A unified formulation of small-strain corotational finite elements: I. Theory",
// CMAME 194): the element's rigid motion is split off with a frame that follows the current
// corners (e1 along edge 0-1, e3 the normal), the linear 18x18 element acts on the deformational
// translations and rotations in that frame, and the projector P = I - S G (spin lever S,
// spin-fitter G) with the inverse rotation Jacobian H gives the internal force and its consistent
// tangent K = T^T (P^T H^T K_l H P + K_GR + K_GP + K_GG + K_GM) T. Nodal rotations are finite,
// stored as rotation matrices and updated by left multiplication with exp(spin).
#pragma once
#include <array>

#include <Eigen/Core>

#include "fem/shell_element.hpp"

namespace tw::fem {

using Vector18 = Eigen::Matrix<double, 18, 1>;

// What an element keeps from its initial geometry.
struct CorotationalTriangle {
  Eigen::Matrix3d initial_frame;   // rows e1 e2 e3 of the initial triangle
  Eigen::Matrix3d initial_offset;  // column a: corner a minus the centroid, global
  Eigen::Matrix3d initial_corner;  // column a: corner a, global
  Matrix18 local_stiffness;        // the linear element in its own frame
};

// The element of the initial corners p0 p1 p2 (throws TW_ERR_MESH when it has no area).
CorotationalTriangle corotational_triangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                           const Eigen::Vector3d& p2, double thickness, const Isotropic& material);

// Internal force (18, global: forces and moments conjugate to translations and spins, per corner)
// at the current corner displacements and nodal rotations; tangent (18x18, not symmetric away
// from equilibrium) when not null. The deformation is formed from the displacements, not from
// differences of positions, so tiny loads keep their precision.
Vector18 corotational_response(const CorotationalTriangle& element, const std::array<Eigen::Vector3d, 3>& displacement,
                               const std::array<Eigen::Matrix3d, 3>& rotation, Matrix18* tangent);

// Rotation matrix exp([w]x) of a rotation vector w (Rodrigues).
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w);

// Rotation vector of a rotation matrix (angle in [0, pi]).
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r);

}  // namespace tw::fem
