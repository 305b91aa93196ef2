// Finger geometry for deriving the parallel-jaw view: a link's triangles in the root frame, their
// centroid, axis snapping, and the contact face of a finger (the innermost sizeable surface).
#pragma once
#include <vector>

#include "gripper/parallel_jaw.hpp"

namespace tw::gripper {

// One triangle of the gripper's surface in the root frame.
struct Triangle {
  int link;
  Eigen::Vector3d a, b, c, normal;
  double area;
};

// Snaps a unit vector to the nearest coordinate axis when within 5 degrees of it.
Eigen::Vector3d snap(Eigen::Vector3d v);

// The non-degenerate triangles of a link's geometry at the given link poses.
std::vector<Triangle> triangles(const Model& model, const std::vector<Pose>& poses, int link);

// Area-weighted centroid of triangles in the root frame (zero, and *area 0, when there are none).
Eigen::Vector3d centroid(const std::vector<Triangle>& tris, double* area = nullptr);

// The contact face of one finger among `links` at the closed pose `poses_closed`: the innermost
// band (0.5 mm deep) of surface facing `inward` holding at least 10 mm^2, on the link holding most
// of it; its height axis follows `approach`. Throws TW_ERR_PARSE naming `finger` (1 or 2) when no
// surface faces the other finger.
PadFace derive_pad_face(const Model& model, const std::vector<Pose>& poses_closed, const std::vector<int>& links,
                        const Eigen::Vector3d& inward, const Eigen::Vector3d& approach, int finger);

}  // namespace tw::gripper
