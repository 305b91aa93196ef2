// Provenance JSON of models, maps and grasp sets (provenance.hpp); objects keep the order in
// which their members are added here, which is the order the files and tests have always shown.
#include "io/provenance.hpp"

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <vector>

#include "base/error.hpp"
#include "fem/shell_element.hpp"

namespace tw::io {
namespace {

using json::Json;

// 64-bit FNV-1a of the thickness field, as 16 hex digits.
std::string field_hash(const std::vector<double>& values) {
  uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (size_t i = 0; i < values.size() * sizeof(double); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

const char* surface_name(int surface) {
  return surface == fem::kSurfaceMidsurface ? "midsurface" : surface == fem::kSurfaceAsIs ? "as_is" : "auto";
}

const char* method_name(int method) {
  return method == fem::kMapBlockedSolves ? "blocked_solves" : "selected_inversion";
}

// The model on the surface it was built on: material, thickness, fixture, antipode options.
Json shell_provenance(const fem::Model& m, const fem::ModelOptions& o) {
  static const char* pinch_names[] = {"normal", "horizontal", "auto"};
  std::ostringstream element;
  element.precision(17);
  element << "DKT + ANDES membrane (beta0 " << fem::shell_drilling_beta0 << ")";
  Json p;
  p["library_version"] = TW_LIBRARY_VERSION;
  p["mesh_hash"] = m.mesh->hash;
  p["material"] = m.material.name;
  p["youngs_modulus"] = m.material.youngs_modulus;
  p["poisson_ratio"] = m.material.poisson_ratio;
  p["thickness_min"] = m.info.min_thickness;
  p["thickness_max"] = m.info.max_thickness;
  p["thickness_hash"] = field_hash(m.thickness);
  p["fixture"] = m.fixture == fem::kFixtureFree ? "free" : "base";
  p["up"] = {m.up.x(), m.up.y(), m.up.z()};
  p["base_tolerance"] = m.base_tolerance;
  p["antipodes"] = {{"pinch", o.antipodes.pinch >= 0 && o.antipodes.pinch <= 2 ? pinch_names[o.antipodes.pinch] : "?"},
                    {"up", {o.antipodes.up[0], o.antipodes.up[1], o.antipodes.up[2]}},
                    {"min_distance", o.antipodes.min_distance},
                    {"max_angle_deg", o.antipodes.max_angle_deg},
                    {"max_pinch_width", o.antipodes.max_pinch_width}};  // null (infinite): no limit
  p["element"] = element.str();
  return p;
}

// A provenance string as a JSON value: null when empty.
Json parsed(const std::string& provenance, const char* source) {
  return provenance.empty() ? Json() : json::parse(provenance, source);
}

// Why the plan may miss grasps the gripper could make: a map whose model left pinches wider than
// its max_pinch_width unpaired, planned with a gripper that opens wider (JSON array of messages).
Json pinch_width_warnings(const fem::StiffnessMap& map, const gripper::Gripper& gripper) {
  Json warnings = Json::array();
  Json provenance;
  try {
    provenance = json::parse(map.provenance_json, "stiffness map provenance");
  } catch (const Error&) {
    return warnings;  // a map without readable provenance gives no hint
  }
  const Json* antipodes = json::find(provenance, "antipodes");
  const Json* width = antipodes ? json::find(*antipodes, "max_pinch_width") : nullptr;
  if (!width || !width->is_number() || !(gripper.width_max > width->get<double>())) return warnings;
  char text[320];
  std::snprintf(text, sizeof text,
                "the gripper opens to %.4g m, wider than the map's max_pinch_width %.4g m: vertices whose pinch is "
                "wider than %.4g m are not paired in the map (rebuild the model with max_pinch_width >= %.4g m)",
                gripper.width_max, width->get<double>(), width->get<double>(), gripper.width_max);
  warnings.push_back(text);
  return warnings;
}

Json score_options_json(const score::ScoreOptions& o) {
  return {{"force", o.force}, {"w_d", o.w_d}, {"w_n", o.w_n}, {"w_c", o.w_c}, {"w_h", o.w_h},
          {"delta_max", o.delta_max}, {"radius", o.radius}, {"up", {o.up[0], o.up[1], o.up[2]}},
          {"curvature_unit", o.curvature_unit},
          {"neighbourhood", o.neighbourhood == score::kNeighbourhoodBall ? "ball" : "patch"}};
}

}  // namespace

std::string model_provenance(const fem::SurfaceModel& built, const fem::ModelOptions& options,
                             const fem::SurfaceSettings& s) {
  const fem::Model& model = *built.model;
  const WallAnalysis& walls = built.walls;
  Json j = shell_provenance(model, options);
  j["surface"] = {{"model", surface_name(model.info.surface)},
                  {"requested", surface_name(s.surface)},
                  {"wall_summary", walls.summary},
                  {"wall_warning", walls.warning},
                  {"wall_median", walls.median},
                  {"wall_p10", walls.p10},
                  {"wall_p90", walls.p90},
                  {"wall_share", walls.wall_share},
                  {"max_wall", s.walls.max_wall},
                  {"measured_thickness", s.measured_thickness},
                  {"self_pinch_share", model.info.self_pinch_share}};
  if (model.transfer) {
    j["surface"]["midsurface_hash"] = model.mesh->hash;
    j["surface"]["midsurface_vertices"] = model.mesh->vertex_count();
    j["mesh_hash"] = model.transfer->user_mesh->hash;  // the map lives on the user's mesh
  }
  return json::dump(j);
}

std::string map_provenance(const fem::Model& model, const fem::StiffnessOptions& options) {
  Json p = model.provenance_json.empty() ? Json::object() : json::parse(model.provenance_json, "model provenance");
  if (!p.is_object()) p = Json::object();
  const int method = fem::map_method(options.method);
  p["force"] = options.force;
  p["method"] = method_name(method);
  if (method == fem::kMapBlockedSolves) p["block_size"] = options.block_size;
  return json::dump(p);
}

std::string array_map_provenance(const Mesh& mesh, double force) {
  Json p;
  p["source"] = "arrays";
  p["mesh_hash"] = mesh.hash;
  p["library_version"] = TW_LIBRARY_VERSION;
  p["force"] = force;
  return json::dump(p);
}

std::string point_contact_provenance(const fem::StiffnessMap& map, const grasp::RankOptions& o,
                                     const grasp::RankStats& stats, size_t kept) {
  return json::dump(
      {{"planner", "point_contacts"}, {"contact_model", "point_tip"}, {"library_version", TW_LIBRARY_VERSION},
       {"mesh_hash", map.mesh->hash}, {"map", parsed(map.provenance_json, "stiffness map provenance")},
       {"scores", score_options_json(o.scores)}, {"max_width", o.max_width}, {"top", o.top},
       {"nms_distance", o.nms_distance}, {"nms_angle_deg", o.nms_angle_deg}, {"mass", o.mass},
       {"friction", o.friction}, {"feasible_only", bool(o.feasible_only)}, {"candidates", stats.candidates},
       {"feasible", stats.feasible}, {"kept", kept}});
}

std::string plan_provenance(const fem::StiffnessMap& map, const gripper::Gripper& gripper,
                            const grasp::PlanOptions& o, const grasp::PlanStats& stats, size_t kept) {
  const Json config = gripper.config_path.empty() ? Json() : Json(gripper.config_path);
  const grasp::PluginIdentity& contact = stats.contact;
  const std::string pairs = point_contact_provenance(map, stats.pair_options, stats.pair_stats, stats.pair_kept);
  return json::dump(
      {{"planner", "gripper"}, {"library_version", TW_LIBRARY_VERSION}, {"mesh_hash", map.mesh->hash},
       {"gripper", {{"name", gripper.model->name}, {"urdf", gripper.model->source}, {"config", config},
                    {"width_min", gripper.width_min}, {"width_max", gripper.width_max}}},
       {"contact_model", {{"name", contact.name}, {"path", contact.path}, {"abi_version", contact.abi_version},
                          {"config", contact.config}}},
       {"seed", o.seed}, {"approaches", o.approaches}, {"pregrasp_margin", o.pregrasp_margin},
       {"approach_distance", o.approach_distance}, {"approach_step", stats.approach_step},
       {"contact_clearance", o.contact_clearance}, {"max_pairs", o.max_pairs}, {"pairs", stats.pairs},
       {"pairs_evaluated", stats.pairs_evaluated}, {"poses_checked", stats.poses_checked},
       {"rejected_pregrasp", stats.rejected_pregrasp}, {"rejected_ground", stats.rejected_ground},
       {"ground", bool(o.ground)}, {"rejected_closed", stats.rejected_closed},
       {"rejected_approach", stats.rejected_approach}, {"collision_free", stats.collision_free},
       {"collision_seconds", stats.collision_seconds}, {"kept", kept},
       {"warnings", pinch_width_warnings(map, gripper)},
       {"point_contacts", json::parse(pairs, "point-contact provenance")}});
}

json::Json hand_plan_provenance(const fem::Model& model, const gripper::Hand& hand,
                                const grasp::HandPlanOptions& o, const grasp::HandGraspSet& set) {
  const MeshPtr& on = model.transfer ? model.transfer->user_mesh : model.mesh;  // the mesh planned on
  Json p;
  p["planner"] = "hand";
  p["library_version"] = TW_LIBRARY_VERSION;
  p["mesh_hash"] = on->hash;
  p["hand"] = {{"name", hand.model->name}, {"urdf", hand.model->source}, {"config", hand.config_path},
               {"derivation", hand.derivation}, {"fingers", hand.fingers.size()}};
  p["options"] = {{"approaches", o.approaches}, {"rolls", o.rolls}, {"spreads", o.spreads}, {"depths", o.depths},
                  {"clearance", o.clearance}, {"standoff", o.standoff}, {"tolerance", o.closing.tolerance},
                  {"palm_contact", o.palm_contact}, {"min_contacts", o.min_contacts}, {"friction", o.friction},
                  {"cone_edges", o.cone_edges}, {"epsilon_weight", o.epsilon_weight}, {"top", o.top},
                  {"nms_distance", o.nms_distance}, {"nms_angle_deg", o.nms_angle_deg}, {"shortlist", set.shortlist},
                  {"seed", o.seed}, {"ground", o.ground}, {"closure_first", o.closure_first},
                  {"force", o.scores.force}, {"forces", "equal_normal"}};
  p["poses"] = set.stats.poses;
  p["rejected_start"] = set.stats.rejected_start;
  p["rejected_contacts"] = set.stats.rejected_contacts;
  p["rejected_ground"] = set.stats.rejected_ground;
  p["rejected_collision"] = set.stats.rejected_collision;
  p["scored"] = set.stats.scored;
  p["coupled"] = set.stats.coupled;
  p["kept"] = set.grasps.size();
  p["model"] = json::parse(model.provenance_json, "model provenance");
  return p;
}

}  // namespace tw::io
