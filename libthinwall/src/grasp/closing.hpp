// GraspIt-style closing of a hand (issue 12): from a pre-grasp pose each finger turns its drive by
// conservative advancement (Newton steps near contact) until one of its links touches the object or the
// drive reaches its limits; each finger stops on its own.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "gripper/collision.hpp"
#include "gripper/hand.hpp"
#include "mesh/mesh.hpp"

namespace tw::grasp {

using gripper::Pose;

// A point on the object's surface: its face, the barycentric weights of the face's vertices and
// the outward normal interpolated from the vertex normals.
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  std::array<int32_t, 3> vertices{};
  Eigen::Vector3d weights = Eigen::Vector3d(1, 0, 0);
};

// Where the nearest point found by a distance query lies on the mesh (face and barycentric weights).
SurfacePoint surface_point(const Mesh& mesh, int face, const Eigen::Vector3d& point);

// One contact of a closed hand.
struct HandContact {
  int finger = -1;  // index into Hand::fingers, -1 for the palm
  int link = -1;
  SurfacePoint surface;
  Eigen::Vector3d push = Eigen::Vector3d::Zero();  // unit direction the link's point moves while closing
  double gap = 0;                                   // distance between the link and the object (m)
};

// How closing proceeds.
struct ClosingOptions {
  double tolerance = 5e-4;  // a link closer than this touches (m)
  int max_steps = 200;      // advancement steps per finger
};

// Elements whose distance-field bound exceeds this (8 tolerances) advance on the bound alone;
// nearer ones are measured exactly (Newton steps: near_advance).
double near_field(const ClosingOptions& options);

// How fast the gap between an element and the object closes per unit drive (or translation): the
// motion of the element's nearest point against the unit vector from the object's nearest point.
double closing_rate(double gap, const Eigen::Vector3d& on_element, const Eigen::Vector3d& on_object,
                    const Eigen::Vector3d& motion);

// The advance near contact (FCL distance gap): the Newton step that would leave a quarter of the
// tolerance at the closing rate, at least the certified one (gap over the speed bound) and at most
// the one that could carry the element six tolerances past the surface (an overshoot is detected
// as an overlap and halved back; rate <= 0: certified only).
double near_advance(double gap, double rate, double speed, const ClosingOptions& options);

// A moving collision element placed for one step: its pose (object frame), speed bound (how far
// any of its points moves per unit of the step's parameter), set by step_limits the lower bound
// of its bounding sphere's distance to the object's box, and the object face nearest it when last
// measured (the caller keeps it across steps: a hint that speeds up the next exact distance).
struct StepElement {
  const gripper::CollisionElement* element;
  Pose placed;
  double speed;
  double lower;
  int* face;
};

// A point's motion per unit of the step's parameter (an empty function: certified steps only).
using MotionFn = std::function<Eigen::Vector3d(const StepElement&, const Eigen::Vector3d&)>;

// What one step found: the advance allowed, an overlap, the nearest element within the near
// field (its link, gap, object face and nearest points).
struct StepLimits {
  double advance = INFINITY, gap = INFINITY;
  bool overlap = false;
  int link = -1, face = -1;
  Eigen::Vector3d on_element = Eigen::Vector3d::Zero(), on_object = Eigen::Vector3d::Zero();
};

// The step of conservative advancement (Newton steps near contact when motion is given): elements
// in order of their bounding spheres' reach, distance-field bounds first, FCL distances within the
// near field, and none measured that can neither limit the advance nor touch.
StepLimits step_limits(std::vector<StepElement>& elements, const gripper::ObjectCollision& object,
                       const ClosingOptions& options, const MotionFn& motion);

// When the caller rejects a hand anyway, closing stops early (issue 12, speed): once fewer than
// `needed` fingers can still touch, or once the palm (before any finger moves) or a closed finger
// reaches below `ground` along the unit vector `up`.
struct ClosingStop {
  size_t needed = 0;
  double ground = -INFINITY;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
};

// A closed hand: drives, joint values, link poses (root frame) and the contacts found.
struct Closure {
  bool free_at_start = true;          // false: some link touched or lay inside the object before closing
  bool missing = false;               // stopped early: too few fingers can touch (ClosingStop::needed)
  bool below_ground = false;          // stopped early: the palm or a closed finger is below the ground
  std::vector<double> drives;         // closing drive of each finger
  std::vector<double> values;         // every joint, mimics included
  std::vector<Pose> links;
  std::vector<HandContact> contacts;  // at most one per finger, finger order
  std::vector<char> touching;         // per finger
};

// Closes every finger of the hand (root at root in the object frame, spread drive spread), finger
// by finger, stopping early as `stop` says.
Closure close_hand(const gripper::Hand& hand, const gripper::GripperCollision& collision,
                   const gripper::ObjectCollision& object, const Pose& root, double spread, const ClosingOptions& options,
                   const ClosingStop& stop = {});

}  // namespace tw::grasp
