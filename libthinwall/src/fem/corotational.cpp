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

// The spin-fitter's nonzero entries: row 0 and 1 at the corners' w (columns 6a+2), row 2 at
// v_0 and v_1 (columns 1 and 7). The products below use them, not the 3x18 dense G.
constexpr int kFitterW[3] = {2, 8, 14};

// out -= x G for x (n x 3).
template <int N>
void subtract_times_fitter(const Eigen::Matrix<double, N, 3>& x, const Matrix3x18& g,
                           Eigen::Matrix<double, N, 18>& out) {
  for (int c : kFitterW) out.col(c) -= x.col(0) * g(0, c) + x.col(1) * g(1, c);
  out.col(1) -= x.col(2) * g(2, 1);
  out.col(7) -= x.col(2) * g(2, 7);
}

// out -= G^T y for y (3 x 18).
void subtract_fitter_transpose_times(const Matrix3x18& y, const Matrix3x18& g, Matrix18& out) {
  for (int c : kFitterW) out.row(c) -= g(0, c) * y.row(0) + g(1, c) * y.row(1);
  out.row(1) -= g(2, 1) * y.row(2);
  out.row(7) -= g(2, 7) * y.row(2);
}

// S^T y for the spin lever S (translational rows -[x_a]x, rotational rows I) and y (18 x m).
template <int M>
Eigen::Matrix<double, 3, M> lever_transpose_times(const Matrix3& local, const Eigen::Matrix<double, 18, M>& y) {
  Eigen::Matrix<double, 3, M> out = Eigen::Matrix<double, 3, M>::Zero();
  for (int a = 0; a < 3; ++a)
    out.noalias() += spin(local.col(a)).lazyProduct(y.template middleRows<3>(6 * a)) + y.template middleRows<3>(6 * a + 3);
  return out;
}

// K_GG = -d(G^T m)/d(corner coordinates) P_t, added to k: the change of the spin-fitter with the
// geometry (d has nonzero rows only at the fitter's nonzero columns).
void add_fitter_geometric_stiffness(const Plane& p, const Vector3& m, const Matrix18& projector, Matrix18& k) {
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
  for (int r : {1, 7, 2, 8, 14}) k.row(r).noalias() -= d.row(r).lazyProduct(rows);
}

// What the tangent of corotational_response needs from its force computation.
struct TangentInputs {
  const Matrix18& local_stiffness;
  const Matrix3& frame;  // rows e1 e2 e3 of the current triangle
  const Matrix3& local;  // column a: corner a less the centroid, current frame
  const Plane& plane;
  const Matrix3x18& g;   // spin-fitter
  const std::array<Matrix3, 3>& h;      // inverse rotation Jacobians of the corners
  const std::array<Vector3, 3>& theta;  // deformational rotations
  const Vector18& f_local;              // K_l times the deformation
  const Vector18& f_hat;                // f_local with the moments turned by H^T
  const Vector18& f_projected;          // P^T f_hat
};

// x -= x M for the mean of the corner translations M (I/3 in every translational 3x3 block).
template <int N>
void subtract_mean_translation_columns(Eigen::Matrix<double, N, 18>& x) {
  const Eigen::Matrix<double, N, 3> mean = (x.template middleCols<3>(0) + x.template middleCols<3>(6) + x.template middleCols<3>(12)) / 3;
  for (int a = 0; a < 3; ++a) x.template middleCols<3>(6 * a) -= mean;
}

