// Hands (issue 12): the Barrett hand's fingers and drives from its URDF and the shipped override,
// closing onto a cylinder, the multi-contact deformation against the stiffness map and direct
// solves, mutual influence of three contacts, and Ferrari-Canny epsilon.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "mesh/primitives.hpp"
#include "fem/model.hpp"
#include "fem/stiffness_map.hpp"
#include "grasp/closing.hpp"
#include "grasp/ferrari_canny.hpp"
#include "grasp/multi_contact.hpp"
#include "gripper/hand.hpp"
#include "internal_mesh_shapes.hpp"
#include "test_support.hpp"

namespace {

const std::string kBarrett = "grippers/barrett_hand/bhand_model.urdf";
const std::string kBarrettConfig = std::string(TW_SOURCE_DIR) + "/grippers/barrett_hand/bhand_model.gripper.json";

tw::gripper::HandPtr barrett(bool with_override) {
  tw::gripper::GripperOptions o;
  if (with_override) o.config_path = kBarrettConfig;
  return tw::gripper::load_hand(tw_test::asset(kBarrett), o);
}

int joint(const tw::gripper::Hand& h, const char* name) { return h.model->joint_index(name); }

// A base-clamped PET cylinder (R 30 mm, H 100 mm, 0.35 mm wall) and its stiffness map.
struct Cylinder {
  tw::MeshPtr mesh;
  tw::fem::ModelPtr model;
  tw::fem::StiffnessMapPtr map;
};

// The default model (base-clamped) of a mesh and its stiffness map.
Cylinder with_map(tw::MeshPtr mesh) {
  Cylinder out;
  out.mesh = std::move(mesh);
  tw::fem::ModelOptions o;
  out.model = tw::fem::build_model(out.mesh, o, nullptr, nullptr);
  tw::fem::StiffnessOptions so;
  out.map = tw::fem::compute_stiffness_map(*out.model, so, nullptr, nullptr);
  return out;
}

// A base-clamped ring-stiffened cup (issue 12): R 30 mm at the base, 80 mm tall, wall flared by
// 0.1 rad, a 3 mm roll at the rim, default material and wall.
const Cylinder& bead_cup() {
  static const Cylinder c = [] {
    auto mesh = std::make_shared<tw::Mesh>(tw_test::bead_cup(0.03, 0.08, 0.1, 0.003, 48, 8, 24, 10));
    mesh->source = "ring-stiffened cup";
    return with_map(mesh);
  }();
  return c;
}

const Cylinder& cylinder() {
  static const Cylinder c = with_map(tw::capped_cylinder(0.03, 0.1, 48, 16, "cylinder"));
  return c;
}

tw::grasp::SurfacePoint at_vertex(const tw::Mesh& mesh, int32_t v) {
  tw::grasp::SurfacePoint p;
  p.vertices = {v, v, v};
  p.weights = Eigen::Vector3d(1, 0, 0);
  p.point = mesh.vertices.row(v).transpose();
  p.normal = mesh.normals.row(v).transpose();
  return p;
}

// The vertex nearest to the wall point at height z, angle phi (radians) and radius r.
int32_t wall_vertex(const tw::Mesh& mesh, double z, double phi, double r = 0.03) {
  const Eigen::Vector3d want(r * std::cos(phi), r * std::sin(phi), z);
  int32_t best = 0;
  for (int32_t v = 0; v < mesh.vertex_count(); ++v)
    if ((mesh.vertices.row(v).transpose() - want).norm() < (mesh.vertices.row(best).transpose() - want).norm()) best = v;
  return best;
}

// Point loads -force n at each contact's vertices (split by the weights), solved directly.
std::vector<double> direct_solve(const tw::fem::Model& model, const std::vector<tw::grasp::SurfacePoint>& points,
                                 const Eigen::VectorXd& forces) {
  std::vector<int32_t> ids;
  std::vector<double> loads;
  for (size_t i = 0; i < points.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (points[i].weights[a] > 0) {
        ids.push_back(points[i].vertices[a]);
        for (int k = 0; k < 3; ++k) loads.push_back(points[i].weights[a] * forces[3 * i + k]);
      }
  return tw::fem::solve_contacts(model, ids, loads);
}

Eigen::Vector3d read_back(const std::vector<double>& u, const tw::grasp::SurfacePoint& p) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) out += p.weights[a] * Eigen::Vector3d(&u[3 * size_t(p.vertices[a])]);
  return out;
}

}  // namespace

