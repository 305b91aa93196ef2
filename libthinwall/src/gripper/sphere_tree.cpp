// Built by median splits on the widest axis of each subtree's samples (an inner sphere's centre is
// its samples' box centre, its radius the farthest sample plus the sample radius); queried best
// first, a min-heap of the cut's bounds: only the least sphere can hold the bound down, so it alone
// is refined.
#include "gripper/sphere_tree.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace tw::gripper {

SphereTree::SphereTree(std::vector<Eigen::Vector3d> samples, double sample_radius) : leaf_radius_(sample_radius) {
  if (samples.empty()) return;
  nodes_.resize(2 * samples.size() - 1);
  build(samples, 0, samples.size(), 0);
}

void SphereTree::build(std::vector<Eigen::Vector3d>& samples, size_t begin, size_t end, size_t at) {
  Node& node = nodes_[at];
  if (end - begin == 1) {
    node = {samples[begin], leaf_radius_, -1};
    return;
  }
  Eigen::AlignedBox3d box;
  for (size_t i = begin; i < end; ++i) box.extend(samples[i]);
  node.centre = box.center();
  node.radius = 0;
  for (size_t i = begin; i < end; ++i) node.radius = std::max(node.radius, (samples[i] - node.centre).norm());
  node.radius += leaf_radius_;
  Eigen::Index axis;
  box.sizes().maxCoeff(&axis);
  const size_t middle = begin + (end - begin) / 2;
  std::nth_element(samples.begin() + begin, samples.begin() + middle, samples.begin() + end,
                   [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
  // The left subtree over [begin, middle) takes 2 (middle - begin) - 1 nodes.
  const size_t right = at + 2 * (middle - begin);
  node.right = static_cast<int32_t>(right);
  build(samples, begin, middle, at + 1);
  build(samples, middle, end, right);
}

double SphereTree::lower_bound(const DistanceField& field, const Eigen::Isometry3d& placed, double enough) const {
  if (nodes_.empty()) return -INFINITY;
  auto bound_of = [&](int32_t i) { return field.lower_bound(placed * nodes_[i].centre) - nodes_[i].radius; };
  thread_local std::vector<std::pair<double, int32_t>> cut;  // a min-heap of (bound, node)
  const std::greater<std::pair<double, int32_t>> later;
  cut.assign(1, {bound_of(0), 0});
  for (;;) {
    const auto [bound, i] = cut.front();
    const Node& node = nodes_[i];
    // Refining a sphere raises its bound by about its radius less the leaves' at the most.
    if (bound > enough || node.right < 0 || bound + node.radius - leaf_radius_ < enough) return bound;
    std::pop_heap(cut.begin(), cut.end(), later);
    cut.pop_back();
    for (int32_t child : {i + 1, node.right}) {
      cut.push_back({bound_of(child), child});
      std::push_heap(cut.begin(), cut.end(), later);
    }
  }
}

}  // namespace tw::gripper
