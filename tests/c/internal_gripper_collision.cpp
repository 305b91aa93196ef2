// The object inside test (vertical-ray parity over binned triangles) against the analytic
// inside of a sphere and a torus-free closed box, FCL collision of primitives at known gaps, and the
// distance field's lower bounds against exact distances.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "gripper/collision.hpp"
#include "mesh/primitives.hpp"

namespace {

// A closed lat-long sphere of radius r (rings x sectors), outward faces.
tw::MeshPtr sphere(double r, int rings, int sectors) {
  auto mesh = std::make_shared<tw::Mesh>();
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  tw::append_sphere(r, rings, sectors, v, f);
  mesh->vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) mesh->vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  mesh->faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) mesh->faces.row(static_cast<Eigen::Index>(i)) = f[i].transpose().cast<int32_t>();
  mesh->source = "<sphere>";
  return mesh;
}

// A one-link gripper: a box of the given size centred on the link frame, its 8 corners and, when
// asked, its 12 outward triangles.
tw::gripper::Model box_model(const Eigen::Vector3d& size, bool with_faces) {
  tw::gripper::Geometry g;
  g.shape = tw::gripper::Shape::Box;
  g.size = size;
  auto v = std::make_shared<tw::Vertices>(8, 3);
  for (int i = 0; i < 8; ++i)
    v->row(i) << (i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z();
  auto f = std::make_shared<tw::Faces>(with_faces ? 12 : 0, 3);
  if (with_faces) *f << 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5;
  g.vertices = v;
  g.faces = f;
  tw::gripper::Link link;
  link.name = "box";
  link.geometry.push_back(g);
  tw::gripper::Model model;
  model.links.push_back(link);
  return model;
}

}  // namespace

// Points farther than the chord error (r (1 - cos(pi / rings)) ~ 0.8 %) from the sphere of r = 0.1
// are classified as |p| < r; 2000 random points in the bounding cube, none may be wrong.
TEST(InternalGripperCollision, InsideTestMatchesTheSphere) {
  const double r = 0.1;
  tw::gripper::ObjectCollision object(sphere(r, 24, 48));
  std::mt19937 random(5);
  std::uniform_real_distribution<double> u(-1.05 * r, 1.05 * r);
  int tested = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(u(random), u(random), u(random));
    if (std::fabs(p.norm() - r) < 0.012 * r) continue;
    ++tested;
    EXPECT_EQ(object.inside(p), p.norm() < r) << p.transpose() << " |p| = " << p.norm();
  }
  EXPECT_GT(tested, 1900);
}

// A box gripper element 5 mm from the sphere does not collide; 1 mm into it, it does; wholly
// inside, it collides by the inside test; the distance query gives the 5 mm gap (chord error
// of the 48-sector sphere: within 0.3 mm).
TEST(InternalGripperCollision, BoxElementGapOverlapAndContainment) {
  tw::gripper::GripperCollision gripper(box_model(Eigen::Vector3d(0.02, 0.02, 0.02), false));
  tw::gripper::ObjectCollision object(sphere(0.1, 24, 48));
  const std::vector<tw::gripper::Pose> links = {tw::gripper::Pose::Identity()};
  tw::gripper::Pose root = tw::gripper::Pose::Identity();
  root.translation() = Eigen::Vector3d(0, 0, 0.1 + 0.005 + 0.01);
  EXPECT_FALSE(tw::gripper::collides(gripper, object, root, links).collides);
  EXPECT_NEAR(tw::gripper::distance(gripper, object, root, links), 0.005, 3e-4);
  root.translation() = Eigen::Vector3d(0, 0, 0.1 - 0.001 + 0.01);
  EXPECT_TRUE(tw::gripper::collides(gripper, object, root, links).collides);
  root.translation() = Eigen::Vector3d(0.01, -0.02, 0.0);
  const auto hit = tw::gripper::collides(gripper, object, root, links);
  EXPECT_TRUE(hit.collides);
  EXPECT_TRUE(hit.inside);
}

