// Closed primitive surfaces built in code (mesh/primitives.hpp).
#include "mesh/primitives.hpp"

#include <cmath>

#include "mesh/build.hpp"

namespace tw {

void append_sphere(double r, int rings, int sectors, std::vector<Eigen::Vector3d>& points,
                   std::vector<Eigen::Vector3i>& triangles) {
  const int first = static_cast<int>(points.size());
  points.emplace_back(0, 0, -r);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double t = M_PI * i / rings - M_PI / 2, p = 2 * M_PI * j / sectors;
      points.emplace_back(r * std::cos(t) * std::cos(p), r * std::cos(t) * std::sin(p), r * std::sin(t));
    }
  points.emplace_back(0, 0, r);
  auto at = [&](int i, int j) { return first + 1 + (i - 1) * sectors + (j % sectors); };
  const int top = static_cast<int>(points.size()) - 1;
  for (int j = 0; j < sectors; ++j) {
    triangles.emplace_back(first, at(1, j + 1), at(1, j));
    triangles.emplace_back(top, at(rings - 1, j), at(rings - 1, j + 1));
    for (int i = 1; i < rings - 1; ++i) {
      triangles.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
}

MeshPtr capped_cylinder(double r, double h, int around, int rings, const char* source) {
  const double pi = 3.14159265358979323846;
  Vertices v((rings + 1) * around + 2, 3);
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < around; ++i)
      v.row(j * around + i) << r * std::cos(2 * pi * i / around), r * std::sin(2 * pi * i / around), h * j / rings;
  const int bottom = (rings + 1) * around, top = bottom + 1;
  v.row(bottom) << 0, 0, 0;
  v.row(top) << 0, 0, h;
  Faces f(2 * rings * around + 2 * around, 3);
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
  return build_mesh(v, f, MeshOptions{}, source);
}

}  // namespace tw
