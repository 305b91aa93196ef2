// Geometrically nonlinear shell benchmarks of Sze, Liu & Lo (2004), "Popular benchmark problems
// for geometric nonlinear analysis of shells", Finite Elements in Analysis and Design 40,
// 1551-1569, with the EICR shell (fem/corotational.hpp) and the path follower
// (fem/path_following.hpp). Each test states the reference and its tolerance.
#include <array>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "fem/path_following.hpp"
#include "sparse_fixtures.hpp"
#include "shell_benchmarks.hpp"

namespace {

using tw::fem::PathControl;
using tw::fem::PathOptions;
using tw::fem::PathResult;

// A flat nx x ny strip [0, length] x [0, width], cells split along a diagonal.
tw_bench::ShellProblem strip(int nx, int ny, double length, double width) {
  tw_bench::ShellProblem p;
  p.n = nx;
  const int cols = nx + 1;
  p.vertices.resize(cols * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) p.vertices.row(j * cols + i) << length * i / nx, width * j / ny, 0;
  p.faces.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * cols + i;
      p.faces.row(f++) << a, a + 1, a + cols + 1;
      p.faces.row(f++) << a, a + cols + 1, a + cols;
    }
  p.fixed.assign(6 * p.vertices.rows(), 0);
  p.load.assign(6 * p.vertices.rows(), 0.0);
  return p;
}

struct Solved {
  PathResult path;
  std::unique_ptr<tw::fem::NonlinearShell> shell;
};

Solved follow(const tw_bench::ShellProblem& p, const PathOptions& o) {
  Solved s;
  const int32_t nv = static_cast<int32_t>(p.vertices.rows());
  s.shell = std::make_unique<tw::fem::NonlinearShell>(p.vertices, p.faces, std::vector<double>(nv, p.thickness),
                                                       p.material, tw::fem::number_dofs(nv, p.fixed), 0);
  s.path = tw::fem::follow_path(*s.shell, tw::fem::reduce_load(s.shell->dofs(), p.load), o);
  for (const std::string& note : s.path.notes) std::printf("  note: %s\n", note.c_str());
  return s;
}

TEST(NonlinearValidation, CantileverEndMoment16x1TipWithin2PercentOfLengthOfTheElastica_validation) {
  // Sze §3.2, Table 3a: L 12, b 1, h 0.1, E 1.2e6, nu 0, M_max = 2 pi E I / L.
  const double length = 12, width = 1, h = 0.1, e = 1.2e6;
  tw_bench::ShellProblem p = strip(16, 1, length, width);
  p.thickness = h;
  p.material = {e, 0.0};
  const double m_max = 2 * M_PI * e * (width * h * h * h / 12) / length;
  for (int v = 0; v < p.vertices.rows(); ++v) {
    if (p.vertices(v, 0) == 0)
      for (int d = 0; d < 6; ++d) p.fixed[6 * v + d] = 1;
    if (p.vertices(v, 0) == length) p.load[6 * v + 4] = -m_max / 2;  // about -y: the tip curls up
  }
  PathOptions o;
  o.control = PathControl::load;
  o.first_increment = 0.05;
  o.stations = {0.25, 0.5, 1.0};
  o.max_growth = 1.0;
  o.max_steps = 200;
  o.desired_iterations = 6;
  o.tolerance = 1e-5;  // residual relative to the end moment; far below the 2 % of L checked
  const Solved s = follow(p, o);
  std::printf("  %zu points, %d factorizations, %d cut-backs\n", s.path.points.size(), s.path.factorizations,
              s.path.cutbacks);
  ASSERT_TRUE(s.path.completed);
  const int tip = 16;  // (L, 0)
  struct Row { double load, minus_u, w; };
  const Row table[] = {{0.25, 4.361, 7.639}, {0.5, 12.000, 7.639}, {1.0, 12.000, 0.000}};
  for (const Row& row : table) {
    const tw::fem::PathPoint* at = nullptr;
    for (const auto& point : s.path.points)
      if (std::abs(point.load - row.load) < 1e-9) at = &point;
    ASSERT_NE(at, nullptr) << "no point at M/M_max " << row.load;
    const double minus_u = -at->state.displacement[tip].x(), w = at->state.displacement[tip].z();
    std::printf("  M/M_max %.2f: -U %.4f (ref %.3f), W %.4f (ref %.3f)\n", row.load, minus_u, row.minus_u, w, row.w);
    EXPECT_NEAR(minus_u, row.minus_u, 0.02 * length);
    EXPECT_NEAR(w, row.w, 0.02 * length);
  }
}

