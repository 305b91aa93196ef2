// Auto-grasp by conservative advancement: a finger's drive advances by the least, over its
// collision elements, of the element's distance to the object divided by the element's speed
// bound (the fastest any of its points can move per unit drive); it stops within the tolerance or
// at the drive's limit. Elements farther than near_field() by the object's distance field step on
// its lower bound without an FCL query; nearer ones may take a Newton step (near_advance).
#include "grasp/closing.hpp"

#include <algorithm>
#include <cmath>

namespace tw::grasp {

SurfacePoint surface_point(const Mesh& mesh, int face, const Eigen::Vector3d& point) {
  SurfacePoint out;
  out.point = point;
  Eigen::Vector3d corner[3];
  for (int k = 0; k < 3; ++k) {
    out.vertices[k] = mesh.faces(face, k);
    corner[k] = mesh.vertices.row(out.vertices[k]).transpose();
  }
  // Barycentric weights of the point projected into the face, clamped into it.
  const Eigen::Vector3d e1 = corner[1] - corner[0], e2 = corner[2] - corner[0], d = point - corner[0];
  const double a = e1.dot(e1), b = e1.dot(e2), c = e2.dot(e2), det = a * c - b * b;
  Eigen::Vector3d w(1, 0, 0);
  if (det > 0) {
    const double v = (c * e1.dot(d) - b * e2.dot(d)) / det, u = (a * e2.dot(d) - b * e1.dot(d)) / det;
    w = Eigen::Vector3d(1 - v - u, v, u).cwiseMax(0.0);
    w /= w.sum();
  }
  out.weights = w;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) n += w[k] * mesh.normals.row(out.vertices[k]).transpose();
  out.normal = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(e1.cross(e2).normalized());
  return out;
}

namespace {

// A collision element of a finger with a bound of how fast any of its points moves per unit
// drive: for each closing joint upstream, |rate| times the lever (the rigid joint-to-joint chain
// down to the element's link, plus the element's farthest vertex from that link's origin).
struct Moving {
  const gripper::CollisionElement* element;
  double speed;  // 0: the drive does not move it (a spread-only proximal link)
};

std::vector<Moving> moving_elements(const gripper::Hand& hand, const gripper::Finger& finger,
                                    const gripper::GripperCollision& collision, const std::vector<Pose>& poses) {
  const auto& model = *hand.model;
  auto origin_of = [&](int link) { return poses[link].translation(); };  // the link's joint origin
  std::vector<Moving> out;
  for (const auto& e : collision.elements) {
    const auto at = std::find(finger.links.begin(), finger.links.end(), e.link);
    if (at == finger.links.end()) continue;
    double extent = 0;
    for (Eigen::Index i = 0; i < e.points->rows(); ++i)
      extent = std::max(extent, (e.origin * Eigen::Vector3d(e.points->row(i).transpose())).norm());
    double speed = 0;
    for (const auto& d : finger.closing) {
      const gripper::Joint& j = model.joints[d.joint];
      const auto from = std::find(finger.links.begin(), finger.links.end(), j.child);
      if (from > at) continue;  // downstream of the element: does not move it
      if (j.type == gripper::JointType::Prismatic) {
        speed += std::fabs(d.rate);
        continue;
      }
      double chain = 0;
      for (auto it = from; it != at; ++it) chain += (origin_of(*(it + 1)) - origin_of(*it)).norm();
      speed += std::fabs(d.rate) * (chain + extent);
    }
    out.push_back({&e, speed});
  }
  return out;
}

}  // namespace

double near_field(const ClosingOptions& options) { return 8 * options.tolerance; }

double closing_rate(double gap, const Eigen::Vector3d& on_element, const Eigen::Vector3d& on_object,
                    const Eigen::Vector3d& motion) {
  return -(on_element - on_object).dot(motion) / gap;
}

double near_advance(double gap, double rate, double speed, const ClosingOptions& options) {
  const double certified = (gap - 0.5 * options.tolerance) / speed;
  if (!(rate > 0)) return certified;
  const double newton = (gap - 0.25 * options.tolerance) / rate, cap = (gap + 6 * options.tolerance) / speed;
  return std::max(certified, std::min(newton, cap));
}

