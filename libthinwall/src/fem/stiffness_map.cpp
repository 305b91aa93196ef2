// The stiffness map from the model's one factorization: the 3x3 translational compliance blocks
// G_xx, G_xy, G_yy of every vertex and its partner, by selected inversion or by blocked solves.
#include "fem/stiffness_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::fem {

namespace {

using Block = Eigen::Matrix3d;

// One load case per vertex of the map's mesh: the model vertices x and y (-1 none) loaded
// together, the map vertex's partner and rule, and extra flags (kMapInner, kMapSolid).
// On an as-is model the map's mesh is the model's (x = the vertex, y = its antipode); on a
// mid-surface model it is the user's mesh, each outer vertex loaded at the model vertex beneath it.
struct LoadCase {
  int32_t x = -1, y = -1, partner = -1, rule = kAntipodeNone, flags = 0;
};

// The load cases of every vertex of the map's mesh.
std::vector<LoadCase> load_cases(const Model& model) {
  std::vector<LoadCase> cases;
  if (!model.transfer) {
    cases.resize(std::size_t(model.mesh->vertex_count()));
    for (int32_t v = 0; v < model.mesh->vertex_count(); ++v) {
      const int32_t y = model.partner[v] == v ? -1 : model.partner[v];
      cases[std::size_t(v)] = {v, y, y, model.rule[v], 0};
    }
    return cases;
  }
  const SurfaceTransfer& t = *model.transfer;
  cases.resize(t.anchor.size());
  for (std::size_t v = 0; v < t.anchor.size(); ++v) {
    LoadCase& c = cases[v];
    c.flags = t.flags[v];
    c.x = t.anchor[v];
    if (c.x < 0) continue;
    c.partner = t.partner[v];
    c.rule = c.partner >= 0 ? t.rule[v] : kAntipodeNone;
    c.y = c.partner >= 0 ? t.anchor[std::size_t(c.partner)] : -1;
    if (c.y == c.x) c.y = -1;
  }
  return cases;
}

// True when the case loads two free (unclamped) model vertices.
bool free_pair(const Model& model, const LoadCase& c) {
  return c.x >= 0 && c.y >= 0 && model.dof_start[c.x] >= 0 && model.dof_start[c.y] >= 0;
}

// The compliance blocks the map needs, in the reduced (clamped-free) equation numbering:
// diagonal[v] = G_vv for every free model vertex, cross[c] = G_xy of every load case c.
struct Blocks {
  std::vector<Block> diagonal, cross;
};

// Selected inversion: one pass of Takahashi recurrences yields every block at once.
Blocks blocks_by_selected_inversion(const Model& model, const std::vector<LoadCase>& cases, int threads,
                                    ProgressFn progress, void* user) {
  const int32_t nv = model.mesh->vertex_count();
  const SparseCholesky& factor = *model.factor;
  std::vector<std::pair<int32_t, int32_t>> entries;
  entries.reserve(9 * (static_cast<size_t>(nv) + cases.size()));
  auto add_block = [&](int32_t a, int32_t b) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) entries.emplace_back(model.dof_start[a] + r, model.dof_start[b] + c);
  };
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0) add_block(v, v);
  for (const LoadCase& c : cases)
    if (free_pair(model, c)) {
      if (!factor.in_pattern(model.dof_start[c.x], model.dof_start[c.y]))
        throw Error(Status::internal, "stiffness map: the pair of vertices " + std::to_string(c.x) + " and " +
                                         std::to_string(c.y) + " is not in the factor's pattern");
      add_block(c.x, c.y);
    }
  const std::vector<double> values = factor.inverse_entries(
      entries, threads, [&](double f) { report_progress(progress, user, 0.95 * f, "stiffness map: selected inversion"); });

  Blocks out;
  out.diagonal.assign(nv, Block::Zero());
  out.cross.assign(cases.size(), Block::Zero());
  size_t e = 0;
  auto take = [&](Block& block) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) block(r, c) = values[e++];
  };
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0) take(out.diagonal[v]);
  for (size_t c = 0; c < cases.size(); ++c)
    if (free_pair(model, cases[c])) take(out.cross[c]);
  return out;
}

