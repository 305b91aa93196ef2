// Exact distance between an oriented box and a triangle mesh (issue 12, speed): the mesh's faces
// binned by centroid in a uniform grid, only the faces near the box measured, each by an exact
// box-triangle distance (separating axes for overlap, else the least of the feature pairs). The
// closing asks this instead of FCL for box elements.
#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh.hpp"

namespace tw::gripper {

// Nearest points of a box and a triangle or a mesh.
struct BoxNearest {
  double distance = INFINITY;  // 0 when they touch or overlap
  Eigen::Vector3d on_box = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_object = Eigen::Vector3d::Zero();  // on overlap: the triangle's point nearest the box centre
  int face = -1;
};

// Exact distance between the box |x_i| <= half_i and the triangle (a, b, c), all in the box frame;
// the nearest points in the box frame. A distance at or beyond `beyond` only says the distance is
// at least that much (not exact, its nearest points meaningless).
BoxNearest box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c, double beyond = INFINITY);

// A mesh's faces binned by their centroids in a uniform grid over its box.
class FaceGrid {
 public:
  explicit FaceGrid(const Mesh& mesh);
  // Exact distance between the mesh and the box of half extents `half` centred at the origin of
  // the frame `placed` (box frame to mesh frame); nearest points in the mesh frame. A hint face
  // (say the nearest one of a previous query nearby) is measured first and bounds the search; the
  // distance does not depend on it.
  BoxNearest box_distance(const Eigen::Vector3d& half, const Eigen::Isometry3d& placed, int hint = -1) const;
  // The same for the hull of `points` (box frame) inside that box (half extents `half`), each
  // face measured by GJK (hull_triangle_distance); on_box is on the hull.
  BoxNearest convex_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& half,
                             const Eigen::Isometry3d& placed, int hint = -1) const;

 private:
  // The seeded search of the faces near the box, each measured by measure_triangle(a, b, c,
  // beyond) in the box frame (a template, defined and instantiated in the .cpp: inlined per face).
  template <class MeasureTriangle>
  BoxNearest search(const Eigen::Vector3d& half, const Eigen::Isometry3d& placed, int hint,
                    const MeasureTriangle& measure_triangle) const;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double h_ = 1;
  Eigen::Array3i n_ = Eigen::Array3i::Ones();
  double max_reach_ = 0;                 // the largest centroid-to-corner distance of any face
  std::vector<int32_t> cell_start_;      // CSR over cells (x fastest) into the slots below
  std::vector<int32_t> face_;            // per slot: the mesh face
  std::vector<Eigen::Vector3d> corner_;  // per slot: its three corners
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<double> reach_;  // per slot: its centroid-to-corner distance
  std::vector<int32_t> slot_of_face_;
};

}  // namespace tw::gripper
