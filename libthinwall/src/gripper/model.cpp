// URDF loading with urdfdom, mesh geometry through the mesh room's reader, forward kinematics.
#include "gripper/model.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "base/error.hpp"
#include "base/files.hpp"
#include "mesh/build.hpp"

namespace tw::gripper {
namespace fs = std::filesystem;

int Model::link_index(const std::string& name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int Model::joint_index(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> Model::resolve_mimics(std::vector<double> values) const {
  // Mimic chains were checked acyclic at load; follow each to its free joint.
  std::vector<double> out(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    double multiplier = 1, offset = 0;
    size_t k = j;
    while (joints[k].mimic >= 0) {
      offset = multiplier * joints[k].offset + offset;
      multiplier *= joints[k].multiplier;
      k = static_cast<size_t>(joints[k].mimic);
    }
    out[j] = multiplier * values[k] + offset;
  }
  return out;
}

std::vector<Pose> Model::link_poses(const std::vector<double>& values) const {
  std::vector<Pose> poses(links.size(), Pose::Identity());
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    Pose motion = Pose::Identity();
    if (joint.type == JointType::Prismatic) motion.translation() = joint.axis * values[j];
    else if (joint.type != JointType::Fixed) motion.linear() = Eigen::AngleAxisd(values[j], joint.axis).toRotationMatrix();
    poses[joint.child] = poses[joint.parent] * joint.origin * motion;
  }
  return poses;
}

namespace {

// Collects urdfdom's console messages during one parse (console_bridge is global: one at a time).
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors = true;
  }
  std::string messages;
  bool errors = false;
};
std::mutex parse_mutex;

Pose to_pose(const urdf::Pose& p) {
  Pose out = Pose::Identity();
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

// Triangulated box, cylinder (axis z) or sphere centred at the origin.
void tessellate(Shape shape, const Eigen::Vector3d& size, Vertices& v, Faces& f) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> tris;
  if (shape == Shape::Box) {
    for (int i = 0; i < 8; ++i)
      points.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z());
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      tris.emplace_back(q[0], q[1], q[2]);
      tris.emplace_back(q[0], q[2], q[3]);
    }
  } else if (shape == Shape::Cylinder) {
    const int n = 24;
    const double r = size.x(), h = size.y();
    for (int i = 0; i < n; ++i) {
      double a = 2 * M_PI * i / n;
      points.emplace_back(r * std::cos(a), r * std::sin(a), -0.5 * h);
      points.emplace_back(r * std::cos(a), r * std::sin(a), 0.5 * h);
    }
    points.emplace_back(0, 0, -0.5 * h);
    points.emplace_back(0, 0, 0.5 * h);
    for (int i = 0; i < n; ++i) {
      int a = 2 * i, b = 2 * ((i + 1) % n);
      tris.emplace_back(a, b, b + 1);
      tris.emplace_back(a, b + 1, a + 1);
      tris.emplace_back(2 * n, b, a);
      tris.emplace_back(2 * n + 1, a + 1, b + 1);
    }
  } else {
    const int rings = 8, sectors = 16;
    const double r = size.x();
    points.emplace_back(0, 0, -r);
    for (int i = 1; i < rings; ++i)
      for (int j = 0; j < sectors; ++j) {
        double t = M_PI * i / rings - M_PI / 2, p = 2 * M_PI * j / sectors;
        points.emplace_back(r * std::cos(t) * std::cos(p), r * std::cos(t) * std::sin(p), r * std::sin(t));
      }
    points.emplace_back(0, 0, r);
    auto at = [&](int i, int j) { return 1 + (i - 1) * sectors + (j % sectors); };
    const int top = static_cast<int>(points.size()) - 1;
    for (int j = 0; j < sectors; ++j) {
      tris.emplace_back(0, at(1, j + 1), at(1, j));
      tris.emplace_back(top, at(rings - 1, j), at(rings - 1, j + 1));
      for (int i = 1; i < rings - 1; ++i) {
        tris.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
        tris.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
      }
    }
  }
  v.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  f.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) f.row(static_cast<Eigen::Index>(i)) = tris[i].transpose().cast<int32_t>();
}

