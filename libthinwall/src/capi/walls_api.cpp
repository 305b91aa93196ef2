// tw_wall_*, tw_mesh_walls, tw_mesh_midsurface, tw_midsurface_*: argument checks and handles over
// mesh/walls.hpp and mesh/midsurface.hpp.
#include <algorithm>
#include <cstring>
#include <string>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/wall_options.hpp"

namespace {

using tw::capi::guard;
using tw::capi::require;

// The analysis and mid-surface settings of caller options (NULL = defaults).
void read_walls(const tw_wall_options* given, const char* function, tw::WallSettings& walls,
                tw::MidSurfaceSettings& mid) {
  const tw_wall_options o = tw::capi::read_options(given, tw_wall_options_default, function);
  tw::capi::translate_walls(o, function, "options", walls, mid);
}

// Copies text into a fixed char array, cut at a word boundary with "..." when too long.
template <size_t N>
void copy_text(const std::string& text, char (&out)[N]) {
  std::string t = text;
  if (t.size() >= N) t = t.substr(0, N - 4) + "...";
  std::memcpy(out, t.c_str(), t.size() + 1);
}

const tw::MidSurface& midsurface_of(tw_midsurface m, const char* function) {
  require(m, function, "midsurface");
  return *m->midsurface;
}

}  // namespace

extern "C" {

TW_API void tw_wall_options_default(tw_wall_options* o) {
  if (!tw::capi::clear_options(o)) return;
  const tw::WallSettings walls;
  const tw::MidSurfaceSettings mid;
  o->max_wall = walls.max_wall;
  o->max_angle_deg = walls.max_angle_deg;
  o->escape_rays = walls.escape_rays;
  o->min_wall_share = walls.min_wall_share;
  o->target_edge = mid.target_edge;
  o->remesh_iterations = mid.remesh_iterations;
}

TW_API tw_status tw_mesh_walls(tw_mesh mesh, const tw_wall_options* options, double* thickness, int32_t* wall_class,
                               tw_wall_report* report) {
  return guard([&] {
    const char* f = "tw_mesh_walls";
    require(mesh, f, "mesh");
    tw::WallSettings settings;
    tw::MidSurfaceSettings unused;
    read_walls(options, f, settings, unused);
    if (report && (report->struct_size < sizeof(size_t) || report->struct_size > sizeof(tw_wall_report)))
      throw tw::Error(tw::Status::invalid_argument, std::string(f) + ": report->struct_size is not valid");
    const tw::WallAnalysis a = tw::analyse_walls(*mesh->mesh, settings);
    if (thickness) std::copy(a.thickness.begin(), a.thickness.end(), thickness);
    if (wall_class) std::copy(a.wall_class.begin(), a.wall_class.end(), wall_class);
    if (!report) return;
    tw_wall_report r{};
    r.struct_size = sizeof r;
    r.solid_walled = a.solid_walled;
    for (int c = 0; c < tw::kWallClassCount; ++c) {
      r.count[c] = a.count[size_t(c)];
      r.share[c] = a.share[size_t(c)];
    }
    r.wall_share = a.wall_share;
    r.median_wall = a.median;
    r.p10_wall = a.p10;
    r.p90_wall = a.p90;
    copy_text(a.summary, r.summary);
    copy_text(a.warning, r.warning);
    tw::capi::write_struct(r, report, f);
  });
}

TW_API tw_status tw_mesh_midsurface(tw_mesh mesh, const tw_wall_options* options, tw_midsurface* out) {
  return guard([&] {
    const char* f = "tw_mesh_midsurface";
    tw::capi::reset_out(out, f);
    require(mesh, f, "mesh");
    tw::WallSettings walls;
    tw::MidSurfaceSettings mid;
    read_walls(options, f, walls, mid);
    auto built = std::make_shared<tw::MidSurface>(tw::build_midsurface(*mesh->mesh, tw::analyse_walls(*mesh->mesh, walls), mid));
    *out = new tw_midsurface_s{built, tw_mesh_s{built->mesh}};
  });
}

TW_API void tw_midsurface_release(tw_midsurface midsurface) { delete midsurface; }

TW_API tw_status tw_midsurface_mesh(tw_midsurface midsurface, tw_mesh* out) {
  return guard([&] {
    midsurface_of(midsurface, "tw_midsurface_mesh");
    require(out, "tw_midsurface_mesh", "out");
    *out = &midsurface->mesh;
  });
}

TW_API tw_status tw_midsurface_thickness(tw_midsurface midsurface, const double** out) {
  return tw::capi::view("tw_midsurface_thickness", midsurface, "midsurface", out, "out",
                        [](const tw_midsurface_s& m) { return m.midsurface->thickness.data(); });
}

TW_API tw_status tw_midsurface_map(tw_midsurface midsurface, const int32_t** triangle, const double** barycentric,
                                   const double** point, const int32_t** wall_class) {
  return guard([&] {
    const tw::MidSurface& m = midsurface_of(midsurface, "tw_midsurface_map");
    if (triangle) *triangle = m.triangle.data();
    if (barycentric) *barycentric = m.barycentric.data();
    if (point) *point = m.point.data();
    if (wall_class) *wall_class = m.wall_class.data();
  });
}

}  // extern "C"
