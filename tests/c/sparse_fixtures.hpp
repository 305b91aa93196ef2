// Sparse symmetric test matrices shared by the factorization tests (internal_cholesky.cpp,
// internal_ldlt.cpp): the lower-triangle form SparseCholesky takes, random sparse SPD matrices and
// shell-like matrices with 6 unknowns per vertex; the inertia by CHOLMOD's simplicial LDL^T.
#pragma once
#include <cholmod.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Sparse>

#include "fem/cholesky.hpp"

namespace tw_test {

using Pairs = std::vector<std::pair<int32_t, int32_t>>;

// Lower triangle of a symmetric sparse matrix in the form SparseCholesky takes.
inline tw::fem::LowerCsc lower_of(const Eigen::SparseMatrix<double>& a) {
  Eigen::SparseMatrix<double> lower = a.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  tw::fem::LowerCsc out;
  out.n = static_cast<int32_t>(a.rows());
  out.colptr.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + out.n + 1);
  out.rowind.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  out.values.assign(lower.valuePtr(), lower.valuePtr() + lower.nonZeros());
  return out;
}

// Random sparse SPD matrix: random symmetric off-diagonal pattern, diagonally dominant.
inline Eigen::SparseMatrix<double> random_spd(int n, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0), coin(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd row_sum = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i)
      if (coin(rng) < density) {
        const double v = value(rng);
        t.emplace_back(i, j, v);
        t.emplace_back(j, i, v);
        row_sum[i] += std::abs(v);
        row_sum[j] += std::abs(v);
      }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, row_sum[i] + 0.1 + coin(rng));
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

// Shell-like SPD matrix: a triangulated nu x nv grid wrapped into a cylinder, 6 unknowns per
// vertex, a random 6x6 "edge stiffness" M M^T coupling the ends of every edge (a matrix-weighted
// graph Laplacian) plus a small shift. pairs gets the 3x3 translational blocks between each
// vertex and the vertex half way round the cylinder (the shape of antipode pairs).
inline Eigen::SparseMatrix<double> shell_like(int nu, int nv, std::mt19937& rng, Pairs* pairs) {
  std::normal_distribution<double> normal;
  const int nvert = nu * nv, n = 6 * nvert;
  auto id = [&](int i, int j) { return (i % nu) + nu * j; };
  std::vector<Eigen::Triplet<double>> t;
  auto edge = [&](int a, int b) {
    Eigen::Matrix<double, 6, 6> m;
    for (int k = 0; k < 36; ++k) m(k) = normal(rng);
    const Eigen::Matrix<double, 6, 6> k = m * m.transpose();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        t.emplace_back(6 * a + r, 6 * a + c, k(r, c));
        t.emplace_back(6 * b + r, 6 * b + c, k(r, c));
        t.emplace_back(6 * a + r, 6 * b + c, -k(r, c));
        t.emplace_back(6 * b + r, 6 * a + c, -k(r, c));
      }
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      edge(id(i, j), id(i + 1, j));
      if (j + 1 < nv) {
        edge(id(i, j), id(i, j + 1));
        edge(id(i, j), id(i + 1, j + 1));
      }
    }
  for (int k = 0; k < n; ++k) t.emplace_back(k, k, 0.05);
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  if (pairs)
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) pairs->emplace_back(6 * id(i, j) + r, 6 * id(i + nu / 2, j) + c);
  return a;
}

// Negative pivots of CHOLMOD's simplicial LDL^T of a (no pivoting), -1 when it fails.
inline int cholmod_simplicial_negative_pivots(const tw::fem::LowerCsc& a) {
  cholmod_common c;
  cholmod_l_start(&c);
  c.print = 0;
  c.supernodal = CHOLMOD_SIMPLICIAL;
  c.final_ll = 0;
  std::vector<int64_t> colptr(a.colptr.begin(), a.colptr.end()), rowind(a.rowind.begin(), a.rowind.end());
  std::vector<double> values = a.values;
  cholmod_sparse m{};
  m.nrow = m.ncol = a.n;
  m.nzmax = values.size();
  m.p = colptr.data();
  m.i = rowind.data();
  m.x = values.data();
  m.stype = -1;
  m.itype = CHOLMOD_LONG;
  m.xtype = CHOLMOD_REAL;
  m.dtype = CHOLMOD_DOUBLE;
  m.sorted = m.packed = 1;
  cholmod_factor* l = cholmod_l_analyze(&m, &c);
  int negative = -1;
  if (l && cholmod_l_factorize(&m, l, &c) && l->minor == l->n) {
    negative = 0;
    const auto* lp = static_cast<const int64_t*>(l->p);
    for (int64_t j = 0; j < a.n; ++j) negative += static_cast<const double*>(l->x)[lp[j]] < 0;
  }
  cholmod_l_free_factor(&l, &c);
  cholmod_l_finish(&c);
  return negative;
}

}  // namespace tw_test
