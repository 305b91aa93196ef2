// The gripper planner (DESIGN.md §7): antipodal pairs x approach directions -> gripper root poses,
// collision-filtered with FCL, contact patches from a plugin, the paper's score, NMS, top N.
#pragma once
#include <cstdint>
#include <string>

#include "fem/stiffness_map.hpp"
#include "gripper/collision.hpp"
#include "gripper/parallel_jaw.hpp"
#include "grasp/grasp_set.hpp"
#include "grasp/point_contacts.hpp"

namespace tw::grasp {

// Options of the gripper planner (defaults of tw_plan_options; rank.max_width is ignored: the
// gripper's range applies).
struct PlanOptions {
  RankOptions rank;                // scores (force F_G), top N, suppression, force window
  int32_t approaches = 8;          // approach directions around each closing axis
  double pregrasp_margin = 0.01;   // pre-grasp opening = contact width + this, capped at width_max (m)
  double approach_distance = 0.05; // straight approach checked for collision (m)
  double approach_step = 0;        // spacing of the checked approach poses (m); 0 = auto (finger size)
  double contact_clearance = 5e-4; // the closed gripper opened by twice this must be collision-free (m)
  uint64_t seed = 1;               // approach angles are jittered from this seed
  std::string contact;             // contact plugin name or path; "" = flat_pad (point_tip without pad area)
  std::string contact_config;      // JSON settings of the plugin; "" = its defaults
  int32_t max_pairs = 0;           // antipodal pairs tried, best point-contact score first; 0 = all
  int threads = 0;                 // 0 = all cores
  int ground = 1;                  // 1: the gripper may not reach below the object's lowest point
};

// Identity of the contact plugin a plan used.
struct PluginIdentity {
  std::string name, path;
  uint32_t abi_version = 0;
  std::string config;  // the JSON settings it was created with ("" = its defaults)
};

// What the planner did, for the provenance (io/provenance.hpp) and the benchmark.
struct PlanStats {
  size_t pairs = 0, pairs_evaluated = 0, poses_checked = 0, rejected_pregrasp = 0, rejected_approach = 0,
         rejected_closed = 0, rejected_ground = 0, collision_free = 0;
  double collision_seconds = 0;  // CPU time summed over threads spent in collision checks
  double approach_step = 0;      // spacing of the approach poses used (options.approach_step resolved)
  PluginIdentity contact;        // the contact model used
  RankOptions pair_options;      // the point-contact ranking the pairs came from,
  RankStats pair_stats;          // its counts
  size_t pair_kept = 0;          // and the pairs it returned
};

// Plans ranked gripper poses on a map; deterministic for a given seed (any thread count). The
// options are checked by capi (capi/option_checks.hpp) before this is called; what the planner
// did goes to stats when given.
GraspSet plan(const fem::StiffnessMap& map, const gripper::Gripper& gripper,
              const gripper::GripperCollision& collision, const PlanOptions& options, ProgressFn progress,
              void* user, PlanStats* stats = nullptr);

}  // namespace tw::grasp
