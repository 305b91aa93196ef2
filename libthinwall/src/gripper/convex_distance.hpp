// Exact distance between a convex gripper element (the hull of its vertices) and a triangle by
// GJK (issue 12, speed): the closing asks FaceGrid::convex_distance instead of FCL's mesh-mesh
// distance for convex mesh elements.
#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "gripper/box_distance.hpp"
#include "mesh/mesh.hpp"

namespace tw::gripper {

// True when the closed mesh (v, f) bounds a convex solid: every vertex lies on the inner side of
// every face's plane (to 1e-9 of its size).
bool is_convex(const Vertices& v, const Faces& f);

// Exact distance (to 1e-12 relative) between the hull of `points` and the triangle (a, b, c), all
// in one frame; nearest points (on_box: on the hull) in that frame, 0 on overlap. A distance at or
// beyond `beyond` only says the distance is at least that much.
BoxNearest hull_triangle_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c, double beyond = INFINITY);

}  // namespace tw::gripper
