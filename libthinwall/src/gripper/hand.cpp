// Deriving the hand view from the kinematic tree (fingers = serial chains from the palm), or reading
// its drives from the override file (docs/grippers.md).
#include "gripper/hand.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "base/error.hpp"
#include "base/json.hpp"

namespace tw::gripper {
namespace fs = std::filesystem;
using Json = tw::json::Json;

std::vector<double> Hand::joint_values(double spread_drive, const std::vector<double>& closing_drives) const {
  std::vector<double> values = open_values;
  auto drive = [&](const DrivenJoint& d, double amount) {
    const Joint& j = model->joints[d.joint];
    values[d.joint] = std::clamp(open_values[d.joint] + d.rate * amount, j.lower, j.upper);
  };
  for (const auto& d : spread) drive(d, spread_drive);
  for (size_t f = 0; f < fingers.size() && f < closing_drives.size(); ++f)
    for (const auto& d : fingers[f].closing) drive(d, closing_drives[f]);
  return model->resolve_mimics(values);
}

namespace {

// The override file as JSON (an empty object when there is none), with its keys checked.
Json read_config(const std::string& path) {
  if (path.empty()) return Json::object();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Status::io, path + ": cannot open the hand override file");
  std::stringstream text;
  text << in.rdbuf();
  const Json config = tw::json::parse(text.str(), path);
  if (!config.is_object())
    throw Error(Status::parse, path + ": the override file must hold one JSON object");
  static const char* known[] = {"closing_joints", "spread_joints", "spread_max", "approach", "ignore_links", "keep_links"};
  for (const auto& item : config.items())
    if (std::none_of(std::begin(known), std::end(known), [&](const char* k) { return item.key() == k; }))
      throw Error(Status::parse, path + ": unknown key \"" + item.key() + "\" for a hand");
  for (const char* key : {"ignore_links", "keep_links"})
    if (config.contains(key) && !(config[key].is_array() && std::all_of(config[key].begin(), config[key].end(),
                                                                         [](const Json& v) { return v.is_string(); })))
      throw Error(Status::parse, path + ": " + key + " must list link names");
  for (const char* key : {"closing_joints", "spread_joints"})
    if (config.contains(key)) {
      if (!config[key].is_object()) throw Error(Status::parse, path + ": " + key + " must map joint names to rates");
      for (const auto& item : config[key].items())
        if (!item.value().is_number() || item.value().get<double>() == 0)
          throw Error(Status::parse, path + ": " + key + "." + item.key() + " must be a non-zero number");
    }
  if (config.contains("approach") &&
      !(config["approach"].is_array() && config["approach"].size() == 3 &&
        std::all_of(config["approach"].begin(), config["approach"].end(), [](const Json& v) { return v.is_number(); })))
    throw Error(Status::parse, path + ": approach must be an array of 3 numbers");
  if (config.contains("spread_max") && !(config["spread_max"].is_number() && config["spread_max"].get<double>() >= 0))
    throw Error(Status::parse, path + ": spread_max must be a number >= 0");
  return config;
}

// Mean of a link's geometry vertices in the root frame (false when it has none).
bool link_centre(const Model& model, const std::vector<Pose>& poses, int link, Eigen::Vector3d& centre, int& count) {
  for (const auto& g : model.links[link].geometry)
    for (Eigen::Index i = 0; i < g.vertices->rows(); ++i) {
      centre += poses[link] * g.origin * Eigen::Vector3d(g.vertices->row(i).transpose());
      ++count;
    }
  return count > 0;
}

// Snaps a unit vector to the nearest coordinate axis when within 20 degrees of it.
Eigen::Vector3d snap_to_axis(Eigen::Vector3d v) {
  v.normalize();
  Eigen::Index k;
  v.cwiseAbs().maxCoeff(&k);
  if (std::fabs(v[k]) < std::cos(20 * M_PI / 180)) return v;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis[k] = v[k] > 0 ? 1 : -1;
  return axis;
}

// The fingers: one per movable joint leaving the palm (the root and the links fixed to it),
// followed through fixed joints to the tip; a chain that branches is refused.
std::vector<Finger> find_fingers(const Model& model, std::vector<bool>& palm) {
  const auto& joints = model.joints;
  std::vector<std::vector<int>> children(model.links.size());
  for (size_t j = 0; j < joints.size(); ++j) children[joints[j].parent].push_back(static_cast<int>(j));
  palm.assign(model.links.size(), false);
  palm[model.root] = true;
  for (const auto& j : joints)  // parents first: fixed children of the palm are palm
    if (palm[j.parent] && j.type == JointType::Fixed) palm[j.child] = true;
  std::vector<Finger> fingers;
  for (size_t j0 = 0; j0 < joints.size(); ++j0) {
    if (!palm[joints[j0].parent] || joints[j0].type == JointType::Fixed) continue;
    Finger finger;
    finger.name = model.links[joints[j0].child].name;
    std::vector<int> frontier = {static_cast<int>(j0)};
    while (!frontier.empty()) {
      const int j = frontier.back();
      frontier.pop_back();
      if (joints[j].type != JointType::Fixed) finger.joints.push_back(j);
      finger.links.push_back(joints[j].child);
      int movable = 0;
      for (int c : children[joints[j].child]) {
        movable += joints[c].type != JointType::Fixed;
        frontier.push_back(c);
      }
      if (movable > 1)
        throw Error(Status::parse, model.source + ": link " + model.links[joints[j].child].name +
                                      " carries several movable joints: a finger must be a serial chain");
    }
    bool geometry = false;
    for (int l : finger.links) geometry = geometry || (!model.links[l].ignored && !model.links[l].geometry.empty());
    if (geometry && std::any_of(finger.joints.begin(), finger.joints.end(), [&](int j) { return joints[j].mimic < 0; }))
      fingers.push_back(std::move(finger));
  }
  return fingers;
}

// Rate sign of a joint opened at value: away from the limit it sits on (+1 when inside its range).
double away_from_limit(const Joint& j, double value) { return value >= j.upper && j.upper > j.lower ? -1.0 : 1.0; }

// The palm links, the approach axis (from the override, else from how the fingertips curl) and the
// palm centre (the palm's front face along the approach), with the hand open at poses.
void derive_approach(Hand& hand, const std::vector<Pose>& poses, const std::vector<bool>& palm, const Json& config,
                     const std::string& config_path) {
  const Model& model = *hand.model;
  const auto& joints = model.joints;
  Eigen::Vector3d palm_sum = Eigen::Vector3d::Zero(), tips = Eigen::Vector3d::Zero();
  int palm_count = 0;
  for (size_t l = 0; l < model.links.size(); ++l)
    if (palm[l] && !model.links[l].ignored && !model.links[l].geometry.empty()) {
      hand.palm_links.push_back(static_cast<int>(l));
      link_centre(model, poses, static_cast<int>(l), palm_sum, palm_count);
    }
  const Eigen::Vector3d palm_centroid = palm_count ? Eigen::Vector3d(palm_sum / palm_count) : Eigen::Vector3d::Zero();
  // Each finger's tip link curls when its last joint turns away from its limit: towards the palm
  // axis and forwards; over all fingers the inward parts cancel and the forward part remains.
  for (const auto& f : hand.fingers) {
    const int last = f.joints.back();
    std::vector<double> turned = hand.open_values;
    turned[last] += 0.05 * away_from_limit(joints[last], turned[last]);
    const auto curled = model.link_poses(model.resolve_mimics(turned));
    Eigen::Vector3d before = Eigen::Vector3d::Zero(), after = Eigen::Vector3d::Zero();
    int n_before = 0, n_after = 0;
    link_centre(model, poses, f.links.back(), before, n_before);
    link_centre(model, curled, f.links.back(), after, n_after);
    if (n_before > 0 && (after - before).norm() > 0) tips += (after - before).normalized();
  }
  if (config.contains("approach")) {
    hand.approach = Eigen::Vector3d(config["approach"][0], config["approach"][1], config["approach"][2]);
    if (!(hand.approach.norm() > 0)) throw Error(Status::parse, config_path + ": approach must not be zero");
    hand.approach.normalize();
  } else {
    if (!(tips.norm() > 1e-6))
      throw Error(Status::parse, model.source + ": cannot derive the approach axis (the fingers do not curl in a common "
                                               "direction); give \"approach\" in an override file");
    hand.approach = snap_to_axis(tips);
  }
  double front = 0;
  for (int l : hand.palm_links)
    for (const auto& g : model.links[l].geometry)
      for (Eigen::Index i = 0; i < g.vertices->rows(); ++i)
        front = std::max(front, (poses[l] * g.origin * Eigen::Vector3d(g.vertices->row(i).transpose()) - palm_centroid).dot(hand.approach));
  hand.palm_centre = palm_centroid + front * hand.approach;
}

// Each finger's spread and closing drives (named in the override, else derived per finger), their
// travel (drive_max) and the hand's spread_max, with the hand open at poses.
void derive_drives(Hand& hand, const std::vector<Pose>& poses, const Json& config, const std::string& config_path) {
  const Model& model = *hand.model;
  const auto& joints = model.joints;
  auto joint_named = [&](const std::string& name, const char* key) {
    const int j = model.joint_index(name);
    if (j < 0) throw Error(Status::parse, config_path + ": " + key + " names unknown joint " + name);
    if (joints[j].type == JointType::Fixed || joints[j].mimic >= 0)
      throw Error(Status::parse, config_path + ": " + key + " names " + name + ", a fixed or mimic joint");
    return j;
  };
  const bool named = config.contains("closing_joints") || config.contains("spread_joints");
  hand.derivation = named ? "override " + config_path : "derived";
  std::map<int, double> spread_rates, closing_rates;
  if (named) {
    const Json spread = config.value("spread_joints", Json::object()), closing = config.value("closing_joints", Json::object());
    for (const auto& item : spread.items()) spread_rates[joint_named(item.key(), "spread_joints")] = item.value().get<double>();
    for (const auto& item : closing.items()) closing_rates[joint_named(item.key(), "closing_joints")] = item.value().get<double>();
  }
  for (auto& finger : hand.fingers) {
    for (size_t k = 0; k < finger.joints.size(); ++k) {
      const int j = finger.joints[k];
      if (joints[j].mimic >= 0) continue;
      const Eigen::Vector3d axis = (poses[joints[j].parent] * joints[j].origin).linear() * joints[j].axis;
      const bool spread = named ? spread_rates.count(j) > 0
                                : k == 0 && joints[j].type != JointType::Prismatic && std::fabs(axis.dot(hand.approach)) > std::cos(10 * M_PI / 180);
      const double rate = named ? (spread ? spread_rates[j] : closing_rates.count(j) ? closing_rates[j] : 0.0)
                                : away_from_limit(joints[j], hand.open_values[j]);
      if (rate == 0) continue;
      if (spread) {
        finger.spread = j;
        hand.spread.push_back({j, rate});
      } else {
        finger.closing.push_back({j, rate});
      }
    }
    if (finger.closing.empty())
      throw Error(Status::parse, model.source + ": finger " + finger.name + " has no closing joint" +
                                    (named ? " in closing_joints of " + config_path : std::string()));
    for (const auto& d : finger.closing) {
      const Joint& j = joints[d.joint];
      const double travel = (d.rate > 0 ? j.upper - hand.open_values[d.joint] : hand.open_values[d.joint] - j.lower) / std::fabs(d.rate);
      if (!std::isfinite(travel))
        throw Error(Status::parse, model.source + ": closing joint " + j.name + " has no finite limit to close to");
      finger.drive_max = std::max(finger.drive_max, travel);
    }
    if (!(finger.drive_max > 0))
      throw Error(Status::parse, model.source + ": finger " + finger.name + " cannot close: its joints start at their limits");
  }
  hand.spread_max = hand.spread.empty() ? 0.0 : INFINITY;
  for (const auto& d : hand.spread) {
    const Joint& j = joints[d.joint];
    hand.spread_max = std::min(hand.spread_max, (d.rate > 0 ? j.upper - hand.open_values[d.joint]
                                                              : hand.open_values[d.joint] - j.lower) / std::fabs(d.rate));
  }
  if (config.contains("spread_max")) hand.spread_max = std::min(hand.spread_max, config["spread_max"].get<double>());
  if (!std::isfinite(hand.spread_max)) hand.spread_max = M_PI;
}

}  // namespace