StepLimits step_limits(std::vector<StepElement>& elements, const gripper::ObjectCollision& object,
                       const ClosingOptions& options, const MotionFn& motion) {
  StepLimits out;
  const double near = near_field(options), margin = 0.5 * options.tolerance;
  // Neither able to limit the advance nor to touch (the advance only shrinks: nor later).
  auto idle = [&](const StepElement& e, double bound) {
    return (bound - margin) / e.speed >= out.advance && bound >= options.tolerance;
  };
  // The exact distance within the near field: false on an overlap.
  auto measure = [&](const StepElement& e) {
    Eigen::Vector3d on_element, on_object;
    int face = -1;
    const double d = gripper::element_distance(*e.element, object, e.placed, &on_element, &on_object, &face, *e.face);
    *e.face = face;
    if (d <= 0) return false;
    const double rate = motion ? closing_rate(d, on_element, on_object, motion(e, on_element)) : -1.0;
    out.advance = std::min(out.advance, near_advance(d, rate, e.speed, options));
    if (d < out.gap) out.gap = d, out.link = e.element->link, out.face = face, out.on_element = on_element, out.on_object = on_object;
    return true;
  };
  for (auto& e : elements)
    e.lower = object.box().exteriorDistance(e.placed * e.element->centre) - e.element->radius;
  std::sort(elements.begin(), elements.end(),
            [](const StepElement& a, const StepElement& b) { return a.lower / a.speed < b.lower / b.speed; });
  // Elements not boxes cost an FCL query: measured last, when the others' advance may spare them.
  thread_local std::vector<std::pair<const StepElement*, double>> later;
  later.clear();
  for (const auto& e : elements) {
    if (idle(e, e.lower)) break;  // sorted: nor can any later one
    const double bound = gripper::element_lower_bound(*e.element, object, e.placed, near);
    if (idle(e, bound)) continue;
    if (bound > near) {  // clear of the surface: step on the bound, no exact distance
      out.advance = std::min(out.advance, (bound - margin) / e.speed);
    } else if (e.element->geometry->getNodeType() != fcl::GEOM_BOX) {
      later.push_back({&e, bound});
    } else if (!measure(e)) {
      out.overlap = true;
      return out;
    }
  }
  for (const auto& [e, bound] : later)
    if (!idle(*e, bound) && !measure(*e)) {
      out.overlap = true;
      return out;
    }
  return out;
}

