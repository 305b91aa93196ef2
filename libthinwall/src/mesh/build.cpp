// build_mesh: the cleaning pipeline, the unit check, optional remeshing, derived per-vertex data.
#include "mesh/build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "mesh/clean.hpp"
#include "mesh/remesh.hpp"

namespace tw {
namespace {

// A number in 4 significant digits for messages.
std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

Eigen::Vector3d extent_of(const Vertices& vertices) {
  return (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).transpose();
}

// Refuses a mesh whose largest bounding-box side lies outside [min_extent, max_extent].
void check_units(const Eigen::Vector3d& extent, const MeshOptions& options, const std::string& source) {
  const double largest = extent.maxCoeff();
  const std::string box = "the bounding box is " + num(extent[0]) + " x " + num(extent[1]) + " x " +
                          num(extent[2]) + " m (scale " + num(options.scale) + ")";
  if (largest > options.max_extent)
    throw Error(Status::mesh, source + ": " + box + ": its largest side, " + num(largest) +
                                 " m, exceeds max_extent " + num(options.max_extent) +
                                 " m. Is the file in millimetres? Then set the scale option to 0.001 "
                                 "(check_units = 0 skips this check)");
  if (largest < options.min_extent)
    throw Error(Status::mesh, source + ": " + box + ": its largest side, " + num(largest) +
                                 " m, is below min_extent " + num(options.min_extent) +
                                 " m. Is the object really this small? Check the scale option (e.g. "
                                 "scale 1 for a file already in metres, 1000 for kilometres; "
                                 "check_units = 0 skips this check)");
}

// Fills the topology fields of the report from the finished faces.
void report_topology(const Faces& faces, int32_t vertex_count, MeshReport& report) {
  const Topology t = analyse_topology(faces, vertex_count);
  report.boundary_edges = t.boundary_edges;
  report.boundary_loops = t.boundary_loops;
  report.nonmanifold_edges = t.nonmanifold_edges;
  report.nonmanifold_vertices = t.nonmanifold_vertices;
  report.watertight = t.watertight ? 1 : 0;
}

// Total area of the faces (m^2).
double surface_area(const Vertices& vertices, const Faces& faces) {
  double area = 0;
  for (int64_t f = 0; f < faces.rows(); ++f)
    area += 0.5 * (vertices.row(faces(f, 1)) - vertices.row(faces(f, 0)))
                      .cross(vertices.row(faces(f, 2)) - vertices.row(faces(f, 0)))
                      .norm();
  return area;
}

// Remeshing to an edge whose expected triangle count would exceed this is refused.
constexpr double kMaxRemeshFaces = 5e6;

void remesh(Vertices& vertices, Faces& faces, const MeshOptions& options, const std::string& source,
            MeshReport& report) {
  const double diagonal = extent_of(vertices).norm();
  const double target = options.target_edge > 0 ? options.target_edge : diagonal / 60;
  const double area = surface_area(vertices, faces);
  const double expected = area / (std::sqrt(3.0) / 4 * target * target);
  if (expected > kMaxRemeshFaces)
    throw Error(Status::invalid_argument, source + ": target edge " + num(target) + " m would give about " +
                                             num(expected) + " triangles on a surface of " + num(area) +
                                             " m^2 (limit " + num(kMaxRemeshFaces) + "); choose a longer edge");
  remesh_isotropic(vertices, faces, target, options.remesh_iterations, options.feature_angle_deg);
  remove_unreferenced_vertices(vertices, faces);
  if (faces.rows() == 0) throw Error(Status::mesh, source + ": remeshing left no faces");
  report.remeshed = 1;
  report.target_edge = target;
}

}  // namespace

void check_arrays(const Vertices& vertices, const Faces& faces, const std::string& source, Status status) {
  if (vertices.rows() == 0) throw Error(status, source + ": the mesh has no vertices");
  if (faces.rows() == 0) throw Error(status, source + ": the mesh has no faces");
  if (vertices.rows() > std::numeric_limits<int32_t>::max() || faces.rows() > std::numeric_limits<int32_t>::max())
    throw Error(status, source + ": more than 2^31 vertices or faces");
  for (int64_t v = 0; v < vertices.rows(); ++v)
    if (!vertices.row(v).allFinite())
      throw Error(status, source + ": vertex " + std::to_string(v) + " has a non-finite coordinate (" +
                              num(vertices(v, 0)) + ", " + num(vertices(v, 1)) + ", " + num(vertices(v, 2)) + ")");
  for (int64_t f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) < 0 || faces(f, k) >= vertices.rows())
        throw Error(status, source + ": face " + std::to_string(f) + " uses vertex " + std::to_string(faces(f, k)) +
                                ", but vertex indices run from 0 to " + std::to_string(vertices.rows() - 1));
}

