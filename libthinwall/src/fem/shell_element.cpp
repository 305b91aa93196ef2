// DKT bending + ANDES-OPT membrane flat shell triangle; see shell_element.hpp for references.
#include "fem/shell_element.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "base/error.hpp"

namespace tw::fem {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Row9 = Eigen::Matrix<double, 1, 9>;

// Plane-stress constitutive matrix (Voigt, engineering shear strain) times factor.
Matrix3 plane_stress(const Isotropic& m, double factor) {
  const double c = factor * m.youngs_modulus / (1 - m.poisson_ratio * m.poisson_ratio);
  Matrix3 d;
  d << c, c * m.poisson_ratio, 0, c * m.poisson_ratio, c, 0, 0, 0, c * (1 - m.poisson_ratio) / 2;
  return d;
}

// Edge differences x_ij = x_i - x_j of a triangle, named as in Batoz (1980) and Felippa (2003).
struct Edges {
  double x12, x23, x31, y12, y23, y31, area;
  explicit Edges(const Corners2& p)
      : x12(p(0, 0) - p(1, 0)), x23(p(1, 0) - p(2, 0)), x31(p(2, 0) - p(0, 0)),
        y12(p(0, 1) - p(1, 1)), y23(p(1, 1) - p(2, 1)), y31(p(2, 1) - p(0, 1)),
        area(0.5 * (x31 * y12 - x12 * y31)) {}
};

}  // namespace

Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const Corners2& xy, double xi, double eta) {
  const Edges e(xy);
  // Edge k = 4, 5, 6 joins corners (2,3), (3,1), (1,2); coefficients of Batoz et al. (1980).
  const double xk[3] = {e.x23, e.x31, e.x12}, yk[3] = {e.y23, e.y31, e.y12};
  double p[3], q[3], r[3], t[3];
  for (int k = 0; k < 3; ++k) {
    const double l2 = xk[k] * xk[k] + yk[k] * yk[k];
    p[k] = -6 * xk[k] / l2;
    q[k] = 3 * xk[k] * yk[k] / l2;
    r[k] = 3 * yk[k] * yk[k] / l2;
    t[k] = -6 * yk[k] / l2;
  }
  const double P4 = p[0], P5 = p[1], P6 = p[2], q4 = q[0], q5 = q[1], q6 = q[2];
  const double r4 = r[0], r5 = r[1], r6 = r[2], t4 = t[0], t5 = t[1], t6 = t[2];
  const double a = 1 - 2 * xi, b = 1 - 2 * eta;
  Row9 hx_xi, hy_xi, hx_eta, hy_eta;
  hx_xi << P6 * a + (P5 - P6) * eta, q6 * a - (q5 + q6) * eta, -4 + 6 * (xi + eta) + r6 * a - eta * (r5 + r6),
      -P6 * a + eta * (P4 + P6), q6 * a - eta * (q6 - q4), -2 + 6 * xi + r6 * a + eta * (r4 - r6),
      -eta * (P5 + P4), eta * (q4 - q5), -eta * (r5 - r4);
  hy_xi << t6 * a + eta * (t5 - t6), 1 + r6 * a - eta * (r5 + r6), -q6 * a + eta * (q5 + q6),
      -t6 * a + eta * (t4 + t6), -1 + r6 * a + eta * (r4 - r6), -q6 * a - eta * (q4 - q6),
      -eta * (t4 + t5), eta * (r4 - r5), -eta * (q4 - q5);
  hx_eta << -P5 * b - xi * (P6 - P5), q5 * b - xi * (q5 + q6), -4 + 6 * (xi + eta) + r5 * b - xi * (r5 + r6),
      xi * (P4 + P6), xi * (q4 - q6), -xi * (r6 - r4),
      P5 * b - xi * (P4 + P5), q5 * b + xi * (q4 - q5), -2 + 6 * eta + r5 * b + xi * (r4 - r5);
  hy_eta << -t5 * b - xi * (t6 - t5), 1 + r5 * b - xi * (r5 + r6), -q5 * b + xi * (q5 + q6),
      xi * (t4 + t6), xi * (r4 - r6), -xi * (q4 - q6),
      t5 * b - xi * (t4 + t5), -1 + r5 * b + xi * (r4 - r5), -q5 * b - xi * (q4 - q5);
  Eigen::Matrix<double, 3, 9> bm;
  bm.row(0) = e.y31 * hx_xi + e.y12 * hx_eta;
  bm.row(1) = -e.x31 * hy_xi - e.x12 * hy_eta;
  bm.row(2) = -e.x31 * hx_xi - e.x12 * hx_eta + e.y31 * hy_xi + e.y12 * hy_eta;
  return bm / (2 * e.area);
}

Matrix9 dkt_bending_stiffness(const Corners2& xy, double thickness, const Isotropic& material) {
  const Matrix3 d = plane_stress(material, thickness * thickness * thickness / 12);
  const double area = Edges(xy).area;
  // The curvatures are linear, so the mid-edge rule integrates B^T D B exactly.
  static const double points[3][2] = {{0.5, 0.0}, {0.5, 0.5}, {0.0, 0.5}};
  Matrix9 k = Matrix9::Zero();
  for (const auto& pt : points) {
    const Eigen::Matrix<double, 3, 9> bm = dkt_curvature_matrix(xy, pt[0], pt[1]);
    k.noalias() += bm.transpose() * d * bm;
  }
  return k * (area / 3);
}