namespace {

// Closes finger f from drive 0 (the other drives as given): returns the last drive known to be
// clear of the object and sets contact (link >= 0) when a link came within the tolerance.
double close_finger(const gripper::Hand& hand, const gripper::GripperCollision& collision,
                    const gripper::ObjectCollision& object, const Pose& root, double spread,
                    const ClosingOptions& options, size_t f, std::vector<double>& drives,
                    const std::vector<Pose>& open, HandContact& contact) {
  const auto& model = *hand.model;
  const auto& finger = hand.fingers[f];
  const auto moving = moving_elements(hand, finger, collision, open);
  double t = 0, safe = 0;  // safe: the last drive known to be clear of the object
  contact.finger = static_cast<int>(f);
  // The nearest element within the tolerance among those the drive does not move: measured once.
  double fixed_gap = INFINITY;
  int fixed_link = -1, fixed_face = -1;
  Eigen::Vector3d fixed_on_link = Eigen::Vector3d::Zero(), fixed_on_object = Eigen::Vector3d::Zero();
  for (const auto& m : moving) {
    if (m.speed > 0) continue;
    const Pose placed = root * open[m.element->link] * m.element->origin;
    if (gripper::element_lower_bound(*m.element, object, placed, options.tolerance) >= options.tolerance) continue;
    Eigen::Vector3d near_link, near_object;
    int near_face = -1;
    const double d = gripper::element_distance(*m.element, object, placed, &near_link, &near_object, &near_face);
    if (d < fixed_gap)
      fixed_gap = d, fixed_link = m.element->link, fixed_face = near_face, fixed_on_link = near_link, fixed_on_object = near_object;
  }
  // A link point's motion per unit drive at drive t (its link at `poses`), by a small further turn.
  auto motion_of = [&](double at, const std::vector<Pose>& poses, int link, const Eigen::Vector3d& point, double turn) {
    const Eigen::Vector3d local = (root * poses[link]).inverse() * point;
    drives[f] = at + turn;
    const auto ahead = model.link_poses(hand.joint_values(spread, drives));
    drives[f] = at;
    return Eigen::Vector3d((root * ahead[link] * local - point) / turn);
  };
  bool speculative = true;  // Newton steps near contact, until one overshoots
  std::vector<StepElement> placed;
  std::vector<int> faces(moving.size(), -1);  // per moving element: its nearest face when last measured
  for (int step = 0; step < options.max_steps && !moving.empty(); ++step) {
    drives[f] = t;
    const auto poses = model.link_poses(hand.joint_values(spread, drives));
    placed.clear();
    for (size_t i = 0; i < moving.size(); ++i) {
      const Moving& m = moving[i];
      if (m.speed > 0) placed.push_back({m.element, root * poses[m.element->link] * m.element->origin, m.speed, 0, &faces[i]});
    }
    const MotionFn motion = [&](const StepElement& e, const Eigen::Vector3d& point) {
      return motion_of(t, poses, e.element->link, point, 1e-4);
    };
    StepLimits limits = step_limits(placed, object, options, speculative ? motion : MotionFn());
    if (limits.overlap) {  // overshot (a Newton step, or the minimum step): halve back towards the safe drive
      speculative = false;
      t = 0.5 * (safe + t);
      continue;
    }
    if (fixed_gap < limits.gap)
      limits.gap = fixed_gap, limits.link = fixed_link, limits.face = fixed_face, limits.on_element = fixed_on_link,
      limits.on_object = fixed_on_object;
    safe = t;
    if (limits.gap < options.tolerance && limits.face >= 0) {
      contact.link = limits.link;
      contact.gap = limits.gap;
      contact.surface = surface_point(object.mesh(), limits.face, limits.on_object);
      const Eigen::Vector3d push = motion_of(t, poses, limits.link, limits.on_element, 1e-3);
      contact.push = push.norm() > 0 ? Eigen::Vector3d(push.normalized()) : Eigen::Vector3d(-contact.surface.normal);
      break;
    }
    if (t >= finger.drive_max) break;
    t = std::min(finger.drive_max, t + std::max(limits.advance, 1e-4));
  }
  drives[f] = safe;
  return safe;
}

// True when the given links reach below the stop's ground with the hand at these link poses.
bool below(const gripper::GripperCollision& collision, const Pose& root, const std::vector<Pose>& links,
           const std::vector<int>& which, size_t link_count, const ClosingStop& stop) {
  if (!std::isfinite(stop.ground)) return false;
  std::vector<bool> mask(link_count, false);
  for (int l : which) mask[l] = true;
  return gripper::lowest_point(collision, root, links, stop.up, &mask) < stop.ground;
}

}  // namespace

Closure close_hand(const gripper::Hand& hand, const gripper::GripperCollision& collision,
                   const gripper::ObjectCollision& object, const Pose& root, double spread, const ClosingOptions& options,
                   const ClosingStop& stop) {
  const auto& model = *hand.model;
  const size_t fingers = hand.fingers.size();
  Closure out;
  out.drives.assign(fingers, 0.0);
  out.touching.assign(fingers, 0);
  out.values = hand.joint_values(spread, out.drives);
  out.links = model.link_poses(out.values);
  if (gripper::collides(collision, object, root, out.links).collides) {
    out.free_at_start = false;
    return out;
  }
  out.below_ground = below(collision, root, out.links, hand.palm_links, model.links.size(), stop);
  size_t misses = 0;
  for (size_t f = 0; f < fingers && !out.below_ground && !out.missing; ++f) {
    HandContact contact;
    close_finger(hand, collision, object, root, spread, options, f, out.drives, out.links, contact);
    if (contact.link >= 0) {
      out.touching[f] = 1;
      out.contacts.push_back(contact);
    } else {
      out.missing = stop.needed > 0 && fingers - ++misses < stop.needed;
    }
    if (std::isfinite(stop.ground)) {
      out.values = hand.joint_values(spread, out.drives);
      out.below_ground = below(collision, root, model.link_poses(out.values), hand.fingers[f].links, model.links.size(), stop);
    }
  }
  out.values = hand.joint_values(spread, out.drives);
  out.links = model.link_poses(out.values);
  return out;
}

}  // namespace tw::grasp