TEST(Hand, BarrettFingersSpreadAndCouplingFromTheUrdfAndTheOverride) {
  TW_REQUIRE_ASSETS();
  const auto derived = barrett(false);
  ASSERT_EQ(derived->fingers.size(), 3u);
  EXPECT_EQ(derived->approach, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(derived->spread.size(), 2u) << "fingers 1 and 2 spread about the palm axis";
  const auto h = barrett(true);
  ASSERT_EQ(h->fingers.size(), 3u);
  EXPECT_EQ(h->derivation, "override " + kBarrettConfig);
  int spread_fingers = 0;
  for (const auto& f : h->fingers) {
    ASSERT_EQ(f.closing.size(), 2u) << f.name;
    EXPECT_DOUBLE_EQ(f.closing[0].rate, -1.0);
    EXPECT_DOUBLE_EQ(f.closing[1].rate, -0.3333);
    spread_fingers += f.spread >= 0;
    EXPECT_NEAR(f.drive_max, 2.44, 1e-12) << "the medial joint reaches its limit last";
  }
  EXPECT_EQ(spread_fingers, 2);
  EXPECT_DOUBLE_EQ(h->spread_max, 3.14);
  // Drives move medial and distal together and stay inside the limits.
  const auto v = h->joint_values(1.0, {1.0, 2.0, 10.0});
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_1_prox_joint")], -1.0);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_2_prox_joint")], 1.0);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_1_med_joint")], -1.0);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_1_dist_joint")], -0.3333);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_2_dist_joint")], -0.6666);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_3_med_joint")], -2.44);
  EXPECT_DOUBLE_EQ(v[joint(*h, "finger_3_dist_joint")], -0.785);
}

