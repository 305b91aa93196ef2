// Analytic tests of the grasp score (DESIGN.md §6) and the point-contact ranking on meshes built
// by hand with exact normals: planes, spheres, cylinders, a saddle, rigid motions.
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "grasp/point_contacts.hpp"
#include "capi/option_checks.hpp"
#include "score/scores.hpp"

namespace {

using tw::Mesh;
using Surface = std::function<Eigen::Vector3d(double, double)>;

tw::score::ScoreOptions defaults() {
  tw::score::ScoreOptions o;
  return o;
}

// Vertex areas (a third of each incident face) of a mesh.
void fill_areas(Mesh& m) {
  m.areas = Eigen::VectorXd::Zero(m.vertex_count());
  for (int f = 0; f < m.face_count(); ++f) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)), b = m.vertices.row(m.faces(f, 1)),
                          c = m.vertices.row(m.faces(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) m.areas[m.faces(f, k)] += area / 3;
  }
}

// A (nu+1) x (nv+1) grid mesh of point(s, t) over [s0, s1] x [t0, t1] with exact normals.
Mesh grid(const Surface& point, const Surface& normal, double s0, double s1, int nu, double t0, double t1, int nv,
          bool wrap_s = false) {
  Mesh m;
  const int cols = wrap_s ? nu : nu + 1;
  m.vertices.resize(cols * (nv + 1), 3);
  m.normals.resize(cols * (nv + 1), 3);
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < cols; ++i) {
      const double s = s0 + (s1 - s0) * i / nu, t = t0 + (t1 - t0) * j / nv;
      m.vertices.row(j * cols + i) = point(s, t);
      m.normals.row(j * cols + i) = normal(s, t).normalized();
    }
  m.faces.resize(2 * nu * nv, 3);
  int f = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = j * cols + i, b = j * cols + (i + 1) % cols, c = a + cols, d = b + cols;
      m.faces.row(f++) << a, b, d;
      m.faces.row(f++) << a, d, c;
    }
  fill_areas(m);
  m.hash = "0000000000000000";
  m.source = "<test grid>";
  return m;
}

// Index of the grid vertex nearest to p.
int nearest(const Mesh& m, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < m.vertex_count(); ++v)
    if ((m.vertices.row(v).transpose() - p).norm() < (m.vertices.row(best).transpose() - p).norm()) best = v;
  return best;
}

// The plane z = 0 over 6 cm x 6 cm at 1 mm spacing.
Mesh plane() {
  return grid([](double s, double t) { return Eigen::Vector3d(s, t, 0); },
              [](double, double) { return Eigen::Vector3d(0, 0, 1); }, -0.03, 0.03, 60, -0.03, 0.03, 60);
}

// A vertical open cylinder of radius r from z = 0 to h, outward normals (inward if inside).
Mesh cylinder(double r, double h, int around, int along, bool inside = false) {
  const double sign = inside ? -1 : 1;
  return grid([r](double s, double t) { return Eigen::Vector3d(r * std::cos(s), r * std::sin(s), t); },
              [sign](double s, double) { return Eigen::Vector3d(sign * std::cos(s), sign * std::sin(s), 0); }, 0,
              2 * M_PI, around, 0, h, along, true);
}

// A 4 cm x 4 cm patch of that cylinder around (r, 0, 0.05), at about 1 mm spacing.
Mesh cylinder_patch(double r, bool inside = false) {
  const double sign = inside ? -1 : 1, half = 0.02 / r;
  return grid([r](double s, double t) { return Eigen::Vector3d(r * std::cos(s), r * std::sin(s), t); },
              [sign](double s, double) { return Eigen::Vector3d(sign * std::cos(s), sign * std::sin(s), 0); },
              -half, half, 40, 0.03, 0.07, 40);
}

// The cap of a sphere of radius r around +z, sampled over a (u, v) square of half-width a.
Mesh sphere_cap(double r, double a, int n) {
  auto point = [r](double u, double v) { return Eigen::Vector3d(u, v, std::sqrt(r * r - u * u - v * v)); };
  return grid(point, point, -a, a, n, -a, a, n);
}

