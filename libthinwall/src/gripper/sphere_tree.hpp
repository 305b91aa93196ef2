// A bounding-sphere tree over the surface samples of a gripper element (issue 12, speed): lower
// bounds of the element's distance to an object by branch and bound on the object's distance
// field, refining only the spheres that hold the bound down.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "gripper/distance_field.hpp"

namespace tw::gripper {

// Binary tree of spheres over sample points: a leaf is one sample with the sample radius (every
// surface point lies within it of a sample), an inner sphere holds its children's spheres, so any
// cut through the tree covers the whole surface.
class SphereTree {
 public:
  SphereTree() = default;
  // Tree over samples (element frame), each standing for the surface within sample_radius of it.
  SphereTree(std::vector<Eigen::Vector3d> samples, double sample_radius);
  // A value <= the distance from the surface, placed by `placed`, to the field's object: the least
  // field bound over a cut, refined at its least sphere until that exceeds `enough`, is a leaf, or
  // cannot reach `enough` even at the leaves. -infinity for an empty tree.
  double lower_bound(const DistanceField& field, const Eigen::Isometry3d& placed, double enough) const;
  size_t leaf_count() const { return (nodes_.size() + 1) / 2; }
  double leaf_radius() const { return leaf_radius_; }

 private:
  struct Node {
    Eigen::Vector3d centre;
    double radius;
    int32_t right;  // its children: the next node and this one; -1: a leaf
  };
  // Lays out the subtree over samples [begin, end) at nodes_[at]: its left subtree next, then its right.
  void build(std::vector<Eigen::Vector3d>& samples, size_t begin, size_t end, size_t at);
  std::vector<Node> nodes_;  // nodes_[0]: the root
  double leaf_radius_ = 0;
};

}  // namespace tw::gripper
