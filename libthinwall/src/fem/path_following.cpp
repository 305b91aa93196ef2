// Newton-Raphson under load control and Crisfield's cylindrical arc length; see path_following.hpp.
#include "fem/path_following.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/Dense>

#include "base/error.hpp"
#include "fem/indefinite_factor.hpp"

namespace tw::fem {
namespace {

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char text[200];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

// The last two converged increments of a path and their load increments (empty before those steps).
struct LastSteps {
  Eigen::VectorXd previous, before;
  double previous_dlambda = 0, before_dlambda = 0;
  bool inertia_changed = false;  // the inertia differs between the last point and the one before
};

class Tracer {
 public:
  Tracer(const NonlinearShell& shell, const Eigen::VectorXd& load, const PathOptions& options, PathResult& result)
      : shell_(shell), load_(load), o_(options), result_(result), load_norm_(load.norm()),
        weight_(Eigen::VectorXd::Zero(shell.equations())) {
    for (Slot& slot : slots_) slot.factor = std::make_unique<IndefiniteFactor>(shell.threads());
    const DofNumbering& dofs = shell.dofs();
    for (size_t d = 0; d < dofs.equation.size(); ++d)
      if (dofs.equation[d] >= 0 && d % 6 < 3) weight_[dofs.equation[d]] = 1.0;  // translations only
  }

  // Factors the tangent at a state (its symmetric part; the full element tangents are kept for
  // the unsymmetric solves) into the slot that does not hold the last point's factor, and solves
  // with it from now on; false when it is singular.
  bool factor_at(const ShellState& state) {
    current_ = 1 - point_;
    Slot& slot = slots_[current_];
    // A factor whose last matrix was indefinite sends the next one to the LDL^T first
    // (fem/indefinite_factor.hpp); an iterate near a positive definite point starts afresh on
    // the Cholesky (the symbolic analysis is shared with the point's factor).
    if (slot.factored && slot.factor->negative_pivots() > 0 && slots_[point_].factor->negative_pivots() == 0) {
      retired_factorizations_ += slot.factor->factorizations();
      slot.factor = std::make_unique<IndefiniteFactor>(shell_.threads());
    }
    shell_.evaluate(state, &tangent_, o_.unsymmetric_iterations > 0 ? &element_tangents_ : nullptr);
    tangents_slot_ = current_;
    const bool regular = slot.factor->factorize(tangent_);
    slot.factored = regular;
    result_.factorizations =
        retired_factorizations_ + slots_[0].factor->factorizations() + slots_[1].factor->factorizations();
    return regular;
  }
  // The factor solved with now becomes the last point's (kept through the next step's iterates).
  void accept_point() { point_ = current_; }
  // Solves with the last point's factor again (after a failed step): no refactorization.
  void restore_point() { current_ = point_; }
  // True when the last factorization was made in the last step at an iterate that the step's
  // later corrections moved by at most 10 % of the step's increment (translations): its inertia
  // and factor then serve the converged point (an eigenvalue would have to cross zero within
  // those last corrections for the count to differ).
  bool factored_near(const Eigen::VectorXd& increment) const {
    if (!factored_in_step_) return false;
    const Eigen::VectorXd since = increment - factored_increment_;
    return dot(since, since) <= 1e-2 * dot(increment, increment);
  }
  int32_t negative_pivots() const { return slots_[current_].factor->negative_pivots(); }
  // K^-1 f solved when the last step factored at an iterate (f there; the fixed load unless a
  // follower load): what solve of a fixed load gives again while that factor serves.
  const Eigen::VectorXd& factored_response() const { return factored_response_; }
  // The reference load at a state.
  Eigen::VectorXd load_at(const ShellState& state) const {
    return o_.follower_load ? o_.follower_load(state) : load_;
  }

