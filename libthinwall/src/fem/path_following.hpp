// Path following for the nonlinear shell (fem/nonlinear_shell.hpp) under a proportional load
// lambda f: Newton-Raphson under load control, or Crisfield's cylindrical arc length (which passes
// limit points; after two steps its predictor is the parabola through the last three points),
// with adaptive steps and cut-backs. The inertia of the tangent at each point (negative pivots,
// fem/indefinite_factor.hpp: 0 while the supernodal Cholesky succeeds, else counted by an LDL^T)
// marks limit and bifurcation points; a negative pivot is never an error here. The last converged
// point's factor is kept while a step factors at its iterates, so a step that fails goes back to
// it without a refactorization.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/nonlinear_shell.hpp"

namespace tw::fem {

enum class PathControl { load, arc_length };

struct PathOptions {
  PathControl control = PathControl::arc_length;
  // Load factor of the first step; later steps adapt to desired_iterations.
  double first_increment = 0.05;
  // Stop once the load factor reaches this (load control lands on it exactly).
  double final_load = 1.0;
  // Load control: load factors the path must land on exactly (sorted, each <= final_load).
  std::vector<double> stations;
  int max_steps = 100;
  int max_iterations = 15;
  int max_cutbacks = 8;
  int desired_iterations = 4;
  // Arc length: when a converged step moved the load by less than this, the next arc grows
  // (up to twice) towards it, so a stiffening path still advances in load; 0 = off.
  double target_load_step = 0;
  // Largest step as a multiple of the first one.
  double max_growth = 4.0;
  // Converged when |residual| <= tolerance x max(|lambda|, 1e-3 final_load) |f|.
  double tolerance = 1e-8;
  // Full Newton (a new tangent every iteration) or modified Newton (the tangent the step starts
  // on, factored anew at an iterate where the residual falls by less than a factor 4; the factor
  // of such an iterate within 10 % of the step's increment from the converged point also gives
  // that point's inertia, else the point is factored).
  bool full_newton = true;
  // Solves with a tangent factored at the current iterate use the full (unsymmetric) consistent
  // tangent by at most this many GMRES iterations preconditioned with the factor of its
  // symmetric part, which restores Newton's quadratic convergence under moments (modified
  // Newton's other iterations solve with the factor alone); 0 = the symmetric part alone.
  int unsymmetric_iterations = 20;
  // Stop two points after the first critical point (enough to locate it) instead of following
  // the path beyond it.
  bool stop_after_critical = false;
  // Stop when the measure (below) exceeds this.
  double max_measure = std::numeric_limits<double>::infinity();
  // A scalar of the state recorded at every point and compared with max_measure (optional).
  std::function<double(const ShellState&)> measure;
  // Follower loads: the reference load at a state (replaces the fixed load). Its load stiffness
  // enters the unsymmetric solves (by differences, with unsymmetric_iterations > 0), not the
  // factored symmetric part, nor the inertia.
  std::function<Eigen::VectorXd(const ShellState&)> follower_load;
  // Called with the fraction done; may throw to cancel.
  std::function<void(double)> progress;
};

// One converged point of the path.
struct PathPoint {
  double load = 0;           // lambda
  double measure = 0;        // options.measure of the state, 0 without one
  int32_t negative_pivots = 0;  // of the tangent at this state (-1: singular tangent)
  int iterations = 0;
  ShellState state;
};

enum class CriticalKind { none, limit, bifurcation };

struct PathResult {
  std::vector<PathPoint> points;  // points[0] is the undeformed state
  Eigen::VectorXd initial_response;  // K_0^-1 load: the linear response to the reference load
  int cutbacks = 0;               // steps that did not converge and were cut back
  int factorizations = 0;         // numeric factorizations of the tangent (fem/indefinite_factor.hpp)
  std::vector<std::string> notes; // one line per cut-back and for the reason the path stopped
  bool completed = false;         // reached final_load (or max_measure) without giving up
  // First critical point: where the negative-pivot count first rises.
  CriticalKind critical = CriticalKind::none;
  double critical_load = 0, critical_measure = 0;
  size_t critical_index = 0;      // the point after which the count rose
};

// Follows lambda -> u(lambda) with internal(u) = lambda load from the undeformed state.
PathResult follow_path(const NonlinearShell& shell, const Eigen::VectorXd& load, const PathOptions& options);

}  // namespace tw::fem
