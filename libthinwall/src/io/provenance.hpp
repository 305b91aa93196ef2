// Provenance of models, stiffness maps and grasp sets: the JSON record of which inputs, options
// and library version made them, built from the rooms' own values (capi attaches it to handles).
#pragma once
#include <cstddef>
#include <string>

#include "base/json.hpp"
#include "fem/model.hpp"
#include "fem/stiffness_map.hpp"
#include "fem/surface_model.hpp"
#include "gripper/hand.hpp"
#include "gripper/parallel_jaw.hpp"
#include "grasp/hand_planner.hpp"
#include "grasp/planner.hpp"
#include "grasp/point_contacts.hpp"
#include "score/scores.hpp"

namespace tw::io {

// A model's provenance: library version, mesh hash (the user's mesh), material, thickness range
// and hash, fixture and clamp band, antipode options, element, the surface modelled and its wall.
std::string model_provenance(const fem::SurfaceModel& built, const fem::ModelOptions& options,
                             const fem::SurfaceSettings& settings);

// A computed map's provenance: the model's with the force, the method used and its block size.
std::string map_provenance(const fem::Model& model, const fem::StiffnessOptions& options);

// The provenance of a map given as per-vertex stiffness arrays.
std::string array_map_provenance(const Mesh& mesh, double force);

// The point-contact ranking's provenance: the map's, the score and rank options, the counts.
std::string point_contact_provenance(const fem::StiffnessMap& map, const grasp::RankOptions& options,
                                     const grasp::RankStats& stats, size_t kept);

// The gripper plan's provenance: gripper, contact plugin, options, counts, warnings (a map whose
// max_pinch_width is below the gripper's opening), the point-contact ranking of its pairs inside.
std::string plan_provenance(const fem::StiffnessMap& map, const gripper::Gripper& gripper,
                            const grasp::PlanOptions& options, const grasp::PlanStats& stats, size_t kept);

// The hand plan's provenance (a JSON value: the hand set's JSON holds it): hand, options,
// counts and the model's provenance.
json::Json hand_plan_provenance(const fem::Model& model, const gripper::Hand& hand,
                                const grasp::HandPlanOptions& options, const grasp::HandGraspSet& set);

}  // namespace tw::io
