// A corpus of malformed mesh files generated here: each gets a clear error naming the file,
// never a crash or a huge allocation (this test also runs under ASan + UBSan).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesh_fixtures.hpp"
#include "thinwall/thinwall.h"

namespace {

struct Case {
  std::string name;     // file name (its extension selects the reader)
  std::string content;  // bytes
  tw_status expected;
  std::string says;  // a part of the message besides the path
};

std::string binary_stl(uint32_t claimed, const std::vector<float>& coordinates) {
  std::string data(80, 'x');
  data.append(reinterpret_cast<const char*>(&claimed), 4);
  for (size_t t = 0; t + 9 <= coordinates.size(); t += 9) {
    const float normal[3] = {0, 0, 1};
    data.append(reinterpret_cast<const char*>(normal), 12);
    data.append(reinterpret_cast<const char*>(&coordinates[t]), 36);
    data.append(2, '\0');
  }
  return data;
}

std::string random_bytes(size_t n, unsigned seed) {
  std::mt19937 generator(seed);
  std::string data(n, '\0');
  for (char& c : data) c = static_cast<char>(generator() & 0xff);
  return data;
}

std::string ascii_stl(const std::string& a, const std::string& b, const std::string& c) {
  return "solid t\nfacet normal 0 0 1\nouter loop\nvertex " + a + "\nvertex " + b + "\nvertex " + c +
         "\nendloop\nendfacet\nendsolid t\n";
}

// An ASCII STL box (12 facets) of the given side, lowest corner at the origin.
std::string ascii_stl_box(double side) {
  std::string text = "solid box\n";
  auto corner = [&](int i) {
    return std::to_string(side * (i & 1)) + " " + std::to_string(side * ((i >> 1) & 1)) + " " +
           std::to_string(side * ((i >> 2) & 1));
  };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    for (int t = 0; t < 2; ++t)
      text += "facet normal 0 0 0\nouter loop\nvertex " + corner(q[0]) + "\nvertex " + corner(q[1 + t]) +
              "\nvertex " + corner(q[2 + t]) + "\nendloop\nendfacet\n";
  return text + "endsolid box\n";
}

std::vector<Case> corpus() {
  const std::vector<float> triangle = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  std::vector<float> two = triangle;
  two.insert(two.end(), triangle.begin(), triangle.end());
  const std::vector<float> nan_triangle = {0, 0, 0, NAN, 0, 0, 0, 0.1f, 0};
  const std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex 10000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
  const std::string ten_million_gltf =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
      R"("buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":12}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":10000000,"type":"VEC3"}]})";
  return {
      {"empty.stl", "", TW_ERR_PARSE, "empty"},
      {"empty.obj", "", TW_ERR_PARSE, "empty"},
      {"empty.off", "", TW_ERR_PARSE, "empty"},
      {"blank.off", "\n\n  \n", TW_ERR_PARSE, "empty"},
      {"tiny.stl", "abc", TW_ERR_PARSE, "not an STL"},
      {"truncated.stl", binary_stl(12, two), TW_ERR_PARSE, "claims 12 triangles"},
      {"ten_million.stl", binary_stl(10000000, two), TW_ERR_PARSE, "claims 10000000 triangles"},
      {"header_only.stl", binary_stl(0, {}), TW_ERR_PARSE, ""},
      {"random.stl", random_bytes(4096, 1), TW_ERR_PARSE, ""},
      {"random.obj", random_bytes(4096, 2), TW_ERR_PARSE, ""},
      {"random.ply", random_bytes(4096, 3), TW_ERR_PARSE, ""},
      {"random.off", random_bytes(4096, 4), TW_ERR_PARSE, ""},
      {"random.glb", random_bytes(4096, 5), TW_ERR_PARSE, ""},
      {"random.dae", random_bytes(4096, 6), TW_ERR_PARSE, ""},
      {"nan_binary.stl", binary_stl(1, nan_triangle), TW_ERR_PARSE, "non-finite"},
      {"nan_ascii.stl", ascii_stl("0 0 0", "nan 0 0", "0 0.1 0"), TW_ERR_PARSE, "non-finite"},
      {"inf_ascii.stl", ascii_stl("0 0 0", "0.1 0 0", "0 inf 0"), TW_ERR_PARSE, "non-finite"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 0.1 0\nf 1 2 3\n", TW_ERR_PARSE, "non-finite"},
      {"inf.obj", "v 0 0 0\nv 0.1 0 0\nv 0 -inf 0\nf 1 2 3\n", TW_ERR_PARSE, "non-finite"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 0.1 0\n3 0 1 2\n", TW_ERR_PARSE, "non-finite"},
      {"past_end.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 9\n", TW_ERR_PARSE, ""},
      {"negative_past.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf -1 -2 -9\n", TW_ERR_PARSE, ""},
      {"past_end.off", "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 7\n", TW_ERR_PARSE, "uses vertex 7"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 -1 2\n", TW_ERR_PARSE, "uses vertex -1"},
      {"short.off", "OFF\n3 2 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n", TW_ERR_PARSE, "face 1 is missing"},
      {"ten_million.off", "OFF\n10000000 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n", TW_ERR_PARSE, "10000000 vertices"},
      {"ten_million.ply", ply_header, TW_ERR_PARSE, "truncated"},
      {"huge_index.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0\n"
       "3 0 44444444444444444444444444444444444440 2\n",
       TW_ERR_PARSE, "PLY face 0 uses vertex"},
      {"ten_million.gltf", ten_million_gltf, TW_ERR_PARSE, "runs past the end of bufferView 0"},
      {"vertices_only.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n", TW_ERR_PARSE, "no faces"},
      {"garbage_after_solid.stl", "solid x\nthis is not a facet\n", TW_ERR_PARSE, ""},
      {"single_tiny_triangle.obj", "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nf 1 2 3\n", TW_ERR_MESH, "below min_extent"},
      {"millimetres.stl", ascii_stl_box(100), TW_ERR_MESH, "scale option to 0.001"},
      {"all_same_point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n", TW_ERR_MESH, "coincide"},
  };
}

struct Corpus : tw_test::TempFolder {
  Corpus() : TempFolder("tw_mesh_corpus_") {}
  std::string write(const Case& c) { return write_file(c.name, c.content); }
};

}  // namespace

TEST_F(Corpus, EveryMalformedFileGetsAClearError) {
  for (const Case& c : corpus()) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c);
    tw_mesh mesh = reinterpret_cast<tw_mesh>(0x1);
    const tw_status status = tw_mesh_load(path.c_str(), nullptr, &mesh);
    const std::string message = tw_last_error();
    std::printf("%-26s %-16s %s\n", c.name.c_str(), tw_status_name(status), message.c_str());
    EXPECT_EQ(status, c.expected) << tw_status_name(status) << ": " << message;
    EXPECT_EQ(mesh, nullptr);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << message;
    if (status == TW_OK) tw_mesh_release(mesh);
  }
}

