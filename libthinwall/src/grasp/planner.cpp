// Gripper planner: pairs from the point-contact ranking (their S_d, S_c, S_h are the gripper's
// too), evaluated best bound first in batches until the top N after suppression is settled.
#include "grasp/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "grasp/point_contacts.hpp"
#include "mesh/neighbours.hpp"
#include "plugin/registry.hpp"
#include "score/scores.hpp"

namespace tw::grasp {
namespace {

using gripper::Pose;

// Largest offset (m) of a partner vertex from the normals' line for the mean-normal closing axis.
constexpr double kObliquePartner = 0.003;

// splitmix64: a seeded, platform-independent hash for the per-pair approach phase.
uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void write_matrix(const Pose& p, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = p.matrix()(r, c);
}

// Everything a pair evaluation reads; shared by the worker threads.
struct Context {
  const fem::StiffnessMap& map;
  const Mesh& mesh;
  const gripper::Gripper& gripper;
  const gripper::GripperCollision& collision;
  const gripper::ObjectCollision& object;
  const plugin::ContactModel& contact;
  const PointIndex& index;
  const PlanOptions& o;
  double step, query_radius;
  Eigen::Vector3d up;
  double ground;  // height of the support plane along up (-inf: none)
};

// Counts of one pair's evaluation (summed afterwards in pair order).
struct PairResult {
  std::vector<Grasp> grasps;
  PlanStats stats;
};

// The gripper's configuration at an opening width: link poses, pad frames and TCP (root frame).
struct Configuration {
  std::vector<double> values;
  std::vector<Pose> links;
  std::array<Pose, 2> pads;
  Pose tcp_inverse;
};

Configuration configure(const gripper::Gripper& g, double width) {
  Configuration out;
  out.values = g.joint_values(g.joint_for_width(width));
  out.links = g.model->link_poses(out.values);
  out.pads = {g.pad_frame(0, out.links), g.pad_frame(1, out.links)};
  Pose tcp = Pose::Identity();
  tcp.translation() = 0.5 * (out.pads[0].translation() + out.pads[1].translation());
  tcp.linear().col(0) = g.closing;
  tcp.linear().col(1) = g.approach.cross(g.closing);
  tcp.linear().col(2) = g.approach;
  out.tcp_inverse = tcp.inverse();
  return out;
}

// How far a rigid face centred at `at` (rotation `face`: x width, y height, z push direction)
// stands back along z when seated on the surface points under it (<= 0: the most protruding point
// under the face lies that far in front of the nominal contact plane).
double seat(const Context& c, const std::vector<int32_t>& ids, const Eigen::Vector3d& at, const Eigen::Matrix3d& face,
            double width, double height) {
  double lowest = 0;
  for (int32_t id : ids) {
    const Eigen::Vector3d local = face.transpose() * (c.mesh.vertices.row(id).transpose() - at);
    if (std::fabs(local.x()) <= 0.5 * width && std::fabs(local.y()) <= 0.5 * height &&
        c.mesh.normals.row(id).dot(face.col(2)) < 0)
      lowest = std::min(lowest, local.z());
  }
  return lowest;
}

// Contact patch of pad i (pose pad_pose, object points `ids` near its contact) by the contact
// plugin: the grasp's overlap, pad S_n (patch-weighted normal) and effective normal of that pad.
void touch(const Context& c, const std::vector<int32_t>& ids, int i, const Pose& pad_pose, const Eigen::Vector3d& axis,
           GraspValues& d) {
  const auto& g = c.gripper;
  const score::ScoreOptions& so = c.o.rank.scores;
  std::vector<double> points, normals, areas, weights(ids.size());
  int32_t self = 0;
  for (size_t j = 0; j < ids.size(); ++j) {
    if (ids[j] == d.vertex[i]) self = static_cast<int32_t>(j);
    for (int a = 0; a < 3; ++a) {
      points.push_back(c.mesh.vertices(ids[j], a));
      normals.push_back(c.mesh.normals(ids[j], a));
    }
    areas.push_back(c.mesh.areas[ids[j]]);
  }
  tw_contact_query query{};
  query.struct_size = sizeof query;
  write_matrix(pad_pose, query.pad_pose);
  query.pad_width = g.pads[i].width;
  query.pad_height = g.pads[i].height;
  query.force = so.force;
  query.point_count = static_cast<int32_t>(ids.size());
  query.points = points.data();
  query.normals = normals.data();
  query.areas = areas.data();
  query.contact_index = self;
  tw_contact_result result{};
  result.struct_size = sizeof result;
  result.weights = weights.data();
  c.contact.patch(query, result);
  Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < ids.size(); ++j) mean_normal += weights[j] * c.mesh.normals.row(ids[j]).transpose();
  d.overlap[i] = result.overlap;
  d.S_n_contact[i] = score::contact_score(mean_normal, i == 0 ? Eigen::Vector3d(-axis) : axis, result.overlap, so);
  for (int a = 0; a < 3; ++a) d.normal[3 * i + a] = result.normal[a];
}

PairResult evaluate(const Context& c, const GraspValues& candidate) {
  PairResult out;
  const auto& g = c.gripper;
  // Flat pads close along the surface normals: where they oppose and the partner vertex sits
  // obliquely across within a few millimetres (a thin wall pinched from both sides), the axis is
  // their mean and contact 2 the point of the partner's side on the line through contact 1.
  GraspValues pair = candidate;
  const Eigen::Vector3d y(pair.contact + 3), n1(pair.normal), n2(pair.normal + 3);
  const Eigen::Vector3d x1(pair.contact);
  Eigen::Vector3d axis(pair.axis);
  if (n1.dot(n2) < -0.5) {
    const Eigen::Vector3d mean = (n2 - n1).normalized();
    if ((x1 + (y - x1).dot(mean) * mean - y).norm() < kObliquePartner) axis = mean;
  }
  const double w = (y - x1).dot(axis);
  if (!(w >= g.width_min && w <= g.width_max)) return out;
  const Eigen::Vector3d x2 = x1 + w * axis;
  pair.width = w;
  for (int a = 0; a < 3; ++a) {
    pair.contact[3 + a] = x2[a];
    pair.axis[a] = axis[a];
  }
  const Configuration nominal = configure(g, w);
  const std::array<std::vector<int32_t>, 2> near = {c.index.within(x1, c.query_radius), c.index.within(y, c.query_radius)};

  // Approach directions: perpendicular to the axis, starting from the up axis, phase from the seed.
  Eigen::Vector3d u = c.up - c.up.dot(axis) * axis;
  if (u.norm() < 1e-6) u = axis.unitOrthogonal();
  u.normalize();
  const Eigen::Vector3d v = axis.cross(u);
  const int K = c.o.approaches;
  const double phase = (mix(c.o.seed ^ mix(static_cast<uint64_t>(pair.vertex[0]))) >> 11) * 0x1.0p-53 * 2 * M_PI / K;

  for (int k = 0; k < K; ++k) {
    const double theta = phase + 2 * M_PI * k / K;
    const Eigen::Vector3d z = std::cos(theta) * u + std::sin(theta) * v;
    Pose frame = Pose::Identity();
    frame.linear().col(0) = axis;
    frame.linear().col(1) = z.cross(axis);
    frame.linear().col(2) = z;
    // Close the fingers onto the object: each rigid face seats on the most protruding surface
    // point under it (on a concave wall the face's edges touch first), which widens the closed
    // opening and shifts the TCP along the axis.
    const Eigen::Matrix3d to_object = frame.linear() * nominal.tcp_inverse.linear();
    const double s1 = seat(c, near[0], x1, to_object * nominal.pads[0].linear(), g.pads[0].width, g.pads[0].height);
    const double s2 = seat(c, near[1], x2, to_object * nominal.pads[1].linear(), g.pads[1].width, g.pads[1].height);
    const double closed_width = w - s1 - s2;
    if (closed_width > g.width_max) continue;
    frame.translation() = 0.5 * (x1 + x2) + 0.5 * (s1 - s2) * axis;
    const Configuration closed = s1 == 0 && s2 == 0 ? nominal : configure(g, closed_width);
    const Pose root = frame * closed.tcp_inverse;
    const auto pregrasp = g.link_poses_at(std::min(closed_width + c.o.pregrasp_margin, g.width_max));
    const auto clear = g.link_poses_at(std::min(closed_width + 2 * c.o.contact_clearance, g.width_max));

    ++out.stats.poses_checked;
    const auto start = std::chrono::steady_clock::now();
    bool ok = true;
    // The support plane: the gripper's lowest point over the closed pose, the pre-grasp and the
    // approach (a straight line: its ends bound it) stays above the ground.
    Pose back_end = root;
    back_end.translation() -= c.o.approach_distance * z;
    if (std::min({gripper::lowest_point(c.collision, root, pregrasp, c.up),
                  gripper::lowest_point(c.collision, root, clear, c.up),
                  gripper::lowest_point(c.collision, back_end, pregrasp, c.up)}) < c.ground) {
      ++out.stats.rejected_ground;
      ok = false;
    } else if (gripper::collides(c.collision, c.object, root, pregrasp).collides) {
      ++out.stats.rejected_pregrasp;
      ok = false;
    } else if (gripper::collides(c.collision, c.object, root, clear).collides) {
      ++out.stats.rejected_closed;
      ok = false;
    } else {
      for (double s = c.step; s <= c.o.approach_distance + 1e-12; s += c.step) {
        Pose back = root;
        back.translation() -= s * z;
        if (gripper::collides(c.collision, c.object, back, pregrasp).collides) {
          ++out.stats.rejected_approach;
          ok = false;
          break;
        }
      }
    }
    out.stats.collision_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!ok) continue;
    ++out.stats.collision_free;

    // Contact patches of both pads; S_n from the patch-weighted normal and the overlap.
    Grasp grasp;
    GraspValues& d = grasp.data;
    d = pair;
    d.width = closed_width;
    for (int a = 0; a < 3; ++a) d.centre[a] = frame.translation()[a];
    for (int i = 0; i < 2; ++i) touch(c, near[i], i, root * closed.pads[i], axis, d);
    d.S_n = d.S_n_contact[0] * d.S_n_contact[1];
    d.S_G = d.S_d * d.S_n * d.S_c * d.S_h;
    const ForceWindow window = force_window(axis, Eigen::Vector3d(d.normal), Eigen::Vector3d(d.normal + 3),
                                            d.deformation, c.o.rank);
    d.force_min = window.min;
    d.force_max = window.max;
    d.feasible = std::isfinite(window.min) && window.min <= window.max;
    write_matrix(root, d.pose);
    write_matrix(frame, d.grasp_frame);
    d.joint_count = static_cast<int32_t>(closed.values.size());
    for (size_t j = 0; j < closed.values.size(); ++j) {
      grasp.joint_names.push_back(g.model->joints[j].name);
      grasp.joint_values.push_back(closed.values[j]);
    }
    out.grasps.push_back(std::move(grasp));
  }
  return out;
}

}  // namespace

