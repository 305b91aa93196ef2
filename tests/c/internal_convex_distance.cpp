// The exact convex-element-to-mesh distance of the closing (issue 12, speed: GJK per face inside
// the face grid's search) against FCL's mesh-mesh distance: random poses of a convex prism near a
// built-in capped cylinder. Tolerance: 1e-9 m on the distance when FCL sees them clear, overlap
// (distance 0) when FCL sees them collide; nearest points as far apart as the distance (1e-12 m).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gripper/collision.hpp"
#include "gripper/convex_distance.hpp"
#include "mesh/primitives.hpp"

namespace {

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh(const tw::Mesh& mesh) {
  std::vector<fcl::Vector3d> points;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) points.push_back(mesh.vertices.row(i).transpose());
  std::vector<fcl::Triangle> triangles;
  for (Eigen::Index i = 0; i < mesh.faces.rows(); ++i) triangles.emplace_back(mesh.faces(i, 0), mesh.faces(i, 1), mesh.faces(i, 2));
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  return model;
}

}  // namespace

TEST(GripperConvexDistance, ACappedCylinderIsConvexAndADentedOneIsNot) {
  const auto prism = tw::capped_cylinder(0.01, 0.03, 16, 1, "<prism>");
  EXPECT_TRUE(tw::gripper::is_convex(prism->vertices, prism->faces));
  tw::Vertices dented = prism->vertices;
  dented.row(0) *= 0.5;  // a side vertex pulled halfway in towards the axis
  EXPECT_FALSE(tw::gripper::is_convex(dented, prism->faces));
}

TEST(GripperConvexDistance, MatchesFclMeshMeshDistanceTo1e9) {
  const auto object_mesh = tw::capped_cylinder(0.04, 0.12, 48, 12, "<capped cylinder>");
  const auto element = tw::capped_cylinder(0.01, 0.03, 16, 1, "<prism>");
  ASSERT_TRUE(tw::gripper::is_convex(element->vertices, element->faces));
  tw::gripper::ObjectCollision object(object_mesh);
  const auto element_bvh = bvh(*element);
  const Eigen::Vector3d lo = element->vertices.colwise().minCoeff(), hi = element->vertices.colwise().maxCoeff();
  const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  std::vector<Eigen::Vector3d> hull;
  for (Eigen::Index i = 0; i < element->vertices.rows(); ++i) hull.push_back(element->vertices.row(i).transpose() - centre);
  std::mt19937 random(21);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d middle = object.box().center(), extent = object.box().sizes();
  int clear = 0, overlapping = 0;
  for (int k = 0; k < 1500; ++k) {
    tw::gripper::Pose placed = tw::gripper::Pose::Identity();
    placed.linear() = Eigen::Quaterniond(u(random), u(random), u(random), u(random)).normalized().toRotationMatrix();
    placed.translation() = middle + 0.5 * extent.cwiseProduct(Eigen::Vector3d(u(random), u(random), u(random))) * 1.3;
    const auto ours = object.faces().convex_distance(hull, half, placed * Eigen::Translation3d(centre), k % 2 ? k : -1);
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.linear() = placed.linear();
    t.translation() = placed.translation();
    fcl::CollisionRequestd collision_request;
    fcl::CollisionResultd collision_result;
    fcl::collide(element_bvh.get(), t, &object.bvh(), fcl::Transform3d::Identity(), collision_request, collision_result);
    if (collision_result.isCollision()) {
      ++overlapping;
      EXPECT_EQ(ours.distance, 0) << k;
      continue;
    }
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(element_bvh.get(), t, &object.bvh(), fcl::Transform3d::Identity(), request, result);
    ++clear;
    EXPECT_NEAR(ours.distance, result.min_distance, 1e-9) << k;
    EXPECT_NEAR((ours.on_box - ours.on_object).norm(), ours.distance, 1e-12) << k;
    EXPECT_GE(ours.face, 0) << k;
  }
  std::printf("clear %d, overlapping %d\n", clear, overlapping);
  EXPECT_GT(clear, 300);
  EXPECT_GT(overlapping, 100);
}