// The distance field's bounds (issue 12, speed) never exceed the exact distance: at 3000 random
// points around a sphere against the brute-force least point-triangle distance, and for a box
// element at 500 random poses against FCL's distance (tolerance 1e-9 m for both). The bounds are
// useful too: beyond 2 cm they average more than 0.72 of the distance (a Euclidean transform gives
// 0.79 here, the chessboard one it replaced 0.62).
TEST(InternalGripperCollision, DistanceFieldBoundsNeverExceedTheExactDistance) {
  const auto mesh = sphere(0.05, 12, 24);
  tw::gripper::ObjectCollision object(mesh);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  double far_ratio = 0;
  int far = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d p(u(random), u(random), u(random));
    double exact = INFINITY;
    for (Eigen::Index t = 0; t < mesh->faces.rows(); ++t)
      exact = std::min(exact, tw::gripper::point_triangle_distance(p, mesh->vertices.row(mesh->faces(t, 0)),
                                                                   mesh->vertices.row(mesh->faces(t, 1)),
                                                                   mesh->vertices.row(mesh->faces(t, 2))));
    const double bound = object.field().lower_bound(p);
    ASSERT_LE(bound, exact + 1e-9) << p.transpose();
    if (exact > 0.02) far_ratio += bound / exact, ++far;
  }
  ASSERT_GT(far, 100);
  EXPECT_GT(far_ratio / far, 0.72) << "mean bound / distance beyond 2 cm";
  tw::gripper::GripperCollision gripper(box_model(Eigen::Vector3d(0.03, 0.01, 0.02), true));
  const auto& element = gripper.elements.front();
  int measured = 0;
  for (int k = 0; k < 500; ++k) {
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    const Eigen::Vector3d direction = Eigen::Vector3d(u(random), u(random), u(random)).normalized();
    placed.translation() = (0.05 + 0.03 * (k % 50) / 50.0 + 0.012) * direction;
    const double exact = tw::gripper::element_distance(element, object, placed, nullptr, nullptr, nullptr);
    if (exact <= 0) continue;
    ++measured;
    for (double enough : {0.0005, 0.002, 0.01})
      ASSERT_LE(tw::gripper::element_lower_bound(element, object, placed, enough), exact + 1e-9) << k;
  }
  EXPECT_GT(measured, 300);
}

// The sphere tree's bounds (issue 12, speed) are tight enough to spare exact distances: a box
// element 20-40 mm from a sphere is certified beyond 16 mm at 85 % of the poses or
// more (230 of 254 here; 72 on the chessboard field before), its bounding sphere alone at fewer;
// every bound stays below the exact distance (tolerance 1e-9 m).
TEST(InternalGripperCollision, SphereTreeCertifiesElementsBeyondTheNearField) {
  tw::gripper::ObjectCollision object(sphere(0.05, 12, 24));
  tw::gripper::GripperCollision gripper(box_model(Eigen::Vector3d(0.03, 0.01, 0.02), true));
  const auto& element = gripper.elements.front();
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double enough = 0.016;
  int poses = 0, certified = 0, by_sphere = 0;
  for (int k = 0; k < 400; ++k) {
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    const Eigen::Vector3d direction = Eigen::Vector3d(u(random), u(random), u(random)).normalized();
    placed.translation() = (0.05 + 0.03 + 0.03 * (k % 40) / 40.0) * direction;
    const double exact = tw::gripper::element_distance(element, object, placed, nullptr, nullptr, nullptr);
    if (exact < 0.02 || exact > 0.04) continue;
    ++poses;
    const double bound = tw::gripper::element_lower_bound(element, object, placed, enough);
    ASSERT_LE(bound, exact + 1e-9) << k;
    certified += bound > enough;
    by_sphere += object.field().lower_bound(placed * element.centre) - element.radius > enough;
  }
  ASSERT_GT(poses, 100);
  std::printf("of %d poses 20-40 mm away, %d certified beyond %.0f mm by the tree, %d by the bounding sphere\n", poses,
              certified, 1e3 * enough, by_sphere);
  EXPECT_GE(certified, 0.85 * poses);
  EXPECT_LT(by_sphere, certified);
}
