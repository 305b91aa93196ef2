/* soft_pad: a laminar soft pad on a rigid finger, modelled as a Winkler foundation: a layer of
 * thickness t and Young's modulus E presses each surface point under the face with pressure
 * p = (E / t) max(0, delta - g), g the point's gap to the seated face. The indentation delta is
 * found so that the pressures carry the grasp force; a softer pad or a larger force spreads the
 * patch (delta is capped at the layer thickness). Weights are the pressure forces / force. */
#include "../common/pad_common.h"

typedef struct soft_pad_state {
  double thickness; /* metres */
  double modulus;   /* Pa */
} soft_pad_state;

static int soft_pad_create(const char* config, void** state, char* message, size_t size) {
  soft_pad_state s = {0.005, 2.0e5}; /* a 5 mm silicone layer, E = 0.2 MPa */
  tw_setting settings[] = {{"thickness", &s.thickness, 0.0}, {"modulus", &s.modulus, 0.0}};
  if (tw_parse_settings(config, settings, 2, message, size)) return 1;
  return tw_new_state(&s, sizeof s, state, message, size);
}

/* Force the foundation carries at indentation delta (projected areas). */
static double soft_pad_force(const tw_contact_query* q, const double* gap, const double* projected,
                             double stiffness, double delta) {
  double force = 0;
  for (int i = 0; i < q->point_count; ++i)
    if (gap[i] < delta) force += stiffness * (delta - gap[i]) * projected[i];
  return force;
}

static int soft_pad_patch(void* state, const tw_contact_query* q, tw_contact_result* r) {
  if (tw_check_query(q, r)) return 1;
  if (!(q->pad_width > 0 && q->pad_height > 0 && q->force > 0)) {
    snprintf(r->message, sizeof r->message, "soft_pad needs a pad face (width, height > 0) and a force > 0");
    return 1;
  }
  const soft_pad_state* s = (const soft_pad_state*)state;
  const double stiffness = s->modulus / s->thickness; /* N/m^3 */
  const double* z = q->pad_pose;
  double* gap = (double*)malloc(sizeof(double) * 2 * (size_t)q->point_count);
  int* touching = (int*)calloc((size_t)q->point_count, sizeof(int));
  if (!gap || !touching) {
    free(gap);
    free(touching);
    return 1;
  }
  double* projected = gap + q->point_count;
  tw_pad_gaps(q, gap);
  for (int i = 0; i < q->point_count; ++i) {
    const double* n = q->normals + 3 * i;
    projected[i] = q->areas[i] * fabs(n[0] * z[2] + n[1] * z[6] + n[2] * z[10]);
  }
  /* Bisection on delta in (0, thickness]: the carried force grows monotonically with delta. */
  double lo = 0, hi = s->thickness;
  if (soft_pad_force(q, gap, projected, stiffness, hi) > q->force)
    for (int iteration = 0; iteration < 60; ++iteration) {
      double mid = 0.5 * (lo + hi);
      if (soft_pad_force(q, gap, projected, stiffness, mid) < q->force) lo = mid;
      else hi = mid;
    }
  double delta = hi, total = 0;
  for (int i = 0; i < q->point_count; ++i) {
    touching[i] = gap[i] < delta;
    r->weights[i] = touching[i] ? stiffness * (delta - gap[i]) * projected[i] : 0.0;
    total += r->weights[i];
  }
  return tw_finish_pad_patch(q, r, touching, total, gap);
}

TW_DEFINE_CONTACT_PLUGIN(soft_pad,
                         "laminar soft pad (Winkler foundation): the patch and its pressure spread with compliance and force")
