// Translation between the C ABI's tw_* structs and each room's own C++ options and results; the
// argument checks run before (capi/option_checks.hpp and each *_api.cpp).
#pragma once
#include "fem/model.hpp"
#include "fem/pinch_curve.hpp"
#include "fem/stiffness_map.hpp"
#include "fem/surface_model.hpp"
#include "grasp/grasp_set.hpp"
#include "grasp/hand_planner.hpp"
#include "grasp/nonlinear_window.hpp"
#include "grasp/planner.hpp"
#include "grasp/point_contacts.hpp"
#include "gripper/parallel_jaw.hpp"
#include "mesh/build.hpp"
#include "mesh/raycast.hpp"
#include "score/scores.hpp"
#include "thinwall/thinwall.h"

namespace tw::capi {

// C options -> room options (the values are taken as they are; the checks ran before).
MeshOptions translate(const tw_mesh_options& o);
AntipodeOptions translate(const tw_antipode_options& o);
fem::ModelOptions translate(const tw_model_options& o);
// The surface choice, wall analysis and thickness source of a model's options, checked (messages
// name function).
fem::SurfaceSettings translate_surface(const tw_model_options& o, const char* function);
fem::StiffnessOptions translate(const tw_stiffness_options& o);
score::ScoreOptions translate(const tw_score_options& o);
grasp::RankOptions translate(const tw_rank_options& o);
grasp::PlanOptions translate(const tw_plan_options& o);
grasp::HandPlanOptions translate(const tw_hand_plan_options& o);  // in hand_api.cpp
gripper::GripperOptions translate(const tw_gripper_options& o);
fem::PinchCurveOptions translate(const tw_pinch_curve_options& o);
grasp::NonlinearWindowOptions translate(const tw_nonlinear_window_options& o);

// Room results -> C structs (struct_size set to ours; write_struct copies what the caller has).
tw_mesh_report to_c(const MeshReport& r);
tw_model_info to_c(const fem::ModelInfo& i);
tw_grasp to_c(const grasp::GraspValues& g);

}  // namespace tw::capi
