// Finger geometry for the parallel-jaw derivation: triangles, centroids, the pad contact face.
#include "gripper/pad_faces.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "base/error.hpp"

namespace tw::gripper {

Eigen::Vector3d snap(Eigen::Vector3d v) {
  v.normalize();
  Eigen::Index k;
  v.cwiseAbs().maxCoeff(&k);
  if (std::fabs(v[k]) > std::cos(5 * M_PI / 180)) {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[k] = v[k] > 0 ? 1 : -1;
    return axis;
  }
  return v;
}

std::vector<Triangle> triangles(const Model& model, const std::vector<Pose>& poses, int link) {
  std::vector<Triangle> out;
  for (const auto& g : model.links[link].geometry) {
    const Pose t = poses[link] * g.origin;
    const auto& v = *g.vertices;
    for (Eigen::Index f = 0; f < g.faces->rows(); ++f) {
      Triangle tri;
      tri.link = link;
      tri.a = t * Eigen::Vector3d(v.row((*g.faces)(f, 0)).transpose());
      tri.b = t * Eigen::Vector3d(v.row((*g.faces)(f, 1)).transpose());
      tri.c = t * Eigen::Vector3d(v.row((*g.faces)(f, 2)).transpose());
      Eigen::Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a);
      tri.area = 0.5 * n.norm();
      if (!(tri.area > 0)) continue;
      tri.normal = n / (2 * tri.area);
      out.push_back(tri);
    }
  }
  return out;
}

Eigen::Vector3d centroid(const std::vector<Triangle>& tris, double* area) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0;
  for (const auto& t : tris) {
    sum += t.area * (t.a + t.b + t.c) / 3;
    total += t.area;
  }
  if (area) *area = total;
  return total > 0 ? Eigen::Vector3d(sum / total) : sum;
}

namespace {

// Depth (along inward) of the contact band's top: sliding a band of depth `bin` over the facing
// triangles, innermost first, the first band holding at least 10 mm^2 (and 2 % of the largest).
double band_top(const std::vector<Triangle>& facing, const Eigen::Vector3d& inward, double bin) {
  std::vector<std::pair<double, double>> depth;  // (p, area), p descending
  for (const auto& t : facing) depth.emplace_back((t.a + t.b + t.c).dot(inward) / 3, t.area);
  std::sort(depth.begin(), depth.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<double> band_area(depth.size());
  double window = 0, largest = 0;
  for (size_t i = 0, j = 0; i < depth.size(); ++i) {
    while (j < depth.size() && depth[j].first >= depth[i].first - bin) window += depth[j++].second;
    band_area[i] = window;
    largest = std::max(largest, window);
    window -= depth[i].second;
  }
  for (size_t i = 0; i < depth.size(); ++i)
    if (band_area[i] >= std::max(0.02 * largest, 1e-5)) return depth[i].first;
  return depth.front().first;
}

}  // namespace

PadFace derive_pad_face(const Model& model, const std::vector<Pose>& poses_closed, const std::vector<int>& links,
                        const Eigen::Vector3d& inward, const Eigen::Vector3d& approach, int finger) {
  std::vector<Triangle> facing;
  for (int l : links)
    for (const auto& t : triangles(model, poses_closed, l))
      if (t.normal.dot(inward) > 0.9) facing.push_back(t);
  if (facing.empty())
    throw Error(Status::parse, model.source + ": no surface of finger " + std::to_string(finger) +
                                  " faces the other finger; give \"pads\" in an override file (docs/grippers.md)");
  const double bin = 5e-4;
  const double top = band_top(facing, inward, bin);
  std::vector<Triangle> band;
  std::map<int, double> area_by_link;
  for (const auto& t : facing) {
    double p = (t.a + t.b + t.c).dot(inward) / 3;
    if (p <= top + 1e-9 && p >= top - bin) {
      band.push_back(t);
      area_by_link[t.link] += t.area;
    }
  }
  int pad_link = std::max_element(area_by_link.begin(), area_by_link.end(),
                                  [](const auto& x, const auto& y) { return x.second < y.second; })->first;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  std::vector<Triangle> face;
  for (const auto& t : band)
    if (t.link == pad_link) {
      face.push_back(t);
      n += t.area * t.normal;
    }
  n = snap(n);
  Eigen::Vector3d h = approach - approach.dot(n) * n;
  h.normalize();
  Eigen::Vector3d w = h.cross(n);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const auto& t : face)
    for (const Eigen::Vector3d* p : {&t.a, &t.b, &t.c}) {
      lo[0] = std::min(lo[0], p->dot(w)), hi[0] = std::max(hi[0], p->dot(w));
      lo[1] = std::min(lo[1], p->dot(h)), hi[1] = std::max(hi[1], p->dot(h));
    }
  const Eigen::Vector3d c0 = centroid(face);
  const Eigen::Vector3d centre = c0 + (0.5 * (lo[0] + hi[0]) - c0.dot(w)) * w + (0.5 * (lo[1] + hi[1]) - c0.dot(h)) * h;
  const Pose to_link = poses_closed[pad_link].inverse();
  PadFace pad;
  pad.link = pad_link;
  pad.centre = to_link * centre;
  pad.normal = to_link.linear() * n;
  pad.height_axis = to_link.linear() * h;
  pad.width_axis = to_link.linear() * w;
  pad.width = hi[0] - lo[0];
  pad.height = hi[1] - lo[1];
  return pad;
}

}  // namespace tw::gripper