// S_c's principal value on the patch at vertex v with the default options.
tw::score::Quadric fit_at(const Mesh& m, int v, const tw::score::ScoreOptions& o = defaults()) {
  return tw::score::surface_features(m, o).quadric[v];
}

double paper_S_d(double s, const tw::score::ScoreOptions& o) {
  return -0.5 * std::tanh(o.w_d * (1.0 / s * o.force / o.delta_max - 1.0)) + 0.5;
}

TEST(Scores, PlaneIsFlatAndAligned) {
  const Mesh m = plane();
  const int centre = nearest(m, {0, 0, 0});
  const auto maps = tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), defaults());
  const auto q = fit_at(m, centre);
  ASSERT_TRUE(q.valid);
  EXPECT_NEAR(q.k_min, 0.0, 1e-12);
  EXPECT_NEAR(q.k_max, 0.0, 1e-12);
  EXPECT_NEAR(maps.S_c[centre], 1.0, 1e-12);
  EXPECT_NEAR(maps.S_n[centre], 1.0, 1e-12);
  // The neighbourhood is the disc of radius d = 1 cm: about pi (10 mm / 1 mm)^2 vertices.
  EXPECT_NEAR(tw::score::surface_features(m, defaults()).neighbours[centre], M_PI * 100, 15);
  // The paper's literal normalisation by the point count would cap this patch at the mean
  // weight, 1 - 4/5 = 1/5 (docs/scores.md): why thinwall divides by the weight sum.
  double weights = 0;
  int count = 0;
  for (int v = 0; v < m.vertex_count(); ++v) {
    const double r = m.vertices.row(v).norm();
    if (r <= 0.01) weights += 1 - std::sqrt(r / 0.01), ++count;
  }
  EXPECT_NEAR(weights / count, 0.2, 0.005);
}

TEST(Scores, ContactScoreIsTheCosineOfTheMisalignment) {
  const Mesh m = plane();
  const auto features = tw::score::surface_features(m, defaults());
  const int centre = nearest(m, {0, 0, 0});
  for (double deg : {0.0, 20.0, 45.0, 80.0}) {
    const double t = deg * M_PI / 180;
    const Eigen::Vector3d a(std::sin(t), 0, std::cos(t));
    EXPECT_NEAR(tw::score::contact_score(features.mean_normal[centre], a, 1.0, defaults()), std::cos(t), 1e-12);
    EXPECT_NEAR(tw::score::contact_score(features.mean_normal[centre], a, 0.5, defaults()), 0.5 * std::cos(t), 1e-12);
  }
}

TEST(Scores, SphereCurvatureIsMinusOneOverTwoR) {
  // z = sqrt(R^2 - r^2) - R = -r^2/(2R) - r^4/(8R^3) - ...: over a 1 cm patch the quartic term biases
  // the weighted quadratic fit by O((d/R)^2) (measured +1.2 % at R = 40 mm, +0.19 % at 100 mm).
  for (const auto& [radius, tolerance] : {std::pair{0.04, 0.02}, std::pair{0.1, 0.004}}) {
    const Mesh m = sphere_cap(radius, 0.012, 36);  // 0.67 mm spacing, the 1 cm ball at the top inside
    const int top = nearest(m, {0, 0, radius});
    const auto q = fit_at(m, top);
    const double expected = -1.0 / (2 * radius * 1e3);  // per millimetre
    ASSERT_TRUE(q.valid);
    EXPECT_NEAR(q.p20 / expected, 1.0, tolerance) << "R = " << radius;
    EXPECT_NEAR(q.p02 / expected, 1.0, tolerance) << "R = " << radius;
    EXPECT_NEAR(q.k_min / expected, 1.0, tolerance) << "R = " << radius;
    const double S_c = tw::score::curvature_score(q, defaults());
    EXPECT_NEAR(S_c, 1 + 5 * expected, 5 * std::abs(expected) * tolerance);
    EXPECT_LT(S_c, 1.0);  // convex scores below 1
  }
}

