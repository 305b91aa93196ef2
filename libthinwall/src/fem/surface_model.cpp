// The shell model on the surface the wall analysis chooses (surface_model.hpp).
#include "fem/surface_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "base/error.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/raycast.hpp"

namespace tw::fem {
namespace {

// Share of the paired area whose partner lies within a wall (as-is model; vertices with an
// opposite face within max_wall, on a solid-walled mesh or not): the pinch of the wall against
// itself that the mid-surface model avoids.
double self_pinch_share(const Mesh& mesh, const Model& model, const WallAnalysis& walls, double max_wall) {
  double paired = 0, within = 0;
  for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
    const int32_t p = model.partner[v];
    if (p < 0 || p == v) continue;
    paired += mesh.areas[v];
    if (std::isfinite(walls.thickness[std::size_t(v)]) && (mesh.vertices.row(v) - mesh.vertices.row(p)).norm() <= max_wall)
      within += mesh.areas[v];
  }
  return paired > 0 ? within / paired : 0.0;
}

// Per mid-surface vertex: the user's thickness field at the nearest outer-face vertex.
std::vector<double> carried_field(const Mesh& user, const MidSurface& mid, const double* field) {
  std::vector<int32_t> outer;
  for (int32_t v = 0; v < user.vertex_count(); ++v)
    if (mid.wall_class[std::size_t(v)] == kWallOuter) outer.push_back(v);
  Vertices points(Eigen::Index(outer.size()), 3);
  for (std::size_t k = 0; k < outer.size(); ++k)
    points.row(Eigen::Index(k)) = Eigen::RowVector3d::Map(&mid.point[3 * std::size_t(outer[k])]);
  const PointIndex index(points);
  std::vector<double> out(std::size_t(mid.mesh->vertex_count()));
  for (int32_t v = 0; v < mid.mesh->vertex_count(); ++v)
    out[std::size_t(v)] = field[outer[std::size_t(index.nearest(mid.mesh->vertices.row(v).transpose()))]];
  return out;
}

// The transfer from the mid-surface back to the user's mesh: anchors, partners across the
// object (rays crossing every face without an outer vertex), flags.
std::shared_ptr<SurfaceTransfer> transfer_of(MeshPtr user, const MidSurface& mid, AntipodeOptions antipodes,
                                             double max_wall, int threads) {
  const int32_t nv = user->vertex_count();
  auto t = std::make_shared<SurfaceTransfer>();
  t->user_mesh = user;
  t->anchor.assign(std::size_t(nv), -1);
  t->partner.assign(std::size_t(nv), -1);
  t->rule.assign(std::size_t(nv), kAntipodeNone);
  t->flags.assign(std::size_t(nv), 0);
  std::vector<char> outer(std::size_t(nv), 0);
  for (int32_t v = 0; v < nv; ++v) {
    const int32_t c = mid.wall_class[std::size_t(v)];
    if (c != kWallOuter) {
      t->flags[std::size_t(v)] = kMapInner | (c == kWallSolid ? kMapSolid : 0);
      continue;
    }
    outer[std::size_t(v)] = 1;
    const double* w = &mid.barycentric[3 * std::size_t(v)];
    const int k = int(std::max_element(w, w + 3) - w);
    t->anchor[std::size_t(v)] = mid.mesh->faces(mid.triangle[std::size_t(v)], k);
  }
  // A partner across the object lies beyond the wall: nearer hits are the wall itself.
  antipodes.min_distance = std::max(antipodes.min_distance, max_wall);
  compute_antipodes(*user, antipodes, t->partner.data(), nullptr, nullptr, t->rule.data(), threads, &outer);
  return t;
}

// The mid-surface, or an error that names the wall found and the way out.
MidSurface midsurface_of(const Mesh& mesh, const WallAnalysis& walls, const SurfaceSettings& s) {
  try {
    return build_midsurface(mesh, walls, s.midsurface);
  } catch (const Error& e) {
    if (s.surface != kSurfaceAuto || e.status() != Status::mesh) throw;
    throw Error(Status::mesh, "model of " + mesh.source + ": " + walls.summary +
                                 ", but its mid-surface could not be built (" + e.what() +
                                 "); surface = as_is models the mesh as given");
  }
}

}  // namespace

SurfaceModel build_surface_model(MeshPtr mesh, const ModelOptions& options, const SurfaceSettings& s,
                                 ProgressFn progress, void* user) {
  if (!mesh || mesh->vertex_count() < 3 || mesh->face_count() < 1)
    throw Error(Status::mesh, "model: the mesh has no triangles");
  WallAnalysis walls = analyse_walls(*mesh, s.walls);
  const bool on_mid = s.surface == kSurfaceMidsurface || (s.surface == kSurfaceAuto && walls.solid_walled);
  std::shared_ptr<Model> model;
  if (!on_mid) {
    if (s.measured_thickness)
      throw Error(Status::invalid_argument, "model of " + mesh->source + ": a measured thickness needs a solid wall, "
                                           "and this mesh is modelled as given (" + walls.summary + ")");
    model = build_model(mesh, options, progress, user);
    model->info.surface = kSurfaceAsIs;
    model->info.self_pinch_share = self_pinch_share(*mesh, *model, walls, s.walls.max_wall);
  } else {
    report_progress(progress, user, 0.02, "model: mid-surface");
    const MidSurface mid = midsurface_of(*mesh, walls, s);
    std::shared_ptr<SurfaceTransfer> transfer = transfer_of(mesh, mid, options.antipodes, s.walls.max_wall, options.threads);
    LoadPairs pairs;
    for (int32_t v = 0; v < mesh->vertex_count(); ++v) {
      const int32_t p = transfer->partner[std::size_t(v)];
      if (transfer->anchor[std::size_t(v)] >= 0 && p >= 0)
        pairs.emplace_back(transfer->anchor[std::size_t(v)], transfer->anchor[std::size_t(p)]);
    }
    ModelOptions o = options;
    std::vector<double> thickness;
    if (s.measured_thickness)
      thickness = mid.thickness;
    else if (options.thickness_field)
      thickness = carried_field(*mesh, mid, options.thickness_field);
    if (!thickness.empty()) o.thickness_field = thickness.data();
    model = build_model(mid.mesh, o, progress, user, &pairs);
    model->info.surface = kSurfaceMidsurface;
    model->info.inner_vertices =
        int32_t(std::count_if(transfer->flags.begin(), transfer->flags.end(), [](int32_t f) { return f & kMapInner; }));
    model->transfer = std::move(transfer);
  }
  model->info.wall_median = walls.solid_walled ? walls.median : 0.0;
  model->info.wall_share = walls.solid_walled ? walls.wall_share : 0.0;
  return {std::move(model), std::move(walls)};
}

}  // namespace tw::fem