TEST(NonlinearValidation, HingedRoof24x24ArcLengthPassesBothLimitPointsWithin3Percent_validation) {
  // Upper limit P/P_max 0.7421 at -W_C 11.293, lower limit 0.1729 at -W_C 19.852 (P_max 3000).
  int32_t centre = 0;
  const tw_bench::ShellProblem p = tw_bench::hinged_roof(24, centre);
  PathOptions o;
  o.control = PathControl::arc_length;
  o.first_increment = 0.05;
  o.max_growth = 1.5;
  o.max_steps = 200;
  o.final_load = 1.0;
  o.max_measure = 28;
  o.measure = [centre](const tw::fem::ShellState& s) { return -s.displacement[centre].z(); };
  const Solved s = follow(p, o);
  const auto& pts = s.path.points;
  size_t top = 0;
  for (size_t i = 0; i < pts.size() && pts[i].measure < 15; ++i)
    if (pts[i].load > pts[top].load) top = i;
  size_t bottom = top;
  for (size_t i = top; i < pts.size() && pts[i].measure < 25; ++i)
    if (pts[i].load < pts[bottom].load) bottom = i;
  std::printf("  %zu points, %d factorizations, %d cut-backs\n", pts.size(), s.path.factorizations, s.path.cutbacks);
  std::printf("  upper limit: load %.4f at -W_C %.3f (ref 0.7421, 11.293); critical point %s at %.4f, %.3f\n",
              pts[top].load, pts[top].measure, s.path.critical == tw::fem::CriticalKind::limit ? "limit" : "other",
              s.path.critical_load, s.path.critical_measure);
  std::printf("  lower limit: load %.4f at -W_C %.3f (ref 0.1729, 19.852); end load %.4f at %.3f\n",
              pts[bottom].load, pts[bottom].measure, pts.back().load, pts.back().measure);
  EXPECT_EQ(s.path.critical, tw::fem::CriticalKind::limit);
  EXPECT_NEAR(s.path.critical_load, 0.7421, 0.03 * 0.7421);
  EXPECT_NEAR(pts[bottom].load, 0.1729, 0.03 * 0.1729);
  EXPECT_GT(pts.back().measure, 25.0) << "the path must pass the lower limit and stiffen again";
  EXPECT_GT(pts.back().load, pts[bottom].load);
}

TEST(NonlinearValidation, Hemisphere18DegreeHole16x16AtPmaxWithin4Percent_validation) {
  // Sze §3.4, Table 5a: R 10, h 0.04, E 6.825e7, nu 0.3, alternating radial point forces with
  // P_max = 400; at P_max V_A = 4.067 (A pulled out along +y) and -U_B = 8.178 (B pushed in
  // along -x). Quarter model (the symmetry planes of tw_bench::pinched_hemisphere); each load
  // point lies on a symmetry plane, so the quarter carries half of it: P/2 at A and at B.
  const int n = 16;
  tw_bench::ShellProblem p = tw_bench::pinched_hemisphere(n);
  const double p_max = 400;
  std::fill(p.load.begin(), p.load.end(), 0.0);
  const int32_t b = p.at(0, 0), a = p.at(0, n);
  p.force(0, 0, {-p_max / 2, 0, 0});
  p.force(0, n, {0, p_max / 2, 0});
  PathOptions o;
  o.control = PathControl::load;
  o.first_increment = 0.01;
  o.stations = {0.25, 0.5, 1.0};
  o.max_growth = 10.0;
  o.max_steps = 300;
  o.desired_iterations = 6;
  o.tolerance = 1e-6;
  const Solved s = follow(p, o);
  std::printf("  %zu points, %d factorizations, %d cut-backs\n", s.path.points.size(), s.path.factorizations,
              s.path.cutbacks);
  ASSERT_TRUE(s.path.completed);
  for (const auto& point : s.path.points)
    if (point.load == 0.25 || point.load == 0.5 || point.load == 1.0)
      std::printf("  P/P_max %.2f: V_A %.4f, -U_B %.4f\n", point.load, point.state.displacement[a].y(),
                  -point.state.displacement[b].x());
  const tw::fem::ShellState& end = s.path.points.back().state;
  std::printf("  at P_max: V_A %.4f (ref 4.067), -U_B %.4f (ref 8.178)\n", end.displacement[a].y(),
              -end.displacement[b].x());
  EXPECT_NEAR(end.displacement[a].y(), 4.067, 0.04 * 4.067);
  EXPECT_NEAR(-end.displacement[b].x(), 8.178, 0.04 * 8.178);
}