TEST(Scores, CylinderCurvatureAndUnits) {
  const double radius = 0.03;
  const Mesh m = cylinder_patch(radius);
  const int v = nearest(m, {radius, 0, 0.05});
  const auto q = fit_at(m, v);
  const double expected = -1.0 / (2 * radius * 1e3);
  ASSERT_TRUE(q.valid);
  EXPECT_NEAR(q.k_min / expected, 1.0, 0.025);  // measured +1.6 % (the quartic bias, as above)
  EXPECT_NEAR(q.k_max, 0.0, 0.01 * std::abs(expected));
  const auto maps = tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), defaults());
  EXPECT_NEAR(maps.S_c[v], 1 + 5 * expected, 0.03 * 5 * std::abs(expected));  // 1 - 5/60 = 0.917
  // In metres the same fit is 1000x larger: S_c clips to 0.
  tw::score::ScoreOptions metres = defaults();
  metres.curvature_unit = 1.0;
  EXPECT_NEAR(fit_at(m, v, metres).k_min, 1e3 * q.k_min, 1e-9 * std::abs(1e3 * q.k_min));
  EXPECT_EQ(tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), metres).S_c[v], 0.0);
  // Seen from inside (normals inward) the cylinder is concave: S_c is clipped to 1.
  // (k_min is then the axial 0, up to the quartic bias bleeding into it.)
  const Mesh inner = cylinder_patch(radius, true);
  EXPECT_NEAR(fit_at(inner, v).k_min, 0.0, 1e-3 * std::abs(expected));
  EXPECT_NEAR(tw::score::score_maps(inner, std::vector<double>(m.vertex_count(), 1e4), defaults()).S_c[v], 1.0, 1e-4);
  // An exact bowl z = (u^2 + v^2)/(2R) is concave in every direction: S_c is exactly 1.
  const Mesh bowl = grid([](double u, double v) { return Eigen::Vector3d(u, v, (u * u + v * v) / 0.06); },
                         [](double u, double v) { return Eigen::Vector3d(-u / 0.03, -v / 0.03, 1); }, -0.02, 0.02, 40,
                         -0.02, 0.02, 40);
  const int bottom = nearest(bowl, {0, 0, 0});
  EXPECT_NEAR(fit_at(bowl, bottom).k_min, 1.0 / 60, 1e-9);
  EXPECT_EQ(tw::score::score_maps(bowl, std::vector<double>(bowl.vertex_count(), 1e4), defaults()).S_c[bottom], 1.0);
}

TEST(Scores, SaddlePrincipalValuesAreRotationInvariant) {
  // z = (u^2 - v^2)/(2R) rotated by phi about z is exactly a quadric: the fit is exact.
  const double R = 0.05;
  for (double phi : {0.0, 0.4, M_PI / 4}) {
    const double c = std::cos(phi), s = std::sin(phi);
    auto height = [=](double u, double v) {
      const double a = c * u + s * v, b = -s * u + c * v;
      return (a * a - b * b) / (2 * R);
    };
    const Mesh m = grid([=](double u, double v) { return Eigen::Vector3d(u, v, height(u, v)); },
                        [=](double u, double v) {
                          const double a = c * u + s * v, b = -s * u + c * v;
                          const double dzda = a / R, dzdb = -b / R;
                          return Eigen::Vector3d(-(dzda * c - dzdb * s), -(dzda * s + dzdb * c), 1);
                        },
                        -0.02, 0.02, 40, -0.02, 0.02, 40);
    const int centre = nearest(m, {0, 0, 0});
    const auto q = fit_at(m, centre);
    const double k = 1.0 / (2 * R * 1e3);
    ASSERT_TRUE(q.valid);
    EXPECT_NEAR(q.k_min, -k, 1e-9) << phi;
    EXPECT_NEAR(q.k_max, k, 1e-9) << phi;
    EXPECT_NEAR(q.p20 + q.p02, 0.0, 1e-9) << phi;  // the trace is invariant too
    const auto maps = tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), defaults());
    EXPECT_NEAR(maps.S_c[centre], 1 - 5 * k, 1e-9);
  }
}

