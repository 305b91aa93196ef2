// tw_blas_get_info (issue 9): the library names its BLAS, kernel and threads; on an x86 CPU with
// AVX2 the kernel is not one of OpenBLAS's generic ones (make test sets OPENBLAS_CORETYPE when
// OpenBLAS's own detection would pick one); dgemm speed on request; refusals.
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "thinwall/thinwall.h"

namespace {

// AVX2 and FMA among the first CPU's flags in /proc/cpuinfo (an oracle independent of the
// library's own __builtin_cpu_supports check).
bool cpu_has_avx2() {
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("flags", 0) == 0) {
      std::istringstream words(line.substr(line.find(':') + 1));
      bool avx2 = false, fma = false;
      for (std::string flag; words >> flag;) avx2 |= flag == "avx2", fma |= flag == "fma";
      return avx2 && fma;
    }
  return false;
}

tw_blas_info blas_info(double seconds = 0) {
  tw_blas_info info{};
  info.struct_size = sizeof info;
  EXPECT_EQ(tw_blas_get_info(seconds, &info), TW_OK) << tw_last_error();
  return info;
}

TEST(BlasKernel, NamesTheLibraryKernelAndThreads) {
  const tw_blas_info info = blas_info();
  EXPECT_NE(std::string(info.library).find("openblas"), std::string::npos) << info.library;
  EXPECT_NE(std::string(info.config).find("OpenBLAS"), std::string::npos) << info.config;
  EXPECT_GT(std::strlen(info.core), 0u);
  EXPECT_GE(info.threads, 1);
  EXPECT_EQ(info.dgemm_gflops, 0.0) << "no measurement unless asked";
  EXPECT_EQ(std::strlen(info.recommended_core) > 0, cpu_has_avx2()) << info.recommended_core;
}

TEST(BlasKernel, IsNotGenericOnACpuWithAvx2) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "the CPU has no AVX2: no kernel is generic on it";
  const tw_blas_info info = blas_info();
  for (const char* generic : {"Prescott", "Katmai", "Core2", "Penryn", "Nehalem", "Atom", "Barcelona"})
    EXPECT_STRCASENE(info.core, generic);
  EXPECT_EQ(info.generic, 0) << "OpenBLAS runs '" << info.core << "'; start with OPENBLAS_CORETYPE="
                             << info.recommended_core << " (make test sets it)";
}

TEST(BlasKernel, MeasuresDgemmWhenAsked) {
  EXPECT_GT(blas_info(0.05).dgemm_gflops, 0.0);
}

TEST(BlasKernel, RefusesBadArguments) {
  EXPECT_EQ(tw_blas_get_info(0, nullptr), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("tw_blas_get_info: info"), std::string::npos) << tw_last_error();
  tw_blas_info info{};
  info.struct_size = sizeof info;
  EXPECT_EQ(tw_blas_get_info(-1, &info), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("dgemm_seconds"), std::string::npos) << tw_last_error();
  info.struct_size = sizeof info + 8;
  EXPECT_EQ(tw_blas_get_info(0, &info), TW_ERR_INVALID_ARGUMENT);
}

}  // namespace
