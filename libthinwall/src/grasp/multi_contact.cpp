// The base fixture: one solve per contact and axis with the force spread over the contact's
// vertices (fem::point_compliance, several contact sets' columns in one multi-right-hand-side solve). The free fixture: the contacts' vertices go through
// fem::coupling once (its rigid-mode projection is per vertex pair); the interpolation weights
// then combine the vertex blocks.
#include "grasp/multi_contact.hpp"

#include <algorithm>
#include <map>

namespace tw::grasp {

namespace {

// The free fixture's compliance of one contact set: its vertices through fem::coupling.
Eigen::MatrixXd free_compliance(const fem::Model& model, const std::vector<SurfacePoint>& points) {
  std::vector<int32_t> ids;
  std::map<int32_t, int> slot;
  for (const auto& p : points)
    for (int a = 0; a < 3; ++a)
      if (p.weights[a] > 0 && slot.emplace(p.vertices[a], static_cast<int>(ids.size())).second) ids.push_back(p.vertices[a]);
  const int n = static_cast<int>(ids.size());
  std::vector<double> directions(3 * n, 0.0), normal(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) directions[3 * i] = 1.0;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> g(3 * n, 3 * n);
  fem::coupling(model, ids, directions, normal.data(), g.data());
  const int k = static_cast<int>(points.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(3 * k, 3 * k);
  for (int p = 0; p < k; ++p)
    for (int q = 0; q < k; ++q)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const double w = points[p].weights[a] * points[q].weights[b];
          if (w == 0) continue;
          const int i = slot.at(points[p].vertices[a]), j = slot.at(points[q].vertices[b]);
          out.block<3, 3>(3 * p, 3 * q) += w * g.block<3, 3>(3 * i, 3 * j);
        }
  return out;
}

}  // namespace

std::vector<Eigen::MatrixXd> contact_compliances(const fem::Model& model, const std::vector<std::vector<SurfacePoint>>& sets) {
  std::vector<Eigen::MatrixXd> out;
  if (model.rigid) {
    for (const auto& points : sets) out.push_back(free_compliance(model, points));
    return out;
  }
  // One solve per contact and axis (issue 12, speed), not per vertex; every set's columns together.
  std::vector<fem::PointGroup> groups(sets.size());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> blocks(sets.size());
  std::vector<double*> pointers;
  for (size_t s = 0; s < sets.size(); ++s) {
    for (const auto& p : sets[s]) {
      groups[s].ids.push_back(p.vertices);
      groups[s].weights.push_back({p.weights[0], p.weights[1], p.weights[2]});
    }
    blocks[s].resize(3 * sets[s].size(), 3 * sets[s].size());
    pointers.push_back(blocks[s].data());
  }
  fem::point_compliance(model, groups, pointers);
  for (auto& block : blocks) out.emplace_back(block);
  return out;
}

Eigen::MatrixXd contact_compliance(const fem::Model& model, const std::vector<SurfacePoint>& points) {
  return std::move(contact_compliances(model, {points}).front());
}

bool onto_model_vertices(const fem::Model& model, std::vector<SurfacePoint>& points) {
  if (!model.transfer) return true;
  for (auto& p : points) {
    for (int a = 0; a < 3; ++a) {
      p.vertices[a] = model.transfer->anchor[p.vertices[a]];
      if (p.vertices[a] < 0) p.weights[a] = 0, p.vertices[a] = 0;
    }
    if (!(p.weights.sum() > 0)) return false;
    p.weights /= p.weights.sum();
  }
  return true;
}

ContactDeformation deform(const fem::Model& model, const std::vector<SurfacePoint>& points, const Eigen::VectorXd& forces) {
  return deform(contact_compliance(model, points), points, forces);
}

ContactDeformation deform(Eigen::MatrixXd compliance, const std::vector<SurfacePoint>& points, const Eigen::VectorXd& forces) {
  ContactDeformation out;
  const int k = static_cast<int>(points.size());
  out.compliance = std::move(compliance);
  out.coupling.resize(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      out.coupling(i, j) = points[i].normal.dot(out.compliance.block<3, 3>(3 * i, 3 * j) * points[j].normal);
  out.forces = forces;
  out.displacements = out.compliance * forces;
  for (int i = 0; i < k; ++i) {
    out.magnitudes.push_back(out.displacements.segment<3>(3 * i).norm());
    out.largest = std::max(out.largest, out.magnitudes.back());
  }
  return out;
}

Eigen::VectorXd equal_normal_forces(const std::vector<SurfacePoint>& points, double force) {
  Eigen::VectorXd f(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i) f.segment<3>(3 * i) = -force * points[i].normal;
  return f;
}

}  // namespace tw::grasp
