// The stiffness map from the model's one factorization: the 3x3 translational compliance blocks
// G_xx, G_xy, G_yy of every vertex and its partner, by selected inversion or by blocked solves.
#include "fem/stiffness_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include "base/error.hpp"
#include "base/json.hpp"
#include "base/parallel.hpp"

namespace tw::fem {

namespace {

using Block = Eigen::Matrix3d;

const char* method_name(int method) {
  return method == TW_MAP_BLOCKED_SOLVES ? "blocked_solves" : "selected_inversion";
}

// The compliance blocks the map needs, in the reduced (clamped-free) equation numbering:
// diagonal[v] = G_vv for every free vertex, cross[v] = G_{v, partner(v)} for paired vertices.
struct Blocks {
  std::vector<Block> diagonal, cross;
};

// The partner vertex v is loaded together with, -1 if none (a vertex is never its own partner).
int32_t partner_of(const Model& model, int32_t v) {
  const int32_t y = model.partner[v];
  return y == v ? -1 : y;
}

// True when vertex v is loaded together with a free (unclamped) partner.
bool has_free_partner(const Model& model, int32_t v) {
  const int32_t y = partner_of(model, v);
  return y >= 0 && model.dof_start[y] >= 0;
}

// Selected inversion: one pass of Takahashi recurrences yields every block at once.
Blocks blocks_by_selected_inversion(const Model& model, int threads, tw_progress_fn progress, void* user) {
  const int32_t nv = model.mesh->vertex_count();
  const SparseCholesky& factor = *model.factor;
  std::vector<std::pair<int32_t, int32_t>> entries;
  entries.reserve(18 * static_cast<size_t>(nv));
  auto add_block = [&](int32_t a, int32_t b) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) entries.emplace_back(model.dof_start[a] + r, model.dof_start[b] + c);
  };
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0) add_block(v, v);
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0 && has_free_partner(model, v)) {
      const int32_t y = model.partner[v];
      if (!factor.in_pattern(model.dof_start[v], model.dof_start[y]))
        throw Error(TW_ERR_INTERNAL, "stiffness map: the pair of vertices " + std::to_string(v) + " and " +
                                         std::to_string(y) + " is not in the factor's pattern");
      add_block(v, y);
    }
  const std::vector<double> values = factor.inverse_entries(
      entries, threads, [&](double f) { report_progress(progress, user, 0.95 * f, "stiffness map: selected inversion"); });

  Blocks out;
  out.diagonal.assign(nv, Block::Zero());
  out.cross.assign(nv, Block::Zero());
  size_t e = 0;
  auto take = [&](Block& block) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) block(r, c) = values[e++];
  };
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0) take(out.diagonal[v]);
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0 && has_free_partner(model, v)) take(out.cross[v]);
  return out;
}

// Reference path: unit loads at the three translations of every free vertex, block_size
// right-hand sides per solve, the blocks spread over the threads (one CHOLMOD workspace each).
Blocks blocks_by_blocked_solves(const Model& model, int threads, int block_size, tw_progress_fn progress,
                                void* user) {
  const int32_t nv = model.mesh->vertex_count();
  const SparseCholesky& factor = *model.factor;
  const int64_t n = factor.size();
  std::vector<std::pair<int32_t, int>> columns;  // (vertex, translation)
  for (int32_t v = 0; v < nv; ++v)
    if (model.dof_start[v] >= 0)
      for (int k = 0; k < 3; ++k) columns.emplace_back(v, k);
  const size_t chunks = (columns.size() + block_size - 1) / block_size;

  // Column x of the inverse gives G_xx and G_yx (rows at the partner y): G_xy = G_yx^T.
  Blocks out;
  out.diagonal.assign(nv, Block::Zero());
  out.cross.assign(nv, Block::Zero());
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
            if (has_free_partner(model, v)) {
              const int32_t y = model.partner[v];
              for (int r = 0; r < 3; ++r) out.cross[v](k, r) = column[model.dof_start[y] + r];
            }
          }
          ++done;
          if (on_caller) report();
        }
      },
      report);
  return out;
}

// The model's provenance JSON object with the map's force and method appended.
std::string provenance_of(const Model& model, double force, int method, int block_size) {
  json::Json p = model.provenance_json.empty() ? json::Json::object()
                                               : json::parse(model.provenance_json, "model provenance");
  if (!p.is_object()) p = json::Json::object();
  p["force"] = force;
  p["method"] = method_name(method);
  if (method == TW_MAP_BLOCKED_SOLVES) p["block_size"] = block_size;
  return json::dump(p);
}

}  // namespace

