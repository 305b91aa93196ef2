// The structs behind the opaque handles of thinwall.h. Each holds shared, immutable state, so a
// handle can be read from several threads and a derived handle keeps its inputs alive.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "fem/model.hpp"
#include "fem/pinch_curve.hpp"
#include "fem/stiffness_map.hpp"
#include "grasp/grasp_set.hpp"
#include "mesh/mesh.hpp"
#include "mesh/midsurface.hpp"
#include "mesh/neighbours.hpp"

struct tw_mesh_s {
  tw::MeshPtr mesh;
};

struct tw_midsurface_s {
  std::shared_ptr<const tw::MidSurface> midsurface;
  tw_mesh_s mesh;  // borrowed by tw_midsurface_mesh
};

struct tw_neighbours_s {
  tw::NeighbourTable table;
};

struct tw_model_s {
  tw::fem::ModelPtr model;
  tw_mesh_s mesh;  // borrowed by tw_model_mesh
};

struct tw_stiffness_map_s {
  tw::fem::StiffnessMapPtr map;
  tw_mesh_s mesh;  // borrowed by tw_stiffness_map_mesh
};

struct tw_pinch_curve_s {
  std::shared_ptr<const tw::fem::PinchCurve> curve;
};

struct tw_grasp_set_s {
  explicit tw_grasp_set_s(tw::grasp::GraspSetPtr grasps) : set(std::move(grasps)) {
    for (const auto& g : set->grasps) {
      joint_names.emplace_back();
      for (const auto& name : g.joint_names) joint_names.back().push_back(name.c_str());
      curves.push_back(g.curve ? std::make_unique<tw_pinch_curve_s>(tw_pinch_curve_s{g.curve}) : nullptr);
    }
  }
  tw::grasp::GraspSetPtr set;
  std::vector<std::vector<const char*>> joint_names;  // c_str() views for tw_grasp_set_joints
  std::vector<std::unique_ptr<tw_pinch_curve_s>> curves;  // borrowed by tw_grasp_set_curve
};

namespace tw::capi {

// The model behind a handle, refusing a NULL handle (naming the function).
inline const fem::Model& model_of(tw_model model, const char* function) {
  if (!model) throw Error(Status::invalid_argument, std::string(function) + ": model is NULL");
  return *model->model;
}

}  // namespace tw::capi