TEST(Hand, ParallelJawUrdfIsNotAHandAndAMissingOverrideIsNamed) {
  TW_REQUIRE_ASSETS();
  tw::gripper::GripperOptions o;
  EXPECT_THROW(tw::gripper::load_hand(tw_test::asset("grippers/franka_panda_hand/panda_hand.urdf"), o), tw::Error)
      << "one finger chain driven, the other a mimic: not a hand";
  o.config_path = std::string(TW_SOURCE_DIR) + "/grippers/barrett_hand/missing.json";
  try {
    tw::gripper::load_hand(tw_test::asset(kBarrett), o);
    FAIL() << "a missing override file must be refused";
  } catch (const tw::Error& e) {
    EXPECT_EQ(e.status(), tw::Status::io);
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

TEST(Hand, BarrettClosesOnACylinderWithEveryFingerTouchingInsideItsLimits) {
  TW_REQUIRE_ASSETS();
  const auto h = barrett(true);
  const tw::gripper::GripperCollision collision(*h->model);
  const auto& c = cylinder();
  const auto object = tw::gripper::object_collision(c.mesh);
  // From above, palm 2 cm over the top, spread 60 degrees (fingers about 120 degrees apart).
  tw::gripper::Pose root = tw::gripper::Pose::Identity();
  root.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  root.translation() = Eigen::Vector3d(0, 0, 0.1 + 0.02) - root.linear() * h->palm_centre;
  const auto closure = tw::grasp::close_hand(*h, collision, *object, root, M_PI / 3, {});
  ASSERT_TRUE(closure.free_at_start);
  ASSERT_EQ(closure.contacts.size(), 3u);
  for (const auto& contact : closure.contacts) {
    EXPECT_LT(contact.gap, 5e-4);
    EXPECT_NEAR(std::hypot(contact.surface.point.x(), contact.surface.point.y()), 0.03, 1e-3) << "on the wall";
    EXPECT_GT(contact.push.dot(-contact.surface.normal), 0.3) << "the finger pushes into the wall";
  }
  for (size_t j = 0; j < h->model->joints.size(); ++j) {
    EXPECT_GE(closure.values[j], h->model->joints[j].lower - 1e-12);
    EXPECT_LE(closure.values[j], h->model->joints[j].upper + 1e-12);
  }
  EXPECT_FALSE(tw::gripper::collides(collision, *object, root, closure.links).collides);
}

// Tolerance 1e-10 relative: two contacts at a vertex and its antipode are the map's paired load
// case from the same factorization.
TEST(MultiContact, TwoContactsAtAVertexAndItsAntipodeEqualTheMapsPairedResultTo1e10) {
  const auto& c = cylinder();
  const int32_t x = wall_vertex(*c.mesh, 0.05, 0.3), y = c.map->partner[x];
  ASSERT_GE(y, 0);
  ASSERT_EQ(c.map->rule[x], tw::kAntipodeNormal);
  const std::vector<tw::grasp::SurfacePoint> points = {at_vertex(*c.mesh, x), at_vertex(*c.mesh, y)};
  const auto d = tw::grasp::deform(*c.model, points, tw::grasp::equal_normal_forces(points, c.map->force));
  const Eigen::Vector3d ux(&c.map->displacement[3 * size_t(x)]), uy(&c.map->partner_displacement[3 * size_t(x)]);
  EXPECT_LT((d.displacements.head<3>() - ux).norm(), 1e-10 * ux.norm());
  EXPECT_LT((d.displacements.tail<3>() - uy).norm(), 1e-10 * ux.norm());
  EXPECT_NEAR(d.coupling(0, 1), d.coupling(1, 0), 1e-12 * d.coupling(0, 0)) << "Maxwell-Betti";
}

// Tolerance 1e-8 relative: u = G f of three contacts (one inside a face) against a direct solve of
// the model under the same loads split over the face's vertices.
TEST(MultiContact, ThreeContactsEqualADirectSolveUnderTheSameLoadsTo1e8) {
  const auto& c = cylinder();
  const auto& mesh = *c.mesh;
  std::vector<tw::grasp::SurfacePoint> points = {at_vertex(mesh, wall_vertex(mesh, 0.05, 0)),
                                                 at_vertex(mesh, wall_vertex(mesh, 0.05, 2 * M_PI / 3))};
  const int face = 700;
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) inside += (a == 0 ? 0.5 : 0.25) * mesh.vertices.row(mesh.faces(face, a)).transpose();
  points.push_back(tw::grasp::surface_point(mesh, face, inside));
  EXPECT_NEAR(points.back().weights[0], 0.5, 1e-12);
  const Eigen::VectorXd f = tw::grasp::equal_normal_forces(points, 7.0);
  const auto d = tw::grasp::deform(*c.model, points, f);
  const auto u = direct_solve(*c.model, points, f);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d want = read_back(u, points[i]);
    EXPECT_LT((d.displacements.segment<3>(3 * i) - want).norm(), 1e-8 * want.norm()) << "contact " << i;
  }
}

// Tolerance 1e-12 relative: 50 contact sets (one inside a face each, 450 columns, so more than one
// batched solve) through contact_compliances against each set solved alone.
TEST(MultiContact, BatchedCompliancesEqualEachSetSolvedAloneTo1e12) {
  const auto& c = cylinder();
  const auto& mesh = *c.mesh;
  std::vector<std::vector<tw::grasp::SurfacePoint>> sets;
  for (int s = 0; s < 50; ++s) {
    const double phi = 2 * M_PI * s / 50, z = 0.02 + 0.001 * s;
    std::vector<tw::grasp::SurfacePoint> points = {at_vertex(mesh, wall_vertex(mesh, z, phi)),
                                                   at_vertex(mesh, wall_vertex(mesh, z, phi + 2.0))};
    const int face = (37 * s) % static_cast<int>(mesh.faces.rows());
    Eigen::Vector3d inside = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) inside += (a == 0 ? 0.5 : 0.25) * mesh.vertices.row(mesh.faces(face, a)).transpose();
    points.push_back(tw::grasp::surface_point(mesh, face, inside));
    sets.push_back(points);
  }
  const auto batched = tw::grasp::contact_compliances(*c.model, sets);
  ASSERT_EQ(batched.size(), sets.size());
  for (size_t s = 0; s < sets.size(); ++s) {
    const Eigen::MatrixXd alone = tw::grasp::contact_compliance(*c.model, sets[s]);
    ASSERT_GT(alone.norm(), 0);
    EXPECT_LE((batched[s] - alone).norm(), 1e-12 * alone.norm()) << "set " << s;
  }
}

