// The higher-order force window from nonlinear pinch curves; see nonlinear_window.hpp.
#include "grasp/nonlinear_window.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/error.hpp"
#include "fem/pinch_curve.hpp"

namespace tw::grasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The force where the curve's deflection first reaches a value (linear between points), +inf
// when it never does.
double force_at_deflection(const fem::PinchCurve& c, double deflection) {
  for (size_t i = 1; i < c.force.size(); ++i)
    if (c.deflection[i] >= deflection) {
      const double d0 = c.deflection[i - 1], d1 = c.deflection[i];
      const double t = d1 > d0 ? (deflection - d0) / (d1 - d0) : 0.0;
      return c.force[i - 1] + t * (c.force[i] - c.force[i - 1]);
    }
  return kInf;
}

// The deflection at a force on the curve's first rising branch, +inf beyond its reach.
double deflection_at_force(const fem::PinchCurve& c, double force) {
  for (size_t i = 1; i < c.force.size(); ++i) {
    if (c.force[i] < c.force[i - 1]) break;
    if (c.force[i] >= force) {
      const double f0 = c.force[i - 1], f1 = c.force[i];
      const double t = f1 > f0 ? (force - f0) / (f1 - f0) : 0.0;
      return c.deflection[i - 1] + t * (c.deflection[i] - c.deflection[i - 1]);
    }
  }
  return kInf;
}

}  // namespace

GraspSetPtr nonlinear_force_window(const GraspSet& set, const fem::Model& model, const NonlinearWindowOptions& o,
                                   const fem::FractionProgress& progress) {
  if (o.top < 0) throw Error(Status::invalid_argument, "nonlinear window: top " + std::to_string(o.top) + " must be >= 0");
  if (!(o.delta_max > 0)) throw Error(Status::invalid_argument, "nonlinear window: delta_max must be positive");
  auto out = std::make_shared<GraspSet>(set);
  const size_t count = std::min<size_t>(static_cast<size_t>(o.top), out->grasps.size());
  const int32_t nv = model.mesh->vertex_count();
  for (size_t i = 0; i < count; ++i) {
    GraspValues& g = out->grasps[i].data;
    if (g.vertex[0] < 0 || g.vertex[0] >= nv || g.vertex[1] < 0 || g.vertex[1] >= nv)
      throw Error(Status::invalid_argument, "nonlinear window: grasp " + std::to_string(i) +
                                               " has contact vertices outside the model's mesh (another mesh?)");
    fem::PinchCurveOptions pc;
    pc.partner = g.vertex[1] == g.vertex[0] ? -1 : g.vertex[1];
    // Far enough to reach delta_max on a softening or a stiffening wall, bounded.
    const double linear_end = std::isfinite(g.force_max) ? g.force_max : g.force;
    pc.force_max = std::min(2 * std::max(g.force, linear_end), 20 * g.force);
    pc.steps = o.steps;
    pc.threads = o.threads;
    pc.max_deflection = 1.05 * o.delta_max;
    // Under a rising grip force the wall snaps at the first limit point: the window ends there
    // at the latest, and the path beyond it (often more snaps) is not needed.
    pc.stop_after_critical = true;
    auto curve = std::make_shared<fem::PinchCurve>(fem::pinch_curve(model, g.vertex[0], pc, [&](double f) {
      if (progress) progress((static_cast<double>(i) + f) / static_cast<double>(count));
    }));
    const double limit = curve->critical != fem::PinchPointKind::none ? curve->critical_force : kInf;
    double at_delta = force_at_deflection(*curve, o.delta_max);
    if (!std::isfinite(at_delta) && !curve->force.empty()) at_delta = std::max(curve->force.back(), pc.force_max);
    g.force_max_linear = g.force_max;
    g.force_max = std::min(at_delta, limit);
    g.limit_force = limit;
    g.buckles_below_grip_force = limit < g.force;
    g.nonlinear = 1;
    g.feasible = std::isfinite(g.force_min) && g.force_min <= g.force_max;
    if (o.rescore && o.deformation_score) {
      g.deformation = deflection_at_force(*curve, g.force);
      g.S_d = std::isfinite(g.deformation) ? o.deformation_score(g.deformation) : 0.0;
      g.S_G = g.S_d * g.S_n * g.S_c * g.S_h;
    }
    out->grasps[i].curve = std::move(curve);
  }
  return out;
}

}  // namespace tw::grasp
