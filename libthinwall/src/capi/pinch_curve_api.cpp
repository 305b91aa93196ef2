// tw_pinch_curve_*, tw_model_pinch_curve: argument checks and handle plumbing over fem/pinch_curve.
#include <string>

#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "capi/handles.hpp"
#include "capi/option_checks.hpp"
#include "grasp/nonlinear_window.hpp"

namespace {

using tw::capi::guard;
using tw::capi::require;

const tw::fem::PinchCurve& curve_of(tw_pinch_curve curve, const char* function) {
  require(curve, function, "curve");
  return *curve->curve;
}

// Writes a view of one of the curve's arrays through out.
template <class T, class Get>
tw_status view(tw_pinch_curve curve, const T** out, const char* function, Get get) {
  return tw::capi::view_of(curve, out, function, curve_of, [&](const tw::fem::PinchCurve& c) { return get(c).data(); });
}

}  // namespace

extern "C" {

TW_API void tw_pinch_curve_options_default(tw_pinch_curve_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->partner = -2;
  o->force_max = 10.0;
  o->steps = 20;
}

TW_API tw_status tw_model_pinch_curve(tw_model model, int32_t vertex, const tw_pinch_curve_options* options,
                                      tw_progress_fn progress, void* user, tw_pinch_curve* out) {
  return guard([&] {
    const char* fn = "tw_model_pinch_curve";
    tw::capi::reset_out(out, fn);
    const tw::fem::Model& m = tw::capi::model_of(model, fn);
    const tw_pinch_curve_options o = tw::capi::read_options(options, tw_pinch_curve_options_default, fn);
    tw::capi::require_finite(o.force_max, fn, "options.force_max", true);
    tw::capi::require_finite(o.max_deflection, fn, "options.max_deflection", false);
    if (o.max_deflection < 0)
      throw tw::Error(tw::Status::invalid_argument, std::string(fn) + ": options.max_deflection = " +
                                                   std::to_string(o.max_deflection) + " m must be >= 0 (0: no limit)");
    const tw::fem::PinchCurveOptions po = tw::capi::translate(o);
    tw::report_progress(progress, user, 0.0, "pinch curve: starting");
    tw::fem::PinchCurve curve = tw::fem::pinch_curve(
        m, vertex, po, [&](double f) { tw::report_progress(progress, user, f, "pinch curve: path following"); });
    tw::report_progress(progress, user, 1.0, "pinch curve: done");
    *out = new tw_pinch_curve_s{std::make_shared<const tw::fem::PinchCurve>(std::move(curve))};
  });
}

TW_API void tw_pinch_curve_release(tw_pinch_curve curve) { delete curve; }

TW_API tw_status tw_pinch_curve_get_info(tw_pinch_curve curve, tw_pinch_curve_info* info) {
  return guard([&] {
    const char* fn = "tw_pinch_curve_get_info";
    const tw::fem::PinchCurve& c = curve_of(curve, fn);
    tw_pinch_curve_info i{};
    i.struct_size = sizeof i;
    i.vertex = c.vertex;
    i.partner = c.partner;
    i.points = static_cast<int32_t>(c.force.size());
    i.critical_kind = static_cast<int32_t>(c.critical);
    i.critical_force = c.critical_force;
    i.critical_deflection = c.critical_deflection;
    i.half_stiffness_deflection = c.half_stiffness_deflection;
    i.half_stiffness_force = c.half_stiffness_force;
    i.linear_stiffness = c.linear_stiffness;
    for (int k = 0; k < 3; ++k) i.axis[k] = c.axis[k];
    i.completed = c.completed;
    i.cutbacks = c.cutbacks;
    i.factorizations = c.factorizations;
    tw::capi::write_struct(i, info, fn);
  });
}

TW_API tw_status tw_pinch_curve_force(tw_pinch_curve curve, const double** out) {
  return view(curve, out, "tw_pinch_curve_force", [](const tw::fem::PinchCurve& c) -> const auto& { return c.force; });
}

TW_API tw_status tw_pinch_curve_deflection(tw_pinch_curve curve, const double** out) {
  return view(curve, out, "tw_pinch_curve_deflection",
              [](const tw::fem::PinchCurve& c) -> const auto& { return c.deflection; });
}

TW_API tw_status tw_pinch_curve_closing(tw_pinch_curve curve, const double** out) {
  return view(curve, out, "tw_pinch_curve_closing", [](const tw::fem::PinchCurve& c) -> const auto& { return c.closing; });
}

TW_API tw_status tw_pinch_curve_negative_pivots(tw_pinch_curve curve, const int32_t** out) {
  return view(curve, out, "tw_pinch_curve_negative_pivots",
              [](const tw::fem::PinchCurve& c) -> const auto& { return c.negative_pivots; });
}

TW_API tw_status tw_pinch_curve_notes(tw_pinch_curve curve, const char** out) {
  return guard([&] {
    require(out, "tw_pinch_curve_notes", "out");
    *out = curve_of(curve, "tw_pinch_curve_notes").notes.c_str();
  });
}

TW_API void tw_nonlinear_window_options_default(tw_nonlinear_window_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->top = 10;
  o->order = 1;
  o->steps = 20;
  tw_score_options_default(&o->scores);
}

TW_API tw_status tw_grasp_set_nonlinear_window(tw_grasp_set set, tw_model model,
                                               const tw_nonlinear_window_options* options, tw_progress_fn progress,
                                               void* user, tw_grasp_set* out) {
  return guard([&] {
    const char* fn = "tw_grasp_set_nonlinear_window";
    tw::capi::reset_out(out, fn);
    require(set, fn, "set");
    require(model, fn, "model");
    const tw_nonlinear_window_options o = tw::capi::read_options(options, tw_nonlinear_window_options_default, fn);
    if (o.order != 1 && o.order != 2)
      throw tw::Error(tw::Status::invalid_argument, std::string(fn) + ": options.order = " + std::to_string(o.order) +
                                                   " must be 1 (force window) or 2 (also S_d)");
    if (o.steps < 1) throw tw::Error(tw::Status::invalid_argument, std::string(fn) + ": options.steps must be >= 1");
    tw::capi::check_score_options(o.scores, fn);
    const tw::grasp::NonlinearWindowOptions w = tw::capi::translate(o);
    tw::report_progress(progress, user, 0.0, "nonlinear window: starting");
    tw::grasp::GraspSetPtr result = tw::grasp::nonlinear_force_window(
        *set->set, *model->model, w, [&](double f) { tw::report_progress(progress, user, f, "nonlinear window: pinch curves"); });
    tw::report_progress(progress, user, 1.0, "nonlinear window: done");
    *out = new tw_grasp_set_s(std::move(result));
  });
}

TW_API tw_status tw_grasp_set_curve(tw_grasp_set set, int32_t i, tw_pinch_curve* out) {
  return guard([&] {
    const char* fn = "tw_grasp_set_curve";
    tw::capi::reset_out(out, fn);
    require(set, fn, "set");
    if (i < 0 || static_cast<size_t>(i) >= set->curves.size())
      throw tw::Error(tw::Status::invalid_argument, std::string(fn) + ": i = " + std::to_string(i) + " is not a grasp of the " +
                                                   std::to_string(set->curves.size()) + "-grasp set");
    *out = set->curves[static_cast<size_t>(i)].get();
  });
}

}  // extern "C"
