// Wall analysis (DESIGN.md §5 "Solid walls"): which parts of a closed mesh are the two faces of a
// solid wall a few millimetres thick, and how thick that wall is.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace tw {

// Class of a vertex (values equal tw_wall_class of the C ABI).
enum WallClass : int32_t {
  kWallSingle = 0,  // a single surface: the mesh is the shell itself (a bottle scan)
  kWallOuter = 1,   // outer face of a solid wall: what fingers touch
  kWallInner = 2,   // inner face of a solid wall (the cavity side)
  kWallLip = 3,     // where the two faces meet over a rim or an edge
  kWallSolid = 4,   // part of a solid-walled mesh too thick to be a wall (a mug handle)
};
constexpr int kWallClassCount = 5;

// Settings of the analysis.
struct WallSettings {
  double max_wall = 0.006;      // metres: the opposite face must lie within this along -n
  double max_angle_deg = 50;    // the opposite face's normal must lie within this of the ray
  int escape_rays = 32;         // rays per side of the escape test that tells outer from inner
  double min_wall_share = 0.3;  // a mesh is solid-walled when paired faces cover more than this
};

// Result: per-vertex thickness and class, and the summary the reports print.
struct WallAnalysis {
  std::vector<double> thickness;       // nv, metres; NaN where the vertex has no opposite face
  std::vector<double> opposite;        // nv x 3 point of the opposite face hit (NaN where none)
  std::vector<int32_t> wall_class;     // nv, WallClass
  std::vector<int32_t> outer_neighbour;  // nv: for a lip or solid vertex nearer the outer face than
                                         // the inner (within max_wall), its nearest outer vertex; else -1
  std::array<double, kWallClassCount> share{};  // area share of each class
  std::array<int32_t, kWallClassCount> count{};
  double wall_share = 0;               // area share of outer + inner + lip
  double median = 0, p10 = 0, p90 = 0; // measured wall over outer-face vertices (metres; 0 if none)
  bool solid_walled = false;
  std::string summary;                 // e.g. "solid wall over 93 % of the surface, median 1.9 mm"
  std::string warning;                 // bad input (missing face, wild thickness), "" when none
};

// Casts along -n from every vertex for the opposite face of its wall, tells outer from inner by
// how many rays escape on either side, marks lips and solid parts. Throws TW_ERR_INVALID_ARGUMENT
// on bad settings, TW_ERR_MESH on a mesh without faces.
WallAnalysis analyse_walls(const Mesh& mesh, const WallSettings& settings);

// Short lowercase name of a class ("outer", ...).
const char* wall_class_name(int32_t wall_class);

}  // namespace tw
