// tw_hand_*: hands through the C ABI (loading, kinematics, closing, the planner and its JSON
// result), Ferrari-Canny epsilon and the multi-contact deformation.
#include <type_traits>

#include "base/json.hpp"
#include "capi/gripper_handles.hpp"
#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "capi/handles.hpp"
#include "capi/option_checks.hpp"
#include "grasp/ferrari_canny.hpp"
#include "grasp/hand_planner.hpp"
#include "io/provenance.hpp"

using namespace tw;
using namespace tw::capi;
using Json = tw::json::Json;

struct tw_hand_s {
  gripper::HandPtr hand;
  std::shared_ptr<const gripper::GripperCollision> collision;
  std::string description;
};

struct tw_hand_grasp_set_s {
  std::string json;
  int32_t size = 0;
};

namespace {

const gripper::Hand& get(tw_hand h, const char* function) {
  require(h, function, "hand");
  return *h->hand;
}

Json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Json pose_json(const gripper::Pose& p) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({p.matrix()(r, 0), p.matrix()(r, 1), p.matrix()(r, 2), p.matrix()(r, 3)});
  return rows;
}

Json describe(const gripper::Hand& h) {
  const auto& m = *h.model;
  static const char* types[] = {"fixed", "prismatic", "revolute", "continuous"};
  Json out = {{"name", m.name}, {"urdf", m.source}, {"root_link", m.links[m.root].name},
              {"config", h.config_path}, {"derivation", h.derivation}, {"approach", vector_json(h.approach)},
              {"palm_centre", vector_json(h.palm_centre)}, {"spread_max", h.spread_max}};
  for (const auto& j : m.joints)
    out["joints"].push_back({{"name", j.name}, {"type", types[static_cast<int>(j.type)]}, {"parent", m.links[j.parent].name},
                             {"child", m.links[j.child].name}, {"lower", j.lower}, {"upper", j.upper},
                             {"mimic", j.mimic >= 0 ? Json(m.joints[j.mimic].name) : Json(nullptr)},
                             {"multiplier", j.multiplier}, {"offset", j.offset}});
  for (const auto& l : m.links) out["links"].push_back({{"name", l.name}, {"ignored", l.ignored}});
  for (int l : h.palm_links) out["palm_links"].push_back(m.links[l].name);
  for (const auto& d : h.spread) out["spread_joints"][m.joints[d.joint].name] = d.rate;
  for (const auto& f : h.fingers) {
    Json finger = {{"name", f.name}, {"drive_max", f.drive_max},
                   {"spread", f.spread >= 0 ? Json(m.joints[f.spread].name) : Json(nullptr)}};
    for (int l : f.links) finger["links"].push_back(m.links[l].name);
    for (const auto& d : f.closing) finger["closing_joints"][m.joints[d.joint].name] = d.rate;
    out["fingers"].push_back(finger);
  }
  return out;
}

Json grasp_json(const gripper::Hand& h, const grasp::HandGrasp& g) {
  const auto& m = *h.model;
  Json out = {{"pose", pose_json(g.root)}, {"spread", g.spread}, {"drives", g.drives}, {"centre", vector_json(g.centre)},
              {"approach", vector_json(g.approach)}, {"S_d", g.S_d}, {"S_n", g.S_n}, {"S_c", g.S_c}, {"S_h", g.S_h},
              {"S_G", g.S_G}, {"S_n_contact", g.S_n_contact}, {"S_c_contact", g.S_c_contact}, {"epsilon", g.epsilon},
              {"key", g.key}, {"estimate", g.estimate}, {"deformation", g.deformation.largest}};
  for (size_t j = 0; j < m.joints.size(); ++j) out["joints"][m.joints[j].name] = g.values[j];
  const int k = static_cast<int>(g.contacts.size());
  Json coupling = Json::array();
  for (int i = 0; i < k && g.deformation.coupling.rows() == k; ++i) {
    Json row = Json::array();
    for (int j = 0; j < k; ++j) row.push_back(g.deformation.coupling(i, j));
    coupling.push_back(row);
  }
  out["coupling"] = coupling;
  for (int i = 0; i < k; ++i) {
    const auto& c = g.contacts[i];
    Json contact = {{"finger", c.finger >= 0 ? Json(h.fingers[c.finger].name) : Json("palm")}, {"link", m.links[c.link].name},
                    {"point", vector_json(c.surface.point)}, {"normal", vector_json(c.surface.normal)},
                    {"push", vector_json(c.push)}, {"gap", c.gap}, {"vertices", c.surface.vertices},
                    {"weights", vector_json(c.surface.weights)}};
    if (g.deformation.forces.size() == 3 * k) {
      contact["force"] = vector_json(g.deformation.forces.segment<3>(3 * i));
      contact["displacement"] = vector_json(g.deformation.displacements.segment<3>(3 * i));
      contact["deflection"] = g.deformation.magnitudes[i];
    }
    out["contacts"].push_back(contact);
  }
  return out;
}

