// tw_plan: the gripper planner through the C ABI.
#include <cstring>

#include "capi/gripper_handles.hpp"
#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "capi/handles.hpp"
#include "capi/option_checks.hpp"
#include "grasp/planner.hpp"
#include "io/provenance.hpp"

using namespace tw;
using namespace tw::capi;

extern "C" {

TW_API void tw_plan_options_default(tw_plan_options* o) {
  if (!clear_options(o)) return;
  tw_rank_options_default(&o->rank);
  o->approaches = 8;
  o->pregrasp_margin = 0.01;
  o->approach_distance = 0.05;
  o->approach_step = 0;
  o->contact_clearance = 5e-4;
  o->seed = 1;
  o->contact = nullptr;
  o->contact_config = nullptr;
  o->max_pairs = 0;
  o->threads = 0;
  o->ground = 1;
}

TW_API tw_status tw_plan(tw_stiffness_map map, tw_gripper gripper, const tw_plan_options* options,
                         tw_progress_fn progress, void* user, tw_grasp_set* out) {
  return guard([&] {
    require(map, "tw_plan", "map");
    require(gripper, "tw_plan", "gripper");
    tw::capi::reset_out(out, "tw_plan");
    const auto o = read_options(options, tw_plan_options_default, "tw_plan");
    check_plan_options(o, "tw_plan");
    const grasp::PlanOptions plan_options = translate(o);
    grasp::PlanStats stats;
    auto set = std::make_shared<grasp::GraspSet>(
        grasp::plan(*map->map, *gripper->gripper, *gripper->collision, plan_options, progress, user, &stats));
    set->provenance_json = io::plan_provenance(*map->map, *gripper->gripper, plan_options, stats, set->grasps.size());
    *out = new tw_grasp_set_s(std::move(set));
  });
}

}  // extern "C"
