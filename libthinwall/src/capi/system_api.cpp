// tw_blas_get_info: the BLAS kernel the library runs on (base/blas_kernel.hpp).
#include <cstring>
#include <string>

#include "base/blas_kernel.hpp"
#include "capi/guard.hpp"

namespace {

// Copies text into a fixed C field, truncated and always terminated.
template <size_t N>
void copy_text(char (&field)[N], const std::string& text) {
  std::strncpy(field, text.c_str(), N - 1);
  field[N - 1] = '\0';
}

}  // namespace

extern "C" {

TW_API tw_status tw_blas_get_info(double dgemm_seconds, tw_blas_info* info) {
  return tw::capi::guard([&] {
    const char* fn = "tw_blas_get_info";
    tw::capi::require(info, fn, "info");
    if (!(dgemm_seconds >= 0 && dgemm_seconds <= 60))
      throw tw::Error(tw::Status::invalid_argument, std::string(fn) + ": dgemm_seconds = " + std::to_string(dgemm_seconds) +
                                                   " must lie in [0, 60]");
    const tw::base::BlasKernel kernel = tw::base::blas_kernel();
    tw_blas_info out{};
    out.struct_size = sizeof out;
    copy_text(out.library, kernel.library);
    copy_text(out.config, kernel.config);
    copy_text(out.core, kernel.core);
    copy_text(out.recommended_core, kernel.recommended_core);
    out.generic = kernel.generic ? 1 : 0;
    out.threads = kernel.threads;
    out.dgemm_gflops = dgemm_seconds > 0 ? tw::base::measure_dgemm_gflops(dgemm_seconds) : 0.0;
    tw::capi::write_struct(out, info, fn);
  });
}

}  // extern "C"