TEST(Scores, DeformationScoreIsThePapersTanh) {
  const Mesh m = plane();
  const tw::score::ScoreOptions o = defaults();
  const double F = o.force, dmax = o.delta_max;
  const std::vector<double> chosen = {F / dmax, 2 * F / dmax, F / (2 * dmax), 10 * F / dmax, 500.0, 5000.0};
  std::vector<double> s(m.vertex_count(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < chosen.size(); ++i) s[i] = chosen[i];
  s[chosen.size()] = std::numeric_limits<double>::quiet_NaN();
  const auto maps = tw::score::score_maps(m, s, o);
  for (size_t i = 0; i < chosen.size(); ++i) EXPECT_NEAR(maps.S_d[i], paper_S_d(chosen[i], o), 1e-14) << chosen[i];
  EXPECT_NEAR(maps.S_d[0], 0.5, 1e-15);  // |u| = delta_max exactly
  EXPECT_EQ(maps.S_d[chosen.size()], 0.0);  // unknown stiffness
  EXPECT_NEAR(maps.S_d[chosen.size() + 1], 0.5 + 0.5 * std::tanh(5.0), 1e-15);  // rigid vertex
  // A larger grasp force moves the same vertex down the tanh.
  tw::score::ScoreOptions twice = o;
  twice.force = 2 * F;
  EXPECT_NEAR(tw::score::score_maps(m, s, twice).S_d[1], 0.5, 1e-15);
}

TEST(Scores, HeightScoreIsLinearAlongUp) {
  const Mesh m = cylinder(0.03, 0.12, 60, 24);
  tw::score::ScoreOptions o = defaults();
  const auto maps = tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), o);
  for (int v = 0; v < m.vertex_count(); ++v)
    EXPECT_NEAR(maps.S_h[v], 0.5 + 0.5 * m.vertices(v, 2) / 0.12, 1e-12);
  // Up along -z turns the bias over; the weight scales it.
  o.up[2] = -3.0;
  o.w_h = 0.25;
  const auto down = tw::score::score_maps(m, std::vector<double>(m.vertex_count(), 1e4), o);
  for (int v = 0; v < m.vertex_count(); ++v)
    EXPECT_NEAR(down.S_h[v], 0.75 + 0.25 * (0.12 - m.vertices(v, 2)) / 0.12, 1e-12);
}

TEST(Scores, EveryComponentIsClippedToTheUnitInterval) {
  const Mesh m = cylinder(0.01, 0.06, 64, 60);
  tw::score::ScoreOptions o = defaults();
  o.w_n = 3.0;   // S_n would reach 3
  o.w_c = 500;   // S_c would be far below 0
  o.w_h = 2.0;   // S_h would be -1 at the bottom
  std::vector<double> s(m.vertex_count(), 1.0);  // |u| = 10 m
  const auto maps = tw::score::score_maps(m, s, o);
  for (int v = 0; v < m.vertex_count(); ++v) {
    for (const auto* map : {&maps.S_d, &maps.S_n, &maps.S_c, &maps.S_h, &maps.S_G}) {
      EXPECT_GE((*map)[v], 0.0);
      EXPECT_LE((*map)[v], 1.0);
    }
    EXPECT_NEAR(maps.S_G[v], maps.S_d[v] * maps.S_n[v] * maps.S_c[v] * maps.S_h[v], 1e-15);
  }
  const int middle = nearest(m, {0.01, 0, 0.03}), bottom = nearest(m, {0.01, 0, 0});
  EXPECT_EQ(maps.S_n[middle], 1.0);
  EXPECT_EQ(maps.S_c[middle], 0.0);
  EXPECT_EQ(maps.S_h[bottom], 0.0);
  EXPECT_NEAR(maps.S_d[middle], 0.0, 1e-15);
}

