// Deriving the parallel-jaw abstraction from the kinematic tree and the finger geometry, or
// reading it from the override file (docs/grippers.md), in four steps: the closing joint, the
// approach axis and the two sides, the pad faces, the closing axis and the width range.
#include "gripper/parallel_jaw.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/json.hpp"
#include "gripper/pad_faces.hpp"

namespace tw::gripper {
namespace fs = std::filesystem;

std::vector<double> Gripper::joint_values(double q) const {
  std::vector<double> values = base_values;
  values[closing_joint] = q;
  for (const auto& c : couplings) values[c.joint] = c.multiplier * q + c.offset;
  return model->resolve_mimics(values);
}

Pose Gripper::pad_frame(int i, const std::vector<Pose>& link_poses) const {
  const PadFace& pad = pads[i];
  Pose local = Pose::Identity();
  local.linear().col(0) = pad.width_axis;
  local.linear().col(1) = pad.height_axis;
  local.linear().col(2) = pad.normal;
  local.translation() = pad.centre;
  return link_poses[pad.link] * local;
}

double Gripper::width_at(double q) const {
  const auto poses = model->link_poses(joint_values(q));
  return (pad_frame(1, poses).translation() - pad_frame(0, poses).translation()).dot(closing);
}

void Gripper::build_width_table() {
  const int samples = 257;
  table_q_.resize(samples);
  table_w_.resize(samples);
  for (int k = 0; k < samples; ++k) {
    table_q_[k] = q_at_min + (q_at_max - q_at_min) * k / (samples - 1);
    table_w_[k] = width_at(table_q_[k]);
  }
}

double Gripper::joint_for_width(double width) const {
  const double tol = 1e-9;
  if (!(width >= width_min - tol && width <= width_max + tol))
    throw Error(Status::invalid_argument, "width " + std::to_string(width) + " m is outside the gripper's range [" +
                                             std::to_string(width_min) + ", " + std::to_string(width_max) + "] m");
  width = std::clamp(width, width_min, width_max);
  size_t k = std::upper_bound(table_w_.begin(), table_w_.end(), width) - table_w_.begin();
  k = std::clamp<size_t>(k, 1, table_w_.size() - 1);
  // Secant steps inside the bracketing table interval (exact for linear drives).
  double q0 = table_q_[k - 1], q1 = table_q_[k], w0 = table_w_[k - 1] - width, w1 = table_w_[k] - width;
  double q = w1 == w0 ? q0 : q0 - w0 * (q1 - q0) / (w1 - w0);
  for (int it = 0; it < 3 && std::fabs(w1 - w0) > 0; ++it) {
    double wq = width_at(q) - width;
    if (std::fabs(wq) < 1e-10) break;
    if ((wq < 0) == (w0 < 0)) q0 = q, w0 = wq;
    else q1 = q, w1 = wq;
    q = q0 - w0 * (q1 - q0) / (w1 - w0);
  }
  return q;
}

std::vector<Pose> Gripper::link_poses_at(double width) const {
  return model->link_poses(joint_values(joint_for_width(width)));
}

Pose Gripper::tcp(double width) const {
  const auto poses = link_poses_at(width);
  Pose out = Pose::Identity();
  out.translation() = 0.5 * (pad_frame(0, poses).translation() + pad_frame(1, poses).translation());
  out.linear().col(0) = closing;
  out.linear().col(2) = approach;
  out.linear().col(1) = approach.cross(closing);
  return out;
}

namespace {

using json::Json;

// Three finite numbers from the override file; a direction (not the zero vector) comes back unit.
Eigen::Vector3d vector3(const Json& v, const std::string& what, const std::string& source, bool direction = false) {
  if (!v.is_array() || v.size() != 3) throw Error(Status::parse, source + ": " + what + " must be an array of 3 numbers");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) throw Error(Status::parse, source + ": " + what + " must hold numbers");
    out[k] = v[k].get<double>();
  }
  if (!out.allFinite()) throw Error(Status::parse, source + ": " + what + " must hold finite numbers");
  if (direction && !(out.stableNorm() > 1e-12)) throw Error(Status::parse, source + ": " + what + " is the zero vector");
  return direction ? out.stableNormalized() : out;
}

