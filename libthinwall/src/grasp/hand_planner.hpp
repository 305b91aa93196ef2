// The hand planner (issue 12): approach directions sampled around the object, a roll about each
// and spread values; the open hand moves in until it touches, backs off, closes (closing.hpp), is
// collision-checked and scored with the multi-contact deformation and Ferrari-Canny epsilon.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fem/model.hpp"
#include "fem/stiffness_map.hpp"
#include "grasp/closing.hpp"
#include "grasp/multi_contact.hpp"
#include "score/scores.hpp"

namespace tw::grasp {

// What the hand planner samples and how it scores (docs/scores.md, "Hands").
struct HandPlanOptions {
  score::ScoreOptions scores;      // the score room's weights, grasp force F_G, up axis
  int approaches = 48;            // approach directions (a Fibonacci sphere around the object)
  int rolls = 6;                  // rolls about each approach, evenly over a turn
  int spreads = 3;                // spread drive values, evenly over [0, spread_max]
  int depths = 2;                 // back-offs from the first touch, evenly over [clearance, standoff]
  double clearance = 0.002;       // smallest back-off (m)
  double standoff = 0.02;         // largest back-off (m)
  ClosingOptions closing;
  bool palm_contact = false;      // the palm may touch (a power grasp: depth 0 is tried too)
  int min_contacts = 0;           // finger contacts a grasp needs; 0 = every finger
  double friction = 0.5;          // mu of the friction cones (epsilon)
  int cone_edges = 8;
  double epsilon_weight = 0;      // ranking key S_G * epsilon^weight (0: S_G alone)
  int top = 10;                   // grasps kept after suppression (<= 0: all)
  double nms_distance = 0.01;     // suppression: centres closer than this (m) ...
  double nms_angle_deg = 30;      // ... and approach axes within this angle
  int shortlist = 0;              // candidates scored through the full coupling; 0 = 3 top (>= 30)
  uint64_t seed = 1;
  int threads = 0;                // 0 = all cores
  bool ground = true;             // the hand may not reach below the object's lowest point
  bool closure_first = true;      // force-closed grasps (epsilon > 0) rank before the others
};

// One hand grasp.
struct HandGrasp {
  Pose root = Pose::Identity();   // root link in the object frame
  double spread = 0;
  std::vector<double> drives, values;  // per finger; every joint (mimics included)
  std::vector<HandContact> contacts;
  ContactDeformation deformation; // through the full coupling (empty until scored on the shortlist)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), approach = Eigen::Vector3d::UnitZ();
  std::vector<double> S_n_contact, S_c_contact;
  double S_d = 0, S_n = 0, S_c = 0, S_h = 0, S_G = 0, epsilon = 0, key = 0;
  double estimate = 0;            // S_G with the deformation from the vertices' own blocks G_ii only
};

// Counts of what the planner did.
struct HandPlanStats {
  size_t poses = 0, rejected_start = 0, rejected_contacts = 0, rejected_ground = 0, rejected_collision = 0,
         scored = 0, coupled = 0;
};

// Grasps best first and what the planner did (capi makes the provenance of it: io/provenance.hpp).
struct HandGraspSet {
  std::vector<HandGrasp> grasps;
  HandPlanStats stats;
  int32_t shortlist = 0;  // candidates scored through the full coupling (options.shortlist resolved)
};

// True when the map lives on the mesh the hand planner plans on (the model's, or for a mid-surface
// model the user's mesh beneath it) with a compliance block per vertex.
bool map_fits_model(const fem::Model& model, const fem::StiffnessMap& map);

// Plans hand grasps on the model (its factorization gives the coupling) and its stiffness map
// (the compliance blocks G_xx rank the candidates before the coupling); deterministic per seed.
HandGraspSet plan_hand(const fem::Model& model, const fem::StiffnessMap& map, const gripper::Hand& hand,
                       const gripper::GripperCollision& collision, const HandPlanOptions& options,
                       ProgressFn progress, void* user);

}  // namespace tw::grasp
