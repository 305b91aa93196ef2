// FCL geometry and queries; the inside test by vertical-ray parity.
#include "gripper/collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <list>
#include <mutex>
#include <set>

#include "base/error.hpp"
#include "gripper/convex_distance.hpp"

namespace tw::gripper {
namespace {

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_of(const Vertices& v, const Faces& f) {
  std::vector<fcl::Vector3d> points(static_cast<size_t>(v.rows()));
  for (Eigen::Index i = 0; i < v.rows(); ++i) points[i] = v.row(i).transpose();
  std::vector<fcl::Triangle> triangles(static_cast<size_t>(f.rows()));
  for (Eigen::Index i = 0; i < f.rows(); ++i) triangles[i] = fcl::Triangle(f(i, 0), f(i, 1), f(i, 2));
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// At most this many sample points of a link's surface: a link metres across (a unit
// mistake, or a hostile URDF) is sampled coarser instead of by the hundred million; the sample
// radius grows with the spacing, so every bound stays conservative.
constexpr double kMaxSamples = 200000;

// Points on every face of a surface (each face split into m^2 similar triangles no longer than
// spacing: every point of a split triangle lies within its longest edge / sqrt(3) of one of its
// vertices, the circumradius of an acute triangle or half the longest edge otherwise) and that radius. The
// spacing widens until the count stays within kMaxSamples.
void sample_surface(const Vertices& v, const Faces& f, double spacing, std::vector<Eigen::Vector3d>& samples,
                    double& radius) {
  std::vector<double> longest(f.rows());
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    longest[t] = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  }
  auto splits = [&](Eigen::Index t) { return std::max(1, static_cast<int>(std::ceil(longest[t] / spacing))); };
  for (;;) {
    double count = 0;
    for (Eigen::Index t = 0; t < f.rows(); ++t) count += 0.5 * (splits(t) + 1.0) * (splits(t) + 2.0);
    if (count <= kMaxSamples || count <= 3.0 * f.rows()) break;
    spacing *= 1.5;
  }
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    const int m = splits(t);
    radius = std::max(radius, longest[t] / (m * std::sqrt(3.0)));
    for (int i = 0; i <= m; ++i)
      for (int j = 0; i + j <= m; ++j) samples.push_back(a + (double(i) / m) * (b - a) + (double(j) / m) * (c - a));
  }
}

// The distinct rows of v less centre, in the order they first appear (a loaded mesh often repeats
// a vertex once per face; GJK's supports, so its distances and nearest points, stay the same).
std::vector<Eigen::Vector3d> distinct_points(const Vertices& v, const Eigen::Vector3d& centre) {
  std::set<std::array<double, 3>> seen;
  std::vector<Eigen::Vector3d> out;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    if (seen.insert({v(i, 0), v(i, 1), v(i, 2)}).second) out.push_back(v.row(i).transpose() - centre);
  return out;
}

fcl::Transform3d to_fcl(const Pose& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

}  // namespace

GripperCollision::GripperCollision(const Model& model) {
  for (size_t l = 0; l < model.links.size(); ++l) {
    if (model.links[l].ignored) continue;
    for (const auto& g : model.links[l].geometry) {
      CollisionElement e;
      e.link = static_cast<int>(l);
      e.origin = g.origin;
      switch (g.shape) {
        case Shape::Box: e.geometry = std::make_shared<fcl::Boxd>(g.size.x(), g.size.y(), g.size.z()); break;
        case Shape::Cylinder: e.geometry = std::make_shared<fcl::Cylinderd>(g.size.x(), g.size.y()); break;
        case Shape::Sphere: e.geometry = std::make_shared<fcl::Sphered>(g.size.x()); break;
        case Shape::Mesh: e.geometry = bvh_of(*g.vertices, *g.faces); break;
      }
      const auto& v = *g.vertices;
      Eigen::Vector3d lo = v.colwise().minCoeff().transpose(), hi = v.colwise().maxCoeff().transpose();
      e.centre = 0.5 * (lo + hi);
      e.radius = 0.5 * (hi - lo).norm();
      e.surface_point = v.row(0).transpose();
      e.points = g.vertices;
      e.half = 0.5 * (hi - lo);
      if (g.shape == Shape::Mesh && is_convex(v, *g.faces))
        e.hull = std::make_shared<std::vector<Eigen::Vector3d>>(distinct_points(v, e.centre));
      std::vector<Eigen::Vector3d> samples;
      double radius = 0;
      sample_surface(v, *g.faces, 0.003, samples, radius);
      // Curved primitives: their tessellation lies inside the surface by less than 0.01 r
      // (cylinder, 24 sides) or 0.08 r (sphere, 8 rings x 16 sectors); the radius grows by more.
      if (g.shape == Shape::Cylinder) radius += 0.02 * g.size.x();
      if (g.shape == Shape::Sphere) radius += 0.1 * g.size.x();
      e.samples = SphereTree(std::move(samples), radius);
      elements.push_back(std::move(e));
    }
  }
}

ObjectCollision::ObjectCollision(MeshPtr mesh) : mesh_(std::move(mesh)) {
  const auto& v = mesh_->vertices;
  const auto& f = mesh_->faces;
  if (f.rows() == 0) throw Error(Status::mesh, "collision: the object mesh " + mesh_->source + " has no faces");
  bvh_ = bvh_of(v, f);
  faces_ = std::make_unique<FaceGrid>(*mesh_);
  box_ = Eigen::AlignedBox3d(v.colwise().minCoeff().transpose(), v.colwise().maxCoeff().transpose());
  // About 8 faces per bin on average.
  bins_ = std::clamp(static_cast<int>(std::sqrt(f.rows() / 8.0)), 1, 256);
  bin_origin_ = box_.min().head<2>();
  bin_size_ = (box_.max().head<2>() - box_.min().head<2>()).cwiseMax(1e-9) / bins_;
  std::vector<std::vector<int32_t>> lists(static_cast<size_t>(bins_) * bins_);
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    Eigen::Vector2d lo = v.row(f(t, 0)).head<2>().transpose(), hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(v.row(f(t, k)).head<2>().transpose());
      hi = hi.cwiseMax(v.row(f(t, k)).head<2>().transpose());
    }
    const int i0 = std::clamp(static_cast<int>((lo.x() - bin_origin_.x()) / bin_size_.x()), 0, bins_ - 1);
    const int i1 = std::clamp(static_cast<int>((hi.x() - bin_origin_.x()) / bin_size_.x()), 0, bins_ - 1);
    const int j0 = std::clamp(static_cast<int>((lo.y() - bin_origin_.y()) / bin_size_.y()), 0, bins_ - 1);
    const int j1 = std::clamp(static_cast<int>((hi.y() - bin_origin_.y()) / bin_size_.y()), 0, bins_ - 1);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) lists[static_cast<size_t>(i) * bins_ + j].push_back(static_cast<int32_t>(t));
  }
  bin_offsets_.assign(lists.size() + 1, 0);
  for (size_t b = 0; b < lists.size(); ++b) bin_offsets_[b + 1] = bin_offsets_[b] + static_cast<int32_t>(lists[b].size());
  bin_faces_.reserve(static_cast<size_t>(bin_offsets_.back()));
  for (const auto& list : lists) bin_faces_.insert(bin_faces_.end(), list.begin(), list.end());
}