TEST(Scores, BadOptionsAreRefusedByName) {
  tw_score_options c_defaults;
  tw_score_options_default(&c_defaults);
  tw_score_options o = c_defaults;
  o.radius = -1;
  try {
    tw::capi::check_score_options(o, "test");
    FAIL() << "a negative radius was accepted";
  } catch (const tw::Error& e) {
    EXPECT_EQ(e.status(), tw::Status::invalid_argument);
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  o = c_defaults;
  o.up[2] = 0;
  EXPECT_THROW(tw::capi::check_score_options(o, "test"), tw::Error);
  o = c_defaults;
  o.delta_max = std::nan("");
  EXPECT_THROW(tw::capi::check_score_options(o, "test"), tw::Error);
}

// A closed, lumpy object: a cylinder whose radius varies with height and angle, with stiffness
// varying over it; every map must be unchanged when mesh, normals and up move rigidly.
TEST(Scores, EveryMapIsInvariantUnderRigidMotion) {
  auto radius = [](double s, double t) { return 0.03 + 0.006 * std::sin(3 * s) * std::sin(20 * t); };
  const Surface point = [&](double s, double t) {
    return Eigen::Vector3d(radius(s, t) * std::cos(s), radius(s, t) * std::sin(s), t);
  };
  const Surface normal = [&](double s, double t) {
    const double h = 1e-6;
    const Eigen::Vector3d ds = (point(s + h, t) - point(s - h, t)), dt = (point(s, t + h) - point(s, t - h));
    return Eigen::Vector3d(ds.cross(dt).normalized());
  };
  const Mesh m = grid(point, normal, 0, 2 * M_PI, 120, 0, 0.15, 90, true);
  std::vector<double> s(m.vertex_count());
  for (int v = 0; v < m.vertex_count(); ++v) s[v] = 1000 + 3000 * (1 + std::sin(40 * m.vertices(v, 2)));

  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d t(0.3, -1.2, 0.05);
  Mesh moved = m;
  for (int v = 0; v < m.vertex_count(); ++v) {
    moved.vertices.row(v) = (R * m.vertices.row(v).transpose() + t).transpose();
    moved.normals.row(v) = (R * m.normals.row(v).transpose()).transpose();
  }
  for (int mode : {TW_NEIGHBOURHOOD_PATCH, TW_NEIGHBOURHOOD_BALL}) {
    tw::score::ScoreOptions o = defaults(), mo = defaults();
    o.neighbourhood = mo.neighbourhood = mode;
    const Eigen::Vector3d up = R * Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) mo.up[k] = up[k];
    const auto a = tw::score::score_maps(m, s, o), b = tw::score::score_maps(moved, s, mo);
    double spread = 0;
    for (int v = 0; v < m.vertex_count(); ++v) {
      EXPECT_NEAR(a.S_d[v], b.S_d[v], 1e-12);
      EXPECT_NEAR(a.S_n[v], b.S_n[v], 1e-9);
      EXPECT_NEAR(a.S_c[v], b.S_c[v], 1e-7);
      EXPECT_NEAR(a.S_h[v], b.S_h[v], 1e-9);
      EXPECT_NEAR(a.S_G[v], b.S_G[v], 1e-7);
      spread = std::max(spread, 1 - a.S_c[v]);
    }
    EXPECT_GT(spread, 0.05) << "the test surface should have varied curvature";
  }
}

// A closed vertical cylinder (radius 3 cm, 10 cm tall) as a stiffness map: every side vertex's
// partner is the diametrically opposite one; soft in the middle, stiff near the ends.
tw::fem::StiffnessMap cylinder_map(double radius = 0.03, double force = 10.0) {
  auto mesh = std::make_shared<Mesh>(cylinder(radius, 0.1, 64, 50));
  const int nv = mesh->vertex_count(), around = 64;
  tw::fem::StiffnessMap map;
  map.force = force;
  map.stiffness.resize(nv);
  map.displacement.assign(3 * nv, 0.0);
  map.partner_displacement.assign(3 * nv, 0.0);
  map.partner.resize(nv);
  map.rule.assign(nv, TW_ANTIPODE_NORMAL);
  map.flags.assign(nv, TW_MAP_PAIRED);
  for (int v = 0; v < nv; ++v) {
    const int row = v / around, col = v % around;
    map.partner[v] = row * around + (col + around / 2) % around;
    const double z = mesh->vertices(v, 2);
    map.stiffness[v] = 800 + 40000 * std::pow((z - 0.05) / 0.05, 2);
    const Eigen::Vector3d n = mesh->normals.row(v);
    for (int k = 0; k < 3; ++k) map.displacement[3 * v + k] = -force / map.stiffness[v] * n[k];
  }
  for (int v = 0; v < nv; ++v) {
    const int y = map.partner[v];
    // The partner moves a little less than x itself (half), so |u_x| is the larger.
    for (int k = 0; k < 3; ++k) map.partner_displacement[3 * v + k] = 0.5 * map.displacement[3 * y + k];
  }
  for (int v = 0; v < around; ++v) map.flags[v] = TW_MAP_CLAMPED;  // the bottom ring
  map.mesh = mesh;
  return map;
}

