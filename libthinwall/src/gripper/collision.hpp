// FCL collision geometry of a gripper and of an object mesh; collision and distance queries of
// the gripper at any opening, including a gripper part lying wholly inside a closed object.
#pragma once
#include <memory>
#include <mutex>
#include <vector>

#include <fcl/fcl.h>

#include "gripper/box_distance.hpp"
#include "gripper/distance_field.hpp"
#include "gripper/parallel_jaw.hpp"
#include "gripper/sphere_tree.hpp"
#include "mesh/mesh.hpp"

namespace tw::gripper {

// One geometry element of a gripper link as FCL sees it.
struct CollisionElement {
  int link = -1;
  Pose origin = Pose::Identity();                   // element frame in the link frame
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere, element frame
  double radius = 0;
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();  // a point on its surface, element frame
  std::shared_ptr<const Vertices> points;                   // its surface vertices, element frame
  // A convex mesh element: its distinct vertices relative to centre (else null) and its box's half
  // extents.
  std::shared_ptr<const std::vector<Eigen::Vector3d>> hull;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  // Surface samples (element frame) in a sphere tree: every surface point lies within its leaves.
  SphereTree samples;
};

// FCL objects (OBBRSS BVHs for meshes, primitives as themselves) of every non-ignored link.
struct GripperCollision {
  explicit GripperCollision(const Model& model);
  std::vector<CollisionElement> elements;
};

// An object mesh for collision: its OBBRSS BVH, its faces in a uniform grid (exact box distances)
// and an exact inside test (vertical-ray parity over triangles binned in a 2D grid).
class ObjectCollision {
 public:
  explicit ObjectCollision(MeshPtr mesh);
  // True when p lies inside the closed surface (odd number of crossings above p).
  bool inside(const Eigen::Vector3d& p) const;
  const Mesh& mesh() const { return *mesh_; }
  const fcl::BVHModel<fcl::OBBRSSd>& bvh() const { return *bvh_; }
  const Eigen::AlignedBox3d& box() const { return box_; }
  // Its faces binned for exact box distances.
  const FaceGrid& faces() const { return *faces_; }
  // Lower bounds of the distance to the surface (built on first use, 2 mm grid).
  const DistanceField& field() const;

 private:
  MeshPtr mesh_;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_;
  std::unique_ptr<FaceGrid> faces_;
  Eigen::AlignedBox3d box_;
  int bins_ = 1;
  Eigen::Vector2d bin_origin_, bin_size_;
  std::vector<int32_t> bin_offsets_, bin_faces_;  // CSR: faces whose xy bounding box meets each bin
  mutable std::once_flag field_once_;
  mutable std::unique_ptr<DistanceField> field_;
};

using ObjectCollisionPtr = std::shared_ptr<const ObjectCollision>;

// The collision object of a mesh, cached for the few meshes used last.
ObjectCollisionPtr object_collision(const MeshPtr& mesh);

// What a collision query found.
struct CollisionHit {
  bool collides = false;
  int link = -1;        // a link in collision (or inside the object)
  bool inside = false;  // the link lies wholly inside the object
};

// Whether the gripper, its links at link_poses (root frame) and its root at root (object frame),
// touches or lies inside the object. links (optional) restricts the query to those links.
CollisionHit collides(const GripperCollision& gripper, const ObjectCollision& object, const Pose& root,
                      const std::vector<Pose>& link_poses, const std::vector<bool>* links = nullptr);

// Lowest height along the unit vector up of any gripper surface vertex (root at root, object frame);
// links (optional) restricts it to those links.
double lowest_point(const GripperCollision& gripper, const Pose& root, const std::vector<Pose>& link_poses,
                    const Eigen::Vector3d& up, const std::vector<bool>* links = nullptr);

// Distance between one element placed at `placed` (object frame) and the object (<= 0 when they
// overlap), with the nearest points and the object face holding its nearest point: exact for a
// box by the object's face grid (0 on overlap; a hint face, the nearest of a query nearby, speeds
// it up), for a convex mesh element (hull set) by GJK per face in the same grid search, by FCL
// for any other shape.
double element_distance(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                        Eigen::Vector3d* on_element, Eigen::Vector3d* on_object, int* object_face, int hint = -1);

// element_distance by FCL for every shape.
double fcl_element_distance(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                            Eigen::Vector3d* on_element, Eigen::Vector3d* on_object, int* object_face);

// A lower bound of element_distance from the object's distance field (no FCL query): the field's
// bound over the element's bounding sphere, then over its sphere tree refined towards enough.
double element_lower_bound(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                           double enough);

// Smallest distance between the gripper and the object (0 when they collide; FCL's distances), with the link and
// the nearest points (object frame) and the object face holding the nearest point when asked.
double distance(const GripperCollision& gripper, const ObjectCollision& object, const Pose& root,
                const std::vector<Pose>& link_poses, const std::vector<bool>* links = nullptr, int* link = nullptr,
                Eigen::Vector3d* on_gripper = nullptr, Eigen::Vector3d* on_object = nullptr,
                int* object_face = nullptr);

}  // namespace tw::gripper
