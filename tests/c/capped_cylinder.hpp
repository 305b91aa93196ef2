// A closed capped cylinder built in code as a cleaned tw::Mesh, shared by the FEM model tests
// and the model-build benchmark (bench/model_assembly.cpp).
#pragma once
#include <cmath>

#include "mesh/build.hpp"
#include "mesh/mesh.hpp"

namespace tw_test {

// Cylinder of radius r and height h about z (base at z = 0), `around` vertices per ring and
// `rings` bands, closed by a fan to one centre vertex at each end; library-default cleaning.
inline tw::MeshPtr capped_cylinder(double r, double h, int around, int rings, const char* source) {
  const double pi = 3.14159265358979323846;
  tw::Vertices v((rings + 1) * around + 2, 3);
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < around; ++i)
      v.row(j * around + i) << r * std::cos(2 * pi * i / around), r * std::sin(2 * pi * i / around), h * j / rings;
  const int bottom = (rings + 1) * around, top = bottom + 1;
  v.row(bottom) << 0, 0, 0;
  v.row(top) << 0, 0, h;
  tw::Faces f(2 * rings * around + 2 * around, 3);
  int k = 0;
  auto at = [&](int i, int j) { return j * around + i % around; };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      f.row(k++) << at(i, j), at(i + 1, j), at(i + 1, j + 1);
      f.row(k++) << at(i, j), at(i + 1, j + 1), at(i, j + 1);
    }
  for (int i = 0; i < around; ++i) {
    f.row(k++) << bottom, at(i + 1, 0), at(i, 0);
    f.row(k++) << top, at(i, rings), at(i + 1, rings);
  }
  return tw::build_mesh(v, f, tw::MeshOptions{}, source);
}

}  // namespace tw_test
