// Two-contact ranking with ideal point tips, grasp frames and non-maximum suppression.
#include "grasp/point_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::grasp {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d row3(const std::vector<double>& a, int32_t i) {
  return Eigen::Vector3d(a[3 * size_t(i)], a[3 * size_t(i) + 1], a[3 * size_t(i) + 2]);
}

void put3(double* out, const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

}  // namespace

void write_pose(const Eigen::Vector3d& x_axis, const Eigen::Vector3d& z_axis, const Eigen::Vector3d& origin,
                double pose[16]) {
  const Eigen::Vector3d y_axis = z_axis.cross(x_axis);
  for (int r = 0; r < 3; ++r) {
    pose[4 * r + 0] = x_axis[r];
    pose[4 * r + 1] = y_axis[r];
    pose[4 * r + 2] = z_axis[r];
    pose[4 * r + 3] = origin[r];
  }
  pose[12] = pose[13] = pose[14] = 0.0;
  pose[15] = 1.0;
}

std::vector<size_t> suppress_non_maxima(const std::vector<const GraspValues*>& sorted, double distance,
                                        double angle_deg, int32_t top) {
  std::vector<size_t> kept;
  const double cos_angle = std::cos(angle_deg * M_PI / 180.0);
  for (size_t i = 0; i < sorted.size(); ++i) {
    if (top > 0 && kept.size() >= static_cast<size_t>(top)) break;
    const Eigen::Vector3d c(sorted[i]->centre), a(sorted[i]->axis);
    bool suppressed = false;
    for (size_t k : kept) {
      const Eigen::Vector3d ck(sorted[k]->centre), ak(sorted[k]->axis);
      if ((c - ck).norm() < distance && std::abs(a.dot(ak)) > cos_angle) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

ForceWindow force_window(const Eigen::Vector3d& axis, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2,
                         double deformation, const RankOptions& o) {
  ForceWindow window;
  // Finger 1 pushes along +axis against inward normal -n1; finger 2 along -axis against -n2.
  double capacity = 0;  // friction force per newton of grip left to carry the weight
  bool in_cones = true;
  for (const double cos_t : {-axis.dot(n1), axis.dot(n2)}) {
    const double c = std::clamp(cos_t, -1.0, 1.0), s = std::sqrt(std::max(0.0, 1.0 - c * c));
    if (c <= 0 || s > o.friction * c) in_cones = false;
    capacity += o.friction * c - s;
  }
  const double weight = o.mass * kGravity;
  window.min = !in_cones ? kInf : weight == 0 ? 0.0 : capacity > 0 ? weight / capacity : kInf;
  window.max = deformation > 0 ? o.scores.force * o.scores.delta_max / deformation : kInf;
  return window;
}

Eigen::Vector3d point_contact_approach(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                       const Eigen::Vector3d& up, const Eigen::Vector3d& centre_point,
                                       double min_offset) {
  Eigen::Vector3d r = centre - centre_point;
  r -= r.dot(up) * up;  // from the centre line out to the grasp centre, horizontal
  Eigen::Vector3d z = -r - (-r).dot(axis) * axis;
  if (z.norm() > min_offset) return z.normalized();
  z = up.cross(axis);
  if (z.norm() < 1e-6) {  // a vertical closing axis: any direction perpendicular to it
    z = axis.cross(std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  }
  z.normalize();
  return z.dot(r) > 0 ? Eigen::Vector3d(-z) : z;
}

GraspSet rank_point_contacts(const fem::StiffnessMap& map, const RankOptions& o, RankStats* stats) {
  if (!map.mesh) throw Error(Status::invalid_argument, "point-contact ranking: the stiffness map has no mesh");
  const Mesh& mesh = *map.mesh;
  const int32_t nv = mesh.vertex_count();
  if (map.partner.size() != size_t(nv) || map.displacement.size() != 3 * size_t(nv))
    throw Error(Status::invalid_argument, "point-contact ranking: the stiffness map's partner/displacement arrays "
                                         "do not match its mesh of " + std::to_string(nv) + " vertices");
  const score::ScoreOptions& so = o.scores;
  const score::SurfaceFeatures features = score::surface_features(mesh, so);
  const Eigen::Vector3d up = Eigen::Vector3d(so.up[0], so.up[1], so.up[2]).stableNormalized();
  double h_min, h_max;
  score::height_range(mesh, up, h_min, h_max);
  // The object's centre line: the up axis through the area-weighted centroid of the vertices.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double area = 0, max_radius = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const double a = mesh.areas.size() == nv ? mesh.areas[v] : 1.0;
    centroid += a * mesh.vertices.row(v).transpose();
    area += a;
  }
  centroid /= area > 0 ? area : 1.0;
  for (int32_t v = 0; v < nv; ++v) {
    Eigen::Vector3d r = mesh.vertices.row(v).transpose() - centroid;
    max_radius = std::max(max_radius, (r - r.dot(up) * up).norm());
  }
  const double scale = map.force > 0 ? so.force / map.force : 1.0;  // linear: u scales with F
  const bool have_partner_u = map.partner_displacement.size() == 3 * size_t(nv);
  const bool have_flags = map.flags.size() == size_t(nv);

  // One slot per vertex x that owns its pair (x, y(x)); the owner is the smaller id when the
  // partner relation is mutual.
  std::vector<GraspValues> slots(nv);
  std::vector<char> made(nv, 0);
  parallel_blocks(nv, so.threads, int32_t(256), [&](int32_t begin, int32_t end) {
    for (int32_t x = begin; x < end; ++x) {
      const int32_t y = map.partner[x];
      if (y < 0 || y >= nv || y == x) continue;
      if (map.partner[y] == x && y < x) continue;
      if (have_flags && ((map.flags[x] | map.flags[y]) & (fem::kMapClamped | fem::kMapInner))) continue;
      const Eigen::Vector3d px = mesh.vertices.row(x).transpose(), py = mesh.vertices.row(y).transpose();
      const double width = (py - px).norm();
      if (!(width > 0) || width > o.max_width) continue;
      const double ux = row3(map.displacement, x).norm();
      const double uy = have_partner_u ? row3(map.partner_displacement, x).norm() : 0.0;
      const double deformation = scale * std::max(ux, uy);
      if (!std::isfinite(deformation)) continue;
      const Eigen::Vector3d axis = (py - px) / width, centre = 0.5 * (px + py);
      const Eigen::Vector3d nx = mesh.normals.row(x).transpose(), ny = mesh.normals.row(y).transpose();
      GraspValues& g = slots[x];
      g.width = width;
      put3(g.contact, px);
      put3(g.contact + 3, py);
      put3(g.normal, nx);
      put3(g.normal + 3, ny);
      put3(g.centre, centre);
      put3(g.axis, axis);
      g.overlap[0] = g.overlap[1] = 1.0;  // an ideal point tip always touches fully
      // Finger 1 pushes along +axis: its outward direction is -axis; finger 2's is +axis.
      g.S_n_contact[0] = score::contact_score(features.mean_normal[x], -axis, g.overlap[0], so);
      g.S_n_contact[1] = score::contact_score(features.mean_normal[y], axis, g.overlap[1], so);
      g.S_c_contact[0] = score::curvature_score(features.quadric[x], so);
      g.S_c_contact[1] = score::curvature_score(features.quadric[y], so);
      g.S_d = score::deformation_score(deformation, so);
      g.S_n = g.S_n_contact[0] * g.S_n_contact[1];
      g.S_c = g.S_c_contact[0] * g.S_c_contact[1];
      g.S_h = score::height_score(centre.dot(up), h_min, h_max, so);
      g.S_G = g.S_d * g.S_n * g.S_c * g.S_h;
      g.deformation = deformation;
      g.force = so.force;
      const ForceWindow window = force_window(axis, nx, ny, deformation, o);
      g.force_min = window.min;
      g.force_max = window.max;
      g.feasible = std::isfinite(window.min) && window.min <= window.max;
      g.vertex[0] = x;
      g.vertex[1] = y;
      g.joint_count = 0;
      write_pose(axis, point_contact_approach(centre, axis, up, centroid, 0.05 * max_radius), centre, g.pose);
      std::copy(g.pose, g.pose + 16, g.grasp_frame);  // ideal tips: the root is the grasp frame
      made[x] = 1;
    }
  });

  size_t candidates = 0, feasible = 0;
  std::vector<const GraspValues*> sorted;
  for (int32_t x = 0; x < nv; ++x) {
    if (!made[x]) continue;
    ++candidates;
    feasible += slots[x].feasible;
    if (!o.feasible_only || slots[x].feasible) sorted.push_back(&slots[x]);
  }
  std::sort(sorted.begin(), sorted.end(), [](const GraspValues* a, const GraspValues* b) {
    return a->S_G != b->S_G ? a->S_G > b->S_G : a->vertex[0] < b->vertex[0];
  });
  const std::vector<size_t> kept = suppress_non_maxima(sorted, o.nms_distance, o.nms_angle_deg, o.top);

  GraspSet set;
  set.grasps.reserve(kept.size());
  for (size_t k : kept) set.grasps.push_back(Grasp{*sorted[k], {}, {}, nullptr});
  if (stats) *stats = {candidates, feasible};
  return set;
}

}  // namespace tw::grasp
