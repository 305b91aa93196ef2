// libFuzzer entry of tw_fuzz::mesh_file (targets.hpp); see docs/fuzzing.md.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tw_fuzz::mesh_file(data, size);
  return 0;
}
