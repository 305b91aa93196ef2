// tw_mesh_*, tw_neighbours_*, tw_antipode_*: argument checks and handle plumbing over src/mesh.
#include <cstring>
#include <string>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/translate.hpp"
#include "mesh/build.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/raycast.hpp"
#include "mesh/remesh.hpp"

namespace {

using tw::Error;
using tw::capi::guard;
using tw::capi::require;
using tw::capi::require_finite;
using tw::capi::view;

// Refuses option values no cleaning or remeshing step could use.
void check_mesh_options(const tw_mesh_options& o, const char* function) {
  require_finite(o.scale, function, "options.scale", true);
  require_finite(o.weld_tolerance, function, "options.weld_tolerance");
  require_finite(o.target_edge, function, "options.target_edge");
  require_finite(o.feature_angle_deg, function, "options.feature_angle_deg", true);
  if (o.weld_tolerance < 0 || o.target_edge < 0)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": options.weld_tolerance and options.target_edge "
                                                                 "must be >= 0 (0 chooses from the mesh size)");
  if (o.check_units) {
    require_finite(o.min_extent, function, "options.min_extent");
    require_finite(o.max_extent, function, "options.max_extent", true);
    if (o.min_extent < 0 || o.min_extent >= o.max_extent)
      throw Error(tw::Status::invalid_argument, std::string(function) + ": options.min_extent " + std::to_string(o.min_extent) +
                                                                   " must be >= 0 and below max_extent " +
                                                                   std::to_string(o.max_extent));
  }
  // Checked whether or not options.remesh is set: tw_mesh_remesh turns remeshing on itself.
  if (o.remesh_iterations < 1 || o.remesh_iterations > tw::kMaxRemeshIterations)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": options.remesh_iterations " +
                                                                 std::to_string(o.remesh_iterations) + " must be in 1.." +
                                                                 std::to_string(tw::kMaxRemeshIterations));
}

// The caller's options over the defaults, checked and translated for the mesh room.
tw::MeshOptions mesh_options(const tw_mesh_options* given, const char* function) {
  const tw_mesh_options o = tw::capi::read_options(given, tw_mesh_options_default, function);
  check_mesh_options(o, function);
  return tw::capi::translate(o);
}

// The mesh behind a handle, refusing a null handle.
const tw::Mesh& mesh_of(tw_mesh mesh, const char* function) {
  require(mesh, function, "mesh");
  return *mesh->mesh;
}

void publish(tw::MeshPtr mesh, tw_mesh* out) { *out = new tw_mesh_s{std::move(mesh)}; }

}  // namespace

