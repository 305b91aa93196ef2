// Hand planner: candidates closed and scored in parallel (each into its own slot, so the result
// does not depend on the thread count), ranked by an estimate, the shortlist re-scored through the
// full coupling, suppressed and truncated.
#include "grasp/hand_planner.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "grasp/ferrari_canny.hpp"
#include "grasp/grasp_set.hpp"

namespace tw::grasp {
namespace {

// splitmix64, for the seeded phases of the sampling.
uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double unit(uint64_t x) { return (mix(x) >> 11) * 0x1.0p-53; }

// One pre-grasp: approach direction (object -> hand), roll and spread, and the back-off index.
struct Candidate {
  Eigen::Vector3d direction;
  double roll, spread;
  int depth;
};

// What every candidate reads.
struct Context {
  const fem::Model& model;
  const fem::StiffnessMap& map;
  const Mesh& mesh;
  const gripper::Hand& hand;
  const gripper::GripperCollision& collision;
  const gripper::ObjectCollision& object;
  const HandPlanOptions& o;
  score::SurfaceFeatures features;
  Eigen::Vector3d up, centre, centroid;
  double radius = 0, reach = 0, ground = -INFINITY, h_min = 0, h_max = 0;
  std::vector<double> backoffs;
};

// Rotation taking the hand's approach axis onto -direction, then rolled about it.
Eigen::Matrix3d orientation(const gripper::Hand& hand, const Eigen::Vector3d& direction, double roll) {
  const Eigen::Matrix3d align = Eigen::Quaterniond::FromTwoVectors(hand.approach, -direction).toRotationMatrix();
  return Eigen::AngleAxisd(roll, -direction).toRotationMatrix() * align;
}

// The vertex of a surface point with the largest barycentric weight.
int32_t main_vertex(const SurfacePoint& p) {
  Eigen::Index k;
  p.weights.maxCoeff(&k);
  return p.vertices[k];
}

// Ferrari-Canny epsilon of the grasp's contacts.
double epsilon_of(const Context& c, const HandGrasp& g) {
  std::vector<Eigen::Vector3d> points, normals;
  for (const auto& contact : g.contacts) {
    points.push_back(contact.surface.point);
    normals.push_back(contact.surface.normal);
  }
  WrenchSpace space;
  space.friction = c.o.friction;
  space.edges = c.o.cone_edges;
  space.centre = c.centroid;
  space.torque_scale = c.radius;
  return ferrari_canny(points, normals, space);
}

// Per-contact S_n and S_c, S_h at the grasp centre, S_d from the given largest deformation; the
// ranking key (its epsilon already set when epsilon_weight > 0).
void score(const Context& c, HandGrasp& g, double largest) {
  const auto& so = c.o.scores;
  g.S_n = g.S_c = 1;
  g.S_n_contact.clear();
  g.S_c_contact.clear();
  g.centre.setZero();
  for (const auto& contact : g.contacts) {
    const int32_t v = main_vertex(contact.surface);
    g.S_n_contact.push_back(score::contact_score(c.features.mean_normal[v], -contact.push, 1.0, so));
    g.S_c_contact.push_back(score::curvature_score(c.features.quadric[v], so));
    g.S_n *= g.S_n_contact.back();
    g.S_c *= g.S_c_contact.back();
    g.centre += contact.surface.point / g.contacts.size();
  }
  g.S_h = score::height_score(g.centre.dot(c.up), c.h_min, c.h_max, so);
  g.S_d = score::deformation_score(largest, so);
  g.S_G = g.S_d * g.S_n * g.S_c * g.S_h;
  g.key = c.o.epsilon_weight > 0 ? g.S_G * std::pow(g.epsilon, c.o.epsilon_weight) : g.S_G;
}

// Largest |u_i| when each contact sees only its own compliance block G_ii (interpolated on the
// diagonal blocks G_aa of the map): the estimate that orders the candidates.
double own_block_deformation(const Context& c, const HandGrasp& g) {
  double largest = 0;
  for (const auto& contact : g.contacts) {
    Eigen::Matrix3d gii = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a)
      gii += contact.surface.weights[a] *
             Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&c.map.compliance[9 * size_t(contact.surface.vertices[a])]);
    largest = std::max(largest, (gii * (-c.o.scores.force * contact.surface.normal)).norm());
  }
  return largest;
}