// Tip angle and tip position (x, w) of the inextensible elastica EI theta'' = -F cos(theta - beta)
// clamped at s = 0 and loaded at s = L by a force F normal to the direction beta (beta = 0: a
// dead force along +w; beta = theta_tip: a follower force normal to the tip), by RK4 on
// (theta, theta') from the tip, theta(L) = tip, theta'(L) = 0, the tip angle found by bisection.
struct Elastica { double tip_angle, x, w; };
Elastica elastica_tip(double force, double ei, double length, bool follower) {
  const int steps = 4000;
  const double h = length / steps;
  auto shoot = [&](double tip, Elastica& e) {  // theta(0) for a tip angle
    const double beta = follower ? tip : 0.0;
    auto rhs = [&](double th, double dth) { return std::array<double, 2>{dth, -force / ei * std::cos(th - beta)}; };
    double th = tip, dth = 0, x = 0, w = 0;
    for (int i = 0; i < steps; ++i) {  // backwards in s: d/d(-s)
      x += h * std::cos(th);  // midpoint-free quadrature is fine at 4000 steps
      w += h * std::sin(th);
      const auto k1 = rhs(th, dth);
      const auto k2 = rhs(th - h / 2 * k1[0], dth - h / 2 * k1[1]);
      const auto k3 = rhs(th - h / 2 * k2[0], dth - h / 2 * k2[1]);
      const auto k4 = rhs(th - h * k3[0], dth - h * k3[1]);
      th -= h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      dth -= h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
    e = {tip, x, w};
    return th;
  };
  double lo = 0, hi = 3.0;  // theta(0) rises with the tip angle on this bracket
  Elastica e{};
  for (int i = 0; i < 100; ++i) {
    const double mid = (lo + hi) / 2;
    (shoot(mid, e) > 0 ? hi : lo) = mid;
  }
  shoot((lo + hi) / 2, e);
  return e;
}

TEST(NonlinearValidation, CantileverFollowerTipForce16x1TipWithin2PercentOfLengthOfTheElastica_validation) {
  // A follower force (normal to the tip, the path's follower_load) against the same force held
  // in its first direction, on the strip of Sze §3.2 (L 12, b 1, h 0.1, E 1.2e6, nu 0) at
  // F L^2 / EI = 3; references: the elastica of each load (elastica_tip, RK4). Tolerance 2 % of L.
  const double length = 12, width = 1, h = 0.1, e = 1.2e6, ei = e * width * h * h * h / 12;
  const double force = 3 * ei / (length * length);
  for (bool follower : {false, true}) {
    tw_bench::ShellProblem p = strip(16, 1, length, width);
    p.thickness = h;
    p.material = {e, 0.0};
    std::vector<int32_t> tip;
    for (int v = 0; v < p.vertices.rows(); ++v) {
      if (p.vertices(v, 0) == 0)
        for (int d = 0; d < 6; ++d) p.fixed[6 * v + d] = 1;
      if (p.vertices(v, 0) == length) {
        tip.push_back(v);
        p.load[6 * v + 2] = force / 2;
      }
    }
    PathOptions o;
    o.control = PathControl::load;
    o.first_increment = 0.1;
    o.stations = {1.0};
    o.max_growth = 1.0;
    o.max_steps = 100;
    o.max_iterations = 40;  // the follower's load stiffness is not in the tangent: linear convergence
    o.tolerance = 1e-6;
    tw::fem::NonlinearShell* shell = nullptr;
    if (follower)
      o.follower_load = [&](const tw::fem::ShellState& s) {
        std::vector<double> full(6 * s.displacement.size(), 0.0);
        for (int32_t v : tip) {
          const Eigen::Vector3d f = s.rotation[v] * Eigen::Vector3d(0, 0, force / 2);
          for (int d = 0; d < 3; ++d) full[6 * v + d] = f[d];
        }
        return tw::fem::reduce_load(shell->dofs(), full);
      };
    Solved s;
    const int32_t nv = static_cast<int32_t>(p.vertices.rows());
    s.shell = std::make_unique<tw::fem::NonlinearShell>(p.vertices, p.faces, std::vector<double>(nv, p.thickness),
                                                         p.material, tw::fem::number_dofs(nv, p.fixed), 0);
    shell = s.shell.get();
    s.path = tw::fem::follow_path(*s.shell, tw::fem::reduce_load(s.shell->dofs(), p.load), o);
    for (const std::string& note : s.path.notes) std::printf("  note: %s\n", note.c_str());
    ASSERT_TRUE(s.path.completed);
    const Elastica ref = elastica_tip(force, ei, length, follower);
    const Eigen::Vector3d u = s.path.points.back().state.displacement[tip[0]];
    std::printf("  %s force: tip -U %.4f (elastica %.4f), W %.4f (elastica %.4f), tip angle %.4f rad; %zu points, "
                "%d factorizations\n", follower ? "follower" : "dead", -u.x(), length - ref.x, u.z(), ref.w,
                ref.tip_angle, s.path.points.size(), s.path.factorizations);
    EXPECT_NEAR(-u.x(), length - ref.x, 0.02 * length);
    EXPECT_NEAR(u.z(), ref.w, 0.02 * length);
  }
}

}  // namespace

