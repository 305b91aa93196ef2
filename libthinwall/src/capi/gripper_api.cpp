// tw_gripper_*: loading, the parallel-jaw accessors, poses, collision and distance queries.
#include <cstring>
#include <sstream>

#include "base/json.hpp"
#include "capi/gripper_handles.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"

using namespace tw;
using namespace tw::capi;

namespace {

void write_pose(const gripper::Pose& p, double* out) {
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(out);
  m = p.matrix();
}

const gripper::Gripper& get(tw_gripper g, const char* function) {
  require(g, function, "gripper");
  return *g->gripper;
}

void check_width(const gripper::Gripper& g, double width, const char* function) {
  require_finite(width, function, "width");
  if (width < g.width_min - 1e-9 || width > g.width_max + 1e-9)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": width " + std::to_string(width) +
                                             " m is outside the gripper's range [" + std::to_string(g.width_min) +
                                             ", " + std::to_string(g.width_max) + "] m");
}

void copy3(const Eigen::Vector3d& v, double* out) { std::copy(v.data(), v.data() + 3, out); }

}  // namespace

extern "C" {

TW_API void tw_gripper_options_default(tw_gripper_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->config_path = nullptr;
  o->package_path = nullptr;
  o->ignore_self_collision = 1;
}

TW_API tw_status tw_gripper_load(const char* urdf_path, const tw_gripper_options* options, tw_gripper* out) {
  return guard([&] {
    require(urdf_path, "tw_gripper_load", "urdf_path");
    tw::capi::reset_out(out, "tw_gripper_load");
    auto handle = std::make_unique<tw_gripper_s>();
    handle->gripper = gripper::load_gripper(urdf_path, gripper_options(options, "tw_gripper_load"));
    handle->collision = std::make_shared<gripper::GripperCollision>(*handle->gripper->model);
    const auto& d = handle->gripper->derivation;
    const std::string& config = handle->gripper->config_path;
    handle->derivation_json = json::dump({{"closing", d.closing}, {"pads", d.pads}, {"axes", d.axes},
                                          {"config", config.empty() ? json::Json() : json::Json(config)}});
    *out = handle.release();
  });
}

TW_API void tw_gripper_release(tw_gripper gripper) { delete gripper; }

TW_API tw_status tw_gripper_get_info(tw_gripper gripper, tw_gripper_info* info) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_get_info");
    tw_gripper_info out{};
    out.struct_size = sizeof out;
    out.name = g.model->name.c_str();
    out.root_link = g.model->links[g.model->root].name.c_str();
    out.closing_joint = g.model->joints[g.closing_joint].name.c_str();
    out.link_count = static_cast<int32_t>(g.model->links.size());
    out.joint_count = static_cast<int32_t>(g.model->joints.size());
    out.width_min = g.width_min;
    out.width_max = g.width_max;
    copy3(g.closing, out.closing);
    copy3(g.approach, out.approach);
    out.derivation = gripper->derivation_json.c_str();
    write_struct(out, info, "tw_gripper_get_info");
  });
}

TW_API tw_status tw_gripper_joint(tw_gripper gripper, int32_t i, tw_joint_info* info) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_joint");
    const auto& joints = g.model->joints;
    if (i < 0 || i >= static_cast<int32_t>(joints.size()))
      throw Error(tw::Status::invalid_argument, "tw_gripper_joint: joint " + std::to_string(i) + " outside 0.." +
                                               std::to_string(joints.size() - 1));
    const auto& j = joints[i];
    tw_joint_info out{};
    out.struct_size = sizeof out;
    out.name = j.name.c_str();
    out.parent = g.model->links[j.parent].name.c_str();
    out.child = g.model->links[j.child].name.c_str();
    out.type = static_cast<int32_t>(j.type);
    out.lower = j.lower;
    out.upper = j.upper;
    copy3(j.axis, out.axis);
    out.mimic = j.mimic >= 0 ? joints[j.mimic].name.c_str() : nullptr;
    out.multiplier = j.multiplier;
    out.offset = j.offset;
    out.role = TW_JOINT_OTHER;
    if (i == g.closing_joint) out.role = TW_JOINT_CLOSING;
    if (j.mimic >= 0) out.role = TW_JOINT_MIMIC;
    for (const auto& c : g.couplings)
      if (c.joint == i) {
        out.role = TW_JOINT_COUPLED;
        out.multiplier = c.multiplier;
        out.offset = c.offset;
      }
    write_struct(out, info, "tw_gripper_joint");
  });
}

TW_API tw_status tw_gripper_link(tw_gripper gripper, int32_t i, const char** name, int32_t* ignored) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_link");
    if (i < 0 || i >= static_cast<int32_t>(g.model->links.size()))
      throw Error(tw::Status::invalid_argument, "tw_gripper_link: link " + std::to_string(i) + " outside 0.." +
                                               std::to_string(g.model->links.size() - 1));
    if (name) *name = g.model->links[i].name.c_str();
    if (ignored) *ignored = g.model->links[i].ignored ? 1 : 0;
  });
}