// Moves the open hand in along -direction from far away until it touches (conservative
// advancement: a translation moves every point by the step), returning that distance of the palm
// centre from the object's centre along direction (NaN: it never touched).
double first_touch(const Context& c, const Eigen::Matrix3d& rotation, const std::vector<Pose>& links,
                   const Eigen::Vector3d& direction) {
  double s = c.radius + c.reach + 0.01, safe = s;
  bool speculative = true;  // Newton steps near contact (closing.hpp), until one overshoots
  const MotionFn motion = [&](const StepElement&, const Eigen::Vector3d&) { return Eigen::Vector3d(-direction); };
  std::vector<StepElement> placed;
  std::vector<int> faces(c.collision.elements.size(), -1);  // per element: its nearest face when last measured
  for (int step = 0; step < 200 && s > -c.radius; ++step) {
    Pose root = Pose::Identity();
    root.linear() = rotation;
    root.translation() = c.centre + s * direction - rotation * c.hand.palm_centre;
    placed.clear();
    for (size_t i = 0; i < c.collision.elements.size(); ++i) {
      const auto& e = c.collision.elements[i];
      placed.push_back({&e, root * links[e.link] * e.origin, 1.0, 0, &faces[i]});
    }
    const StepLimits limits = step_limits(placed, c.object, c.o.closing, speculative ? motion : MotionFn());
    if (limits.overlap) {  // a Newton step overshot: halve back towards the last free distance
      speculative = false;
      s = 0.5 * (s + safe);
      continue;
    }
    safe = s;
    if (limits.gap < c.o.closing.tolerance) return s;
    s -= limits.advance;
  }
  return NAN;
}

// The first touch of a candidate's direction, roll and spread (shared by its back-offs).
double first_touch(const Context& c, const Candidate& k) {
  const auto open = c.hand.model->link_poses(c.hand.joint_values(k.spread, {}));
  return first_touch(c, orientation(c.hand, k.direction, k.roll), open, k.direction);
}

// Closes and scores one pre-grasp backed off from its first touch (NaN: none); false when it is
// rejected (counted in stats).
bool evaluate(const Context& c, const Candidate& k, double touch, HandGrasp& g, HandPlanStats& stats) {
  ++stats.poses;
  const Eigen::Matrix3d rotation = orientation(c.hand, k.direction, k.roll);
  if (!std::isfinite(touch)) {
    ++stats.rejected_start;
    return false;
  }
  g.root.linear() = rotation;
  g.root.translation() = c.centre + (touch + c.backoffs[k.depth]) * k.direction - rotation * c.hand.palm_centre;
  g.spread = k.spread;
  g.approach = -k.direction;
  ClosingStop stop;  // rejected anyway: closing stops early
  stop.needed = c.o.min_contacts > 0 ? static_cast<size_t>(c.o.min_contacts) : c.hand.fingers.size();
  stop.ground = c.ground;
  stop.up = c.up;
  Closure closure = close_hand(c.hand, c.collision, c.object, g.root, k.spread, c.o.closing, stop);
  if (!closure.free_at_start) {
    ++stats.rejected_start;
    return false;
  }
  if (closure.below_ground) {
    ++stats.rejected_ground;
    return false;
  }
  if (closure.missing || closure.contacts.size() < stop.needed) {
    ++stats.rejected_contacts;
    return false;
  }
  if (gripper::collides(c.collision, c.object, g.root, closure.links).collides) {
    ++stats.rejected_collision;
    return false;
  }
  if (c.o.palm_contact) {
    std::vector<bool> palm(c.hand.model->links.size(), false);
    for (int l : c.hand.palm_links) palm[l] = true;
    int link = -1, face = -1;
    Eigen::Vector3d on_palm, on_object;
    const double gap = gripper::distance(c.collision, c.object, g.root, closure.links, &palm, &link, &on_palm, &on_object, &face);
    if (gap < c.o.closing.tolerance && face >= 0) {
      HandContact contact;
      contact.link = link;
      contact.gap = gap;
      contact.surface = surface_point(c.mesh, face, on_object);
      contact.push = g.approach;
      closure.contacts.push_back(contact);
    }
  }
  g.drives = closure.drives;
  g.values = closure.values;
  g.contacts = std::move(closure.contacts);
  if (c.o.epsilon_weight > 0) g.epsilon = epsilon_of(c, g);  // else only for the shortlist
  score(c, g, own_block_deformation(c, g));
  g.estimate = g.S_G;
  ++stats.scored;
  return true;
}

