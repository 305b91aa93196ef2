// Wall analysis by Embree ray casts (walls.hpp).
//
// Choices, and why:
// - Pairing: from x along -n(x), the first face farther than a hair (2 % of max_wall, which skips
//   the folds of noisy scans) must be an exit (its outward normal within max_angle_deg of the
//   ray) within max_wall. The wall is t cos(angle): at a base corner the ray runs diagonally
//   through the wall and meets the other face at 45 degrees.
// - Outer or inner: fingers reach the outer face from open space. From x a cone of rays around
//   +n, and from the opposite point a cone around -n (into whatever lies beyond the wall), each
//   score the mean free path (a miss counts as the bounding-box diagonal). The side with the
//   longer free path is the outside. A ray test on +n alone fails on bowls: the inner face of a
//   hemisphere looks through its centre, over the far rim, into open space.
// - Two passes of a majority vote over each vertex's ring smooth out single-vertex noise.
// - A mesh is solid-walled when paired faces cover more than min_wall_share of its area and both
//   faces exist; otherwise every vertex is a single surface (a bottle: its walls are far apart).
// - On a solid-walled mesh an unpaired vertex within max_wall of both an outer and an inner vertex
//   is a lip; any other unpaired vertex is solid (a handle, a thick foot).
#include "mesh/walls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/raycast.hpp"

namespace tw {
namespace {

// Hits closer than this share of max_wall are folds of the surface itself, not the other face.
constexpr double kMinHitFraction = 0.02;
// Half-angle of the escape cones (degrees): wide enough to see past a handle, away from grazing.
constexpr double kEscapeConeDeg = 60;
// Majority-vote passes over the rings.
constexpr int kSmoothingPasses = 2;
// Warnings: percentile ratio of a wildly varying wall; share of solid or unpaired area.
constexpr double kWildRatio = 3.0;
constexpr double kUnpairedWarnShare = 0.05;

void check_settings(const WallSettings& s) {
  if (!(std::isfinite(s.max_wall) && s.max_wall > 0 && s.max_wall < 1))
    throw Error(Status::invalid_argument, "walls: max_wall must lie in (0, 1) metres, got " + std::to_string(s.max_wall));
  if (!(std::isfinite(s.max_angle_deg) && s.max_angle_deg > 0 && s.max_angle_deg < 90))
    throw Error(Status::invalid_argument, "walls: max_angle_deg must lie in (0, 90), got " +
                                             std::to_string(s.max_angle_deg));
  if (s.escape_rays < 4 || s.escape_rays > 1024)
    throw Error(Status::invalid_argument, "walls: escape_rays must lie in 4..1024, got " + std::to_string(s.escape_rays));
  if (!(std::isfinite(s.min_wall_share) && s.min_wall_share >= 0 && s.min_wall_share <= 1))
    throw Error(Status::invalid_argument, "walls: min_wall_share must lie in [0, 1], got " +
                                             std::to_string(s.min_wall_share));
}

// Unit directions spread evenly (Fibonacci spiral) over a cone of half-angle kEscapeConeDeg around +z.
std::vector<Eigen::Vector3d> cone_directions(int count) {
  std::vector<Eigen::Vector3d> out;
  const double min_z = std::cos(kEscapeConeDeg * M_PI / 180), golden = M_PI * (3 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1 - (1 - min_z) * (k + 0.5) / count, r = std::sqrt(std::max(0.0, 1 - z * z));
    out.emplace_back(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  return out;
}

// Mean free path (in diagonals, a miss = 1) of the cone of rays around axis from start.
double free_path(const RayScene& scene, const std::vector<Eigen::Vector3d>& cone, const Eigen::Vector3d& start,
                 const Eigen::Vector3d& axis, double t_near, double diagonal) {
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis);
  double sum = 0;
  for (const Eigen::Vector3d& c : cone) {
    double t = 0;
    sum += scene.intersect(start, turn * c, t_near, t) < 0 ? 1.0 : std::min(1.0, t / diagonal);
  }
  return sum / double(cone.size());
}

// The vertices sharing a face with each vertex, as a CSR table.
NeighbourTable rings(const Mesh& mesh) {
  std::vector<std::vector<int32_t>> ring(std::size_t(mesh.vertex_count()));
  for (int32_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      ring[std::size_t(mesh.faces(f, k))].push_back(mesh.faces(f, (k + 1) % 3));
      ring[std::size_t(mesh.faces(f, k))].push_back(mesh.faces(f, (k + 2) % 3));
    }
  NeighbourTable table;
  table.offsets.push_back(0);
  for (auto& r : ring) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    table.ids.insert(table.ids.end(), r.begin(), r.end());
    table.offsets.push_back(int64_t(table.ids.size()));
  }
  return table;
}

// Majority vote between outer and inner over each paired vertex's ring (itself included).
void smooth_sides(const NeighbourTable& ring, std::vector<int32_t>& wall_class) {
  for (int pass = 0; pass < kSmoothingPasses; ++pass) {
    std::vector<int32_t> next = wall_class;
    for (std::size_t v = 0; v < wall_class.size(); ++v) {
      if (wall_class[v] != kWallOuter && wall_class[v] != kWallInner) continue;
      int vote = wall_class[v] == kWallOuter ? 1 : -1;
      for (int64_t e = ring.offsets[v]; e < ring.offsets[v + 1]; ++e) {
        const int32_t c = wall_class[std::size_t(ring.ids[std::size_t(e)])];
        vote += c == kWallOuter ? 1 : c == kWallInner ? -1 : 0;
      }
      if (vote != 0) next[v] = vote > 0 ? kWallOuter : kWallInner;
    }
    wall_class.swap(next);
  }
}

// Lip or solid for every unpaired vertex of a solid-walled mesh, and its outer neighbour.
void classify_unpaired(const Mesh& mesh, double max_wall, WallAnalysis& a) {
  std::vector<int32_t>& wall_class = a.wall_class;
  auto ids_of = [&](int32_t c) {
    std::vector<int32_t> ids;
    for (int32_t v = 0; v < mesh.vertex_count(); ++v)
      if (wall_class[std::size_t(v)] == c) ids.push_back(v);
    return ids;
  };
  auto points_of = [&](const std::vector<int32_t>& ids) {
    Vertices points(Eigen::Index(ids.size()), 3);
    for (std::size_t k = 0; k < ids.size(); ++k) points.row(Eigen::Index(k)) = mesh.vertices.row(ids[k]);
    return points;
  };
  const std::vector<int32_t> outer_ids = ids_of(kWallOuter), inner_ids = ids_of(kWallInner);
  const Vertices outer = points_of(outer_ids), inner = points_of(inner_ids);
  const PointIndex outer_index(outer), inner_index(inner);
  for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
    if (wall_class[std::size_t(v)] != kWallSingle) continue;
    const Eigen::Vector3d x = mesh.vertices.row(v).transpose();
    const int32_t o = outer_index.nearest(x);
    const double to_outer = (outer.row(o).transpose() - x).norm();
    const double to_inner = (inner.row(inner_index.nearest(x)).transpose() - x).norm();
    wall_class[std::size_t(v)] = to_outer <= max_wall && to_inner <= max_wall ? kWallLip : kWallSolid;
    if (to_outer <= max_wall && to_outer < to_inner) a.outer_neighbour[std::size_t(v)] = outer_ids[std::size_t(o)];
  }
}

// The value at fraction q of the sorted values (0 when empty).
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const std::size_t k = std::min(values.size() - 1, std::size_t(q * double(values.size())));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f %%", 100 * share);
  return text;
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g mm", 1e3 * metres);
  return text;
}

