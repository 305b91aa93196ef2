// The object inside test (vertical-ray parity over binned triangles) against the analytic
// inside of a sphere and a torus-free closed box, and FCL collision of primitives at known gaps.
#include <cmath>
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
  tw::gripper::Model model;
  tw::gripper::Link link;
  link.name = "box";
  tw::gripper::Geometry g;
  g.shape = tw::gripper::Shape::Box;
  g.size = Eigen::Vector3d(0.02, 0.02, 0.02);
  auto v = std::make_shared<tw::Vertices>(8, 3);
  for (int i = 0; i < 8; ++i) v->row(i) << (i & 1 ? 0.01 : -0.01), (i & 2 ? 0.01 : -0.01), (i & 4 ? 0.01 : -0.01);
  g.vertices = v;
  g.faces = std::make_shared<tw::Faces>(0, 3);
  link.geometry.push_back(g);
  model.links.push_back(link);
  tw::gripper::GripperCollision gripper(model);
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
