// Mesh geometry: antipodes (Embree), radius neighbourhoods (nanoflann), isotropic remeshing (CGAL).
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "base/error.hpp"
#include "internal_mesh_shapes.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/raycast.hpp"
#include "mesh/remesh.hpp"

namespace {

using tw_test::max_edge;

tw::AntipodeOptions default_antipode_options(int pinch = tw::kPinchAuto) {
  tw::AntipodeOptions o;
  o.pinch = pinch;
  return o;
}

struct Antipodes {
  std::vector<int32_t> partner, rule;
  std::vector<double> point, distance;
  Eigen::Vector3d hit(Eigen::Index i) const { return {point[3 * i], point[3 * i + 1], point[3 * i + 2]}; }
};

Antipodes antipodes(const tw::Mesh& mesh, int pinch = tw::kPinchAuto) {
  const std::size_t nv = std::size_t(mesh.vertex_count());
  Antipodes a{std::vector<int32_t>(nv), std::vector<int32_t>(nv), std::vector<double>(3 * nv), std::vector<double>(nv)};
  tw::compute_antipodes(mesh, default_antipode_options(pinch), a.partner.data(), a.point.data(), a.distance.data(),
                        a.rule.data());
  return a;
}

// Sphere: the antipode of x is -x, found by the normal rule, at distance 2R.
TEST(MeshAntipodes, SphereMatchesOppositePoint) {
  const double radius = 0.05;
  const tw::Mesh mesh = tw_test::sphere(radius, 64, 32);
  const double h = max_edge(mesh.vertices, mesh.faces);
  const Antipodes a = antipodes(mesh);
  double worst_hit = 0, worst_partner = 0, worst_distance = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    ASSERT_EQ(a.rule[i], tw::kAntipodeNormal) << "vertex " << i;
    const Eigen::Vector3d x = mesh.vertices.row(i);
    worst_hit = std::max(worst_hit, (a.hit(i) + x).norm());
    worst_partner = std::max(worst_partner, (mesh.vertices.row(a.partner[i]).transpose() + x).norm());
    worst_distance = std::max(worst_distance, std::abs(a.distance[i] - 2 * radius));
  }
  RecordProperty("worst_hit_error_over_edge", std::to_string(worst_hit / h));
  EXPECT_LT(worst_hit, 0.25 * h);
  EXPECT_LT(worst_partner, 0.5 * h);
  EXPECT_LT(worst_distance, 0.01 * radius);
}

// Closed cylinder: a side vertex's antipode is across the axis at the same height; a cap vertex's
// is straight above/below it on the other cap.
TEST(MeshAntipodes, ClosedCylinderMatchesAcrossTheAxis) {
  const double radius = 0.03, height = 0.1;
  const tw::Mesh mesh = tw_test::closed_cylinder(radius, height, 64, 10, 34);
  const double h = max_edge(mesh.vertices, mesh.faces);
  const Antipodes a = antipodes(mesh);
  int side = 0, caps = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const Eigen::Vector3d x = mesh.vertices.row(i);
    const double r = std::hypot(x.x(), x.y());
    const bool on_side = std::abs(r - radius) < 1e-9 && x.z() > 1e-9 && x.z() < height - 1e-9;
    const bool on_cap = r < radius - 1e-9;
    EXPECT_EQ(a.rule[i], tw::kAntipodeNormal) << "vertex " << i << " at " << x.transpose();
    Eigen::Vector3d expected;
    if (on_side) {
      expected << -x.x(), -x.y(), x.z();
      ++side;
    } else if (on_cap) {
      expected << x.x(), x.y(), height - x.z();
      ++caps;
    } else {
      continue;  // rim vertices: their normal is the 45-degree average of side and cap
    }
    EXPECT_LT((a.hit(i) - expected).norm(), 0.25 * h) << "vertex " << i;
    EXPECT_LT((mesh.vertices.row(a.partner[i]).transpose() - expected).norm(), 0.75 * h) << "vertex " << i;
    EXPECT_NEAR(a.distance[i], (expected - x).norm(), 0.25 * h);
  }
  EXPECT_GT(side, 1000);
  EXPECT_GT(caps, 500);
}