// Reference path: unit loads at the three translations of every free vertex, block_size
// right-hand sides per solve, the blocks spread over the threads (one CHOLMOD workspace each).
Blocks blocks_by_blocked_solves(const Model& model, const std::vector<LoadCase>& cases, int threads, int block_size,
                                ProgressFn progress, void* user) {
  const int32_t nv = model.mesh->vertex_count();
  const SparseCholesky& factor = *model.factor;
  const int64_t n = factor.size();
  std::vector<std::pair<int32_t, int>> columns;  // (vertex, translation)
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0)
      for (int k = 0; k < 3; ++k) columns.emplace_back(v, k);
  const size_t chunks = (columns.size() + block_size - 1) / block_size;
  std::vector<std::vector<size_t>> cases_at(static_cast<size_t>(nv));  // the free-pair cases loading each x
  for (size_t c = 0; c < cases.size(); ++c)
    if (free_pair(model, cases[c])) cases_at[static_cast<size_t>(cases[c].x)].push_back(c);

  // Column x of the inverse gives G_xx and G_yx (rows at the partner y): G_xy = G_yx^T.
  Blocks out;
  out.diagonal.assign(nv, Block::Zero());
  out.cross.assign(cases.size(), Block::Zero());
  std::atomic<size_t> next{0}, done{0};
  auto report = [&] {
    report_progress(progress, user, 0.95 * static_cast<double>(done) / static_cast<double>(chunks),
                    "stiffness map: blocked solves");
  };
  BlasThreads blas(1);
  run_on_threads(
      static_cast<int>(std::min<size_t>(threads, chunks)),
      [&](bool on_caller, const std::atomic<bool>& stop) {
        std::vector<double> b, x;
        for (size_t chunk = next++; chunk < chunks && !stop; chunk = next++) {
          const size_t first = chunk * block_size, count = std::min<size_t>(block_size, columns.size() - first);
          b.assign(n * count, 0.0);
          x.resize(n * count);
          for (size_t c = 0; c < count; ++c) {
            const auto [v, k] = columns[first + c];
            b[c * n + model.dof_start[v] + k] = 1.0;
          }
          factor.solve(b.data(), static_cast<int32_t>(count), x.data());
          for (size_t c = 0; c < count; ++c) {
            const auto [v, k] = columns[first + c];
            const double* column = x.data() + c * n;
            for (int r = 0; r < 3; ++r) out.diagonal[v](r, k) = column[model.dof_start[v] + r];
            for (size_t load : cases_at[static_cast<size_t>(v)])
              for (int r = 0; r < 3; ++r) out.cross[load](k, r) = column[model.dof_start[cases[load].y] + r];
          }
          ++done;
          if (on_caller) report();
        }
      },
      report);
  return out;
}

}  // namespace

int map_method(int requested) { return requested == kMapAuto ? kMapSelectedInversion : requested; }

