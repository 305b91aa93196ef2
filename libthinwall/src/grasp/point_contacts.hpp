// Two-contact grasps with ideal point tips (the paper's gripper): every antipodal vertex pair of
// a stiffness map scored per DESIGN.md §6, suppressed to a diverse top list (docs/scores.md).
#pragma once
#include <Eigen/Core>

#include "fem/stiffness_map.hpp"
#include "grasp/grasp_set.hpp"
#include "score/scores.hpp"

namespace tw::grasp {

// Options of the two-contact ranking with ideal point tips (defaults of tw_rank_options).
struct RankOptions {
  score::ScoreOptions scores;  // score weights, grasp force F_G and up axis
  double max_width = 0.085;    // largest opening |x - y| (m)
  int32_t top = 20;            // grasps kept after suppression; <= 0 keeps all
  double nms_distance = 0.02;  // suppression radius of grasp centres (m; 0 = off) ...
  double nms_angle_deg = 30;   // ... and of closing axes
  double mass = 0.2;           // object mass incl. contents (kg) for the force window
  double friction = 0.5;       // Coulomb friction coefficient finger-object
  int feasible_only = 1;       // 1: drop grasps whose force window is empty
};

// Grip-force window of a two-contact grasp.
struct ForceWindow {
  double min = 0;  // N; +inf when a contact lies outside its friction cone
  double max = 0;  // N; +inf when the grasp does not deform
};

// Force window of fingers pushing along +axis at contact 1 and -axis at contact 2 (outward normals
// n1, n2): min = m g / sum_i (mu cos t_i - sin t_i) (t_i: angle between the finger force and the
// inward normal; a conservative sum of the friction left over by each contact's tangential push,
// +inf when some tan t_i > mu), max = F_G delta_max / deformation (linear model).
ForceWindow force_window(const Eigen::Vector3d& axis, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2,
                         double deformation, const RankOptions& options);

// Approach direction (grasp frame z) for point tips: perpendicular to the closing axis, from
// outside toward the object's centre line (the up axis through centre_point); horizontal when the
// grasp centre lies within min_offset of that line, chosen to point toward the line side.
Eigen::Vector3d point_contact_approach(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                       const Eigen::Vector3d& up, const Eigen::Vector3d& centre_point,
                                       double min_offset);

// Counts of the point-contact ranking (for the provenance).
struct RankStats {
  size_t candidates = 0;  // pairs scored
  size_t feasible = 0;    // of them with a non-empty force window
};

// Ranks every unordered pair (x, y(x)) of the map with both contacts unclamped and |x - y| <=
// max_width, best S_G first, suppressed and truncated per options (checked by capi first:
// capi/option_checks.hpp); the counts go to stats when given.
GraspSet rank_point_contacts(const fem::StiffnessMap& map, const RankOptions& options, RankStats* stats = nullptr);

}  // namespace tw::grasp