// Calls field(c_field, room_field) for every field of the hand plan options but the scores: the
// one list both directions (translate, the defaults) go through.
template <class COptions, class RoomOptions, class Field>
void hand_plan_fields(COptions& c, RoomOptions& r, Field&& field) {
  field(c.approaches, r.approaches), field(c.rolls, r.rolls), field(c.spreads, r.spreads), field(c.depths, r.depths);
  field(c.clearance, r.clearance), field(c.standoff, r.standoff), field(c.tolerance, r.closing.tolerance);
  field(c.palm_contact, r.palm_contact), field(c.min_contacts, r.min_contacts), field(c.friction, r.friction);
  field(c.cone_edges, r.cone_edges), field(c.epsilon_weight, r.epsilon_weight), field(c.top, r.top);
  field(c.nms_distance, r.nms_distance), field(c.nms_angle_deg, r.nms_angle_deg), field(c.shortlist, r.shortlist);
  field(c.seed, r.seed), field(c.threads, r.threads), field(c.ground, r.ground);
  field(c.closure_first, r.closure_first);
}

// Assigns a value across the C/room type boundary (int <-> bool, int32_t <-> int).
constexpr auto assign = [](auto& to, const auto& from) { to = static_cast<std::decay_t<decltype(to)>>(from); };

}  // namespace

namespace tw::capi {

grasp::HandPlanOptions translate(const tw_hand_plan_options& o) {
  grasp::HandPlanOptions out;
  out.scores = tw::capi::translate(o.scores);
  hand_plan_fields(o, out, [](const auto& c, auto& room) { assign(room, c); });
  return out;
}

}  // namespace tw::capi

