/* flat_pad: a rigid rectangular pad. The rigid face seats on the most protruding surface point
 * under it; the patch is the surface within `gap` of the face, pressed uniformly; the overlap is
 * the touching area projected on the face over the face area, so a pad hanging over an edge or
 * touching a curved wall along a thin strip is penalised. */
#include "../common/pad_common.h"

typedef struct flat_pad_state {
  double gap; /* metres */
} flat_pad_state;

static int flat_pad_create(const char* config, void** state, char* message, size_t size) {
  flat_pad_state s = {0.001};
  tw_setting settings[] = {{"gap", &s.gap, 0.0}};
  if (tw_parse_settings(config, settings, 1, message, size)) return 1;
  return tw_new_state(&s, sizeof s, state, message, size);
}

static int flat_pad_patch(void* state, const tw_contact_query* q, tw_contact_result* r) {
  if (tw_check_query(q, r)) return 1;
  if (!(q->pad_width > 0 && q->pad_height > 0)) {
    snprintf(r->message, sizeof r->message, "flat_pad needs a pad face with width and height > 0");
    return 1;
  }
  const double gap_limit = ((const flat_pad_state*)state)->gap;
  double* gap = (double*)malloc(sizeof(double) * (size_t)q->point_count);
  int* touching = (int*)calloc((size_t)q->point_count, sizeof(int));
  if (!gap || !touching) {
    free(gap);
    free(touching);
    return 1;
  }
  tw_pad_gaps(q, gap);
  double total = 0;
  for (int i = 0; i < q->point_count; ++i) {
    touching[i] = gap[i] <= gap_limit;
    r->weights[i] = touching[i] ? q->areas[i] : 0.0;
    total += r->weights[i];
  }
  return tw_finish_pad_patch(q, r, touching, total, gap);
}

TW_DEFINE_CONTACT_PLUGIN(flat_pad,
                         "rigid rectangular pad: patch = surface within a gap of the face, overlap penalises overhang")