// Shares, percentiles, summary and warnings of a classified mesh.
void summarise(const Mesh& mesh, WallAnalysis& a) {
  double total = 0;
  std::vector<double> outer_wall;
  for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
    const int32_t c = a.wall_class[std::size_t(v)];
    a.share[std::size_t(c)] += mesh.areas[v];
    a.count[std::size_t(c)] += 1;
    total += mesh.areas[v];
    if (c == kWallOuter) outer_wall.push_back(a.thickness[std::size_t(v)]);
  }
  for (double& s : a.share) s /= total > 0 ? total : 1.0;
  a.wall_share = a.share[kWallOuter] + a.share[kWallInner] + a.share[kWallLip];
  a.median = quantile(outer_wall, 0.5);
  a.p10 = quantile(outer_wall, 0.1);
  a.p90 = quantile(outer_wall, 0.9);
  if (!a.solid_walled) return;
  a.summary = "solid wall over " + percent(a.wall_share) + " of the surface, median " + millimetres(a.median) +
              " (outer " + percent(a.share[kWallOuter]) + ", inner " + percent(a.share[kWallInner]) + ", lip " +
              percent(a.share[kWallLip]) + ", solid " + percent(a.share[kWallSolid]) + ")";
  std::vector<std::string> warnings;
  if (a.share[kWallSolid] > kUnpairedWarnShare)
    warnings.push_back(percent(a.share[kWallSolid]) + " of the surface has no opposite face within max_wall "
                       "(a face missing from the scan, or parts too thick to be a wall; they are not contacts)");
  if (a.p10 > 0 && a.p90 > kWildRatio * a.p10) {
    double wild = 0, outer_area = 0;
    for (int32_t v = 0; v < mesh.vertex_count(); ++v)
      if (a.wall_class[std::size_t(v)] == kWallOuter) {
        outer_area += mesh.areas[v];
        if (a.thickness[std::size_t(v)] > 2 * a.median) wild += mesh.areas[v];
      }
    warnings.push_back("the wall varies wildly: " + millimetres(a.p10) + " to " + millimetres(a.p90) +
                       " (10th-90th percentile); " + percent(wild / outer_area) +
                       " of the outer face is over twice the median");
  }
  if (a.share[kWallInner] < 0.25 * a.share[kWallOuter] || a.share[kWallOuter] < 0.25 * a.share[kWallInner])
    warnings.push_back("the faces do not pair up: outer " + percent(a.share[kWallOuter]) + " against inner " +
                       percent(a.share[kWallInner]) + " of the surface");
  for (const std::string& w : warnings) a.warning += (a.warning.empty() ? "" : "; ") + w;
}

}  // namespace

