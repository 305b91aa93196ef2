// The mid-surface of a solid-walled mesh (midsurface.hpp): outer-face triangles moved halfway
// through the wall, remeshed by CGAL, and CGAL AABB trees for the maps between the layers.
#include "mesh/midsurface.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "base/error.hpp"
#include "mesh/build.hpp"
#include "mesh/clean.hpp"
#include "mesh/remesh.hpp"

namespace tw {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>>>;

// Closest-point queries on a triangle mesh: the triangle and barycentric coordinates of the
// nearest surface point.
class ClosestPoint {
 public:
  ClosestPoint(const Vertices& vertices, const Faces& faces) : vertices_(vertices), faces_(faces) {
    triangles_.reserve(std::size_t(faces.rows()));
    for (Eigen::Index f = 0; f < faces.rows(); ++f) triangles_.emplace_back(point(f, 0), point(f, 1), point(f, 2));
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }
  // Nearest triangle to q and the barycentric coordinates of the nearest point in it.
  int32_t query(const Eigen::Vector3d& q, Eigen::Vector3d& barycentric) const {
    const auto [p, it] = tree_.closest_point_and_primitive(Point(q.x(), q.y(), q.z()));
    const int32_t f = int32_t(it - triangles_.begin());
    barycentric = barycentric_of(f, Eigen::Vector3d(p.x(), p.y(), p.z()));
    return f;
  }