TEST(NonlinearValidation, RoofTangentPastItsLimitPointHasTheInertiaOfItsEigenvaluesAndOfCholmodLdlt_validation) {
  // The supernodal LDL^T's negative pivots on real shell tangents (an 8x8 hinged roof past its
  // upper limit point) equal the count of negative eigenvalues (dense) and CHOLMOD's simplicial.
  int32_t centre = 0;
  const tw_bench::ShellProblem p = tw_bench::hinged_roof(8, centre);
  PathOptions o;
  o.control = PathControl::arc_length;
  o.max_steps = 60;
  o.max_measure = 22;
  o.measure = [centre](const tw::fem::ShellState& s) { return -s.displacement[centre].z(); };
  const Solved s = follow(p, o);
  int compared = 0;
  for (const auto& point : s.path.points) {
    if (point.negative_pivots <= 0) continue;
    tw::fem::LowerCsc tangent;
    s.shell->evaluate(point.state, &tangent);
    tw::fem::SparseCholesky ldlt(tangent, tw::fem::SparseCholesky::AnalysisOnly{});
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(tangent.n, tangent.n);
    for (int32_t j = 0; j < tangent.n; ++j)
      for (int64_t k = tangent.colptr[j]; k < tangent.colptr[j + 1]; ++k)
        dense(tangent.rowind[k], j) = dense(j, tangent.rowind[k]) = tangent.values[k];
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues();
    const int negative = static_cast<int>((eig.array() < 0).count());
    EXPECT_EQ(ldlt.refactor_indefinite(tangent, 2), negative) << "at load " << point.load;
    EXPECT_EQ(tw_test::cholmod_simplicial_negative_pivots(tangent), negative) << "at load " << point.load;
    EXPECT_EQ(point.negative_pivots, negative) << "at load " << point.load;
    ++compared;
  }
  std::printf("  %d tangents past the limit point compared\n", compared);
  EXPECT_GT(compared, 0) << "the path must pass the roof's limit point";
}
