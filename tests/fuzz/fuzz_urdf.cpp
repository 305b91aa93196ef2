// libFuzzer entry of tw_fuzz::urdf_with_override (targets.hpp); see docs/fuzzing.md.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tw_fuzz::urdf_with_override(data, size);
  return 0;
}