std::shared_ptr<StiffnessMap> compute_stiffness_map(const Model& model, const StiffnessOptions& options,
                                      ProgressFn progress, void* user) {
  const double force = options.force;
  if (!std::isfinite(force) || !(force > 0))
    throw Error(Status::invalid_argument, "stiffness map: force " + std::to_string(force) + " N must be positive and finite");
  const int method = map_method(options.method);
  if (method != kMapSelectedInversion && method != kMapBlockedSolves)
    throw Error(Status::invalid_argument, "stiffness map: method " + std::to_string(options.method) +
                                             " is not a tw_map_method (0 auto, 1 selected inversion, 2 blocked solves)");
  if (method == kMapBlockedSolves && (options.block_size < 1 || options.block_size > 256))
    throw Error(Status::invalid_argument, "stiffness map: block_size " + std::to_string(options.block_size) +
                                             " must be in 1..256 (16 to 64 is fastest)");
  if (!model.factor || !model.mesh) throw Error(Status::invalid_argument, "stiffness map: the model has no factorization");
  const int threads = resolve_threads(options.threads);
  const MeshPtr on = model.transfer ? model.transfer->user_mesh : model.mesh;  // the map's mesh
  const Mesh& mesh = *on;
  const int32_t nv = mesh.vertex_count();
  const std::vector<LoadCase> cases = load_cases(model);

  report_progress(progress, user, 0.0, "stiffness map: starting");
  const Blocks g = method == kMapSelectedInversion
                       ? blocks_by_selected_inversion(model, cases, threads, progress, user)
                       : blocks_by_blocked_solves(model, cases, threads, options.block_size, progress, user);
  report_progress(progress, user, 0.95, "stiffness map: loads and displacements");

  auto map = std::make_shared<StiffnessMap>();
  map->mesh = on;
  map->force = force;
  map->stiffness.assign(nv, 0.0);
  map->displacement.assign(3 * size_t(nv), 0.0);
  map->partner_displacement.assign(3 * size_t(nv), 0.0);
  map->partner.assign(nv, -1);
  map->rule.assign(nv, kAntipodeNone);
  map->flags.assign(nv, 0);
  map->compliance.assign(9 * size_t(nv), 0.0);
  for (int32_t v = 0; v < nv; ++v) {
    const LoadCase& c = cases[size_t(v)];
    const int32_t x = c.x, y = c.y;
    map->flags[v] = c.flags;
    if (x < 0) {  // an inner-face, lip or solid vertex: never a contact
      map->stiffness[v] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    map->partner[v] = c.partner;
    map->rule[v] = c.rule;
    if (model.dof_start[x] < 0) {
      map->stiffness[v] = std::numeric_limits<double>::infinity();
      map->flags[v] |= kMapClamped;
      continue;
    }
    const Eigen::Vector3d fx = -force * mesh.normals.row(v).transpose();
    const Block gxx = project_block(model, x, x, g.diagonal[x]);
    Eigen::Vector3d ux = gxx * fx, uy = Eigen::Vector3d::Zero();
    if (y >= 0) {
      // A clamped partner holds still: its blocks are zero and it adds nothing to u_x.
      const Eigen::Vector3d fy = -force * mesh.normals.row(c.partner).transpose();
      const Block gxy = free_pair(model, c) ? g.cross[size_t(v)] : Block::Zero();
      const Block gyy = model.dof_start[y] >= 0 ? g.diagonal[y] : Block::Zero();
      const Block pxy = project_block(model, x, y, gxy), pyy = project_block(model, y, y, gyy);
      ux += pxy * fy;
      uy = pxy.transpose() * fx + pyy * fy;
      map->flags[v] |= kMapPaired;
    } else {
      map->flags[v] |= kMapSingle;
    }
    const double s = force / ux.norm();
    if (!std::isfinite(s) || !ux.allFinite() || !uy.allFinite())
      throw Error(Status::singular, "stiffness map: vertex " + std::to_string(v) +
                                       " has a non-finite or zero displacement under its pinch load (|u| = " +
                                       std::to_string(ux.norm()) + " m): the model is singular there");
    map->stiffness[v] = s;
    for (int k = 0; k < 3; ++k) {
      map->displacement[3 * size_t(v) + k] = ux[k];
      map->partner_displacement[3 * size_t(v) + k] = uy[k];
    }
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(map->compliance.data() + 9 * size_t(v)) = gxx;
  }
  report_progress(progress, user, 1.0, "stiffness map: done");
  return map;
}

std::shared_ptr<StiffnessMap> map_from_stiffness(const MeshPtr& mesh, const std::vector<double>& stiffness,
                                   const std::vector<int32_t>& partner, double force) {
  const int32_t nv = mesh->vertex_count();
  auto map = std::make_shared<StiffnessMap>();
  map->mesh = mesh;
  map->force = force;
  map->stiffness = stiffness;
  map->displacement.assign(3 * size_t(nv), 0.0);
  map->partner_displacement.assign(3 * size_t(nv), 0.0);
  map->partner.assign(nv, -1);
  if (!partner.empty()) map->partner = partner;
  map->rule.assign(nv, kAntipodeNone);
  map->flags.assign(nv, 0);
  map->compliance.assign(9 * size_t(nv), 0.0);
  for (int32_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d n = mesh->normals.row(v).transpose();
    if (std::isinf(stiffness[v])) {
      map->flags[v] = kMapClamped;
      continue;
    }
    map->flags[v] = map->partner[v] >= 0 ? kMapPaired : kMapSingle;
    const Eigen::Vector3d u = -(force / stiffness[v]) * n;
    Eigen::Map<Eigen::Vector3d>(map->displacement.data() + 3 * size_t(v)) = u;
    Eigen::Map<Eigen::Matrix3d>(map->compliance.data() + 9 * size_t(v)) = (n * n.transpose()) / stiffness[v];
    const int32_t y = map->partner[v];
    if (y >= 0 && std::isfinite(stiffness[y]))
      Eigen::Map<Eigen::Vector3d>(map->partner_displacement.data() + 3 * size_t(v)) =
          -(force / stiffness[y]) * mesh->normals.row(y).transpose();
  }
  return map;
}

}  // namespace tw::fem
