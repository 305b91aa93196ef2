// Argument checks of the score, rank, plan and hand plan options (capi/option_checks.hpp).
#include "capi/option_checks.hpp"

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "base/error.hpp"

namespace tw::capi {
namespace {

[[noreturn]] void bad_option(const char* function, const std::string& field, double value,
                             const char* requirement) {
  throw Error(tw::Status::invalid_argument, std::string(function) + ": score option " + field + " = " +
                                           std::to_string(value) + " " + requirement);
}


// Limits of the approach sweep (documented in docs/grippers.md and thinwall.h).
constexpr double kMaxApproachDistance = 1.0;
constexpr double kMaxApproachSteps = 1000;

}  // namespace

void check_score_options(const tw_score_options& o, const char* function) {
  auto finite_nonnegative = [&](double v, const char* name) {
    if (!std::isfinite(v) || v < 0) bad_option(function, name, v, "must be finite and >= 0");
  };
  auto positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0)) bad_option(function, name, v, "must be a positive finite number");
  };
  positive(o.force, "force");
  finite_nonnegative(o.w_d, "w_d");
  finite_nonnegative(o.w_n, "w_n");
  finite_nonnegative(o.w_c, "w_c");
  finite_nonnegative(o.w_h, "w_h");
  positive(o.delta_max, "delta_max");
  positive(o.radius, "radius");
  positive(o.curvature_unit, "curvature_unit");
  const Eigen::Vector3d up(o.up[0], o.up[1], o.up[2]);
  if (!up.allFinite() || !(up.stableNorm() > 0))
    throw Error(tw::Status::invalid_argument, std::string(function) + ": score option up = (" +
                                             std::to_string(o.up[0]) + ", " + std::to_string(o.up[1]) + ", " +
                                             std::to_string(o.up[2]) + ") must be a finite non-zero vector");
  if (o.neighbourhood != TW_NEIGHBOURHOOD_PATCH && o.neighbourhood != TW_NEIGHBOURHOOD_BALL)
    bad_option(function, "neighbourhood", o.neighbourhood, "must be TW_NEIGHBOURHOOD_PATCH (0) or _BALL (1)");
  if (o.threads < 0) bad_option(function, "threads", o.threads, "must be >= 0 (0 = all cores)");
}

void check_rank_options(const tw_rank_options& o, const char* function) {
  check_score_options(o.scores, function);
  auto check = [&](double v, const char* name, bool strictly_positive) {
    if (!std::isfinite(v) || v < 0 || (strictly_positive && v == 0))
      throw Error(tw::Status::invalid_argument, std::string(function) + ": rank option " + name + " = " +
                                               std::to_string(v) + " must be a finite number " +
                                               (strictly_positive ? "> 0" : ">= 0"));
  };
  check(o.max_width, "max_width", true);
  check(o.nms_distance, "nms_distance", false);
  check(o.nms_angle_deg, "nms_angle_deg", false);
  check(o.mass, "mass", false);
  check(o.friction, "friction", false);
}

void check_plan_options(const tw_plan_options& o, const char* function) {
  tw_rank_options rank = o.rank;
  rank.max_width = 1;  // replaced by the gripper's range
  check_rank_options(rank, function);
  auto check = [&](double value, const char* name, bool positive) {
    if (!std::isfinite(value) || value < 0 || (positive && value == 0))
      throw Error(tw::Status::invalid_argument, std::string(function) + ": plan option " + name + " = " +
                                               std::to_string(value) + " must be a finite number " + (positive ? "> 0" : ">= 0"));
  };
  if (o.approaches < 1 || o.approaches > 360)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": plan option approaches = " +
                                             std::to_string(o.approaches) + " must be in 1..360");
  check(o.pregrasp_margin, "pregrasp_margin", false);
  check(o.approach_distance, "approach_distance", false);
  check(o.approach_step, "approach_step", false);
  // The sweep along each approach is approach_distance / approach_step collision checks.
  if (o.approach_distance > kMaxApproachDistance)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": plan option approach_distance = " +
                                             std::to_string(o.approach_distance) + " m exceeds the limit of " +
                                             std::to_string(kMaxApproachDistance) + " m");
  if (o.approach_step > 0 && o.approach_distance / o.approach_step > kMaxApproachSteps)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": plan option approach_step = " +
                                             std::to_string(o.approach_step) + " m gives more than " +
                                             std::to_string(kMaxApproachSteps) + " steps over approach_distance " +
                                             std::to_string(o.approach_distance) + " m");
  check(o.contact_clearance, "contact_clearance", false);
  if (o.max_pairs < 0)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": plan option max_pairs must be >= 0");
}

void check_hand_plan_options(const tw_hand_plan_options& o, const char* function) {
  check_score_options(o.scores, function);
  auto count = [&](int value, const char* name, int lo, int hi) {
    if (value < lo || value > hi)
      throw Error(tw::Status::invalid_argument, std::string(function) + ": hand plan option " + name + " = " +
                                               std::to_string(value) + " must be in " + std::to_string(lo) + ".." + std::to_string(hi));
  };
  auto length = [&](double value, const char* name, bool positive) {
    if (!std::isfinite(value) || value < 0 || (positive && value == 0))
      throw Error(tw::Status::invalid_argument, std::string(function) + ": hand plan option " + name + " = " +
                                               std::to_string(value) + " must be a finite number " + (positive ? "> 0" : ">= 0"));
  };
  count(o.approaches, "approaches", 1, 10000);
  count(o.rolls, "rolls", 1, 360);
  count(o.spreads, "spreads", 1, 360);
  count(o.depths, "depths", 1, 100);
  count(o.cone_edges, "cone_edges", 3, 64);
  count(o.min_contacts, "min_contacts", 0, 64);
  count(o.shortlist, "shortlist", 0, 100000);
  length(o.clearance, "clearance", false);
  length(o.standoff, "standoff", false);
  length(o.tolerance, "tolerance", true);
  length(o.friction, "friction", false);
  length(o.epsilon_weight, "epsilon_weight", false);
  length(o.nms_distance, "nms_distance", false);
  length(o.nms_angle_deg, "nms_angle_deg", false);
  if (o.standoff < o.clearance)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": hand plan option standoff must be >= clearance");
}

}  // namespace tw::capi
