// The gripper planner (DESIGN.md §7): antipodal pairs x approach directions -> gripper root poses,
// collision-filtered with FCL, contact patches from a plugin, the paper's score, NMS, top N.
#pragma once
#include "fem/stiffness_map.hpp"
#include "gripper/collision.hpp"
#include "gripper/parallel_jaw.hpp"
#include "grasp/grasp_set.hpp"

namespace tw::grasp {

// Counts of what the planner did, for the provenance and the benchmark.
struct PlanStats {
  size_t pairs = 0, pairs_evaluated = 0, poses_checked = 0, rejected_pregrasp = 0, rejected_approach = 0,
         rejected_closed = 0, rejected_ground = 0, collision_free = 0;
  double collision_seconds = 0;  // CPU time summed over threads spent in collision checks
};

// Plans ranked gripper poses on a map; deterministic for a given seed (any thread count). The
// options are checked by capi (capi/option_checks.hpp) before this is called.
GraspSet plan(const fem::StiffnessMap& map, const gripper::Gripper& gripper,
              const gripper::GripperCollision& collision, const tw_plan_options& options, tw_progress_fn progress,
              void* user, PlanStats* stats = nullptr);

}  // namespace tw::grasp
