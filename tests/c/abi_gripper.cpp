// The gripper, plugin and planner ABI (issue 5): URDF loading and errors, the derived parallel
// jaw of the shipped and the three real grippers, collision/distance queries, and the planner.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "thinwall/thinwall.h"

namespace fs = std::filesystem;

namespace {

std::string source(const std::string& relative) { return std::string(TW_SOURCE_DIR) + "/" + relative; }

tw_gripper load(const std::string& path, const tw_gripper_options* options = nullptr) {
  tw_gripper g = nullptr;
  EXPECT_EQ(tw_gripper_load(path.c_str(), options, &g), TW_OK) << tw_last_error();
  return g;
}

tw_gripper_info info_of(tw_gripper g) {
  tw_gripper_info info{};
  info.struct_size = sizeof info;
  EXPECT_EQ(tw_gripper_get_info(g, &info), TW_OK) << tw_last_error();
  return info;
}

tw_pad_info pad_of(tw_gripper g, int finger) {
  tw_pad_info pad{};
  pad.struct_size = sizeof pad;
  EXPECT_EQ(tw_gripper_pad(g, finger, &pad), TW_OK) << tw_last_error();
  return pad;
}

// A scratch folder removed at the end of the test.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("tw_gripper_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

// An ASCII STL unit cube (side 1, centred) for mesh-file tests.
std::string cube_stl() {
  std::string s = "solid cube\n";
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  auto corner = [](int i) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "vertex %g %g %g\n", i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
    return std::string(buffer);
  };
  for (const auto& q : quads)
    for (int t = 0; t < 2; ++t)
      s += "facet normal 0 0 0\nouter loop\n" + corner(q[0]) + corner(q[1 + t]) + corner(q[2 + t]) + "endloop\nendfacet\n";
  return s + "endsolid cube\n";
}

// A closed box mesh of the given size centred at the origin.
tw_mesh box_mesh(double sx, double sy, double sz) {
  std::vector<double> v;
  for (int i = 0; i < 8; ++i) {
    v.push_back((i & 1 ? 0.5 : -0.5) * sx);
    v.push_back((i & 2 ? 0.5 : -0.5) * sy);
    v.push_back((i & 4 ? 0.5 : -0.5) * sz);
  }
  const int32_t f[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  tw_mesh m = nullptr;
  EXPECT_EQ(tw_mesh_create(v.data(), 8, f, 12, &o, &m), TW_OK) << tw_last_error();
  return m;
}

// A closed cylinder (axis z, base at z = 0) of radius r and height h, n segments, k rings.
tw_mesh cylinder_mesh(double r, double h, int n, int k) {
  std::vector<double> v;
  std::vector<int32_t> f;
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      v.insert(v.end(), {r * std::cos(a), r * std::sin(a), h * j / k});
    }
  const int32_t bottom = static_cast<int32_t>(v.size() / 3), top = bottom + 1;
  v.insert(v.end(), {0, 0, 0, 0, 0, h});
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t a = j * n + i, b = j * n + (i + 1) % n, c = a + n, d = b + n;
      f.insert(f.end(), {a, b, d, a, d, c});
    }
  for (int i = 0; i < n; ++i) {
    f.insert(f.end(), {bottom, (i + 1) % n, i});
    f.insert(f.end(), {top, k * n + i, k * n + (i + 1) % n});
  }
  tw_mesh_options o;
  tw_mesh_options_default(&o);
  tw_mesh m = nullptr;
  EXPECT_EQ(tw_mesh_create(v.data(), static_cast<int32_t>(v.size() / 3), f.data(), static_cast<int32_t>(f.size() / 3), &o, &m),
            TW_OK)
      << tw_last_error();
  return m;
}