MeshPtr build_mesh(Vertices vertices, Faces faces, const MeshOptions& options, const std::string& source) {
  check_arrays(vertices, faces, source, Status::mesh);
  MeshReport report;
  report.input_vertices = static_cast<int32_t>(vertices.rows());
  report.input_faces = static_cast<int32_t>(faces.rows());
  const double diagonal = extent_of(vertices).norm();
  if (!(diagonal > 0))
    throw Error(Status::mesh, source + ": all " + std::to_string(vertices.rows()) + " vertices coincide");

  // Every step may leave nothing (all faces degenerate, duplicated, ...): stop at the first
  // that does, naming it, instead of handing an empty mesh to the next one.
  auto require_faces_after = [&](const char* step) {
    if (faces.rows() > 0) return;
    throw Error(Status::mesh, source + ": no faces left after " + step + " (" + std::to_string(report.input_faces) +
                                 " input faces: " + std::to_string(report.degenerate_faces_removed) +
                                 " degenerate and " + std::to_string(report.duplicate_faces_removed) +
                                 " duplicate faces removed)");
  };
  if (options.clean) {
    if (options.weld)
      report.welded_vertices = weld_vertices(
          vertices, faces, options.weld_tolerance > 0 ? options.weld_tolerance : 1e-6 * diagonal);
    if (options.drop_degenerate) report.degenerate_faces_removed = drop_degenerate_faces(vertices, faces);
    require_faces_after("dropping degenerate faces");
    if (options.drop_duplicate_faces) report.duplicate_faces_removed = drop_duplicate_faces(faces);
    require_faces_after("dropping duplicate faces");
    const ComponentCount components = split_components(faces, options.keep_largest_component != 0);
    report.components = components.components;
    report.components_removed = components.removed;
    report.faces_in_removed_components = components.faces_removed;
    if (options.orient) report.faces_flipped = orient_faces(vertices, faces);
    remove_unreferenced_vertices(vertices, faces);
    require_faces_after("cleaning");
  } else {
    report.components = split_components(faces, false).components;
  }
  if (!(surface_area(vertices, faces) > 0))
    throw Error(Status::mesh, source + ": every one of the " + std::to_string(faces.rows()) +
                                 " faces has zero area (collinear or repeated corners)");

  const Eigen::Vector3d extent = extent_of(vertices);
  if (options.check_units) check_units(extent, options, source);
  for (int k = 0; k < 3; ++k) report.extent[k] = extent[k];
  report.quality_before = triangle_quality(vertices, faces);
  if (options.remesh) remesh(vertices, faces, options, source, report);
  report.quality_after = report.remeshed ? triangle_quality(vertices, faces) : report.quality_before;
  report_topology(faces, static_cast<int32_t>(vertices.rows()), report);

  auto mesh = std::make_shared<Mesh>();
  vertex_normals_and_areas(vertices, faces, mesh->normals, mesh->areas);
  mesh->hash = mesh_hash(vertices, faces);
  mesh->vertices = std::move(vertices);
  mesh->faces = std::move(faces);
  mesh->report = report;
  mesh->source = source;
  return mesh;
}

void vertex_normals_and_areas(const Vertices& vertices, const Faces& faces, Vertices& normals,
                              Eigen::VectorXd& areas) {
  normals = Vertices::Zero(vertices.rows(), 3);
  areas = Eigen::VectorXd::Zero(vertices.rows());
  for (int64_t f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d p[3] = {vertices.row(faces(f, 0)), vertices.row(faces(f, 1)), vertices.row(faces(f, 2))};
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = cross.norm();
    if (!(twice_area > 0)) continue;
    const Eigen::Vector3d normal = cross / twice_area;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      normals.row(faces(f, k)) += angle * normal.transpose();
      areas[faces(f, k)] += twice_area / 6;
    }
  }
  for (int64_t v = 0; v < normals.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;  // zero where no face with an area touches v
  }
}

TriangleQuality triangle_quality(const Vertices& vertices, const Faces& faces) {
  TriangleQuality q{};
  const int64_t nf = faces.rows();
  if (nf == 0) return q;
  constexpr double kDegrees = 180.0 / 3.14159265358979323846;
  q.min_angle_deg = 180;
  int64_t above = 0;
  for (int64_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d p[3] = {vertices.row(faces(f, 0)), vertices.row(faces(f, 1)), vertices.row(faces(f, 2))};
    double smallest = 180, longest = 0, perimeter = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      smallest = std::min(smallest, std::atan2(u.cross(w).norm(), u.dot(w)) * kDegrees);
      longest = std::max(longest, u.norm());
      perimeter += u.norm();
    }
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    // longest / (2 sqrt(3) r) with inradius r = 2 area / perimeter.
    const double aspect = area > 0 ? longest * perimeter / (4 * std::sqrt(3.0) * area)
                                   : std::numeric_limits<double>::infinity();
    q.min_angle_deg = std::min(q.min_angle_deg, smallest);
    q.mean_min_angle_deg += smallest;
    if (smallest >= 20) ++above;
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, aspect);
    q.mean_aspect_ratio += aspect;
    q.mean_edge += perimeter / 3;
  }
  q.mean_min_angle_deg /= nf;
  q.mean_aspect_ratio /= nf;
  q.mean_edge /= nf;
  q.fraction_above_20deg = static_cast<double>(above) / nf;
  return q;
}

std::string mesh_hash(const Vertices& vertices, const Faces& faces) {
  uint64_t h = 14695981039346656037ull;
  auto mix = [&h](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  const int64_t counts[2] = {static_cast<int64_t>(vertices.rows()), static_cast<int64_t>(faces.rows())};
  mix(counts, sizeof counts);
  mix(vertices.data(), sizeof(double) * vertices.size());
  mix(faces.data(), sizeof(int32_t) * faces.size());
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace tw
