// tw_material_*, tw_model_*: argument checks and handle ownership around fem/model.hpp.
#include <string>
#include <utility>
#include <vector>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/translate.hpp"
#include "fem/model.hpp"
#include "fem/reference_unit.hpp"
#include "fem/surface_model.hpp"
#include "io/provenance.hpp"

namespace {

using tw::Error;
using tw::capi::guard;
using tw::capi::require;

using tw::capi::model_of;

// The k vertex ids, each checked against the model's vertex count.
std::vector<int32_t> read_ids(const tw::fem::Model& model, int32_t k, const int32_t* ids, const char* function) {
  require(ids, function, "ids");
  const int32_t nv = model.mesh->vertex_count();
  std::vector<int32_t> out(ids, ids + k);
  for (int32_t c = 0; c < k; ++c)
    if (out[c] < 0 || out[c] >= nv)
      throw Error(tw::Status::invalid_argument, std::string(function) + ": ids[" + std::to_string(c) + "] = " +
                                               std::to_string(out[c]) + " is not a vertex (the mesh has " +
                                               std::to_string(nv) + ")");
  return out;
}

// k x 3 finite values of an argument.
std::vector<double> read_vectors(int32_t k, const double* values, const char* function, const char* argument) {
  require(values, function, argument);
  std::vector<double> out(values, values + 3 * static_cast<size_t>(k));
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw Error(tw::Status::invalid_argument, std::string(function) + ": " + argument + "[" + std::to_string(i / 3) +
                                               "] has a non-finite component");
  return out;
}

void require_count(int32_t k, int32_t minimum, const char* function) {
  if (k < minimum)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": k = " + std::to_string(k) + " must be >= " +
                                             std::to_string(minimum));
}

}  // namespace

extern "C" {

TW_API tw_status tw_material_preset(const char* name, double* youngs_modulus, double* poisson_ratio, double* density) {
  return guard([&] {
    require(name, "tw_material_preset", "name");
    const tw::fem::Material m = tw::fem::material_preset(name);
    if (youngs_modulus) *youngs_modulus = m.youngs_modulus;
    if (poisson_ratio) *poisson_ratio = m.poisson_ratio;
    if (density) *density = m.density;
  });
}

TW_API const char* tw_material_names(void) { return tw::fem::material_names(); }

TW_API void tw_model_options_default(tw_model_options* o) {
  if (!tw::capi::clear_options(o)) return;
  o->material = "pet";
  o->youngs_modulus = 0;
  o->poisson_ratio = -1;
  o->thickness = 3.5e-4;
  o->thickness_field = nullptr;
  o->fixture = TW_FIXTURE_BASE;
  o->up[0] = 0, o->up[1] = 0, o->up[2] = 1;
  o->base_tolerance = 0;
  tw_antipode_options_default(&o->antipodes);
  o->threads = 0;
  o->surface = TW_SURFACE_AUTO;
  tw_wall_options_default(&o->walls);
  o->measured_thickness = 0;
}

TW_API tw_status tw_model_create(tw_mesh mesh, const tw_model_options* options, tw_progress_fn progress, void* user,
                                 tw_model* out) {
  return guard([&] {
    tw::capi::reset_out(out, "tw_model_create");
    require(mesh, "tw_model_create", "mesh");
    const tw_model_options o = tw::capi::read_options(options, tw_model_options_default, "tw_model_create");
    if (o.antipodes.struct_size != sizeof(tw_antipode_options))
      throw Error(tw::Status::invalid_argument, "tw_model_create: options.antipodes.struct_size is not valid "
                                           "(fill the options with tw_model_options_default)");
    const tw::fem::SurfaceSettings surface = tw::capi::translate_surface(o, "tw_model_create");
    const tw::fem::ModelOptions model_options = tw::capi::translate(o);
    tw::fem::SurfaceModel built = tw::fem::build_surface_model(mesh->mesh, model_options, surface, progress, user);
    built.model->provenance_json = tw::io::model_provenance(built, model_options, surface);
    tw::fem::ModelPtr model = std::move(built.model);
    *out = new tw_model_s{model, tw_mesh_s{model->mesh}};
  });
}

TW_API void tw_model_release(tw_model model) { delete model; }

TW_API tw_status tw_model_get_info(tw_model model, tw_model_info* info) {
  return guard([&] { tw::capi::write_struct(tw::capi::to_c(model_of(model, "tw_model_get_info").info), info, "tw_model_get_info"); });
}

TW_API tw_status tw_model_mesh(tw_model model, tw_mesh* out) {
  return guard([&] {
    model_of(model, "tw_model_mesh");
    require(out, "tw_model_mesh", "out");
    *out = &model->mesh;
  });
}

TW_API tw_status tw_model_solve_contacts(tw_model model, int32_t k, const int32_t* ids, const double* forces,
                                         double* displacements) {
  return guard([&] {
    const char* fn = "tw_model_solve_contacts";
    const tw::fem::Model& m = model_of(model, fn);
    require_count(k, 0, fn);
    require(displacements, fn, "displacements");
    const std::vector<int32_t> id = k > 0 ? read_ids(m, k, ids, fn) : std::vector<int32_t>{};
    const std::vector<double> f = k > 0 ? read_vectors(k, forces, fn, "forces") : std::vector<double>{};
    const std::vector<double> u = tw::fem::solve_contacts(m, id, f);
    std::copy(u.begin(), u.end(), displacements);
  });
}

TW_API tw_status tw_model_coupling(tw_model model, int32_t k, const int32_t* ids, const double* directions,
                                   double* normal, double* block) {
  return guard([&] {
    const char* fn = "tw_model_coupling";
    const tw::fem::Model& m = model_of(model, fn);
    require_count(k, 1, fn);
    require(normal, fn, "normal");
    const std::vector<int32_t> id = read_ids(m, k, ids, fn);
    std::vector<double> d = read_vectors(k, directions, fn, "directions");
    for (int32_t c = 0; c < k; ++c) {
      const double length = std::hypot(d[3 * c], d[3 * c + 1], d[3 * c + 2]);  // no overflow at 1e200
      if (!(length > 0))
        throw Error(tw::Status::invalid_argument, std::string(fn) + ": directions[" + std::to_string(c) + "] is zero");
      for (int a = 0; a < 3; ++a) d[3 * c + a] /= length;
    }
    tw::fem::coupling(m, id, d, normal, block);
  });
}

TW_API tw_status tw_model_time_reference(tw_model model, tw_reference_factorization* out) {
  return guard([&] {
    const char* fn = "tw_model_time_reference";
    const tw::fem::Model& m = model_of(model, fn);
    require(out, fn, "out");
    const tw::fem::ReferenceFactorization r = tw::fem::time_reference_factorization(m, 0);
    tw_reference_factorization value{};
    value.struct_size = sizeof value;
    value.analyse_seconds = r.analyse_seconds;
    value.factor_seconds = r.factor_seconds;
    value.nnz_factor = r.nnz_factor;
    value.flops = r.flops;
    tw::capi::write_struct(value, out, fn);
  });
}

}  // extern "C"