  // x = K^-1 b for the full (unsymmetric) consistent tangent: GMRES to relative residual
  // `tolerance`, preconditioned by the factor of its symmetric part (which alone is the answer
  // without element tangents). With a follower load and a state, K includes its load stiffness
  // -load d(f)/du at that state (central differences of the follower load along each Krylov vector).
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const ShellState* state = nullptr, double load = 0,
                        double tolerance = 1e-10, bool krylov = true) const {
    const Slot& slot = slots_[current_];
    Eigen::VectorXd x(b.size());
    slot.factor->solve(b.data(), x.data());
    const int m = o_.unsymmetric_iterations;
    // GMRES needs the element tangents of the factor solved with: those of the last factorization.
    if (m <= 0 || element_tangents_.empty() || !krylov || tangents_slot_ != current_) return x;
    const double beta = b.norm();
    if (!(beta > 0)) return x;
    std::vector<Eigen::VectorXd> v{b / beta}, z;
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m + 1), cs(m), sn(m);
    g[0] = beta;
    int used = 0;
    for (int j = 0; j < m; ++j) {
      if (j == 0) {
        z.push_back(x / beta);  // M^-1 v_0, solved above
      } else {
        z.emplace_back(b.size());
        slot.factor->solve(v[j].data(), z[j].data());
      }
      Eigen::VectorXd w = shell_.multiply(element_tangents_, z[j]);
      if (state && o_.follower_load && load != 0) w -= load * load_derivative(*state, z[j]);
      for (int i = 0; i <= j; ++i) {
        h(i, j) = w.dot(v[i]);
        w -= h(i, j) * v[i];
      }
      const double w_norm = w.norm();
      h(j + 1, j) = w_norm;
      for (int i = 0; i < j; ++i) {  // earlier Givens rotations
        const double t = cs[i] * h(i, j) + sn[i] * h(i + 1, j);
        h(i + 1, j) = -sn[i] * h(i, j) + cs[i] * h(i + 1, j);
        h(i, j) = t;
      }
      const double r = std::hypot(h(j, j), h(j + 1, j));
      cs[j] = h(j, j) / r;
      sn[j] = h(j + 1, j) / r;
      h(j, j) = r;
      h(j + 1, j) = 0;
      g[j + 1] = -sn[j] * g[j];
      g[j] *= cs[j];
      used = j + 1;
      if (std::abs(g[j + 1]) <= tolerance * beta || !(w_norm > 0)) break;
      v.push_back(w / w_norm);
    }
    const Eigen::VectorXd y = h.topLeftCorner(used, used).triangularView<Eigen::Upper>().solve(g.head(used));
    x.setZero();
    for (int j = 0; j < used; ++j) x += y[j] * z[j];
    return x;
  }
  // d/de f(state + e z) at e = 0 of the follower load, by central differences.
  Eigen::VectorXd load_derivative(const ShellState& state, const Eigen::VectorXd& z) const {
    const double size = z.lpNorm<Eigen::Infinity>();
    if (!(size > 0)) return Eigen::VectorXd::Zero(z.size());
    const double e = 1e-6 / size;
    ShellState plus = state, minus = state;
    shell_.update(plus, e * z);
    shell_.update(minus, -e * z);
    return (o_.follower_load(plus) - o_.follower_load(minus)) / (2 * e);
  }
  double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return (a.array() * weight_.array() * b.array()).sum();
  }

  // The sign of the load increment of the next arc from `from`: the load turns back only where
  // the tangent is singular, so while the inertia is that of the previous point the previous
  // step's sign holds; else (and on the first step) the predictor follows the previous
  // increment. ut is the tangent displacement K^-1 f at `from`.
  double predictor_sign(const LastSteps& last, const Eigen::VectorXd& ut) const {
    if (!last.previous.size()) return 1.0;
    if (!last.inertia_changed && last.previous_dlambda != 0) return last.previous_dlambda > 0 ? 1.0 : -1.0;
    return dot(last.previous, ut) < 0 ? -1.0 : 1.0;
  }

  // The predictor of an arc-length step of the given radius from the last point (ut = K^-1 f
  // there): the increment, and the load increment returned. After two steps, the parabola
  // through the last three points in the arc parameter extrapolated by the radius (it follows a
  // bending path far closer than the tangent); before, along ut with the sign of predictor_sign.
  // Either is scaled to the radius.
  double predict_arc(const Eigen::VectorXd& ut, const LastSteps& last, double radius, Eigen::VectorXd& increment) const {
    if (!last.before.size()) {
      const double dlambda = predictor_sign(last, ut) * radius / std::sqrt(dot(ut, ut));
      increment = dlambda * ut;
      return dlambda;
    }
    // Newton's form through arc parameters 0, -a1, -a1 - a2 (the last point and the two before).
    const double a1 = std::sqrt(dot(last.previous, last.previous)), a2 = std::sqrt(dot(last.before, last.before));
    const double c = radius * (radius + a1) / (a1 + a2);
    const double w1 = (radius + c) / a1, w2 = c / a2;
    increment = w1 * last.previous - w2 * last.before;
    const double scale = radius / std::sqrt(dot(increment, increment));
    increment *= scale;
    return scale * (w1 * last.previous_dlambda - w2 * last.before_dlambda);
  }

  // One step from `from` (whose tangent is factored; ut0 = K^-1 f there) starting at the
  // predicted increment and load increment. Arc length when arc > 0 (cylindrical, radius arc),
  // else load control. False when it fails.
  bool step(const PathPoint& from, const Eigen::VectorXd& ut0, const Eigen::VectorXd& predicted, double dlambda,
            double arc, PathPoint& out, Eigen::VectorXd& increment) {
    increment = predicted;
    factored_in_step_ = false;
    out.state = from.state;
    shell_.update(out.state, increment);
    out.load = from.load + dlambda;
    Eigen::VectorXd ut = ut0;
    double previous_residual = std::numeric_limits<double>::infinity();
    for (int it = 0; it <= o_.max_iterations; ++it) {
      const Eigen::VectorXd reference = load_at(out.state);
      const Eigen::VectorXd r = out.load * reference - shell_.evaluate(out.state, nullptr);
      const double norm = r.norm();
      if (!std::isfinite(norm)) return false;
      const double target = o_.tolerance * std::max(std::abs(out.load), 1e-3 * o_.final_load) * load_norm_;
      if (norm <= target) {
        out.iterations = it;
        return true;
      }
      if (it == o_.max_iterations) return false;
      const bool refactor = o_.full_newton || (it > 0 && norm > 0.25 * previous_residual);
      if (refactor) {
        if (!factor_at(out.state)) return false;
        factored_increment_ = increment;
        factored_in_step_ = true;
        ut = solve(reference, &out.state, out.load);
        factored_response_ = ut;
      }
      previous_residual = norm;
      // Inexact Newton: the correction need only bring the residual well below the target.
      const Eigen::VectorXd ur = solve(r, &out.state, out.load, std::clamp(0.1 * target / norm, 1e-10, 1e-3), refactor);
      double dl = 0;
      if (arc > 0) {
        const Eigen::VectorXd base = increment + ur;
        const double a = dot(ut, ut), b = 2 * dot(ut, base), c = dot(base, base) - arc * arc;
        const double disc = b * b - 4 * a * c;
        if (!(disc >= 0)) return false;
        const double r1 = (-b + std::sqrt(disc)) / (2 * a), r2 = (-b - std::sqrt(disc)) / (2 * a);
        dl = dot(base + r1 * ut, increment) >= dot(base + r2 * ut, increment) ? r1 : r2;
      }
      const Eigen::VectorXd delta = ur + dl * ut;
      increment += delta;
      out.load += dl;
      shell_.update(out.state, delta);
      // At the round-off floor of the internal force (tiny loads) the correction vanishes first:
      // converged when it is negligible and the residual is small.
      double total = 0;  // |u|^2 of the state's translations
      for (const Eigen::Vector3d& u : out.state.displacement) total += u.squaredNorm();
      if (dot(delta, delta) <= 1e-14 * std::max(dot(increment, increment), total) &&
          norm <= 1e-5 * std::max(std::abs(out.load), 1e-3 * o_.final_load) * load_norm_) {
        out.iterations = it + 1;
        return true;
      }
    }
    return false;
  }

 private:
  const NonlinearShell& shell_;
  const Eigen::VectorXd& load_;
  const PathOptions& o_;
  PathResult& result_;
  double load_norm_;
  Eigen::VectorXd weight_;
  // Two factors: the last converged point's, kept while a step factors at its iterates, so a
  // failed step goes back to it without a refactorization; and the iterates'.
  struct Slot {
    std::unique_ptr<IndefiniteFactor> factor;
    bool factored = false;  // its last factorization succeeded
  };
  Slot slots_[2];
  int current_ = 0, point_ = 0;  // the slot solved with now, and the last point's
  int retired_factorizations_ = 0;  // of factors replaced by fresh ones
  // The tangent and element tangents of the last factorization (of slot tangents_slot_): GMRES
  // runs only right after a factorization, so the point's factor needs none of its own.
  LowerCsc tangent_;
  std::vector<Matrix18> element_tangents_;
  int tangents_slot_ = 0;
  bool factored_in_step_ = false;      // the last step factored at one of its iterates,
  Eigen::VectorXd factored_increment_;  // where its increment was this
  Eigen::VectorXd factored_response_;   // and K^-1 f it solved there
};

