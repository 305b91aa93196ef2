// Certified lower bounds of the distance to an object's surface (issue 12, speed): exact
// point-triangle distances on the grid nodes next to the surface, a Euclidean distance transform
// beyond them. Conservative advancement steps on these bounds and measures exactly only near contact.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh.hpp"

namespace tw::gripper {

// Lower bounds of the unsigned distance to a mesh's surface on a regular grid around its box.
class DistanceField {
 public:
  // Grid of the given spacing (m) over the mesh's box grown by padding (m).
  DistanceField(const Mesh& mesh, double spacing, double padding);
  // A value <= the distance from p to the surface (0 when nothing better is known).
  double lower_bound(const Eigen::Vector3d& p) const;

 private:
  Eigen::AlignedBox3d box_;  // the mesh's bounding box
  Eigen::Vector3d origin_;
  double h_ = 0;
  Eigen::Array3i n_ = Eigen::Array3i::Zero();
  std::vector<float> bound_;  // per node, x fastest, rounded down
};

// The point of the triangle (a, b, c) nearest p (by Voronoi regions, Ericson 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

// Distance from p to the triangle (a, b, c).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c);

}  // namespace tw::gripper
