// The Ferrari-Canny grasp quality epsilon (issue 12), as GraspIt reports it: the radius of the
// largest origin-centred ball inside the convex hull of the contacts' friction-cone wrenches
// (qhull), 0 when the origin is not strictly inside (the grasp cannot resist some wrench).
#pragma once
#include <vector>

#include <Eigen/Core>

namespace tw::grasp {

// How the contact wrenches are formed.
struct WrenchSpace {
  double friction = 0.5;                          // Coulomb coefficient mu (0: frictionless)
  int edges = 8;                                  // edges of each linearised friction cone
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // torque origin (the object's centroid)
  double torque_scale = 1;                        // torques divided by this length (m)
};

// The primitive wrenches (6 x (k * edges), or 6 x k without friction) of contacts at points with
// outward unit normals: forces n_in + mu (cos a t1 + sin a t2), a = 2 pi e / edges, where n_in is
// the inward normal and t1 the unit part of (point - centre) orthogonal to it (when that part
// vanishes: of the next contact's normal; then any), t2 = n_in x t1; torques (point - centre) x
// force / scale.
Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Eigen::Vector3d>& points,
                                                          const std::vector<Eigen::Vector3d>& normals,
                                                          const WrenchSpace& space);

// True when the wrenches' forces positively span space (no plane through the origin has them all on
// one side): a force-closed grasp needs it.
bool forces_span_space(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches);

// Epsilon of those contacts; 0 when the wrenches span fewer than six dimensions or the origin is
// not strictly inside their hull.
double ferrari_canny(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                     const WrenchSpace& space);

}  // namespace tw::grasp