double number(const Json& v, const std::string& what, const std::string& source) {
  if (!v.is_number()) throw Error(Status::parse, source + ": " + what + " must be a number");
  return v.get<double>();
}

std::string text(const Json& v, const std::string& what, const std::string& source) {
  if (!v.is_string()) throw Error(Status::parse, source + ": " + what + " must be a string");
  return v.get<std::string>();
}

// Links whose pose depends on joint j (its subtree and those of the joints that follow it).
std::vector<bool> moved_by(const Model& model, const std::vector<int>& drive) {
  std::vector<bool> joint_moves(model.joints.size(), false), link_moves(model.links.size(), false);
  for (size_t j = 0; j < model.joints.size(); ++j)
    for (int k = static_cast<int>(j); k >= 0; k = model.joints[k].mimic)
      if (std::find(drive.begin(), drive.end(), k) != drive.end()) joint_moves[j] = model.joints[j].type != JointType::Fixed;
  for (size_t j = 0; j < model.joints.size(); ++j)  // topological order: parents first
    if (joint_moves[j] || link_moves[model.joints[j].parent]) link_moves[model.joints[j].child] = true;
  return link_moves;
}

// The override file (given, or <stem>.gripper.json beside the URDF; an empty object when there
// is none) with its link lists already added to the URDF load options.
struct Override {
  std::string path;  // "" when there is no override file
  std::string tag;   // "override <path>", the derivation's source name
  Json config = Json::object();
};

Override read_override(const std::string& urdf_path, const std::string& given, LoadOptions& load) {
  Override o;
  o.path = given;
  if (o.path.empty()) {
    fs::path beside = fs::path(urdf_path).parent_path() / (fs::path(urdf_path).stem().string() + ".gripper.json");
    std::error_code ec;
    if (fs::is_regular_file(beside, ec)) o.path = beside.string();
  }
  o.tag = "override " + o.path;
  if (o.path.empty()) return o;
  o.config = json::parse(read_regular_file(o.path, kMaxTextFileBytes), o.path);
  if (!o.config.is_object()) throw Error(Status::parse, o.path + ": the override file must hold a JSON object");
  static const char* known[] = {"closing_joint", "coupled_joints", "pad_links", "pads", "approach", "ignore_links", "keep_links"};
  for (const auto& item : o.config.items()) {
    const std::string& key = item.key();  // a named reference: clang 14 refuses lambda captures of bindings
    if (std::none_of(std::begin(known), std::end(known), [&](const char* k) { return key == k; }))
      throw Error(Status::parse, o.path + ": unknown key \"" + key + "\"");
  }
  for (const char* key : {"ignore_links", "keep_links"})
    if (const auto* v = json::find(o.config, key)) {
      if (!v->is_array()) throw Error(Status::parse, o.path + ": " + key + " must list link names");
      for (const auto& item : *v)
        (key[0] == 'i' ? load.ignore_links : load.keep_links).push_back(text(item, std::string(key) + "[]", o.path));
    }
  return o;
}

int joint_named(const Model& model, const std::string& name, const char* what, const std::string& src) {
  int j = model.joint_index(name);
  if (j < 0) throw Error(Status::parse, src + ": " + what + " names unknown joint " + name);
  return j;
}

// Free joints that move some finger geometry (candidates for the closing joint).
std::vector<int> free_joints_moving_geometry(const Model& model) {
  std::vector<int> out;
  for (size_t j = 0; j < model.joints.size(); ++j) {
    if (model.joints[j].type == JointType::Fixed || model.joints[j].mimic >= 0) continue;
    auto moves = moved_by(model, {static_cast<int>(j)});
    for (size_t l = 0; l < model.links.size(); ++l)
      if (moves[l] && !model.links[l].ignored && !model.links[l].geometry.empty()) {
        out.push_back(static_cast<int>(j));
        break;
      }
  }
  return out;
}

