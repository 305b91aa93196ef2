// Deriving the parallel-jaw abstraction from the kinematic tree and the finger geometry, or
// reading it from the override file (docs/grippers.md).
#include "gripper/parallel_jaw.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "base/files.hpp"
#include "error.hpp"
#include "gripper/json.hpp"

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
    throw Error(TW_ERR_INVALID_ARGUMENT, "width " + std::to_string(width) + " m is outside the gripper's range [" +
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

// Snaps a unit vector to the nearest coordinate axis when within 5 degrees of it.
Eigen::Vector3d snap(Eigen::Vector3d v) {
  v.normalize();
  Eigen::Index k;
  v.cwiseAbs().maxCoeff(&k);
  if (std::fabs(v[k]) > std::cos(5 * M_PI / 180)) {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[k] = v[k] > 0 ? 1 : -1;
    return axis;
  }
  return v;
}

// One triangle of the gripper's surface in the root frame.
struct Triangle {
  int link;
  Eigen::Vector3d a, b, c, normal;
  double area;
};

std::vector<Triangle> triangles(const Model& model, const std::vector<Pose>& poses, int link) {
  std::vector<Triangle> out;
  for (const auto& g : model.links[link].geometry) {
    const Pose t = poses[link] * g.origin;
    const auto& v = *g.vertices;
    for (Eigen::Index f = 0; f < g.faces->rows(); ++f) {
      Triangle tri;
      tri.link = link;
      tri.a = t * Eigen::Vector3d(v.row((*g.faces)(f, 0)).transpose());
      tri.b = t * Eigen::Vector3d(v.row((*g.faces)(f, 1)).transpose());
      tri.c = t * Eigen::Vector3d(v.row((*g.faces)(f, 2)).transpose());
      Eigen::Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a);
      tri.area = 0.5 * n.norm();
      if (!(tri.area > 0)) continue;
      tri.normal = n / (2 * tri.area);
      out.push_back(tri);
    }
  }
  return out;
}

// Area-weighted centroid of a link's surface in the root frame (nullopt-like: area 0).
Eigen::Vector3d centroid(const std::vector<Triangle>& tris, double* area = nullptr) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0;
  for (const auto& t : tris) {
    sum += t.area * (t.a + t.b + t.c) / 3;
    total += t.area;
  }
  if (area) *area = total;
  return total > 0 ? Eigen::Vector3d(sum / total) : sum;
}

// Three finite numbers from the override file; a direction (not the zero vector) comes back unit.
Eigen::Vector3d vector3(const json::Value& v, const std::string& what, const std::string& source, bool direction = false) {
  if (v.type != json::Value::Type::Array || v.array.size() != 3)
    throw Error(TW_ERR_PARSE, source + ": " + what + " must be an array of 3 numbers");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (v.array[k].type != json::Value::Type::Number) throw Error(TW_ERR_PARSE, source + ": " + what + " must hold numbers");
    out[k] = v.array[k].number;
  }
  if (!out.allFinite()) throw Error(TW_ERR_PARSE, source + ": " + what + " must hold finite numbers");
  if (direction && !(out.stableNorm() > 1e-12)) throw Error(TW_ERR_PARSE, source + ": " + what + " is the zero vector");
  return direction ? out.stableNormalized() : out;
}

double number(const json::Value& v, const std::string& what, const std::string& source) {
  if (v.type != json::Value::Type::Number) throw Error(TW_ERR_PARSE, source + ": " + what + " must be a number");
  return v.number;
}

const std::string& text(const json::Value& v, const std::string& what, const std::string& source) {
  if (v.type != json::Value::Type::String) throw Error(TW_ERR_PARSE, source + ": " + what + " must be a string");
  return v.string;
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

}  // namespace

