// The nonlinear pinch curve at a vertex; see pinch_curve.hpp.
#include "fem/pinch_curve.hpp"

#include <cmath>
#include <string>

#include "base/error.hpp"
#include "fem/assembly.hpp"
#include "fem/path_following.hpp"

namespace tw::fem {
namespace {

// The partner of the options: the model's antipode (-2), none (-1) or a given vertex.
int32_t resolve_partner(const Model& model, int32_t vertex, int32_t partner) {
  const int32_t nv = model.mesh->vertex_count();
  if (partner == -2) partner = model.partner[vertex] == vertex ? -1 : model.partner[vertex];
  if (partner < -1 || partner >= nv || partner == vertex)
    throw Error(Status::invalid_argument, "pinch curve: partner " + std::to_string(partner) +
                                             " must be -2 (the antipode), -1 (none) or another vertex of the " +
                                             std::to_string(nv) + "-vertex mesh");
  return partner;
}

// DOFs the nonlinear model holds: the clamped vertices, and the 3-2-1 support of the free fixture.
std::vector<char> held_dofs(const Model& model) {
  const int32_t nv = model.mesh->vertex_count();
  std::vector<char> fixed(6 * static_cast<size_t>(nv), 0);
  for (int32_t v = 0; v < nv; ++v) {
    if (model.clamped[v]) std::fill_n(fixed.begin() + 6 * v, 6, 1);
    if (model.rigid)
      for (int k = 0; k < 3; ++k) fixed[6 * v + k] |= model.rigid->support[v] >> k & 1;
  }
  return fixed;
}

// Where the tangent dF/d|u_x| first falls to half of the linear stiffness (segment slopes at the
// segment midpoints, linear in between); -1 when it never does.
void half_stiffness(PinchCurve& c) {
  double previous_at = 0, previous_k = c.linear_stiffness;
  for (size_t i = 1; i < c.force.size(); ++i) {
    const double dd = c.deflection[i] - c.deflection[i - 1];
    const double k = dd > 0 ? (c.force[i] - c.force[i - 1]) / dd : -1;
    const double at = (c.deflection[i] + c.deflection[i - 1]) / 2;
    if (k < c.linear_stiffness / 2) {
      const double t = (previous_k - c.linear_stiffness / 2) / (previous_k - k);
      c.half_stiffness_deflection = previous_at + t * (at - previous_at);
      for (size_t j = 1; j < c.force.size(); ++j)
        if (c.deflection[j] >= c.half_stiffness_deflection) {
          const double s = (c.half_stiffness_deflection - c.deflection[j - 1]) / (c.deflection[j] - c.deflection[j - 1]);
          c.half_stiffness_force = c.force[j - 1] + s * (c.force[j] - c.force[j - 1]);
          break;
        }
      return;
    }
    previous_at = at;
    previous_k = k;
  }
}

}  // namespace

PinchCurve pinch_curve(const Model& model, int32_t vertex, const PinchCurveOptions& o, const FractionProgress& progress) {
  const Mesh& mesh = *model.mesh;
  const int32_t nv = mesh.vertex_count();
  if (model.transfer)
    throw Error(Status::invalid_argument, "pinch curve: the model lives on the mid-surface of a solid wall; the "
                                         "nonlinear curve is only available on as-is surface models (surface = as-is)");
  if (vertex < 0 || vertex >= nv)
    throw Error(Status::invalid_argument, "pinch curve: vertex " + std::to_string(vertex) + " is not in the " +
                                             std::to_string(nv) + "-vertex mesh");
  if (model.clamped[vertex])
    throw Error(Status::invalid_argument, "pinch curve: vertex " + std::to_string(vertex) + " is clamped by the fixture");
  if (!std::isfinite(o.force_max) || !(o.force_max > 0))
    throw Error(Status::invalid_argument, "pinch curve: force_max " + std::to_string(o.force_max) + " N must be positive");
  if (o.steps < 1 || o.steps > 10000)
    throw Error(Status::invalid_argument, "pinch curve: steps " + std::to_string(o.steps) + " must be in 1..10000");
  PinchCurve c;
  c.vertex = vertex;
  c.partner = resolve_partner(model, vertex, o.partner);
  const Eigen::Vector3d nx = mesh.normals.row(vertex).transpose();
  c.axis = c.partner >= 0 ? Eigen::Vector3d((mesh.vertices.row(c.partner) - mesh.vertices.row(vertex)).transpose().normalized())
                          : Eigen::Vector3d(-nx);

  const NonlinearShell shell(mesh.vertices, mesh.faces, model.thickness,
                             {model.material.youngs_modulus, model.material.poisson_ratio},
                             number_dofs(nv, held_dofs(model)), o.threads);
  // The pinch load at force_max: -F n along each loaded vertex's (current, for followers) normal.
  auto load_at = [&](const ShellState* state) {
    std::vector<double> full(6 * static_cast<size_t>(nv), 0.0);
    for (int32_t v : {vertex, c.partner}) {
      if (v < 0) continue;
      Eigen::Vector3d n = mesh.normals.row(v).transpose();
      if (state) n = state->rotation[v] * n;
      for (int k = 0; k < 3; ++k) full[6 * v + k] -= o.force_max * n[k];
    }
    return reduce_load(shell.dofs(), full);
  };
  PathOptions po;
  po.control = PathControl::arc_length;
  po.first_increment = 1.0 / o.steps;
  po.final_load = 1.0;
  po.max_steps = 5 * o.steps + 20;
  po.max_growth = 16.0;  // a stiffening wall needs long arcs for the same force step
  po.target_load_step = 1.0 / o.steps;
  po.desired_iterations = 6;
  po.tolerance = 1e-9;
  po.full_newton = false;
  po.measure = [vertex](const ShellState& s) { return s.displacement[vertex].norm(); };
  if (o.max_deflection > 0) po.max_measure = o.max_deflection;
  po.stop_after_critical = o.stop_after_critical;
  if (o.follower) po.follower_load = [&](const ShellState& s) { return load_at(&s); };
  if (progress) po.progress = progress;
  const PathResult path = follow_path(shell, load_at(nullptr), po);

  for (const PathPoint& p : path.points) {
    c.force.push_back(p.load * o.force_max);
    c.deflection.push_back(p.measure);
    c.closing.push_back(p.state.displacement[vertex].dot(c.axis));
    c.negative_pivots.push_back(p.negative_pivots);
  }
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const int32_t eq = shell.dofs().equation[6 * vertex + k];
    if (eq >= 0) linear[k] = path.initial_response[eq];
  }
  c.linear_stiffness = o.force_max / linear.norm();
  if (path.critical != CriticalKind::none) {
    c.critical = path.critical == CriticalKind::limit ? PinchPointKind::limit : PinchPointKind::bifurcation;
    c.critical_force = path.critical_load * o.force_max;
    c.critical_deflection = path.critical_measure;
  }
  half_stiffness(c);
  c.completed = path.completed;
  c.cutbacks = path.cutbacks;
  c.factorizations = path.factorizations;
  for (const std::string& note : path.notes) c.notes += note + "\n";
  return c;
}

}  // namespace tw::fem