// Open cup with a 5.7-degree flare: the -n ray of a wall vertex rises while it crosses, so near
// the top it escapes through the opening; there the horizontal pinch takes over and finds the
// point across the axis at the same height. Which vertices escape is computed analytically.
TEST(MeshAntipodes, OpenCupTopFallsBackToHorizontalPinch) {
  const double r0 = 0.03, height = 0.1, alpha = 5.7 * M_PI / 180;
  const tw::Mesh mesh = tw_test::open_cup(r0, height, alpha, 64, 10, 34);
  const double h = max_edge(mesh.vertices, mesh.faces);
  const Antipodes autop = antipodes(mesh, tw::kPinchAuto);
  const Antipodes normal = antipodes(mesh, tw::kPinchNormal);
  const Antipodes horizontal = antipodes(mesh, tw::kPinchHorizontal);
  int escaping = 0, crossing = 0, base = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const Eigen::Vector3d x = mesh.vertices.row(i);
    const double r = std::hypot(x.x(), x.y());
    if (x.z() < 1e-9) {
      // Base: -n points up and out through the opening; no horizontal direction either.
      if (r < r0 - 1e-9) {
        EXPECT_EQ(autop.rule[i], tw::kAntipodeNone) << "base vertex " << i;
        EXPECT_EQ(autop.partner[i], -1);
        EXPECT_TRUE(std::isnan(autop.distance[i]));
        ++base;
      }
      continue;
    }
    // Ray from (r, z) along (-cos a, sin a) meets the opposite wall r(z') at z' below:
    const double travel = 2 * r * std::cos(alpha) / std::cos(2 * alpha);
    const double z_hit = x.z() + travel * std::sin(alpha);
    const Eigen::Vector3d across(-x.x(), -x.y(), x.z());
    const double margin = 0.001;  // metres of hit height around the rim: faceting, float rays
    if (z_hit < height - margin) {
      ++crossing;
      EXPECT_EQ(autop.rule[i], tw::kAntipodeNormal) << "z " << x.z();
      EXPECT_NEAR(autop.hit(i).z(), z_hit, 0.25 * h);
    } else if (z_hit > height + margin) {
      ++escaping;
      EXPECT_EQ(normal.rule[i], tw::kAntipodeNone) << "z " << x.z();
      EXPECT_EQ(autop.rule[i], tw::kAntipodeHorizontal) << "z " << x.z();
      EXPECT_LT((autop.hit(i) - across).norm(), 0.25 * h);
      EXPECT_LT((mesh.vertices.row(autop.partner[i]).transpose() - across).norm(), 0.75 * h);
    }
    // The horizontal rule alone pinches every wall vertex across the axis.
    EXPECT_EQ(horizontal.rule[i], tw::kAntipodeHorizontal) << "z " << x.z();
    EXPECT_LT((horizontal.hit(i) - across).norm(), 0.25 * h);
  }
  // About the top 8 mm escape (DESIGN.md §5): a handful of rings of 3 mm.
  EXPECT_GE(escaping, 64 * 2);
  EXPECT_GT(crossing, 64 * 20);
  EXPECT_GT(base, 64 * 5);
}

