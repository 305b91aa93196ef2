// Deformation of several contacts through the coupling matrix (issue 12): u = G f with the 3k x 3k
// translational compliance of the contacts from the model's one factorization, contacts between
// vertices interpolated barycentrically, G_pq = sum_a sum_b w_pa w_qb G(v_a, v_b).
#pragma once
#include <vector>

#include <Eigen/Core>

#include "fem/model.hpp"
#include "grasp/closing.hpp"

namespace tw::grasp {

// Re-expresses surface points of the map's mesh on the model's vertices: unchanged for a model on
// that mesh; on a mid-surface model each vertex becomes the one beneath it (weights of vertices
// with none, inner faces and lips, are dropped). False when a point keeps no weight.
bool onto_model_vertices(const fem::Model& model, std::vector<SurfacePoint>& points);

// The 3k x 3k compliance (m/N) between the surface points.
Eigen::MatrixXd contact_compliance(const fem::Model& model, const std::vector<SurfacePoint>& points);

// The compliances of several contact sets, the base fixture's from shared multi-right-hand-side
// solves (each the same to rounding as contact_compliance of the set alone).
std::vector<Eigen::MatrixXd> contact_compliances(const fem::Model& model, const std::vector<std::vector<SurfacePoint>>& sets);

// Forces and deformations of k contacts.
struct ContactDeformation {
  Eigen::MatrixXd compliance;      // G, 3k x 3k
  Eigen::MatrixXd coupling;        // C_ij = n_i^T G_ij n_j, k x k (inward normals)
  Eigen::VectorXd forces;          // f, 3k (N)
  Eigen::VectorXd displacements;   // u = G f, 3k (m)
  std::vector<double> magnitudes;  // |u_i|
  double largest = 0;              // max |u_i|
};

// Deformation of the contacts under forces (3k) through the coupling matrix.
ContactDeformation deform(const fem::Model& model, const std::vector<SurfacePoint>& points, const Eigen::VectorXd& forces);

// The same from the contacts' compliance G (3k x 3k) already computed.
ContactDeformation deform(Eigen::MatrixXd compliance, const std::vector<SurfacePoint>& points, const Eigen::VectorXd& forces);

// Equal normal forces: f_i = -force n_i (each contact pushes along its inward normal).
Eigen::VectorXd equal_normal_forces(const std::vector<SurfacePoint>& points, double force);

}  // namespace tw::grasp