tw::grasp::RankOptions rank_defaults() {
  tw::grasp::RankOptions o;
  return o;
}

TEST(PointContacts, OneCandidatePerUnorderedPairWithinWidth) {
  const auto map = cylinder_map();
  tw::grasp::RankOptions o = rank_defaults();
  o.top = 0;
  o.nms_distance = 0;
  o.feasible_only = 0;
  const auto set = tw::grasp::rank_point_contacts(map, o);
  // 50 unclamped rings of 64 vertices, 32 pairs each.
  EXPECT_EQ(set.grasps.size(), size_t(50 * 32));
  std::set<std::pair<int, int>> pairs;
  for (const auto& g : set.grasps) {
    pairs.emplace(std::min(g.data.vertex[0], g.data.vertex[1]), std::max(g.data.vertex[0], g.data.vertex[1]));
    EXPECT_NEAR(g.data.width, 0.06, 1e-12);
  }
  EXPECT_EQ(pairs.size(), set.grasps.size());
  for (size_t i = 1; i < set.grasps.size(); ++i) EXPECT_GE(set.grasps[i - 1].data.S_G, set.grasps[i].data.S_G);
  // A 10 cm wide cylinder does not fit in 8.5 cm.
  EXPECT_TRUE(tw::grasp::rank_point_contacts(cylinder_map(0.05), o).grasps.empty());
  o.max_width = 0.12;
  EXPECT_EQ(tw::grasp::rank_point_contacts(cylinder_map(0.05), o).grasps.size(), size_t(50 * 32));
}

