// The surface mesh every room works on, and the free functions of the mesh room.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/error.hpp"

namespace tw {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Minimum-angle and aspect-ratio statistics of a triangle mesh.
struct TriangleQuality {
  double min_angle_deg = 0;         // smallest interior angle over all triangles
  double mean_min_angle_deg = 0;    // mean over triangles of each triangle's smallest angle
  double fraction_above_20deg = 0;  // fraction of triangles whose smallest angle is >= 20 degrees
  double max_aspect_ratio = 0;      // longest edge / (2 sqrt(3) inradius); 1 for equilateral
  double mean_aspect_ratio = 0;
  double mean_edge = 0;             // metres
};

// What loading, cleaning and remeshing did (the fields of tw_mesh_report, in its order).
struct MeshReport {
  int32_t input_vertices = 0, input_faces = 0;
  int32_t welded_vertices = 0, degenerate_faces_removed = 0, duplicate_faces_removed = 0, faces_flipped = 0;
  int32_t components = 0, components_removed = 0, faces_in_removed_components = 0;
  int32_t boundary_edges = 0, boundary_loops = 0, nonmanifold_edges = 0, nonmanifold_vertices = 0;
  int32_t watertight = 0;  // 1: closed, manifold, consistently oriented
  int32_t remeshed = 0;    // 1 when remeshing ran
  double target_edge = 0;  // metres, when remeshed
  double extent[3] = {0, 0, 0};  // bounding-box size, metres
  TriangleQuality quality_before;  // of the cleaned input
  TriangleQuality quality_after;   // after remeshing (equal to before when not remeshed)
};

// A cleaned triangle mesh with its derived per-vertex data; immutable once built.
struct Mesh {
  Vertices vertices;      // nv x 3, metres
  Faces faces;            // nf x 3, counter-clockwise seen from outside
  Vertices normals;       // nv x 3 unit outward vertex normals (angle-weighted)
  Eigen::VectorXd areas;  // nv vertex areas (1/3 of incident face areas)
  MeshReport report;      // what loading, cleaning and remeshing did
  std::string hash;       // 16 hex digits over vertices and faces
  std::string source;     // file path or "<arrays>", for messages and provenance

  int32_t vertex_count() const { return static_cast<int32_t>(vertices.rows()); }
  int32_t face_count() const { return static_cast<int32_t>(faces.rows()); }
};

using MeshPtr = std::shared_ptr<const Mesh>;

}  // namespace tw