// Folders where package://NAME may live: the options' path, then ROS_PACKAGE_PATH.
std::vector<std::string> package_folders(const LoadOptions& options) {
  std::vector<std::string> folders = options.package_path;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream list(env);
    std::string item;
    while (std::getline(list, item, ':'))
      if (!item.empty()) folders.push_back(item);
  }
  return folders;
}

class Loader {
 public:
  Loader(const std::string& base, const std::string& source, const LoadOptions& options)
      : base_(base), source_(source), options_(options) {}

  // Resolves a mesh URI (relative, absolute, file://, package://NAME/...) to an existing file.
  std::string resolve(const std::string& uri, const std::string& link) const {
    std::string path = uri;
    if (path.rfind("file://", 0) == 0) path = path.substr(7);
    if (path.rfind("package://", 0) == 0) {
      const std::string rest = path.substr(10);
      const std::string package = rest.substr(0, rest.find('/'));
      const std::string inside = rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
      std::string tried;
      for (const auto& folder : package_folders(options_)) {
        for (const fs::path& candidate : {fs::path(folder) / package / inside, fs::path(folder) / inside}) {
          if (candidate == fs::path(folder) / inside && fs::path(folder).filename() != package) continue;
          std::error_code ec;
          if (fs::is_regular_file(candidate, ec)) return candidate.string();
        }
        tried += (tried.empty() ? "" : ", ") + folder;
      }
      throw Error(TW_ERR_IO, source_ + ": link " + link + ": mesh " + uri + " not found: package " + package +
                                 " is in none of the package folders (" + (tried.empty() ? "none given" : tried) +
                                 "; set the package path option or ROS_PACKAGE_PATH)");
    }
    fs::path file = fs::path(path).is_absolute() ? fs::path(path) : fs::path(base_) / path;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw Error(TW_ERR_IO, source_ + ": link " + link + ": mesh file " + uri + " not found (looked for " +
                                 file.string() + ")");
    return file.string();
  }

  Geometry geometry(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& link) {
    Geometry out;
    const double numbers[] = {origin.position.x, origin.position.y, origin.position.z, origin.rotation.x,
                              origin.rotation.y, origin.rotation.z, origin.rotation.w};
    for (double v : numbers)
      if (!std::isfinite(v)) throw Error(TW_ERR_PARSE, source_ + ": link " + link + ": a geometry origin is not finite");
    out.origin = to_pose(origin);
    auto v = std::make_shared<Vertices>();
    auto f = std::make_shared<Faces>();
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        out.shape = Shape::Box;
        out.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        out.source = "box";
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        out.shape = Shape::Cylinder;
        out.size = Eigen::Vector3d(c.radius, c.length, 0);
        out.source = "cylinder";
        break;
      }
      case urdf::Geometry::SPHERE: {
        out.shape = Shape::Sphere;
        out.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(g).radius, 0, 0);
        out.source = "sphere";
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        out.shape = Shape::Mesh;
        out.source = resolve(m.filename, link);
        const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
        if (!(scale.minCoeff() > 0) || !scale.allFinite())
          throw Error(TW_ERR_PARSE, source_ + ": link " + link + ": mesh " + m.filename + " has a non-positive scale");
        const std::string key = out.source + "|" + std::to_string(scale.x()) + "," + std::to_string(scale.y()) + "," +
                                std::to_string(scale.z());
        if (auto hit = meshes_.find(key); hit != meshes_.end()) {
          out.vertices = hit->second.first;
          out.faces = hit->second.second;
          return out;
        }
        try {
          read_mesh_file(out.source, 1.0, *v, *f);
        } catch (const Error& e) {
          throw Error(e.status(), source_ + ": link " + link + ": " + e.what());
        }
        if (f->rows() == 0)
          throw Error(TW_ERR_MESH, source_ + ": link " + link + ": mesh " + out.source + " has no triangles");
        for (Eigen::Index i = 0; i < v->rows(); ++i) v->row(i) = v->row(i).cwiseProduct(scale.transpose());
        out.vertices = v;
        out.faces = f;
        meshes_[key] = {out.vertices, out.faces};
        return out;
      }
      default:
        throw Error(TW_ERR_PARSE, source_ + ": link " + link + ": unknown geometry type");
    }
    if (!(out.size.maxCoeff() > 0) || !out.size.allFinite())
      throw Error(TW_ERR_PARSE, source_ + ": link " + link + ": " + out.source + " has a non-positive size");
    tessellate(out.shape, out.size, *v, *f);
    out.vertices = v;
    out.faces = f;
    return out;
  }

 private:
  std::string base_, source_;
  const LoadOptions& options_;
  std::map<std::string, std::pair<std::shared_ptr<const Vertices>, std::shared_ptr<const Faces>>> meshes_;
};