const char* wall_class_name(int32_t wall_class) {
  static const char* names[] = {"single", "outer", "inner", "lip", "solid"};
  return wall_class >= 0 && wall_class < kWallClassCount ? names[wall_class] : "?";
}

WallAnalysis analyse_walls(const Mesh& mesh, const WallSettings& settings) {
  check_settings(settings);
  const int32_t nv = mesh.vertex_count();
  if (nv == 0 || mesh.face_count() == 0) throw Error(Status::mesh, "walls: the mesh has no faces");
  if (mesh.normals.rows() != nv || mesh.areas.size() != nv)
    throw Error(Status::internal, "walls: the mesh's normals or areas do not match its vertices");
  const double diagonal = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
  const double min_hit = kMinHitFraction * settings.max_wall, min_cos = std::cos(settings.max_angle_deg * M_PI / 180);
  const RayScene scene(mesh);
  const std::vector<Eigen::Vector3d> cone = cone_directions(settings.escape_rays);

  WallAnalysis a;
  a.thickness.assign(std::size_t(nv), std::nan(""));
  a.opposite.assign(3 * std::size_t(nv), std::nan(""));
  a.wall_class.assign(std::size_t(nv), kWallSingle);
  a.outer_neighbour.assign(std::size_t(nv), -1);
  parallel_for(int32_t(0), nv, 0, [&](int32_t v) {
    const Eigen::Vector3d x = mesh.vertices.row(v).transpose(), n = mesh.normals.row(v).transpose();
    if (!(n.allFinite() && n.norm() > 0.5)) return;
    double t = 0;
    const int32_t face = scene.intersect(x, -n, min_hit, t);
    if (face < 0 || t > settings.max_wall) return;
    const Eigen::Vector3d p0 = mesh.vertices.row(mesh.faces(face, 0)).transpose();
    const Eigen::Vector3d face_normal =
        (mesh.vertices.row(mesh.faces(face, 1)).transpose() - p0).cross(mesh.vertices.row(mesh.faces(face, 2)).transpose() - p0);
    if (!(face_normal.norm() > 0)) return;
    const double cosine = face_normal.normalized().dot(-n);
    if (cosine < min_cos) return;
    const Eigen::Vector3d o = x - t * n;
    a.thickness[std::size_t(v)] = t * cosine;
    for (int k = 0; k < 3; ++k) a.opposite[3 * std::size_t(v) + k] = o[k];
    const double front = free_path(scene, cone, x, n, min_hit, diagonal);
    const double back = free_path(scene, cone, o, -n, min_hit, diagonal);
    a.wall_class[std::size_t(v)] = front >= back ? kWallOuter : kWallInner;
  });
  smooth_sides(rings(mesh), a.wall_class);

  double paired_area = 0, outer_area = 0, inner_area = 0, total = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const int32_t c = a.wall_class[std::size_t(v)];
    total += mesh.areas[v];
    if (c == kWallOuter) outer_area += mesh.areas[v];
    if (c == kWallInner) inner_area += mesh.areas[v];
  }
  paired_area = outer_area + inner_area;
  a.solid_walled = total > 0 && paired_area > settings.min_wall_share * total && outer_area > 0 && inner_area > 0;
  if (a.solid_walled) {
    classify_unpaired(mesh, settings.max_wall, a);
  } else {
    std::fill(a.wall_class.begin(), a.wall_class.end(), kWallSingle);
  }
  summarise(mesh, a);
  if (!a.solid_walled) a.summary = "single surface (paired faces over " + percent(paired_area / total) + " of the surface)";
  return a;
}

}  // namespace tw
