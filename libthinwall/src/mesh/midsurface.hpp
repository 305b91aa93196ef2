// The mid-surface of a solid-walled mesh: a single-layer shell halfway between the faces of its
// wall, remeshed for the finite element model, with a map from every vertex of the mesh to it.
#pragma once
#include <cstdint>
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/walls.hpp"

namespace tw {

// Settings of the mid-surface.
struct MidSurfaceSettings {
  double target_edge = 0;     // remeshing target (metres); 0 = the mesh's mean edge
  int remesh_iterations = 3;
  double feature_angle_deg = 60;
};

// A mid-surface and the way back to the mesh it came from.
struct MidSurface {
  MeshPtr mesh;                      // the remeshed single layer; its rim is a free boundary
  std::vector<double> thickness;     // per mid-surface vertex: the measured wall (metres)
  std::vector<int32_t> triangle;     // per original vertex: the mid-surface triangle beneath it
  std::vector<double> barycentric;   // per original vertex: 3 barycentric coordinates in it
  std::vector<double> point;         // per original vertex: the mid-surface point (x 3)
  std::vector<int32_t> wall_class;   // the analysis's classes; outer faces left off become solid
};

// Builds the mid-surface from the outer-face triangles, each vertex moved halfway to the opposite
// face (the largest connected piece; lips are left off so the rim is a free boundary, the base
// becomes a disc), remeshes it and maps every vertex of mesh onto it (CGAL AABB trees): outer and
// inner vertices through their wall midpoint, the others by their closest point. Throws
// TW_ERR_MESH naming the share of the surface when the mesh has no solid wall to build from.
MidSurface build_midsurface(const Mesh& mesh, const WallAnalysis& walls, const MidSurfaceSettings& settings);

}  // namespace tw
