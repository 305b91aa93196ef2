/* Helpers shared by the plugins shipped with thinwall (header-only, plain C, no dependencies
 * beyond plugin.h): a minimal reader for flat {"key": number} JSON settings and the pad-frame
 * geometry of a contact query. Out-of-tree plugins need only plugin.h. */
#ifndef THINWALL_PLUGINS_PAD_COMMON_H
#define THINWALL_PLUGINS_PAD_COMMON_H

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "thinwall/plugin.h"

/* One numeric setting: its key and where its value goes. */
typedef struct tw_setting {
  const char* key;
  double* value;
  double min_value; /* the value must be > min_value */
} tw_setting;

static inline const char* tw_skip_space(const char* s) {
  while (*s && isspace((unsigned char)*s)) ++s;
  return s;
}

/* Parses a flat JSON object of numbers into settings (unknown keys and bad values are errors);
 * NULL or "" means all defaults. Returns 0, or 1 with a message. One loop, no recursion: any
 * nesting (a value that is an object or array) is refused as "needs a finite number", so deep
 * input cannot overflow the stack. The plugins stay plain C on plugin.h alone, so they keep this
 * reader rather than the library's nlohmann/json (base/json.hpp). */
static inline int tw_parse_settings(const char* json, tw_setting* settings, int count, char* message,
                             size_t message_size) {
  if (!json || !*tw_skip_space(json)) return 0;
  const char* s = tw_skip_space(json);
  if (*s != '{') {
    snprintf(message, message_size, "configuration must be a JSON object, got \"%.40s\"", s);
    return 1;
  }
  s = tw_skip_space(s + 1);
  if (*s == '}') return 0;
  for (;;) {
    if (*s != '"') {
      snprintf(message, message_size, "expected a quoted key at \"%.40s\"", s);
      return 1;
    }
    const char* key = ++s;
    while (*s && *s != '"') ++s;
    if (!*s) {
      snprintf(message, message_size, "unterminated key in configuration");
      return 1;
    }
    size_t key_length = (size_t)(s - key);
    s = tw_skip_space(s + 1);
    if (*s != ':') {
      snprintf(message, message_size, "expected ':' after key \"%.*s\"", (int)key_length, key);
      return 1;
    }
    s = tw_skip_space(s + 1);
    char* end = NULL;
    double value = strtod(s, &end);
    if (end == s || !isfinite(value)) {
      snprintf(message, message_size, "key \"%.*s\" needs a finite number", (int)key_length, key);
      return 1;
    }
    int found = 0;
    for (int i = 0; i < count; ++i) {
      if (strlen(settings[i].key) == key_length && strncmp(settings[i].key, key, key_length) == 0) {
        if (!(value > settings[i].min_value)) {
          snprintf(message, message_size, "key \"%s\" = %g must be greater than %g",
                   settings[i].key, value, settings[i].min_value);
          return 1;
        }
        *settings[i].value = value;
        found = 1;
      }
    }
    if (!found) {
      snprintf(message, message_size, "unknown key \"%.*s\"", (int)key_length, key);
      return 1;
    }
    s = tw_skip_space(end);
    if (*s == ',') {
      s = tw_skip_space(s + 1);
      continue;
    }
    if (*s == '}' && !*tw_skip_space(s + 1)) return 0;
    snprintf(message, message_size, "expected ',' or a final '}' at \"%.40s\"", s);
    return 1;
  }
}

/* A plugin's state: a heap copy of the `bytes` bytes of its parsed settings, stored in *state;
 * 1 with "out of memory" in message when the allocation fails. Freed by free(). */
static inline int tw_new_state(const void* settings, size_t bytes, void** state, char* message, size_t size) {
  void* out = malloc(bytes);
  if (!out) {
    snprintf(message, size, "out of memory");
    return 1;
  }
  memcpy(out, settings, bytes);
  *state = out;
  return 0;
}

/* Coordinates of object point p in the pad face frame of pose (row-major 4x4). */
static inline void tw_to_pad_frame(const double pose[16], const double p[3], double out[3]) {
  double d[3] = {p[0] - pose[3], p[1] - pose[7], p[2] - pose[11]};
  for (int k = 0; k < 3; ++k) out[k] = pose[k] * d[0] + pose[4 + k] * d[1] + pose[8 + k] * d[2];
}