// Three equal loads at 120 degrees at height z on a wall of radius r there: each contact's
// deflection against an independent solve (tolerance 1e-8 relative), and against the sum of three
// separate pinches (each contact with its antipode, the two-finger view), which must differ by
// more than 1 % because the three contacts influence each other without the antipodes' loads.
void three_contacts_against_separate_pinches(const Cylinder& c, double z, double r) {
  const auto& mesh = *c.mesh;
  std::vector<tw::grasp::SurfacePoint> points;
  for (int i = 0; i < 3; ++i) points.push_back(at_vertex(mesh, wall_vertex(mesh, z, 2 * M_PI * i / 3, r)));
  const double force = 10;
  const Eigen::VectorXd f = tw::grasp::equal_normal_forces(points, force);
  const auto together = tw::grasp::deform(*c.model, points, f);
  const auto direct = direct_solve(*c.model, points, f);
  std::vector<Eigen::Vector3d> summed(3, Eigen::Vector3d::Zero());
  for (int j = 0; j < 3; ++j) {  // pinch j: contact j and its antipode, read at every contact
    const int32_t v = points[j].vertices[0], y = c.map->partner[v];
    ASSERT_GE(y, 0);
    const std::vector<tw::grasp::SurfacePoint> pinch = {points[j], at_vertex(mesh, y)};
    const auto u = direct_solve(*c.model, pinch, tw::grasp::equal_normal_forces(pinch, force));
    for (int i = 0; i < 3; ++i) summed[i] += read_back(u, points[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d want = read_back(direct, points[i]);
    std::printf("%s contact %d: three contacts |u| = %.5f mm (independent solve %.5f mm), sum of separate pinches %.5f mm\n",
                mesh.source.c_str(), i, 1e3 * together.magnitudes[i], 1e3 * want.norm(), 1e3 * summed[i].norm());
    EXPECT_LT((together.displacements.segment<3>(3 * i) - want).norm(), 1e-8 * want.norm());
    EXPECT_GT((together.displacements.segment<3>(3 * i) - summed[i]).norm(), 0.01 * want.norm())
        << "the pinches' antipode loads are not part of the three-contact grasp";
  }
}

TEST(MultiContact, ThreeContactsAt120DegreesDifferFromTheSumOfSeparatePinches) {
  three_contacts_against_separate_pinches(cylinder(), 0.07, 0.03);
}

// The case: the ring-stiffened cup, contacts at 60 mm (radius 30 + 60 tan 0.1 mm).
TEST(MultiContact, ThreeContactsAt120DegreesOnARingStiffenedCupDifferFromTheSumOfSeparatePinches) {
  three_contacts_against_separate_pinches(bead_cup(), 0.06, 0.03 + 0.06 * std::tan(0.1));
}

namespace {
// Three contacts 120 degrees apart on a 30 mm ring about z, normals outward.
void ring_contacts(std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals) {
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    points.emplace_back(0.03 * std::cos(a), 0.03 * std::sin(a), 0.0);
    normals.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
}
}  // namespace

TEST(FerrariCanny, ZeroWhenNotForceClosedPositiveGrowingWithFrictionAndInvariantUnderRigidMotion) {
  std::vector<Eigen::Vector3d> points, normals;
  ring_contacts(points, normals);
  tw::grasp::WrenchSpace space;
  space.torque_scale = 0.05;
  space.friction = 0;
  EXPECT_EQ(tw::grasp::ferrari_canny(points, normals, space), 0.0) << "frictionless: nothing resists a vertical force";
  double previous = 0;
  for (double mu : {0.2, 0.5, 1.0}) {
    space.friction = mu;
    const double e = tw::grasp::ferrari_canny(points, normals, space);
    EXPECT_GT(e, previous) << "mu " << mu;
    previous = e;
  }
  const Eigen::Isometry3d motion(Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  std::vector<Eigen::Vector3d> moved_points, moved_normals;
  for (int i = 0; i < 3; ++i) {
    moved_points.push_back(motion * points[i]);
    moved_normals.push_back(motion.linear() * normals[i]);
  }
  tw::grasp::WrenchSpace moved = space;
  moved.centre = motion * space.centre;
  EXPECT_NEAR(tw::grasp::ferrari_canny(moved_points, moved_normals, moved), previous, 1e-12);
  // Contacts confined to one half of a sphere (every normal with z > 0) cannot push it down.
  std::vector<Eigen::Vector3d> cap_points, cap_normals;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * i / 5;
    const Eigen::Vector3d n(0.6 * std::cos(a), 0.6 * std::sin(a), 0.8);
    cap_points.push_back(0.03 * n);
    cap_normals.push_back(n);
  }
  space.friction = 0.5;
  EXPECT_EQ(tw::grasp::ferrari_canny(cap_points, cap_normals, space), 0.0);
}

// The force test that spares qhull (a force-closed grasp needs forces that positively span
// space): false for contacts on one half of a sphere and for frictionless contacts in a plane,
// true for three at 120 degrees with friction; on 2000 random contact sets it never says true
// where a direction with every force on its positive side exists (found among 4000 random ones),
// and it says false on most of those it calls false by such a found direction too.
TEST(FerrariCanny, ForcesSpanSpaceOnlyWhenNoPlaneHoldsThemOnOneSide) {
  tw::grasp::WrenchSpace space;
  space.torque_scale = 0.05;
  auto spans = [&](const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals) {
    return tw::grasp::forces_span_space(tw::grasp::contact_wrenches(points, normals, space));
  };
  std::vector<Eigen::Vector3d> ring_points, ring_normals, cap_points, cap_normals;
  ring_contacts(ring_points, ring_normals);
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    const Eigen::Vector3d n(0.6 * std::cos(a), 0.6 * std::sin(a), 0.8);
    cap_points.push_back(0.03 * n);
    cap_normals.push_back(n);
  }
  EXPECT_TRUE(spans(ring_points, ring_normals));
  EXPECT_FALSE(spans(cap_points, cap_normals));
  space.friction = 0;
  EXPECT_FALSE(spans(ring_points, ring_normals));
  space.friction = 0.5;
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  auto direction = [&] { return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized(); };
  int open = 0, confirmed = 0;
  for (int k = 0; k < 2000; ++k) {
    std::vector<Eigen::Vector3d> points, normals;
    for (int i = 0; i < 3; ++i) {
      normals.push_back(direction());
      points.push_back(0.03 * normals.back());
    }
    const auto w = tw::grasp::contact_wrenches(points, normals, space);
    bool one_side = false;
    for (int d = 0; d < 4000 && !one_side; ++d) one_side = ((direction().transpose() * w.topRows<3>()).array() > 1e-9).all();
    const bool span = tw::grasp::forces_span_space(w);
    ASSERT_FALSE(span && one_side) << k;
    open += !span;
    confirmed += !span && one_side;
  }
  std::printf("%d of 2000 random sets do not span, %d of them confirmed by a random direction\n", open, confirmed);
  EXPECT_GT(open, 200);
  EXPECT_GT(confirmed, 0.9 * open);
}

// Contacts a hair apart (three at 120 degrees, each repeated 3 or 4 times, copy k moved by
// k (1, -2, 3) 1e-11 or 1e-9 m) stop qhull without merging (topology and precision errors), and at
// 1e-9 with its default merging too (a wide merge): epsilon still comes out, that of the three
// contacts alone to 1e-6.
TEST(FerrariCanny, NearlyCoincidentContactsStillGiveTheirEpsilon) {
  std::vector<Eigen::Vector3d> points, normals;
  ring_contacts(points, normals);
  tw::grasp::WrenchSpace space;
  space.torque_scale = 0.05;
  space.centre = Eigen::Vector3d(0.001, 0.002, 0.003);
  const double alone = tw::grasp::ferrari_canny(points, normals, space);
  ASSERT_GT(alone, 0.1);
  for (double apart : {1e-11, 1e-9})
    for (int copies : {3, 4}) {
      std::vector<Eigen::Vector3d> near_points, near_normals;
      for (int c = 0; c < copies; ++c)
        for (int i = 0; i < 3; ++i) {
          near_points.push_back(points[i] + apart * c * Eigen::Vector3d(1, -2, 3));
          near_normals.push_back(normals[i]);
        }
      double epsilon = -1;
      ASSERT_NO_THROW(epsilon = tw::grasp::ferrari_canny(near_points, near_normals, space)) << copies << " " << apart;
      EXPECT_NEAR(epsilon, alone, 1e-6) << copies << " copies " << apart << " m apart";
    }
}
