// SparseCholesky: selected inversion against dense inverses (1e-10 relative) and against solves,
// solve accuracy, thread safety, and refusal of matrices that are not positive definite.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <random>
#include <thread>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "base/parallel.hpp"
#include "fem/cholesky.hpp"
#include "sparse_fixtures.hpp"

using tw::fem::LowerCsc;
using tw::fem::SparseCholesky;
using Pairs = std::vector<std::pair<int32_t, int32_t>>;

namespace {

using tw_test::lower_of;
using tw_test::random_spd;
using tw_test::shell_like;

// Every (i, j), i >= j, of the factor's pattern.
Pairs pattern_of(const SparseCholesky& f) {
  Pairs out;
  for (int32_t j = 0; j < f.size(); ++j)
    for (int32_t i = j; i < f.size(); ++i)
      if (f.in_pattern(i, j)) out.emplace_back(i, j);
  return out;
}

}  // namespace

TEST(Cholesky, SelectedInversionMatchesDenseInverseOnRandomSparseSpd) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 20 + 23 * trial;
    const double density = trial % 3 == 0 ? 0.02 : trial % 3 == 1 ? 0.06 : 0.15;
    const Eigen::SparseMatrix<double> a = random_spd(n, density, rng);
    Pairs extra;
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int e = 0; e < n / 4; ++e) extra.emplace_back(pick(rng), pick(rng));

    const SparseCholesky f(lower_of(a), extra, 1 + trial % 2);
    for (const auto& [i, j] : extra) ASSERT_TRUE(f.in_pattern(i, j)) << "extra pair (" << i << ", " << j << ")";
    const Pairs entries = pattern_of(f);
    ASSERT_GE(entries.size(), static_cast<size_t>(n));

    const Eigen::MatrixXd inverse = Eigen::MatrixXd(a).llt().solve(Eigen::MatrixXd::Identity(n, n));
    const double scale = inverse.cwiseAbs().maxCoeff();
    const std::vector<double> z = f.inverse_entries(entries, 1 + trial % 2);
    double worst = 0;
    for (size_t e = 0; e < entries.size(); ++e)
      worst = std::max(worst, std::abs(z[e] - inverse(entries[e].first, entries[e].second)) / scale);
    EXPECT_LT(worst, 1e-10) << "trial " << trial << ": n = " << n << ", density " << density;
  }
}

TEST(Cholesky, SelectedInversionMatchesDenseInverseOnShellPatternWithPairs) {
  std::mt19937 rng(11);
  Pairs pairs;
  const Eigen::SparseMatrix<double> a = shell_like(10, 6, rng, &pairs);
  const SparseCholesky f(lower_of(a), pairs, 2);
  for (const auto& [i, j] : pairs) ASSERT_TRUE(f.in_pattern(i, j));
  const Pairs entries = pattern_of(f);
  const int n = f.size();
  const Eigen::MatrixXd inverse = Eigen::MatrixXd(a).llt().solve(Eigen::MatrixXd::Identity(n, n));
  const double scale = inverse.cwiseAbs().maxCoeff();
  const std::vector<double> z = f.inverse_entries(entries, 2);
  double worst = 0;
  for (size_t e = 0; e < entries.size(); ++e)
    worst = std::max(worst, std::abs(z[e] - inverse(entries[e].first, entries[e].second)) / scale);
  EXPECT_LT(worst, 1e-10);
}

TEST(Cholesky, SelectedInversionAgreesWithSolvesOnLargerShellPattern) {
  std::mt19937 rng(3);
  Pairs pairs;
  const Eigen::SparseMatrix<double> a = shell_like(48, 40, rng, &pairs);  // 11520 equations
  const SparseCholesky f(lower_of(a), pairs, 2);
  const int n = f.size();
  // Columns of A^-1 for a sample of unknowns, by solves.
  std::vector<int32_t> columns;
  for (int c = 0; c < n; c += 397) columns.push_back(c);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, static_cast<int>(columns.size()));
  for (size_t k = 0; k < columns.size(); ++k) b(columns[k], static_cast<int>(k)) = 1.0;
  Eigen::MatrixXd x(n, b.cols());
  f.solve(b.data(), static_cast<int32_t>(b.cols()), x.data());

  Pairs entries;
  for (const auto& [i, j] : pairs)
    if (std::find(columns.begin(), columns.end(), j) != columns.end()) entries.emplace_back(i, j);
  for (int32_t c : columns)
    for (int32_t i = 0; i < n; ++i)
      if (f.in_pattern(i, c)) entries.emplace_back(i, c);
  ASSERT_GT(entries.size(), columns.size());

  for (int threads : {1, 2}) {
    const std::vector<double> z = f.inverse_entries(entries, threads);
    double worst = 0, scale = x.cwiseAbs().maxCoeff();
    for (size_t e = 0; e < entries.size(); ++e) {
      const auto k = std::find(columns.begin(), columns.end(), entries[e].second) - columns.begin();
      worst = std::max(worst, std::abs(z[e] - x(entries[e].first, static_cast<int>(k))) / scale);
    }
    EXPECT_LT(worst, 1e-10) << threads << " threads";
  }
}

