// The shell obstacle course (DESIGN.md §8) on structured meshes, shared by the validation tests
// (tests/c/internal_fem_validation.cpp) and the convergence tables (bench/shell_obstacle_course.cpp).
// References: MacNeal & Harder (1985), Belytschko et al. (1985), ANSYS VM6, Timoshenko's Navier series.
#pragma once
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/assembly.hpp"
#include "fem/cholesky.hpp"

namespace tw_bench {

enum Dof { UX, UY, UZ, RX, RY, RZ };

// A linear static shell problem on a structured (n+1) x (n+1) grid and the displacement it measures.
struct ShellProblem {
  int n = 0;
  tw::Vertices vertices;
  tw::Faces faces;
  std::vector<char> fixed;   // 6 per vertex
  std::vector<double> load;  // 6 per vertex
  double thickness = 0;
  tw::fem::Isotropic material{0, 0};
  int32_t probe = -1;        // measured value = u(probe) . direction
  Eigen::Vector3d direction{0, 0, 0};

  int32_t at(int i, int j) const { return j * (n + 1) + i; }
  // Fixes the given DOFs of every grid vertex (i, j) where the predicate holds.
  void fix(const std::function<bool(int, int)>& where, std::initializer_list<Dof> dofs) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        if (where(i, j))
          for (Dof d : dofs) fixed[6 * at(i, j) + d] = 1;
  }
  // Adds a point force at grid vertex (i, j).
  void force(int i, int j, const Eigen::Vector3d& f) {
    for (int d = 0; d < 3; ++d) load[6 * at(i, j) + d] += f[d];
  }
};

// Grid over s, t in [0, 1] mapped to 3D, each cell split along its (i, j)-(i+1, j+1) diagonal.
inline ShellProblem grid(int n, const std::function<Eigen::Vector3d(double, double)>& map) {
  ShellProblem p;
  p.n = n;
  p.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.vertices.row(p.at(i, j)) = map(double(i) / n, double(j) / n).transpose();
  p.faces.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      p.faces.row(f++) << p.at(i, j), p.at(i + 1, j), p.at(i + 1, j + 1);
      p.faces.row(f++) << p.at(i, j), p.at(i + 1, j + 1), p.at(i, j + 1);
    }
  p.fixed.assign(6 * p.vertices.rows(), 0);
  p.load.assign(6 * p.vertices.rows(), 0.0);
  return p;
}

// Full displacement vector (6 per vertex) of a problem: assembly, CHOLMOD factor, one solve.
inline std::vector<double> solve(const ShellProblem& p) {
  const tw::fem::DofNumbering dofs = tw::fem::number_dofs(static_cast<int32_t>(p.vertices.rows()), p.fixed);
  const std::vector<double> thickness(p.vertices.rows(), p.thickness);
  const tw::fem::LowerCsc k = tw::fem::assemble_stiffness(p.vertices, p.faces, thickness, p.material, dofs);
  const tw::fem::SparseCholesky factor(k, {}, 1);
  const Eigen::VectorXd rhs = tw::fem::reduce_load(dofs, p.load);
  Eigen::VectorXd x(rhs.size());
  factor.solve(rhs.data(), 1, x.data());
  return tw::fem::expand_solution(dofs, x);
}

// The measured displacement of a problem.
inline double measure(const ShellProblem& p) {
  const std::vector<double> u = solve(p);
  return Eigen::Vector3d(u[6 * p.probe], u[6 * p.probe + 1], u[6 * p.probe + 2]).dot(p.direction);
}

inline constexpr double pi = 3.14159265358979323846;

// Pinched cylinder with rigid end diaphragms (MacNeal & Harder 1985): R 300, L 600, t 3,
// E 3e6, nu 0.3, P 1; octant, axis along x, diaphragm at x = 0, load P/4 at the top of x = L/2.
inline ShellProblem pinched_cylinder(int n) {
  const double r = 300, half = 300;
  ShellProblem p = grid(n, [&](double s, double t) {
    const double th = t * pi / 2;
    return Eigen::Vector3d(s * half, r * std::cos(th), r * std::sin(th));
  });
  p.thickness = 3;
  p.material = {3e6, 0.3};
  p.fix([](int i, int) { return i == 0; }, {UY, UZ, RX});                 // diaphragm
  p.fix([n](int i, int) { return i == n; }, {UX, RY, RZ});                // symmetry x = L/2
  p.fix([](int, int j) { return j == 0; }, {UZ, RX, RY});                 // symmetry z = 0
  p.fix([n](int, int j) { return j == n; }, {UY, RX, RZ});                // symmetry y = 0
  p.force(n, n, {0, 0, -0.25});
  p.probe = p.at(n, n);
  p.direction = {0, 0, -1};
  return p;
}

