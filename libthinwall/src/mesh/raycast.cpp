// Antipodes by Embree 3 ray casts (DESIGN.md §5): one device and one scene per call, one ray per
// vertex and rule, vertices in parallel (TBB).
#include "mesh/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <embree3/rtcore.h>
#include <memory>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw {

// The Embree device and committed triangle scene behind a RayScene.
struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

// Builds the scene from the vertices shifted by the bounding-box centre (Embree is single
// precision: centring keeps the coordinates' relative precision for meshes far from the origin).
RayScene::RayScene(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  if (mesh.vertices.rows())
    s.origin = 0.5 * (mesh.vertices.colwise().maxCoeff() + mesh.vertices.colwise().minCoeff()).transpose();
  s.device = rtcNewDevice(nullptr);
  if (!s.device) throw Error(Status::internal, "ray casts: Embree could not create a device (error " +
                                                  std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  s.scene = rtcNewScene(s.device);
  // Robust (watertight) traversal: a ray through a vertex or along an edge of the mesh, as on
  // symmetric meshes where the antipode is itself a vertex, must not slip between triangles.
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* points = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                             3 * sizeof(float), std::size_t(mesh.vertices.rows())));
  auto* triangles = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), std::size_t(mesh.faces.rows())));
  if (!points || !triangles) {
    rtcReleaseGeometry(geometry);
    throw Error(Status::out_of_memory, "ray casts: Embree could not allocate the geometry buffers");
  }
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k) points[3 * i + k] = float(mesh.vertices(i, k) - s.origin[k]);
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) triangles[3 * f + k] = unsigned(mesh.faces(f, k));
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(s.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(s.scene);
  const RTCError error = rtcGetDeviceError(s.device);
  if (error != RTC_ERROR_NONE)
    throw Error(Status::internal, "ray casts: Embree failed to build the scene (error " + std::to_string(int(error)) + ")");
}

RayScene::~RayScene() = default;

int32_t RayScene::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_near,
                            double& t) const {
  const Eigen::Vector3d local = origin - impl_->origin;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = float(local.x());
  query.ray.org_y = float(local.y());
  query.ray.org_z = float(local.z());
  query.ray.dir_x = float(direction.x());
  query.ray.dir_y = float(direction.y());
  query.ray.dir_z = float(direction.z());
  query.ray.tnear = float(t_near);
  query.ray.tfar = std::numeric_limits<float>::infinity();
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1;
  t = query.ray.tfar;
  return int32_t(query.hit.primID);
}

