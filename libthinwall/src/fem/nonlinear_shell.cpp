// The nonlinear (corotational) shell over a mesh; see nonlinear_shell.hpp.
#include "fem/nonlinear_shell.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::fem {
namespace {

constexpr int64_t kNoColumn = std::numeric_limits<int64_t>::min();  // a column_offset_ without a column

}  // namespace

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
  build_pattern();
}

void NonlinearShell::build_pattern() {
  const Eigen::Index nf = faces_.rows();
  const int64_t nv = vertices_.rows();
  incidence_start_.assign(nv + 1, 0);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) ++incidence_start_[faces_(f, i) + 1];
  for (int64_t v = 0; v < nv; ++v) incidence_start_[v + 1] += incidence_start_[v];
  incidence_.resize(3 * static_cast<size_t>(nf));
  std::vector<int64_t> fill(incidence_start_.begin(), incidence_start_.end() - 1);
  for (Eigen::Index f = 0; f < nf; ++f)  // in face order
    for (int i = 0; i < 3; ++i) incidence_[fill[faces_(f, i)]++] = 3 * f + i;

  pattern_ = assemble_elements(static_cast<int32_t>(nv), faces_, dofs_, [](Eigen::Index) { return Matrix18(Matrix18::Zero()); },
                               1.0, threads_);
  column_offset_.assign(18 * incidence_.size(), kNoColumn);
  for (size_t k = 0; k < incidence_.size(); ++k) {
    const Eigen::Index f = incidence_[k] / 3;
    const int32_t v = faces_(f, incidence_[k] % 3);
    for (int j = 0; j < 3; ++j) {
      const int32_t w = faces_(f, j);
      if (w < v) continue;
      for (int a = 0; a < 6; ++a) {
        const int32_t col = dofs_.equation[6 * v + a];
        if (col < 0) continue;
        int32_t first_row = -1;  // the first row of vertex w in the column
        for (int b = w == v ? a : 0; b < 6 && first_row < 0; ++b) first_row = dofs_.equation[6 * w + b];
        if (first_row < 0) continue;
        const auto begin = pattern_.rowind.begin() + pattern_.colptr[col], end = pattern_.rowind.begin() + pattern_.colptr[col + 1];
        const int64_t at = std::lower_bound(begin, end, first_row) - pattern_.rowind.begin();
        column_offset_[18 * k + 6 * j + a] = at - first_row;
      }
    }
  }
}

template <class Part>
Eigen::VectorXd NonlinearShell::gather(const Part& part) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dofs_.count);
  parallel_blocks(static_cast<int64_t>(vertices_.rows()), threads_, int64_t(256), [&](int64_t first, int64_t last) {
    for (int64_t v = first; v < last; ++v) {
      Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
      for (int64_t k = incidence_start_[v]; k < incidence_start_[v + 1]; ++k) sum += part(incidence_[k]);
      for (int d = 0; d < 6; ++d) {
        const int32_t eq = dofs_.equation[6 * v + d];
        if (eq >= 0) out[eq] = sum[d];
      }
    }
  });
  return out;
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
  if (tangent) symmetric_tangent(*tangents, *tangent);
  return gather([&](int64_t corner) { return forces[corner / 3].segment<6>(6 * (corner % 3)); });
}

void NonlinearShell::symmetric_tangent(const std::vector<Matrix18>& element_tangents, LowerCsc& tangent) const {
  if (element_tangents.size() != static_cast<size_t>(faces_.rows()))
    throw Error(Status::internal, "nonlinear shell: element tangents of another mesh");
  if (tangent.n != pattern_.n || tangent.colptr.size() != pattern_.colptr.size() ||
      tangent.rowind.size() != pattern_.rowind.size()) {
    tangent = pattern_;
  }
  // Each column vertex's columns from its faces in face order (the serial assembly's order).
  parallel_blocks(static_cast<int64_t>(vertices_.rows()), threads_, int64_t(256), [&](int64_t first, int64_t last) {
    for (int64_t v = first; v < last; ++v) {
      for (int a = 0; a < 6; ++a) {
        const int32_t col = dofs_.equation[6 * v + a];
        if (col >= 0) std::fill(tangent.values.begin() + tangent.colptr[col], tangent.values.begin() + tangent.colptr[col + 1], 0.0);
      }
      for (int64_t k = incidence_start_[v]; k < incidence_start_[v + 1]; ++k) {
        const Matrix18& ke = element_tangents[incidence_[k] / 3];
        const int i = static_cast<int>(incidence_[k] % 3);
        for (int j = 0; j < 3; ++j) {
          const int32_t w = faces_(incidence_[k] / 3, j);
          for (int a = 0; a < 6; ++a) {
            const int64_t offset = column_offset_[18 * k + 6 * j + a];
            if (offset == kNoColumn) continue;
            for (int b = w == v ? a : 0; b < 6; ++b) {
              const int32_t row = dofs_.equation[6 * w + b];
              if (row >= 0) tangent.values[offset + row] += (ke(6 * j + b, 6 * i + a) + ke(6 * i + a, 6 * j + b)) / 2;
            }
          }
        }
      }
    }
  });
}

Eigen::VectorXd NonlinearShell::multiply(const std::vector<Matrix18>& element_tangents, const Eigen::VectorXd& x) const {
  const Eigen::Index nf = faces_.rows();
  std::vector<Vector18> products(nf);  // K_e x_e: each element tangent read once
  parallel_for(Eigen::Index(0), nf, threads_, [&](Eigen::Index f) {
    Vector18 xe;
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 6; ++d) {
        const int32_t eq = dofs_.equation[6 * faces_(f, a) + d];
        xe[6 * a + d] = eq >= 0 ? x[eq] : 0.0;
      }
    products[f].noalias() = element_tangents[f] * xe;
  });
  return gather([&](int64_t corner) { return products[corner / 3].segment<6>(6 * (corner % 3)); });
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
