// Consistency of the EICR corotational shell triangle (fem/corotational.hpp) and of the nonlinear
// shell built on it: tangent against central differences of the internal force on random states,
// zero internal force under a rigid rotation, and the linear element at the undeformed state.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "fem/assembly.hpp"
#include "fem/corotational.hpp"
#include "fem/nonlinear_shell.hpp"
#include "shell_benchmarks.hpp"

namespace {

using tw::fem::Matrix18;
using tw::fem::Vector18;

struct RandomState {
  std::array<Eigen::Vector3d, 3> position;  // corner displacements
  std::array<Eigen::Matrix3d, 3> rotation;
};

// A random triangle of size ~1 and a random deformed state: translations up to `shift`, nodal
// rotations up to `angle` radians, on top of a random rigid rotation.
RandomState random_state(std::mt19937& rng, tw::fem::CorotationalTriangle& element, double shift, double angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  auto vec = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  const Eigen::Vector3d p0 = vec(), p1 = p0 + Eigen::Vector3d(1, 0.1 * u(rng), 0.2 * u(rng)),
                        p2 = p0 + Eigen::Vector3d(0.3 + 0.2 * u(rng), 0.9, 0.2 * u(rng));
  element = tw::fem::corotational_triangle(p0, p1, p2, 0.05, {2e5, 0.3});
  const Eigen::Matrix3d rigid = tw::fem::rotation_exp(vec());
  RandomState s;
  const Eigen::Vector3d p[3] = {p0, p1, p2};
  for (int a = 0; a < 3; ++a) {
    s.position[a] = rigid * (p[a] + shift * vec()) - p[a];  // displacement
    s.rotation[a] = rigid * tw::fem::rotation_exp(angle * vec().normalized());
  }
  return s;
}

TEST(Corotational, TangentMatchesCentralDifferencesOfInternalForceOnRandomStatesTo1e6) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    tw::fem::CorotationalTriangle element;
    const RandomState s = random_state(rng, element, 0.05, 0.4);
    Matrix18 k;
    tw::fem::corotational_response(element, s.position, s.rotation, &k);
    Matrix18 fd;
    const double h = 1e-6;
    for (int j = 0; j < 18; ++j) {
      const int node = j / 6, dof = j % 6;
      RandomState plus = s, minus = s;
      if (dof < 3) {
        plus.position[node][dof] += h;
        minus.position[node][dof] -= h;
      } else {
        plus.rotation[node] = tw::fem::rotation_exp(h * Eigen::Vector3d::Unit(dof - 3)) * s.rotation[node];
        minus.rotation[node] = tw::fem::rotation_exp(-h * Eigen::Vector3d::Unit(dof - 3)) * s.rotation[node];
      }
      fd.col(j) = (tw::fem::corotational_response(element, plus.position, plus.rotation, nullptr) -
                   tw::fem::corotational_response(element, minus.position, minus.rotation, nullptr)) /
                  (2 * h);
    }
    const double scale = k.cwiseAbs().maxCoeff();
    EXPECT_LT((k - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial << "\nK - FD:\n" << (k - fd) / scale;
  }
}

TEST(Corotational, RigidRotationBy90DegreesOfAWholeModelGivesZeroInternalForceTo1e10) {
  // A cylindrical panel, turned by 90 degrees about a skew axis: every translation and rotation.
  tw_bench::ShellProblem p = tw_bench::grid(6, [](double s, double t) {
    return Eigen::Vector3d(std::sin(s), std::cos(s) - 1, 2 * t);
  });
  const int32_t nv = static_cast<int32_t>(p.vertices.rows());
  const std::vector<double> thickness(nv, 0.01);
  const tw::fem::NonlinearShell shell(p.vertices, p.faces, thickness, {1e7, 0.3}, tw::fem::number_dofs(nv, {}), 1);
  tw::fem::ShellState state = shell.initial_state();
  const Eigen::Matrix3d q = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int32_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d x = p.vertices.row(v).transpose();
    state.displacement[v] = q * x - x;
    state.rotation[v] = q;
  }
  tw::fem::LowerCsc k;
  const Eigen::VectorXd f = shell.evaluate(state, &k);
  const double scale = Eigen::Map<const Eigen::VectorXd>(k.values.data(), k.values.size()).cwiseAbs().maxCoeff();
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-10 * scale) << "max |f| " << f.cwiseAbs().maxCoeff() << ", max |K| " << scale;
}

TEST(Corotational, TangentAtTheUndeformedStateIsTheLinearStiffnessTo1e12) {
  tw_bench::ShellProblem p = tw_bench::scordelis_lo(4);
  const int32_t nv = static_cast<int32_t>(p.vertices.rows());
  const std::vector<double> thickness(nv, p.thickness);
  const tw::fem::DofNumbering dofs = tw::fem::number_dofs(nv, p.fixed);
  const tw::fem::NonlinearShell shell(p.vertices, p.faces, thickness, p.material, dofs, 1);
  tw::fem::LowerCsc nonlinear;
  const Eigen::VectorXd f = shell.evaluate(shell.initial_state(), &nonlinear);
  const tw::fem::LowerCsc linear = tw::fem::assemble_stiffness(p.vertices, p.faces, thickness, p.material, dofs);
  ASSERT_EQ(linear.values.size(), nonlinear.values.size());
  double scale = 0, diff = 0;
  for (size_t i = 0; i < linear.values.size(); ++i) {
    scale = std::max(scale, std::abs(linear.values[i]));
    diff = std::max(diff, std::abs(linear.values[i] - nonlinear.values[i]));
  }
  EXPECT_LT(diff, 1e-12 * scale);
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-12 * scale);
}

}  // namespace