TEST_F(Corpus, TheSameFilesLoadOnceRepaired) {
  // The refused millimetre box loads with scale 0.001; the tiny triangle without the unit check.
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  o.scale = 0.001;
  tw_mesh mesh = nullptr;
  const std::string box = write({"millimetres.stl", ascii_stl_box(100), TW_OK, ""});
  ASSERT_EQ(tw_mesh_load(box.c_str(), &o, &mesh), TW_OK) << tw_last_error();
  tw_mesh_report r;
  r.struct_size = sizeof r;
  ASSERT_EQ(tw_mesh_get_report(mesh, &r), TW_OK);
  EXPECT_EQ(r.watertight, 1);
  EXPECT_EQ(r.input_vertices, 36);  // an STL stores three vertices per facet
  EXPECT_EQ(r.welded_vertices, 28);
  EXPECT_NEAR(r.extent[0], 0.1, 1e-9);
  tw_mesh_release(mesh);
  tw_mesh_options_default(&o);
  o.check_units = 0;
  const std::string tiny = write({"tiny.obj", "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nf 1 2 3\n", TW_OK, ""});
  ASSERT_EQ(tw_mesh_load(tiny.c_str(), &o, &mesh), TW_OK) << tw_last_error();
  tw_mesh_release(mesh);
  // A well-formed binary STL of two triangles (the second reversed: a closed sliver pair) loads.
  const std::string ok = write({"two.stl", binary_stl(2, {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0, 0, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f}), TW_OK, ""});
  ASSERT_EQ(tw_mesh_load(ok.c_str(), nullptr, &mesh), TW_OK) << tw_last_error();
  tw_mesh_release(mesh);
}
