// The benchmark unit of issue 9: one CHOLMOD analyse + factor of a model's stiffness without its
// pinch pairs, timed in the caller's process under its BLAS, so other timings become ratios.
#pragma once
#include <cstdint>

#include "fem/model.hpp"

namespace tw::fem {

struct ReferenceFactorization {
  double analyse_seconds = 0, factor_seconds = 0;
  int64_t nnz_factor = 0;
  double flops = 0;  // CHOLMOD's count for the factorization
};

// Reassembles the model's stiffness (same mesh, material, thickness, fixture; no pair pattern)
// and times cholmod_l_analyze (CHOLMOD's default choice of orderings) and a supernodal
// cholmod_l_factorize on it.
ReferenceFactorization time_reference_factorization(const Model& model, int threads);

}  // namespace tw::fem