StiffnessMapPtr compute_stiffness_map(const Model& model, const tw_stiffness_options& options,
                                      tw_progress_fn progress, void* user) {
  const double force = options.force;
  if (!std::isfinite(force) || !(force > 0))
    throw Error(TW_ERR_INVALID_ARGUMENT, "stiffness map: force " + std::to_string(force) + " N must be positive and finite");
  const int method = options.method == TW_MAP_AUTO ? TW_MAP_SELECTED_INVERSION : options.method;
  if (method != TW_MAP_SELECTED_INVERSION && method != TW_MAP_BLOCKED_SOLVES)
    throw Error(TW_ERR_INVALID_ARGUMENT, "stiffness map: method " + std::to_string(options.method) +
                                             " is not a tw_map_method (0 auto, 1 selected inversion, 2 blocked solves)");
  if (method == TW_MAP_BLOCKED_SOLVES && (options.block_size < 1 || options.block_size > 256))
    throw Error(TW_ERR_INVALID_ARGUMENT, "stiffness map: block_size " + std::to_string(options.block_size) +
                                             " must be in 1..256 (16 to 64 is fastest)");
  if (!model.factor || !model.mesh) throw Error(TW_ERR_INVALID_ARGUMENT, "stiffness map: the model has no factorization");
  const int threads = resolve_threads(options.threads);
  const Mesh& mesh = *model.mesh;
  const int32_t nv = mesh.vertex_count();

  report_progress(progress, user, 0.0, "stiffness map: starting");
  const Blocks g = method == TW_MAP_SELECTED_INVERSION
                       ? blocks_by_selected_inversion(model, threads, progress, user)
                       : blocks_by_blocked_solves(model, threads, options.block_size, progress, user);
  report_progress(progress, user, 0.95, "stiffness map: loads and displacements");

  auto map = std::make_shared<StiffnessMap>();
  map->mesh = model.mesh;
  map->force = force;
  map->stiffness.assign(nv, 0.0);
  map->displacement.assign(3 * size_t(nv), 0.0);
  map->partner_displacement.assign(3 * size_t(nv), 0.0);
  map->partner = model.partner;
  map->rule = model.rule;
  map->flags.assign(nv, 0);
  map->compliance.assign(9 * size_t(nv), 0.0);
  for (int32_t x = 0; x < nv; ++x) {
    const int32_t y = partner_of(model, x);
    if (model.dof_start[x] < 0) {
      map->stiffness[x] = std::numeric_limits<double>::infinity();
      map->flags[x] = TW_MAP_CLAMPED;
      continue;
    }
    const Eigen::Vector3d fx = -force * mesh.normals.row(x).transpose();
    const Block gxx = project_block(model, x, x, g.diagonal[x]);
    Eigen::Vector3d ux = gxx * fx, uy = Eigen::Vector3d::Zero();
    if (y >= 0) {
      // A clamped partner holds still: its blocks are zero and it adds nothing to u_x.
      const Eigen::Vector3d fy = -force * mesh.normals.row(y).transpose();
      const Block gxy = has_free_partner(model, x) ? g.cross[x] : Block::Zero();
      const Block gyy = model.dof_start[y] >= 0 ? g.diagonal[y] : Block::Zero();
      const Block pxy = project_block(model, x, y, gxy), pyy = project_block(model, y, y, gyy);
      ux += pxy * fy;
      uy = pxy.transpose() * fx + pyy * fy;
      map->flags[x] = TW_MAP_PAIRED;
    } else {
      map->flags[x] = TW_MAP_SINGLE;
    }
    const double s = force / ux.norm();
    if (!std::isfinite(s) || !ux.allFinite() || !uy.allFinite())
      throw Error(TW_ERR_SINGULAR, "stiffness map: vertex " + std::to_string(x) +
                                       " has a non-finite or zero displacement under its pinch load (|u| = " +
                                       std::to_string(ux.norm()) + " m): the model is singular there");
    map->stiffness[x] = s;
    for (int k = 0; k < 3; ++k) {
      map->displacement[3 * size_t(x) + k] = ux[k];
      map->partner_displacement[3 * size_t(x) + k] = uy[k];
    }
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(map->compliance.data() + 9 * size_t(x)) = gxx;
  }
  map->provenance_json = provenance_of(model, force, method, options.block_size);
  report_progress(progress, user, 1.0, "stiffness map: done");
  return map;
}

StiffnessMapPtr map_from_stiffness(const MeshPtr& mesh, const std::vector<double>& stiffness,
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
  map->rule.assign(nv, TW_ANTIPODE_NONE);
  map->flags.assign(nv, 0);
  map->compliance.assign(9 * size_t(nv), 0.0);
  for (int32_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d n = mesh->normals.row(v).transpose();
    if (std::isinf(stiffness[v])) {
      map->flags[v] = TW_MAP_CLAMPED;
      continue;
    }
    map->flags[v] = map->partner[v] >= 0 ? TW_MAP_PAIRED : TW_MAP_SINGLE;
    const Eigen::Vector3d u = -(force / stiffness[v]) * n;
    Eigen::Map<Eigen::Vector3d>(map->displacement.data() + 3 * size_t(v)) = u;
    Eigen::Map<Eigen::Matrix3d>(map->compliance.data() + 9 * size_t(v)) = (n * n.transpose()) / stiffness[v];
    const int32_t y = map->partner[v];
    if (y >= 0 && std::isfinite(stiffness[y]))
      Eigen::Map<Eigen::Vector3d>(map->partner_displacement.data() + 3 * size_t(v)) =
          -(force / stiffness[y]) * mesh->normals.row(y).transpose();
  }
  json::Json p;
  p["source"] = "arrays";
  p["mesh_hash"] = mesh->hash;
  p["library_version"] = TW_LIBRARY_VERSION;
  p["force"] = force;
  map->provenance_json = json::dump(p);
  return map;
}

}  // namespace tw::fem
