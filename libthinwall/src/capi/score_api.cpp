// C ABI of the scores and the point-contact grasp ranking (thinwall.h, "Scores" and "Grasps").
#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>

#include "capi/guard.hpp"
#include "capi/translate.hpp"
#include "capi/handles.hpp"
#include "capi/option_checks.hpp"
#include "grasp/point_contacts.hpp"
#include "io/provenance.hpp"
#include "score/scores.hpp"

using tw::capi::guard;
using tw::capi::require;
using tw::capi::view;

namespace {

// The grasp set's grasp i, or TW_ERR_INVALID_ARGUMENT naming the bad index.
const tw::grasp::Grasp& grasp_at(tw_grasp_set set, int32_t i, const char* function) {
  require(set, function, "set");
  const auto& grasps = set->set->grasps;
  if (i < 0 || static_cast<size_t>(i) >= grasps.size())
    throw tw::Error(tw::Status::invalid_argument, std::string(function) + ": grasp index " + std::to_string(i) +
                                                 " is outside [0, " + std::to_string(grasps.size()) + ")");
  return grasps[static_cast<size_t>(i)];
}

}  // namespace

extern "C" {

TW_API void tw_score_options_default(tw_score_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->force = 10.0;
  o->w_d = 5.0, o->w_n = 1.0, o->w_c = 5.0, o->w_h = 0.5;  // weights of S_G
  o->delta_max = 0.005;
  o->radius = 0.01, o->neighbourhood = TW_NEIGHBOURHOOD_PATCH;
  o->up[2] = 1.0;
  o->curvature_unit = 1e-3;
  o->threads = 0;
}

TW_API tw_status tw_score_maps(tw_stiffness_map map, const tw_score_options* options, double* S_d, double* S_n,
                               double* S_c, double* S_h, double* S_G) {
  return guard([&] {
    require(map, "tw_score_maps", "map");
    const tw_score_options o = tw::capi::read_options(options, tw_score_options_default, "tw_score_maps");
    tw::capi::check_score_options(o, "tw_score_maps");
    const tw::score::ScoreMaps maps = tw::score::score_maps(*map->map, tw::capi::translate(o));
    const std::pair<const std::vector<double>*, double*> outputs[] = {
        {&maps.S_d, S_d}, {&maps.S_n, S_n}, {&maps.S_c, S_c}, {&maps.S_h, S_h}, {&maps.S_G, S_G}};
    for (const auto& [values, out] : outputs)
      if (out) std::copy(values->begin(), values->end(), out);
  });
}

TW_API void tw_rank_options_default(tw_rank_options* o) {
  if (!tw::capi::clear_options(o)) return;
  tw_score_options_default(&o->scores);
  o->max_width = 0.085;
  o->top = 20, o->feasible_only = 1;
  o->nms_distance = 0.02, o->nms_angle_deg = 30.0;  // non-maximum suppression
  o->mass = 0.2, o->friction = 0.5;                  // the object held against gravity
}

TW_API tw_status tw_rank_point_contacts(tw_stiffness_map map, const tw_rank_options* options, tw_grasp_set* out) {
  return guard([&] {
    require(map, "tw_rank_point_contacts", "map");
    tw::capi::reset_out(out, "tw_rank_point_contacts");
    tw_rank_options o = tw::capi::read_options(options, tw_rank_options_default, "tw_rank_point_contacts");
    if (options && options->struct_size >= offsetof(tw_rank_options, scores) + sizeof(tw_score_options))
      o.scores = tw::capi::read_options(&options->scores, tw_score_options_default, "tw_rank_point_contacts");
    tw::capi::check_rank_options(o, "tw_rank_point_contacts");
    const tw::grasp::RankOptions rank = tw::capi::translate(o);
    tw::grasp::RankStats stats;
    auto set = std::make_shared<tw::grasp::GraspSet>(tw::grasp::rank_point_contacts(*map->map, rank, &stats));
    set->provenance_json = tw::io::point_contact_provenance(*map->map, rank, stats, set->grasps.size());
    *out = new tw_grasp_set_s(std::move(set));
  });
}

TW_API void tw_grasp_set_release(tw_grasp_set set) { delete set; }

TW_API tw_status tw_grasp_set_size(tw_grasp_set set, int32_t* count) {
  return view("tw_grasp_set_size", set, "set", count, "count",
              [](const tw_grasp_set_s& s) { return static_cast<int32_t>(s.set->grasps.size()); });
}

TW_API tw_status tw_grasp_set_get(tw_grasp_set set, int32_t i, tw_grasp* out) {
  return guard([&] { tw::capi::write_struct(tw::capi::to_c(grasp_at(set, i, "tw_grasp_set_get").data), out, "tw_grasp_set_get"); });
}

TW_API tw_status tw_grasp_set_joints(tw_grasp_set set, int32_t i, int32_t* count, const char* const** names,
                                     const double** values) {
  return guard([&] {
    const tw::grasp::Grasp& g = grasp_at(set, i, "tw_grasp_set_joints");
    require(count, "tw_grasp_set_joints", "count");
    *count = static_cast<int32_t>(g.joint_values.size());
    if (names) *names = set->joint_names[static_cast<size_t>(i)].data();
    if (values) *values = g.joint_values.data();
  });
}

TW_API tw_status tw_grasp_set_provenance(tw_grasp_set set, const char** json) {
  return view("tw_grasp_set_provenance", set, "set", json, "json",
              [](const tw_grasp_set_s& s) { return s.set->provenance_json.c_str(); });
}

}  // extern "C"
