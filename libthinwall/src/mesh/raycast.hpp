// Ray casts against the mesh (Embree): antipodes for paired pinch loads.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace tw {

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
// TW_PINCH_AUTO, retried along -n projected perpendicular to up. Outputs (each may be null):
// partner vertex (nearest vertex of the hit face, -1 if none), hit point (nv x 3), distance, rule
// (tw_antipode_rule); hit point and distance are NaN where no rule found a partner. With a
// target mask (one entry per vertex), only target vertices get partners, and faces with a vertex
// outside the mask are crossed: the partner is the outer face across a solid wall and its cavity.
void compute_antipodes(const Mesh& mesh, const tw_antipode_options& options, int32_t* partner,
                       double* hit_point, double* distance, int32_t* rule,
                       const std::vector<char>* target = nullptr);

}  // namespace tw