TEST(Cholesky, TreeParallelFactorizationMatchesTheSerialOne) {
  // 11520 equations: on two threads the tree splits into subtrees and a top that several
  // subtrees update (the locked path); one thread factors it all in one pass.
  std::mt19937 rng(13);
  Pairs pairs;
  const Eigen::SparseMatrix<double> a = shell_like(48, 40, rng, &pairs);
  const SparseCholesky serial(lower_of(a), pairs, 1), parallel(lower_of(a), pairs, 2);
  const int n = serial.size(), k = 5;
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, k);
  Eigen::MatrixXd x1(n, k), x2(n, k);
  serial.solve(b.data(), k, x1.data());
  parallel.solve(b.data(), k, x2.data());
  EXPECT_LT((a * x1 - b).norm() / b.norm(), 1e-12);
  EXPECT_LT((a * x2 - b).norm() / b.norm(), 1e-12);
  EXPECT_LT((x2 - x1).norm() / x1.norm(), 1e-12);
  EXPECT_EQ(serial.factor_nonzeros(), parallel.factor_nonzeros());
}

TEST(Cholesky, HugeThreadCountIsClampedToTheMachine) {
  // base/parallel.hpp's rule: 2^31-1 threads become the machine's cores, with the same factor.
  EXPECT_EQ(tw::resolve_threads(INT_MAX), tw::resolve_threads(0));
  EXPECT_GE(tw::resolve_threads(1), 1);
  std::mt19937 rng(17);
  const Eigen::SparseMatrix<double> a = shell_like(30, 20, rng, nullptr);
  const SparseCholesky serial(lower_of(a), {}, 1), huge(lower_of(a), {}, INT_MAX);
  const int n = serial.size();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  Eigen::VectorXd x1(n), x2(n);
  serial.solve(b.data(), 1, x1.data());
  huge.solve(b.data(), 1, x2.data());
  EXPECT_LT((x2 - x1).norm() / x1.norm(), 1e-12);
}

TEST(Cholesky, RefactorOnTheSameAnalysisMatchesAFreshFactorization) {
  // New values on the analysed pattern (3 A + I): solves agree with a fresh factorization of
  // 3 A + I to 1e-12 relative and selected inverse entries to 1e-10 of the largest entry (the
  // bound of the selected-inversion tests: on two threads the shared supernodes sum their
  // updates in a varying order), on one and two threads.
  std::mt19937 rng(23);
  Pairs pairs;
  const Eigen::SparseMatrix<double> a = shell_like(30, 20, rng, &pairs);
  Eigen::SparseMatrix<double> a2 = 3.0 * a;
  for (int i = 0; i < a2.rows(); ++i) a2.coeffRef(i, i) += 1.0;
  const LowerCsc l2 = lower_of(a2);
  for (int threads : {1, 2}) {
    SparseCholesky reused(lower_of(a), pairs, threads);
    reused.refactor(l2, threads);
    const SparseCholesky fresh(l2, pairs, threads);
    EXPECT_EQ(reused.factor_nonzeros(), fresh.factor_nonzeros());
    const int n = fresh.size(), k = 3;
    const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, k);
    Eigen::MatrixXd x1(n, k), x2(n, k);
    reused.solve(b.data(), k, x1.data());
    fresh.solve(b.data(), k, x2.data());
    EXPECT_LT((a2 * x1 - b).norm() / b.norm(), 1e-12) << threads << " threads";
    EXPECT_LT((x1 - x2).norm() / x2.norm(), 1e-12) << threads << " threads";
    const std::vector<double> z1 = reused.inverse_entries(pairs, threads), z2 = fresh.inverse_entries(pairs, threads);
    ASSERT_EQ(z1.size(), z2.size());
    double scale = 0, worst = 0;
    for (size_t e = 0; e < z1.size(); ++e) scale = std::max(scale, std::abs(z2[e]));
    for (size_t e = 0; e < z1.size(); ++e) worst = std::max(worst, std::abs(z1[e] - z2[e]) / scale);
    EXPECT_LT(worst, 1e-10) << threads << " threads";
  }
}

