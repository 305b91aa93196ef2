/* thinwall — the contact-patch plugin ABI (DESIGN.md §4), plain C, versioned.
 *
 * A plugin is a shared library exporting one symbol:
 *
 *     TW_PLUGIN_EXPORT const tw_contact_plugin* tw_plugin_entry(uint32_t host_abi_version);
 *
 * The host calls it once with its own TW_PLUGIN_ABI_VERSION; the plugin returns its table (or
 * NULL to decline). Before calling anything in the table the host checks that the table's ABI
 * major version equals its own and that struct_size covers every field it uses. The table only
 * grows by appending fields (minor version), so a plugin built against an older minor version
 * keeps working. Nothing C++ crosses this boundary; a plugin must not throw, abort or print.
 *
 * Frames and units: SI (metres, newtons). A query gives the pad face in the object frame: origin
 * at the face centre, z = the face normal pointing from the pad into the object (the direction
 * the pad pushes), x across the pad's width, y along its height (towards the fingertip).
 */
#ifndef THINWALL_PLUGIN_H
#define THINWALL_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TW_PLUGIN_ABI_MAJOR 1
#define TW_PLUGIN_ABI_MINOR 0
/* The ABI version as one number: major in the high 16 bits, minor in the low 16 bits. */
#define TW_PLUGIN_ABI_VERSION ((uint32_t)((TW_PLUGIN_ABI_MAJOR << 16) | TW_PLUGIN_ABI_MINOR))
/* Major part of an ABI version number. */
#define TW_PLUGIN_ABI_MAJOR_OF(version) ((uint32_t)(version) >> 16)
/* Name of the one symbol every plugin exports. */
#define TW_PLUGIN_ENTRY_SYMBOL "tw_plugin_entry"

#if defined(__GNUC__)
#define TW_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define TW_PLUGIN_EXPORT
#endif

/* What the host asks: one finger pad against the object surface near its contact. */
typedef struct tw_contact_query {
  size_t struct_size;       /* sizeof(tw_contact_query) of the host */
  double pad_pose[16];      /* 4x4 row-major pose of the pad face frame in the object frame */
  double pad_width;         /* face size along the pad x axis, metres (0 for a point tip) */
  double pad_height;        /* face size along the pad y axis, metres (0 for a point tip) */
  double force;             /* grasp force pressing the pad on the object, newtons */
  int32_t point_count;      /* object surface points near the contact */
  const double* points;     /* point_count x 3 positions, object frame */
  const double* normals;    /* point_count x 3 unit outward surface normals */
  const double* areas;      /* point_count surface areas each point stands for, m^2 */
  int32_t contact_index;    /* index of the nominal contact point in points (the pad centre) */
} tw_contact_query;

/* What the plugin answers; weights is allocated by the host with point_count entries. */
typedef struct tw_contact_result {
  size_t struct_size;       /* sizeof(tw_contact_result) of the host */
  double* weights;          /* per-point contact weights, >= 0, summing to 1 (0 = not touching) */
  double overlap;           /* pad area actually touching / pad area, in [0, 1] (1 for a point) */
  double normal[3];         /* effective contact normal: unit, outward of the object */
  double point[3];          /* effective contact point (centre of pressure), object frame */
  double area;              /* contact patch area, m^2 (0 for an ideal point) */
  char message[256];        /* why, when contact_patch returns non-zero */
} tw_contact_result;

/* The table a plugin returns from tw_plugin_entry. Functions return 0 on success. */
typedef struct tw_contact_plugin {
  uint32_t abi_version;     /* TW_PLUGIN_ABI_VERSION the plugin was built against */
  /* uint32_t where every other struct_size is size_t: it sits after abi_version in the first
   * 8 bytes of the table, and widening it would move every later field (a new plugin ABI major
   * version refusing every plugin built so far) for no gain: a table is never 4 GiB. */
  uint32_t struct_size;     /* sizeof(tw_contact_plugin) the plugin was built against */
  const char* name;         /* short unique name, e.g. "flat_pad" */
  const char* description;  /* one line */
  /* Makes a state from a JSON object of settings (may be NULL or "{}" for the defaults); on
   * failure returns non-zero and writes a message of at most message_size bytes. */
  int (*create)(const char* config_json, void** state, char* message, size_t message_size);
  /* Frees a state made by create (NULL is allowed). */
  void (*destroy)(void* state);
  /* Fills result for query; thread-safe for one state (the host may call it concurrently). */
  int (*contact_patch)(void* state, const tw_contact_query* query, tw_contact_result* result);
} tw_contact_plugin;

/* Signature of the exported entry symbol. */
typedef const tw_contact_plugin* (*tw_plugin_entry_fn)(uint32_t host_abi_version);

#ifdef __cplusplus
}
#endif

#endif /* THINWALL_PLUGIN_H */
