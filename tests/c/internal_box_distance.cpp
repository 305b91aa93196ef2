// The exact box-mesh distance of the closing (issue 12, speed) against FCL's box-vs-BVH distance:
// random box poses near a built-in capped cylinder and the YCB bleach bottle, clear, touching and
// intersecting. Tolerance: 1e-9 relative (+1e-12 m) on the distance when clear, overlap agreed;
// the nearest points lie on the box and on the reported face, as far apart as the distance (1e-12 m).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gripper/box_distance.hpp"
#include "gripper/collision.hpp"
#include "mesh/build.hpp"
#include "mesh/primitives.hpp"
#include "test_support.hpp"

namespace {

// The YCB bleach bottle as scanned (no remeshing); the caller checks that the assets are there.
tw::MeshPtr bleach_bottle() {
  tw::Vertices vertices;
  tw::Faces faces;
  const std::string path = tw_test::asset("objects/ycb_021_bleach_cleanser/nontextured.stl");
  tw::read_mesh_file(path, 1.0, vertices, faces);
  return tw::build_mesh(vertices, faces, tw::MeshOptions(), path);
}

struct Counts {
  int clear = 0, overlapping = 0, touching = 0;
};

// FCL's distance between the box (sides) at `placed` and the object, and whether FCL sees them collide.
double fcl_distance(const tw::gripper::ObjectCollision& object, const fcl::Boxd& box, const tw::gripper::Pose& placed,
                    bool& collides) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = placed.linear();
  t.translation() = placed.translation();
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  fcl::collide(&box, t, &object.bvh(), fcl::Transform3d::Identity(), collision_request, collision_result);
  collides = collision_result.isCollision();
  fcl::DistanceRequestd request(true, false, 0, 0, 1e-13);  // a tight GJK tolerance (default 1e-6 m)
  fcl::DistanceResultd result;
  fcl::distance(&box, t, &object.bvh(), fcl::Transform3d::Identity(), request, result);
  return result.min_distance;
}

// The nearest points are consistent: on the box, on the reported face, the distance apart.
void expect_consistent(const tw::Mesh& mesh, const Eigen::Vector3d& half, const tw::gripper::Pose& placed,
                       const tw::gripper::BoxNearest& near, int k) {
  ASSERT_GE(near.face, 0) << k;
  const Eigen::Vector3d local = placed.inverse() * near.on_box;
  EXPECT_TRUE(((local.cwiseAbs() - half).array() <= 1e-12).all()) << k << ": " << local.transpose();
  const double off_face = tw::gripper::point_triangle_distance(near.on_object, mesh.vertices.row(mesh.faces(near.face, 0)),
                                                               mesh.vertices.row(mesh.faces(near.face, 1)),
                                                               mesh.vertices.row(mesh.faces(near.face, 2)));
  EXPECT_LT(off_face, 1e-12) << k;
  if (near.distance > 0) EXPECT_NEAR((near.on_box - near.on_object).norm(), near.distance, 1e-12) << k;
}

// Random boxes (sides 2 mm - 4 cm, random orientation) with centres from inside the surface to
// 3 cm outside, and boxes laid flush on random faces (touching, then 0.1 mm in and out).
Counts compare_with_fcl(const tw::MeshPtr& mesh, int poses, unsigned seed) {
  tw::gripper::ObjectCollision object(mesh);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-1, 1), side(0.002, 0.04), unit(0, 1);
  const Eigen::Vector3d centre = object.box().center(), extent = object.box().sizes();
  Counts counts;
  for (int k = 0; k < poses; ++k) {
    const fcl::Boxd box(side(random), side(random), side(random));
    const Eigen::Vector3d half = 0.5 * box.side;
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    double flush = NAN;  // signed gap of a box laid on a face
    if (k % 4 == 3) {
      const int face = static_cast<int>(unit(random) * (mesh->faces.rows() - 1));
      const Eigen::Vector3d a = mesh->vertices.row(mesh->faces(face, 0)), b = mesh->vertices.row(mesh->faces(face, 1)),
                            c = mesh->vertices.row(mesh->faces(face, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      flush = (k / 4) % 3 == 0 ? 0.0 : (k / 4) % 3 == 1 ? 1e-4 : -1e-4;
      placed.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
      placed.translation() = (a + b + c) / 3 + (half.z() + flush) * n;
    } else {
      placed.translation() = centre + 0.5 * extent.cwiseProduct(Eigen::Vector3d(u(random), u(random), u(random))) * 1.2;
    }
    const tw::gripper::BoxNearest ours = object.faces().box_distance(half, placed);
    bool collides = false;
    const double theirs = fcl_distance(object, box, placed, collides);
    expect_consistent(*mesh, half, placed, ours, k);
    if (flush == 0.0) {  // touching: both at zero within rounding
      ++counts.touching;
      EXPECT_LT(ours.distance, 1e-12) << k;
      EXPECT_LT(theirs, 1e-9) << k;  // FCL: -1 when it sees them collide
      continue;
    }
    EXPECT_EQ(ours.distance == 0, collides) << k << ": ours " << ours.distance << ", FCL " << theirs;
    if (collides) {
      ++counts.overlapping;
      EXPECT_LE(theirs, 0) << k;
    } else {
      ++counts.clear;
      EXPECT_NEAR(ours.distance, theirs, 1e-9 * theirs + 1e-12) << k;
    }
  }
  return counts;
}

}  // namespace

