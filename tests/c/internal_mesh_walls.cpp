// Solid walls through the C ABI (issue 15): a thick-walled cup built in code (2 mm wall) is found
// solid-walled with its wall within 5 %, its faces told apart (outer outside the mid radius),
// modelled on its mid-surface with the inner face flagged TW_MAP_INNER; a single-surface
// cylinder is not; bad arguments are named.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesh/primitives.hpp"
#include "thinwall/thinwall.h"

namespace {

constexpr double kRadius = 0.03, kHeight = 0.06, kWall = 0.002, kEdge = 0.003;

// A mesh handle from arrays (library-default cleaning).
tw_mesh create(const tw::Vertices& v, const tw::Faces& f) {
  tw_mesh mesh = nullptr;
  EXPECT_EQ(tw_mesh_create(v.data(), int32_t(v.rows()), f.data(), int32_t(f.rows()), nullptr, &mesh), TW_OK)
      << tw_last_error();
  return mesh;
}

// The closed solid of an open cup of radius kRadius (mid-surface), wall kWall: a profile in (r, z)
// around the wall's cross-section, sampled every ~kEdge, revolved (poles at r = 0).
tw_mesh solid_cup() {
  const double h = 0.5 * kWall, pi = 3.14159265358979323846;
  const std::vector<std::pair<double, double>> corners = {{0, -h},           {kRadius + h, -h}, {kRadius + h, kHeight},
                                                          {kRadius - h, kHeight}, {kRadius - h, h}, {0, h}};
  std::vector<std::pair<double, double>> profile;
  for (size_t c = 0; c + 1 < corners.size(); ++c) {
    const auto [r0, z0] = corners[c];
    const auto [r1, z1] = corners[c + 1];
    const int steps = std::max(1, int(std::round(std::hypot(r1 - r0, z1 - z0) / kEdge)));
    for (int s = 0; s < steps; ++s) profile.emplace_back(r0 + (r1 - r0) * s / steps, z0 + (z1 - z0) * s / steps);
  }
  profile.push_back(corners.back());
  const int around = int(std::round(2 * pi * kRadius / kEdge)), rings = int(profile.size()) - 2;
  tw::Vertices v(rings * around + 2, 3);
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * pi * i / around, r = profile[size_t(j + 1)].first;
      v.row(j * around + i) << r * std::cos(a), r * std::sin(a), profile[size_t(j + 1)].second;
    }
  const int bottom = rings * around, top = bottom + 1;
  v.row(bottom) << 0, 0, -h;
  v.row(top) << 0, 0, h;
  std::vector<std::array<int32_t, 3>> faces;
  auto at = [&](int i, int j) { return j * around + i % around; };
  for (int i = 0; i < around; ++i) faces.push_back({bottom, at(i + 1, 0), at(i, 0)});
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < around; ++i) {
      faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int i = 0; i < around; ++i) faces.push_back({top, at(i, rings - 1), at(i + 1, rings - 1)});
  tw::Faces f(int(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k) f.row(int(k)) << faces[k][0], faces[k][1], faces[k][2];
  return create(v, f);
}

TEST(MeshWalls, SolidCupWallWithin5PercentAndFacesToldApart) {
  tw_mesh mesh = solid_cup();
  int32_t nv = 0, nf = 0;
  ASSERT_EQ(tw_mesh_size(mesh, &nv, &nf), TW_OK);
  std::vector<double> thickness(nv);
  std::vector<int32_t> wall_class(nv);
  tw_wall_report report;
  report.struct_size = sizeof report;
  ASSERT_EQ(tw_mesh_walls(mesh, nullptr, thickness.data(), wall_class.data(), &report), TW_OK) << tw_last_error();
  EXPECT_EQ(report.solid_walled, 1) << report.summary;
  EXPECT_NEAR(report.median_wall, kWall, 0.05 * kWall) << report.summary;
  EXPECT_GT(report.wall_share, 0.9) << report.summary;
  const double* x = nullptr;
  ASSERT_EQ(tw_mesh_vertices(mesh, &x), TW_OK);
  int wrong = 0, wall = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const double r = std::hypot(x[3 * v], x[3 * v + 1]), z = x[3 * v + 2];
    if (z < 0.01 || z > kHeight - 0.01) continue;  // the side wall
    if (wall_class[v] == TW_WALL_OUTER || wall_class[v] == TW_WALL_INNER) ++wall;
    if ((wall_class[v] == TW_WALL_OUTER) != (r > kRadius)) ++wrong;
  }
  EXPECT_GT(wall, 100);
  EXPECT_EQ(wrong, 0) << "side-wall vertices whose class disagrees with their side of the mid radius";
  tw_mesh_release(mesh);
}

