// Argument checks of the score, rank, plan and hand plan options (messages name the C function and the
// field); capi/ runs them before translating the options for the score and grasp rooms.
#pragma once
#include "thinwall/thinwall.h"

namespace tw::capi {

// Every score option finite, positive where needed, a non-zero up axis, a known neighbourhood.
void check_score_options(const tw_score_options& options, const char* function);
// The score options and the ranking's own (finite, max_width > 0, the rest >= 0).
void check_rank_options(const tw_rank_options& options, const char* function);
// The rank options (max_width aside: the gripper's range applies) and the planner's own.
void check_plan_options(const tw_plan_options& options, const char* function);
// The score options and the hand planner's own (counts in range, lengths finite, standoff >= clearance).
void check_hand_plan_options(const tw_hand_plan_options& options, const char* function);

}  // namespace tw::capi
