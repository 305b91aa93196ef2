// Ray casts against the mesh (Embree): antipodes for paired pinch loads.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace tw {

// How the partner of a vertex is searched (values of tw_pinch; DESIGN.md §5).
enum Pinch : int { kPinchNormal = 0, kPinchHorizontal = 1, kPinchAuto = 2 };
// Which rule found an antipode (values of tw_antipode_rule).
enum AntipodeRule : int32_t { kAntipodeNone = 0, kAntipodeNormal = 1, kAntipodeHorizontal = 2 };

// Settings of the antipode search (defaults of tw_antipode_options).
struct AntipodeOptions {
  int pinch = kPinchAuto;
  double up[3] = {0, 0, 1};       // up axis for the horizontal pinch
  double min_distance = 0;        // hits closer than this are ignored (m); 0 = 1e-4 x diagonal
  double max_angle_deg = 90;      // partner normal must be within this of -ray direction
  double max_pinch_width = 0.15;  // m; a partner farther than this does not count (INFINITY: no limit)
};

// A committed Embree triangle scene of a mesh; intersect() is thread-safe.
class RayScene {
 public:
  explicit RayScene(const Mesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;
  // First triangle hit by the ray origin + t direction (world coordinates, unit direction),
  // t in (t_near, inf): the face id or -1, and t.
  int32_t intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_near, double& t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Antipode of every vertex per DESIGN.md §5: first exit of the ray from x along -n(x); under
// kPinchAuto, retried along -n projected perpendicular to up; a partner farther than
// max_pinch_width does not count (the next rule is tried, else none). Outputs (each may be null):
// partner vertex (nearest vertex of the hit face, -1 if none), hit point (nv x 3), distance, rule
// (AntipodeRule); hit point and distance are NaN where no rule found a partner. Runs on
// `threads` cores (base/parallel.hpp rule). With a target mask (one entry per vertex), only
// target vertices get partners, and faces with a vertex outside the mask are crossed: the
// partner is the outer face across a solid wall and its cavity.
void compute_antipodes(const Mesh& mesh, const AntipodeOptions& options, int32_t* partner,
                       double* hit_point, double* distance, int32_t* rule, int threads = 0,
                       const std::vector<char>* target = nullptr);

}  // namespace tw
