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

namespace tw::grasp {

// The numbers of one grasp (the fields of tw_grasp). Arrays of two are (finger 1, finger 2); the
// grasp frame (DESIGN.md §7) has its origin at the contact midpoint, x = closing axis, z = approach.
struct GraspValues {
  double pose[16] = {};         // row-major 4x4 gripper root link in the object frame (ideal point
                                // tips have no root link: their grasp frame)
  double width = 0;             // opening |contact 2 - contact 1| (m)
  double contact[6] = {};       // contact points (m)
  double normal[6] = {};        // outward unit surface normals at the contacts
  double centre[3] = {};        // contact midpoint (m)
  double axis[3] = {};          // unit closing axis, finger 1 -> finger 2
  double S_d = 0, S_n = 0, S_c = 0, S_h = 0, S_G = 0;  // grasp score components
  double S_n_contact[2] = {};   // contact score of each finger
  double S_c_contact[2] = {};   // curvature score of each finger
  double overlap[2] = {};       // overlap fraction of each finger's contact (1 for point tips)
  double deformation = 0;       // predicted max(|u_1|, |u_2|) at the grasp force F_G (m)
  double force = 0;             // the grasp force F_G of the scores (N)
  double force_min = 0;         // smallest grip force holding the weight without slip (N; inf: never)
  double force_max = 0;         // largest grip force before the deformation reaches delta_max (N)
  int32_t feasible = 0;         // 1 when force_min <= force_max
  int32_t vertex[2] = {};       // mesh vertex of each contact
  int32_t joint_count = 0;      // joint values (0 for point tips)
  int32_t nonlinear = 0;        // 1 when force_max (and with order 2 S_d) come from the pinch curve
  int32_t buckles_below_grip_force = 0;  // 1 when the curve's first limit point lies below F_G
  double limit_force = 0;       // force of the curve's first limit or bifurcation point (N; inf: none)
  double force_max_linear = 0;  // the linear window's upper end
  double grasp_frame[16] = {};  // row-major 4x4 grasp frame in the object frame, whatever the gripper
};

// One grasp: its numbers plus joint values by name and the pinch curve.
struct Grasp {
  GraspValues data;
  std::vector<std::string> joint_names;  // URDF joint names (empty for ideal point tips)
  std::vector<double> joint_values;      // radians or metres, same order
  std::shared_ptr<const fem::PinchCurve> curve;  // the nonlinear pinch curve, when computed
};

// Grasps best first, with the provenance of how they were found.
struct GraspSet {
  std::vector<Grasp> grasps;
  std::string provenance_json;  // attached by capi (io/provenance.hpp)
};

using GraspSetPtr = std::shared_ptr<const GraspSet>;

// Row-major 4x4 pose of the frame (x, y = z x x, z) at origin, written into pose[16].
void write_pose(const Eigen::Vector3d& x_axis, const Eigen::Vector3d& z_axis, const Eigen::Vector3d& origin,
                double pose[16]);

// Greedy non-maximum suppression over grasps sorted best first: a grasp is dropped when a kept
// one has its centre closer than distance and its closing axis (as a line) within angle_deg;
// stops after top kept grasps (top <= 0: no limit). Returns the indices kept.
std::vector<size_t> suppress_non_maxima(const std::vector<const GraspValues*>& sorted, double distance,
                                        double angle_deg, int32_t top);

}  // namespace tw::grasp