// Indices of grasps (sorted best first) kept by suppression: centres closer than the distance
// with approach axes within the angle count as duplicates.
std::vector<size_t> suppress(const std::vector<HandGrasp>& sorted, const HandPlanOptions& o, int32_t top) {
  std::vector<GraspValues> proxies(sorted.size());
  std::vector<const GraspValues*> pointers;
  for (size_t i = 0; i < sorted.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      proxies[i].centre[a] = sorted[i].centre[a];
      proxies[i].axis[a] = sorted[i].approach[a];
    }
    pointers.push_back(&proxies[i]);
  }
  return suppress_non_maxima(pointers, o.nms_distance, o.nms_angle_deg, top);
}

// Best key first; with closure_first, force-closed grasps (epsilon > 0) before the others.
void sort_by_key(std::vector<HandGrasp>& grasps, bool closure_first = false) {
  std::stable_sort(grasps.begin(), grasps.end(), [closure_first](const HandGrasp& a, const HandGrasp& b) {
    if (closure_first && (a.epsilon > 0) != (b.epsilon > 0)) return a.epsilon > 0;
    return a.key > b.key;
  });
}

// Indices of the candidates (sorted best first) for the full coupling, their epsilon set: the best
// `count` after suppression; with closure_first, force-closed ones first, looked for among up to
// four times as many (the rest filling up in order).
std::vector<size_t> shortlist(const Context& c, std::vector<HandGrasp>& sorted, int32_t count) {
  const auto order = suppress(sorted, c.o, c.o.closure_first ? 4 * count : count);
  std::vector<size_t> closed, open;
  for (size_t i : order) {
    if (closed.size() >= size_t(count)) break;
    if (c.o.epsilon_weight <= 0) sorted[i].epsilon = epsilon_of(c, sorted[i]);
    (!c.o.closure_first || sorted[i].epsilon > 0 ? closed : open).push_back(i);
  }
  for (size_t i = 0; i < open.size() && closed.size() < size_t(count); ++i) closed.push_back(open[i]);
  return closed;
}

}  // namespace

bool map_fits_model(const fem::Model& model, const fem::StiffnessMap& map) {
  const MeshPtr& on = model.transfer ? model.transfer->user_mesh : model.mesh;
  return map.mesh && map.mesh->hash == on->hash && map.compliance.size() == 9 * size_t(on->vertex_count());
}