TW_API tw_status tw_gripper_pad(tw_gripper gripper, int32_t finger, tw_pad_info* info) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_pad");
    if (finger != 0 && finger != 1)
      throw Error(tw::Status::invalid_argument, "tw_gripper_pad: finger " + std::to_string(finger) + " is not 0 or 1");
    const auto& pad = g.pads[finger];
    tw_pad_info out{};
    out.struct_size = sizeof out;
    out.link = g.model->links[pad.link].name.c_str();
    copy3(pad.centre, out.centre);
    copy3(pad.normal, out.normal);
    copy3(pad.width_axis, out.width_axis);
    copy3(pad.height_axis, out.height_axis);
    out.width = pad.width;
    out.height = pad.height;
    write_struct(out, info, "tw_gripper_pad");
  });
}

TW_API tw_status tw_gripper_joint_values(tw_gripper gripper, double width, double* values) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_joint_values");
    require(values, "tw_gripper_joint_values", "values");
    check_width(g, width, "tw_gripper_joint_values");
    const auto v = g.joint_values(g.joint_for_width(width));
    std::copy(v.begin(), v.end(), values);
  });
}

TW_API tw_status tw_gripper_width_at(tw_gripper gripper, double closing_value, double* width) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_width_at");
    require(width, "tw_gripper_width_at", "width");
    require_finite(closing_value, "tw_gripper_width_at", "closing_value");
    *width = g.width_at(closing_value);
  });
}

TW_API tw_status tw_gripper_tcp(tw_gripper gripper, double width, double pose[16]) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_tcp");
    require(pose, "tw_gripper_tcp", "pose");
    check_width(g, width, "tw_gripper_tcp");
    write_pose(g.tcp(width), pose);
  });
}

TW_API tw_status tw_gripper_pose_at(tw_gripper gripper, double width, double* link_poses, double* pads) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_pose_at");
    require(link_poses, "tw_gripper_pose_at", "link_poses");
    check_width(g, width, "tw_gripper_pose_at");
    const auto poses = g.link_poses_at(width);
    for (size_t l = 0; l < poses.size(); ++l) write_pose(poses[l], link_poses + 16 * l);
    if (pads)
      for (int i = 0; i < 2; ++i) write_pose(g.pad_frame(i, poses), pads + 16 * i);
  });
}

TW_API tw_status tw_gripper_link_surface(tw_gripper gripper, int32_t i, int32_t* vertex_count, int32_t* face_count,
                                         double* vertices, int32_t* faces) {
  return guard([&] {
    write_link_surface(*get(gripper, "tw_gripper_link_surface").model, i, "tw_gripper_link_surface", vertex_count,
                       face_count, vertices, faces);
  });
}

TW_API tw_status tw_gripper_collides(tw_gripper gripper, tw_mesh mesh, const double pose[16], double width,
                                     int32_t* hit, int32_t* link) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_collides");
    require(mesh, "tw_gripper_collides", "mesh");
    require(hit, "tw_gripper_collides", "hit");
    check_width(g, width, "tw_gripper_collides");
    const auto root = read_pose(pose, "tw_gripper_collides");
    const auto object = gripper::object_collision(mesh->mesh);
    const auto result = gripper::collides(*gripper->collision, *object, root, g.link_poses_at(width));
    *hit = result.collides ? 1 : 0;
    if (link) *link = result.link;
  });
}

TW_API tw_status tw_gripper_distance(tw_gripper gripper, tw_mesh mesh, const double pose[16], double width,
                                     int32_t link, double* distance, int32_t* nearest_link) {
  return guard([&] {
    const auto& g = get(gripper, "tw_gripper_distance");
    require(mesh, "tw_gripper_distance", "mesh");
    require(distance, "tw_gripper_distance", "distance");
    check_width(g, width, "tw_gripper_distance");
    if (link < -1 || link >= static_cast<int32_t>(g.model->links.size()))
      throw Error(tw::Status::invalid_argument, "tw_gripper_distance: link " + std::to_string(link) + " out of range");
    const auto root = read_pose(pose, "tw_gripper_distance");
    std::vector<bool> only;
    if (link >= 0) {
      only.assign(g.model->links.size(), false);
      only[link] = true;
    }
    const auto object = gripper::object_collision(mesh->mesh);
    int nearest = -1;
    *distance = gripper::distance(*gripper->collision, *object, root, g.link_poses_at(width),
                                  link >= 0 ? &only : nullptr, &nearest);
    if (nearest_link) *nearest_link = nearest;
  });
}

}  // extern "C"
