// Isotropic remeshing (CGAL Polygon Mesh Processing) with feature-edge protection.
#pragma once
#include "mesh/mesh.hpp"

namespace tw {

// Most remeshing iterations accepted (CGAL converges in a handful; more only costs time).
constexpr int kMaxRemeshIterations = 100;

// Remeshes in place to edges of about target_edge metres; edges whose dihedral angle exceeds
// feature_angle_deg and boundary edges are kept as features. Throws tw::Error(Status::mesh) when
// the input cannot be remeshed (names the reason).
void remesh_isotropic(Vertices& vertices, Faces& faces, double target_edge, int iterations,
                      double feature_angle_deg);

}  // namespace tw
