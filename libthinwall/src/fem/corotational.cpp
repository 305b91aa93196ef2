// EICR corotational shell triangle; see corotational.hpp for the formulation and reference.
#include "fem/corotational.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace tw::fem {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Matrix18x3 = Eigen::Matrix<double, 18, 3>;
using Matrix3x18 = Eigen::Matrix<double, 3, 18>;

Matrix3 spin(const Vector3& v) {
  Matrix3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// eta(theta) = (1 - (theta/2) cot(theta/2)) / theta^2 and mu = eta'(theta) / theta, series near 0.
void jacobian_coefficients(double theta, double& eta, double& mu) {
  const double t2 = theta * theta;
  if (theta < 0.1) {
    eta = 1.0 / 12 + t2 / 720 + t2 * t2 / 30240;
    mu = 1.0 / 360 + t2 / 7560 + t2 * t2 / 201600;
    return;
  }
  const double half = theta / 2, cot = std::cos(half) / std::sin(half);
  eta = (1 - half * cot) / t2;
  const double sin_half = std::sin(half);
  mu = (t2 + 4 * std::cos(theta) + theta * std::sin(theta) - 4) / (4 * t2 * t2 * sin_half * sin_half);
}

// H(theta) = I - [theta]/2 + eta [theta]^2: the inverse of the left Jacobian of exp, so that
// d theta = H(theta) d omega for a left spin d omega of exp([theta]).
Matrix3 inverse_jacobian(const Vector3& theta) {
  double eta, mu;
  jacobian_coefficients(theta.norm(), eta, mu);
  const Matrix3 s = spin(theta);
  return Matrix3::Identity() - 0.5 * s + eta * s * s;
}

// d(H(theta)^T m) / d theta at fixed m: the moment correction of Felippa & Haugen (2005).
Matrix3 moment_correction(const Vector3& theta, const Vector3& m) {
  double eta, mu;
  jacobian_coefficients(theta.norm(), eta, mu);
  const Vector3 tt_m = theta.cross(theta.cross(m));
  return -0.5 * spin(m) + eta * (theta * m.transpose() + theta.dot(m) * Matrix3::Identity() - 2 * m * theta.transpose()) +
         mu * tt_m * theta.transpose();
}

// The in-plane geometry of the current triangle in its own frame (z = 0, y0 = y1).
struct Plane {
  double x[3], y[3];
  double b[3], c[3];  // b_a = y_{a+1} - y_{a+2}, c_a = x_{a+2} - x_{a+1}
  double twice_area, edge;
  explicit Plane(const Matrix3& local) {
    for (int a = 0; a < 3; ++a) {
      x[a] = local(0, a);
      y[a] = local(1, a);
    }
    twice_area = 0;
    for (int a = 0; a < 3; ++a) {
      b[a] = y[(a + 1) % 3] - y[(a + 2) % 3];
      c[a] = x[(a + 2) % 3] - x[(a + 1) % 3];
      twice_area += x[a] * b[a];
    }
    edge = x[1] - x[0];
  }
};

// Spin-fitter G (3x18): the frame's spin from the corner variations in the current frame.
Matrix3x18 spin_fitter(const Plane& p) {
  Matrix3x18 g = Matrix3x18::Zero();
  for (int a = 0; a < 3; ++a) {
    g(0, 6 * a + 2) = p.c[a] / p.twice_area;   // omega_1 = w,y
    g(1, 6 * a + 2) = -p.b[a] / p.twice_area;  // omega_2 = -w,x
  }
  g(2, 1) = -1 / p.edge;  // omega_3: the turn of edge 0-1
  g(2, 7) = 1 / p.edge;
  return g;
}

// K_GG = -d(G^T m)/d(corner coordinates) P_t: the change of the spin-fitter with the geometry.
Matrix18 fitter_geometric_stiffness(const Plane& p, const Vector3& m, const Matrix18& projector) {
  Eigen::Matrix<double, 18, 6> d = Eigen::Matrix<double, 18, 6>::Zero();  // columns x0 y0 x1 y1 x2 y2
  const double area2 = p.twice_area;
  for (int a = 0; a < 3; ++a) {
    const double value = (m[0] * p.c[a] - m[1] * p.b[a]) / area2;  // entry of G^T m at w_a
    for (int q = 0; q < 3; ++q) {
      const double dc_dx = (q == (a + 2) % 3) - (q == (a + 1) % 3);
      const double db_dy = (q == (a + 1) % 3) - (q == (a + 2) % 3);
      d(6 * a + 2, 2 * q) = (m[0] * dc_dx) / area2 - value * p.b[q] / area2;
      d(6 * a + 2, 2 * q + 1) = (-m[1] * db_dy) / area2 - value * p.c[q] / area2;
    }
  }
  const double e2 = p.edge * p.edge;
  d(1, 0) = -m[2] / e2;  // d(-m3 / l) / d x0 = -m3 / l^2
  d(1, 2) = m[2] / e2;
  d(7, 0) = m[2] / e2;
  d(7, 2) = -m[2] / e2;
  Eigen::Matrix<double, 6, 18> rows;
  for (int q = 0; q < 3; ++q) {
    rows.row(2 * q) = projector.row(6 * q);
    rows.row(2 * q + 1) = projector.row(6 * q + 1);
  }
  return -d * rows;
}

}  // namespace