// Rolled rim (outward curl): the normal points into the curl, so -n points out of the roll. Where
// -n leans towards the axis the pinch crosses the cup (by -n or horizontally); where it leans away
// (the outer half of the roll) nothing is in the way and the vertex has no antipode.
TEST(MeshAntipodes, RolledRimUsesHorizontalPinchOrNone) {
  const double r0 = 0.03, height = 0.1, alpha = 5.7 * M_PI / 180, rb = 0.002;
  const tw::Mesh mesh = tw_test::bead_cup(r0, height, alpha, rb, 64, 10, 34, 12);
  const Antipodes a = antipodes(mesh);
  const double r1 = r0 + height * std::tan(alpha);
  int inner = 0, outer = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const Eigen::Vector3d x = mesh.vertices.row(i);
    if (x.z() < height - rb) continue;
    const Eigen::Vector3d radial = Eigen::Vector3d(x.x(), x.y(), 0).normalized();
    const double r = std::hypot(x.x(), x.y());
    if (r < r1 + 1e-9 && x.z() < height + 1e-9) continue;  // the wall itself
    // -n leans towards the axis when n . radial > 0.
    const double towards_axis = mesh.normals.row(i).transpose().dot(radial);
    if (towards_axis > 0.2) {
      ++inner;
      EXPECT_NE(a.rule[i], tw::kAntipodeNone) << "curl vertex at r " << r << " z " << x.z();
      EXPECT_GT(a.distance[i], 2 * r1 * 0.9);
    } else if (towards_axis < -0.2) {
      ++outer;
      EXPECT_EQ(a.rule[i], tw::kAntipodeNone) << "curl vertex at r " << r << " z " << x.z();
    }
  }
  EXPECT_GT(inner, 64 * 2);
  EXPECT_GT(outer, 64 * 4);
}

TEST(MeshAntipodes, RefusesBadOptions) {
  const tw::Mesh mesh = tw_test::sphere(0.05, 16, 8);
  std::vector<int32_t> rule(std::size_t(mesh.vertex_count()));
  auto o = default_antipode_options();
  o.pinch = 7;
  EXPECT_THROW(tw::compute_antipodes(mesh, o, nullptr, nullptr, nullptr, rule.data()), tw::Error);
  o = default_antipode_options();
  o.up[2] = 0;
  EXPECT_THROW(tw::compute_antipodes(mesh, o, nullptr, nullptr, nullptr, rule.data()), tw::Error);
  o = default_antipode_options();
  o.max_angle_deg = std::nan("");
  EXPECT_THROW(tw::compute_antipodes(mesh, o, nullptr, nullptr, nullptr, rule.data()), tw::Error);
  o = default_antipode_options();
  o.min_distance = -1;
  EXPECT_THROW(tw::compute_antipodes(mesh, o, nullptr, nullptr, nullptr, rule.data()), tw::Error);
  // All outputs null is allowed.
  EXPECT_NO_THROW(tw::compute_antipodes(mesh, default_antipode_options(), nullptr, nullptr, nullptr, nullptr));
}

// Radius neighbourhoods and nearest points against brute force.
TEST(MeshNeighbours, MatchBruteForce) {
  const tw::Mesh mesh = tw_test::sphere(0.05, 48, 24);
  const double radius = 0.012;
  const tw::NeighbourTable table = tw::radius_neighbours(mesh, radius);
  const Eigen::Index nv = mesh.vertices.rows();
  ASSERT_EQ(table.offsets.size(), std::size_t(nv) + 1);
  ASSERT_EQ(table.ids.size(), std::size_t(table.offsets.back()));
  std::size_t total = 0;
  for (Eigen::Index i = 0; i < nv; ++i) {
    std::set<int32_t> expected;
    for (Eigen::Index j = 0; j < nv; ++j)
      if ((mesh.vertices.row(i) - mesh.vertices.row(j)).norm() <= radius) expected.insert(int32_t(j));
    const std::vector<int32_t> got(table.ids.begin() + table.offsets[i], table.ids.begin() + table.offsets[i + 1]);
    ASSERT_EQ(std::set<int32_t>(got.begin(), got.end()), expected) << "vertex " << i;
    ASSERT_EQ(got.size(), expected.size()) << "duplicates at vertex " << i;
    for (std::size_t k = 1; k < got.size(); ++k)
      ASSERT_LE((mesh.vertices.row(got[k - 1]) - mesh.vertices.row(i)).norm(),
                (mesh.vertices.row(got[k]) - mesh.vertices.row(i)).norm() + 1e-15);
    total += expected.size();
  }
  EXPECT_GT(double(total) / double(nv), 5.0);  // a test that a too-small radius would fail

  const tw::PointIndex index(mesh.vertices);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-0.06, 0.06);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d p(coordinate(random), coordinate(random), coordinate(random));
    Eigen::Index best = 0;
    (mesh.vertices.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
    EXPECT_EQ(index.nearest(p), int32_t(best));
  }
}