TEST(Cholesky, RefactorRefusesAnotherPatternAndRecoversFromAFailedOne) {
  std::mt19937 rng(29);
  const Eigen::SparseMatrix<double> a = shell_like(12, 10, rng, nullptr);
  SparseCholesky f(lower_of(a), {}, 1);
  LowerCsc other = lower_of(a);
  other.rowind.pop_back();  // one entry fewer: not the analysed pattern
  other.values.pop_back();
  other.colptr.back() -= 1;
  EXPECT_THROW(f.refactor(other, 1), tw::Error);
  LowerCsc negative = lower_of(a);
  for (double& v : negative.values) v = -v;
  EXPECT_THROW(f.refactor(negative, 1), tw::fem::NotPositiveDefinite);
  std::vector<double> b(f.size(), 1.0), x(f.size());
  EXPECT_THROW(f.solve(b.data(), 1, x.data()), tw::Error);  // no valid factor after the failure
  f.refactor(lower_of(a), 1);
  f.solve(b.data(), 1, x.data());
  const Eigen::Map<Eigen::VectorXd> xv(x.data(), f.size()), bv(b.data(), f.size());
  EXPECT_LT((a * xv - bv).norm() / bv.norm(), 1e-12);
}

TEST(Cholesky, MultiRightHandSideSolveIsAccurateAndThreadSafe) {
  std::mt19937 rng(5);
  const Eigen::SparseMatrix<double> a = shell_like(30, 20, rng, nullptr);
  const SparseCholesky f(lower_of(a), {}, 2);
  const int n = f.size(), k = 17;
  Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, k);
  Eigen::MatrixXd x(n, k), x2(n, k), x3(n, k);
  f.solve(b.data(), k, x.data());
  const double residual = (a * x - b).norm() / b.norm();
  EXPECT_LT(residual, 1e-12);

  std::thread t1([&] {
    for (int r = 0; r < 5; ++r) f.solve(b.data(), k, x2.data());
  });
  std::thread t2([&] {
    for (int r = 0; r < 5; ++r) f.solve(b.data(), k, x3.data());
  });
  t1.join();
  t2.join();
  EXPECT_EQ((x2 - x).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((x3 - x).cwiseAbs().maxCoeff(), 0.0);
}

// Half a solve gives the compliance blocks: with Y = L^-1 P B, Y^T Y equals B^T A^-1 B from full
// solves to 1e-12 relative, repeated calls (the pool's two-stage workspace) give the same bits,
// and an LDL^T factor (indefinite matrix) refuses it.
TEST(Cholesky, ForwardSolveGivesBTransposeAInverseB) {
  std::mt19937 rng(6);
  const Eigen::SparseMatrix<double> a = shell_like(30, 20, rng, nullptr);
  SparseCholesky f(lower_of(a), {}, 2);
  const int n = f.size(), k = 9;
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, k);
  Eigen::MatrixXd x(n, k), y(n, k), y2(n, k);
  f.solve(b.data(), k, x.data());
  f.forward_solve(b.data(), k, y.data());
  const Eigen::MatrixXd full = b.transpose() * x, half = y.transpose() * y;
  EXPECT_LT((half - full).norm() / full.norm(), 1e-12);
  f.forward_solve(b.data(), k, y2.data());
  EXPECT_EQ((y2 - y).cwiseAbs().maxCoeff(), 0.0);
  Eigen::SparseMatrix<double> shifted = a;
  for (int i = 0; i < n; i += 7) shifted.coeffRef(i, i) = -shifted.coeffRef(i, i);
  ASSERT_GT(f.refactor_indefinite(lower_of(shifted), 1), 0);
  EXPECT_THROW(f.forward_solve(b.data(), k, y.data()), tw::Error);
}

TEST(Cholesky, NegativePivotIsRefusedNamingTheEquation) {
  std::mt19937 rng(9);
  Eigen::SparseMatrix<double> a = random_spd(40, 0.05, rng);
  a.coeffRef(17, 17) = -1.0;
  try {
    SparseCholesky f(lower_of(a), {}, 1);
    FAIL() << "an indefinite matrix was factored";
  } catch (const tw::fem::NotPositiveDefinite& e) {
    EXPECT_EQ(e.status(), tw::Status::singular);
    EXPECT_EQ(e.equation(), 17) << e.what();
    EXPECT_NE(std::string(e.what()).find("equation 17"), std::string::npos) << e.what();
  }
}