Matrix9 andes_membrane_stiffness(const Corners2& xy, double thickness, const Isotropic& material, double beta0) {
  const Edges g(xy);
  const double x12 = g.x12, x23 = g.x23, x31 = g.x31, y12 = g.y12, y23 = g.y23, y31 = g.y31;
  const double x21 = -x12, x32 = -x23, x13 = -x31, y21 = -y12, y32 = -y23, y13 = -y31;
  const double area = g.area, h = thickness;
  const Matrix3 e = plane_stress(material, 1.0);

  // Basic stiffness: force-lumping matrix L (9x3) with alpha_b = 3/2, K_b = L E L^T / (A h).
  const double alpha = 1.5;
  Eigen::Matrix<double, 9, 3> lump;
  lump << y23, 0, x32,  //
      0, x32, y23,      //
      alpha / 6 * y23 * (y13 - y21), alpha / 6 * x32 * (x31 - x12), alpha / 3 * (x31 * y13 - x12 * y21),
      y31, 0, x13,  //
      0, x13, y31,  //
      alpha / 6 * y31 * (y21 - y32), alpha / 6 * x13 * (x12 - x23), alpha / 3 * (x12 * y21 - x23 * y32),
      y12, 0, x21,  //
      0, x21, y12,  //
      alpha / 6 * y12 * (y32 - y13), alpha / 6 * x21 * (x23 - x31), alpha / 3 * (x23 * y32 - x31 * y13);
  lump *= h / 2;
  Matrix9 k = lump * e * lump.transpose() / (area * h);

  // Higher-order stiffness in the deviatoric corner rotations theta~ = T_thu u (OPT beta_1..9).
  const double beta[10] = {0, 1, 2, 1, 0, 1, -1, -1, -1, -2};
  const double l21 = x21 * x21 + y21 * y21, l32 = x32 * x32 + y32 * y32, l13 = x13 * x13 + y13 * y13;
  const double c[3] = {2 * area / (3 * l21), 2 * area / (3 * l32), 2 * area / (3 * l13)};
  auto q_matrix = [&](const int (&idx)[9]) {
    Matrix3 q;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q(i, j) = beta[idx[3 * i + j]] * c[i];
    return q;
  };
  const Matrix3 q1 = q_matrix({1, 2, 3, 4, 5, 6, 7, 8, 9});
  const Matrix3 q2 = q_matrix({9, 7, 8, 3, 1, 2, 6, 4, 5});
  const Matrix3 q3 = q_matrix({5, 6, 4, 8, 9, 7, 2, 3, 1});
  const Matrix3 q4 = (q1 + q2) / 2, q5 = (q2 + q3) / 2, q6 = (q3 + q1) / 2;
  Matrix3 te;
  te << y23 * y13 * l21, y31 * y21 * l32, y12 * y32 * l13,  //
      x23 * x13 * l21, x31 * x21 * l32, x12 * x32 * l13,    //
      (y23 * x31 + x32 * y13) * l21, (y31 * x12 + x13 * y21) * l32, (y12 * x23 + x21 * y32) * l13;
  te /= 4 * area * area;
  const Matrix3 enat = te.transpose() * e * te;
  const Matrix3 k_theta = 0.75 * beta0 * area *
                          (q4.transpose() * enat * q4 + q5.transpose() * enat * q5 + q6.transpose() * enat * q6);
  Eigen::Matrix<double, 3, 9> t_thu;
  const double f = 1 / (4 * area);
  for (int i = 0; i < 3; ++i) {
    t_thu.row(i) << x32 * f, y32 * f, 0, x13 * f, y13 * f, 0, x21 * f, y21 * f, 0;
    t_thu(i, 3 * i + 2) = 1;
  }
  k.noalias() += h * (t_thu.transpose() * k_theta * t_thu);
  return k;
}

Matrix18 shell_triangle_local_stiffness(const Corners2& xy, double thickness, const Isotropic& material) {
  const Matrix9 km = andes_membrane_stiffness(xy, thickness, material, shell_drilling_beta0);
  const Matrix9 kb = dkt_bending_stiffness(xy, thickness, material);
  // Local DOFs per corner: u v w theta_x theta_y theta_z.
  static const int membrane[3] = {0, 1, 5}, bending[3] = {2, 3, 4};
  Matrix18 local = Matrix18::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int a_ = 0; a_ < 3; ++a_)
        for (int b_ = 0; b_ < 3; ++b_) {
          local(6 * i + membrane[a_], 6 * j + membrane[b_]) = km(3 * i + a_, 3 * j + b_);
          local(6 * i + bending[a_], 6 * j + bending[b_]) = kb(3 * i + a_, 3 * j + b_);
        }
  return local;
}

Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                               Corners2* xy) {
  const Eigen::Vector3d a = p1 - p0, b = p2 - p0;
  const Eigen::Vector3d n = a.cross(b);
  const double twice_area = n.norm();
  if (!(twice_area > 1e-300 && twice_area > 1e-14 * a.squaredNorm()))
    throw Error(Status::mesh, "shell element: a triangle has no area");
  // Local frame: e1 along edge 0-1, e3 the triangle normal.
  Matrix3 frame;  // rows e1 e2 e3
  frame.row(0) = a.normalized();
  frame.row(2) = n / twice_area;
  frame.row(1) = frame.row(2).cross(frame.row(0));
  if (xy) *xy << 0, 0, frame.row(0).dot(a), 0, frame.row(0).dot(b), frame.row(1).dot(b);
  return frame;
}

Matrix18 shell_triangle_stiffness(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                  const Eigen::Vector3d& p2, double thickness, const Isotropic& material) {
  Corners2 xy;
  const Matrix3 frame = triangle_frame(p0, p1, p2, &xy);
  const Matrix18 local = shell_triangle_local_stiffness(xy, thickness, material);
  // K_global = T^T K_local T with T = diag(frame, ..., frame), block by block.
  Matrix18 global;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      global.block<3, 3>(3 * i, 3 * j).noalias() =
          frame.transpose() * local.block<3, 3>(3 * i, 3 * j) * frame;
  return global;
}

}  // namespace tw::fem