GraspSet plan(const fem::StiffnessMap& map, const gripper::Gripper& gripper, const gripper::GripperCollision& collision,
              const PlanOptions& o, ProgressFn progress, void* user, PlanStats* stats_out) {
  if (!map.mesh) throw Error(Status::invalid_argument, "gripper planner: the stiffness map has no mesh");
  const Mesh& mesh = *map.mesh;
  report_progress(progress, user, 0.0, "pairs");

  // Every pair of the map within the gripper's range, scored as point contacts.
  RankOptions rank = o.rank;
  rank.top = 0;
  rank.nms_distance = 0;
  rank.feasible_only = 0;
  rank.max_width = gripper.width_max;
  RankStats pair_stats;
  const GraspSet pairs = rank_point_contacts(map, rank, &pair_stats);
  // The gripper changes only S_n (<= min(1, w_n) per finger): an upper bound of each pair's S_G.
  const double s_n_max = std::min(1.0, o.rank.scores.w_n);
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < pairs.grasps.size(); ++i) {
    const GraspValues& p = pairs.grasps[i].data;
    if (p.width < gripper.width_min || p.width > gripper.width_max) continue;
    order.emplace_back(p.S_d * p.S_c * p.S_h * s_n_max * s_n_max, i);
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (o.max_pairs > 0 && order.size() > static_cast<size_t>(o.max_pairs)) order.resize(static_cast<size_t>(o.max_pairs));

  // The contact model: the named plugin, point_tip for faces without area, flat_pad otherwise.
  const bool point_faces = !(gripper.pads[0].width * gripper.pads[0].height > 0);
  const std::string contact_name = !o.contact.empty() ? o.contact : point_faces ? "point_tip" : "flat_pad";
  const std::string& contact_config = o.contact_config;
  const plugin::ContactModel contact(plugin::find(contact_name), contact_config);

  const PointIndex index(mesh.vertices);
  const auto object = gripper::object_collision(map.mesh);
  double step = o.approach_step;
  if (step == 0) step = std::clamp(0.5 * std::min(gripper.pads[0].height, gripper.pads[1].height), 0.002, 0.01);
  double half_diagonal = 0;
  for (const auto& pad : gripper.pads) half_diagonal = std::max(half_diagonal, 0.5 * std::hypot(pad.width, pad.height));
  const Eigen::Vector3d up = Eigen::Vector3d(o.rank.scores.up[0], o.rank.scores.up[1], o.rank.scores.up[2]).stableNormalized();
  Context c{map, mesh, gripper, collision, *object, contact, index, o, step,
            std::max(o.rank.scores.radius, half_diagonal + 0.002), up,
            o.ground ? (mesh.vertices * up).minCoeff() : -INFINITY};

  PlanStats stats;
  stats.pairs = order.size();
  stats.approach_step = step;
  stats.contact = {contact.library().name(), contact.library().path(), contact.library().table().abi_version,
                   contact_config};
  stats.pair_options = rank;
  stats.pair_stats = pair_stats;
  stats.pair_kept = pairs.grasps.size();
  std::vector<Grasp> evaluated;
  std::vector<size_t> kept;
  std::vector<const GraspValues*> sorted;
  const size_t batch = 64;
  for (size_t begin = 0; begin < order.size(); begin += batch) {
    const size_t end = std::min(order.size(), begin + batch);
    std::vector<PairResult> results(end - begin);
    parallel_for(size_t(begin), end, o.threads, [&](size_t i) { results[i - begin] = evaluate(c, pairs.grasps[order[i].second].data); });
    for (auto& r : results) {
      stats.pairs_evaluated += 1;
      stats.poses_checked += r.stats.poses_checked;
      stats.rejected_pregrasp += r.stats.rejected_pregrasp;
      stats.rejected_approach += r.stats.rejected_approach;
      stats.rejected_closed += r.stats.rejected_closed;
      stats.rejected_ground += r.stats.rejected_ground;
      stats.collision_free += r.stats.collision_free;
      stats.collision_seconds += r.stats.collision_seconds;
      for (auto& g : r.grasps)
        if (!o.rank.feasible_only || g.data.feasible) evaluated.push_back(std::move(g));
    }
    // Best first (ties: pair order, then approach order, both fixed), suppressed, top kept.
    std::vector<size_t> by_score(evaluated.size());
    for (size_t i = 0; i < by_score.size(); ++i) by_score[i] = i;
    std::stable_sort(by_score.begin(), by_score.end(),
                     [&](size_t a, size_t b) { return evaluated[a].data.S_G > evaluated[b].data.S_G; });
    sorted.clear();
    for (size_t i : by_score) sorted.push_back(&evaluated[i].data);
    kept = suppress_non_maxima(sorted, o.rank.nms_distance, o.rank.nms_angle_deg, o.rank.top);
    for (size_t& k : kept) k = by_score[k];
    report_progress(progress, user, double(end) / double(order.size()), "poses");
    // Settled: the N-th kept grasp scores at least the bound of every pair not yet evaluated.
    if (o.rank.top > 0 && kept.size() >= static_cast<size_t>(o.rank.top) && end < order.size() &&
        evaluated[kept.back()].data.S_G >= order[end].first)
      break;
  }

  GraspSet set;
  for (size_t k : kept) set.grasps.push_back(evaluated[k]);
  if (stats_out) *stats_out = stats;
  report_progress(progress, user, 1.0, "done");
  return set;
}

}  // namespace tw::grasp