namespace {

// Default min_distance as a fraction of the bounding-box diagonal.
constexpr double kMinDistanceFraction = 1e-4;
// A horizontal pinch needs -n to have at least this horizontal component (|n| = 1): below it
// (about 6 degrees from the up axis, e.g. on a base or the crown of a rim) it has no direction.
constexpr double kMinHorizontal = 0.1;
// How far a boundary vertex's ray start moves towards the centroid of its faces (see ray_starts).
constexpr double kBoundaryNudge = 0.01;
// Most faces a masked ray crosses before giving up (a wall, a cavity and a far wall take three).
constexpr int kMaxCrossings = 64;
// How far past a crossed face the ray goes on (metres; Embree's float t resolves ~1e-8 m here).
constexpr double kCrossingStep = 1e-6;

// One accepted antipode.
struct Antipode {
  int32_t partner = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double distance = 0;
};

// Validated options with the defaults resolved.
struct Settings {
  int pinch;
  Eigen::Vector3d up;
  double min_distance;
  double min_cos;  // cos(max_angle_deg)
  double max_pinch_width;
};

// Checks the options and resolves min_distance = 0 to its default.
Settings settings_of(const Mesh& mesh, const AntipodeOptions& options) {
  if (options.pinch != kPinchNormal && options.pinch != kPinchHorizontal && options.pinch != kPinchAuto)
    throw Error(Status::invalid_argument, "antipodes: pinch must be TW_PINCH_NORMAL (0), TW_PINCH_HORIZONTAL (1) or "
                                         "TW_PINCH_AUTO (2), got " + std::to_string(options.pinch));
  const Eigen::Vector3d up(options.up[0], options.up[1], options.up[2]);
  if (!up.allFinite() || up.norm() < 1e-12)
    throw Error(Status::invalid_argument, "antipodes: the up axis must be a finite non-zero vector");
  if (!(std::isfinite(options.min_distance) && options.min_distance >= 0))
    throw Error(Status::invalid_argument, "antipodes: min_distance must be >= 0 metres, got " +
                                             std::to_string(options.min_distance));
  if (!(std::isfinite(options.max_angle_deg) && options.max_angle_deg > 0 && options.max_angle_deg <= 180))
    throw Error(Status::invalid_argument, "antipodes: max_angle_deg must lie in (0, 180], got " +
                                             std::to_string(options.max_angle_deg));
  if (!(options.max_pinch_width > 0))  // NaN fails too; +inf is no limit
    throw Error(Status::invalid_argument, "antipodes: max_pinch_width must be > 0 metres (INFINITY for no limit), got " +
                                             std::to_string(options.max_pinch_width));
  const double diagonal =
      mesh.vertices.rows() ? (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm() : 0.0;
  const double min_distance = options.min_distance > 0 ? options.min_distance : kMinDistanceFraction * diagonal;
  return {options.pinch, up.stableNormalized(), min_distance, std::cos(options.max_angle_deg * M_PI / 180.0),
          options.max_pinch_width};
}

// Casts from vertex i (ray starting at `start`) along unit direction d: the first hit counts if
// it leaves the interior through a face whose outward normal lies within max_angle of d (so the
// paired load -F n_y pushes back against the ray); partner = the hit face's vertex nearest to the
// hit point. With a target mask, faces with a vertex outside it are crossed (the ray goes on).
bool cast(const Mesh& mesh, const RayScene& scene, const Settings& s, const std::vector<char>* target, Eigen::Index i,
          const Eigen::Vector3d& start, const Eigen::Vector3d& d, Antipode& out) {
  const Eigen::Vector3d x = mesh.vertices.row(i).transpose();
  auto is_target = [&](int32_t v) { return !target || (*target)[std::size_t(v)]; };
  // Starting the ray at t = min_distance is the inward offset that avoids hitting x's own faces.
  double t_near = s.min_distance, t = 0;
  int32_t face = -1;
  for (int crossed = 0; crossed <= kMaxCrossings; ++crossed) {
    face = scene.intersect(start, d, t_near, t);
    if (face < 0) return false;
    if (is_target(mesh.faces(face, 0)) && is_target(mesh.faces(face, 1)) && is_target(mesh.faces(face, 2))) break;
    t_near = t + kCrossingStep;
    face = -1;
  }
  if (face < 0) return false;
  const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(face, 0)).transpose();
  const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(face, 1)).transpose();
  const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(face, 2)).transpose();
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  if (!(normal.norm() > 0) || normal.normalized().dot(d) < s.min_cos) return false;
  // Hit point in double precision: the plane of the face met by the ray (Embree's t is float).
  const double denominator = normal.dot(d);
  const double t_exact = denominator != 0 ? normal.dot(a - start) / denominator : t;
  const Eigen::Vector3d point = start + (std::isfinite(t_exact) ? t_exact : t) * d;
  int32_t partner = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const int32_t v = mesh.faces(face, k);
    const double squared = (mesh.vertices.row(v).transpose() - point).squaredNorm();
    if (squared < best) {
      best = squared;
      partner = v;
    }
  }
  if (partner == int32_t(i)) return false;
  out.partner = partner;
  out.point = point;
  out.distance = (point - x).norm();
  return true;
}

