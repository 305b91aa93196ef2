// The nonlinear (corotational) shell over a mesh; see nonlinear_shell.hpp.
#include "fem/nonlinear_shell.hpp"

#include <string>


#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::fem {

NonlinearShell::NonlinearShell(const Vertices& vertices, const Faces& faces, const std::vector<double>& thickness,
                               const Isotropic& material, DofNumbering dofs, int threads)
    : vertices_(vertices), faces_(faces), dofs_(std::move(dofs)), threads_(resolve_threads(threads)) {
  if (!dofs_.pinned.empty())
    throw Error(Status::internal, "nonlinear shell: pinned DOFs are not supported (eliminate them)");
  elements_.resize(faces.rows());
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const double t = (thickness[faces(f, 0)] + thickness[faces(f, 1)] + thickness[faces(f, 2)]) / 3;
    try {
      elements_[f] = corotational_triangle(vertices.row(faces(f, 0)).transpose(), vertices.row(faces(f, 1)).transpose(),
                                           vertices.row(faces(f, 2)).transpose(), t, material);
    } catch (const Error&) {
      throw Error(Status::mesh, "nonlinear shell: face " + std::to_string(f) + " has no area");
    }
  }
}

ShellState NonlinearShell::initial_state() const {
  ShellState s;
  s.displacement.assign(vertices_.rows(), Eigen::Vector3d::Zero());
  s.rotation.assign(vertices_.rows(), Eigen::Matrix3d::Identity());
  return s;
}

Eigen::VectorXd NonlinearShell::evaluate(const ShellState& state, LowerCsc* tangent,
                                         std::vector<Matrix18>* element_tangents) const {
  const Eigen::Index nf = faces_.rows();
  std::vector<Vector18> forces(nf);
  std::vector<Matrix18> own;  // element tangents only the assembly needs
  std::vector<Matrix18>* tangents = element_tangents ? element_tangents : tangent ? &own : nullptr;
  if (tangents) tangents->resize(nf);
  parallel_for(Eigen::Index(0), nf, threads_, [&](Eigen::Index f) {
    std::array<Eigen::Vector3d, 3> position;  // corner displacements
    std::array<Eigen::Matrix3d, 3> rotation;
    for (int a = 0; a < 3; ++a) {
      const int32_t v = faces_(f, a);
      position[a] = state.displacement[v];
      rotation[a] = state.rotation[v];
    }
    forces[f] = corotational_response(elements_[f], position, rotation, tangents ? &(*tangents)[f] : nullptr);
  });
  if (tangent) *tangent = symmetric_tangent(*tangents);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dofs_.count);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 6; ++d) {
        const int32_t eq = dofs_.equation[6 * faces_(f, a) + d];
        if (eq >= 0) out[eq] += forces[f][6 * a + d];
      }
  return out;
}

LowerCsc NonlinearShell::symmetric_tangent(const std::vector<Matrix18>& element_tangents) const {
  if (element_tangents.size() != static_cast<size_t>(faces_.rows()))
    throw Error(Status::internal, "nonlinear shell: element tangents of another mesh");
  return assemble_elements(
      static_cast<int32_t>(vertices_.rows()), faces_, dofs_,
      [&](Eigen::Index f) { return Matrix18((element_tangents[f] + element_tangents[f].transpose()) / 2); }, 1.0,
      threads_);
}

Eigen::VectorXd NonlinearShell::multiply(const std::vector<Matrix18>& element_tangents, const Eigen::VectorXd& x) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dofs_.count);
  for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
    int32_t eq[18];
    Vector18 xe;
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 6; ++d) {
        eq[6 * a + d] = dofs_.equation[6 * faces_(f, a) + d];
        xe[6 * a + d] = eq[6 * a + d] >= 0 ? x[eq[6 * a + d]] : 0.0;
      }
    const Vector18 ye = element_tangents[f] * xe;
    for (int i = 0; i < 18; ++i)
      if (eq[i] >= 0) out[eq[i]] += ye[i];
  }
  return out;
}

void NonlinearShell::update(ShellState& state, const Eigen::VectorXd& increment) const {
  for (size_t v = 0; v < state.displacement.size(); ++v) {
    Eigen::Vector3d du = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
    for (int d = 0; d < 3; ++d) {
      const int32_t eu = dofs_.equation[6 * v + d], ew = dofs_.equation[6 * v + 3 + d];
      if (eu >= 0) du[d] = increment[eu];
      if (ew >= 0) dw[d] = increment[ew];
    }
    state.displacement[v] += du;
    if (dw.squaredNorm() > 0) state.rotation[v] = rotation_exp(dw) * state.rotation[v];
  }
}

std::vector<double> NonlinearShell::full_displacement(const ShellState& state) const {
  std::vector<double> out(6 * state.displacement.size());
  for (size_t v = 0; v < state.displacement.size(); ++v) {
    const Eigen::Vector3d w = rotation_log(state.rotation[v]);
    for (int d = 0; d < 3; ++d) {
      out[6 * v + d] = state.displacement[v][d];
      out[6 * v + 3 + d] = w[d];
    }
  }
  return out;
}

}  // namespace tw::fem