/* Checks the parts of a query every pad plugin needs; returns 0, or 1 with a message. */
static inline int tw_check_query(const tw_contact_query* q, tw_contact_result* r) {
  if (!q || !r || q->struct_size < sizeof(tw_contact_query) || r->struct_size < sizeof(tw_contact_result)) return 1;
  if (q->point_count <= 0 || !q->points || !q->normals || !q->areas || !r->weights) {
    snprintf(r->message, sizeof r->message, "query has no surface points");
    return 1;
  }
  if (q->contact_index < 0 || q->contact_index >= q->point_count) {
    snprintf(r->message, sizeof r->message, "contact_index %d outside 0..%d", q->contact_index,
             q->point_count - 1);
    return 1;
  }
  return 0;
}

/* Pad-frame gap of every point under the face and facing it (others get gap = +inf): the height
 * above the face plane after the rigid face is seated on the most protruding such point. Returns
 * the number of points under the face. */
static inline int tw_pad_gaps(const tw_contact_query* q, double* gap) {
  const double* z = q->pad_pose;
  double seat = INFINITY;
  int under = 0;
  for (int i = 0; i < q->point_count; ++i) {
    double local[3];
    tw_to_pad_frame(q->pad_pose, q->points + 3 * i, local);
    const double* n = q->normals + 3 * i;
    double facing = -(n[0] * z[2] + n[1] * z[6] + n[2] * z[10]);
    gap[i] = INFINITY;
    if (fabs(local[0]) <= 0.5 * q->pad_width && fabs(local[1]) <= 0.5 * q->pad_height && facing > 0) {
      gap[i] = local[2];
      if (local[2] < seat) seat = local[2];
      ++under;
    }
  }
  for (int i = 0; i < q->point_count; ++i)
    if (isfinite(gap[i])) gap[i] -= seat;
  return under;
}

/* Fills the effective normal, centre of pressure and area from weights (sum 1) and the touching
 * points' areas; returns the pad-plane projected touching area. */
static inline double tw_finish_patch(const tw_contact_query* q, tw_contact_result* r, const int* touching) {
  const double* z = q->pad_pose;
  double n[3] = {0, 0, 0}, c[3] = {0, 0, 0}, area = 0, projected = 0;
  for (int i = 0; i < q->point_count; ++i) {
    const double* ni = q->normals + 3 * i;
    for (int k = 0; k < 3; ++k) {
      n[k] += r->weights[i] * ni[k];
      c[k] += r->weights[i] * q->points[3 * i + k];
    }
    if (touching[i]) {
      area += q->areas[i];
      projected += q->areas[i] * fabs(ni[0] * z[2] + ni[1] * z[6] + ni[2] * z[10]);
    }
  }
  double length = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; ++k) {
    r->normal[k] = length > 0 ? n[k] / length : -z[2 + 4 * k];
    r->point[k] = c[k];
  }
  r->area = area;
  return projected;
}

#endif /* THINWALL_PLUGINS_PAD_COMMON_H */

/* Finishes a pad's patch from its raw weights (summing to total): with nothing under the face the
 * contact point alone, then the weights normalised, tw_finish_patch, and the overlap (touching area
 * projected on the face over the face area, at most 1). Frees the scratch arrays gap and touching;
 * returns 0, the patch callback's success. */
static inline int tw_finish_pad_patch(const tw_contact_query* q, tw_contact_result* r, int* touching, double total,
                                      double* gap) {
  if (!(total > 0)) {
    r->weights[q->contact_index] = total = 1;
    touching[q->contact_index] = 1;
  }
  for (int i = 0; i < q->point_count; ++i) r->weights[i] /= total;
  double overlap = tw_finish_patch(q, r, touching) / (q->pad_width * q->pad_height);
  r->overlap = overlap < 1 ? overlap : 1;
  free(gap);
  free(touching);
  return 0;
}

/* The plugin's table (NAME_create, NAME_patch; the state is freed by free()) and its
 * tw_plugin_entry, which refuses a host of another ABI major version. */
#define TW_DEFINE_CONTACT_PLUGIN(NAME, DESCRIPTION)                                                  \
  static const tw_contact_plugin NAME##_plugin = {TW_PLUGIN_ABI_VERSION, sizeof(tw_contact_plugin), \
                                                  #NAME, DESCRIPTION, NAME##_create, free,          \
                                                  NAME##_patch};                                      \
  TW_PLUGIN_EXPORT const tw_contact_plugin* tw_plugin_entry(uint32_t host_abi_version) {            \
    return TW_PLUGIN_ABI_MAJOR_OF(host_abi_version) == TW_PLUGIN_ABI_MAJOR ? &NAME##_plugin : NULL;   \
  }