// Refines the first critical point: the load maximum for a limit point (parabola through the
// points around the largest load, in the arc parameter), the mid-step for a bifurcation.
void locate_critical(PathResult& r, const std::vector<double>& arc) {
  const size_t i = r.critical_index;
  const auto& p = r.points;
  if (r.critical == CriticalKind::bifurcation || i + 1 >= p.size()) {
    const size_t j = std::min(i + 1, p.size() - 1);
    r.critical_load = (p[i].load + p[j].load) / 2;
    r.critical_measure = (p[i].measure + p[j].measure) / 2;
    return;
  }
  size_t k = i;
  for (size_t m = i; m <= std::min(i + 2, p.size() - 1); ++m)
    if (p[m].load > p[k].load) k = m;
  if (k == 0) k = 1;
  if (k + 1 >= p.size()) {
    r.critical_load = p[k].load;
    r.critical_measure = p[k].measure;
    return;
  }
  // Lagrange parabola through (arc, load) and (arc, measure) at k-1, k, k+1.
  const double s0 = arc[k - 1], s1 = arc[k], s2 = arc[k + 1];
  auto fit = [&](double f0, double f1, double f2, double s) {
    return f0 * (s - s1) * (s - s2) / ((s0 - s1) * (s0 - s2)) + f1 * (s - s0) * (s - s2) / ((s1 - s0) * (s1 - s2)) +
           f2 * (s - s0) * (s - s1) / ((s2 - s0) * (s2 - s1));
  };
  const double d1 = (p[k].load - p[k - 1].load) / (s1 - s0), d2 = (p[k + 1].load - p[k].load) / (s2 - s1);
  const double curvature = (d2 - d1) / ((s2 - s0) / 2);
  double s = s1;
  if (curvature < 0) s = std::clamp((s0 + s1) / 2 - d1 / curvature, s0, s2);
  r.critical_load = std::max(p[k].load, fit(p[k - 1].load, p[k].load, p[k + 1].load, s));
  r.critical_measure = fit(p[k - 1].measure, p[k].measure, p[k + 1].measure, s);
}

}  // namespace