// 4000 poses about a built-in capped cylinder (r 4 cm, h 12 cm, 48 x 12).
TEST(InternalBoxDistance, MatchesFclOnACappedCylinder) {
  const auto mesh = tw::capped_cylinder(0.04, 0.12, 48, 12, "<capped cylinder>");
  const Counts counts = compare_with_fcl(mesh, 4000, 11);
  std::printf("clear %d, overlapping %d, touching %d\n", counts.clear, counts.overlapping, counts.touching);
  EXPECT_GT(counts.clear, 1000);
  EXPECT_GT(counts.overlapping, 500);
  EXPECT_GT(counts.touching, 200);
}

// 2000 poses about the YCB bleach bottle as scanned (no remeshing).
TEST(InternalBoxDistance, MatchesFclOnTheBleachBottle) {
  TW_REQUIRE_ASSETS();
  const auto mesh = bleach_bottle();
  const Counts counts = compare_with_fcl(mesh, 2000, 12);
  std::printf("%lld faces: clear %d, overlapping %d, touching %d\n", static_cast<long long>(mesh->faces.rows()),
              counts.clear, counts.overlapping, counts.touching);
  EXPECT_GT(counts.clear, 500);
  EXPECT_GT(counts.overlapping, 200);
  EXPECT_GT(counts.touching, 100);
}

// A box and a single triangle at known gaps: a face 1 cm above, an edge crossing it, a corner into it.
TEST(InternalBoxDistance, BoxTriangleAtKnownGaps) {
  const Eigen::Vector3d half(0.01, 0.02, 0.03);
  const Eigen::Vector3d a(-1, -1, 0.04), b(1, -1, 0.04), c(0, 1, 0.04);  // the plane z = 0.04, over the box
  EXPECT_NEAR(tw::gripper::box_triangle_distance(half, a, b, c).distance, 0.01, 1e-15);
  const Eigen::Vector3d shift(0, 0, -0.0105);
  EXPECT_EQ(tw::gripper::box_triangle_distance(half, a + shift, b + shift, c + shift).distance, 0);
  // A sliver beside the x face, edge parallel to the box's z edges: 5 mm off the x = 0.01 face's edge.
  const Eigen::Vector3d p(0.015, 0.025, -0.1), q(0.015, 0.025, 0.1), r(0.5, 0.5, 0);
  EXPECT_NEAR(tw::gripper::box_triangle_distance(half, p, q, r).distance, std::hypot(0.005, 0.005), 1e-15);
}