extern "C" {

TW_API tw_status tw_hand_load(const char* urdf_path, const tw_gripper_options* options, tw_hand* out) {
  return guard([&] {
    require(urdf_path, "tw_hand_load", "urdf_path");
    tw::capi::reset_out(out, "tw_hand_load");
    auto hand = gripper::load_hand(urdf_path, gripper_options(options, "tw_hand_load"));
    auto handle = std::make_unique<tw_hand_s>();
    handle->collision = std::make_shared<const gripper::GripperCollision>(*hand->model);
    handle->description = describe(*hand).dump();
    handle->hand = std::move(hand);
    *out = handle.release();
  });
}

TW_API void tw_hand_release(tw_hand hand) { delete hand; }

TW_API tw_status tw_hand_describe(tw_hand hand, const char** out) {
  return guard([&] {
    get(hand, "tw_hand_describe");
    require(out, "tw_hand_describe", "json");
    *out = hand->description.c_str();
  });
}

TW_API tw_status tw_hand_joint_values(tw_hand hand, double spread, const double* drives, double* values) {
  return guard([&] {
    const auto& h = get(hand, "tw_hand_joint_values");
    require(values, "tw_hand_joint_values", "values");
    require_finite(spread, "tw_hand_joint_values", "spread");
    std::vector<double> d(h.fingers.size(), 0.0);
    if (drives)
      for (size_t f = 0; f < d.size(); ++f) {
        require_finite(drives[f], "tw_hand_joint_values", "drives[]");
        d[f] = drives[f];
      }
    const auto v = h.joint_values(spread, d);
    std::copy(v.begin(), v.end(), values);
  });
}

TW_API tw_status tw_hand_link_poses(tw_hand hand, const double* values, double* link_poses) {
  return guard([&] {
    const auto& h = get(hand, "tw_hand_link_poses");
    require(values, "tw_hand_link_poses", "values");
    require(link_poses, "tw_hand_link_poses", "link_poses");
    std::vector<double> v(values, values + h.model->joints.size());
    for (double x : v) require_finite(x, "tw_hand_link_poses", "values[]");
    const auto poses = h.model->link_poses(v);
    for (size_t l = 0; l < poses.size(); ++l) {
      Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(link_poses + 16 * l);
      m = poses[l].matrix();
    }
  });
}

TW_API tw_status tw_hand_link_surface(tw_hand hand, int32_t i, int32_t* vertex_count, int32_t* face_count,
                                      double* vertices, int32_t* faces) {
  return guard([&] {
    write_link_surface(*get(hand, "tw_hand_link_surface").model, i, "tw_hand_link_surface", vertex_count, face_count,
                       vertices, faces);
  });
}

TW_API tw_status tw_hand_close(tw_hand hand, tw_mesh mesh, const double pose[16], double spread, double tolerance,
                               double* drives, int32_t* touching, double* gaps) {
  return guard([&] {
    const auto& h = get(hand, "tw_hand_close");
    require(mesh, "tw_hand_close", "mesh");
    require(drives, "tw_hand_close", "drives");
    require(touching, "tw_hand_close", "touching");
    require(gaps, "tw_hand_close", "gaps");
    require_finite(spread, "tw_hand_close", "spread");
    require_finite(tolerance, "tw_hand_close", "tolerance", true);
    const auto root = read_pose(pose, "tw_hand_close");
    const auto object = gripper::object_collision(mesh->mesh);
    grasp::ClosingOptions o;
    o.tolerance = tolerance;
    const auto closure = grasp::close_hand(h, *hand->collision, *object, root, spread, o);
    if (!closure.free_at_start)
      throw Error(tw::Status::invalid_argument, "tw_hand_close: the open hand at pose already touches or lies inside the mesh");
    std::vector<bool> mask(h.model->links.size());
    for (size_t f = 0; f < h.fingers.size(); ++f) {
      drives[f] = closure.drives[f];
      touching[f] = closure.touching[f];
      std::fill(mask.begin(), mask.end(), false);
      for (int l : h.fingers[f].links) mask[l] = true;
      gaps[f] = gripper::distance(*hand->collision, *object, root, closure.links, &mask);
    }
  });
}

TW_API tw_status tw_hand_distance(tw_hand hand, tw_mesh mesh, const double pose[16], const double* values, int32_t link,
                                  double* distance) {
  return guard([&] {
    const auto& h = get(hand, "tw_hand_distance");
    require(mesh, "tw_hand_distance", "mesh");
    require(values, "tw_hand_distance", "values");
    require(distance, "tw_hand_distance", "distance");
    const int32_t links = static_cast<int32_t>(h.model->links.size());
    if (link < -1 || link >= links)
      throw Error(tw::Status::invalid_argument, "tw_hand_distance: link " + std::to_string(link) + " out of range");
    const auto root = read_pose(pose, "tw_hand_distance");
    std::vector<double> v(values, values + h.model->joints.size());
    for (double x : v) require_finite(x, "tw_hand_distance", "values[]");
    std::vector<bool> mask(links, link < 0);
    if (link >= 0) mask[link] = true;
    *distance = gripper::distance(*hand->collision, *gripper::object_collision(mesh->mesh), root, h.model->link_poses(v), &mask);
  });
}

TW_API void tw_hand_plan_options_default(tw_hand_plan_options* o) {
  if (!clear_options(o)) return;
  grasp::HandPlanOptions d;
  tw_score_options_default(&o->scores);
  hand_plan_fields(*o, d, [](auto& c, const auto& room) { assign(c, room); });
}

TW_API tw_status tw_hand_plan(tw_model model, tw_stiffness_map map, tw_hand hand, const tw_hand_plan_options* options,
                              tw_progress_fn progress, void* user, tw_hand_grasp_set* out) {
  return guard([&] {
    require(model, "tw_hand_plan", "model");
    require(map, "tw_hand_plan", "map");
    const auto& h = get(hand, "tw_hand_plan");
    tw::capi::reset_out(out, "tw_hand_plan");
    const tw_hand_plan_options given = read_options(options, tw_hand_plan_options_default, "tw_hand_plan");
    check_hand_plan_options(given, "tw_hand_plan");
    if (!grasp::map_fits_model(*model->model, *map->map))
      throw Error(Status::invalid_argument, "tw_hand_plan: the stiffness map does not live on the model's mesh");
    const auto o = translate(given);
    const auto set = grasp::plan_hand(*model->model, *map->map, h, *hand->collision, o, progress, user);
    Json result = {{"provenance", io::hand_plan_provenance(*model->model, h, o, set)}, {"grasps", Json::array()}};
    for (const auto& g : set.grasps) result["grasps"].push_back(grasp_json(h, g));
    auto handle = std::make_unique<tw_hand_grasp_set_s>();
    handle->json = tw::json::dump(result);
    handle->size = static_cast<int32_t>(set.grasps.size());
    *out = handle.release();
  });
}

TW_API void tw_hand_grasp_set_release(tw_hand_grasp_set set) { delete set; }

TW_API tw_status tw_hand_grasp_set_size(tw_hand_grasp_set set, int32_t* count) {
  return guard([&] {
    require(set, "tw_hand_grasp_set_size", "set");
    require(count, "tw_hand_grasp_set_size", "count");
    *count = set->size;
  });
}

TW_API tw_status tw_hand_grasp_set_json(tw_hand_grasp_set set, const char** out) {
  return guard([&] {
    require(set, "tw_hand_grasp_set_json", "set");
    require(out, "tw_hand_grasp_set_json", "json");
    *out = set->json.c_str();
  });
}

TW_API tw_status tw_ferrari_canny(int32_t k, const double* points, const double* normals, double friction,
                                  int32_t cone_edges, const double centre[3], double torque_scale, double* epsilon) {
  return guard([&] {
    const char* f = "tw_ferrari_canny";
    if (k < 1) throw Error(tw::Status::invalid_argument, std::string(f) + ": k = " + std::to_string(k) + " must be >= 1");
    require(points, f, "points");
    require(normals, f, "normals");
    require(centre, f, "centre");
    require(epsilon, f, "epsilon");
    require_finite(friction, f, "friction");
    if (friction < 0) throw Error(tw::Status::invalid_argument, std::string(f) + ": friction must be >= 0");
    require_finite(torque_scale, f, "torque_scale", true);
    if (cone_edges < 3 || cone_edges > 64)
      throw Error(tw::Status::invalid_argument, std::string(f) + ": cone_edges = " + std::to_string(cone_edges) + " must be in 3..64");
    std::vector<Eigen::Vector3d> p, n;
    for (int32_t i = 0; i < k; ++i) {
      p.emplace_back(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
      n.emplace_back(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
      if (!p.back().allFinite() || !n.back().allFinite() || !(n.back().norm() > 0))
        throw Error(tw::Status::invalid_argument, std::string(f) + ": contact " + std::to_string(i) + " has a non-finite point or a zero normal");
    }
    grasp::WrenchSpace space;
    space.friction = friction;
    space.edges = cone_edges;
    space.centre = Eigen::Vector3d(centre[0], centre[1], centre[2]);
    require_finite(space.centre.norm(), f, "centre");
    space.torque_scale = torque_scale;
    *epsilon = grasp::ferrari_canny(p, n, space);
  });
}

TW_API tw_status tw_model_contact_deformation(tw_model model, int32_t k, const int32_t* vertices, const double* weights,
                                              const double* forces, double* displacements) {
  return guard([&] {
    const char* f = "tw_model_contact_deformation";
    require(model, f, "model");
    require(vertices, f, "vertices");
    require(weights, f, "weights");
    require(forces, f, "forces");
    require(displacements, f, "displacements");
    if (k < 1) throw Error(tw::Status::invalid_argument, std::string(f) + ": k = " + std::to_string(k) + " must be >= 1");
    const auto& m = *model->model;
    // A mid-surface model takes vertices of the mesh the user gave (the map's, where the planner's
    // contacts lie), re-expressed on the model vertices beneath them as the planner does.
    const Mesh& on = m.transfer ? *m.transfer->user_mesh : *m.mesh;
    std::vector<grasp::SurfacePoint> points(k);
    Eigen::VectorXd load(3 * k);
    for (int32_t i = 0; i < k; ++i) {
      for (int a = 0; a < 3; ++a) {
        points[i].vertices[a] = vertices[3 * i + a];
        points[i].weights[a] = weights[3 * i + a];
        load[3 * i + a] = forces[3 * i + a];
        if (vertices[3 * i + a] < 0 || vertices[3 * i + a] >= on.vertex_count())
          throw Error(tw::Status::invalid_argument, std::string(f) + ": vertex id " + std::to_string(vertices[3 * i + a]) + " out of range");
        if (!std::isfinite(weights[3 * i + a]) || weights[3 * i + a] < 0 || !std::isfinite(forces[3 * i + a]))
          throw Error(tw::Status::invalid_argument, std::string(f) + ": contact " + std::to_string(i) + " has a negative or non-finite weight or force");
      }
    }
    if (!grasp::onto_model_vertices(m, points))
      throw Error(tw::Status::invalid_argument, std::string(f) + ": a contact has no mid-surface vertex beneath it "
                                                                 "(only inner-face or lip vertices, which are never contacts)");
    const Eigen::VectorXd u = grasp::contact_compliance(m, points) * load;
    std::copy(u.data(), u.data() + u.size(), displacements);
  });
}

}  // extern "C"