HandPtr load_hand(const std::string& urdf_path, const GripperOptions& options) {
  std::string config_path = options.config_path;
  if (config_path.empty()) {
    fs::path beside = fs::path(urdf_path).parent_path() / (fs::path(urdf_path).stem().string() + ".gripper.json");
    std::error_code ec;
    if (fs::is_regular_file(beside, ec)) config_path = beside.string();
  }
  const Json config = read_config(config_path);
  LoadOptions load = options.load;
  for (const auto& name : config.value("ignore_links", Json::array())) load.ignore_links.push_back(name);
  for (const auto& name : config.value("keep_links", Json::array())) load.keep_links.push_back(name);
  auto hand = std::make_shared<Hand>();
  hand->model = load_urdf(urdf_path, load);
  hand->config_path = config_path;
  const Model& model = *hand->model;
  const auto& joints = model.joints;

  std::vector<bool> palm;
  hand->fingers = find_fingers(model, palm);
  if (hand->fingers.size() < 2)
    throw Error(Status::parse, model.source + ": " + std::to_string(hand->fingers.size()) +
                                  " finger chains leave the palm; a hand needs at least two");
  hand->open_values.resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) hand->open_values[j] = std::clamp(0.0, joints[j].lower, joints[j].upper);
  const auto poses = model.link_poses(model.resolve_mimics(hand->open_values));

  derive_approach(*hand, poses, palm, config, config_path);
  derive_drives(*hand, poses, config, config_path);
  return hand;
}

}  // namespace tw::gripper
