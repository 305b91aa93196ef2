// The benchmark unit: CHOLMOD's own analyse + factor of the pair-free stiffness (reference_unit.hpp).
#include "fem/reference_unit.hpp"

#include <cholmod.h>

#include <chrono>
#include <string>

#include "base/error.hpp"
#include "fem/cholesky_impl.hpp"

namespace tw::fem {

ReferenceFactorization time_reference_factorization(const Model& model, int threads) {
  const Mesh& mesh = *model.mesh;
  const LowerCsc k = assemble_stiffness(mesh.vertices, mesh.faces, model.thickness,
                                        {model.material.youngs_modulus, model.material.poisson_ratio},
                                        model_dofs(model), 0.0, threads);
  std::vector<int64_t> colptr(k.colptr.begin(), k.colptr.end()), rowind(k.rowind.begin(), k.rowind.end());
  std::vector<double> values = k.values;
  cholmod_sparse a = cholesky_detail::lower_view(k.n, values.size(), colptr.data(), rowind.data(), values.data());

  cholmod_common c;
  cholmod_l_start(&c);
  c.print = 0;
  c.supernodal = CHOLMOD_SUPERNODAL;
  using Clock = std::chrono::steady_clock;
  ReferenceFactorization out;
  auto start = Clock::now();
  cholmod_factor* l = cholmod_l_analyze(&a, &c);
  out.analyse_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  bool factored = false;
  if (l) {
    out.flops = c.fl;
    out.nnz_factor = static_cast<int64_t>(c.lnz);
    start = Clock::now();
    factored = cholmod_l_factorize(&a, l, &c) && c.status == CHOLMOD_OK;
    out.factor_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  const int status = c.status;
  cholmod_l_free_factor(&l, &c);
  cholmod_l_finish(&c);
  if (!factored)
    throw Error(Status::internal, "reference factorization: CHOLMOD failed with status " + std::to_string(status));
  return out;
}

}  // namespace tw::fem
