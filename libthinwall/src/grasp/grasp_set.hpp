// A ranked set of grasps (DESIGN.md §7): what the point-contact ranking and the gripper planner
// both produce and what tw_grasp_set hands out.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/pinch_curve.hpp"
#include "thinwall/thinwall.h"

namespace tw::grasp {

// One grasp: the C tw_grasp (pose, contacts, scores, force window) plus joint values by name.
struct Grasp {
  tw_grasp data{};
  std::vector<std::string> joint_names;  // URDF joint names (empty for ideal point tips)
  std::vector<double> joint_values;      // radians or metres, same order
  std::shared_ptr<const fem::PinchCurve> curve;  // the nonlinear pinch curve, when computed
};

// Grasps best first, with the provenance of how they were found.
struct GraspSet {
  std::vector<Grasp> grasps;
  std::string provenance_json;
};

using GraspSetPtr = std::shared_ptr<const GraspSet>;

// Row-major 4x4 pose of the frame (x, y = z x x, z) at origin, written into pose[16].
void write_pose(const Eigen::Vector3d& x_axis, const Eigen::Vector3d& z_axis, const Eigen::Vector3d& origin,
                double pose[16]);

// Greedy non-maximum suppression over grasps sorted best first: a grasp is dropped when a kept
// one has its centre closer than distance and its closing axis (as a line) within angle_deg;
// stops after top kept grasps (top <= 0: no limit). Returns the indices kept.
std::vector<size_t> suppress_non_maxima(const std::vector<const tw_grasp*>& sorted, double distance,
                                        double angle_deg, int32_t top);

}  // namespace tw::grasp