// A stiffness map on a mesh: uniform stiffness, partners from the antipodes.
tw_stiffness_map uniform_map(tw_mesh mesh, double stiffness) {
  int32_t nv = 0, nf = 0;
  tw_mesh_size(mesh, &nv, &nf);
  std::vector<int32_t> partner(nv);
  tw_antipode_options ao;
  tw_antipode_options_default(&ao);
  EXPECT_EQ(tw_mesh_antipodes(mesh, &ao, partner.data(), nullptr, nullptr, nullptr), TW_OK) << tw_last_error();
  std::vector<double> s(nv, stiffness);
  tw_stiffness_map map = nullptr;
  EXPECT_EQ(tw_stiffness_map_from_arrays(mesh, s.data(), partner.data(), 10.0, &map), TW_OK) << tw_last_error();
  return map;
}

void identity(double pose[16]) {
  for (int i = 0; i < 16; ++i) pose[i] = i % 5 == 0 ? 1 : 0;
}

}  // namespace

TEST(AbiGripper, ParallelPadDerivesItsRangeAndPads) {
  tw_gripper g = load(source("grippers/parallel_pad/parallel_pad.urdf"));
  ASSERT_NE(g, nullptr);
  const auto info = info_of(g);
  EXPECT_NEAR(info.width_min, 0.0, 1e-9);
  EXPECT_NEAR(info.width_max, 0.100, 1e-9);
  EXPECT_STREQ(info.closing_joint, "finger_joint");
  EXPECT_NEAR(std::fabs(info.closing[1]), 1.0, 1e-12);  // closing along y
  EXPECT_NEAR(info.approach[2], 1.0, 1e-12);            // approach along +z
  for (int f = 0; f < 2; ++f) {
    const auto pad = pad_of(g, f);
    EXPECT_NEAR(pad.width, 0.020, 1e-9) << "finger " << f;
    EXPECT_NEAR(pad.height, 0.020, 1e-9) << "finger " << f;
  }
  // TCP at the middle of the pads: 30 mm joint origin + 60 mm pad centre along z.
  double tcp[16];
  ASSERT_EQ(tw_gripper_tcp(g, 0.05, tcp), TW_OK);
  EXPECT_NEAR(tcp[11], 0.09, 1e-12);
  // Joint values at 60 mm: each finger 30 mm, the mimic equal.
  std::vector<double> q(info.joint_count);
  ASSERT_EQ(tw_gripper_joint_values(g, 0.06, q.data()), TW_OK);
  EXPECT_NEAR(q[0], 0.03, 1e-12);
  EXPECT_NEAR(q[1], 0.03, 1e-12);
  EXPECT_EQ(tw_gripper_joint_values(g, 0.11, q.data()), TW_ERR_INVALID_ARGUMENT);  // wider than the range
  tw_gripper_release(g);
}

TEST(AbiGripper, TwoTipOverrideGivesPointPads) {
  tw_gripper g = load(source("grippers/two_tip/two_tip.urdf"));
  ASSERT_NE(g, nullptr);
  const auto info = info_of(g);
  EXPECT_NEAR(info.width_max, 0.100, 1e-9);
  EXPECT_NE(std::string(info.derivation).find("two_tip.gripper.json"), std::string::npos) << info.derivation;
  EXPECT_EQ(pad_of(g, 0).width, 0.0);
  tw_gripper_release(g);
}

// Reference widths: the pad geometry of each URDF (assets/MANIFEST.md), within 2 mm.
TEST(AbiGripper, RealGrippersWidthRangeMatchesPadGeometry) {
  TW_REQUIRE_ASSETS();
  struct Case {
    const char* urdf;
    double lo, hi;
    const char* pad0;
  } cases[] = {{"grippers/franka_panda_hand/panda_hand.urdf", 0.0, 0.080, "panda_rightfinger"},
               {"grippers/robotiq_2f_85/robotiq_2f_85.urdf", 0.0015, 0.086, "left_inner_finger_pad"},
               {"grippers/schunk_wsg50/wsg_50.urdf", 0.0, 0.104, "finger_left"}};
  for (const auto& c : cases) {
    tw_gripper g = load(tw_test::asset(c.urdf));
    ASSERT_NE(g, nullptr) << c.urdf;
    const auto info = info_of(g);
    EXPECT_NEAR(info.width_min, c.lo, 0.002) << c.urdf;
    EXPECT_NEAR(info.width_max, c.hi, 0.002) << c.urdf;
    EXPECT_STREQ(pad_of(g, 0).link, c.pad0) << c.urdf;
    EXPECT_NEAR(std::fabs(info.closing[0]) + std::fabs(info.closing[1]), 1.0, 1e-6) << c.urdf << ": horizontal closing axis";
    EXPECT_NEAR(info.approach[2], 1.0, 1e-6) << c.urdf;
    // JSON whitespace is not meaning: "config":null and "config": null are the same member.
    EXPECT_TRUE(std::regex_search(info.derivation, std::regex("\"config\":\\s*null"))) << "no override used";
    tw_gripper_release(g);
  }
}