TEST(Cholesky, SingularLaplacianIsRefused) {
  // A path graph Laplacian without any support: the constant vector is in its null space.
  const int n = 50;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < n; ++i) {
    t.emplace_back(i, i, 1.0);
    t.emplace_back(i + 1, i + 1, 1.0);
    t.emplace_back(i, i + 1, -1.0);
    t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  EXPECT_THROW(SparseCholesky(lower_of(a), {}, 1), tw::fem::NotPositiveDefinite);
}

TEST(Cholesky, MalformedInputIsRefused) {
  std::mt19937 rng(1);
  LowerCsc good = lower_of(random_spd(10, 0.3, rng));
  LowerCsc nan = good;
  nan.values[0] = std::nan("");
  LowerCsc upper = good;
  upper.rowind[0] = -1;
  for (const LowerCsc* bad : {&nan, &upper}) {
    try {
      SparseCholesky f(*bad, {}, 1);
      FAIL() << "malformed matrix accepted";
    } catch (const tw::Error& e) {
      EXPECT_EQ(e.status(), tw::Status::invalid_argument) << e.what();
    }
  }
  try {
    SparseCholesky f(good, {{0, 10}}, 1);
    FAIL() << "out-of-range extra pattern accepted";
  } catch (const tw::Error& e) {
    EXPECT_EQ(e.status(), tw::Status::invalid_argument) << e.what();
  }
}

TEST(Cholesky, EntryOutsideThePatternIsRefused) {
  // A tridiagonal matrix factors without fill: (n-1, 0) is outside the pattern.
  const int n = 30;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 4.0);
  for (int i = 0; i + 1 < n; ++i) {
    t.emplace_back(i, i + 1, -1.0);
    t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  const SparseCholesky f(lower_of(a), {}, 1);
  int outside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) outside += !f.in_pattern(i, j);
  ASSERT_GT(outside, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!f.in_pattern(i, j)) {
        try {
          f.inverse_entries({{i, j}}, 1);
          FAIL() << "entry outside the pattern accepted";
        } catch (const tw::Error& e) {
          EXPECT_EQ(e.status(), tw::Status::invalid_argument);
        }
        return;
      }
}

TEST(Cholesky, ProgressIsReportedAndCancellationPropagates) {
  std::mt19937 rng(2);
  Pairs pairs;
  const Eigen::SparseMatrix<double> a = shell_like(40, 30, rng, &pairs);
  const SparseCholesky f(lower_of(a), pairs, 2);
  std::vector<double> seen;
  f.inverse_entries({{0, 0}}, 2, [&](double fraction) { seen.push_back(fraction); });
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_THROW(f.inverse_entries({{0, 0}}, 2,
                                 [](double) { throw tw::Error(tw::Status::cancelled, "cancelled"); }),
               tw::Error);
}

TEST(Cholesky, PathSolveFlopsCountEachSolveAlongItsTreePath) {
  // Two decoupled dense 4x4 blocks: two one-supernode trees (4 columns, no rows below), so a
  // path costs the triangle, 16 flops. (1, 0) and (2, 0) share one forward solve of e_0 and
  // one target supernode: 16 + 16; (5, 0) crosses to the other tree: 16 + 16 more; (5, 1)
  // another column: 32 more.
  Eigen::SparseMatrix<double> a(8, 8);
  std::vector<Eigen::Triplet<double>> t;
  for (int block = 0; block < 2; ++block)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) t.emplace_back(4 * block + i, 4 * block + j, i == j ? 8.0 : 1.0);
  a.setFromTriplets(t.begin(), t.end());
  const SparseCholesky f(lower_of(a), {}, 1);
  EXPECT_DOUBLE_EQ(f.path_solve_flops({{1, 0}, {2, 0}}), 32.0);
  EXPECT_DOUBLE_EQ(f.path_solve_flops({{1, 0}, {2, 0}, {5, 0}}), 64.0);
  EXPECT_DOUBLE_EQ(f.path_solve_flops({{1, 0}, {2, 0}, {5, 0}, {5, 1}}), 96.0);
  EXPECT_DOUBLE_EQ(f.path_solve_flops({}), 0.0);
  EXPECT_THROW(f.path_solve_flops({{8, 0}}), tw::Error);
}
