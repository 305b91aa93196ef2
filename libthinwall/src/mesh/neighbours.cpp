// Radius and nearest-point queries with a nanoflann (1.4) k-d tree over a copy of the points.
#include "mesh/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <nanoflann.hpp>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw {
namespace {

// nanoflann's dataset interface over an n x 3 row-major point matrix.
struct PointCloud {
  Vertices points;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points.rows()); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points(static_cast<Eigen::Index>(i), dim); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3, uint32_t>;

// Throws unless radius is a positive finite length.
void check_radius(double radius) {
  if (!(std::isfinite(radius) && radius > 0))
    throw Error(Status::invalid_argument, "neighbours: radius must be a positive finite length in metres, got " +
                                             std::to_string(radius));
}

}  // namespace

struct PointIndex::Impl {
  PointCloud cloud;
  Tree tree;
  explicit Impl(const Vertices& points)
      : cloud{points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    if (!cloud.points.allFinite()) throw Error(Status::mesh, "neighbours: a point has non-finite coordinates");
    if (cloud.points.rows() > 0) tree.buildIndex();
  }
};

PointIndex::PointIndex(const Vertices& points) : impl_(std::make_unique<Impl>(points)) {}

PointIndex::~PointIndex() = default;

std::vector<int32_t> PointIndex::within(const Eigen::Vector3d& p, double radius) const {
  std::vector<std::pair<uint32_t, double>> matches;
  within(p, radius, matches);
  std::vector<int32_t> ids;
  ids.reserve(matches.size());
  for (const auto& m : matches) ids.push_back(static_cast<int32_t>(m.first));
  return ids;
}

void PointIndex::within(const Eigen::Vector3d& p, double radius, std::vector<std::pair<uint32_t, double>>& matches) const {
  check_radius(radius);
  matches.clear();
  if (impl_->cloud.points.rows() == 0) return;
  // nanoflann's L2 metrics compare squared distances: the search radius is squared too.
  impl_->tree.radiusSearch(p.data(), radius * radius, matches, nanoflann::SearchParams(32, 0.0f, true));
}

int32_t PointIndex::nearest(const Eigen::Vector3d& p) const {
  if (impl_->cloud.points.rows() == 0) return -1;
  uint32_t index = 0;
  double squared_distance = 0;
  impl_->tree.knnSearch(p.data(), 1, &index, &squared_distance);
  return static_cast<int32_t>(index);
}

NeighbourTable radius_neighbours(const Mesh& mesh, double radius, int threads) {
  check_radius(radius);
  const PointIndex index(mesh.vertices);
  const std::size_t nv = std::size_t(mesh.vertices.rows());
  // Vertices go in fixed chunks; each chunk fills its own id list with one reused match buffer,
  // so the work allocates per chunk, not per vertex. Chunks are then concatenated in order.
  constexpr std::size_t kChunk = 512;
  const std::size_t chunks = (nv + kChunk - 1) / kChunk;
  std::vector<std::vector<int32_t>> chunk_ids(chunks);
  NeighbourTable table;
  table.offsets.assign(nv + 1, 0);
  parallel_for(std::size_t(0), chunks, threads, [&](std::size_t c) {
    std::vector<std::pair<uint32_t, double>> matches;
    std::vector<int32_t>& ids = chunk_ids[c];
    for (std::size_t i = c * kChunk; i < std::min(nv, (c + 1) * kChunk); ++i) {
      const Eigen::Vector3d p = mesh.vertices.row(Eigen::Index(i)).transpose();
      index.within(p, radius, matches);
      for (const auto& m : matches) ids.push_back(int32_t(m.first));
      table.offsets[i + 1] = int64_t(matches.size());
    }
  });
  for (std::size_t i = 0; i < nv; ++i) table.offsets[i + 1] += table.offsets[i];
  table.ids.reserve(std::size_t(table.offsets.back()));
  for (auto& ids : chunk_ids) {
    table.ids.insert(table.ids.end(), ids.begin(), ids.end());
    std::vector<int32_t>().swap(ids);
  }
  return table;
}

}  // namespace tw