namespace {

// The exact distance of a box and a disjoint triangle by every feature pair, nothing skipped:
// triangle corners against the box, box corners against the triangle, box edges against triangle edges.
double every_feature_pair(const Eigen::Vector3d& half, const Eigen::Vector3d v[3]) {
  double best = INFINITY;
  auto box_point = [&](const Eigen::Vector3d& p) { return (p.cwiseAbs() - half).cwiseMax(0.0).norm(); };
  for (int k = 0; k < 3; ++k) best = std::min(best, box_point(v[k]));
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k)
    corners.emplace_back(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
  for (const auto& c : corners) best = std::min(best, tw::gripper::point_triangle_distance(c, v[0], v[1], v[2]));
  // Segment-segment distance by a fine search on one parameter, exact on the other (convex in both).
  auto segments = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r, const Eigen::Vector3d& s) {
    auto at = [&](double t) {
      const Eigen::Vector3d x = p + t * (q - p), d = s - r;
      const double u = std::clamp((x - r).dot(d) / d.squaredNorm(), 0.0, 1.0);
      return (x - r - u * d).norm();
    };
    double lo = 0, hi = 1;  // golden-section search of the convex at(t)
    for (int i = 0; i < 200; ++i) {
      const double m1 = lo + (hi - lo) * 0.381966, m2 = hi - (hi - lo) * 0.381966;
      if (at(m1) < at(m2)) hi = m2; else lo = m1;
    }
    return std::min({at(0), at(1), at(0.5 * (lo + hi))});
  };
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      if (__builtin_popcount(a ^ b) != 1) continue;  // a box edge joins corners differing in one axis
      for (int e = 0; e < 3; ++e) best = std::min(best, segments(corners[a], corners[b], v[e], v[(e + 1) % 3]));
    }
  return best;
}

}  // namespace

// The box-triangle distance with its pruning (separating axes before the feature pairs, pairs
// skipped by their boxes' gap) against every feature pair measured (1e-12 m) and against a dense
// sampling of the triangle (never nearer than ours by more than 1e-15 m): 20000 random boxes and
// triangles, clear and overlapping; a `beyond` below the distance yields at least `beyond`.
TEST(InternalBoxDistance, BoxTriangleMatchesEveryFeaturePairAndADenseSampling) {
  std::mt19937 random(21);
  std::uniform_real_distribution<double> u(-1, 1), side(0.001, 0.02), size(0.001, 0.05);
  int clear = 0, overlapping = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d half(side(random), side(random), side(random));
    const Eigen::Vector3d at = 1.5 * half.norm() * Eigen::Vector3d(u(random), u(random), u(random));
    const double s = size(random);
    const Eigen::Vector3d v[3] = {at + s * Eigen::Vector3d(u(random), u(random), u(random)),
                                  at + s * Eigen::Vector3d(u(random), u(random), u(random)),
                                  at + s * Eigen::Vector3d(u(random), u(random), u(random))};
    const auto ours = tw::gripper::box_triangle_distance(half, v[0], v[1], v[2]);
    double dense = INFINITY;
    for (int i = 0; i <= 60; ++i)
      for (int j = 0; i + j <= 60; ++j) {
        const Eigen::Vector3d p = v[0] + (i / 60.0) * (v[1] - v[0]) + (j / 60.0) * (v[2] - v[0]);
        dense = std::min(dense, (p.cwiseAbs() - half).cwiseMax(0.0).norm());
      }
    EXPECT_LE(ours.distance, dense + 1e-15) << k;
    if (ours.distance == 0) {
      ++overlapping;
      continue;
    }
    ++clear;
    EXPECT_NEAR(ours.distance, every_feature_pair(half, v), 1e-12) << k;
    EXPECT_NEAR((ours.on_box - ours.on_object).norm(), ours.distance, 1e-12) << k;
    const auto pruned = tw::gripper::box_triangle_distance(half, v[0], v[1], v[2], 0.5 * ours.distance);
    EXPECT_GE(pruned.distance, 0.5 * ours.distance) << k;
    EXPECT_EQ(tw::gripper::box_triangle_distance(half, v[0], v[1], v[2], 2 * ours.distance).distance, ours.distance) << k;
  }
  std::printf("clear %d, overlapping %d\n", clear, overlapping);
  EXPECT_GT(clear, 5000);
  EXPECT_GT(overlapping, 1000);
}