TEST(AbiGripper, FrankaSelfCollisionLinkIgnored) {
  TW_REQUIRE_ASSETS();
  tw_gripper g = load(tw_test::asset("grippers/franka_panda_hand/panda_hand.urdf"));
  ASSERT_NE(g, nullptr);
  const auto info = info_of(g);
  bool found = false;
  for (int i = 0; i < info.link_count; ++i) {
    const char* name = nullptr;
    int32_t ignored = 0;
    ASSERT_EQ(tw_gripper_link(g, i, &name, &ignored), TW_OK);
    if (std::string(name) == "panda_hand_sc") {
      found = true;
      EXPECT_EQ(ignored, 1);
    } else {
      EXPECT_EQ(ignored, 0) << name;
    }
  }
  EXPECT_TRUE(found);
  tw_gripper_release(g);
}

TEST(AbiGripper, RobotiqWidthInvertsTheLinkage) {
  TW_REQUIRE_ASSETS();
  tw_gripper g = load(tw_test::asset("grippers/robotiq_2f_85/robotiq_2f_85.urdf"));
  ASSERT_NE(g, nullptr);
  const auto info = info_of(g);
  std::vector<double> q(info.joint_count);
  for (double w : {0.01, 0.033, 0.05, 0.0801}) {
    ASSERT_EQ(tw_gripper_joint_values(g, w, q.data()), TW_OK) << tw_last_error();
    double back = 0;
    ASSERT_EQ(tw_gripper_width_at(g, q[0], &back), TW_OK);
    EXPECT_NEAR(back, w, 1e-7) << "width -> finger_joint -> width";
  }
  tw_gripper_release(g);
}