extern "C" {

TW_API void tw_mesh_options_default(tw_mesh_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->scale = 1.0;
  o->clean = o->weld = o->drop_degenerate = o->drop_duplicate_faces = o->orient = 1;
  o->keep_largest_component = 1;
  o->weld_tolerance = 0;
  o->check_units = 1;
  o->min_extent = 0.005;
  o->max_extent = 3.0;
  o->remesh = 0;
  o->target_edge = 0;
  o->remesh_iterations = 5;
  o->feature_angle_deg = 60;
}

TW_API tw_status tw_mesh_load(const char* path, const tw_mesh_options* options, tw_mesh* out) {
  return guard([&] {
    tw::capi::reset_out(out, "tw_mesh_load");
    require(path, "tw_mesh_load", "path");
    const tw::MeshOptions o = mesh_options(options, "tw_mesh_load");
    tw::Vertices vertices;
    tw::Faces faces;
    tw::read_mesh_file(path, o.scale, vertices, faces);
    publish(tw::build_mesh(std::move(vertices), std::move(faces), o, path), out);
  });
}

TW_API tw_status tw_mesh_create(const double* vertices, int32_t nv, const int32_t* faces, int32_t nf,
                                const tw_mesh_options* options, tw_mesh* out) {
  return guard([&] {
    const char* f = "tw_mesh_create";
    tw::capi::reset_out(out, f);
    require(vertices, f, "vertices");
    require(faces, f, "faces");
    if (nv < 3 || nf < 1)
      throw Error(tw::Status::invalid_argument, std::string(f) + ": " + std::to_string(nv) + " vertices and " +
                                               std::to_string(nf) + " faces (need at least 3 and 1)");
    const tw::MeshOptions o = mesh_options(options, f);
    tw::Vertices v = Eigen::Map<const tw::Vertices>(vertices, nv, 3) * o.scale;
    tw::Faces t = Eigen::Map<const tw::Faces>(faces, nf, 3);
    tw::check_arrays(v, t, "<arrays>", tw::Status::invalid_argument);
    publish(tw::build_mesh(std::move(v), std::move(t), o, "<arrays>"), out);
  });
}

TW_API tw_status tw_mesh_remesh(tw_mesh mesh, double target_edge, const tw_mesh_options* options, tw_mesh* out) {
  return guard([&] {
    const char* f = "tw_mesh_remesh";
    tw::capi::reset_out(out, f);
    const tw::Mesh& m = mesh_of(mesh, f);
    require_finite(target_edge, f, "target_edge");
    if (target_edge < 0)
      throw Error(tw::Status::invalid_argument, std::string(f) + ": target_edge must be >= 0 (0 = diagonal / 60)");
    tw::MeshOptions o = mesh_options(options, f);
    o.remesh = 1;
    o.target_edge = target_edge;
    publish(tw::build_mesh(m.vertices, m.faces, o, m.source), out);
  });
}

TW_API tw_status tw_mesh_save(tw_mesh mesh, const char* path) {
  return guard([&] {
    const tw::Mesh& m = mesh_of(mesh, "tw_mesh_save");
    require(path, "tw_mesh_save", "path");
    tw::write_mesh_file(m, path);
  });
}

TW_API void tw_mesh_release(tw_mesh mesh) { delete mesh; }

TW_API tw_status tw_mesh_size(tw_mesh mesh, int32_t* vertex_count, int32_t* face_count) {
  return guard([&] {
    const tw::Mesh& m = mesh_of(mesh, "tw_mesh_size");
    require(vertex_count, "tw_mesh_size", "vertex_count");
    require(face_count, "tw_mesh_size", "face_count");
    *vertex_count = m.vertex_count();
    *face_count = m.face_count();
  });
}

TW_API tw_status tw_mesh_vertices(tw_mesh mesh, const double** out) {
  return view("tw_mesh_vertices", mesh, "mesh", out, "out", [](const tw_mesh_s& h) { return h.mesh->vertices.data(); });
}

TW_API tw_status tw_mesh_faces(tw_mesh mesh, const int32_t** out) {
  return view("tw_mesh_faces", mesh, "mesh", out, "out", [](const tw_mesh_s& h) { return h.mesh->faces.data(); });
}

TW_API tw_status tw_mesh_normals(tw_mesh mesh, const double** out) {
  return view("tw_mesh_normals", mesh, "mesh", out, "out", [](const tw_mesh_s& h) { return h.mesh->normals.data(); });
}

TW_API tw_status tw_mesh_areas(tw_mesh mesh, const double** out) {
  return view("tw_mesh_areas", mesh, "mesh", out, "out", [](const tw_mesh_s& h) { return h.mesh->areas.data(); });
}

TW_API tw_status tw_mesh_get_report(tw_mesh mesh, tw_mesh_report* report) {
  return guard([&] { tw::capi::write_struct(tw::capi::to_c(mesh_of(mesh, "tw_mesh_get_report").report), report, "tw_mesh_get_report"); });
}

TW_API tw_status tw_mesh_hash(tw_mesh mesh, char out[17]) {
  return guard([&] {
    const tw::Mesh& m = mesh_of(mesh, "tw_mesh_hash");
    require(out, "tw_mesh_hash", "out");
    std::memcpy(out, m.hash.c_str(), 17);
  });
}

TW_API tw_status tw_mesh_neighbours(tw_mesh mesh, double radius, tw_neighbours* out) {
  return guard([&] {
    const char* f = "tw_mesh_neighbours";
    tw::capi::reset_out(out, f);
    const tw::Mesh& m = mesh_of(mesh, f);
    require_finite(radius, f, "radius", true);
    *out = new tw_neighbours_s{tw::radius_neighbours(m, radius)};
  });
}

TW_API tw_status tw_neighbours_view(tw_neighbours table, const int64_t** offsets, const int32_t** ids) {
  return guard([&] {
    require(table, "tw_neighbours_view", "table");
    require(offsets, "tw_neighbours_view", "offsets");
    require(ids, "tw_neighbours_view", "ids");
    *offsets = table->table.offsets.data();
    *ids = table->table.ids.data();
  });
}

TW_API void tw_neighbours_release(tw_neighbours table) { delete table; }

TW_API void tw_antipode_options_default(tw_antipode_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->pinch = TW_PINCH_AUTO;
  o->up[0] = 0, o->up[1] = 0, o->up[2] = 1;
  o->min_distance = 0;
  o->max_angle_deg = 90;
  o->max_pinch_width = 0.15;
}

TW_API tw_status tw_mesh_antipodes(tw_mesh mesh, const tw_antipode_options* options, int32_t* partner,
                                   double* hit_point, double* distance, int32_t* rule) {
  return guard([&] {
    const char* f = "tw_mesh_antipodes";
    const tw::Mesh& m = mesh_of(mesh, f);
    const tw_antipode_options o = tw::capi::read_options(options, tw_antipode_options_default, f);
    if (o.pinch != TW_PINCH_NORMAL && o.pinch != TW_PINCH_HORIZONTAL && o.pinch != TW_PINCH_AUTO)
      throw Error(tw::Status::invalid_argument, std::string(f) + ": options.pinch " + std::to_string(o.pinch) +
                                               " is not a tw_pinch (0 normal, 1 horizontal, 2 auto)");
    for (double u : o.up) require_finite(u, f, "options.up");
    if (!(std::hypot(o.up[0], o.up[1], o.up[2]) > 0))
      throw Error(tw::Status::invalid_argument, std::string(f) + ": options.up is the zero vector");
    require_finite(o.min_distance, f, "options.min_distance");
    if (o.min_distance < 0) throw Error(tw::Status::invalid_argument, std::string(f) + ": options.min_distance must be >= 0");
    require_finite(o.max_angle_deg, f, "options.max_angle_deg", true);
    if (o.max_angle_deg > 180)
      throw Error(tw::Status::invalid_argument, std::string(f) + ": options.max_angle_deg must be in (0, 180]");
    if (!(o.max_pinch_width > 0))
      throw Error(tw::Status::invalid_argument, std::string(f) + ": options.max_pinch_width must be > 0 metres (INFINITY for "
                                                            "no limit)");
    tw::compute_antipodes(m, tw::capi::translate(o), partner, hit_point, distance, rule);
  });
}

}  // extern "C"