// The grid search seeded with a hint face (the nearest one, a random one, a far one, none, an
// invalid index) returns the same distance as without (1e-15 m), and the same face when the
// nearest is unique: 3000 random boxes about a built-in capped cylinder.
TEST(InternalBoxDistance, SeededGridSearchReturnsTheSameDistance) {
  const auto mesh = tw::capped_cylinder(0.04, 0.12, 48, 12, "<capped cylinder>");
  tw::gripper::ObjectCollision object(mesh);
  std::mt19937 random(22);
  std::uniform_real_distribution<double> u(-1, 1), side(0.002, 0.015);
  const Eigen::Vector3d centre = object.box().center(), extent = object.box().sizes();
  const int faces = static_cast<int>(mesh->faces.rows());
  int clear = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d half(side(random), side(random), side(random));
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    placed.translation() = centre + 0.8 * extent.cwiseProduct(Eigen::Vector3d(u(random), u(random), u(random)));
    const auto plain = object.faces().box_distance(half, placed);
    clear += plain.distance > 0;
    const int random_face = static_cast<int>((u(random) + 1) * 0.5 * (faces - 1));
    for (int hint : {plain.face, random_face, 0, faces - 1, -1, faces + 7}) {
      const auto seeded = object.faces().box_distance(half, placed, hint);
      EXPECT_NEAR(seeded.distance, plain.distance, 1e-15) << k << " hint " << hint;
      if (plain.distance > 0 && hint == plain.face) EXPECT_EQ(seeded.face, plain.face) << k;
    }
  }
  EXPECT_GT(clear, 1000);
}

namespace {

// The grid search against every face measured (box_triangle_distance, nothing skipped by a bound
// of the search): the same distance (1e-15 m), and the same face when the nearest one is unique
// (the second nearest 1e-12 m farther). Boxes of sides 1 mm - 4 cm at random orientations, their
// centres from inside to 2 cm outside the surface, a hint face that is random, the true nearest
// or none. Returns how many were clear.
int compare_with_every_face(const tw::MeshPtr& mesh, int poses, unsigned seed) {
  tw::gripper::ObjectCollision object(mesh);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-1, 1), side(0.001, 0.04);
  const Eigen::Vector3d centre = object.box().center(), extent = object.box().sizes();
  const int faces = static_cast<int>(mesh->faces.rows());
  int clear = 0;
  for (int k = 0; k < poses; ++k) {
    const Eigen::Vector3d half = 0.5 * Eigen::Vector3d(side(random), side(random), side(random));
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    placed.translation() = centre + 0.5 * extent.cwiseProduct(Eigen::Vector3d(u(random), u(random), u(random))) * 1.15;
    const tw::gripper::Pose to_box = placed.inverse();
    double nearest = INFINITY, second = INFINITY;
    int nearest_face = -1;
    for (int f = 0; f < faces; ++f) {
      const Eigen::Vector3d a = to_box * Eigen::Vector3d(mesh->vertices.row(mesh->faces(f, 0))),
                            b = to_box * Eigen::Vector3d(mesh->vertices.row(mesh->faces(f, 1))),
                            c = to_box * Eigen::Vector3d(mesh->vertices.row(mesh->faces(f, 2)));
      const double d = tw::gripper::box_triangle_distance(half, a, b, c).distance;
      if (d < nearest) second = nearest, nearest = d, nearest_face = f;
      else if (d < second) second = d;
    }
    const int hint = k % 3 == 0 ? -1 : k % 3 == 1 ? static_cast<int>((u(random) + 1) * 0.5 * (faces - 1)) : nearest_face;
    const tw::gripper::BoxNearest ours = object.faces().box_distance(half, placed, hint);
    EXPECT_NEAR(ours.distance, nearest, 1e-15) << k;
    if (nearest > 0 && second > nearest + 1e-12) EXPECT_EQ(ours.face, nearest_face) << k;
    clear += nearest > 0;
  }
  return clear;
}

}  // namespace

// 1500 poses about a built-in capped cylinder (48 x 12, many faces tied by symmetry).
TEST(InternalBoxDistance, GridSearchMatchesEveryFaceOnACappedCylinder) {
  const auto mesh = tw::capped_cylinder(0.04, 0.12, 48, 12, "<capped cylinder>");
  const int clear = compare_with_every_face(mesh, 1500, 23);
  std::printf("clear %d of 1500\n", clear);
  EXPECT_GT(clear, 250);
  EXPECT_LT(clear, 1250);
}

// 600 poses about the YCB bleach bottle as scanned (4830 faces).
TEST(InternalBoxDistance, GridSearchMatchesEveryFaceOnTheBleachBottle) {
  TW_REQUIRE_ASSETS();
  const auto mesh = bleach_bottle();
  const int clear = compare_with_every_face(mesh, 600, 24);
  std::printf("clear %d of 600\n", clear);
  EXPECT_GT(clear, 200);
  EXPECT_LT(clear, 550);
}