// Scordelis-Lo roof (MacNeal & Harder 1985): R 25, L 50, t 0.25, 80 degree arc, E 4.32e8, nu 0,
// gravity 90 per area; quarter with x = 0 at midspan, diaphragm at x = 25, crown at theta = 0;
// vertical displacement at the midspan of the free edge.
inline ShellProblem scordelis_lo(int n) {
  const double r = 25, half = 25, arc = 40 * pi / 180;
  ShellProblem p = grid(n, [&](double s, double t) {
    const double th = t * arc;
    return Eigen::Vector3d(s * half, r * std::sin(th), r * std::cos(th));
  });
  p.thickness = 0.25;
  p.material = {4.32e8, 0.0};
  p.fix([n](int i, int) { return i == n; }, {UY, UZ, RX});                // diaphragm
  p.fix([](int i, int) { return i == 0; }, {UX, RY, RZ});                 // symmetry x = 0
  p.fix([](int, int j) { return j == 0; }, {UY, RX, RZ});                 // symmetry y = 0
  p.load = tw::fem::area_load(p.vertices, p.faces, {0, 0, -90});
  p.probe = p.at(0, n);
  p.direction = {0, 0, -1};
  return p;
}

// Hinged cylindrical roof of Sze, Liu & Lo (2004) §3.8 (Table 9a) on an n x n full-roof grid: R 2540,
// L 254, 0.1 rad, t 12.7, E 3102.75, nu 0.3; straight edges hinged, P_max 3000 down at the centre.
inline ShellProblem hinged_roof(int n, int32_t& centre) {
  const double radius = 2540, half_length = 254, half_angle = 0.1;
  ShellProblem p = grid(n, [&](double s, double t) {
    const double phi = half_angle * (2 * t - 1);
    return Eigen::Vector3d(half_length * (2 * s - 1), radius * std::sin(phi), radius * std::cos(phi) - radius);
  });
  p.thickness = 12.7;
  p.material = {3102.75, 0.3};
  p.fix([&](int, int j) { return j == 0 || j == n; }, {UX, UY, UZ});
  centre = p.at(n / 2, n / 2);
  p.force(n / 2, n / 2, Eigen::Vector3d(0, 0, -3000));
  return p;
}

// Pinched hemisphere with an 18 degree hole (MacNeal & Harder 1985): R 10, t 0.04, E 6.825e7,
// nu 0.3; quarter with loads +1 along x at (R, 0, 0) and -1 along y at (0, R, 0) (F = 2 on the
// whole shell); radial displacement under the load at (R, 0, 0).
inline ShellProblem pinched_hemisphere(int n) {
  const double r = 10, top = 72 * pi / 180;
  ShellProblem p = grid(n, [&](double s, double t) {
    const double lat = s * top, phi = t * pi / 2;
    return Eigen::Vector3d(r * std::cos(lat) * std::cos(phi), r * std::cos(lat) * std::sin(phi), r * std::sin(lat));
  });
  p.thickness = 0.04;
  p.material = {6.825e7, 0.3};
  p.fix([](int, int j) { return j == 0; }, {UY, RX, RZ});                 // symmetry y = 0
  p.fix([n](int, int j) { return j == n; }, {UX, RY, RZ});                // symmetry x = 0
  p.fix([n](int i, int j) { return i == 0 && j == n / 2; }, {UZ});        // rigid z translation
  p.force(0, 0, {1, 0, 0});
  p.force(0, n, {0, -1, 0});
  p.probe = p.at(0, 0);
  p.direction = {1, 0, 0};
  return p;
}

// Pinched cylinder with free ends (ANSYS VM6, after Timoshenko): R 4.953, L 10.35, t 0.094,
// E 10.5e6, nu 0.3125, two opposite loads F 100 at mid-length; octant with the loaded section at
// x = 0, free end at x = L/2, load F/4 at the top; radial displacement under the load.
inline ShellProblem vm6_cylinder(int n) {
  const double r = 4.953, half = 10.35 / 2;
  ShellProblem p = grid(n, [&](double s, double t) {
    const double th = t * pi / 2;
    return Eigen::Vector3d(s * half, r * std::cos(th), r * std::sin(th));
  });
  p.thickness = 0.094;
  p.material = {10.5e6, 0.3125};
  p.fix([](int i, int) { return i == 0; }, {UX, RY, RZ});                 // symmetry x = 0
  p.fix([](int, int j) { return j == 0; }, {UZ, RX, RY});                 // symmetry z = 0
  p.fix([n](int, int j) { return j == n; }, {UY, RX, RZ});                // symmetry y = 0
  p.force(0, n, {0, 0, -25});
  p.probe = p.at(0, n);
  p.direction = {0, 0, -1};
  return p;
}

