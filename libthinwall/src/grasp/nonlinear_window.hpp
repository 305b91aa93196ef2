// The higher-order force window (issue 14): the first grasps of a ranked set get the nonlinear
// pinch curve of their contact pair (fem/pinch_curve.hpp), whose force at delta_max and first
// limit point bound the grip force from above, and optionally S_d at F_G. Each curve ends two
// points after its first critical point: under a rising grip force the wall snaps there.
#pragma once
#include <cstdint>
#include <functional>

#include "fem/model.hpp"
#include "grasp/grasp_set.hpp"

namespace tw::grasp {

struct NonlinearWindowOptions {
  int32_t top = 10;
  bool rescore = false;  // order 2: S_d and S_G from the nonlinear deflection at F_G
  int steps = 20;
  int threads = 0;
  double delta_max = 5e-3;
  std::function<double(double deformation)> deformation_score;  // S_d of a deformation (m)
};

// A copy of the set with the first top grasps updated. progress may throw to cancel.
GraspSetPtr nonlinear_force_window(const GraspSet& set, const fem::Model& model, const NonlinearWindowOptions& options,
                                   const fem::FractionProgress& progress);

}  // namespace tw::grasp