// Step 1: the closing joint and the joints driven with it (named by the override, or the one
// free joint moving geometry, or two collinear prismatic fingers driven symmetrically); returns
// the range of the closing joint where every coupled joint stays within its limits.
std::pair<double, double> choose_closing_joint(Gripper& g, const Override& o) {
  const Model& model = *g.model;
  const auto& joints = model.joints;
  auto root_axis = [&](int j) {
    const auto poses = model.link_poses(model.resolve_mimics(g.base_values));
    return Eigen::Vector3d((poses[joints[j].parent] * joints[j].origin).linear() * joints[j].axis);
  };
  if (const auto* v = json::find(o.config, "closing_joint")) {
    g.closing_joint = joint_named(model, text(*v, "closing_joint", o.path), "closing_joint", o.path);
    if (joints[g.closing_joint].type == JointType::Fixed || joints[g.closing_joint].mimic >= 0)
      throw Error(Status::parse, o.path + ": closing_joint " + joints[g.closing_joint].name + " is fixed or a mimic joint");
    g.derivation.closing = o.tag;
    if (const auto* c = json::find(o.config, "coupled_joints")) {
      if (!c->is_object()) throw Error(Status::parse, o.path + ": coupled_joints must map joint names to multipliers");
      for (const auto& [name, m] : c->items())
        g.couplings.push_back({joint_named(model, name, "coupled_joints", o.path), number(m, "coupled_joints." + name, o.path), 0});
    }
  } else {
    auto actuated = free_joints_moving_geometry(model);
    if (actuated.size() == 1) {
      g.closing_joint = actuated[0];
    } else if (actuated.size() == 2 && joints[actuated[0]].type == JointType::Prismatic &&
               joints[actuated[1]].type == JointType::Prismatic &&
               std::fabs(std::fabs(root_axis(actuated[0]).dot(root_axis(actuated[1]))) - 1) < 1e-3) {
      // Two independent fingers on one line (WSG-50): driven symmetrically, in opposite directions.
      g.closing_joint = actuated[0];
      g.couplings.push_back({actuated[1], -root_axis(actuated[0]).dot(root_axis(actuated[1])), 0});
    } else {
      std::string names;
      for (int j : actuated) names += (names.empty() ? "" : ", ") + joints[j].name;
      throw Error(Status::parse, model.source + ": cannot derive the closing joint: " + std::to_string(actuated.size()) +
                                    " independent joints move finger geometry (" + names +
                                    "); name it as \"closing_joint\" in an override file (docs/grippers.md)");
    }
    g.derivation.closing = "derived";
  }
  double q_lo = joints[g.closing_joint].lower, q_hi = joints[g.closing_joint].upper;
  for (const auto& c : g.couplings) {
    if (c.multiplier == 0) throw Error(Status::parse, o.path + ": coupled joint " + joints[c.joint].name + " has multiplier 0");
    double a = (joints[c.joint].lower - c.offset) / c.multiplier, b = (joints[c.joint].upper - c.offset) / c.multiplier;
    q_lo = std::max(q_lo, std::min(a, b));
    q_hi = std::min(q_hi, std::max(a, b));
  }
  if (!(q_hi > q_lo) || !std::isfinite(q_lo) || !std::isfinite(q_hi))
    throw Error(Status::parse, model.source + ": closing joint " + joints[g.closing_joint].name +
                                  " has no finite range of motion (check its <limit> and the couplings)");
  return {q_lo, q_hi};
}

// A moving link with geometry: its surface centroid at the two ends and the middle of the range.
struct Moving {
  int link;
  Eigen::Vector3d lo, hi, mid;
};