TEST(MeshWalls, MidSurfaceModelFlagsTheInnerFace) {
  tw_mesh mesh = solid_cup();
  tw_midsurface mid = nullptr;
  ASSERT_EQ(tw_mesh_midsurface(mesh, nullptr, &mid), TW_OK) << tw_last_error();
  tw_mesh layer = nullptr;
  ASSERT_EQ(tw_midsurface_mesh(mid, &layer), TW_OK);
  int32_t mv = 0, mf = 0;
  ASSERT_EQ(tw_mesh_size(layer, &mv, &mf), TW_OK);
  const double* t = nullptr;
  ASSERT_EQ(tw_midsurface_thickness(mid, &t), TW_OK);
  std::vector<double> sorted(t, t + mv);
  std::nth_element(sorted.begin(), sorted.begin() + mv / 2, sorted.end());
  EXPECT_NEAR(sorted[size_t(mv / 2)], kWall, 0.05 * kWall);
  tw_midsurface_release(mid);

  tw_model_options o;
  tw_model_options_default(&o);
  EXPECT_EQ(o.surface, TW_SURFACE_AUTO);
  o.thickness = 4e-4;
  tw_model model = nullptr;
  ASSERT_EQ(tw_model_create(mesh, &o, nullptr, nullptr, &model), TW_OK) << tw_last_error();
  tw_model_info info;
  info.struct_size = sizeof info;
  ASSERT_EQ(tw_model_get_info(model, &info), TW_OK);
  EXPECT_EQ(info.surface, TW_SURFACE_MIDSURFACE);
  EXPECT_NEAR(info.wall_median, kWall, 0.05 * kWall);
  tw_stiffness_map map = nullptr;
  ASSERT_EQ(tw_stiffness_map_compute(model, nullptr, nullptr, nullptr, &map), TW_OK) << tw_last_error();
  const int32_t* flags = nullptr;
  ASSERT_EQ(tw_stiffness_map_flags(map, &flags), TW_OK);
  int32_t nv = 0, nf = 0, inner = 0;
  ASSERT_EQ(tw_mesh_size(mesh, &nv, &nf), TW_OK);
  for (int32_t v = 0; v < nv; ++v) inner += (flags[v] & TW_MAP_INNER) != 0;
  EXPECT_EQ(inner, info.inner_vertices);
  EXPECT_GT(inner, nv / 3);
  tw_stiffness_map_release(map);
  tw_model_release(model);
  tw_mesh_release(mesh);
}

TEST(MeshWalls, SingleSurfaceAndBadArgumentsAreNamed) {
  const tw::MeshPtr cylinder = tw::capped_cylinder(0.03, 0.1, 32, 16, "<cylinder>");
  tw_mesh mesh = create(cylinder->vertices, cylinder->faces);
  tw_wall_report report;
  report.struct_size = sizeof report;
  ASSERT_EQ(tw_mesh_walls(mesh, nullptr, nullptr, nullptr, &report), TW_OK) << tw_last_error();
  EXPECT_EQ(report.solid_walled, 0);
  EXPECT_NE(std::string(report.summary).find("single surface"), std::string::npos) << report.summary;
  tw_midsurface mid = nullptr;
  EXPECT_EQ(tw_mesh_midsurface(mesh, nullptr, &mid), TW_ERR_MESH);
  EXPECT_NE(std::string(tw_last_error()).find("no solid wall"), std::string::npos) << tw_last_error();
  tw_wall_options o;
  tw_wall_options_default(&o);
  o.max_wall = -1;
  EXPECT_EQ(tw_mesh_walls(mesh, &o, nullptr, nullptr, nullptr), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("options.max_wall"), std::string::npos) << tw_last_error();
  EXPECT_EQ(tw_mesh_walls(nullptr, nullptr, nullptr, nullptr, nullptr), TW_ERR_INVALID_ARGUMENT);
  tw_model_options mo;
  tw_model_options_default(&mo);
  mo.surface = 7;
  tw_model model = nullptr;
  EXPECT_EQ(tw_model_create(mesh, &mo, nullptr, nullptr, &model), TW_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tw_last_error()).find("surface = 7"), std::string::npos) << tw_last_error();
  tw_mesh_release(mesh);
}

}  // namespace
