// Replays every seed (tests/fuzz/corpus/<target>/) and every past finding
// (tests/fuzz/regressions/<target>/) through the fuzz targets' bodies in the normal builds, the
// ASan + UBSan one included: a file that crashed once must stay a clean refusal or a success.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../fuzz/targets.hpp"

namespace {

namespace fs = std::filesystem;

// Feeds each file of corpus/<target> and regressions/<target> to body; returns the count.
size_t replay(const std::string& target, void (*body)(const uint8_t*, size_t)) {
  size_t files = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path folder = fs::path(TW_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
    if (!fs::is_directory(folder)) continue;
    std::vector<fs::path> paths;
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_regular_file()) paths.push_back(entry.path());
    std::sort(paths.begin(), paths.end());
    for (const auto& path : paths) {
      SCOPED_TRACE(path.string());
      std::ifstream in(path, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      body(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      ++files;
    }
  }
  return files;
}

}  // namespace

TEST(FuzzRegressions, MeshReaders) { EXPECT_GT(replay("fuzz_mesh", tw_fuzz::mesh_file), 0u); }
TEST(FuzzRegressions, UrdfWithOverride) { EXPECT_GT(replay("fuzz_urdf", tw_fuzz::urdf_with_override), 0u); }
TEST(FuzzRegressions, Twmap) { EXPECT_GT(replay("fuzz_twmap", tw_fuzz::twmap_file), 0u); }
TEST(FuzzRegressions, PluginAnswer) { EXPECT_GT(replay("fuzz_plugin_answer", tw_fuzz::plugin_answer), 0u); }
