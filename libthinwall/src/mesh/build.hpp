// Building a Mesh: loading files (assimp), cleaning, derived per-vertex data, quality statistics.
#pragma once
#include <string>

#include "mesh/mesh.hpp"

namespace tw {

// How a mesh is cleaned and remeshed (defaults of tw_mesh_options; capi checks the values).
struct MeshOptions {
  double scale = 1;                // coordinates are multiplied by this (read_mesh_file, tw_mesh_create)
  int clean = 1;                   // master switch for the cleaning steps below
  int weld = 1;                    // weld vertices closer than weld_tolerance
  double weld_tolerance = 0;       // metres after scaling; 0 = 1e-6 x bounding-box diagonal
  int drop_degenerate = 1;         // drop zero-area faces and faces with a repeated vertex
  int drop_duplicate_faces = 1;    // drop faces with the same vertex set as an earlier face
  int orient = 1;                  // orient faces consistently, outward on closed components
  int keep_largest_component = 1;  // 1 keeps the component with most faces, 0 keeps all
  int check_units = 1;             // refuse extents outside [min_extent, max_extent]
  double min_extent = 0.005;       // metres
  double max_extent = 3.0;         // metres
  int remesh = 0;                  // isotropic remeshing after cleaning
  double target_edge = 0;          // metres; 0 = bounding-box diagonal / 60
  int remesh_iterations = 5;       // 1..kMaxRemeshIterations
  double feature_angle_deg = 60;   // dihedral angle above which an edge is a protected feature
};

// Reads a mesh file through assimp (all meshes of the scene, node transforms applied, times scale).
void read_mesh_file(const std::string& path, double scale, Vertices& vertices, Faces& faces);

// Throws status naming source unless there are vertices and faces, every coordinate is finite
// and every face index lies in [0, vertex count).
void check_arrays(const Vertices& vertices, const Faces& faces, const std::string& source, Status status);

// Cleans raw arrays per options (weld, degenerate/duplicate faces, orientation, components,
// unit check, optional remeshing) and returns the finished mesh with normals, areas, report, hash.
// options.scale is not applied here (read_mesh_file and tw_mesh_create apply it).
MeshPtr build_mesh(Vertices vertices, Faces faces, const MeshOptions& options, const std::string& source);

// Angle-weighted unit vertex normals and vertex areas (1/3 of incident face areas).
void vertex_normals_and_areas(const Vertices& vertices, const Faces& faces, Vertices& normals,
                              Eigen::VectorXd& areas);

// Minimum-angle and aspect-ratio statistics of a triangle mesh.
TriangleQuality triangle_quality(const Vertices& vertices, const Faces& faces);

// 64-bit FNV-1a hash of the vertex and face arrays as 16 hex digits.
std::string mesh_hash(const Vertices& vertices, const Faces& faces);

// Writes a mesh file; the format follows the extension (.stl .ply .obj .off).
void write_mesh_file(const Mesh& mesh, const std::string& path);

}  // namespace tw