TEST(PointContacts, PairScoresFollowTheComponents) {
  const auto map = cylinder_map(0.03, 4.0);  // the map's own force differs from F_G = 10 N
  tw::grasp::RankOptions o = rank_defaults();
  o.top = 0;
  o.nms_distance = 0;
  o.feasible_only = 0;
  const auto set = tw::grasp::rank_point_contacts(map, o);
  const auto features = tw::score::surface_features(*map.mesh, o.scores);
  for (const auto& gr : set.grasps) {
    const tw::grasp::GraspValues& g = gr.data;
    const int x = g.vertex[0], y = g.vertex[1];
    // Deformation: the larger |u| of the pair, scaled linearly from the map's force to F_G.
    EXPECT_NEAR(g.deformation, 10.0 / map.stiffness[x], 1e-12);
    EXPECT_NEAR(g.S_d, paper_S_d(map.stiffness[x], o.scores), 1e-12);
    EXPECT_NEAR(g.S_c, tw::score::curvature_score(features.quadric[x], o.scores) *
                           tw::score::curvature_score(features.quadric[y], o.scores), 1e-12);
    EXPECT_NEAR(g.S_h, 0.5 + 0.5 * g.centre[2] / 0.1, 1e-12);
    EXPECT_NEAR(g.S_G, g.S_d * g.S_n * g.S_c * g.S_h, 1e-14);
    EXPECT_GT(g.S_n, 0.9);  // a diametral pinch is aligned with both normals
    // Frame: x = closing axis, z perpendicular (horizontal here), right-handed, origin at the centre.
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = g.pose[4 * r + c];
    const Eigen::Matrix3d Rm = T.topLeftCorner<3, 3>();
    EXPECT_NEAR((Rm.transpose() * Rm - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(Rm.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((Rm.col(0) - Eigen::Vector3d(g.axis)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((T.block<3, 1>(0, 3) - Eigen::Vector3d(g.centre)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(Rm(2, 2), 0.0, 1e-9);
    EXPECT_TRUE(T.row(3) == Eigen::RowVector4d(0, 0, 0, 1));
    // Force window of aligned contacts: m g / (2 mu) and F_G delta_max / deformation.
    EXPECT_NEAR(g.force_min, 0.2 * 9.80665 / (2 * 0.5), 1e-3);
    EXPECT_NEAR(g.force_max, 10.0 * 0.005 / g.deformation, 1e-9);
    EXPECT_EQ(g.feasible, g.force_min <= g.force_max ? 1 : 0);
  }
  // The stiff top scores better than the soft middle.
  EXPECT_GT(set.grasps.front().data.centre[2], 0.08);
  EXPECT_LT(set.grasps.back().data.S_G, 0.2 * set.grasps.front().data.S_G);
}

TEST(PointContacts, SuppressionKeepsADiverseTop) {
  const auto map = cylinder_map();
  tw::grasp::RankOptions o = rank_defaults();
  o.feasible_only = 0;
  o.top = 8;
  const auto set = tw::grasp::rank_point_contacts(map, o);
  ASSERT_EQ(set.grasps.size(), size_t(8));
  for (size_t i = 0; i < set.grasps.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const Eigen::Vector3d ci(set.grasps[i].data.centre), cj(set.grasps[j].data.centre);
      const Eigen::Vector3d ai(set.grasps[i].data.axis), aj(set.grasps[j].data.axis);
      const bool near = (ci - cj).norm() < o.nms_distance;
      const bool parallel = std::abs(ai.dot(aj)) > std::cos(o.nms_angle_deg * M_PI / 180);
      EXPECT_FALSE(near && parallel) << i << " and " << j;
    }
  // Without suppression the top 8 are all at the same height band.
  o.nms_distance = 0;
  const auto raw = tw::grasp::rank_point_contacts(map, o);
  EXPECT_NEAR(raw.grasps.front().data.centre[2], raw.grasps.back().data.centre[2], 0.005);
}

TEST(PointContacts, FrictionAndMassShapeTheForceWindow) {
  tw::grasp::RankOptions o = rank_defaults();
  const Eigen::Vector3d axis(1, 0, 0), n1(-1, 0, 0), n2(1, 0, 0);
  auto w = tw::grasp::force_window(axis, n1, n2, 0.001, o);
  EXPECT_NEAR(w.min, 0.2 * 9.80665, 1e-12);  // m g / (2 * 0.5)
  EXPECT_NEAR(w.max, 10 * 0.005 / 0.001, 1e-12);
  // A contact tilted beyond the friction cone (atan 0.5 = 26.6 deg) can never hold.
  const double t = 30 * M_PI / 180;
  w = tw::grasp::force_window(axis, Eigen::Vector3d(-std::cos(t), std::sin(t), 0), n2, 0.001, o);
  EXPECT_TRUE(std::isinf(w.min));
  o.mass = 0;
  EXPECT_EQ(tw::grasp::force_window(axis, n1, n2, 0.0, o).min, 0.0);
  EXPECT_TRUE(std::isinf(tw::grasp::force_window(axis, n1, n2, 0.0, o).max));
}

TEST(PointContacts, ApproachPointsTowardTheCentreLine) {
  const Eigen::Vector3d up(0, 0, 1), origin(0, 0, 0), axis(0, 1, 0);
  // A chord pinch at x = 2 cm: the palm comes from +x toward the line.
  const Eigen::Vector3d z = tw::grasp::point_contact_approach({0.02, 0, 0.05}, axis, up, origin, 1e-3);
  EXPECT_NEAR((z - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  // On the centre line: horizontal and perpendicular to the axis.
  const Eigen::Vector3d h = tw::grasp::point_contact_approach({0, 0, 0.05}, axis, up, origin, 1e-3);
  EXPECT_NEAR(h.dot(up), 0.0, 1e-12);
  EXPECT_NEAR(h.dot(axis), 0.0, 1e-12);
  EXPECT_NEAR(h.norm(), 1.0, 1e-12);
}

}  // namespace
