// OpenBLAS's kernel against the CPU's feature flags, and a dgemm speed measurement.
#include "base/blas_kernel.hpp"

#include <cblas.h>
#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <vector>

namespace tw::base {
namespace {

// Kernels with AVX2 or AVX-512 code, as OpenBLAS names them (lower case); on a CPU with AVX2 any
// other (Prescott, Katmai, Core2, Nehalem, Sandybridge, ...) is a fall-back. The same list as
// python/thinwall/_blas_core.py, which must choose before this library loads.
constexpr std::array<const char*, 5> kFastCores = {"haswell", "zen", "skylakex", "cooperlake", "sapphirerapids"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool cpu_has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// The kernel of the CPU's flags: SkylakeX with the AVX-512 subsets its kernels need (Cooperlake's
// and SapphireRapids' dgemm is SkylakeX's), else Zen on AMD and Haswell elsewhere with AVX2.
std::string core_of_flags() {
#if defined(__x86_64__) || defined(__i386__)
  if (!cpu_has_avx2()) return "";
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd"))
    return "SkylakeX";
  return __builtin_cpu_is("amd") ? "Zen" : "Haswell";
#else
  return "";
#endif
}

}  // namespace

BlasKernel blas_kernel() {
  BlasKernel k;
  k.core = openblas_get_corename();
  k.config = openblas_get_config();
  k.threads = openblas_get_num_threads();
  Dl_info where{};
  if (dladdr(reinterpret_cast<void*>(&openblas_get_corename), &where) && where.dli_fname) k.library = where.dli_fname;
  k.recommended_core = core_of_flags();
  const std::string name = lower(k.core);
  k.generic = cpu_has_avx2() &&
              std::none_of(kFastCores.begin(), kFastCores.end(), [&](const char* fast) { return name == fast; });
  return k;
}

double measure_dgemm_gflops(double seconds) {
  constexpr int n = 1024;
  std::vector<double> a(size_t(n) * n, 1.0), b(size_t(n) * n, 0.5), c(size_t(n) * n, 0.0);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  double elapsed = 0;
  long products = 0;
  do {
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, a.data(), n, b.data(), n, 0.0, c.data(), n);
    ++products;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  return 2.0 * n * n * double(n) * double(products) / elapsed / 1e9;
}

}  // namespace tw::base
