// The flat 3-node shell triangle (DESIGN.md §5): DKT plate bending (Batoz, Bathe & Ho 1980)
// plus Felippa's optimal ANDES membrane with corner drilling rotations (Felippa 2003, "A study of
// optimal membrane triangles with drilling freedoms", CMAME 192), isotropic, plane stress.
// Six DOF per node in the global frame: ux uy uz rx ry rz (right-handed rotations).
#pragma once
#include <Eigen/Core>

namespace tw::fem {

using Matrix18 = Eigen::Matrix<double, 18, 18>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
// Corner coordinates of a triangle in its own plane, one row per corner.
using Corners2 = Eigen::Matrix<double, 3, 2>;

// Isotropic plane-stress material constants.
struct Isotropic {
  double youngs_modulus;
  double poisson_ratio;
};

// DKT curvature-displacement matrix at area coordinates (xi, eta): curvatures
// (beta_x,x, beta_y,y, beta_x,y + beta_y,x) = -(w,xx, w,yy, 2 w,xy) from the nodal
// (w, theta_x, theta_y) of the three corners, theta_x = w,y and theta_y = -w,x.
Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const Corners2& xy, double xi, double eta);

// DKT bending stiffness (9x9, DOFs w theta_x theta_y per corner), exact 3-point integration.
Matrix9 dkt_bending_stiffness(const Corners2& xy, double thickness, const Isotropic& material);

// Scaling of the higher-order membrane stiffness in the shell: Felippa's lower bound 0.01 instead
// of his optimal membrane value max((1 - 4 nu^2) / 2, 0.01). In a faceted curved shell the
// bending rotation of one facet is partly the drilling rotation of its neighbour, and the OPT value
// stiffens coarse meshes (pinched hemisphere 16x16: 0.929 of the reference with OPT, 0.991 with
// 0.01; pinched cylinder 0.981 / 0.986); converged values are unchanged (64x64 within 1e-3).
// Any beta_0 > 0 keeps the element stable and passing the patch test.
inline constexpr double shell_drilling_beta0 = 0.01;

// ANDES membrane stiffness (9x9, DOFs u v theta_z per corner; alpha_b = 3/2, OPT beta_1..9):
// basic part exact for constant strain plus beta0 times the higher-order part in the deviatoric
// corner rotations, which gives the drilling stiffness.
Matrix9 andes_membrane_stiffness(const Corners2& xy, double thickness, const Isotropic& material, double beta0);

// Local 18x18 stiffness (DOFs u v w theta_x theta_y theta_z per corner) of the triangle with
// in-plane corners xy: ANDES membrane on u v theta_z, DKT bending on w theta_x theta_y.
Matrix18 shell_triangle_local_stiffness(const Corners2& xy, double thickness, const Isotropic& material);

// Local frame of a triangle (rows e1 along edge 0-1, e2, e3 the unit normal); when xy is not null
// it receives the corners in that frame with corner 0 at the origin. Throws TW_ERR_MESH when the
// triangle has no area.
Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                               Corners2* xy);

// Global 18x18 stiffness of the flat triangle with corners p0 p1 p2 and uniform thickness.
// Throws TW_ERR_MESH when the triangle has no area.
Matrix18 shell_triangle_stiffness(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                  const Eigen::Vector3d& p2, double thickness, const Isotropic& material);

}  // namespace tw::fem