GripperPtr load_gripper(const std::string& urdf_path, const GripperOptions& options) {
  // The override file: given, or <stem>.gripper.json beside the URDF.
  std::string config_path = options.config_path;
  if (config_path.empty()) {
    fs::path beside = fs::path(urdf_path).parent_path() / (fs::path(urdf_path).stem().string() + ".gripper.json");
    std::error_code ec;
    if (fs::is_regular_file(beside, ec)) config_path = beside.string();
  }
  json::Value config;
  LoadOptions load = options.load;
  if (!config_path.empty()) {
    config = json::parse(read_regular_file(config_path, kMaxTextFileBytes), config_path);
    if (!config.is_object()) throw Error(TW_ERR_PARSE, config_path + ": the override file must hold a JSON object");
    static const char* known[] = {"closing_joint", "coupled_joints", "pad_links", "pads", "approach", "ignore_links", "keep_links"};
    for (const auto& member : config.object)  // not a structured binding: clang 14 cannot capture one
      if (const std::string& key = member.first;
          std::none_of(std::begin(known), std::end(known), [&](const char* k) { return key == k; }))
        throw Error(TW_ERR_PARSE, config_path + ": unknown key \"" + key + "\"");
    for (const char* key : {"ignore_links", "keep_links"})
      if (const auto* v = config.find(key)) {
        if (v->type != json::Value::Type::Array) throw Error(TW_ERR_PARSE, config_path + ": " + key + " must list link names");
        for (const auto& item : v->array)
          (key[0] == 'i' ? load.ignore_links : load.keep_links).push_back(text(item, std::string(key) + "[]", config_path));
      }
  }
  auto model = load_urdf(urdf_path, load);
  auto g = std::make_shared<Gripper>();
  g->config_path = config_path;
  const std::string override_tag = "override " + config_path;
  const std::string& src = config_path;
  g->model = model;
  const auto& joints = model->joints;
  auto joint_named = [&](const std::string& name, const char* what) {
    int j = model->joint_index(name);
    if (j < 0) throw Error(TW_ERR_PARSE, src + ": " + what + " names unknown joint " + name);
    return j;
  };

  // Base values: every joint at 0 clamped into its limits.
  g->base_values.resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) g->base_values[j] = std::clamp(0.0, joints[j].lower, joints[j].upper);

  // 1. The closing joint and the joints driven with it.
  auto free_joints_moving_geometry = [&]() {
    std::vector<int> out;
    for (size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].type == JointType::Fixed || joints[j].mimic >= 0) continue;
      auto moves = moved_by(*model, {static_cast<int>(j)});
      for (size_t l = 0; l < model->links.size(); ++l)
        if (moves[l] && !model->links[l].ignored && !model->links[l].geometry.empty()) {
          out.push_back(static_cast<int>(j));
          break;
        }
    }
    return out;
  };
  auto root_axis = [&](int j) {
    const auto poses = model->link_poses(model->resolve_mimics(g->base_values));
    return Eigen::Vector3d((poses[joints[j].parent] * joints[j].origin).linear() * joints[j].axis);
  };
  if (const auto* v = config.find("closing_joint")) {
    g->closing_joint = joint_named(text(*v, "closing_joint", src), "closing_joint");
    if (joints[g->closing_joint].type == JointType::Fixed || joints[g->closing_joint].mimic >= 0)
      throw Error(TW_ERR_PARSE, src + ": closing_joint " + joints[g->closing_joint].name + " is fixed or a mimic joint");
    g->derivation.closing = override_tag;
    if (const auto* c = config.find("coupled_joints")) {
      if (!c->is_object()) throw Error(TW_ERR_PARSE, src + ": coupled_joints must map joint names to multipliers");
      for (const auto& [name, m] : c->object) g->couplings.push_back({joint_named(name, "coupled_joints"), number(m, "coupled_joints." + name, src), 0});
    }
  } else {
    auto actuated = free_joints_moving_geometry();
    if (actuated.size() == 1) {
      g->closing_joint = actuated[0];
    } else if (actuated.size() == 2 && joints[actuated[0]].type == JointType::Prismatic &&
               joints[actuated[1]].type == JointType::Prismatic &&
               std::fabs(std::fabs(root_axis(actuated[0]).dot(root_axis(actuated[1]))) - 1) < 1e-3) {
      // Two independent fingers on one line (WSG-50): driven symmetrically, in opposite directions.
      g->closing_joint = actuated[0];
      g->couplings.push_back({actuated[1], -root_axis(actuated[0]).dot(root_axis(actuated[1])), 0});
    } else {
      std::string names;
      for (int j : actuated) names += (names.empty() ? "" : ", ") + joints[j].name;
      throw Error(TW_ERR_PARSE, model->source + ": cannot derive the closing joint: " + std::to_string(actuated.size()) +
                                    " independent joints move finger geometry (" + names +
                                    "); name it as \"closing_joint\" in an override file (docs/grippers.md)");
    }
    g->derivation.closing = "derived";
  }
  // Range of the closing joint where every coupled joint stays within its limits.
  double q_lo = joints[g->closing_joint].lower, q_hi = joints[g->closing_joint].upper;
  for (const auto& c : g->couplings) {
    if (c.multiplier == 0) throw Error(TW_ERR_PARSE, src + ": coupled joint " + joints[c.joint].name + " has multiplier 0");
    double a = (joints[c.joint].lower - c.offset) / c.multiplier, b = (joints[c.joint].upper - c.offset) / c.multiplier;
    q_lo = std::max(q_lo, std::min(a, b));
    q_hi = std::min(q_hi, std::max(a, b));
  }
  if (!(q_hi > q_lo) || !std::isfinite(q_lo) || !std::isfinite(q_hi))
    throw Error(TW_ERR_PARSE, model->source + ": closing joint " + joints[g->closing_joint].name +
                                  " has no finite range of motion (check its <limit> and the couplings)");
  const double q_mid = 0.5 * (q_lo + q_hi);

  // 2. Moving links, the approach axis and the two sides.
  std::vector<int> drive = {g->closing_joint};
  for (const auto& c : g->couplings) drive.push_back(c.joint);
  const auto moves = moved_by(*model, drive);
  const auto poses_lo = model->link_poses(g->joint_values(q_lo));
  const auto poses_hi = model->link_poses(g->joint_values(q_hi));
  const auto poses_mid = model->link_poses(g->joint_values(q_mid));
  struct Moving {
    int link;
    Eigen::Vector3d lo, hi, mid;
  };
  std::vector<Moving> moving;
  std::vector<Triangle> fixed_tris;
  for (size_t l = 0; l < model->links.size(); ++l) {
    if (model->links[l].ignored || model->links[l].geometry.empty()) continue;
    const int li = static_cast<int>(l);
    if (moves[l]) {
      double area = 0;
      Eigen::Vector3d mid = centroid(triangles(*model, poses_mid, li), &area);
      if (area > 0) moving.push_back({li, centroid(triangles(*model, poses_lo, li)), centroid(triangles(*model, poses_hi, li)), mid});
    } else {
      auto t = triangles(*model, poses_mid, li);
      fixed_tris.insert(fixed_tris.end(), t.begin(), t.end());
    }
  }
  if (moving.size() < 2)
    throw Error(TW_ERR_PARSE, model->source + ": the closing joint " + joints[g->closing_joint].name +
                                  " moves fewer than two links with geometry: not a two-finger gripper");
  Eigen::Vector3d mean_motion = Eigen::Vector3d::Zero(), mean_mid = Eigen::Vector3d::Zero();
  for (const auto& m : moving) {
    mean_motion += (m.hi - m.lo) / moving.size();
    mean_mid += m.mid / moving.size();
  }
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  for (const auto& m : moving) {
    Eigen::Vector3d relative = (m.hi - m.lo) - mean_motion;
    if (relative.norm() > a0.norm()) a0 = relative;
  }
  if (!(a0.norm() > 1e-9))
    throw Error(TW_ERR_PARSE, model->source + ": the fingers do not move towards each other when " +
                                  joints[g->closing_joint].name + " moves; name the closing joint in an override file");
  a0 = snap(a0);
  {
    Eigen::Index k;
    a0.cwiseAbs().maxCoeff(&k);
    if (a0[k] < 0) a0 = -a0;
  }
  const Eigen::Vector3d palm = fixed_tris.empty() ? Eigen::Vector3d::Zero() : centroid(fixed_tris);
  if (const auto* v = config.find("approach")) {
    g->approach = vector3(*v, "approach", src, true);
    g->derivation.axes = override_tag;
  } else {
    g->approach = mean_mid - palm;
    g->derivation.axes = "derived";
  }
  g->approach -= g->approach.dot(a0) * a0;
  if (!(g->approach.norm() > 1e-9))
    throw Error(TW_ERR_PARSE, model->source + ": cannot derive the approach axis (the fingers are not ahead of the palm); "
                                              "give \"approach\" in an override file");
  g->approach = snap(g->approach);

  // 3. The pad faces: per side, the innermost sizeable surface facing the other finger.
  std::array<std::vector<int>, 2> side_links;
  for (const auto& m : moving) side_links[(m.mid - mean_mid).dot(a0) < 0 ? 0 : 1].push_back(m.link);
  // Faces are sought with the fingers closed, where the pads are the innermost parts.
  auto separation = [&](bool lo) {
    double s = 0;
    for (const auto& m : moving) s += ((m.mid - mean_mid).dot(a0) < 0 ? -1 : 1) * (lo ? m.lo : m.hi).dot(a0);
    return s;
  };
  const auto& poses_closed = separation(true) < separation(false) ? poses_lo : poses_hi;
  std::array<int, 2> forced = {-1, -1};
  if (const auto* v = config.find("pad_links")) {
    if (v->type != json::Value::Type::Array || v->array.size() != 2)
      throw Error(TW_ERR_PARSE, src + ": pad_links must list two link names");
    for (int s = 0; s < 2; ++s) {
      forced[s] = model->link_index(text(v->array[s], "pad_links[]", src));
      if (forced[s] < 0) throw Error(TW_ERR_PARSE, src + ": pad_links names unknown link " + v->array[s].string);
    }
    // Order the named pads by side along a0.
    auto side_of = [&](int l) { return (centroid(triangles(*model, poses_mid, l)) - mean_mid).dot(a0); };
    if (side_of(forced[0]) > side_of(forced[1])) std::swap(forced[0], forced[1]);
  }
  if (const auto* v = config.find("pads")) {
    if (v->type != json::Value::Type::Array || v->array.size() != 2)
      throw Error(TW_ERR_PARSE, src + ": pads must list two faces {link, centre, normal, height_axis, width, height}");
    for (int s = 0; s < 2; ++s) {
      const auto& p = v->array[s];
      PadFace& pad = g->pads[s];
      const auto* link = p.find("link");
      if (!link) throw Error(TW_ERR_PARSE, src + ": pads[" + std::to_string(s) + "] needs \"link\"");
      pad.link = model->link_index(text(*link, "pads[].link", src));
      if (pad.link < 0) throw Error(TW_ERR_PARSE, src + ": pads names unknown link " + link->string);
      for (const char* key : {"centre", "normal", "height_axis", "width", "height"})
        if (!p.find(key)) throw Error(TW_ERR_PARSE, src + ": pads[" + std::to_string(s) + "] needs \"" + key + "\"");
      pad.centre = vector3(*p.find("centre"), "pads[].centre", src);
      pad.normal = vector3(*p.find("normal"), "pads[" + std::to_string(s) + "].normal", src, true);
      const Eigen::Vector3d h = vector3(*p.find("height_axis"), "pads[" + std::to_string(s) + "].height_axis", src, true);
      pad.height_axis = (h - h.dot(pad.normal) * pad.normal).normalized();
      pad.width_axis = pad.height_axis.cross(pad.normal);
      pad.width = number(*p.find("width"), "pads[].width", src);
      pad.height = number(*p.find("height"), "pads[].height", src);
      if (!(pad.width >= 0 && pad.height >= 0 && std::isfinite(pad.width + pad.height) && pad.height_axis.allFinite()))
        throw Error(TW_ERR_PARSE, src + ": pads[" + std::to_string(s) + "] has a bad size or axis");
    }
    if ((poses_mid[g->pads[0].link] * g->pads[0].centre - mean_mid).dot(a0) >
        (poses_mid[g->pads[1].link] * g->pads[1].centre - mean_mid).dot(a0))
      std::swap(g->pads[0], g->pads[1]);
    g->derivation.pads = override_tag;
  } else {
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d inward = s == 0 ? a0 : Eigen::Vector3d(-a0);
      std::vector<Triangle> facing;
      std::vector<int> links = forced[s] >= 0 ? std::vector<int>{forced[s]} : side_links[s];
      for (int l : links)
        for (const auto& t : triangles(*model, poses_closed, l))
          if (t.normal.dot(inward) > 0.9) facing.push_back(t);
      if (facing.empty())
        throw Error(TW_ERR_PARSE, model->source + ": no surface of finger " + std::to_string(s + 1) +
                                      " faces the other finger; give \"pads\" in an override file (docs/grippers.md)");
      // Sliding band of depth `bin` over the facing triangles, innermost first: the first band
      // holding at least 10 mm^2 (and 2 % of the largest band) is the contact face.
      const double bin = 5e-4;
      std::vector<std::pair<double, double>> depth;  // (p, area), p descending
      for (const auto& t : facing) depth.emplace_back((t.a + t.b + t.c).dot(inward) / 3, t.area);
      std::sort(depth.begin(), depth.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
      std::vector<double> band_area(depth.size());
      double window = 0, largest = 0;
      for (size_t i = 0, j = 0; i < depth.size(); ++i) {
        while (j < depth.size() && depth[j].first >= depth[i].first - bin) window += depth[j++].second;
        band_area[i] = window;
        largest = std::max(largest, window);
        window -= depth[i].second;
      }
      double top = depth.front().first;
      for (size_t i = 0; i < depth.size(); ++i)
        if (band_area[i] >= std::max(0.02 * largest, 1e-5)) {
          top = depth[i].first;
          break;
        }
      std::vector<Triangle> band;
      std::map<int, double> area_by_link;
      for (const auto& t : facing) {
        double p = (t.a + t.b + t.c).dot(inward) / 3;
        if (p <= top + 1e-9 && p >= top - bin) {
          band.push_back(t);
          area_by_link[t.link] += t.area;
        }
      }
      int pad_link = std::max_element(area_by_link.begin(), area_by_link.end(),
                                      [](const auto& x, const auto& y) { return x.second < y.second; })->first;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      std::vector<Triangle> face;
      for (const auto& t : band)
        if (t.link == pad_link) {
          face.push_back(t);
          n += t.area * t.normal;
        }
      n = snap(n);
      Eigen::Vector3d h = g->approach - g->approach.dot(n) * n;
      h.normalize();
      Eigen::Vector3d w = h.cross(n);
      double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
      for (const auto& t : face)
        for (const Eigen::Vector3d* p : {&t.a, &t.b, &t.c}) {
          lo[0] = std::min(lo[0], p->dot(w)), hi[0] = std::max(hi[0], p->dot(w));
          lo[1] = std::min(lo[1], p->dot(h)), hi[1] = std::max(hi[1], p->dot(h));
        }
      const Eigen::Vector3d c0 = centroid(face);
      const Eigen::Vector3d centre = c0 + (0.5 * (lo[0] + hi[0]) - c0.dot(w)) * w + (0.5 * (lo[1] + hi[1]) - c0.dot(h)) * h;
      const Pose to_link = poses_closed[pad_link].inverse();
      PadFace& pad = g->pads[s];
      pad.link = pad_link;
      pad.centre = to_link * centre;
      pad.normal = to_link.linear() * n;
      pad.height_axis = to_link.linear() * h;
      pad.width_axis = to_link.linear() * w;
      pad.width = hi[0] - lo[0];
      pad.height = hi[1] - lo[1];
    }
    g->derivation.pads = forced[0] >= 0 ? "derived on the override's pad_links" : "derived";
  }

  // 4. Closing axis from the faces, then the width function and its range.
  const Eigen::Vector3d n1 = poses_mid[g->pads[0].link].linear() * g->pads[0].normal;
  const Eigen::Vector3d n2 = poses_mid[g->pads[1].link].linear() * g->pads[1].normal;
  g->closing = snap(n1 - n2);
  g->approach = snap(g->approach - g->approach.dot(g->closing) * g->closing);
  g->q_at_min = q_lo;
  g->q_at_max = q_hi;
  double w_lo = g->width_at(q_lo), w_hi = g->width_at(q_hi);
  if (w_lo > w_hi) {
    std::swap(g->q_at_min, g->q_at_max);
    std::swap(w_lo, w_hi);
  }
  if (!(w_hi > w_lo + 1e-6) || !(w_hi > 0))
    throw Error(TW_ERR_PARSE, model->source + ": the pad faces do not open when " + joints[g->closing_joint].name +
                                  " moves (width " + std::to_string(w_lo) + " .. " + std::to_string(w_hi) + " m)");
  if (w_lo < 0) {
    // Fingers that overlap at the joint limit: the range starts where the faces meet.
    double a = g->q_at_min, b = g->q_at_max;
    for (int it = 0; it < 80; ++it) {
      double m = 0.5 * (a + b);
      (g->width_at(m) < 0 ? a : b) = m;
    }
    g->q_at_min = b;
    w_lo = g->width_at(b);
  }
  g->width_min = w_lo;
  g->width_max = w_hi;
  g->build_width_table();
  // The width must grow monotonically from q_at_min to q_at_max for the inversion to hold.
  double previous = -INFINITY;
  for (int k = 0; k <= 64; ++k) {
    double w = g->width_at(g->q_at_min + (g->q_at_max - g->q_at_min) * k / 64.0);
    if (w < previous - 1e-7)
      throw Error(TW_ERR_PARSE, model->source + ": the opening width is not monotonic in " + joints[g->closing_joint].name);
    previous = w;
  }
  return g;
}

}  // namespace tw::gripper
