// Epsilon through qhull's reentrant library: hull facets are oriented outwards with unit normals,
// so a facet's distance from the origin is minus its offset.
#include "grasp/ferrari_canny.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Dense>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "base/error.hpp"

namespace tw::grasp {

Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Eigen::Vector3d>& points,
                                                          const std::vector<Eigen::Vector3d>& normals,
                                                          const WrenchSpace& space) {
  const int per = space.friction > 0 ? space.edges : 1;
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, static_cast<Eigen::Index>(points.size()) * per);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d inward = -normals[i].normalized(), arm = points[i] - space.centre;
    // The cone's first edge direction moves with the object: from the arm, else from the next
    // contact's normal, each made orthogonal to the inward normal.
    const Eigen::Vector3d next = normals[(i + 1) % normals.size()].normalized();
    Eigen::Vector3d t1 = inward.unitOrthogonal();
    for (const Eigen::Vector3d& guide : {Eigen::Vector3d(arm / std::max(arm.norm(), 1e-300)), next}) {
      const Eigen::Vector3d part = guide - guide.dot(inward) * inward;
      if (part.norm() > 1e-9) {
        t1 = part.normalized();
        break;
      }
    }
    const Eigen::Vector3d t2 = inward.cross(t1);
    for (int e = 0; e < per; ++e) {
      const double a = 2 * M_PI * e / per;
      const Eigen::Vector3d f = inward + space.friction * (std::cos(a) * t1 + std::sin(a) * t2);
      const Eigen::Index c = static_cast<Eigen::Index>(i) * per + e;
      w.col(c).head<3>() = f;
      w.col(c).tail<3>() = arm.cross(f) / space.torque_scale;
    }
  }
  return w;
}

bool forces_span_space(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches) {
  const Eigen::Matrix<double, 3, Eigen::Dynamic> forces = wrenches.topRows<3>();
  if (forces.cols() < 4 || Eigen::FullPivLU<Eigen::MatrixXd>(forces).rank() < 3) return false;
  // Otherwise every y with y . f >= 0 for all forces lies in a pointed cone, whose edges are
  // perpendicular to two of the forces: no such edge, no such y.
  const double longest = forces.colwise().norm().maxCoeff();
  for (Eigen::Index a = 0; a < forces.cols(); ++a)
    for (Eigen::Index b = a + 1; b < forces.cols(); ++b) {
      const Eigen::Vector3d y = forces.col(a).cross(forces.col(b));
      const double slack = 1e-12 * y.norm() * longest;
      const Eigen::RowVectorXd side = y.transpose() * forces;
      if (y.norm() > 0 && ((side.array() >= -slack).all() || (side.array() <= slack).all())) return false;
    }
  return true;
}

namespace {

constexpr double kEpsilonRoundoff = 1e-12;

// Builds the hull of the wrenches with qhull's `flags`: its least facet distance from the origin
// into epsilon, qhull's messages into message; returns qhull's code.
int least_facet_distance(Eigen::Matrix<double, 6, Eigen::Dynamic>& w, const char* flags, double& epsilon,
                         std::string& message) {
  qhT qh_storage;
  qhT* qh = &qh_storage;
  char* messages = nullptr;
  size_t message_size = 0;
  FILE* errors = open_memstream(&messages, &message_size);
  qh_zero(qh, errors);
  std::string command = flags;
  const int code = qh_new_qhull(qh, 6, static_cast<int>(w.cols()), w.data(), False, command.data(), nullptr, errors);
  epsilon = INFINITY;
  if (code == 0) {
    facetT* facet;
    FORALLfacets {
      epsilon = std::min(epsilon, -facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_blocks, long_bytes;
  qh_memfreeshort(qh, &long_blocks, &long_bytes);
  if (errors) std::fclose(errors);
  message = messages ? messages : "";
  std::free(messages);
  return code;
}

}  // namespace

double ferrari_canny(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                     const WrenchSpace& space) {
  if (!(space.torque_scale > 0) || space.edges < 3 || !(space.friction >= 0))
    throw Error(Status::invalid_argument, "ferrari_canny: needs torque_scale > 0, edges >= 3 and friction >= 0");
  Eigen::Matrix<double, 6, Eigen::Dynamic> w = contact_wrenches(points, normals, space);
  if (w.cols() < 7 || !forces_span_space(w)) return 0.0;  // the force test spares qhull most open grasps
  // Fewer than six independent directions: some wrench cannot be resisted.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(w);
  if (svd.rank() < 6 || svd.singularValues()(5) < 1e-9 * svd.singularValues()(0)) return 0.0;
  // Without pre-merging (Q0) qhull is about 3x faster on these 6-d hulls. Nearly coincident
  // wrenches (contacts a hair apart) can stop it with a precision, topology or wide-facet error:
  // then with qhull's default merging, and failing that on joggled input (QJ, off by ~1e-11).
  std::string message;
  double epsilon = INFINITY;
  int code = qh_ERRprec;
  for (const char* flags : {"qhull Qt Q0", "qhull Qt", "qhull QJ"}) {
    if (code != qh_ERRprec && code != qh_ERRtopology && code != qh_ERRwide) break;
    code = least_facet_distance(w, flags, epsilon, message);
  }
  if (code == qh_ERRsingular) return 0.0;  // the wrenches lie in a hyperplane: no ball around the origin
  if (code != 0) throw Error(Status::internal, "ferrari_canny: qhull failed: " + message.substr(0, 300));
  // An origin on the hull's boundary comes out of qhull as ~1e-17 (the wrenches are of order 1).
  return epsilon > kEpsilonRoundoff ? epsilon : 0.0;
}

}  // namespace tw::grasp
