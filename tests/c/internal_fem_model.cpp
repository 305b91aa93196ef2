// Assembly into compressed columns against a dense sum of element matrices, and the model's
// solves against independent dense solves (base clamp; free fixture by a bordered system).
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "fem/assembly.hpp"
#include "fem/model.hpp"
#include "mesh/primitives.hpp"
#include "mesh/build.hpp"

namespace {

// A closed capped cylinder (radius 0.03 m, height 0.08 m) as a cleaned tw::Mesh.
tw::MeshPtr small_bottle(int around = 12, int rings = 6) {
  return tw::capped_cylinder(0.03, 0.08, around, rings, "<small bottle>");
}

Eigen::MatrixXd dense(const tw::fem::LowerCsc& k) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(k.n, k.n);
  for (int c = 0; c < k.n; ++c)
    for (int64_t at = k.colptr[c]; at < k.colptr[c + 1]; ++at) {
      EXPECT_GE(k.rowind[at], c) << "upper-triangle entry in column " << c;
      if (at > k.colptr[c]) EXPECT_GT(k.rowind[at], k.rowind[at - 1]) << "unsorted rows in column " << c;
      d(k.rowind[at], c) = d(c, k.rowind[at]) = k.values[at];
    }
  return d;
}

TEST(ShellAssembly, CompressedColumnsEqualTheDenseSumWithEliminatedAndPinnedDofsOnAnyThreadCount) {
  const tw::MeshPtr mesh = small_bottle();
  const int32_t nv = mesh->vertex_count();
  const tw::fem::Isotropic material{2.7e9, 0.38};
  std::vector<double> thickness(nv);
  for (int32_t v = 0; v < nv; ++v) thickness[v] = 3e-4 * (1 + 0.5 * std::sin(v));
  std::vector<char> fixed(6 * nv, 0);
  std::mt19937 random(7);
  for (auto& f : fixed) f = random() % 7 == 0;
  tw::fem::DofNumbering dofs = tw::fem::number_dofs(nv, fixed);
  dofs.pinned.assign(6 * nv, 0);
  dofs.pinned[6 * 5 + 1] = !fixed[6 * 5 + 1];
  dofs.pinned[6 * 40 + 2] = !fixed[6 * 40 + 2];

  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(dofs.count, dofs.count);
  for (int32_t f = 0; f < mesh->face_count(); ++f) {
    const int32_t c[3] = {mesh->faces(f, 0), mesh->faces(f, 1), mesh->faces(f, 2)};
    const tw::fem::Matrix18 ke = tw::fem::shell_triangle_stiffness(
        mesh->vertices.row(c[0]).transpose(), mesh->vertices.row(c[1]).transpose(),
        mesh->vertices.row(c[2]).transpose(), (thickness[c[0]] + thickness[c[1]] + thickness[c[2]]) / 3, material);
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) {
        const size_t di = 6 * c[i / 6] + i % 6, dj = 6 * c[j / 6] + j % 6;
        if (dofs.equation[di] < 0 || dofs.equation[dj] < 0 || dofs.pinned[di] || dofs.pinned[dj]) continue;
        expected(dofs.equation[di], dofs.equation[dj]) += ke(i, j);
      }
  }
  for (size_t d = 0; d < dofs.pinned.size(); ++d)
    if (dofs.pinned[d]) expected(dofs.equation[d], dofs.equation[d]) = 1.0;

  const tw::fem::LowerCsc one = tw::fem::assemble_stiffness(mesh->vertices, mesh->faces, thickness, material, dofs, 1.0, 1);
  const tw::fem::LowerCsc two = tw::fem::assemble_stiffness(mesh->vertices, mesh->faces, thickness, material, dofs, 1.0, 2);
  const double error = (dense(one) - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-14) << "compressed assembly differs from the dense sum by " << error;
  EXPECT_EQ(one.rowind, two.rowind);
  EXPECT_EQ(one.values, two.values) << "one and two threads must accumulate in the same order";
}