// What steps 2 and 3 know of the fingers: the link poses over the range, the moving links, their
// mean centroid, the direction a0 in which they close, and the palm (centroid of fixed geometry).
struct Fingers {
  std::vector<Pose> poses_lo, poses_hi, poses_mid;
  std::vector<Moving> moving;
  Eigen::Vector3d mean_mid = Eigen::Vector3d::Zero(), a0 = Eigen::Vector3d::Zero(), palm = Eigen::Vector3d::Zero();
};

// Step 2a: the moving links and the closing direction a0 (snapped, positive along its main axis).
Fingers find_fingers(const Gripper& g, double q_lo, double q_hi) {
  const Model& model = *g.model;
  Fingers f;
  std::vector<int> drive = {g.closing_joint};
  for (const auto& c : g.couplings) drive.push_back(c.joint);
  const auto moves = moved_by(model, drive);
  f.poses_lo = model.link_poses(g.joint_values(q_lo));
  f.poses_hi = model.link_poses(g.joint_values(q_hi));
  f.poses_mid = model.link_poses(g.joint_values(0.5 * (q_lo + q_hi)));
  std::vector<Triangle> fixed_tris;
  for (size_t l = 0; l < model.links.size(); ++l) {
    if (model.links[l].ignored || model.links[l].geometry.empty()) continue;
    const int li = static_cast<int>(l);
    if (moves[l]) {
      double area = 0;
      Eigen::Vector3d mid = centroid(triangles(model, f.poses_mid, li), &area);
      if (area > 0)
        f.moving.push_back({li, centroid(triangles(model, f.poses_lo, li)), centroid(triangles(model, f.poses_hi, li)), mid});
    } else {
      auto t = triangles(model, f.poses_mid, li);
      fixed_tris.insert(fixed_tris.end(), t.begin(), t.end());
    }
  }
  const std::string& closing_name = model.joints[g.closing_joint].name;
  if (f.moving.size() < 2)
    throw Error(Status::parse, model.source + ": the closing joint " + closing_name +
                                  " moves fewer than two links with geometry: not a two-finger gripper");
  Eigen::Vector3d mean_motion = Eigen::Vector3d::Zero();
  for (const auto& m : f.moving) {
    mean_motion += (m.hi - m.lo) / f.moving.size();
    f.mean_mid += m.mid / f.moving.size();
  }
  for (const auto& m : f.moving) {
    Eigen::Vector3d relative = (m.hi - m.lo) - mean_motion;
    if (relative.norm() > f.a0.norm()) f.a0 = relative;
  }
  if (!(f.a0.norm() > 1e-9))
    throw Error(Status::parse, model.source + ": the fingers do not move towards each other when " + closing_name +
                                  " moves; name the closing joint in an override file");
  f.a0 = snap(f.a0);
  Eigen::Index k;
  f.a0.cwiseAbs().maxCoeff(&k);
  if (f.a0[k] < 0) f.a0 = -f.a0;
  f.palm = fixed_tris.empty() ? Eigen::Vector3d::Zero() : centroid(fixed_tris);
  return f;
}

// Step 2b: the approach axis, from the override or from the palm towards the fingers.
void choose_approach(Gripper& g, const Override& o, const Fingers& f) {
  if (const auto* v = json::find(o.config, "approach")) {
    g.approach = vector3(*v, "approach", o.path, true);
    g.derivation.axes = o.tag;
  } else {
    g.approach = f.mean_mid - f.palm;
    g.derivation.axes = "derived";
  }
  g.approach -= g.approach.dot(f.a0) * f.a0;
  if (!(g.approach.norm() > 1e-9))
    throw Error(Status::parse, g.model->source + ": cannot derive the approach axis (the fingers are not ahead of the palm); "
                                                "give \"approach\" in an override file");
  g.approach = snap(g.approach);
}