TEST(AbiGripper, MalformedUrdfIsParseErrorNamingTheFile) {
  Scratch s;
  const std::string path = s.write("broken.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  tw_gripper g = nullptr;
  EXPECT_EQ(tw_gripper_load(path.c_str(), nullptr, &g), TW_ERR_PARSE);
  EXPECT_EQ(g, nullptr);
  EXPECT_NE(std::string(tw_last_error()).find("broken.urdf"), std::string::npos) << tw_last_error();
  const std::string joint_to_nowhere = s.write(
      "dangling.urdf", "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/>"
                       "<child link=\"nowhere\"/></joint></robot>");
  EXPECT_EQ(tw_gripper_load(joint_to_nowhere.c_str(), nullptr, &g), TW_ERR_PARSE);
  EXPECT_NE(std::string(tw_last_error()).find("dangling.urdf"), std::string::npos) << tw_last_error();
}

// base/json.hpp's nesting limit: 100000 '[' in an override file are a parse error naming the
// file and the nesting, not a stack overflow; malformed JSON names the file too.
TEST(AbiGripper, DeeplyNestedOverrideIsParseErrorNotAStackOverflow) {
  Scratch s;
  const std::string urdf = source("grippers/parallel_pad/parallel_pad.urdf");
  tw_gripper_options o;
  tw_gripper_options_default(&o);
  const std::string deep = s.write("deep.gripper.json", "{\"approach\": " + std::string(100000, '[') + "}");
  o.config_path = deep.c_str();
  tw_gripper g = nullptr;
  EXPECT_EQ(tw_gripper_load(urdf.c_str(), &o, &g), TW_ERR_PARSE);
  EXPECT_EQ(g, nullptr);
  EXPECT_NE(std::string(tw_last_error()).find("deep.gripper.json"), std::string::npos) << tw_last_error();
  EXPECT_NE(std::string(tw_last_error()).find("nesting"), std::string::npos) << tw_last_error();
  const std::string broken = s.write("broken.gripper.json", "{\"approach\": [0, 0, 1}");
  o.config_path = broken.c_str();
  EXPECT_EQ(tw_gripper_load(urdf.c_str(), &o, &g), TW_ERR_PARSE);
  EXPECT_NE(std::string(tw_last_error()).find("broken.gripper.json"), std::string::npos) << tw_last_error();
  const std::string fine = s.write("fine.gripper.json", "{\"approach\": [0, 0, 1]}");
  o.config_path = fine.c_str();
  ASSERT_EQ(tw_gripper_load(urdf.c_str(), &o, &g), TW_OK) << tw_last_error();
  tw_gripper_release(g);
}

TEST(AbiGripper, MissingMeshIsIoErrorNamingTheMesh) {
  Scratch s;
  const std::string path = s.write(
      "gripper.urdf", "<robot name=\"x\"><link name=\"palm\"><collision><geometry><mesh filename=\"meshes/nothere.stl\"/>"
                      "</geometry></collision></link></robot>");
  tw_gripper g = nullptr;
  EXPECT_EQ(tw_gripper_load(path.c_str(), nullptr, &g), TW_ERR_IO);
  const std::string message = tw_last_error();
  EXPECT_NE(message.find("nothere.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("palm"), std::string::npos) << message;
}

// A gripper made of a package:// mesh palm and two primitive fingers, mimic chain of length 2.
TEST(AbiGripper, PackageUrisResolveAndMimicChainsFollow) {
  Scratch s;
  s.write("share/mypkg/meshes/cube.stl", cube_stl());
  const std::string urdf = s.write("robot/g.urdf", R"(<robot name="g">
  <link name="palm"><visual><geometry><mesh filename="package://mypkg/meshes/cube.stl" scale="0.04 0.1 0.02"/></geometry></visual></link>
  <link name="a"><collision><origin xyz="0 0.005 0.04"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 -0.005 0.04"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="c"/>
  <joint name="drive" type="prismatic"><parent link="palm"/><child link="a"/><origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="0" upper="0.03" effort="1" velocity="1"/></joint>
  <joint name="hidden" type="prismatic"><parent link="palm"/><child link="c"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="drive" multiplier="2" offset="0.001"/></joint>
  <joint name="follower" type="prismatic"><parent link="palm"/><child link="b"/><origin xyz="0 0 0.01"/><axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="hidden" multiplier="0.5" offset="-0.0005"/></joint>
</robot>)");
  tw_gripper g = nullptr;
  EXPECT_EQ(tw_gripper_load(urdf.c_str(), nullptr, &g), TW_ERR_IO) << "no package path given";
  EXPECT_NE(std::string(tw_last_error()).find("mypkg"), std::string::npos) << tw_last_error();
  tw_gripper_options o;
  tw_gripper_options_default(&o);
  const std::string share = (s.dir / "share").string();
  o.package_path = share.c_str();
  g = load(urdf, &o);
  ASSERT_NE(g, nullptr);
  const auto info = info_of(g);
  // follower = 0.5 (2 q + 0.001) - 0.0005 = q: the fingers move symmetrically, width = 2 q.
  EXPECT_NEAR(info.width_max, 0.06, 1e-9);
  std::vector<double> q(info.joint_count);
  ASSERT_EQ(tw_gripper_joint_values(g, 0.02, q.data()), TW_OK);
  std::map<std::string, double> by_name;
  for (int i = 0; i < info.joint_count; ++i) {
    tw_joint_info j{};
    j.struct_size = sizeof j;
    ASSERT_EQ(tw_gripper_joint(g, i, &j), TW_OK);
    by_name[j.name] = q[i];
  }
  EXPECT_NEAR(by_name["drive"], 0.01, 1e-12);
  EXPECT_NEAR(by_name["hidden"], 2 * 0.01 + 0.001, 1e-12);
  EXPECT_NEAR(by_name["follower"], 0.01, 1e-12);
  tw_gripper_release(g);
}

TEST(AbiGripper, PalmInsideTheObjectCollidesAndFarAwayDoesNot) {
  tw_gripper g = load(source("grippers/parallel_pad/parallel_pad.urdf"));
  tw_mesh big = box_mesh(0.4, 0.4, 0.4);  // the whole gripper fits inside: no surface touches
  ASSERT_NE(g, nullptr);
  double pose[16];
  identity(pose);
  int32_t hit = -1, link = -1;
  ASSERT_EQ(tw_gripper_collides(g, big, pose, 0.05, &hit, &link), TW_OK) << tw_last_error();
  EXPECT_EQ(hit, 1) << "gripper wholly inside a closed box";
  pose[11] = 1.0;  // 1 m above
  ASSERT_EQ(tw_gripper_collides(g, big, pose, 0.05, &hit, &link), TW_OK);
  EXPECT_EQ(hit, 0);
  // Pointing up, root 0.35 m above the centre: the palm's bottom (z = 0) is 0.15 m above the top.
  pose[11] = 0.35;
  double d = -1;
  ASSERT_EQ(tw_gripper_distance(g, big, pose, 0.05, -1, &d, &link), TW_OK);
  EXPECT_NEAR(d, 0.15, 1e-6);
  tw_mesh_release(big);
  tw_gripper_release(g);
}

// Planner on a closed cylinder, r = 30 mm, h = 120 mm, with the parallel_pad gripper.
class AbiPlanner : public ::testing::Test {
 protected:
  void SetUp() override {
    gripper = load(source("grippers/parallel_pad/parallel_pad.urdf"));
    mesh = cylinder_mesh(0.03, 0.12, 48, 24);
    map = uniform_map(mesh, 5000.0);
  }
  void TearDown() override {
    tw_stiffness_map_release(map);
    tw_mesh_release(mesh);
    tw_gripper_release(gripper);
  }
  std::vector<tw_grasp> plan(uint64_t seed, const char* contact = "flat_pad", int threads = 0) {
    tw_plan_options o;
    tw_plan_options_default(&o);
    o.seed = seed;
    o.contact = contact;
    o.threads = threads;
    o.rank.top = 10;
    tw_grasp_set set = nullptr;
    EXPECT_EQ(tw_plan(map, gripper, &o, nullptr, nullptr, &set), TW_OK) << tw_last_error();
    std::vector<tw_grasp> out;
    int32_t n = 0;
    tw_grasp_set_size(set, &n);
    for (int32_t i = 0; i < n; ++i) {
      tw_grasp grasp{};
      grasp.struct_size = sizeof grasp;
      tw_grasp_set_get(set, i, &grasp);
      out.push_back(grasp);
    }
    tw_grasp_set_release(set);
    return out;
  }
  tw_gripper gripper = nullptr;
  tw_mesh mesh = nullptr;
  tw_stiffness_map map = nullptr;
};

TEST_F(AbiPlanner, GraspsAreCollisionFreeAndTouch) {
  const auto grasps = plan(1);
  ASSERT_GE(grasps.size(), 3u);
  EXPECT_NEAR(grasps[0].width, 0.06, 0.002) << "the best grasp: a diametral pinch of the 60 mm cylinder";
  for (const auto& g : grasps) {
    EXPECT_EQ(g.joint_count, 3);
    int32_t hit = 1, link = -1;
    ASSERT_EQ(tw_gripper_collides(gripper, mesh, g.pose, g.width + 0.001, &hit, &link), TW_OK);
    EXPECT_EQ(hit, 0) << "collides 0.5 mm off the surface, link " << link;
    for (int f = 0; f < 2; ++f) {
      double d = 1;
      // Pad links are 1 and 2 (palm is 0).
      ASSERT_EQ(tw_gripper_distance(gripper, mesh, g.pose, g.width + 0.001, 1 + f, &d, nullptr), TW_OK);
      EXPECT_LT(d, 0.001) << "pad " << f << " within 1 mm of the surface";
    }
    EXPECT_GT(g.S_G, 0);
    EXPECT_LE(g.overlap[0], 1.0);
  }
}

TEST_F(AbiPlanner, SameSeedSameRankingOnAnyThreadCount) {
  const auto a = plan(7, "flat_pad", 0), b = plan(7, "flat_pad", 1);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vertex[0], b[i].vertex[0]) << i;
    EXPECT_DOUBLE_EQ(a[i].S_G, b[i].S_G) << i;
    for (int k = 0; k < 16; ++k) EXPECT_DOUBLE_EQ(a[i].pose[k], b[i].pose[k]) << i;
  }
  const auto c = plan(8);
  ASSERT_FALSE(c.empty());
  bool differs = false;
  for (int k = 0; k < 16; ++k) differs |= c[0].pose[k] != a[0].pose[k];
  EXPECT_TRUE(differs) << "another seed jitters the approach angles";
}

TEST_F(AbiPlanner, NoGraspWiderThanTheRange) {
  // A 120 mm cylinder is wider than the 100 mm gripper everywhere but from cap to cap (80 mm),
  // which needs a finger under the base: the ground is switched off here.
  tw_mesh wide = cylinder_mesh(0.06, 0.08, 48, 16);
  tw_stiffness_map wide_map = uniform_map(wide, 5000.0);
  tw_plan_options o;
  tw_plan_options_default(&o);
  o.ground = 0;
  tw_grasp_set set = nullptr;
  ASSERT_EQ(tw_plan(wide_map, gripper, &o, nullptr, nullptr, &set), TW_OK) << tw_last_error();
  int32_t n = 0;
  tw_grasp_set_size(set, &n);
  EXPECT_GT(n, 0) << "the 80 mm cap-to-cap pinches fit";
  for (int32_t i = 0; i < n; ++i) {
    tw_grasp g{};
    g.struct_size = sizeof g;
    tw_grasp_set_get(set, i, &g);
    EXPECT_LE(g.width, 0.100 + 1e-9);
    EXPECT_GT(std::fabs(g.axis[2]), 0.9) << "only vertical (cap-to-cap) pinches fit, not the 120 mm diameter";
  }
  tw_grasp_set_release(set);
  tw_stiffness_map_release(wide_map);
  tw_mesh_release(wide);
}

TEST_F(AbiPlanner, GroundKeepsTheGripperAboveTheBase) {
  const auto grasps = plan(1);
  ASSERT_FALSE(grasps.empty());
  tw_gripper_info info = info_of(gripper);
  std::vector<double> links(16 * static_cast<size_t>(info.link_count));
  for (const auto& g : grasps) {
    // Every link origin stays above z = 0, the cylinder's base (the palm's origin is its bottom face).
    ASSERT_EQ(tw_gripper_pose_at(gripper, g.width, links.data(), nullptr), TW_OK);
    for (int l = 0; l < info.link_count; ++l) {
      double z = g.pose[8] * links[16 * l + 3] + g.pose[9] * links[16 * l + 7] + g.pose[10] * links[16 * l + 11] + g.pose[11];
      EXPECT_GE(z, 0.0) << "link " << l;
    }
  }
}

TEST_F(AbiPlanner, UnknownPluginIsPluginError) {
  tw_plan_options o;
  tw_plan_options_default(&o);
  o.contact = "no_such_plugin";
  tw_grasp_set set = nullptr;
  EXPECT_EQ(tw_plan(map, gripper, &o, nullptr, nullptr, &set), TW_ERR_PLUGIN);
  EXPECT_NE(std::string(tw_last_error()).find("no_such_plugin"), std::string::npos);
}
