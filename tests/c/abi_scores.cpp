// The scores and grasps ABI (thinwall.h "Scores", "Grasps"): argument checks, struct_size
// handling, handle ownership, on a closed cylinder map made from arrays.
#include <climits>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "thinwall/thinwall.h"

namespace {

// A closed capped cylinder (radius 3 cm, 10 cm tall) as a stiffness map: soft middle, stiff ends.
struct CylinderMap {
  tw_mesh mesh = nullptr;
  tw_stiffness_map map = nullptr;
  int32_t nv = 0;

  CylinderMap() {
    const int around = 48, rings = 40;
    const double r = 0.03, h = 0.1;
    std::vector<double> v;
    for (int j = 0; j <= rings; ++j)
      for (int i = 0; i < around; ++i) {
        const double t = 2 * M_PI * (i + 0.5 * (j % 2)) / around;
        v.insert(v.end(), {r * std::cos(t), r * std::sin(t), h * j / rings});
      }
    const int bottom = (rings + 1) * around, top = bottom + 1;
    v.insert(v.end(), {0, 0, 0, 0, 0, h});
    std::vector<int32_t> f;
    auto at = [&](int i, int j) { return j * around + (i % around); };
    for (int j = 0; j < rings; ++j)
      for (int i = 0; i < around; ++i) {
        const int s = j % 2;  // odd rings are shifted by half a segment
        f.insert(f.end(), {at(i, j), at(i + 1, j), at(i + s, j + 1)});
        f.insert(f.end(), {at(i + 1, j), at(i + 1 + s, j + 1), at(i + s, j + 1)});
      }
    for (int i = 0; i < around; ++i) {
      f.insert(f.end(), {bottom, at(i + 1, 0), at(i, 0)});
      f.insert(f.end(), {top, at(i, rings), at(i + 1, rings)});
    }
    EXPECT_EQ(tw_mesh_create(v.data(), int32_t(v.size() / 3), f.data(), int32_t(f.size() / 3), nullptr, &mesh),
              TW_OK)
        << tw_last_error();
    int32_t nf = 0;
    tw_mesh_size(mesh, &nv, &nf);
    const double* xyz = nullptr;
    tw_mesh_vertices(mesh, &xyz);
    std::vector<int32_t> partner(nv);
    EXPECT_EQ(tw_mesh_antipodes(mesh, nullptr, partner.data(), nullptr, nullptr, nullptr), TW_OK) << tw_last_error();
    std::vector<double> stiffness(nv);
    for (int k = 0; k < nv; ++k) stiffness[k] = 800 + 4e4 * std::pow((xyz[3 * k + 2] - 0.05) / 0.05, 2);
    EXPECT_EQ(tw_stiffness_map_from_arrays(mesh, stiffness.data(), partner.data(), 10.0, &map), TW_OK)
        << tw_last_error();
  }
  ~CylinderMap() {
    tw_stiffness_map_release(map);
    tw_mesh_release(mesh);
  }
};

TEST(AbiScores, MapsAcceptNullOutputsAndCheckOptions) {
  CylinderMap c;
  ASSERT_TRUE(c.map);
  std::vector<double> sg(c.nv, -1), sd(c.nv, -1);
  ASSERT_EQ(tw_score_maps(c.map, nullptr, nullptr, nullptr, nullptr, nullptr, sg.data()), TW_OK) << tw_last_error();
  tw_score_options o;
  tw_score_options_default(&o);
  ASSERT_EQ(tw_score_maps(c.map, &o, sd.data(), nullptr, nullptr, nullptr, nullptr), TW_OK);
  for (int k = 0; k < c.nv; ++k) {
    EXPECT_GE(sg[k], 0.0);
    EXPECT_LE(sg[k], 1.0);
    EXPECT_GE(sd[k], sg[k]);
  }
  o.struct_size = 3;  // not a valid size
  EXPECT_EQ(tw_score_maps(c.map, &o, sd.data(), nullptr, nullptr, nullptr, nullptr), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("struct_size"), std::string::npos) << tw_last_error();
  tw_score_options_default(&o);
  o.delta_max = 0;
  EXPECT_EQ(tw_score_maps(c.map, &o, sd.data(), nullptr, nullptr, nullptr, nullptr), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("delta_max"), std::string::npos) << tw_last_error();
  EXPECT_EQ(tw_score_maps(nullptr, nullptr, sd.data(), nullptr, nullptr, nullptr, nullptr), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("map"), std::string::npos);
}

// The thread rule (base/parallel.hpp): a request beyond the machine is clamped to its cores, so
// 2^31-1 threads neither crash TBB nor change a single value against one thread.
TEST(AbiScores, HugeThreadCountIsClampedAndGivesTheSameMaps) {
  CylinderMap c;
  ASSERT_TRUE(c.map);
  tw_score_options o;
  tw_score_options_default(&o);
  o.threads = 1;
  std::vector<double> one(c.nv), huge(c.nv);
  ASSERT_EQ(tw_score_maps(c.map, &o, nullptr, nullptr, nullptr, nullptr, one.data()), TW_OK) << tw_last_error();
  o.threads = INT_MAX;
  ASSERT_EQ(tw_score_maps(c.map, &o, nullptr, nullptr, nullptr, nullptr, huge.data()), TW_OK) << tw_last_error();
  for (int k = 0; k < c.nv; ++k) EXPECT_EQ(one[k], huge[k]) << "vertex " << k;
  tw_rank_options r;
  tw_rank_options_default(&r);
  r.scores.threads = INT_MAX;
  tw_grasp_set set = nullptr;
  ASSERT_EQ(tw_rank_point_contacts(c.map, &r, &set), TW_OK) << tw_last_error();
  tw_grasp_set_release(set);
}

TEST(AbiScores, GraspSetAccessors) {
  CylinderMap c;
  ASSERT_TRUE(c.map);
  tw_rank_options o;
  tw_rank_options_default(&o);
  o.top = 5;
  tw_grasp_set set = nullptr;
  ASSERT_EQ(tw_rank_point_contacts(c.map, &o, &set), TW_OK) << tw_last_error();
  int32_t count = 0;
  ASSERT_EQ(tw_grasp_set_size(set, &count), TW_OK);
  ASSERT_GT(count, 0);
  ASSERT_LE(count, 5);
  tw_grasp g{};
  g.struct_size = sizeof g;
  ASSERT_EQ(tw_grasp_set_get(set, 0, &g), TW_OK);
  EXPECT_EQ(g.struct_size, sizeof g);
  EXPECT_GT(g.S_G, 0.0);
  EXPECT_NEAR(g.S_G, g.S_d * g.S_n * g.S_c * g.S_h, 1e-14);
  EXPECT_EQ(g.pose[15], 1.0);
  EXPECT_LE(g.width, 0.085);
  EXPECT_EQ(g.joint_count, 0);
  // An older caller's shorter struct gets the fields it knows.
  tw_grasp old{};
  old.struct_size = offsetof(tw_grasp, S_n_contact);
  ASSERT_EQ(tw_grasp_set_get(set, 0, &old), TW_OK);
  EXPECT_EQ(old.S_G, g.S_G);
  EXPECT_EQ(old.deformation, 0.0);  // beyond its size: untouched
  EXPECT_EQ(tw_grasp_set_get(set, count, &g), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("index"), std::string::npos) << tw_last_error();
  int32_t joints = -1;
  const char* const* names = nullptr;
  const double* values = nullptr;
  ASSERT_EQ(tw_grasp_set_joints(set, 0, &joints, &names, &values), TW_OK);
  EXPECT_EQ(joints, 0);
  const char* json = nullptr;
  ASSERT_EQ(tw_grasp_set_provenance(set, &json), TW_OK);
  const std::string text(json);
  EXPECT_EQ(text.front(), '{');
  EXPECT_NE(text.find("\"candidates\":"), std::string::npos) << text;
  EXPECT_NE(text.find("\"library_version\":\""), std::string::npos) << text;
  tw_grasp_set_release(set);
  tw_grasp_set_release(nullptr);
  EXPECT_EQ(tw_rank_point_contacts(c.map, &o, nullptr), TW_ERR_INVALID_ARGUMENT);
  o.max_width = std::nan("");
  EXPECT_EQ(tw_rank_point_contacts(c.map, &o, &set), TW_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(set, nullptr);
  EXPECT_NE(std::string(tw_last_error()).find("max_width"), std::string::npos) << tw_last_error();
}

}  // namespace