// Step 3 from the override: the two pad faces as given in "pads".
void read_pads(Gripper& g, const Override& o, const Json& pads) {
  const std::string& src = o.path;
  if (!pads.is_array() || pads.size() != 2)
    throw Error(Status::parse, src + ": pads must list two faces {link, centre, normal, height_axis, width, height}");
  for (int s = 0; s < 2; ++s) {
    const auto& p = pads[s];
    PadFace& pad = g.pads[s];
    const auto* link = json::find(p, "link");
    if (!link) throw Error(Status::parse, src + ": pads[" + std::to_string(s) + "] needs \"link\"");
    const std::string link_name = text(*link, "pads[].link", src);
    pad.link = g.model->link_index(link_name);
    if (pad.link < 0) throw Error(Status::parse, src + ": pads names unknown link " + link_name);
    for (const char* key : {"centre", "normal", "height_axis", "width", "height"})
      if (!json::find(p, key)) throw Error(Status::parse, src + ": pads[" + std::to_string(s) + "] needs \"" + key + "\"");
    pad.centre = vector3(p["centre"], "pads[].centre", src);
    pad.normal = vector3(p["normal"], "pads[" + std::to_string(s) + "].normal", src, true);
    const Eigen::Vector3d h = vector3(p["height_axis"], "pads[" + std::to_string(s) + "].height_axis", src, true);
    pad.height_axis = (h - h.dot(pad.normal) * pad.normal).normalized();
    pad.width_axis = pad.height_axis.cross(pad.normal);
    pad.width = number(p["width"], "pads[].width", src);
    pad.height = number(p["height"], "pads[].height", src);
    if (!(pad.width >= 0 && pad.height >= 0 && std::isfinite(pad.width + pad.height) && pad.height_axis.allFinite()))
      throw Error(Status::parse, src + ": pads[" + std::to_string(s) + "] has a bad size or axis");
  }
  g.derivation.pads = o.tag;
}

// The override's pad_links (checked even where "pads" makes them unused), ordered by side along
// a0; nullopt without them.
std::optional<std::array<int, 2>> read_pad_links(const Model& model, const Override& o, const Fingers& f) {
  const auto* v = json::find(o.config, "pad_links");
  if (!v) return std::nullopt;
  if (!v->is_array() || v->size() != 2) throw Error(Status::parse, o.path + ": pad_links must list two link names");
  std::array<int, 2> forced;
  for (int s = 0; s < 2; ++s) {
    const std::string name = text((*v)[s], "pad_links[]", o.path);
    forced[s] = model.link_index(name);
    if (forced[s] < 0) throw Error(Status::parse, o.path + ": pad_links names unknown link " + name);
  }
  auto side_of = [&](int l) { return (centroid(triangles(model, f.poses_mid, l)) - f.mean_mid).dot(f.a0); };
  if (side_of(forced[0]) > side_of(forced[1])) std::swap(forced[0], forced[1]);
  return forced;
}

// Step 3 derived: per side, the innermost sizeable surface facing the other finger, sought with
// the fingers closed (where the pads are the innermost parts), on the override's pad_links if given.
void derive_pads(Gripper& g, const Fingers& f, const std::optional<std::array<int, 2>>& forced) {
  const Model& model = *g.model;
  std::array<std::vector<int>, 2> side_links;
  for (const auto& m : f.moving) side_links[(m.mid - f.mean_mid).dot(f.a0) < 0 ? 0 : 1].push_back(m.link);
  auto separation = [&](bool lo) {
    double s = 0;
    for (const auto& m : f.moving) s += ((m.mid - f.mean_mid).dot(f.a0) < 0 ? -1 : 1) * (lo ? m.lo : m.hi).dot(f.a0);
    return s;
  };
  const auto& poses_closed = separation(true) < separation(false) ? f.poses_lo : f.poses_hi;
  if (forced) {
    side_links = {std::vector<int>{(*forced)[0]}, std::vector<int>{(*forced)[1]}};
    g.derivation.pads = "derived on the override's pad_links";
  } else {
    g.derivation.pads = "derived";
  }
  for (int s = 0; s < 2; ++s)
    g.pads[s] = derive_pad_face(model, poses_closed, side_links[s], s == 0 ? f.a0 : Eigen::Vector3d(-f.a0), g.approach, s + 1);
}

