// The defaults live twice, in the rooms' option structs and in tw_*_options_default: for every
// options struct capi translates, the translated C default must equal the room's default-constructed
// struct field by field (exact equality: both sides are literals).
#include <gtest/gtest.h>

#include "capi/translate.hpp"
#include "capi/wall_options.hpp"

namespace {

#define EXPECT_FIELD(field) EXPECT_EQ(from_c.field, room.field) << #field
#define EXPECT_FIELD3(field)                                               \
  for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(from_c.field[axis], room.field[axis]) << #field "[" << axis << "]"

void expect_equal(const tw::MeshOptions& from_c, const tw::MeshOptions& room) {
  EXPECT_FIELD(scale); EXPECT_FIELD(clean); EXPECT_FIELD(weld); EXPECT_FIELD(weld_tolerance);
  EXPECT_FIELD(drop_degenerate); EXPECT_FIELD(drop_duplicate_faces); EXPECT_FIELD(orient);
  EXPECT_FIELD(keep_largest_component); EXPECT_FIELD(check_units); EXPECT_FIELD(min_extent); EXPECT_FIELD(max_extent);
  EXPECT_FIELD(remesh); EXPECT_FIELD(target_edge); EXPECT_FIELD(remesh_iterations); EXPECT_FIELD(feature_angle_deg);
}

void expect_equal(const tw::AntipodeOptions& from_c, const tw::AntipodeOptions& room) {
  EXPECT_FIELD(pinch); EXPECT_FIELD(min_distance); EXPECT_FIELD(max_angle_deg); EXPECT_FIELD(max_pinch_width);
  EXPECT_FIELD3(up);
}

void expect_equal(const tw::fem::ModelOptions& from_c, const tw::fem::ModelOptions& room) {
  EXPECT_FIELD(material); EXPECT_FIELD(youngs_modulus); EXPECT_FIELD(poisson_ratio); EXPECT_FIELD(thickness);
  EXPECT_FIELD(thickness_field); EXPECT_FIELD(fixture); EXPECT_FIELD(base_tolerance); EXPECT_FIELD(threads);
  EXPECT_FIELD3(up);
  expect_equal(from_c.antipodes, room.antipodes);
}

void expect_equal(const tw::fem::StiffnessOptions& from_c, const tw::fem::StiffnessOptions& room) {
  EXPECT_FIELD(force); EXPECT_FIELD(method); EXPECT_FIELD(block_size); EXPECT_FIELD(threads);
}

void expect_equal(const tw::score::ScoreOptions& from_c, const tw::score::ScoreOptions& room) {
  EXPECT_FIELD(force); EXPECT_FIELD(w_d); EXPECT_FIELD(w_n); EXPECT_FIELD(w_c); EXPECT_FIELD(w_h);
  EXPECT_FIELD(delta_max); EXPECT_FIELD(radius); EXPECT_FIELD(curvature_unit); EXPECT_FIELD(neighbourhood);
  EXPECT_FIELD(threads);
  EXPECT_FIELD3(up);
}

void expect_equal(const tw::grasp::RankOptions& from_c, const tw::grasp::RankOptions& room) {
  EXPECT_FIELD(max_width); EXPECT_FIELD(top); EXPECT_FIELD(nms_distance); EXPECT_FIELD(nms_angle_deg);
  EXPECT_FIELD(mass); EXPECT_FIELD(friction); EXPECT_FIELD(feasible_only);
  expect_equal(from_c.scores, room.scores);
}

void expect_equal(const tw::grasp::PlanOptions& from_c, const tw::grasp::PlanOptions& room) {
  EXPECT_FIELD(approaches); EXPECT_FIELD(pregrasp_margin); EXPECT_FIELD(approach_distance);
  EXPECT_FIELD(approach_step); EXPECT_FIELD(contact_clearance); EXPECT_FIELD(seed); EXPECT_FIELD(contact);
  EXPECT_FIELD(contact_config); EXPECT_FIELD(max_pairs); EXPECT_FIELD(threads); EXPECT_FIELD(ground);
  expect_equal(from_c.rank, room.rank);
}

void expect_equal(const tw::grasp::HandPlanOptions& from_c, const tw::grasp::HandPlanOptions& room) {
  EXPECT_FIELD(approaches); EXPECT_FIELD(rolls); EXPECT_FIELD(spreads); EXPECT_FIELD(depths);
  EXPECT_FIELD(clearance); EXPECT_FIELD(standoff); EXPECT_FIELD(closing.tolerance); EXPECT_FIELD(closing.max_steps);
  EXPECT_FIELD(palm_contact); EXPECT_FIELD(min_contacts); EXPECT_FIELD(friction); EXPECT_FIELD(cone_edges);
  EXPECT_FIELD(epsilon_weight); EXPECT_FIELD(top); EXPECT_FIELD(nms_distance); EXPECT_FIELD(nms_angle_deg);
  EXPECT_FIELD(shortlist); EXPECT_FIELD(seed); EXPECT_FIELD(threads); EXPECT_FIELD(ground);
  EXPECT_FIELD(closure_first);
  expect_equal(from_c.scores, room.scores);
}

void expect_equal(const tw::gripper::GripperOptions& from_c, const tw::gripper::GripperOptions& room) {
  EXPECT_FIELD(config_path); EXPECT_FIELD(load.package_path); EXPECT_FIELD(load.ignore_suffixes);
  EXPECT_FIELD(load.ignore_links); EXPECT_FIELD(load.keep_links);
}

void expect_equal(const tw::fem::PinchCurveOptions& from_c, const tw::fem::PinchCurveOptions& room) {
  EXPECT_FIELD(partner); EXPECT_FIELD(force_max); EXPECT_FIELD(steps); EXPECT_FIELD(follower);
  EXPECT_FIELD(max_deflection); EXPECT_FIELD(threads);
}

// The room leaves deformation_score empty (its caller supplies one); the translated one must be
// the score room's S_d at the default score options.
void expect_equal(const tw::grasp::NonlinearWindowOptions& from_c, const tw::grasp::NonlinearWindowOptions& room) {
  EXPECT_FIELD(top); EXPECT_FIELD(rescore); EXPECT_FIELD(steps); EXPECT_FIELD(threads); EXPECT_FIELD(delta_max);
  ASSERT_TRUE(from_c.deformation_score);
  for (double d : {0.0, 1e-3, 4e-3, 1e-2})
    EXPECT_EQ(from_c.deformation_score(d), tw::score::deformation_score(d, tw::score::ScoreOptions{})) << "S_d at " << d;
}

// The C default of type C (filled by fill) translated, against the room's default-constructed Room.
template <class Room, class C>
void expect_default_matches(void (*fill)(C*)) {
  C c;
  fill(&c);
  expect_equal(tw::capi::translate(c), Room{});
}

TEST(OptionDefaults, MeshOptionsMatchTheRoom) { expect_default_matches<tw::MeshOptions>(tw_mesh_options_default); }
TEST(OptionDefaults, AntipodeOptionsMatchTheRoom) {
  expect_default_matches<tw::AntipodeOptions>(tw_antipode_options_default);
}
TEST(OptionDefaults, ModelOptionsMatchTheRoom) { expect_default_matches<tw::fem::ModelOptions>(tw_model_options_default); }
TEST(OptionDefaults, StiffnessOptionsMatchTheRoom) {
  expect_default_matches<tw::fem::StiffnessOptions>(tw_stiffness_options_default);
}
TEST(OptionDefaults, ScoreOptionsMatchTheRoom) { expect_default_matches<tw::score::ScoreOptions>(tw_score_options_default); }
TEST(OptionDefaults, RankOptionsMatchTheRoom) { expect_default_matches<tw::grasp::RankOptions>(tw_rank_options_default); }
TEST(OptionDefaults, PlanOptionsMatchTheRoom) { expect_default_matches<tw::grasp::PlanOptions>(tw_plan_options_default); }
TEST(OptionDefaults, HandPlanOptionsMatchTheRoom) {
  expect_default_matches<tw::grasp::HandPlanOptions>(tw_hand_plan_options_default);
}

TEST(OptionDefaults, GripperOptionsMatchTheRoom) {
  expect_default_matches<tw::gripper::GripperOptions>(tw_gripper_options_default);
}
TEST(OptionDefaults, PinchCurveOptionsMatchTheRoom) {
  expect_default_matches<tw::fem::PinchCurveOptions>(tw_pinch_curve_options_default);
}
TEST(OptionDefaults, NonlinearWindowOptionsMatchTheRoom) {
  expect_default_matches<tw::grasp::NonlinearWindowOptions>(tw_nonlinear_window_options_default);
}

// The wall options split into the mesh room's wall analysis and mid-surface settings.
TEST(OptionDefaults, WallOptionsMatchTheRoom) {
  tw_wall_options c;
  tw_wall_options_default(&c);
  tw::WallSettings walls;
  tw::MidSurfaceSettings mid;
  tw::capi::translate_walls(c, "test", "walls", walls, mid);
  const tw::WallSettings room_walls;
  const tw::MidSurfaceSettings room_mid;
  EXPECT_EQ(walls.max_wall, room_walls.max_wall);
  EXPECT_EQ(walls.max_angle_deg, room_walls.max_angle_deg);
  EXPECT_EQ(walls.escape_rays, room_walls.escape_rays);
  EXPECT_EQ(walls.min_wall_share, room_walls.min_wall_share);
  EXPECT_EQ(mid.target_edge, room_mid.target_edge);
  EXPECT_EQ(mid.remesh_iterations, room_mid.remesh_iterations);
}

// Every field of tw_pinch_curve_options lands in its own room field (the room has one more,
// stop_after_critical, which the ABI leaves false).
TEST(OptionDefaults, PinchCurveValuesLandInTheirFields) {
  tw_pinch_curve_options c;
  tw_pinch_curve_options_default(&c);
  c.partner = 7, c.force_max = 3.5, c.steps = 11, c.follower = 1, c.max_deflection = 2e-3, c.threads = 3;
  const tw::fem::PinchCurveOptions room = tw::capi::translate(c);
  EXPECT_EQ(room.partner, 7);
  EXPECT_EQ(room.force_max, 3.5);
  EXPECT_EQ(room.steps, 11);
  EXPECT_TRUE(room.follower);
  EXPECT_EQ(room.max_deflection, 2e-3);
  EXPECT_FALSE(room.stop_after_critical);
  EXPECT_EQ(room.threads, 3);
}

// The model options' surface part: the surface choice, the wall settings and the thickness source.
TEST(OptionDefaults, SurfaceSettingsMatchTheRoom) {
  tw_model_options c;
  tw_model_options_default(&c);
  const tw::fem::SurfaceSettings from_c = tw::capi::translate_surface(c, "test");
  const tw::fem::SurfaceSettings room;
  EXPECT_EQ(from_c.surface, room.surface);
  EXPECT_EQ(from_c.measured_thickness, room.measured_thickness);
  EXPECT_EQ(from_c.walls.max_wall, room.walls.max_wall);
  EXPECT_EQ(from_c.walls.max_angle_deg, room.walls.max_angle_deg);
  EXPECT_EQ(from_c.walls.escape_rays, room.walls.escape_rays);
  EXPECT_EQ(from_c.walls.min_wall_share, room.walls.min_wall_share);
  EXPECT_EQ(from_c.midsurface.target_edge, room.midsurface.target_edge);
  EXPECT_EQ(from_c.midsurface.remesh_iterations, room.midsurface.remesh_iterations);
}

}  // namespace
