// The structs behind the gripper and plugin handles (kept apart from handles.hpp so that only the
// gripper, plugin and planner C API files see FCL).
#pragma once
#include <memory>
#include <string>

#include "gripper/collision.hpp"
#include "gripper/parallel_jaw.hpp"
#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "plugin/registry.hpp"

struct tw_gripper_s {
  tw::gripper::GripperPtr gripper;
  std::shared_ptr<const tw::gripper::GripperCollision> collision;
  std::string derivation_json;
};

struct tw_plugin_s {
  tw::plugin::LibraryPtr library;
};

namespace tw::capi {

// The caller's tw_gripper_options (NULL: the defaults) as the gripper room's options; function
// names the C call in errors. tw_gripper_load and tw_hand_load share it.
inline gripper::GripperOptions gripper_options(const tw_gripper_options* options, const char* function) {
  return translate(read_options(options, tw_gripper_options_default, function));
}

// A row-major 4x4 rigid transform from a caller's array; function names the C call in errors.
inline gripper::Pose read_pose(const double* in, const char* function) {
  require(in, function, "pose");
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(in);
  if (!m.allFinite()) throw Error(tw::Status::invalid_argument, std::string(function) + ": pose has a NaN or infinite entry");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": pose is not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  gripper::Pose p = gripper::Pose::Identity();
  p.linear() = r;
  p.translation() = m.topRightCorner<3, 1>();
  return p;
}

// Writes the collision surface of link i of a model (its elements in the link frame): counts only
// when vertices or faces is NULL.
inline void write_link_surface(const gripper::Model& model, int32_t i, const char* function, int32_t* vertex_count,
                               int32_t* face_count, double* vertices, int32_t* faces) {
  require(vertex_count, function, "vertex_count");
  require(face_count, function, "face_count");
  if (i < 0 || i >= static_cast<int32_t>(model.links.size()))
    throw Error(tw::Status::invalid_argument, std::string(function) + ": link " + std::to_string(i) + " out of range");
  int32_t nv = 0, nf = 0;
  for (const auto& e : model.links[i].geometry) {
    if (vertices && faces) {
      for (Eigen::Index k = 0; k < e.vertices->rows(); ++k) {
        const Eigen::Vector3d p = e.origin * Eigen::Vector3d(e.vertices->row(k).transpose());
        std::copy(p.data(), p.data() + 3, vertices + 3 * (nv + k));
      }
      for (Eigen::Index k = 0; k < e.faces->rows(); ++k)
        for (int c = 0; c < 3; ++c) faces[3 * (nf + k) + c] = (*e.faces)(k, c) + nv;
    }
    nv += static_cast<int32_t>(e.vertices->rows());
    nf += static_cast<int32_t>(e.faces->rows());
  }
  *vertex_count = nv;
  *face_count = nf;
}

}  // namespace tw::capi