// Simply supported square plate under uniform load: a 1, t 0.01, E 1e9, nu 0.3, q 1e3; quarter
// [0, a/2]^2 with the supports x = 0 and y = 0 (w = 0 and zero tangential rotation), symmetry at
// a/2, membrane DOFs fixed; centre deflection.
inline ShellProblem simply_supported_plate(int n) {
  const double half = 0.5;
  ShellProblem p = grid(n, [&](double s, double t) { return Eigen::Vector3d(s * half, t * half, 0); });
  p.thickness = 0.01;
  p.material = {1e9, 0.3};
  p.fix([](int, int) { return true; }, {UX, UY, RZ});
  p.fix([](int i, int) { return i == 0; }, {UZ, RX});
  p.fix([](int, int j) { return j == 0; }, {UZ, RY});
  p.fix([n](int i, int) { return i == n; }, {RY});
  p.fix([n](int, int j) { return j == n; }, {RX});
  p.load = tw::fem::area_load(p.vertices, p.faces, {0, 0, -1e3});
  p.probe = p.at(n, n);
  p.direction = {0, 0, -1};
  return p;
}

// Long cylinder under internal pressure (membrane): R 1, t 0.01, E 1e7, nu 0.3, p 1; octant
// between two symmetry planes x = 0 and x = R (no axial strain), so u_r = p R^2 (1 - nu^2) / (E t).
inline ShellProblem pressurised_cylinder(int n) {
  ShellProblem p = grid(n, [](double s, double t) {
    const double th = t * pi / 2;
    return Eigen::Vector3d(s, std::cos(th), std::sin(th));
  });
  p.thickness = 0.01;
  p.material = {1e7, 0.3};
  p.fix([n](int i, int) { return i == 0 || i == n; }, {UX, RY, RZ});    // symmetry x = 0, x = R
  p.fix([](int, int j) { return j == 0; }, {UZ, RX, RY});                 // symmetry z = 0
  p.fix([n](int, int j) { return j == n; }, {UY, RX, RZ});                // symmetry y = 0
  p.load = tw::fem::pressure_load(p.vertices, p.faces, -1.0);             // the faces point inward
  p.probe = p.at(n / 2, n / 2);
  p.direction = Eigen::Vector3d(0, 1, 1).normalized();
  return p;
}

// Navier series of the centre deflection of a simply supported square plate (side a, uniform q):
// w = 16 q / (pi^6 D) sum over odd m, n of (-1)^((m+n)/2 - 1) / (m n (m^2 + n^2)^2 / a^4).
inline double navier_centre_deflection(double q, double a, double e, double nu, double t, int terms = 400) {
  const double d = e * t * t * t / (12 * (1 - nu * nu));
  double sum = 0;
  for (int m = 1; m < terms; m += 2)
    for (int k = 1; k < terms; k += 2) {
      const double sign = ((m + k) / 2 - 1) % 2 == 0 ? 1.0 : -1.0;
      const double s = double(m) * m + double(k) * k;
      sum += sign / (double(m) * k * s * s);
    }
  return 16 * q * std::pow(a, 4) / (std::pow(pi, 6) * d) * sum;
}

// One benchmark: its name, the reference value with where it comes from, and the problem maker.
struct Benchmark {
  std::string name;
  std::string reference_source;
  double reference;
  std::function<ShellProblem(int)> make;
  std::string measured;  // what the value is, on which part of the structure
};

// The obstacle course in the order of DESIGN.md §8.
inline std::vector<Benchmark> obstacle_course() {
  return {
      {"pinched cylinder, rigid diaphragms", "MacNeal & Harder 1985", 1.8248e-5, pinched_cylinder,
       "radial displacement under the load; octant, N x N over (axial, circumferential)"},
      {"Scordelis-Lo roof", "MacNeal & Harder 1985", 0.3024, scordelis_lo,
       "vertical displacement at the midspan of the free edge; quarter, N x N"},
      {"pinched hemisphere, 18 deg hole", "MacNeal & Harder 1985 (0.094; 0.093 also quoted)", 0.094,
       pinched_hemisphere, "radial displacement under a load; quarter, N x N over (latitude, azimuth)"},
      {"pinched cylinder, free ends (VM6)", "ANSYS VM6 / Timoshenko", 0.1139, vm6_cylinder,
       "radial displacement under one of the two loads; octant, N x N"},
      {"simply supported plate, uniform load", "Navier series, 199 x 199 odd terms",
       navier_centre_deflection(1e3, 1.0, 1e9, 0.3, 0.01), simply_supported_plate,
       "centre deflection (a 1, t 0.01, E 1e9, nu 0.3, q 1e3); quarter, N x N"},
      {"pressurised long cylinder (membrane)", "thin-wall theory p R^2 (1 - nu^2) / (E t)", 0.91e-5,
       pressurised_cylinder, "radial displacement at 45 degrees; octant without axial strain, N x N"},
  };
}

}  // namespace tw_bench
