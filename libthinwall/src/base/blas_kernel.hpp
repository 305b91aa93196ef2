// Which BLAS the library runs on: OpenBLAS's kernel, the kernel the CPU's feature flags call
// for, and a dgemm speed measurement (issue 9: a generic kernel costs 3-10x in the map).
#pragma once
#include <string>

namespace tw::base {

struct BlasKernel {
  std::string library;           // file of the loaded OpenBLAS
  std::string config;            // openblas_get_config()
  std::string core;              // openblas_get_corename(): the kernel in use
  std::string recommended_core;  // the kernel the CPU's flags call for; empty without AVX2
  bool generic = false;          // the kernel leaves the CPU's AVX2 / AVX-512 unused
  int threads = 1;               // OpenBLAS threads
};

// The BLAS the library runs on, read from OpenBLAS and the CPU's feature flags.
BlasKernel blas_kernel();

// GFLOP/s of square dgemm products (n = 1024) repeated for about `seconds` on the current
// OpenBLAS threads.
double measure_dgemm_gflops(double seconds);

}  // namespace tw::base
