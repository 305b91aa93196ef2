// Thread-count independence of the nonlinear shell (fem/nonlinear_shell.hpp) and the path
// follower (fem/path_following.hpp): elements run on several threads and their forces, tangents
// and products are gathered per vertex in face order, so one and two threads give the same
// internal force, tangent and product bit for bit, and the same path to 1e-12 (relative).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fem/path_following.hpp"
#include "shell_benchmarks.hpp"

namespace {

tw::fem::NonlinearShell shell_of(const tw_bench::ShellProblem& p, int threads) {
  const int32_t nv = static_cast<int32_t>(p.vertices.rows());
  return tw::fem::NonlinearShell(p.vertices, p.faces, std::vector<double>(nv, p.thickness), p.material,
                                 tw::fem::number_dofs(nv, p.fixed), threads);
}

TEST(NonlinearThreads, ForceTangentAndProductOnOneAndTwoThreadsAreBitForBitEqual) {
  int32_t centre = 0;
  const tw_bench::ShellProblem p = tw_bench::hinged_roof(32, centre);  // 1089 vertices: several vertex blocks per thread
  const tw::fem::NonlinearShell one = shell_of(p, 1), two = shell_of(p, 2);
  // A random deformed state: translations of a few units, rotations up to 0.2 rad.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd increment(one.equations());
  for (Eigen::Index i = 0; i < increment.size(); ++i) increment[i] = (i % 6 < 3 ? 3.0 : 0.2) * u(rng);
  tw::fem::ShellState state = one.initial_state();
  one.update(state, increment);
  tw::fem::LowerCsc k1, k2;
  std::vector<tw::fem::Matrix18> e1, e2;
  const Eigen::VectorXd f1 = one.evaluate(state, &k1, &e1), f2 = two.evaluate(state, &k2, &e2);
  ASSERT_GT(f1.norm(), 0);
  EXPECT_EQ(f1, f2);
  EXPECT_EQ(k1.values, k2.values);
  EXPECT_EQ(k1.rowind, k2.rowind);
  EXPECT_EQ(one.multiply(e1, increment), two.multiply(e2, increment));
  // A second evaluation into the same tangent keeps its structure and gives the same values.
  two.evaluate(state, &k2);
  EXPECT_EQ(k1.values, k2.values);
}

TEST(NonlinearThreads, ArcLengthPathThroughTheRoofsLimitPointOnOneAndTwoThreadsAgreesTo1e12) {
  int32_t centre = 0;
  const tw_bench::ShellProblem p = tw_bench::hinged_roof(16, centre);
  tw::fem::PathOptions o;
  o.control = tw::fem::PathControl::arc_length;
  o.first_increment = 0.1;
  o.max_growth = 1.5;
  o.max_steps = 60;
  o.full_newton = false;  // modified Newton, as the pinch curve runs it
  o.max_measure = 15;     // past the upper limit point
  o.measure = [centre](const tw::fem::ShellState& s) { return -s.displacement[centre].z(); };
  const tw::fem::NonlinearShell one = shell_of(p, 1), two = shell_of(p, 2);
  const Eigen::VectorXd load = tw::fem::reduce_load(one.dofs(), p.load);
  const tw::fem::PathResult a = tw::fem::follow_path(one, load, o), b = tw::fem::follow_path(two, load, o);
  ASSERT_EQ(a.critical, tw::fem::CriticalKind::limit) << "the path must pass the limit point";
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.critical, b.critical);
  EXPECT_EQ(a.cutbacks, b.cutbacks);
  EXPECT_EQ(a.factorizations, b.factorizations);
  EXPECT_NEAR(a.critical_load, b.critical_load, 1e-12 * std::abs(a.critical_load));
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].negative_pivots, b.points[i].negative_pivots) << "point " << i;
    EXPECT_NEAR(a.points[i].load, b.points[i].load, 1e-12 * std::max(1.0, std::abs(a.points[i].load))) << "point " << i;
    EXPECT_NEAR(a.points[i].measure, b.points[i].measure, 1e-12 * std::max(1.0, a.points[i].measure)) << "point " << i;
  }
}

}  // namespace
