// Hostile input, one test per class of issue 11 (each failed before its fix): operations whose
// result is empty, special files, unbounded parameters, loaded arrays that are validated, kinematic
// trees, outputs onto special files, temporaries. Runs under ASan + UBSan too.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../fuzz/targets.hpp"
#include "gripper/collision.hpp"
#include "gripper/model.hpp"
#include "mesh_fixtures.hpp"
#include "thinwall/thinwall.h"

namespace {

namespace fs = std::filesystem;

struct Hostile : tw_test::TempFolder {
  Hostile() : TempFolder("tw_hostile_") {}
  // The status of a call, with its message kept for the assertion output.
  static std::string message() { return tw_last_error(); }
  tw_stiffness_map map_of_cube() {
    const tw_test::Arrays c = tw_test::cube();
    tw_mesh mesh = nullptr;
    EXPECT_EQ(tw_mesh_create(c.v.data(), c.nv(), c.f.data(), c.nf(), nullptr, &mesh), TW_OK) << message();
    std::vector<double> stiffness(c.nv(), 100.0);
    stiffness[0] = INFINITY;
    std::vector<int32_t> partner(c.nv(), -1);
    partner[1] = 6, partner[6] = 1;
    tw_stiffness_map map = nullptr;
    EXPECT_EQ(tw_stiffness_map_from_arrays(mesh, stiffness.data(), partner.data(), 10.0, &map), TW_OK) << message();
    tw_mesh_release(mesh);
    return map;
  }
};

// A .twmap payload (after the 32-byte header) with one int32 or double changed; the header's
// size and checksum are recomputed by the fuzz target's wrapper, as an attacker would.
std::string payload_of(const std::string& file) { return file.substr(32); }

tw_status load_payload(const std::string& payload) {
  tw_fuzz::twmap_file(reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
  const std::string path = tw_fuzz::scratch() + "/input.twmap";
  tw_stiffness_map map = nullptr;
  const tw_status status = tw_stiffness_map_load(path.c_str(), &map);
  tw_stiffness_map_release(map);
  return status;
}

}  // namespace

// Crashes: cleaning that leaves no face (all degenerate) used to segfault in drop_duplicate_faces.
TEST_F(Hostile, EveryCleaningStepHandlesAnEmptyResult) {
  const double v[] = {0, 0, 0, 0.01, 0, 0, 0, 0.01, 0};
  const int32_t f[] = {0, 0, 1};
  tw_mesh mesh = nullptr;
  EXPECT_EQ(tw_mesh_create(v, 3, f, 1, nullptr, &mesh), TW_ERR_MESH);
  EXPECT_NE(message().find("no faces left"), std::string::npos) << message();
  const std::string stl = write_file("collinear.stl",
                                     "solid c\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.05 0 0\n"
                                     "vertex 0.1 0 0\nendloop\nendfacet\nendsolid c\n");
  EXPECT_EQ(tw_mesh_load(stl.c_str(), nullptr, &mesh), TW_ERR_MESH);
  EXPECT_NE(message().find("collinear.stl"), std::string::npos) << message();
  // Without cleaning, a mesh of zero-area faces only is refused too (nothing could be computed on it).
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  o.clean = 0;
  const double line[] = {0, 0, 0, 0.05, 0, 0, 0.1, 0, 0};
  const int32_t one[] = {0, 1, 2};
  EXPECT_EQ(tw_mesh_create(line, 3, one, 1, &o, &mesh), TW_ERR_MESH);
  EXPECT_NE(message().find("zero area"), std::string::npos) << message();
}

// Hangs and leftovers: a FIFO, a directory and a device are refused by type before any read.
TEST_F(Hostile, SpecialFilesAreRefusedByTypeBeforeReading) {
  const std::string fifo = (dir / "pipe.twmap").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  tw_stiffness_map map = nullptr;
  EXPECT_EQ(tw_stiffness_map_load(fifo.c_str(), &map), TW_ERR_IO);
  EXPECT_NE(message().find("FIFO"), std::string::npos) << message();
  EXPECT_EQ(tw_stiffness_map_load(dir.c_str(), &map), TW_ERR_IO);  // was TW_ERR_INTERNAL
  EXPECT_NE(message().find("directory"), std::string::npos) << message();
  EXPECT_EQ(tw_stiffness_map_load("/dev/zero", &map), TW_ERR_IO);  // was read whole
  EXPECT_NE(message().find("character device"), std::string::npos) << message();
  tw_mesh mesh = nullptr;
  const std::string fifo_mesh = (dir / "pipe.stl").string();
  ASSERT_EQ(::mkfifo(fifo_mesh.c_str(), 0600), 0);
  EXPECT_EQ(tw_mesh_load(fifo_mesh.c_str(), nullptr, &mesh), TW_ERR_IO);
  tw_gripper gripper = nullptr;
  const std::string fifo_urdf = (dir / "pipe.urdf").string();
  ASSERT_EQ(::mkfifo(fifo_urdf.c_str(), 0600), 0);
  EXPECT_EQ(tw_gripper_load(fifo_urdf.c_str(), nullptr, &gripper), TW_ERR_IO);
  EXPECT_NE(message().find("FIFO"), std::string::npos) << message();
}

// Hangs: assimp built a ~36 KB mesh per usemtl line (minutes and gigabytes for 100k lines); the
// OBJ reader drops materials, objects and groups, which the geometry does not depend on.
TEST_F(Hostile, ObjWithManyMaterialSwitchesLoadsAsGeometry) {
  std::string obj = "mtllib none.mtl\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n";
  for (int k = 0; k < 100000; ++k) obj += "usemtl m" + std::to_string(k) + "\ng g" + std::to_string(k) + "\nf 1 2 3\n";
  obj += "f 1 3 4\nf 1 4 2\nf 2 4 3\n";
  const std::string path = write_file("materials.obj", obj);
  tw_mesh mesh = nullptr;
  ASSERT_EQ(tw_mesh_load(path.c_str(), nullptr, &mesh), TW_OK) << message();
  int32_t nv = 0, nf = 0;
  ASSERT_EQ(tw_mesh_size(mesh, &nv, &nf), TW_OK);
  EXPECT_EQ(nf, 4);  // the 100000 copies of face 1 2 3 are duplicates
  tw_mesh_release(mesh);
}

// Hangs: assimp guessed the format of a .glb that is not glTF by its content, and its PLY reader
// spun forever on the PLY text inside (tests/fuzz/regressions/fuzz_mesh/ply_text_as_glb_hang,
// found by fuzz_mesh_assimp). A .glb/.gltf must be valid glTF 2 before assimp sees it, and no
// extension reaches an importer that does not claim it.
TEST_F(Hostile, AssimpGetsOnlyFilesOfTheFormatTheirExtensionNames) {
  std::ifstream in(fs::path(TW_SOURCE_DIR) / "tests/fuzz/regressions/fuzz_mesh/ply_text_as_glb_hang", std::ios::binary);
  std::string ply((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(ply.size(), 100u);
  ply.erase(0, 1);  // the fuzz target's format selector
  tw_mesh mesh = nullptr;
  const std::string glb = write_file("hang.glb", ply);
  EXPECT_EQ(tw_mesh_load(glb.c_str(), nullptr, &mesh), TW_ERR_PARSE);
  EXPECT_NE(message().find("hang.glb: not a valid glTF 2 file: the first 4 bytes are not the GLB magic"), std::string::npos)
      << message();
  const std::string gltf = write_file("hang.gltf", ply);
  EXPECT_EQ(tw_mesh_load(gltf.c_str(), nullptr, &mesh), TW_ERR_PARSE);
  EXPECT_NE(message().find("hang.gltf"), std::string::npos) << message();
  // Extensions that several importers (or none) claim went to content guessing too.
  for (const char* name : {"hang.xml", "hang.xyz", "hang"}) {
    const std::string path = write_file(name, ply);
    EXPECT_EQ(tw_mesh_load(path.c_str(), nullptr, &mesh), TW_ERR_PARSE) << name;
    EXPECT_NE(message().find(name), std::string::npos) << message();
  }
  // The GLB's structure: a length that is not the file's, a buffer file that is a FIFO.
  std::string header = std::string("glTF") + std::string("\x02\0\0\0", 4) + std::string("\x40\0\0\0", 4);
  const std::string short_glb = write_file("short.glb", header);
  EXPECT_EQ(tw_mesh_load(short_glb.c_str(), nullptr, &mesh), TW_ERR_PARSE);
  EXPECT_NE(message().find("length is 64 bytes but the file has 12"), std::string::npos) << message();
  ASSERT_EQ(::mkfifo((dir / "pipe.bin").c_str(), 0600), 0);
  const std::string fifo_buffer = write_file("fifo.gltf", R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":12,"uri":"pipe.bin"}]})");
  EXPECT_EQ(tw_mesh_load(fifo_buffer.c_str(), nullptr, &mesh), TW_ERR_IO);
  EXPECT_NE(message().find("FIFO"), std::string::npos) << message();
  // COLLADA: a letter in an index list made assimp append indices until memory ran out (12 GB
  // from 917 bytes; regressions/fuzz_mesh/collada_index_list_memory, found by fuzz_mesh_assimp).
  const std::string dae = write_file("letter.dae", "<?xml version=\"1.0\"?><COLLADA><p>0 2a1</p></COLLADA>");
  EXPECT_EQ(tw_mesh_load(dae.c_str(), nullptr, &mesh), TW_ERR_PARSE);
  EXPECT_NE(message().find("letter.dae: COLLADA <p> index list holds 'a'"), std::string::npos) << message();
  const std::string version1 = write_file("v1.gltf", R"({"asset":{"version":"1.0"}})");
  EXPECT_EQ(tw_mesh_load(version1.c_str(), nullptr, &mesh), TW_ERR_PARSE);
  EXPECT_NE(message().find("asset.version is '1.0', not 2.x"), std::string::npos) << message();
}

// Unbounded parameters: remesh_iterations is limited even when tw_mesh_remesh turns remeshing on.
TEST_F(Hostile, RemeshIterationsHaveALimit) {
  const tw_test::Arrays c = tw_test::cube();
  tw_mesh mesh = nullptr, out = nullptr;
  ASSERT_EQ(tw_mesh_create(c.v.data(), c.nv(), c.f.data(), c.nf(), nullptr, &mesh), TW_OK);
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  o.remesh_iterations = 1000000000;
  EXPECT_EQ(tw_mesh_remesh(mesh, 0.01, &o, &out), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(message().find("remesh_iterations"), std::string::npos) << message();
  tw_mesh_release(mesh);
}

// Silent acceptance: a .twmap whose checksum matches is still checked entry by entry.
TEST_F(Hostile, TwmapArraysAreValidatedWithTheElementNamed) {
  tw_stiffness_map map = map_of_cube();
  const std::string path = (dir / "cube.twmap").string();
  ASSERT_EQ(tw_stiffness_map_save(map, path.c_str()), TW_OK) << message();
  tw_stiffness_map_release(map);
  std::ifstream in(path, std::ios::binary);
  const std::string payload = payload_of(std::string((std::istreambuf_iterator<char>(in)), {}));
  ASSERT_EQ(load_payload(payload), TW_OK) << message();
  // Offsets: three strings (u64 length + bytes), force, nv, nf, vertices, faces, then the arrays.
  size_t at = 0;
  for (int s = 0; s < 3; ++s) {
    uint64_t n;
    std::memcpy(&n, payload.data() + at, 8);
    at += 8 + n;
  }
  const size_t nv = 8, nf = 12;
  const size_t stiffness = at + 8 + 4 + 4 + 24 * nv + 12 * nf;
  const size_t partner = stiffness + 8 * nv + 48 * nv, flags = partner + 8 * nv;
  auto with = [&](size_t offset, const void* value, size_t bytes) {
    std::string changed = payload;
    std::memcpy(&changed[offset], value, bytes);
    return changed;
  };
  const double nan = NAN, finite = 5.0;
  const int32_t self = 2, clamped = TW_MAP_CLAMPED;
  EXPECT_EQ(load_payload(with(stiffness + 8 * 3, &nan, 8)), TW_ERR_PARSE);
  EXPECT_NE(message().find("vertex 3"), std::string::npos) << message();
  EXPECT_EQ(load_payload(with(partner + 4 * 2, &self, 4)), TW_ERR_PARSE);
  EXPECT_NE(message().find("vertex 2: is its own partner"), std::string::npos) << message();
  EXPECT_EQ(load_payload(with(stiffness, &finite, 8)), TW_ERR_PARSE);  // vertex 0 is CLAMPED
  EXPECT_NE(message().find("CLAMPED"), std::string::npos) << message();
  EXPECT_EQ(load_payload(with(flags + 4 * 4, &clamped, 4)), TW_ERR_PARSE);  // CLAMPED, stiffness 100
  EXPECT_NE(message().find("vertex 4"), std::string::npos) << message();
  // Provenance JSON that does not parse (same length, so the offsets stay).
  std::string broken = payload;
  uint64_t first;
  std::memcpy(&first, payload.data(), 8);
  const size_t provenance = 8 + first + 8 + [&] { uint64_t n; std::memcpy(&n, payload.data() + 8 + first, 8); return n; }() + 8;
  broken[provenance] = '[';
  EXPECT_EQ(load_payload(broken), TW_ERR_PARSE);
  EXPECT_NE(message().find("provenance"), std::string::npos) << message();
}

// Silent acceptance: kinematic trees with two parents or a cycle, NaN numbers, non-UTF-8 names.
TEST_F(Hostile, UrdfTreesAndNumbersAreValidated) {
  auto urdf = [&](const std::string& body) {
    return write_file("g.urdf", "<robot name=\"g\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + body + "</robot>");
  };
  const std::string joint = "<joint name=\"%N\" type=\"fixed\"><parent link=\"%P\"/><child link=\"%C\"/></joint>";
  auto j = [&](const std::string& n, const std::string& p, const std::string& c) {
    std::string s = joint;
    s.replace(s.find("%N"), 2, n);
    s.replace(s.find("%P"), 2, p);
    s.replace(s.find("%C"), 2, c);
    return s;
  };
  tw_gripper gripper = nullptr;
  EXPECT_EQ(tw_gripper_load(urdf(j("j1", "a", "b") + j("j2", "a", "c") + j("j3", "b", "c")).c_str(), nullptr, &gripper),
            TW_ERR_PARSE);
  EXPECT_NE(message().find("link c"), std::string::npos) << message();
  EXPECT_EQ(tw_gripper_load(urdf(j("j1", "a", "b") + j("j2", "b", "c") + j("j3", "c", "b")).c_str(), nullptr, &gripper),
            TW_ERR_PARSE);
  const std::string nan_origin = write_file(
      "nan.urdf", "<robot name=\"g\"><link name=\"a\"><collision><origin xyz=\"nan 0 0\"/><geometry><box size=\"0.01 0.01 "
                  "0.01\"/></geometry></collision></link></robot>");
  EXPECT_EQ(tw_gripper_load(nan_origin.c_str(), nullptr, &gripper), TW_ERR_PARSE);
  const std::string words = write_file(
      "words.urdf", "<robot name=\"g\"><link name=\"a\"><collision><geometry><box size=\"a b\"/></geometry></collision>"
                    "</link></robot>");
  EXPECT_EQ(tw_gripper_load(words.c_str(), nullptr, &gripper), TW_ERR_PARSE);
  const std::string latin1 = write_file("latin1.urdf", "<robot name=\"g\"><link name=\"caf\xe9\"/></robot>");
  EXPECT_EQ(tw_gripper_load(latin1.c_str(), nullptr, &gripper), TW_ERR_PARSE);
  EXPECT_NE(message().find("UTF-8"), std::string::npos) << message();
}

// A link metres across (a unit mistake or a hostile URDF) is sampled coarser, not by the hundred
// million points (fuzz_urdf timeout): the samples stay within their budget, and their radius can still
// cover the sphere: N discs of radius rho cover the area 4 pi r^2 only if N pi rho^2 >= 4 pi r^2.
TEST_F(Hostile, HugeGripperLinkSamplingIsBounded) {
  const auto model = tw::gripper::parse_urdf(
      "<robot name=\"g\"><link name=\"a\"><collision><geometry><sphere radius=\"5\"/></geometry></collision>"
      "</link></robot>",
      dir.string(), "huge.urdf", tw::gripper::LoadOptions{});
  const tw::gripper::GripperCollision collision(*model);
  ASSERT_EQ(collision.elements.size(), 1u);
  const auto& samples = collision.elements[0].samples;
  EXPECT_LE(samples.leaf_count(), 200000u);
  EXPECT_GE(samples.leaf_radius(), std::sqrt(4 * 25.0 / static_cast<double>(samples.leaf_count())));
}

// Output: a symlink or a device node at the target is refused, never replaced or written through.
TEST_F(Hostile, OutputGoesOnlyOntoRegularFilesOrNewPaths) {
  tw_stiffness_map map = map_of_cube();
  const std::string target = write_file("target.txt", "keep me");
  const std::string link = (dir / "link.twmap").string();
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  EXPECT_EQ(tw_stiffness_map_save(map, link.c_str()), TW_ERR_IO);
  EXPECT_NE(message().find("symbolic link"), std::string::npos) << message();
  EXPECT_TRUE(fs::is_symlink(link));
  tw_mesh mesh = nullptr;
  ASSERT_EQ(tw_stiffness_map_mesh(map, &mesh), TW_OK);
  const std::string mesh_link = (dir / "link.stl").string();
  ASSERT_EQ(::symlink(target.c_str(), mesh_link.c_str()), 0);
  EXPECT_EQ(tw_mesh_save(mesh, mesh_link.c_str()), TW_ERR_IO);
  // A FIFO stands for any special file (a device node: the rename would have replaced it).
  const std::string fifo = (dir / "pipe.twmap").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(tw_stiffness_map_save(map, fifo.c_str()), TW_ERR_IO);
  EXPECT_NE(message().find("FIFO"), std::string::npos) << message();
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  fs::remove(fifo);
  // Saves onto new paths and regular files leave no temporary behind.
  const std::string fresh = (dir / "fresh.twmap").string();
  ASSERT_EQ(tw_stiffness_map_save(map, fresh.c_str()), TW_OK) << message();
  ASSERT_EQ(tw_stiffness_map_save(map, fresh.c_str()), TW_OK) << message();
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  tw_stiffness_map_release(map);
}
