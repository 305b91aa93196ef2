// The fuzz targets' bodies, shared by the libFuzzer executables (fuzz_*.cpp) and by the
// regression test that replays tests/fuzz/corpus and tests/fuzz/regressions in every build
// (tests/c/internal_fuzz_regressions.cpp). Each takes arbitrary bytes; a refusal is a tw_status
// with a message, anything else (a crash, a sanitizer report, a foreign exception, a hang) is a
// finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "io/twmap.hpp"
#include "plugin/registry.hpp"
#include "thinwall/thinwall.h"

namespace tw_fuzz {

// A folder of this process for the temporary input files (the readers take paths).
inline const std::string& scratch() {
  static const std::string folder = [] {
    char pattern[] = "/tmp/tw_fuzz_XXXXXX";
    const char* made = ::mkdtemp(pattern);
    return std::string(made ? made : "/tmp");
  }();
  return folder;
}

inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

// A status must come with a message; TW_ERR_INTERNAL means a foreign exception got out.
inline void expect_clean_refusal(tw_status status) {
  if (status == TW_OK) return;
  if (status == TW_ERR_INTERNAL || tw_last_error()[0] == '\0') __builtin_trap();
}

// The mesh formats, by the selector byte modulo 7: 0 stl, 1 obj, 2 ply, 3 off (checked first, or
// read by thinwall itself), 4 glb, 5 gltf, 6 dae (assimp alone, after the glTF 2 checks).
inline constexpr const char* kMeshExtensions[] = {".stl", ".obj", ".ply", ".off", ".glb", ".gltf", ".dae"};
inline constexpr size_t kMeshFormats = 7, kFirstAssimpOnlyFormat = 4;

// Mesh readers: the first byte picks the format (so one corpus covers them all), among the
// formats [first, kMeshFormats) (a selector below first wraps into them), the rest is the file;
// cleaning runs with the unit check off so that any geometry goes through it.
inline void mesh_file_from(size_t first, const uint8_t* data, size_t size) {
  if (size < 1) return;
  size_t format = data[0] % kMeshFormats;
  if (format < first) format = first + format % (kMeshFormats - first);
  const std::string path = write_input(std::string("input") + kMeshExtensions[format], data + 1, size - 1);
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  o.check_units = 0;
  tw_mesh mesh = nullptr;
  expect_clean_refusal(tw_mesh_load(path.c_str(), &o, &mesh));
  tw_mesh_release(mesh);
}

// Every mesh format (fuzz_mesh, in CI).
inline void mesh_file(const uint8_t* data, size_t size) { mesh_file_from(0, data, size); }

// Only the formats assimp alone reads, glb, gltf and dae (fuzz_mesh_assimp, for longer runs on
// them; same corpus and selector bytes as fuzz_mesh).
inline void mesh_file_assimp(const uint8_t* data, size_t size) { mesh_file_from(kFirstAssimpOnlyFormat, data, size); }

// The URDF loader with an override file: the bytes before the first NUL are the URDF, those
// after it (when there is a NUL) the override JSON.
inline void urdf_with_override(const uint8_t* data, size_t size) {
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t urdf_size = nul ? static_cast<size_t>(nul - data) : size;
  const std::string urdf = write_input("gripper.urdf", data, urdf_size);
  const std::string config = nul ? write_input("override.json", nul + 1, size - urdf_size - 1) : std::string();
  tw_gripper_options o;
  tw_gripper_options_default(&o);
  o.config_path = nul ? config.c_str() : nullptr;
  tw_gripper gripper = nullptr;
  expect_clean_refusal(tw_gripper_load(urdf.c_str(), &o, &gripper));
  tw_gripper_release(gripper);
}

// The .twmap reader. A file without the magic is taken as a payload and given a valid header
// (size and checksum), so the fuzzer reaches the array checks instead of the checksum.
inline void twmap_file(const uint8_t* data, size_t size) {
  static const char kMagic[8] = {'T', 'W', 'M', 'A', 'P', '\r', '\n', '\x1a'};
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size < 8 || std::memcmp(data, kMagic, 8) != 0) {
    std::string header(32, '\0');
    const uint32_t version = tw::io::kTwmapVersion;
    const uint64_t payload = size, checksum = tw::io::fnv1a64(data, size);
    std::memcpy(&header[0], kMagic, 8);
    std::memcpy(&header[8], &version, 4);
    std::memcpy(&header[16], &payload, 8);
    std::memcpy(&header[24], &checksum, 8);
    bytes = header + bytes;
  }
  const std::string path = write_input("input.twmap", reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  tw_stiffness_map map = nullptr;
  expect_clean_refusal(tw_stiffness_map_load(path.c_str(), &map));
  tw_stiffness_map_release(map);
}

// The check of a plugin's answer: the bytes fill a result (up to 16 weights, overlap, normal,
// point, area) for a query of that many points.
inline void plugin_answer(const uint8_t* data, size_t size) {
  if (size < 1) return;
  const int32_t points = data[0] % 17;
  double weights[16] = {};
  tw_contact_result result{};
  result.struct_size = sizeof result;
  result.weights = weights;
  double* fields[] = {&result.overlap, &result.normal[0], &result.normal[1], &result.normal[2], &result.point[0],
                      &result.point[1], &result.point[2], &result.area};
  size_t at = 1;
  auto next = [&](double* out) {
    if (at + sizeof(double) > size) return;
    std::memcpy(out, data + at, sizeof(double));
    at += sizeof(double);
  };
  for (int32_t i = 0; i < points; ++i) next(&weights[i]);
  for (double* field : fields) next(field);
  tw_contact_query query{};
  query.struct_size = sizeof query;
  query.point_count = points;
  const std::string problem = tw::plugin::answer_problem(query, result);
  if (problem.empty() && !(result.area >= 0 && result.overlap >= 0 && result.overlap <= 1)) __builtin_trap();
}

}  // namespace tw_fuzz
