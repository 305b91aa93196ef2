/* point_tip: the paper's ideal point contact (a thin tip). The patch is the contact point's
 * neighbourhood N_d with the paper's weights 1 - sqrt(|xi - x| / d); the overlap is always 1. */
#include "../common/pad_common.h"

typedef struct point_tip_state {
  double radius; /* d, metres */
} point_tip_state;

static int point_tip_create(const char* config, void** state, char* message, size_t size) {
  point_tip_state s = {0.01};
  tw_setting settings[] = {{"radius", &s.radius, 0.0}};
  if (tw_parse_settings(config, settings, 1, message, size)) return 1;
  return tw_new_state(&s, sizeof s, state, message, size);
}

static int point_tip_patch(void* state, const tw_contact_query* q, tw_contact_result* r) {
  if (tw_check_query(q, r)) return 1;
  const double d = ((const point_tip_state*)state)->radius;
  const double* x = q->points + 3 * q->contact_index;
  double sum = 0;
  int* touching = (int*)calloc((size_t)q->point_count, sizeof(int));
  if (!touching) return 1;
  for (int i = 0; i < q->point_count; ++i) {
    const double* p = q->points + 3 * i;
    double dx = p[0] - x[0], dy = p[1] - x[1], dz = p[2] - x[2];
    double distance = sqrt(dx * dx + dy * dy + dz * dz);
    r->weights[i] = distance < d ? 1.0 - sqrt(distance / d) : 0.0;
    sum += r->weights[i];
  }
  for (int i = 0; i < q->point_count; ++i) r->weights[i] /= sum; /* sum >= 1: the contact itself */
  touching[q->contact_index] = 1;
  tw_finish_patch(q, r, touching);
  for (int k = 0; k < 3; ++k) r->point[k] = x[k];
  r->area = 0;
  r->overlap = 1;
  free(touching);
  return 0;
}

TW_DEFINE_CONTACT_PLUGIN(point_tip,
                         "ideal point contact of a thin tip (the paper's two-tip gripper): N_d-weighted normal, overlap 1")
