// The supernodal LDL^T of SparseCholesky (refactor_indefinite) and IndefiniteFactor: inertia equal
// to the count of negative eigenvalues of the dense matrix (Eigen's SelfAdjointEigenSolver) and
// to CHOLMOD's simplicial LDL^T, solves to a normwise backward error below 1e-13, matrices whose
// zero diagonal stops an LDL^T without pivoting, and singular matrices refused (false, no throw).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "fem/cholesky.hpp"
#include "fem/indefinite_factor.hpp"
#include "sparse_fixtures.hpp"

using tw::fem::IndefiniteFactor;
using tw::fem::LowerCsc;
using tw::fem::SparseCholesky;
using tw_test::cholmod_simplicial_negative_pivots;
using tw_test::lower_of;

namespace {

int dense_negative_eigenvalues(const Eigen::SparseMatrix<double>& a) {
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(a)).eigenvalues();
  return static_cast<int>((eig.array() < 0).count());
}

// Normwise backward error of x for A x = b: |A x - b|_inf / (|A|_inf |x|_inf + |b|_inf).
double backward_error(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  const double norm_a = Eigen::MatrixXd(a).cwiseAbs().rowwise().sum().maxCoeff();
  return (a * x - b).lpNorm<Eigen::Infinity>() / (norm_a * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>());
}

// A shifted by -sigma I, sigma half way between A's eigenvalues k - 1 and k (k negative ones;
// shell_like's lowest eigenvalue, its shift, is 6-fold: k = 1..5 would make it singular).
Eigen::SparseMatrix<double> shifted(const Eigen::SparseMatrix<double>& a, int k) {
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(a)).eigenvalues();
  EXPECT_GT(eig[k] - eig[k - 1], 1e-6 * eig.cwiseAbs().maxCoeff()) << "no gap at eigenvalue " << k;
  Eigen::SparseMatrix<double> identity(a.rows(), a.cols());
  identity.setIdentity();
  return a - 0.5 * (eig[k - 1] + eig[k]) * identity;
}

// The shell-like matrix with a zero diagonal: the first pivot of every supernode is zero.
Eigen::SparseMatrix<double> zero_diagonal(const Eigen::SparseMatrix<double>& a) {
  Eigen::SparseMatrix<double> out = a;
  for (int j = 0; j < out.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(out, j); it; ++it)
      if (it.row() == it.col()) it.valueRef() = 0;
  return out;
}

// Factors a by refactor_indefinite on `threads` threads and checks its inertia and a solve.
void expect_inertia_and_solve(const Eigen::SparseMatrix<double>& a, int threads, const char* what) {
  const LowerCsc lower = lower_of(a);
  SparseCholesky f(lower, SparseCholesky::AnalysisOnly{});
  EXPECT_EQ(f.refactor_indefinite(lower, threads), dense_negative_eigenvalues(a)) << what;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd b(a.rows()), x(a.rows());
  for (int i = 0; i < b.size(); ++i) b[i] = normal(rng);
  f.solve(b.data(), 1, x.data());
  EXPECT_LT(backward_error(a, x, b), 1e-13) << what;
}

}  // namespace

TEST(Ldlt, InertiaEqualsDenseEigenvalueCountOnShiftedShellMatrices) {
  std::mt19937 rng(5);
  const Eigen::SparseMatrix<double> a = tw_test::shell_like(10, 6, rng, nullptr);
  for (int k : {6, 7, 40, 180, 359})
    for (int threads : {1, 2}) expect_inertia_and_solve(shifted(a, k), threads, "shifted shell matrix");
}

TEST(Ldlt, InertiaEqualsDenseEigenvalueCountOnRandomIndefiniteMatrices) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::SparseMatrix<double> a = tw_test::random_spd(60 + 40 * trial, 0.05, rng);
    std::uniform_real_distribution<double> coin(0, 1);
    for (int j = 0; j < a.outerSize(); ++j)  // flip about half of the diagonal
      for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
        if (it.row() == it.col() && coin(rng) < 0.5) it.valueRef() = -it.value();
    expect_inertia_and_solve(a, 1 + trial % 2, "random indefinite matrix");
  }
}