const DistanceField& ObjectCollision::field() const {
  std::call_once(field_once_, [this] {
    // 2 mm nodes, coarser for large objects (at most about 4 million nodes); 3 cm around the box.
    const double volume = (box_.sizes().array() + 0.06).prod();
    field_ = std::make_unique<DistanceField>(*mesh_, std::max(0.002, std::cbrt(volume / 4e6)), 0.03);
  });
  return *field_;
}

bool ObjectCollision::inside(const Eigen::Vector3d& p) const {
  if (!box_.contains(p)) return false;
  const int i = std::clamp(static_cast<int>((p.x() - bin_origin_.x()) / bin_size_.x()), 0, bins_ - 1);
  const int j = std::clamp(static_cast<int>((p.y() - bin_origin_.y()) / bin_size_.y()), 0, bins_ - 1);
  const size_t b = static_cast<size_t>(i) * bins_ + j;
  const auto& v = mesh_->vertices;
  const auto& f = mesh_->faces;
  // A tiny fixed shift of the ray off the mesh's edges and vertices (degenerate hits).
  const double qx = p.x() + 1.2345678e-7 * bin_size_.x(), qy = p.y() + 2.3456789e-7 * bin_size_.y();
  auto edge = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
    return (w.x() - u.x()) * (qy - u.y()) - (w.y() - u.y()) * (qx - u.x());
  };
  int crossings = 0;
  for (int32_t k = bin_offsets_[b]; k < bin_offsets_[b + 1]; ++k) {
    const int32_t t = bin_faces_[k];
    const Eigen::Vector3d a = v.row(f(t, 0)), bb = v.row(f(t, 1)), c = v.row(f(t, 2));
    const double e0 = edge(a, bb), e1 = edge(bb, c), e2 = edge(c, a);
    if (!((e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0))) continue;
    const double area = e0 + e1 + e2;
    if (area == 0) continue;
    const double z = (e1 * a.z() + e2 * bb.z() + e0 * c.z()) / area;
    if (z > p.z()) ++crossings;
  }
  return crossings % 2 == 1;
}

ObjectCollisionPtr object_collision(const MeshPtr& mesh) {
  static std::mutex mutex;
  static std::list<ObjectCollisionPtr> recent;  // most recent first, at most 4
  std::lock_guard<std::mutex> lock(mutex);
  for (auto it = recent.begin(); it != recent.end(); ++it)
    if (&(*it)->mesh() == mesh.get()) {
      recent.splice(recent.begin(), recent, it);
      return recent.front();
    }
  recent.push_front(std::make_shared<ObjectCollision>(mesh));
  if (recent.size() > 4) recent.pop_back();
  return recent.front();
}