TEST(ShellModel, BaseFixtureSolveMatchesADenseSolveAndPartnersLieInTheFactorPattern) {
  const tw::MeshPtr mesh = small_bottle();
  tw::fem::ModelOptions o;
  const tw::fem::ModelPtr model = tw::fem::build_model(mesh, o, nullptr, nullptr);
  const int32_t nv = mesh->vertex_count();
  int pairs = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const int32_t p = model->partner[v];
    if (p < 0 || model->dof_start[v] < 0 || model->dof_start[p] < 0) continue;
    ++pairs;
    EXPECT_TRUE(model->factor->in_pattern(std::max(model->dof_start[v], model->dof_start[p]),
                                          std::min(model->dof_start[v], model->dof_start[p])))
        << "vertex " << v << " and its partner " << p;
  }
  EXPECT_GT(pairs, nv / 2);

  std::vector<char> fixed(6 * nv, 0);
  for (int32_t v = 0; v < nv; ++v)
    if (model->clamped[v]) std::fill_n(fixed.begin() + 6 * v, 6, 1);
  const tw::fem::DofNumbering dofs = tw::fem::number_dofs(nv, fixed);
  const Eigen::MatrixXd k = dense(tw::fem::assemble_stiffness(mesh->vertices, mesh->faces, model->thickness,
                                                              {2.7e9, 0.38}, dofs));
  const std::vector<int32_t> ids = {30, 41, 77};
  const std::vector<double> forces = {1, -2, 0.5, 0, 1, 3, -1, -1, 2};
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dofs.count);
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) rhs[dofs.equation[6 * ids[c] + a]] += forces[3 * c + a];
  const Eigen::VectorXd u = k.ldlt().solve(rhs);
  const std::vector<double> got = tw::fem::solve_contacts(*model, ids, forces);
  double worst = 0, scale = 0;
  for (int32_t v = 0; v < nv; ++v)
    for (int a = 0; a < 3; ++a) {
      const double want = dofs.equation[6 * v + a] >= 0 ? u[dofs.equation[6 * v + a]] : 0.0;
      worst = std::max(worst, std::fabs(got[3 * v + a] - want));
      scale = std::max(scale, std::fabs(want));
    }
  EXPECT_LT(worst, 1e-9 * scale) << "model solve vs dense solve: " << worst << " of " << scale;
}

TEST(ShellModel, FreeFixtureEqualsTheMassOrthogonalSolutionOfTheBorderedSystem) {
  // Inertia relief: K u + M R lambda = P^T f, R^T M u = 0, solved densely on the unsupported K.
  const tw::MeshPtr mesh = small_bottle();
  tw::fem::ModelOptions o;
  o.fixture = tw::fem::kFixtureFree;
  const tw::fem::ModelPtr model = tw::fem::build_model(mesh, o, nullptr, nullptr);
  const int32_t nv = mesh->vertex_count(), n = 6 * nv;
  const Eigen::MatrixXd k = dense(tw::fem::assemble_stiffness(mesh->vertices, mesh->faces, model->thickness,
                                                              {2.7e9, 0.38}, tw::fem::number_dofs(nv, {})));
  Eigen::MatrixXd mr = Eigen::MatrixXd::Zero(n, 6);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double total = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const double m = mesh->areas[v] * model->thickness[v];
    centre += m * mesh->vertices.row(v).transpose();
    total += m;
  }
  centre /= total;
  for (int32_t v = 0; v < nv; ++v) {
    const double m = mesh->areas[v] * model->thickness[v];
    const Eigen::Vector3d d = mesh->vertices.row(v).transpose() - centre;
    Eigen::Matrix<double, 3, 6> rows;
    rows << 1, 0, 0, 0, d.z(), -d.y(), 0, 1, 0, -d.z(), 0, d.x(), 0, 0, 1, d.y(), -d.x(), 0;
    mr.middleRows<3>(6 * v) = m * rows;
  }
  const std::vector<int32_t> ids = {30, 41, 77};
  const std::vector<double> forces = {1, -2, 0.5, 0, 1, 3, -1, -1, 2};  // not self-equilibrated
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) f[6 * ids[c] + a] += forces[3 * c + a];
  // R^T f with rotational rows [0, I]: the resultant force and moment about the centre.
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, 6);
  for (int32_t v = 0; v < nv; ++v) {
    const double m = mesh->areas[v] * model->thickness[v];
    r.block<3, 6>(6 * v, 0) = mr.middleRows<3>(6 * v) / m;
    r.block<3, 3>(6 * v + 3, 3).setIdentity();
  }
  const Eigen::MatrixXd a = r.transpose() * mr;
  const Eigen::VectorXd balanced = f - mr * a.ldlt().solve(r.transpose() * f);
  // The constraint rows scaled to the stiffness (lambda = 0 anyway), for a well-conditioned solve.
  const double scale_rows = k.diagonal().cwiseAbs().maxCoeff() / mr.cwiseAbs().maxCoeff();
  Eigen::MatrixXd bordered = Eigen::MatrixXd::Zero(n + 6, n + 6);
  bordered.topLeftCorner(n, n) = k;
  bordered.topRightCorner(n, 6) = scale_rows * mr;
  bordered.bottomLeftCorner(6, n) = scale_rows * mr.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 6);
  rhs.head(n) = balanced;
  const Eigen::VectorXd u = bordered.fullPivLu().solve(rhs);
  const std::vector<double> got = tw::fem::solve_contacts(*model, ids, forces);
  double worst = 0, scale = 0;
  for (int32_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::fabs(got[3 * v + c] - u[6 * v + c]));
      scale = std::max(scale, std::fabs(u[6 * v + c]));
    }
  EXPECT_LT(worst, 1e-7 * scale) << "free fixture vs bordered solve: " << worst << " of " << scale;
}

}  // namespace