Matrix3 rotation_exp(const Vector3& w) {
  const double t = w.norm();
  const Matrix3 s = spin(w);
  double a, b;  // sin(t)/t, (1 - cos t)/t^2
  if (t < 1e-4) {
    a = 1 - t * t / 6;
    b = 0.5 - t * t / 24;
  } else {
    a = std::sin(t) / t;
    b = (1 - std::cos(t)) / (t * t);
  }
  return Matrix3::Identity() + a * s + b * s * s;
}

Vector3 rotation_log(const Matrix3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

CorotationalTriangle corotational_triangle(const Vector3& p0, const Vector3& p1, const Vector3& p2, double thickness,
                                           const Isotropic& material) {
  CorotationalTriangle e;
  Corners2 xy;
  e.initial_frame = triangle_frame(p0, p1, p2, &xy);
  const Vector3 centre = (p0 + p1 + p2) / 3;
  for (int a = 0; a < 3; ++a) e.initial_offset.col(a) = (a == 0 ? p0 : a == 1 ? p1 : p2) - centre;
  e.initial_corner << p0, p1, p2;
  e.local_stiffness = shell_triangle_local_stiffness(xy, thickness, material);
  return e;
}

Vector18 corotational_response(const CorotationalTriangle& element, const std::array<Vector3, 3>& displacement,
                               const std::array<Matrix3, 3>& rotation, Matrix18* tangent) {
  const Vector3 shift = (displacement[0] + displacement[1] + displacement[2]) / 3;
  const Matrix3 frame = triangle_frame(element.initial_corner.col(0) + displacement[0],
                                       element.initial_corner.col(1) + displacement[1],
                                       element.initial_corner.col(2) + displacement[2], nullptr);
  const Matrix3 frame_change = frame - element.initial_frame;
  Matrix3 local;
  // Deformational translations and rotations in the current frame:
  // T (x_a - c) - T_0 (X_a - C) = (T - T_0)(X_a - C) + T (u_a - mean u).
  Vector18 deformation;
  std::array<Vector3, 3> theta;
  for (int a = 0; a < 3; ++a) {
    const Vector3 moved = frame * (displacement[a] - shift);
    deformation.segment<3>(6 * a) = frame_change * element.initial_offset.col(a) + moved;
    local.col(a) = frame * element.initial_offset.col(a) + moved;
    theta[a] = rotation_log(frame * rotation[a] * element.initial_frame.transpose());
    deformation.segment<3>(6 * a + 3) = theta[a];
  }
  const Vector18 f_local = element.local_stiffness * deformation;

  const Plane plane(local);
  const Matrix3x18 g = spin_fitter(plane);
  Matrix18x3 lever;  // S: translational rows -[x_a]x, rotational rows I
  for (int a = 0; a < 3; ++a) {
    lever.block<3, 3>(6 * a, 0) = -spin(local.col(a));
    lever.block<3, 3>(6 * a + 3, 0).setIdentity();
  }
  std::array<Matrix3, 3> h;  // H = diag(I, H_0, I, H_1, I, H_2)
  Vector18 f_hat = f_local;
  for (int a = 0; a < 3; ++a) {
    h[a] = inverse_jacobian(theta[a]);
    f_hat.segment<3>(6 * a + 3) = h[a].transpose() * f_local.segment<3>(6 * a + 3);
  }
  // P^T f_hat without forming P = I - S G - (the mean of the corner translations): f_hat less
  // G^T S^T f_hat, less the mean corner force from each corner's force.
  Vector18 f_projected = f_hat - g.transpose() * (lever.transpose() * f_hat);
  const Vector3 mean_force = (f_hat.segment<3>(0) + f_hat.segment<3>(6) + f_hat.segment<3>(12)) / 3;
  for (int a = 0; a < 3; ++a) f_projected.segment<3>(6 * a) -= mean_force;
  Vector18 force;
  for (int k = 0; k < 6; ++k) force.segment<3>(3 * k) = frame.transpose() * f_projected.segment<3>(3 * k);
  if (!tangent) return force;

  Matrix18 projector = Matrix18::Identity() - lever * g;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) projector.block<3, 3>(6 * a, 6 * b) -= Matrix3::Identity() / 3;

  // H P: P with the rotational rows of each corner turned by its H_a (H is I elsewhere).
  Matrix18 hp = projector;
  for (int a = 0; a < 3; ++a) hp.middleRows<3>(6 * a + 3) = h[a] * projector.middleRows<3>(6 * a + 3);
  // (H P)^T K_l (H P) by the two uncoupled 9x9 parts of K_l (membrane u v theta_z, bending
  // w theta_x theta_y), a third of the dense product's work.
  Matrix18 k_local;
  {
    static const int part_dof[2][3] = {{0, 1, 5}, {2, 3, 4}};
    Eigen::Matrix<double, 9, 18> rows, product;
    Eigen::Matrix<double, 9, 9> part;
    for (int q = 0; q < 2; ++q) {
      for (int i = 0; i < 9; ++i) {
        const int di = 6 * (i / 3) + part_dof[q][i % 3];
        rows.row(i) = hp.row(di);
        for (int j = 0; j < 9; ++j) part(i, j) = element.local_stiffness(di, 6 * (j / 3) + part_dof[q][j % 3]);
      }
      product.noalias() = part * rows;
      if (q == 0)
        k_local.noalias() = rows.transpose() * product;
      else
        k_local.noalias() += rows.transpose() * product;
    }
  }
  Matrix18x3 f_nm, f_n = Matrix18x3::Zero();
  for (int k = 0; k < 6; ++k) f_nm.block<3, 3>(3 * k, 0) = spin(f_projected.segment<3>(3 * k));
  for (int a = 0; a < 3; ++a) f_n.block<3, 3>(6 * a, 0) = spin(f_hat.segment<3>(6 * a));
  k_local.noalias() -= f_nm * g;                                  // K_GR: rotation of the frame
  k_local.noalias() -= g.transpose() * (f_n.transpose() * projector);  // K_GP: change of the lever
  k_local += fitter_geometric_stiffness(plane, lever.transpose() * f_hat, projector);
  // K_GM = P^T Lambda H P, Lambda nonzero only in the rotational blocks of the corners.
  for (int a = 0; a < 3; ++a) {
    const Matrix3x18 lambda_hp =
        moment_correction(theta[a], f_local.segment<3>(6 * a + 3)) * hp.middleRows<3>(6 * a + 3);
    k_local.noalias() += projector.middleRows<3>(6 * a + 3).transpose() * lambda_hp;
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      tangent->block<3, 3>(3 * i, 3 * j).noalias() = frame.transpose() * k_local.block<3, 3>(3 * i, 3 * j) * frame;
  return force;
}

}  // namespace tw::fem