// The consistent tangent (global) T^T (P^T H^T K_l H P + K_GR + K_GP + K_GG + K_GM) T. Every
// product with the projector P = I - S G - M goes through its factors (S the 18x3 spin lever, G
// the spin-fitter with 8 nonzeros, M the mean of the corner translations), about a quarter of
// the dense products' work.
Matrix18 corotational_tangent(const TangentInputs& in) {
  Matrix18 projector = Matrix18::Identity();  // P, for the rows K_GG and K_GM need
  {
    Matrix18x3 lever;  // S: translational rows -[x_a]x, rotational rows I
    for (int a = 0; a < 3; ++a) {
      lever.block<3, 3>(6 * a, 0) = -spin(in.local.col(a));
      lever.block<3, 3>(6 * a + 3, 0).setIdentity();
    }
    subtract_times_fitter<18>(lever, in.g, projector);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) projector.block<3, 3>(6 * a, 6 * b) -= Matrix3::Identity() / 3;
  }
  // A = H^T K_l H (H = diag(I, H_0, I, H_1, I, H_2)), then A P = A - (A S) G - A M and
  // P^T (A P) = A P - G^T (S^T A P) - M (A P).
  Matrix18 k = in.local_stiffness;
  for (int a = 0; a < 3; ++a) {
    const Matrix18x3 column = k.middleCols<3>(6 * a + 3).lazyProduct(in.h[a]);
    k.middleCols<3>(6 * a + 3) = column;
  }
  for (int a = 0; a < 3; ++a) {
    const Matrix3x18 row = in.h[a].transpose().lazyProduct(k.middleRows<3>(6 * a + 3));
    k.middleRows<3>(6 * a + 3) = row;
  }
  {
    const Matrix18x3 a_lever = lever_transpose_times<18>(in.local, Matrix18(k.transpose())).transpose();  // A S (A symmetric)
    subtract_mean_translation_columns<18>(k);
    subtract_times_fitter<18>(a_lever, in.g, k);
    const Matrix3x18 lever_ap = lever_transpose_times<18>(in.local, k);  // S^T A P
    Matrix18 kt = k.transpose();
    subtract_mean_translation_columns<18>(kt);  // (M A P)^T = (A P)^T M
    k = kt.transpose();
    subtract_fitter_transpose_times(lever_ap, in.g, k);
  }
  // K_GR = -F_nm G: the rotation of the frame.
  Matrix18x3 f_nm, f_n = Matrix18x3::Zero();
  for (int q = 0; q < 6; ++q) f_nm.block<3, 3>(3 * q, 0) = spin(in.f_projected.segment<3>(3 * q));
  subtract_times_fitter<18>(f_nm, in.g, k);
  // K_GP = -G^T (F_n^T P): the change of the lever.
  for (int a = 0; a < 3; ++a) f_n.block<3, 3>(6 * a, 0) = spin(in.f_hat.segment<3>(6 * a));
  {
    Matrix3x18 fn_p = f_n.transpose();
    subtract_mean_translation_columns<3>(fn_p);  // before the fitter's part, which changes translational columns
    subtract_times_fitter<3>(Matrix3(lever_transpose_times<3>(in.local, f_n).transpose()), in.g, fn_p);
    subtract_fitter_transpose_times(fn_p, in.g, k);
  }
  add_fitter_geometric_stiffness(in.plane, lever_transpose_times<1>(in.local, in.f_hat), projector, k);
  // K_GM = P^T Lambda H P, Lambda nonzero only in the rotational blocks; the rotational rows of P
  // are E_a^T - G (E_a: the identity at corner a's rotations).
  for (int a = 0; a < 3; ++a) {
    const Matrix3 lambda_h = moment_correction(in.theta[a], in.f_local.segment<3>(6 * a + 3)).lazyProduct(in.h[a]);
    const Matrix3x18 y = lambda_h.lazyProduct(projector.middleRows<3>(6 * a + 3));
    k.middleRows<3>(6 * a + 3) += y;
    subtract_fitter_transpose_times(y, in.g, k);
  }
  Matrix18 out;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      out.block<3, 3>(3 * i, 3 * j).noalias() = in.frame.transpose() * k.block<3, 3>(3 * i, 3 * j) * in.frame;
  return out;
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

  *tangent = corotational_tangent({element.local_stiffness, frame, local, plane, g, h, theta, f_local, f_hat, f_projected});
  return force;
}

}  // namespace tw::fem