// Step 4: the closing axis from the faces, then the width function and its range (starting where
// overlapping fingers meet), checked to grow monotonically for the inversion to hold.
void set_width_range(Gripper& g, const Fingers& f, double q_lo, double q_hi) {
  const std::string& closing_name = g.model->joints[g.closing_joint].name;
  const Eigen::Vector3d n1 = f.poses_mid[g.pads[0].link].linear() * g.pads[0].normal;
  const Eigen::Vector3d n2 = f.poses_mid[g.pads[1].link].linear() * g.pads[1].normal;
  g.closing = snap(n1 - n2);
  g.approach = snap(g.approach - g.approach.dot(g.closing) * g.closing);
  g.q_at_min = q_lo;
  g.q_at_max = q_hi;
  double w_lo = g.width_at(q_lo), w_hi = g.width_at(q_hi);
  if (w_lo > w_hi) {
    std::swap(g.q_at_min, g.q_at_max);
    std::swap(w_lo, w_hi);
  }
  if (!(w_hi > w_lo + 1e-6) || !(w_hi > 0))
    throw Error(Status::parse, g.model->source + ": the pad faces do not open when " + closing_name + " moves (width " +
                                  std::to_string(w_lo) + " .. " + std::to_string(w_hi) + " m)");
  if (w_lo < 0) {
    double a = g.q_at_min, b = g.q_at_max;
    for (int it = 0; it < 80; ++it) {
      double m = 0.5 * (a + b);
      (g.width_at(m) < 0 ? a : b) = m;
    }
    g.q_at_min = b;
    w_lo = g.width_at(b);
  }
  g.width_min = w_lo;
  g.width_max = w_hi;
  g.build_width_table();
  double previous = -INFINITY;
  for (int k = 0; k <= 64; ++k) {
    double w = g.width_at(g.q_at_min + (g.q_at_max - g.q_at_min) * k / 64.0);
    if (w < previous - 1e-7)
      throw Error(Status::parse, g.model->source + ": the opening width is not monotonic in " + closing_name);
    previous = w;
  }
}

}  // namespace

GripperPtr load_gripper(const std::string& urdf_path, const GripperOptions& options) {
  LoadOptions load = options.load;
  const Override o = read_override(urdf_path, options.config_path, load);
  auto g = std::make_shared<Gripper>();
  g->config_path = o.path;
  g->model = load_urdf(urdf_path, load);
  const auto& joints = g->model->joints;
  // Base values: every joint at 0 clamped into its limits.
  g->base_values.resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) g->base_values[j] = std::clamp(0.0, joints[j].lower, joints[j].upper);

  const auto [q_lo, q_hi] = choose_closing_joint(*g, o);
  const Fingers fingers = find_fingers(*g, q_lo, q_hi);
  choose_approach(*g, o, fingers);
  const auto forced = read_pad_links(*g->model, o, fingers);
  if (const auto* pads = json::find(o.config, "pads")) {
    read_pads(*g, o, *pads);
    const auto& poses_mid = fingers.poses_mid;
    if ((poses_mid[g->pads[0].link] * g->pads[0].centre - fingers.mean_mid).dot(fingers.a0) >
        (poses_mid[g->pads[1].link] * g->pads[1].centre - fingers.mean_mid).dot(fingers.a0))
      std::swap(g->pads[0], g->pads[1]);
  } else {
    derive_pads(*g, fingers, forced);
  }
  set_width_range(*g, fingers, q_lo, q_hi);
  return g;
}

}  // namespace tw::gripper