CollisionHit collides(const GripperCollision& gripper, const ObjectCollision& object, const Pose& root,
                      const std::vector<Pose>& link_poses, const std::vector<bool>* links) {
  CollisionHit hit;
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  fcl::CollisionRequestd request;
  std::vector<const CollisionElement*> near;
  std::vector<Pose> placed;
  for (const auto& e : gripper.elements) {
    if (links && !(*links)[e.link]) continue;
    const Pose t = root * link_poses[e.link] * e.origin;
    // Bounding-sphere pre-check against the object's box.
    if (object.box().exteriorDistance(t * e.centre) > e.radius) continue;
    fcl::CollisionResultd result;
    fcl::collide(e.geometry.get(), to_fcl(t), &object.bvh(), identity, request, result);
    if (result.isCollision()) {
      hit.collides = true;
      hit.link = e.link;
      return hit;
    }
    near.push_back(&e);
    placed.push_back(t);
  }
  // No surface touches: an element is then wholly inside or wholly outside the closed object.
  for (size_t k = 0; k < near.size(); ++k)
    if (object.inside(placed[k] * near[k]->surface_point)) {
      hit.collides = hit.inside = true;
      hit.link = near[k]->link;
      return hit;
    }
  return hit;
}

double lowest_point(const GripperCollision& gripper, const Pose& root, const std::vector<Pose>& link_poses,
                    const Eigen::Vector3d& up, const std::vector<bool>* links) {
  double lowest = INFINITY;
  for (const auto& e : gripper.elements) {
    if (links && !(*links)[e.link]) continue;
    const Pose t = root * link_poses[e.link] * e.origin;
    if ((t * e.centre).dot(up) - e.radius >= lowest) continue;  // its bounding sphere is higher
    const Eigen::Vector3d local_up = t.linear().transpose() * up;
    const double offset = t.translation().dot(up);
    for (Eigen::Index i = 0; i < e.points->rows(); ++i)
      lowest = std::min(lowest, offset + e.points->row(i).dot(local_up));
  }
  return lowest;
}

double element_distance(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                        Eigen::Vector3d* on_element, Eigen::Vector3d* on_object, int* object_face, int hint) {
  const bool box = element.geometry->getNodeType() == fcl::GEOM_BOX;
  if (!box && !element.hull) return fcl_element_distance(element, object, placed, on_element, on_object, object_face);
  const BoxNearest nearest =
      box ? object.faces().box_distance(0.5 * static_cast<const fcl::Boxd&>(*element.geometry).side, placed, hint)
          : object.faces().convex_distance(*element.hull, element.half, placed * Eigen::Translation3d(element.centre), hint);
  if (on_element) *on_element = nearest.on_box;
  if (on_object) *on_object = nearest.on_object;
  if (object_face) *object_face = nearest.face;
  return nearest.distance;
}

double fcl_element_distance(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                            Eigen::Vector3d* on_element, Eigen::Vector3d* on_object, int* object_face) {
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  fcl::distance(element.geometry.get(), to_fcl(placed), &object.bvh(), fcl::Transform3d::Identity(), request, result);
  // FCL gives nearest points in world coordinates for these overloads. A primitive against the
  // object's BVH is computed as (BVH, primitive): the object's face then comes in b1 and the
  // nearest points swap; a mesh element keeps (element, object).
  const bool swapped = result.b2 == fcl::DistanceResultd::NONE;
  if (on_element) *on_element = result.nearest_points[swapped ? 1 : 0];
  if (on_object) *on_object = result.nearest_points[swapped ? 0 : 1];
  if (object_face) *object_face = static_cast<int>(swapped ? result.b1 : result.b2);
  return result.min_distance;
}

double element_lower_bound(const CollisionElement& element, const ObjectCollision& object, const Pose& placed,
                           double enough) {
  const DistanceField& field = object.field();
  const double bound = field.lower_bound(placed * element.centre) - element.radius;
  if (bound > enough) return bound;
  return std::max({bound, element.samples.lower_bound(field, placed, enough), 0.0});
}

double distance(const GripperCollision& gripper, const ObjectCollision& object, const Pose& root,
                const std::vector<Pose>& link_poses, const std::vector<bool>* links, int* link,
                Eigen::Vector3d* on_gripper, Eigen::Vector3d* on_object, int* object_face) {
  const CollisionHit hit = collides(gripper, object, root, link_poses, links);
  if (hit.collides) {
    if (link) *link = hit.link;
    return 0;
  }
  double best = INFINITY;
  for (const auto& e : gripper.elements) {
    if (links && !(*links)[e.link]) continue;
    const Pose t = root * link_poses[e.link] * e.origin;
    if (object.box().exteriorDistance(t * e.centre) - e.radius > best) continue;
    Eigen::Vector3d near_gripper, near_object;
    int face = -1;
    const double d = fcl_element_distance(e, object, t, &near_gripper, &near_object, &face);
    if (d < best) {
      best = std::max(0.0, d);
      if (link) *link = e.link;
      if (on_gripper) *on_gripper = near_gripper;
      if (on_object) *on_object = near_object;
      if (object_face) *object_face = face;
    }
  }
  return best;
}

}  // namespace tw::gripper
