// Translation between the tw_* structs and the rooms' types: each aggregate lists the fields in
// the order of the room's struct, which follows the C struct's.
#include "capi/translate.hpp"

#include "capi/wall_options.hpp"

#include <algorithm>
#include <sstream>
#include <string>

namespace tw::capi {

// The rooms' enumerations carry the C ABI's values (compared as integers: the two sides are
// distinct enumeration types, and comparing them directly is -Wenum-compare).
template <class Room, class C>
constexpr bool same_value(Room room, C c) {
  return static_cast<long long>(room) == static_cast<long long>(c);
}
static_assert(same_value(kPinchNormal, TW_PINCH_NORMAL) && same_value(kPinchHorizontal, TW_PINCH_HORIZONTAL) &&
              same_value(kPinchAuto, TW_PINCH_AUTO));
static_assert(same_value(kAntipodeNone, TW_ANTIPODE_NONE) && same_value(kAntipodeNormal, TW_ANTIPODE_NORMAL) &&
              same_value(kAntipodeHorizontal, TW_ANTIPODE_HORIZONTAL));
static_assert(same_value(fem::kFixtureBase, TW_FIXTURE_BASE) && same_value(fem::kFixtureFree, TW_FIXTURE_FREE));
static_assert(same_value(fem::kSurfaceAuto, TW_SURFACE_AUTO) && same_value(fem::kSurfaceAsIs, TW_SURFACE_AS_IS) &&
              same_value(fem::kSurfaceMidsurface, TW_SURFACE_MIDSURFACE));
static_assert(same_value(fem::kMapPaired, TW_MAP_PAIRED) && same_value(fem::kMapSingle, TW_MAP_SINGLE) &&
              same_value(fem::kMapClamped, TW_MAP_CLAMPED) && same_value(fem::kMapInner, TW_MAP_INNER) &&
              same_value(fem::kMapSolid, TW_MAP_SOLID));
static_assert(same_value(fem::kMapAuto, TW_MAP_AUTO) && same_value(fem::kMapSelectedInversion, TW_MAP_SELECTED_INVERSION) &&
              same_value(fem::kMapBlockedSolves, TW_MAP_BLOCKED_SOLVES));
static_assert(same_value(score::kNeighbourhoodPatch, TW_NEIGHBOURHOOD_PATCH) &&
              same_value(score::kNeighbourhoodBall, TW_NEIGHBOURHOOD_BALL));

namespace {

template <class T, size_t N>
void copy_array(const T (&from)[N], T (&to)[N]) {
  std::copy(from, from + N, to);
}

tw_triangle_quality to_c(const TriangleQuality& q) {
  return {q.min_angle_deg, q.mean_min_angle_deg, q.fraction_above_20deg, q.max_aspect_ratio, q.mean_aspect_ratio,
          q.mean_edge};
}

}  // namespace

MeshOptions translate(const tw_mesh_options& o) {
  return {o.scale, o.clean, o.weld, o.weld_tolerance, o.drop_degenerate, o.drop_duplicate_faces, o.orient,
          o.keep_largest_component, o.check_units, o.min_extent, o.max_extent, o.remesh, o.target_edge,
          o.remesh_iterations, o.feature_angle_deg};
}

AntipodeOptions translate(const tw_antipode_options& o) {
  return {o.pinch, {o.up[0], o.up[1], o.up[2]}, o.min_distance, o.max_angle_deg, o.max_pinch_width};
}

fem::ModelOptions translate(const tw_model_options& o) {
  return {o.material ? o.material : "pet", o.youngs_modulus, o.poisson_ratio, o.thickness, o.thickness_field,
          o.fixture, {o.up[0], o.up[1], o.up[2]}, o.base_tolerance, translate(o.antipodes), o.threads};
}

fem::SurfaceSettings translate_surface(const tw_model_options& o, const char* function) {
  if (o.surface != TW_SURFACE_AUTO && o.surface != TW_SURFACE_AS_IS && o.surface != TW_SURFACE_MIDSURFACE)
    throw Error(Status::invalid_argument, std::string(function) + ": options.surface = " + std::to_string(o.surface) +
                                             " is not TW_SURFACE_AUTO (0), TW_SURFACE_AS_IS (1) or TW_SURFACE_MIDSURFACE (2)");
  fem::SurfaceSettings out;
  out.surface = o.surface;
  out.measured_thickness = o.measured_thickness != 0;
  translate_walls(o.walls, function, "options.walls", out.walls, out.midsurface);
  return out;
}

fem::StiffnessOptions translate(const tw_stiffness_options& o) { return {o.force, o.method, o.block_size, o.threads}; }

score::ScoreOptions translate(const tw_score_options& o) {
  return {o.force, o.w_d, o.w_n, o.w_c, o.w_h, o.delta_max, o.radius, {o.up[0], o.up[1], o.up[2]},
          o.curvature_unit, o.neighbourhood, o.threads};
}

grasp::RankOptions translate(const tw_rank_options& o) {
  return {translate(o.scores), o.max_width, o.top, o.nms_distance, o.nms_angle_deg, o.mass, o.friction, o.feasible_only};
}

grasp::PlanOptions translate(const tw_plan_options& o) {
  return {translate(o.rank), o.approaches, o.pregrasp_margin, o.approach_distance, o.approach_step,
          o.contact_clearance, o.seed, o.contact ? o.contact : "", o.contact_config ? o.contact_config : "",
          o.max_pairs, o.threads, o.ground};
}

gripper::GripperOptions translate(const tw_gripper_options& o) {
  gripper::GripperOptions out;
  if (o.config_path) out.config_path = o.config_path;
  if (o.package_path) {  // colon-separated folders
    std::stringstream list(o.package_path);
    std::string item;
    while (std::getline(list, item, ':'))
      if (!item.empty()) out.load.package_path.push_back(item);
  }
  if (!o.ignore_self_collision) out.load.ignore_suffixes.clear();
  return out;
}

fem::PinchCurveOptions translate(const tw_pinch_curve_options& o) {
  fem::PinchCurveOptions out;  // stop_after_critical is the nonlinear window's, not the ABI's
  out.partner = o.partner;
  out.force_max = o.force_max;
  out.steps = o.steps;
  out.follower = o.follower != 0;
  out.max_deflection = o.max_deflection;
  out.threads = o.threads;
  return out;
}

grasp::NonlinearWindowOptions translate(const tw_nonlinear_window_options& o) {
  const score::ScoreOptions scores = translate(o.scores);
  return {o.top, o.order == 2, o.steps, o.threads, scores.delta_max,
          [scores](double deformation) { return score::deformation_score(deformation, scores); }};
}

tw_mesh_report to_c(const MeshReport& r) {
  return {sizeof(tw_mesh_report), r.input_vertices, r.input_faces, r.welded_vertices, r.degenerate_faces_removed,
          r.duplicate_faces_removed, r.faces_flipped, r.components, r.components_removed, r.faces_in_removed_components,
          r.boundary_edges, r.boundary_loops, r.nonmanifold_edges, r.nonmanifold_vertices, r.watertight, r.remeshed,
          r.target_edge, {r.extent[0], r.extent[1], r.extent[2]}, to_c(r.quality_before), to_c(r.quality_after)};
}

tw_model_info to_c(const fem::ModelInfo& i) {
  return {sizeof(tw_model_info), i.vertices, i.dofs, i.clamped_vertices, i.nnz_stiffness, i.nnz_factor,
          i.assembly_seconds, i.symbolic_seconds, i.numeric_seconds, i.youngs_modulus, i.poisson_ratio,
          i.min_thickness, i.max_thickness, i.surface, i.inner_vertices, i.wall_median, i.wall_share,
          i.self_pinch_share, i.factor_flops, i.inversion_flops, i.paired_vertices, i.reused_analysis};
}

tw_grasp to_c(const grasp::GraspValues& g) {
  tw_grasp c{};
  c.struct_size = sizeof c;
  copy_array(g.pose, c.pose), copy_array(g.contact, c.contact), copy_array(g.normal, c.normal);
  copy_array(g.centre, c.centre), copy_array(g.axis, c.axis), copy_array(g.vertex, c.vertex);
  copy_array(g.S_n_contact, c.S_n_contact), copy_array(g.S_c_contact, c.S_c_contact), copy_array(g.overlap, c.overlap);
  copy_array(g.grasp_frame, c.grasp_frame);
  c.width = g.width, c.S_d = g.S_d, c.S_n = g.S_n, c.S_c = g.S_c, c.S_h = g.S_h, c.S_G = g.S_G;
  c.deformation = g.deformation, c.force = g.force, c.force_min = g.force_min, c.force_max = g.force_max;
  c.feasible = g.feasible, c.joint_count = g.joint_count, c.nonlinear = g.nonlinear;
  c.buckles_below_grip_force = g.buckles_below_grip_force, c.limit_force = g.limit_force;
  c.force_max_linear = g.force_max_linear;
  return c;
}

}  // namespace tw::capi