HandGraspSet plan_hand(const fem::Model& model, const fem::StiffnessMap& map, const gripper::Hand& hand,
                       const gripper::GripperCollision& collision, const HandPlanOptions& o, ProgressFn progress,
                       void* user) {
  // capi checks the options and the map; this guards the room's own callers.
  if (!map_fits_model(model, map))
    throw Error(Status::internal, "hand planner: the stiffness map does not live on the model's mesh");
  // A mid-surface model (issue 15) plans on the mesh the user gave, the map's; the coupling reaches
  // the model through the vertices beneath the contacts.
  const MeshPtr& on = model.transfer ? model.transfer->user_mesh : model.mesh;
  report_progress(progress, user, 0.0, "hand: features");
  const Mesh& mesh = *on;
  const auto object = gripper::object_collision(on);
  Context c{model, map, mesh, hand, collision, *object, o, score::surface_features(mesh, o.scores), {}, {}, {}, 0, 0, -INFINITY, 0, 0, {}};
  c.up = Eigen::Vector3d(o.scores.up[0], o.scores.up[1], o.scores.up[2]).normalized();
  c.centre = 0.5 * (mesh.vertices.colwise().minCoeff() + mesh.vertices.colwise().maxCoeff()).transpose();
  c.centroid = (mesh.areas.transpose() * mesh.vertices).transpose() / mesh.areas.sum();
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    c.radius = std::max(c.radius, (mesh.vertices.row(v).transpose() - c.centroid).norm());
  }
  const auto open = hand.model->link_poses(hand.joint_values(0, {}));
  for (const auto& e : collision.elements)
    c.reach = std::max(c.reach, ((open[e.link] * e.origin * e.centre) - hand.palm_centre).norm() + e.radius);
  if (o.ground) c.ground = (mesh.vertices * c.up).minCoeff();
  score::height_range(mesh, c.up, c.h_min, c.h_max);
  for (int d = 0; d < o.depths; ++d)
    c.backoffs.push_back(o.depths == 1 ? o.clearance : o.clearance + (o.standoff - o.clearance) * d / (o.depths - 1));
  if (o.palm_contact) c.backoffs.insert(c.backoffs.begin(), 0.5 * o.closing.tolerance);

  // Candidates: a Fibonacci sphere (turned about up by a seeded phase) x rolls x spreads x depths;
  // with a ground, directions from below the object's lowest quarter are left out.
  std::vector<Candidate> candidates;
  const double phase = 2 * M_PI * unit(o.seed), roll_phase = 2 * M_PI * unit(o.seed ^ 0x5bd1e995ull) / o.rolls;
  const Eigen::Vector3d e1 = c.up.unitOrthogonal(), e2 = c.up.cross(e1);
  for (int i = 0; i < o.approaches; ++i) {
    const double z = 1 - (2 * i + 1.0) / o.approaches, r = std::sqrt(std::max(0.0, 1 - z * z));
    const double a = phase + i * M_PI * (3 - std::sqrt(5.0));
    const Eigen::Vector3d d = z * c.up + r * (std::cos(a) * e1 + std::sin(a) * e2);
    if (o.ground && z < -0.5) continue;
    for (int r_ = 0; r_ < o.rolls; ++r_)
      for (int s = 0; s < o.spreads; ++s)
        for (int depth = 0; depth < static_cast<int>(c.backoffs.size()); ++depth)
          candidates.push_back({d, roll_phase + 2 * M_PI * r_ / o.rolls,
                                o.spreads == 1 ? 0.0 : hand.spread_max * s / (o.spreads - 1), depth});
  }

  HandGraspSet set;
  std::vector<HandGrasp> slots(candidates.size());
  std::vector<char> kept(candidates.size(), 0);
  std::vector<HandPlanStats> counts(candidates.size());
  // Candidates come in groups of the back-offs of one direction, roll and spread (consecutive).
  const size_t depths = c.backoffs.size(), groups = candidates.size() / depths, batch = 64;
  for (size_t begin = 0; begin < groups; begin += batch) {
    const size_t end = std::min(groups, begin + batch);
    parallel_for(begin, end, o.threads, [&](size_t group) {
      const double touch = first_touch(c, candidates[group * depths]);
      for (size_t i = group * depths; i < (group + 1) * depths; ++i)
        kept[i] = evaluate(c, candidates[i], touch, slots[i], counts[i]);
    });
    report_progress(progress, user, 0.9 * double(end) / double(groups), "hand: closing");
  }
  std::vector<HandGrasp> scored;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const auto& k = counts[i];
    set.stats.poses += k.poses;
    set.stats.rejected_start += k.rejected_start;
    set.stats.rejected_contacts += k.rejected_contacts;
    set.stats.rejected_ground += k.rejected_ground;
    set.stats.rejected_collision += k.rejected_collision;
    set.stats.scored += k.scored;
    if (kept[i]) scored.push_back(std::move(slots[i]));
  }

  // The shortlist (suppressed on the estimate) through the full coupling, then the final order.
  sort_by_key(scored);
  const int32_t top = o.top > 0 ? o.top : static_cast<int32_t>(scored.size());
  set.shortlist = o.shortlist > 0 ? o.shortlist : std::max(30, 3 * top);
  std::vector<HandGrasp> coupled;
  std::vector<std::vector<SurfacePoint>> sets;
  for (size_t i : shortlist(c, scored, set.shortlist)) {
    std::vector<SurfacePoint> points;
    for (const auto& contact : scored[i].contacts) points.push_back(contact.surface);
    if (!onto_model_vertices(model, points)) continue;  // a contact with no model vertex beneath
    coupled.push_back(std::move(scored[i]));
    sets.push_back(std::move(points));
  }
  std::vector<Eigen::MatrixXd> compliances = contact_compliances(model, sets);  // one batched solve
  for (size_t i = 0; i < coupled.size(); ++i) {
    HandGrasp& g = coupled[i];
    g.deformation = deform(std::move(compliances[i]), sets[i], equal_normal_forces(sets[i], o.scores.force));
    score(c, g, g.deformation.largest);
    ++set.stats.coupled;
  }
  sort_by_key(coupled, o.closure_first);
  for (size_t i : suppress(coupled, o, o.top)) set.grasps.push_back(std::move(coupled[i]));

  report_progress(progress, user, 1.0, "hand: done");
  return set;
}

}  // namespace tw::grasp