 private:
  Point point(Eigen::Index f, int k) const {
    const auto v = vertices_.row(faces_(f, k));
    return Point(v[0], v[1], v[2]);
  }
  // Barycentric coordinates of p (on triangle f) by areas, clamped to the triangle.
  Eigen::Vector3d barycentric_of(int32_t f, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d a = vertices_.row(faces_(f, 0)).transpose(), b = vertices_.row(faces_(f, 1)).transpose(),
                          c = vertices_.row(faces_(f, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area = n.squaredNorm();
    if (!(area > 0)) return Eigen::Vector3d(1, 0, 0);
    Eigen::Vector3d w((c - b).cross(p - b).dot(n), (a - c).cross(p - c).dot(n), 0);
    w /= area;
    w = w.cwiseMax(0.0);
    w[2] = std::max(0.0, 1 - w[0] - w[1]);
    return w / w.sum();
  }

  const Vertices& vertices_;
  const Faces& faces_;
  std::vector<Triangle> triangles_;
  Tree tree_;
};

// Mean edge length of a mesh's faces.
double mean_edge(const Vertices& v, const Faces& f) {
  double sum = 0;
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    for (int k = 0; k < 3; ++k) sum += (v.row(f(i, k)) - v.row(f(i, (k + 1) % 3))).norm();
  return f.rows() ? sum / double(3 * f.rows()) : 0.0;
}

// True for the vertices of the outer layer: the outer face and the lip or solid vertices next to
// it (without them the base disc and a flared rim come apart from the wall at their edges).
bool in_outer_layer(const WallAnalysis& walls, int32_t v) {
  return walls.wall_class[std::size_t(v)] == kWallOuter || walls.outer_neighbour[std::size_t(v)] >= 0;
}

// The outer layer's triangles with each vertex at its wall midpoint (a lip or solid vertex moves
// inward by half its outer neighbour's wall), the largest connected piece, and the measured wall
// per vertex; outer vertices left off are marked solid in wall_class.
void outer_layer(const Mesh& mesh, const WallAnalysis& walls, Vertices& vertices, Faces& faces,
                 std::vector<double>& thickness, std::vector<int32_t>& wall_class) {
  const int32_t nv = mesh.vertex_count();
  std::vector<int32_t> face_ids;
  for (int32_t f = 0; f < mesh.face_count(); ++f)
    if (in_outer_layer(walls, mesh.faces(f, 0)) && in_outer_layer(walls, mesh.faces(f, 1)) &&
        in_outer_layer(walls, mesh.faces(f, 2)))
      face_ids.push_back(f);
  faces.resize(Eigen::Index(face_ids.size()), 3);
  for (std::size_t k = 0; k < face_ids.size(); ++k) faces.row(Eigen::Index(k)) = mesh.faces.row(face_ids[k]);
  split_components(faces, true);
  std::vector<int32_t> index(std::size_t(nv), -1);
  std::vector<int32_t> kept;
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int32_t& slot = index[std::size_t(faces(f, k))];
      if (slot < 0) {
        slot = int32_t(kept.size());
        kept.push_back(faces(f, k));
      }
      faces(f, k) = slot;
    }
  vertices.resize(Eigen::Index(kept.size()), 3);
  thickness.resize(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const int32_t v = kept[k];
    if (walls.wall_class[std::size_t(v)] == kWallOuter) {
      const Eigen::Vector3d opposite = Eigen::Vector3d::Map(&walls.opposite[3 * std::size_t(v)]);
      vertices.row(Eigen::Index(k)) = 0.5 * (mesh.vertices.row(v) + opposite.transpose());
      thickness[k] = walls.thickness[std::size_t(v)];
    } else {
      thickness[k] = walls.thickness[std::size_t(walls.outer_neighbour[std::size_t(v)])];
      vertices.row(Eigen::Index(k)) = mesh.vertices.row(v) - 0.5 * thickness[k] * mesh.normals.row(v);
    }
  }
  for (int32_t v = 0; v < nv; ++v)
    if (wall_class[std::size_t(v)] == kWallOuter && index[std::size_t(v)] < 0) wall_class[std::size_t(v)] = kWallSolid;
}

}  // namespace

MidSurface build_midsurface(const Mesh& mesh, const WallAnalysis& walls, const MidSurfaceSettings& settings) {
  const int32_t nv = mesh.vertex_count();
  if (walls.wall_class.size() != std::size_t(nv))
    throw Error(Status::internal, "mid-surface: the wall analysis belongs to another mesh");
  if (!walls.solid_walled)
    throw Error(Status::mesh, "mid-surface of " + mesh.source + ": the mesh has no solid wall to build from (" +
                                 walls.summary + ")");
  if (!(std::isfinite(settings.target_edge) && settings.target_edge >= 0))
    throw Error(Status::invalid_argument, "mid-surface: target_edge must be >= 0 metres (0 = the mesh's mean edge)");
  MidSurface out;
  out.wall_class = walls.wall_class;
  Vertices layer_vertices;
  Faces layer_faces;
  std::vector<double> layer_thickness;
  outer_layer(mesh, walls, layer_vertices, layer_faces, layer_thickness, out.wall_class);
  if (layer_faces.rows() < 4)
    throw Error(Status::mesh, "mid-surface of " + mesh.source + ": the outer face has no connected piece to build from (" +
                                 walls.summary + ")");

  // Remesh a copy for the finite elements; the layer itself carries the measured wall.
  Vertices vertices = layer_vertices;
  Faces faces = layer_faces;
  const double target = settings.target_edge > 0 ? settings.target_edge : mean_edge(mesh.vertices, mesh.faces);
  remesh_isotropic(vertices, faces, target, settings.remesh_iterations, settings.feature_angle_deg);
  auto mid = std::make_shared<Mesh>();
  vertex_normals_and_areas(vertices, faces, mid->normals, mid->areas);
  mid->hash = mesh_hash(vertices, faces);
  mid->report = mesh.report;
  mid->report.input_vertices = int32_t(layer_vertices.rows());
  mid->report.input_faces = int32_t(layer_faces.rows());
  mid->report.remeshed = 1;
  mid->report.target_edge = target;
  mid->report.quality_before = triangle_quality(layer_vertices, layer_faces);
  mid->report.quality_after = triangle_quality(vertices, faces);
  const Topology topology = analyse_topology(faces, int32_t(vertices.rows()));
  mid->report.boundary_edges = topology.boundary_edges;
  mid->report.boundary_loops = topology.boundary_loops;
  mid->report.nonmanifold_edges = topology.nonmanifold_edges;
  mid->report.nonmanifold_vertices = topology.nonmanifold_vertices;
  mid->report.watertight = topology.watertight;
  const Eigen::RowVector3d extent = vertices.colwise().maxCoeff() - vertices.colwise().minCoeff();
  for (int k = 0; k < 3; ++k) mid->report.extent[k] = extent[k];
  mid->vertices = std::move(vertices);
  mid->faces = std::move(faces);
  mid->source = mesh.source + " (mid-surface)";

  // The measured wall at each mid-surface vertex, from the layer beneath it.
  const ClosestPoint layer(layer_vertices, layer_faces);
  out.thickness.resize(std::size_t(mid->vertex_count()));
  for (int32_t v = 0; v < mid->vertex_count(); ++v) {
    Eigen::Vector3d w;
    const int32_t f = layer.query(mid->vertices.row(v).transpose(), w);
    out.thickness[std::size_t(v)] = w[0] * layer_thickness[std::size_t(layer_faces(f, 0))] +
                                    w[1] * layer_thickness[std::size_t(layer_faces(f, 1))] +
                                    w[2] * layer_thickness[std::size_t(layer_faces(f, 2))];
  }

  // Every original vertex onto the mid-surface: through its wall midpoint where it has one.
  const ClosestPoint surface(mid->vertices, mid->faces);
  out.triangle.resize(std::size_t(nv));
  out.barycentric.resize(3 * std::size_t(nv));
  out.point.resize(3 * std::size_t(nv));
  for (int32_t v = 0; v < nv; ++v) {
    Eigen::Vector3d q = mesh.vertices.row(v).transpose();
    if (std::isfinite(walls.thickness[std::size_t(v)]))
      q = 0.5 * (q + Eigen::Vector3d::Map(&walls.opposite[3 * std::size_t(v)]));
    Eigen::Vector3d w;
    const int32_t f = surface.query(q, w);
    out.triangle[std::size_t(v)] = f;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      out.barycentric[3 * std::size_t(v) + k] = w[k];
      p += w[k] * mid->vertices.row(mid->faces(f, k)).transpose();
    }
    Eigen::Vector3d::Map(&out.point[3 * std::size_t(v)]) = p;
  }
  out.mesh = std::move(mid);
  return out;
}

}  // namespace tw
