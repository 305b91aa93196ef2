// Closed primitive surfaces built in code: the URDF sphere, and the capped cylinder the tests and
// benchmarks model.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace tw {

// Appends a closed lat-long sphere of radius r about the origin (rings x sectors, outward faces):
// a pole at -r, rings - 1 rings of `sectors` vertices, a pole at +r.
void append_sphere(double r, int rings, int sectors, std::vector<Eigen::Vector3d>& points,
                   std::vector<Eigen::Vector3i>& triangles);

// Cylinder of radius r and height h about z (base at z = 0), `around` vertices per ring and
// `rings` bands, closed by a fan to one centre vertex at each end; cleaned with the default
// MeshOptions.
MeshPtr capped_cylinder(double r, double h, int around, int rings, const char* source);

}  // namespace tw