// Ray starts: the vertex itself, except on an open boundary, where the start moves a hair (1 % of
// the way to the centroid of its faces) into the surface. A rim vertex's horizontal pinch would
// otherwise graze the opposite rim exactly along its boundary edge, which float rays may miss.
Vertices ray_starts(const Mesh& mesh) {
  Vertices starts = mesh.vertices;
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(std::size_t(3 * mesh.faces.rows()));
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<char> on_boundary(std::size_t(mesh.vertices.rows()), 0);
  for (std::size_t e = 0; e < edges.size();) {
    std::size_t end = e;
    while (end < edges.size() && edges[end] == edges[e]) ++end;
    if (end - e == 1) on_boundary[std::size_t(edges[e].first)] = on_boundary[std::size_t(edges[e].second)] = 1;
    e = end;
  }
  Vertices centroid_sum = Vertices::Zero(mesh.vertices.rows(), 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(mesh.vertices.rows());
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::RowVector3d c = (mesh.vertices.row(mesh.faces(f, 0)) + mesh.vertices.row(mesh.faces(f, 1)) +
                                  mesh.vertices.row(mesh.faces(f, 2))) / 3.0;
    for (int k = 0; k < 3; ++k) {
      centroid_sum.row(mesh.faces(f, k)) += c;
      count[mesh.faces(f, k)] += 1;
    }
  }
  for (Eigen::Index i = 0; i < starts.rows(); ++i)
    if (on_boundary[std::size_t(i)])
      starts.row(i) += kBoundaryNudge * (centroid_sum.row(i) / count[i] - starts.row(i));
  return starts;
}

}  // namespace

void compute_antipodes(const Mesh& mesh, const AntipodeOptions& options, int32_t* partner, double* hit_point,
                       double* distance, int32_t* rule, int threads, const std::vector<char>* target) {
  const Settings s = settings_of(mesh, options);
  const Eigen::Index nv = mesh.vertices.rows();
  if (mesh.normals.rows() != nv)
    throw Error(Status::internal, "antipodes: the mesh has " + std::to_string(mesh.normals.rows()) +
                                     " normals for " + std::to_string(nv) + " vertices");
  if (nv == 0 || mesh.faces.rows() == 0) throw Error(Status::mesh, "antipodes: the mesh has no faces");
  if (target && target->size() != std::size_t(nv))
    throw Error(Status::internal, "antipodes: the target mask does not have one entry per vertex");
  const RayScene scene(mesh);
  const Vertices starts = ray_starts(mesh);

  parallel_for(Eigen::Index(0), nv, threads, [&](Eigen::Index i) {
    const Eigen::Vector3d n = mesh.normals.row(i).transpose();
    const Eigen::Vector3d start = starts.row(i).transpose();
    Antipode found;
    int32_t how = kAntipodeNone;
    // A rule's partner counts only within max_pinch_width: a wider pinch is no grasp.
    auto try_rule = [&](const Eigen::Vector3d& direction, int32_t rule) {
      Antipode candidate;
      if (!cast(mesh, scene, s, target, i, start, direction, candidate) || candidate.distance > s.max_pinch_width)
        return;
      found = candidate;
      how = rule;
    };
    if (n.allFinite() && n.norm() > 0.5) {
      const Eigen::Vector3d inward = -n.normalized();
      if (s.pinch != kPinchHorizontal) try_rule(inward, kAntipodeNormal);
      if (how == kAntipodeNone && s.pinch != kPinchNormal) {
        const Eigen::Vector3d horizontal = inward - inward.dot(s.up) * s.up;
        if (horizontal.norm() >= kMinHorizontal) try_rule(horizontal.normalized(), kAntipodeHorizontal);
      }
    }
    if (target && !(*target)[std::size_t(i)]) how = kAntipodeNone;
    if (partner) partner[i] = how ? found.partner : -1;
    if (hit_point)
      for (int k = 0; k < 3; ++k) hit_point[3 * i + k] = how ? found.point[k] : std::nan("");
    if (distance) distance[i] = how ? found.distance : std::nan("");
    if (rule) rule[i] = how;
  });
}

}  // namespace tw