// Names travel into messages, JSON and Python strings: they must be valid UTF-8.
void require_utf8(const std::string& text, const char* what, const std::string& source) {
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t extra = c < 0x80 ? 0 : (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : 4;
    bool ok = extra < 4 && i + extra < text.size();
    for (size_t k = 1; ok && k <= extra; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (!ok) throw Error(TW_ERR_PARSE, source + ": " + what + " is not valid UTF-8 (at byte " + std::to_string(i) + ")");
    i += extra + 1;
  }
}

// The numbers a joint carries (origin, axis, limits, mimic) must be finite; urdfdom accepts nan and inf.
void check_joint_numbers(const urdf::Joint& j, const std::string& source) {
  const auto& o = j.parent_to_joint_origin_transform;
  const double values[] = {o.position.x, o.position.y, o.position.z, o.rotation.x, o.rotation.y, o.rotation.z,
                           o.rotation.w, j.axis.x, j.axis.y, j.axis.z};
  for (double v : values)
    if (!std::isfinite(v)) throw Error(TW_ERR_PARSE, source + ": joint " + j.name + " has a non-finite origin or axis");
  if (j.limits && (std::isnan(j.limits->lower) || std::isnan(j.limits->upper)))
    throw Error(TW_ERR_PARSE, source + ": joint " + j.name + " has a NaN limit");
  if (j.mimic && !(std::isfinite(j.mimic->multiplier) && std::isfinite(j.mimic->offset)))
    throw Error(TW_ERR_PARSE, source + ": joint " + j.name + " has a non-finite mimic multiplier or offset");
}

// urdfdom links hold their children by shared_ptr, so a URDF whose joints form a cycle leaves a
// reference cycle that would outlive the parsed model: cutting every link's child lists on the way
// out frees it whichever way parse_urdf leaves.
class ParsedUrdf {
 public:
  ~ParsedUrdf() {
    if (!model) return;
    for (auto& [name, link] : model->links_)
      if (link) {
        link->child_links.clear();
        link->child_joints.clear();
      }
  }
  urdf::ModelInterfaceSharedPtr model;
};

bool ignored_by_default(const std::string& name, const LoadOptions& options) {
  for (const auto& link : options.keep_links)
    if (link == name) return false;
  for (const auto& suffix : options.ignore_suffixes)
    if (!suffix.empty() && name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return true;
  for (const auto& link : options.ignore_links)
    if (link == name) return true;
  return false;
}

}  // namespace

ModelPtr parse_urdf(const std::string& xml, const std::string& base_folder, const std::string& source,
                    const LoadOptions& options) {
  ParsedUrdf holder;
  urdf::ModelInterfaceSharedPtr& parsed = holder.model;
  std::string log;
  bool logged_errors = false;
  {
    std::lock_guard<std::mutex> lock(parse_mutex);
    CaptureLog capture;
    console_bridge::useOutputHandler(&capture);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.messages += std::string(capture.messages.empty() ? "" : "; ") + e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    log = capture.messages;
    logged_errors = capture.errors;
  }
  // urdfdom reports some malformed elements (a collision whose numbers do not parse) only in its
  // log and drops them: any error it logs refuses the file.
  if (!parsed || logged_errors)
    throw Error(TW_ERR_PARSE, source + ": not a valid URDF" + (log.empty() ? std::string() : ": " + log));
  if (!parsed->getRoot()) throw Error(TW_ERR_PARSE, source + ": URDF has no root link");

  auto model = std::make_shared<Model>();
  model->name = parsed->getName();
  require_utf8(model->name, "the robot name", source);
  model->source = source;
  Loader loader(base_folder, source, options);

  // Links in breadth-first order from the root; each child joint placed after its parent link.
  std::vector<urdf::LinkConstSharedPtr> queue = {parsed->getRoot()};
  std::map<std::string, std::string> reached_by = {{parsed->getRoot()->name, ""}};  // link -> its parent joint
  for (size_t q = 0; q < queue.size(); ++q) {
    const auto& l = queue[q];
    require_utf8(l->name, "a link name", source);
    Link link;
    link.name = l->name;
    link.ignored = ignored_by_default(l->name, options);
    for (const auto& c : l->collision_array)
      if (c && c->geometry) link.geometry.push_back(loader.geometry(*c->geometry, c->origin, l->name));
    if (link.geometry.empty()) {
      for (const auto& v : l->visual_array)
        if (v && v->geometry) link.geometry.push_back(loader.geometry(*v->geometry, v->origin, l->name));
      link.from_visual = !link.geometry.empty();
    }
    model->links.push_back(std::move(link));
    for (const auto& j : l->child_joints) {
      Joint joint;
      joint.name = j->name;
      require_utf8(j->name, "a joint name", source);
      check_joint_numbers(*j, source);
      if (auto [earlier, fresh] = reached_by.emplace(j->child_link_name, j->name); !fresh)
        throw Error(TW_ERR_PARSE, source + ": link " + j->child_link_name + " is reached twice (joint " + j->name +
                                      (earlier->second.empty() ? " leads back to the root link"
                                                               : " and joint " + earlier->second) +
                                      "): a kinematic tree gives each link one parent and has no cycle");
      joint.parent = static_cast<int>(q);
      joint.origin = to_pose(j->parent_to_joint_origin_transform);
      joint.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      switch (j->type) {
        case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
        case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
        default:
          throw Error(TW_ERR_PARSE, source + ": joint " + j->name + " has a type (floating/planar) a gripper cannot use");
      }
      if (joint.type != JointType::Fixed) {
        if (!(joint.axis.norm() > 0)) throw Error(TW_ERR_PARSE, source + ": joint " + j->name + " has a zero axis");
        joint.axis.normalize();
      }
      if (joint.type == JointType::Continuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else if (j->limits) {
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
      }
      if (joint.type != JointType::Fixed && !(joint.lower <= joint.upper))
        throw Error(TW_ERR_PARSE, source + ": joint " + j->name + " has limits lower > upper");
      if (j->mimic) {
        joint.multiplier = j->mimic->multiplier;
        joint.offset = j->mimic->offset;
        joint.mimic = -2;  // resolved by name below
      }
      // The child link is placed where it enters the queue.
      joint.child = static_cast<int>(queue.size());
      queue.push_back(parsed->getLink(j->child_link_name));
      if (!queue.back()) throw Error(TW_ERR_PARSE, source + ": joint " + j->name + " names a missing child link");
      model->joints.push_back(joint);
    }
  }
  if (model->links.size() != parsed->links_.size())
    for (const auto& [name, link] : parsed->links_)
      if (!reached_by.count(name))
        throw Error(TW_ERR_PARSE, source + ": link " + name + " is not connected to the root link " +
                                      parsed->getRoot()->name + " (a cycle, or a second tree)");
  for (size_t i = 0; i < model->links.size(); ++i)
    if (queue[i]->parent_joint) model->links[i].parent_joint = model->joint_index(queue[i]->parent_joint->name);

  for (auto& joint : model->joints) {
    if (joint.mimic != -2) continue;
    const auto& j = parsed->getJoint(joint.name);
    joint.mimic = model->joint_index(j->mimic->joint_name);
    if (joint.mimic < 0)
      throw Error(TW_ERR_PARSE, source + ": joint " + joint.name + " mimics unknown joint " + j->mimic->joint_name);
  }
  for (size_t j = 0; j < model->joints.size(); ++j) {
    size_t steps = 0;
    for (int k = static_cast<int>(j); model->joints[k].mimic >= 0; k = model->joints[k].mimic)
      if (++steps > model->joints.size())
        throw Error(TW_ERR_INVALID_ARGUMENT, source + ": joint " + model->joints[j].name + " is in a mimic cycle");
  }
  return model;
}

ModelPtr load_urdf(const std::string& path, const LoadOptions& options) {
  const std::string text = read_regular_file(path, kMaxTextFileBytes);
  const std::string base = fs::path(path).parent_path().string();
  return parse_urdf(text, base.empty() ? "." : base, path, options);
}

}  // namespace tw::gripper
