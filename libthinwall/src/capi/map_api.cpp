// tw_stiffness_*: argument checks and handle plumbing over fem/stiffness_map and io/twmap.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "capi/handles.hpp"
#include "io/provenance.hpp"
#include "io/twmap.hpp"

namespace {

using tw::Error;
using tw::capi::guard;
using tw::capi::require;
using tw::capi::require_finite;

void publish(tw::fem::StiffnessMapPtr map, tw_stiffness_map* out) {
  tw::MeshPtr mesh = map->mesh;
  *out = new tw_stiffness_map_s{std::move(map), tw_mesh_s{std::move(mesh)}};
}

// The map behind a handle, refusing a null handle.
const tw::fem::StiffnessMap& map_of(tw_stiffness_map map, const char* function) {
  require(map, function, "map");
  return *map->map;
}

// Runs body with the map of a handle and writes a view pointer through out.
template <class T, class Get>
tw_status view(tw_stiffness_map map, const T** out, const char* function, Get get) {
  return tw::capi::view_of(map, out, function, map_of, get);
}

// Checks per-vertex stiffness values and partners, then builds the map (fem::map_from_stiffness)
// with its provenance.
tw::fem::StiffnessMapPtr map_from_arrays(const tw::MeshPtr& mesh, const double* stiffness, const int32_t* partner,
                                         double force) {
  const char* fn = "tw_stiffness_map_from_arrays";
  const int32_t nv = mesh->vertex_count();
  for (int32_t v = 0; v < nv; ++v) {
    const double s = stiffness[v];
    if (!(s > 0) || std::isnan(s))
      throw Error(tw::Status::invalid_argument, std::string(fn) + ": stiffness[" + std::to_string(v) + "] = " +
                                               std::to_string(s) + " must be positive (N/m; +inf for a clamped vertex)");
    if (partner && (partner[v] < -1 || partner[v] >= nv || partner[v] == v))
      throw Error(tw::Status::invalid_argument, std::string(fn) + ": partner[" + std::to_string(v) + "] = " +
                                               std::to_string(partner[v]) + " must be -1 or another vertex of the " +
                                               std::to_string(nv) + "-vertex mesh");
  }
  auto map = tw::fem::map_from_stiffness(mesh, std::vector<double>(stiffness, stiffness + nv),
                                         partner ? std::vector<int32_t>(partner, partner + nv) : std::vector<int32_t>(),
                                         force);
  map->provenance_json = tw::io::array_map_provenance(*mesh, force);
  return map;
}

// The caller's options over the defaults, checked and translated for the fem room.
tw::fem::StiffnessOptions stiffness_options(const tw_stiffness_options* given, const char* function) {
  const tw_stiffness_options o = tw::capi::read_options(given, tw_stiffness_options_default, function);
  require_finite(o.force, function, "options.force", true);
  return tw::capi::translate(o);
}

}  // namespace

extern "C" {

TW_API void tw_stiffness_options_default(tw_stiffness_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->force = 10.0;
  o->method = TW_MAP_AUTO;
  o->block_size = 32;
  o->threads = 0;
}

TW_API tw_status tw_stiffness_map_compute(tw_model model, const tw_stiffness_options* options,
                                          tw_progress_fn progress, void* user, tw_stiffness_map* out) {
  return guard([&] {
    const char* fn = "tw_stiffness_map_compute";
    tw::capi::reset_out(out, fn);
    const tw::fem::Model& m = tw::capi::model_of(model, fn);
    const tw::fem::StiffnessOptions o = stiffness_options(options, fn);
    auto map = tw::fem::compute_stiffness_map(m, o, progress, user);
    map->provenance_json = tw::io::map_provenance(m, o);
    publish(std::move(map), out);
  });
}

TW_API tw_status tw_stiffness_map_from_arrays(tw_mesh mesh, const double* stiffness, const int32_t* partner,
                                              double force, tw_stiffness_map* out) {
  return guard([&] {
    const char* fn = "tw_stiffness_map_from_arrays";
    tw::capi::reset_out(out, fn);
    require(mesh, fn, "mesh");
    require(stiffness, fn, "stiffness");
    require_finite(force, fn, "force", true);
    publish(map_from_arrays(mesh->mesh, stiffness, partner, force), out);
  });
}

TW_API void tw_stiffness_map_release(tw_stiffness_map map) { delete map; }

TW_API tw_status tw_stiffness_map_save(tw_stiffness_map map, const char* path) {
  return guard([&] {
    const tw::fem::StiffnessMap& m = map_of(map, "tw_stiffness_map_save");
    require(path, "tw_stiffness_map_save", "path");
    tw::io::save_twmap(m, path);
  });
}

TW_API tw_status tw_stiffness_map_load(const char* path, tw_stiffness_map* out) {
  return guard([&] {
    tw::capi::reset_out(out, "tw_stiffness_map_load");
    require(path, "tw_stiffness_map_load", "path");
    publish(tw::io::load_twmap(path), out);
  });
}

TW_API tw_status tw_stiffness_map_mesh(tw_stiffness_map map, tw_mesh* out) {
  return guard([&] {
    tw::capi::reset_out(out, "tw_stiffness_map_mesh");
    map_of(map, "tw_stiffness_map_mesh");
    *out = &map->mesh;
  });
}

TW_API tw_status tw_stiffness_map_force(tw_stiffness_map map, double* force) {
  return guard([&] {
    require(force, "tw_stiffness_map_force", "force");
    *force = map_of(map, "tw_stiffness_map_force").force;
  });
}

TW_API tw_status tw_stiffness_map_stiffness(tw_stiffness_map map, const double** out) {
  return view(map, out, "tw_stiffness_map_stiffness", [](const auto& m) { return m.stiffness.data(); });
}

TW_API tw_status tw_stiffness_map_displacement(tw_stiffness_map map, const double** out) {
  return view(map, out, "tw_stiffness_map_displacement", [](const auto& m) { return m.displacement.data(); });
}

TW_API tw_status tw_stiffness_map_partner_displacement(tw_stiffness_map map, const double** out) {
  return view(map, out, "tw_stiffness_map_partner_displacement",
              [](const auto& m) { return m.partner_displacement.data(); });
}

TW_API tw_status tw_stiffness_map_partner(tw_stiffness_map map, const int32_t** out) {
  return view(map, out, "tw_stiffness_map_partner", [](const auto& m) { return m.partner.data(); });
}

TW_API tw_status tw_stiffness_map_rule(tw_stiffness_map map, const int32_t** out) {
  return view(map, out, "tw_stiffness_map_rule", [](const auto& m) { return m.rule.data(); });
}

TW_API tw_status tw_stiffness_map_flags(tw_stiffness_map map, const int32_t** out) {
  return view(map, out, "tw_stiffness_map_flags", [](const auto& m) { return m.flags.data(); });
}

TW_API tw_status tw_stiffness_map_compliance(tw_stiffness_map map, const double** out) {
  return view(map, out, "tw_stiffness_map_compliance", [](const auto& m) { return m.compliance.data(); });
}

TW_API tw_status tw_stiffness_map_provenance(tw_stiffness_map map, const char** json) {
  return view(map, json, "tw_stiffness_map_provenance", [](const auto& m) { return m.provenance_json.c_str(); });
}

}  // extern "C"