PathResult follow_path(const NonlinearShell& shell, const Eigen::VectorXd& load, const PathOptions& o) {
  if (load.size() != shell.equations() || !(load.norm() > 0) || !load.allFinite())
    throw Error(Status::invalid_argument, "path following: the reference load must be finite, non-zero and of the shell's size");
  if (!(o.first_increment > 0) || !(o.final_load > 0))
    throw Error(Status::invalid_argument, "path following: first_increment and final_load must be positive");
  PathResult r;
  Tracer tracer(shell, load, o, r);
  PathPoint start;
  start.state = shell.initial_state();
  start.measure = o.measure ? o.measure(start.state) : 0;
  if (!tracer.factor_at(start.state))
    throw Error(Status::singular, "path following: the initial tangent is singular (a mechanism)");
  tracer.accept_point();
  start.negative_pivots = tracer.negative_pivots();
  r.points.push_back(std::move(start));
  std::vector<double> arc{0.0};

  const bool arc_control = o.control == PathControl::arc_length;
  const Eigen::VectorXd first = tracer.solve(tracer.load_at(r.points.front().state));
  r.initial_response = first;
  Eigen::VectorXd response = first;  // K^-1 f at the last point, shared by its checks and the next step
  const double arc0 = o.first_increment * std::sqrt(tracer.dot(first, first));
  double size = arc_control ? arc0 : o.first_increment, limit = o.max_growth * size;
  LastSteps history;
  Eigen::VectorXd increment;
  size_t station = 0;
  int failures = 0;
  for (int n = 0; n < o.max_steps; ++n) {
    const PathPoint& from = r.points.back();
    if (from.load >= o.final_load * (1 - 1e-12) || from.measure > o.max_measure) {
      r.completed = true;
      break;
    }
    while (station < o.stations.size() && o.stations[station] <= from.load * (1 + 1e-12)) ++station;
    double dlambda = arc_control ? 0 : std::min(size, o.final_load - from.load);
    if (!arc_control && station < o.stations.size()) dlambda = std::min(dlambda, o.stations[station] - from.load);
    double radius = arc_control ? size : 0;
    const size_t count = r.points.size();
    history.inertia_changed = count > 1 && from.negative_pivots != r.points[count - 2].negative_pivots;
    Eigen::VectorXd predicted;
    double step_load = radius > 0 ? tracer.predict_arc(response, history, radius, predicted) : dlambda;
    // An arc-length step that would pass final_load on a rising branch lands on it by load control.
    if (radius > 0 && history.previous.size() && from.load + step_load > o.final_load) {
      radius = 0;
      step_load = o.final_load - from.load;
    }
    if (radius == 0) predicted = step_load * response;
    PathPoint next;
    bool converged = tracer.step(from, response, predicted, step_load, radius, next, increment);
    // An arc that ends past final_load (its predictor fell short of it) is redone landing on it.
    if (converged && radius > 0 && next.load > o.final_load * (1 + 1e-12)) {
      tracer.restore_point();
      radius = 0;
      step_load = o.final_load - from.load;
      predicted = step_load * response;
      converged = tracer.step(from, response, predicted, step_load, radius, next, increment);
    }
    // The corrector may settle on the arc's intersection behind the start, which retraces the
    // path: refused like a failed step (the displacement keeps its direction through a limit point).
    if (converged && radius > 0 && history.previous.size() && tracer.dot(increment, history.previous) < 0) converged = false;
    if (!converged) {
      ++r.cutbacks;
      r.notes.push_back(format("step from load %.6g did not converge; cut back to %.3g of its size", from.load, 0.5));
      size *= 0.5;
      if (++failures > o.max_cutbacks) {
        r.notes.push_back(format("gave up at load %.6g after %.0f cut-backs", from.load, failures));
        break;
      }
      tracer.restore_point();
      continue;
    }
    failures = 0;
    next.measure = o.measure ? o.measure(next.state) : 0;
    const bool factored_near = tracer.factored_near(increment);
    const bool regular = factored_near || tracer.factor_at(next.state);
    if (regular) tracer.accept_point();
    next.negative_pivots = regular ? tracer.negative_pivots() : -1;
    arc.push_back(arc.back() + std::sqrt(tracer.dot(increment, increment)));
    history.before = std::move(history.previous);
    history.before_dlambda = history.previous_dlambda;
    history.previous = increment;
    history.previous_dlambda = next.load - from.load;
    r.points.push_back(std::move(next));
    const PathPoint& last = r.points.back();
    // On the iterate's factor a fixed load's K^-1 f is the one the step solved there.
    if (regular && factored_near && !o.follower_load)
      response = tracer.factored_response();
    else if (regular)
      response = tracer.solve(tracer.load_at(last.state), &last.state, last.load);
    if (r.critical == CriticalKind::none && last.negative_pivots != r.points.front().negative_pivots) {
      r.critical_index = r.points.size() - 2;
      // Past a limit point the load-direction tangent turns against the path; past a
      // bifurcation on the primary path it does not.
      r.critical = regular && tracer.dot(history.previous, response) >= 0 ? CriticalKind::bifurcation : CriticalKind::limit;
    }
    if (!regular) {
      r.notes.push_back(format("the tangent is singular at load %.6g; stopped there", last.load));
      break;
    }
    if (o.stop_after_critical && r.critical != CriticalKind::none && r.points.size() >= r.critical_index + 3) {
      r.notes.push_back(format("stopped after the first critical point, at load %.6g", last.load));
      break;
    }
    double grow = std::clamp(std::sqrt(double(o.desired_iterations) / std::max(last.iterations, 1)), 0.5, 2.0);
    const double load_step = std::abs(last.load - r.points[r.points.size() - 2].load);
    if (arc_control && o.target_load_step > 0 && last.iterations <= o.desired_iterations && load_step > 0)
      grow = std::max(grow, std::min(2.0, o.target_load_step / load_step));
    size = std::min(size * grow, limit);
    if (o.progress) o.progress(std::clamp(std::max(last.load / o.final_load, double(n + 1) / o.max_steps), 0.0, 1.0));
  }
  const PathPoint& end = r.points.back();
  if (end.load >= o.final_load * (1 - 1e-12) || end.measure > o.max_measure) r.completed = true;
  if (!r.completed && r.notes.empty()) r.notes.push_back(format("stopped after %.0f steps at load %.6g", o.max_steps, r.points.back().load));
  if (r.critical != CriticalKind::none) locate_critical(r, arc);
  return r;
}

}  // namespace tw::fem
