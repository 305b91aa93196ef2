// The nonlinear force-deflection curve of the paired pinch at a vertex (DESIGN.md §5, higher-order
// model): the model's mesh, fixture and thickness as an EICR corotational shell, the pinch forces
// -F n_x at x and -F n_y at its partner y grown from 0 to force_max by arc length, so that limit
// points (snap-through) are passed and reported.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fem/model.hpp"

namespace tw::fem {

struct PinchCurveOptions {
  int32_t partner = -2;    // -2: the model's antipode of the vertex; -1: single-point load; else a vertex
  double force_max = 10;   // N
  int steps = 20;          // the first step is force_max / steps; steps adapt
  bool follower = false;   // forces turn with the surface (along the rotated normals)
  double max_deflection = 0;  // > 0: stop once |u_x| exceeds this (m)
  bool stop_after_critical = false;  // end the curve two points after its first critical point
  int threads = 0;
};

enum class PinchPointKind { none = 0, limit = 1, bifurcation = 2 };

struct PinchCurve {
  int32_t vertex = -1, partner = -1;
  Eigen::Vector3d axis{0, 0, 0};       // closing axis: from x towards its partner (or -n_x)
  std::vector<double> force;           // N, from 0
  std::vector<double> deflection;      // |u_x|, m
  std::vector<double> closing;         // u_x . axis, m
  std::vector<int32_t> negative_pivots;
  double linear_stiffness = 0;         // F / |u_x| of the linear model (= the map's s(x)), N/m
  PinchPointKind critical = PinchPointKind::none;
  double critical_force = 0, critical_deflection = 0;
  double half_stiffness_deflection = -1;  // where dF/d|u_x| first falls to half its initial value, -1 never
  double half_stiffness_force = -1;
  bool completed = false;              // reached force_max
  int cutbacks = 0, factorizations = 0;
  std::string notes;                   // cut-backs and why the path stopped, one per line
};

// The pinch curve at vertex of the model. Throws TW_ERR_INVALID_ARGUMENT for a bad vertex,
// partner or option; progress (fraction in [0, 1]) may throw to cancel.
PinchCurve pinch_curve(const Model& model, int32_t vertex, const PinchCurveOptions& options,
                       const FractionProgress& progress);

}  // namespace tw::fem
