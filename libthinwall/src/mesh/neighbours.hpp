// Radius and nearest-vertex queries over mesh vertices (nanoflann k-d tree).
#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace tw {

// A CSR table: the neighbours of vertex i are ids[offsets[i] .. offsets[i+1]).
struct NeighbourTable {
  std::vector<int64_t> offsets;
  std::vector<int32_t> ids;
};

// A k-d tree over a point set; queries are thread-safe.
class PointIndex {
 public:
  explicit PointIndex(const Vertices& points);
  ~PointIndex();
  // Indices of the points within radius of p (sorted by distance, p's own index included).
  std::vector<int32_t> within(const Eigen::Vector3d& p, double radius) const;
  // The same into a reused buffer of (index, squared distance) pairs, sorted by distance.
  void within(const Eigen::Vector3d& p, double radius, std::vector<std::pair<uint32_t, double>>& matches) const;
  // Index of the point nearest to p.
  int32_t nearest(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every vertex's neighbours within radius (itself included), on `threads` cores (base/parallel.hpp rule).
NeighbourTable radius_neighbours(const Mesh& mesh, double radius, int threads = 0);

}  // namespace tw