TEST(Ldlt, ZeroDiagonalThatStopsUnpivotedLdltIsFactoredByPivotingInsideSupernodes) {
  std::mt19937 rng(13);
  const Eigen::SparseMatrix<double> a = zero_diagonal(tw_test::shell_like(8, 5, rng, nullptr));
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> unpivoted(a);
  EXPECT_NE(unpivoted.info(), Eigen::Success) << "the test needs a matrix that stops LDL^T without pivoting";
  EXPECT_EQ(cholmod_simplicial_negative_pivots(lower_of(a)), -1);
  for (int threads : {1, 2}) expect_inertia_and_solve(a, threads, "zero diagonal");
}

TEST(Ldlt, NegativePivotCountEqualsCholmodSimplicialLdlt) {
  std::mt19937 rng(17);
  const Eigen::SparseMatrix<double> a = tw_test::shell_like(16, 10, rng, nullptr);
  for (int k : {6, 50, 400}) {
    const LowerCsc lower = lower_of(shifted(a, k));
    SparseCholesky f(lower, SparseCholesky::AnalysisOnly{});
    EXPECT_EQ(f.refactor_indefinite(lower, 2), k);
    EXPECT_EQ(cholmod_simplicial_negative_pivots(lower), k);
  }
}

TEST(Ldlt, SingularMatrixIsRefusedWithoutThrowingAndTheFactorRecovers) {
  std::mt19937 rng(19);
  const Eigen::SparseMatrix<double> a = shifted(tw_test::shell_like(8, 5, rng, nullptr), 20);
  const LowerCsc lower = lower_of(a);
  LowerCsc singular = lower;  // equation 17's row and column zero, on the same pattern
  for (int32_t j = 0; j < singular.n; ++j)
    for (int64_t k = singular.colptr[j]; k < singular.colptr[j + 1]; ++k)
      if (j == 17 || singular.rowind[k] == 17) singular.values[k] = 0;
  SparseCholesky f(lower, SparseCholesky::AnalysisOnly{});
  EXPECT_EQ(f.refactor_indefinite(singular, 2), -1);
  std::vector<double> b(lower.n, 1.0), x(lower.n);
  EXPECT_THROW(f.solve(b.data(), 1, x.data()), tw::Error);
  EXPECT_EQ(f.refactor_indefinite(lower, 2), 20);
  f.solve(b.data(), 1, x.data());
  EXPECT_THROW(f.inverse_entries({{0, 0}}, 1), tw::Error) << "selected inversion needs a Cholesky";

  IndefiniteFactor factor(2);
  EXPECT_FALSE(factor.factorize(singular));
  EXPECT_TRUE(factor.factorize(lower));
  EXPECT_EQ(factor.negative_pivots(), 20);
}

TEST(Ldlt, IndefiniteFactorUsesTheCholeskyWhilePositiveDefiniteAndCountsFactorizations) {
  std::mt19937 rng(23);
  const Eigen::SparseMatrix<double> spd = tw_test::shell_like(10, 6, rng, nullptr);
  const Eigen::SparseMatrix<double> indefinite = shifted(spd, 8);
  IndefiniteFactor factor(2);
  std::vector<double> b(spd.rows(), 1.0);
  Eigen::VectorXd x(spd.rows());
  const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), spd.rows());
  ASSERT_TRUE(factor.factorize(lower_of(spd)));
  EXPECT_EQ(factor.negative_pivots(), 0);
  EXPECT_EQ(factor.factorizations(), 1);
  factor.solve(b.data(), x.data());
  EXPECT_LT(backward_error(spd, x, rhs), 1e-13);
  ASSERT_TRUE(factor.factorize(lower_of(indefinite)));  // a failed Cholesky, then the LDL^T
  EXPECT_EQ(factor.negative_pivots(), 8);
  EXPECT_EQ(factor.factorizations(), 3);
  factor.solve(b.data(), x.data());
  EXPECT_LT(backward_error(indefinite, x, rhs), 1e-13);
  ASSERT_TRUE(factor.factorize(lower_of(spd)));  // after an indefinite one the LDL^T goes first
  EXPECT_EQ(factor.negative_pivots(), 0);
  EXPECT_EQ(factor.factorizations(), 4);
  LowerCsc bad = lower_of(spd);
  bad.values[3] = std::nan("");
  EXPECT_FALSE(factor.factorize(bad));
}