TEST(MeshNeighbours, RefusesBadRadius) {
  const tw::Mesh mesh = tw_test::sphere(0.05, 16, 8);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    try {
      tw::radius_neighbours(mesh, bad);
      ADD_FAILURE() << "radius " << bad << " was accepted";
    } catch (const tw::Error& e) {
      EXPECT_EQ(e.status(), tw::Status::invalid_argument);
      EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
    }
  }
}

// Number of faces at each undirected edge; a closed 2-manifold has exactly two everywhere.
std::map<std::pair<int32_t, int32_t>, int> edge_face_counts(const tw::Faces& f) {
  std::map<std::pair<int32_t, int32_t>, int> count;
  for (Eigen::Index face = 0; face < f.rows(); ++face)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = f(face, k), b = f(face, (k + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  return count;
}

// Signed volume of a closed triangle mesh.
double volume(const tw::Vertices& v, const tw::Faces& f) {
  double sum = 0;
  for (Eigen::Index face = 0; face < f.rows(); ++face)
    sum += Eigen::Vector3d(v.row(f(face, 0))).dot(Eigen::Vector3d(v.row(f(face, 1))).cross(Eigen::Vector3d(v.row(f(face, 2)))));
  return sum / 6;
}

// A 12-sided prism made of needle triangles (long side strips, fans on the caps) remeshes to
// the target edge with well-shaped triangles, stays closed and keeps its volume.
TEST(MeshRemesh, BadlyShapedCylinderReachesTargetAndQuality) {
  const tw::Mesh coarse = tw_test::closed_cylinder(0.03, 0.1, 12, 1, 1);
  tw::Vertices v = coarse.vertices;
  tw::Faces f = coarse.faces;
  ASSERT_LE(tw_test::fraction_min_angle_at_least(v, f, 20), 0.5);  // the side strips: about 9 degrees
  const double before = volume(v, f);
  const double target = 0.004;
  tw::remesh_isotropic(v, f, target, 5, 60);
  EXPECT_NEAR(tw_test::mean_edge(v, f), target, 0.2 * target);
  EXPECT_GE(tw_test::fraction_min_angle_at_least(v, f, 20), 0.99);
  for (const auto& [edge, faces] : edge_face_counts(f)) ASSERT_EQ(faces, 2);
  EXPECT_NEAR(volume(v, f), before, 0.01 * before);  // outward orientation kept (positive volume)
  EXPECT_GT(f.rows(), 1000);
}

// A box keeps its corners and sharp edges: every remeshed face lies in one of the six face planes.
TEST(MeshRemesh, BoxFeatureEdgesStaySharp) {
  const Eigen::Vector3d size(0.1, 0.06, 0.04);
  tw::Vertices v;
  tw::Faces f;
  tw_test::box(size, v, f);
  const double target = 0.005;
  tw::remesh_isotropic(v, f, target, 5, 60);
  EXPECT_NEAR(tw_test::mean_edge(v, f), target, 0.2 * target);
  EXPECT_GE(tw_test::fraction_min_angle_at_least(v, f, 20), 0.99);
  for (Eigen::Index face = 0; face < f.rows(); ++face) {
    bool in_a_plane = false;
    for (int axis = 0; axis < 3; ++axis)
      for (double level : {0.0, size[axis]}) {
        bool all = true;
        for (int k = 0; k < 3; ++k) all = all && std::abs(v(f(face, k), axis) - level) < 1e-9;
        in_a_plane = in_a_plane || all;
      }
    ASSERT_TRUE(in_a_plane) << "face " << face << " cuts a corner or an edge of the box";
  }
  int corners = 0;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    int on_extremes = 0;
    for (int axis = 0; axis < 3; ++axis)
      on_extremes += (std::abs(v(i, axis)) < 1e-12 || std::abs(v(i, axis) - size[axis]) < 1e-12) ? 1 : 0;
    corners += on_extremes == 3 ? 1 : 0;
  }
  EXPECT_EQ(corners, 8);
  for (const auto& [edge, faces] : edge_face_counts(f)) ASSERT_EQ(faces, 2);
}

// An open surface keeps its boundary where it was.
TEST(MeshRemesh, OpenCupKeepsItsRim) {
  const double r0 = 0.03, height = 0.1, alpha = 5.7 * M_PI / 180;
  const tw::Mesh cup = tw_test::open_cup(r0, height, alpha, 24, 2, 6);
  tw::Vertices v = cup.vertices;
  tw::Faces f = cup.faces;
  tw::remesh_isotropic(v, f, 0.004, 5, 60);
  int boundary = 0;
  for (const auto& [edge, faces] : edge_face_counts(f)) {
    ASSERT_LE(faces, 2);
    if (faces == 1) {
      ++boundary;
      EXPECT_NEAR(v(edge.first, 2), height, 1e-9);
      EXPECT_NEAR(v(edge.second, 2), height, 1e-9);
    }
  }
  EXPECT_GT(boundary, 40);  // the rim's length / target, about 62
  EXPECT_GE(tw_test::fraction_min_angle_at_least(v, f, 20), 0.99);
}

// Two tetrahedra sharing one vertex (a non-manifold vertex): the soup is repaired by duplicating it.
TEST(MeshRemesh, RepairsNonManifoldVertex) {
  tw::Vertices v(7, 3);
  v << 0, 0, 0, 0.02, 0, 0, 0, 0.02, 0, 0, 0, 0.02, -0.02, 0, 0, 0, -0.02, 0, 0, 0, -0.02;
  tw::Faces f(8, 3);
  f << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,  // first tetrahedron
      0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6;   // second, sharing vertex 0
  tw::remesh_isotropic(v, f, 0.004, 3, 60);
  for (const auto& [edge, faces] : edge_face_counts(f)) ASSERT_EQ(faces, 2);
  int at_origin = 0;
  for (Eigen::Index i = 0; i < v.rows(); ++i) at_origin += v.row(i).norm() < 1e-12 ? 1 : 0;
  EXPECT_EQ(at_origin, 2);
}

TEST(MeshRemesh, RefusesBadInput) {
  tw::Vertices v;
  tw::Faces f;
  tw_test::box(Eigen::Vector3d(0.1, 0.1, 0.1), v, f);
  auto status_of = [](auto&& call) {
    try {
      call();
    } catch (const tw::Error& e) {
      return e.status();
    }
    return tw::Status::ok;
  };
  tw::Vertices v1 = v;
  tw::Faces f1 = f;
  EXPECT_EQ(status_of([&] { tw::remesh_isotropic(v1, f1, 0.0, 5, 60); }), tw::Status::invalid_argument);
  EXPECT_EQ(status_of([&] { tw::remesh_isotropic(v1, f1, 0.01, 0, 60); }), tw::Status::invalid_argument);
  EXPECT_EQ(status_of([&] { tw::remesh_isotropic(v1, f1, 0.01, 5, -3); }), tw::Status::invalid_argument);
  f1(3, 1) = 99;
  EXPECT_EQ(status_of([&] { tw::remesh_isotropic(v1, f1, 0.01, 5, 60); }), tw::Status::mesh);
  tw::Vertices flat(3, 3);
  flat << 0, 0, 0, 0.01, 0, 0, 0.02, 0, 0;  // collinear: zero area
  tw::Faces one(1, 3);
  one << 0, 1, 2;
  EXPECT_EQ(status_of([&] { tw::remesh_isotropic(flat, one, 0.01, 5, 60); }), tw::Status::mesh);
}

}  // namespace
