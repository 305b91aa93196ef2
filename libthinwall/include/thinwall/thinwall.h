/* thinwall — grasp planning for thin-walled deformable objects.
 *
 * The whole public C ABI. Conventions (see docs/abi.md):
 *  - every fallible call returns tw_status and writes results through out-pointers;
 *    tw_last_error() then names the input and what is wrong (thread-local);
 *  - option structs start with size_t struct_size and are filled by tw_*_options_default();
 *  - handles are created by tw_X_create/load/compute and freed by tw_X_release; a handle is
 *    immutable after creation and safe to read from several threads at once;
 *  - arrays are row-major (pointer, count) of double / int32_t; views returned by the library
 *    stay valid while the handle lives; SI units everywhere (metres, newtons, pascals);
 *  - long calls take a tw_progress_fn; a non-zero return cancels with TW_ERR_CANCELLED;
 *  - pointers may be NULL only where the comment says so ("may be NULL", "or NULL", "NULL =
 *    ..."); an options pointer that may be NULL means the defaults; any other NULL is refused
 *    with TW_ERR_INVALID_ARGUMENT naming the argument; tw_*_release accepts NULL.
 * No call aborts, exits or prints, and no C++ exception crosses this boundary.
 */
#ifndef THINWALL_THINWALL_H
#define THINWALL_THINWALL_H

#include <stddef.h>
#include <stdint.h>

#include "plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define TW_API __attribute__((visibility("default")))
#else
#define TW_API
#endif

/*---- Version ---------------------------------------------------------------------------------*/
/* Which ABI a caller was compiled against, and which library it runs on. */

#define TW_VERSION_MAJOR 0
#define TW_VERSION_MINOR 2
#define TW_VERSION_PATCH 0
/* The header's version as one number, MAJOR*10000 + MINOR*100 + PATCH. */
#define TW_VERSION (TW_VERSION_MAJOR * 10000 + TW_VERSION_MINOR * 100 + TW_VERSION_PATCH)

/* Version of the loaded library as MAJOR*10000 + MINOR*100 + PATCH (compare with TW_VERSION). */
TW_API int tw_version(void);
/* Version of the loaded library as a string, e.g. "0.1.0". */
TW_API const char* tw_version_string(void);

/*---- Errors ----------------------------------------------------------------------------------*/
/* Status codes of every fallible call and the message of the last failure. */

typedef enum tw_status {
  TW_OK = 0,
  TW_ERR_INVALID_ARGUMENT = 1, /* a null pointer, wrong struct_size, NaN, absurd parameter */
  TW_ERR_IO = 2,               /* a file cannot be opened, read or written */
  TW_ERR_PARSE = 3,            /* a file's content is malformed */
  TW_ERR_MESH = 4,             /* a mesh unfit for the operation (units, non-manifold, empty) */
  TW_ERR_SINGULAR = 5,         /* a finite element model that cannot be solved */
  TW_ERR_PLUGIN = 6,           /* a plugin that cannot be loaded or that failed */
  TW_ERR_CANCELLED = 7,        /* a progress callback asked to stop */
  TW_ERR_OUT_OF_MEMORY = 8,    /* an allocation failed */
  TW_ERR_INTERNAL = 9,         /* a bug in thinwall: please report it */
  TW_ERR_MISMATCH = 10         /* a cache file or handle that belongs to other inputs */
} tw_status;

/* Message of the last failed call on this thread ("" after success); valid until the next call. */
TW_API const char* tw_last_error(void);
/* Constant name of a status, e.g. "TW_ERR_IO"; "TW_UNKNOWN_STATUS" for other values. */
TW_API const char* tw_status_name(tw_status status);

/* Progress callback: fraction in [0,1] and a stage name; return non-zero to cancel. */
typedef int (*tw_progress_fn)(void* user, double fraction, const char* stage);

/*---- Mesh: loading, cleaning, remeshing ------------------------------------------------------*/
/* Triangle meshes from files or arrays, welded, oriented and remeshed, with their report. */

typedef struct tw_mesh_s* tw_mesh;

typedef struct tw_mesh_options {
  size_t struct_size;
  double scale;               /* coordinates are multiplied by this (0.001 for a mesh in mm); 1 */
  int clean;                  /* master switch for the cleaning steps below; 1 */
  int weld;                   /* weld vertices closer than weld_tolerance; 1 */
  double weld_tolerance;      /* metres after scaling; 0 = 1e-6 x bounding-box diagonal */
  int drop_degenerate;        /* drop zero-area faces and faces with a repeated vertex; 1 */
  int drop_duplicate_faces;   /* drop faces with the same vertex set as an earlier face; 1 */
  int orient;                 /* orient faces consistently, outward on closed components; 1 */
  int keep_largest_component; /* 1 keeps the component with most faces, 0 keeps all; 1 */
  int check_units;            /* refuse extents outside [min_extent, max_extent]; 1 */
  double min_extent;          /* metres; 0.005 */
  double max_extent;          /* metres; 3.0 */
  int remesh;                 /* isotropic remeshing after cleaning; 0 */
  double target_edge;         /* metres; 0 = bounding-box diagonal / 60 */
  int remesh_iterations;      /* 5; 1..100 (others are refused) */
  double feature_angle_deg;   /* dihedral angle above which an edge is a protected feature; 60 */
} tw_mesh_options;

typedef struct tw_triangle_quality {
  double min_angle_deg;        /* smallest interior angle over all triangles */
  double mean_min_angle_deg;   /* mean over triangles of each triangle's smallest angle */
  double fraction_above_20deg; /* fraction of triangles whose smallest angle is >= 20 degrees */
  double max_aspect_ratio;     /* longest edge / (2 sqrt(3) inradius); 1 for equilateral */
  double mean_aspect_ratio;
  double mean_edge;            /* metres */
} tw_triangle_quality;

typedef struct tw_mesh_report {
  size_t struct_size;
  int32_t input_vertices, input_faces;
  int32_t welded_vertices;          /* vertices merged into others */
  int32_t degenerate_faces_removed;
  int32_t duplicate_faces_removed;
  int32_t faces_flipped;            /* faces reversed to make the orientation consistent/outward */
  int32_t components;               /* connected components found (before keeping the largest) */
  int32_t components_removed;
  int32_t faces_in_removed_components;
  int32_t boundary_edges;           /* edges with one face (open boundary) */
  int32_t boundary_loops;
  int32_t nonmanifold_edges;        /* edges with more than two faces */
  int32_t nonmanifold_vertices;     /* vertices whose faces form more than one fan */
  int32_t watertight;               /* 1: closed, manifold, consistently oriented */
  int32_t remeshed;                 /* 1 when remeshing ran */
  double target_edge;               /* metres, when remeshed */
  double extent[3];                 /* bounding-box size, metres */
  tw_triangle_quality quality_before; /* of the cleaned input */
  tw_triangle_quality quality_after;  /* after remeshing (equal to before when not remeshed) */
} tw_mesh_report;

/* Fill mesh options with the defaults above. */
TW_API void tw_mesh_options_default(tw_mesh_options* options);
/* Load a mesh file (STL, OBJ, PLY, OFF, DAE, GLB/GLTF, ... via assimp), clean it; options may be NULL. */
TW_API tw_status tw_mesh_load(const char* path, const tw_mesh_options* options, tw_mesh* out);
/* Create a mesh from nv x 3 vertices and nf x 3 faces (0-based), cleaned like a loaded one. */
TW_API tw_status tw_mesh_create(const double* vertices, int32_t nv, const int32_t* faces,
                                int32_t nf, const tw_mesh_options* options, tw_mesh* out);
/* Isotropically remesh to target_edge metres (0 = diagonal / 60); a new handle. */
TW_API tw_status tw_mesh_remesh(tw_mesh mesh, double target_edge, const tw_mesh_options* options,
                                tw_mesh* out);
/* Write the mesh to a file; the format follows the extension (.stl .ply .obj .off). */
TW_API tw_status tw_mesh_save(tw_mesh mesh, const char* path);
/* Free a mesh handle (NULL is allowed). */
TW_API void tw_mesh_release(tw_mesh mesh);

/* Number of vertices and faces. */
TW_API tw_status tw_mesh_size(tw_mesh mesh, int32_t* vertex_count, int32_t* face_count);
/* View of the nv x 3 vertex coordinates, valid while the handle lives. */
TW_API tw_status tw_mesh_vertices(tw_mesh mesh, const double** out);
/* View of the nf x 3 faces, counter-clockwise seen from outside. */
TW_API tw_status tw_mesh_faces(tw_mesh mesh, const int32_t** out);
/* View of the nv x 3 unit vertex normals (angle-weighted face normals), pointing outward. */
TW_API tw_status tw_mesh_normals(tw_mesh mesh, const double** out);
/* View of the nv vertex areas (one third of each incident face's area), m^2. */
TW_API tw_status tw_mesh_areas(tw_mesh mesh, const double** out);
/* What loading and cleaning did; report->struct_size must be set by the caller. */
TW_API tw_status tw_mesh_get_report(tw_mesh mesh, tw_mesh_report* report);
/* 64-bit content hash of the vertices and faces as 16 hex digits (provenance of caches). */
TW_API tw_status tw_mesh_hash(tw_mesh mesh, char out[17]);

/*---- Mesh: neighbourhoods and ray casts ------------------------------------------------------*/
/* Queries on a mesh: vertices within a radius, and antipodes for paired pinch loads. */

typedef struct tw_neighbours_s* tw_neighbours;

/* All vertices within radius of each vertex (itself included), as a CSR table (nanoflann). */
TW_API tw_status tw_mesh_neighbours(tw_mesh mesh, double radius, tw_neighbours* out);
/* Views of the CSR table: offsets has nv + 1 entries, ids has offsets[nv] entries. */
TW_API tw_status tw_neighbours_view(tw_neighbours table, const int64_t** offsets,
                                    const int32_t** ids);
/* Free a neighbourhood table (NULL is allowed). */
TW_API void tw_neighbours_release(tw_neighbours table);

/* How the partner of a vertex is searched (DESIGN.md §5). */
typedef enum tw_pinch {
  TW_PINCH_NORMAL = 0,     /* along -n(x) only */
  TW_PINCH_HORIZONTAL = 1, /* along -n(x) projected perpendicular to the up axis only */
  TW_PINCH_AUTO = 2        /* -n(x) first, then the horizontal pinch */
} tw_pinch;

/* Which rule found an antipode. */
typedef enum tw_antipode_rule {
  TW_ANTIPODE_NONE = 0,
  TW_ANTIPODE_NORMAL = 1,
  TW_ANTIPODE_HORIZONTAL = 2
} tw_antipode_rule;

typedef struct tw_antipode_options {
  size_t struct_size;
  int pinch;           /* tw_pinch; TW_PINCH_AUTO */
  double up[3];        /* up axis for the horizontal pinch; (0, 0, 1) */
  double min_distance; /* hits closer than this are ignored (metres); 0 = 1e-4 x diagonal */
  double max_angle_deg;/* partner normal must be within this of -ray direction; 90 */
  double max_pinch_width; /* metres; 0.15. A normal-rule partner farther than this is replaced by
                           * the horizontal one (under TW_PINCH_AUTO); a partner still farther
                           * leaves the vertex without one (SINGLE). INFINITY = no limit. */
} tw_antipode_options;

/* Fill antipode options with the defaults above. */
TW_API void tw_antipode_options_default(tw_antipode_options* options);
/* Antipode of every vertex (Embree ray casts): partner vertex (-1 if none), hit point (nv x 3),
 * distance (nv) and rule (nv, tw_antipode_rule); any output may be NULL. */
TW_API tw_status tw_mesh_antipodes(tw_mesh mesh, const tw_antipode_options* options,
                                   int32_t* partner, double* hit_point, double* distance,
                                   int32_t* rule);

/*---- Mesh: solid walls and mid-surfaces ------------------------------------------------------*/
/* Wall analysis of solid-walled scans and the mid-surface their shell model is built on. */
/* Class of a vertex in the wall analysis (DESIGN.md §5 "Solid walls"). */
typedef enum tw_wall_class {
  TW_WALL_SINGLE = 0, /* a single surface: the mesh is the shell itself (a bottle scan) */
  TW_WALL_OUTER = 1,  /* outer face of a solid wall (what fingers touch) */
  TW_WALL_INNER = 2,  /* inner face of a solid wall (the cavity side) */
  TW_WALL_LIP = 3,    /* where the two faces meet over a rim or an edge */
  TW_WALL_SOLID = 4   /* part of a solid-walled mesh too thick to be a wall (a mug handle) */
} tw_wall_class;

typedef struct tw_wall_options {
  size_t struct_size;
  double max_wall;        /* the opposite face must lie within this along -n (m); 0.006 */
  double max_angle_deg;   /* the opposite face's normal must lie within this of the ray; 50 */
  int32_t escape_rays;    /* rays per side of the outer/inner test; 32 */
  double min_wall_share;  /* solid-walled when paired faces cover more than this share; 0.3 */
  double target_edge;     /* mid-surface remeshing target (m); 0 = the mesh's mean edge */
  int32_t remesh_iterations; /* of the mid-surface; 3 */
} tw_wall_options;

typedef struct tw_wall_report {
  size_t struct_size;
  int32_t solid_walled;   /* 1 when the mesh is modelled as solid walls */
  int32_t count[5];       /* vertices per tw_wall_class */
  double share[5];        /* area share per tw_wall_class */
  double wall_share;      /* area share of outer + inner + lip */
  double median_wall, p10_wall, p90_wall; /* measured wall over the outer face (m; 0 if none) */
  char summary[160];      /* e.g. "solid wall over 93 % of the surface, median 1.9 mm (...)" */
  char warning[480];      /* bad input (a face missing, a wild wall, unpaired faces) or "" */
} tw_wall_report;

typedef struct tw_midsurface_s* tw_midsurface;

/* Fill wall options with the defaults above. */
TW_API void tw_wall_options_default(tw_wall_options* options);
/* Wall analysis: per vertex the measured wall (nv, m, NaN where unpaired) and tw_wall_class (nv);
 * any output may be NULL; report (struct_size set by the caller) may be NULL. */
TW_API tw_status tw_mesh_walls(tw_mesh mesh, const tw_wall_options* options, double* thickness,
                               int32_t* wall_class, tw_wall_report* report);
/* Mid-surface of a solid-walled mesh (TW_ERR_MESH on a single surface), remeshed, with the
 * measured wall per mid-surface vertex and a map from every vertex of mesh onto it. */
TW_API tw_status tw_mesh_midsurface(tw_mesh mesh, const tw_wall_options* options, tw_midsurface* out);
/* Free a mid-surface (NULL is allowed). */
TW_API void tw_midsurface_release(tw_midsurface midsurface);
/* Borrowed handle of the mid-surface mesh, valid while the mid-surface lives. */
TW_API tw_status tw_midsurface_mesh(tw_midsurface midsurface, tw_mesh* out);
/* View of the measured wall at each mid-surface vertex (m). */
TW_API tw_status tw_midsurface_thickness(tw_midsurface midsurface, const double** out);
/* Views of the map from each vertex of the original mesh: mid-surface triangle (nv), barycentric
 * coordinates (nv x 3), the mid-surface point (nv x 3, m) and the final tw_wall_class (nv); any
 * may be NULL. */
TW_API tw_status tw_midsurface_map(tw_midsurface midsurface, const int32_t** triangle,
                                   const double** barycentric, const double** point,
                                   const int32_t** wall_class);

/*---- Materials and finite element model ------------------------------------------------------*/
/* The factored thin-shell model of a mesh: material, thickness, fixture; displacements, coupling. */

typedef struct tw_model_s* tw_model;

typedef enum tw_fixture {
  TW_FIXTURE_BASE = 0, /* clamp the vertices within base_tolerance of the lowest point along up */
  TW_FIXTURE_FREE = 1  /* unsupported; self-equilibrated pair loads, rigid-body modes removed */
} tw_fixture;

typedef struct tw_model_options {
  size_t struct_size;
  const char* material;          /* preset name (case-insensitive) or NULL; "pet" */
  double youngs_modulus;         /* Pa; > 0 overrides the preset */
  double poisson_ratio;          /* -1 = the preset's; else in [0, 0.5), only with youngs_modulus > 0 */
  double thickness;              /* metres, used where thickness_field is NULL; 3.5e-4 */
  const double* thickness_field; /* per-vertex thickness (nv values, metres) or NULL */
  int fixture;                   /* tw_fixture; TW_FIXTURE_BASE */
  double up[3];                  /* (0, 0, 1) */
  double base_tolerance;         /* metres; 0 = 1e-3 x extent along up */
  tw_antipode_options antipodes; /* how each vertex's load partner is found (paired loads) */
  int threads;                   /* 0 = all cores; clamped to the machine */
  int surface;                   /* tw_surface; TW_SURFACE_AUTO (fields below: ABI 0.2) */
  tw_wall_options walls;         /* wall analysis and mid-surface settings */
  int measured_thickness;        /* 1: the mid-surface model uses the measured wall as its
                                    thickness instead of thickness/thickness_field; 0 */
} tw_model_options;

/* Which surface the shell model lives on (docs/model.md). */
typedef enum tw_surface {
  TW_SURFACE_AUTO = 0,      /* the mid-surface when the mesh is solid-walled, else as given */
  TW_SURFACE_AS_IS = 1,     /* the mesh as given, each face a shell */
  TW_SURFACE_MIDSURFACE = 2 /* the mid-surface of the solid wall (TW_ERR_MESH on a single surface) */
} tw_surface;

typedef struct tw_model_info {
  size_t struct_size;
  int32_t vertices, dofs, clamped_vertices;
  int64_t nnz_stiffness; /* nonzeros of the assembled lower triangle */
  int64_t nnz_factor;    /* nonzeros of the Cholesky factor */
  double assembly_seconds, symbolic_seconds, numeric_seconds;
  double youngs_modulus, poisson_ratio, min_thickness, max_thickness;
  int32_t surface;          /* TW_SURFACE_AS_IS or TW_SURFACE_MIDSURFACE: what was modelled (ABI 0.2) */
  int32_t inner_vertices;   /* vertices of the mesh flagged TW_MAP_INNER (never contacts) */
  double wall_median;       /* measured wall over the outer face (m); 0 on a single surface */
  double wall_share;        /* area share of the mesh in solid walls (outer + inner + lip) */
  double self_pinch_share;  /* as-is model: share of the paired area whose partner lies within a
                               wall (a pinch of the wall against itself); 0 on a mid-surface */
  double factor_flops;    /* flops of the numeric factorization */
  double inversion_flops; /* flops of the selected inversion a stiffness map runs */
  int32_t paired_vertices;  /* load pairs (vertex, partner), both free, in the factor's pattern */
  int32_t reused_analysis;  /* 1: the symbolic analysis and ordering came from an earlier model */
} tw_model_info;

/* Young's modulus (Pa), Poisson's ratio and density (kg/m^3) of a named material preset. */
TW_API tw_status tw_material_preset(const char* name, double* youngs_modulus,
                                    double* poisson_ratio, double* density);
/* Comma-separated names of the material presets. */
TW_API const char* tw_material_names(void);

/* Fill model options with the defaults above. */
TW_API void tw_model_options_default(tw_model_options* options);
/* Assemble the shell model of a mesh, find each vertex's antipode, and factor the stiffness once
 * (with every vertex-antipode pair in the factor's pattern); TW_ERR_SINGULAR if unfixed. */
TW_API tw_status tw_model_create(tw_mesh mesh, const tw_model_options* options,
                                 tw_progress_fn progress, void* user, tw_model* out);
/* Free a model handle (NULL is allowed). */
TW_API void tw_model_release(tw_model model);
/* Sizes and timings of the model; info->struct_size must be set by the caller. */
TW_API tw_status tw_model_get_info(tw_model model, tw_model_info* info);
/* Borrowed handle of the mesh the model lives on, valid while the model lives. */
TW_API tw_status tw_model_mesh(tw_model model, tw_mesh* out);
/* Displacement of every vertex (nv x 3) under k point forces (k x 3, N) at vertices ids. */
TW_API tw_status tw_model_solve_contacts(tw_model model, int32_t k, const int32_t* ids,
                                         const double* forces, double* displacements);
/* Coupling matrix of k contacts: normal part C_ij = d_i^T G_ij d_j (k x k) and, if block is not
 * NULL, the full translational 3k x 3k compliance (row-major); directions are k x 3 non-zero
 * vectors (normalised here). On the free fixture G is the inertia-relief compliance. */
TW_API tw_status tw_model_coupling(tw_model model, int32_t k, const int32_t* ids,
                                   const double* directions, double* normal, double* block);

/*---- Stiffness map ---------------------------------------------------------------------------*/
/* Per-vertex stiffness under paired pinch loads, computed once and cached in .twmap files. */

typedef struct tw_stiffness_map_s* tw_stiffness_map;

typedef enum tw_map_method {
  TW_MAP_AUTO = 0,               /* the fastest path */
  TW_MAP_SELECTED_INVERSION = 1, /* selected inversion on the factor */
  TW_MAP_BLOCKED_SOLVES = 2      /* reference: blocked multi-RHS solves */
} tw_map_method;

typedef struct tw_stiffness_options {
  size_t struct_size;
  double force;   /* grasp force F (N) of the paired load; 10 */
  int method;     /* tw_map_method; TW_MAP_AUTO */
  int block_size; /* right-hand sides per block for TW_MAP_BLOCKED_SOLVES; 32 */
  int threads;    /* 0 = all cores; clamped to the machine */
} tw_stiffness_options;

/* Flags of a stiffness-map vertex. */
enum {
  TW_MAP_PAIRED = 1,       /* loaded together with its antipode */
  TW_MAP_SINGLE = 2,       /* no antipode: single-point load against the fixture */
  TW_MAP_CLAMPED = 4,      /* clamped by the fixture: stiffness is +inf */
  TW_MAP_INNER = 8,        /* inner face, lip or solid part of a solid wall: never a contact
                              (stiffness NaN, no partner); ABI 0.2 */
  TW_MAP_SOLID = 16        /* with TW_MAP_INNER: a part too thick to be a wall (a handle) */
};

/* Fill stiffness options with the defaults above. */
TW_API void tw_stiffness_options_default(tw_stiffness_options* options);
/* Stiffness s(x) = F / |u_x| of every vertex under the paired pinch load, from one factorization. */
TW_API tw_status tw_stiffness_map_compute(tw_model model, const tw_stiffness_options* options,
                                          tw_progress_fn progress, void* user,
                                          tw_stiffness_map* out);
/* A stiffness map from caller arrays on a mesh (stiffness nv, N/m, +inf = clamped; partner nv or
 * NULL), e.g. an external FEM result: u_x = -(F / s_x) n_x, G_xx = n_x n_x^T / s_x, the partner
 * displacement -(F / s_y) n_y, rules TW_ANTIPODE_NONE. */
TW_API tw_status tw_stiffness_map_from_arrays(tw_mesh mesh, const double* stiffness,
                                              const int32_t* partner, double force,
                                              tw_stiffness_map* out);
/* Free a stiffness map (NULL is allowed). */
TW_API void tw_stiffness_map_release(tw_stiffness_map map);
/* Write the map to a versioned .twmap file (temporary file + rename: never a half file). */
TW_API tw_status tw_stiffness_map_save(tw_stiffness_map map, const char* path);
/* Read a .twmap file; a corrupt, truncated or foreign file is refused (TW_ERR_PARSE). */
TW_API tw_status tw_stiffness_map_load(const char* path, tw_stiffness_map* out);
/* Borrowed handle of the mesh the map lives on, valid while the map lives. */
TW_API tw_status tw_stiffness_map_mesh(tw_stiffness_map map, tw_mesh* out);
/* The grasp force F the map was computed with (N). */
TW_API tw_status tw_stiffness_map_force(tw_stiffness_map map, double* force);
/* View of the nv stiffness values s(x), N/m (+inf on clamped vertices). */
TW_API tw_status tw_stiffness_map_stiffness(tw_stiffness_map map, const double** out);
/* View of the nv x 3 displacement u_x of each vertex under its own load case, metres. */
TW_API tw_status tw_stiffness_map_displacement(tw_stiffness_map map, const double** out);
/* View of the nv x 3 displacement u_y of each vertex's antipode in the same load case. */
TW_API tw_status tw_stiffness_map_partner_displacement(tw_stiffness_map map, const double** out);
/* View of the nv partner vertex ids (-1 where there is none). */
TW_API tw_status tw_stiffness_map_partner(tw_stiffness_map map, const int32_t** out);
/* View of the nv antipode rules (tw_antipode_rule). */
TW_API tw_status tw_stiffness_map_rule(tw_stiffness_map map, const int32_t** out);
/* View of the nv flags (TW_MAP_PAIRED | TW_MAP_SINGLE | TW_MAP_CLAMPED | TW_MAP_INNER | TW_MAP_SOLID). */
TW_API tw_status tw_stiffness_map_flags(tw_stiffness_map map, const int32_t** out);
/* View of the nv x 9 translational compliance blocks G_xx (row-major 3x3), m/N. */
TW_API tw_status tw_stiffness_map_compliance(tw_stiffness_map map, const double** out);
/* Provenance as a JSON object (mesh hash, material, thickness, fixture, options, version). */
TW_API tw_status tw_stiffness_map_provenance(tw_stiffness_map map, const char** json);

/*---- Nonlinear pinch curve -------------------------------------------------------------------*/
/* Geometrically nonlinear force-deflection curve of one paired pinch, for the top few grasps. */
typedef struct tw_pinch_curve_s* tw_pinch_curve;

/* The first critical point on a pinch curve, from the inertia of the tangent. */
typedef enum tw_critical_kind {
  TW_CRITICAL_NONE = 0,
  TW_CRITICAL_LIMIT = 1,       /* the load passes a maximum (snap-through) */
  TW_CRITICAL_BIFURCATION = 2  /* a negative pivot appears while the load still rises (buckling) */
} tw_critical_kind;

typedef struct tw_pinch_curve_options {
  size_t struct_size;
  int32_t partner;   /* -2: the model's antipode of the vertex; -1: single-point load; else a vertex */
  double force_max;  /* N; 10 */
  int steps;         /* first step force_max / steps, adaptive after; 20 */
  int follower;      /* non-zero: the forces turn with the surface normals; 0 */
  int threads;       /* 0 = all cores */
  double max_deflection; /* m; > 0: the curve stops once |u_x| exceeds it; 0 = no limit */
} tw_pinch_curve_options;

typedef struct tw_pinch_curve_info {
  size_t struct_size;
  int32_t vertex, partner, points;   /* points: length of each curve view */
  int32_t critical_kind;             /* tw_critical_kind */
  double critical_force, critical_deflection;        /* N, m (|u_x|) */
  double half_stiffness_deflection, half_stiffness_force; /* tangent fell to half; -1 never */
  double linear_stiffness;           /* F / |u_x| of the linear model: the map's s(x), N/m */
  double axis[3];                    /* closing axis: towards the partner, or -n_x */
  int32_t completed;                 /* 1 when the curve reached force_max */
  int32_t cutbacks, factorizations;
} tw_pinch_curve_info;

/* Fill pinch-curve options with the defaults above. */
TW_API void tw_pinch_curve_options_default(tw_pinch_curve_options* options);
/* Geometrically nonlinear (EICR shell, arc-length) force-deflection curve of the paired pinch at
 * a vertex on the model's mesh, fixture and thickness; limit points are passed and reported. */
TW_API tw_status tw_model_pinch_curve(tw_model model, int32_t vertex, const tw_pinch_curve_options* options,
                                      tw_progress_fn progress, void* user, tw_pinch_curve* out);
/* Free a pinch curve (NULL is allowed). */
TW_API void tw_pinch_curve_release(tw_pinch_curve curve);
/* Summary of the curve; info->struct_size must be set by the caller. */
TW_API tw_status tw_pinch_curve_get_info(tw_pinch_curve curve, tw_pinch_curve_info* info);
/* View of the forces F of the curve's points (N), from 0. */
TW_API tw_status tw_pinch_curve_force(tw_pinch_curve curve, const double** out);
/* View of the deflections |u_x| of the curve's points (m). */
TW_API tw_status tw_pinch_curve_deflection(tw_pinch_curve curve, const double** out);
/* View of u_x along the closing axis at the curve's points (m). */
TW_API tw_status tw_pinch_curve_closing(tw_pinch_curve curve, const double** out);
/* View of the negative-pivot count of the tangent at the curve's points (-1: singular). */
TW_API tw_status tw_pinch_curve_negative_pivots(tw_pinch_curve curve, const int32_t** out);
/* Cut-backs and why the path stopped, one line each (empty when nothing happened). */
TW_API tw_status tw_pinch_curve_notes(tw_pinch_curve curve, const char** out);

/*---- Scores ----------------------------------------------------------------------------------*/
/* The paper's per-vertex score maps S_d, S_n, S_c, S_h and their product S_G. */
/* Which points form the neighbourhood N_d(x) of the contact and curvature scores. */
typedef enum tw_neighbourhood {
  TW_NEIGHBOURHOOD_PATCH = 0, /* vertices within d reachable from x through mesh edges inside the
                                 ball (the ball minus other walls, e.g. across a thin neck) */
  TW_NEIGHBOURHOOD_BALL = 1   /* every vertex within d (the paper's literal definition) */
} tw_neighbourhood;

/* Weights and parameters of the paper's grasp score (docs/scores.md); defaults are the paper's. */
typedef struct tw_score_options {
  size_t struct_size;
  double force;          /* grasp force F_G (N); 10 */
  double w_d;            /* deformation weight (transition sharpness of the tanh); 5 */
  double w_n;            /* contact weight; 1 */
  double w_c;            /* curvature weight (per 1/curvature_unit); 5 */
  double w_h;            /* height-bias weight; 0.5 */
  double delta_max;      /* acceptable deformation at F_G (m); 0.005 */
  double radius;         /* neighbourhood radius d (m); 0.01 */
  double up[3];          /* up axis of the height bias (normalised here); (0, 0, 1) */
  double curvature_unit; /* length unit of the fitted quadric's coefficients (m); 1e-3 = mm */
  int neighbourhood;     /* tw_neighbourhood; TW_NEIGHBOURHOOD_PATCH */
  int threads;           /* 0 = all cores; clamped to the machine */
} tw_score_options;

/* Fill score options with the defaults above. */
TW_API void tw_score_options_default(tw_score_options* options);
/* Per-vertex score maps of a stiffness map, each clipped to [0, 1], into caller arrays of nv
 * doubles (any may be NULL): deformation S_d, contact S_n, curvature S_c, height S_h, product S_G. */
TW_API tw_status tw_score_maps(tw_stiffness_map map, const tw_score_options* options, double* S_d,
                               double* S_n, double* S_c, double* S_h, double* S_G);

/*---- Grasps -----------------------------------------------------------------------------------*/
/* Ranked grasp sets (point contacts or a gripper) and the accessors of one grasp. */

typedef struct tw_grasp_set_s* tw_grasp_set;

/* Options of the two-contact ranking with ideal point tips (the paper's gripper). */
typedef struct tw_rank_options {
  size_t struct_size;
  tw_score_options scores; /* score weights, grasp force F_G and up axis */
  double max_width;        /* largest opening |x - y| (m); 0.085 */
  int32_t top;             /* grasps kept after suppression; <= 0 keeps all; 20 */
  double nms_distance;     /* a grasp is suppressed by a better one whose centre is closer than
                              this (m) and whose axis is within nms_angle_deg; 0.02 (0 = off) */
  double nms_angle_deg;    /* 30 */
  double mass;             /* object mass incl. contents (kg) for the force window; 0.2 */
  double friction;         /* Coulomb friction coefficient finger-object; 0.5 */
  int feasible_only;       /* 1: drop grasps whose force window is empty; 1 */
} tw_rank_options;

/* One ranked grasp. Arrays of two are (finger 1, finger 2); the grasp frame (DESIGN.md §7) has
 * its origin at the contact midpoint, x = closing axis finger 1 -> finger 2, z = approach. */
typedef struct tw_grasp {
  size_t struct_size;
  double pose[16];       /* row-major 4x4 pose of the gripper's root link in the object frame
                            (ideal point tips have no root link: their grasp frame); see grasp_frame */
  double width;          /* opening |contact 2 - contact 1| (m) */
  double contact[6];     /* contact points (m) */
  double normal[6];      /* outward unit surface normals at the contacts */
  double centre[3];      /* contact midpoint (m) */
  double axis[3];        /* unit closing axis, finger 1 -> finger 2 */
  double S_d, S_n, S_c, S_h, S_G; /* grasp score components (S_n, S_c: products over fingers) */
  double S_n_contact[2]; /* contact score of each finger */
  double S_c_contact[2]; /* curvature score of each finger */
  double overlap[2];     /* overlap fraction of each finger's contact (1 for point tips) */
  double deformation;    /* predicted max(|u_1|, |u_2|) at the grasp force F_G (m) */
  double force;          /* the grasp force F_G of the scores (N) */
  double force_min;      /* smallest grip force holding the weight without slip (N; inf: never) */
  double force_max;      /* largest grip force before the deformation reaches delta_max (N) */
  int32_t feasible;      /* 1 when force_min <= force_max */
  int32_t vertex[2];     /* mesh vertex of each contact */
  int32_t joint_count;   /* joint values available through tw_grasp_set_joints (0 for point tips) */
  /* Higher-order force window (tw_grasp_set_nonlinear_window; zero otherwise): */
  int32_t nonlinear;     /* 1 when force_max (and with order 2 S_d) come from the pinch curve */
  int32_t buckles_below_grip_force; /* 1 when the curve's first limit point lies below F_G */
  double limit_force;    /* force of the curve's first limit or bifurcation point (N; inf: none) */
  double force_max_linear; /* the linear window's upper end */
  double grasp_frame[16];  /* row-major 4x4 grasp frame (above) in the object frame, for every
                              planner (ABI 0.2) */
} tw_grasp;

/* Fill rank options with the defaults above. */
TW_API void tw_rank_options_default(tw_rank_options* options);
/* Rank every antipodal vertex pair of the map as a grasp with two ideal point tips: one candidate
 * per unordered pair, opening <= max_width, best S_G first, non-maximum suppressed, top kept. */
TW_API tw_status tw_rank_point_contacts(tw_stiffness_map map, const tw_rank_options* options,
                                        tw_grasp_set* out);
/* Free a grasp set (NULL is allowed). */
TW_API void tw_grasp_set_release(tw_grasp_set set);
/* Number of grasps in the set. */
TW_API tw_status tw_grasp_set_size(tw_grasp_set set, int32_t* count);
/* Copy grasp i (0 = best) into out; out->struct_size must be set by the caller. */
TW_API tw_status tw_grasp_set_get(tw_grasp_set set, int32_t i, tw_grasp* out);
/* Joint values of grasp i by URDF joint name: views of count names and values, valid while the
 * set lives (count 0 for point contacts). */
TW_API tw_status tw_grasp_set_joints(tw_grasp_set set, int32_t i, int32_t* count,
                                     const char* const** names, const double** values);
/* Provenance of the set as a JSON object (map provenance, options, candidate counts, version). */
TW_API tw_status tw_grasp_set_provenance(tw_grasp_set set, const char** json);

/*---- Grasps: higher-order force window -------------------------------------------------------*/
/* The nonlinear pinch curve applied to the first grasps of a ranked set. */
/* Options of the higher-order (nonlinear) force window. */
typedef struct tw_nonlinear_window_options {
  size_t struct_size;
  int32_t top;             /* the first top grasps get a pinch curve; 10 */
  int order;               /* 1: force window only; 2: also S_d (and S_G) from the nonlinear
                              deflection at F_G; 1 */
  int steps;               /* pinch-curve steps; 20 */
  int threads;             /* 0 = all cores */
  tw_score_options scores; /* delta_max and w_d of S_d (the ranking's scores); paper defaults */
} tw_nonlinear_window_options;

/* Fill nonlinear-window options with the defaults above. */
TW_API void tw_nonlinear_window_options_default(tw_nonlinear_window_options* options);
/* A copy of a grasp set whose first top grasps carry the pinch curve of their contact pair on
 * the model: force_max = min(force at delta_max on the curve, first limit force), limit_force,
 * buckles_below_grip_force, and with order 2 S_d from the curve's deflection at F_G. */
TW_API tw_status tw_grasp_set_nonlinear_window(tw_grasp_set set, tw_model model,
                                               const tw_nonlinear_window_options* options,
                                               tw_progress_fn progress, void* user, tw_grasp_set* out);
/* Borrowed pinch curve of grasp i (NULL when it has none), valid while the set lives. */
TW_API tw_status tw_grasp_set_curve(tw_grasp_set set, int32_t i, tw_pinch_curve* out);

/*---- Gripper ---------------------------------------------------------------------------------*/
/* Grippers from URDF: kinematics, the derived parallel jaw, collision and distance queries. */
typedef struct tw_gripper_s* tw_gripper;

typedef struct tw_gripper_options {
  size_t struct_size;
  const char* config_path;   /* override JSON (docs/grippers.md); NULL = <urdf stem>.gripper.json
                                beside the URDF when it exists */
  const char* package_path;  /* colon-separated folders searched for package://NAME/ URIs before
                                ROS_PACKAGE_PATH; NULL */
  int ignore_self_collision; /* ignore links named *_sc (self-collision only, e.g. Franka); 1 */
} tw_gripper_options;

typedef enum tw_joint_type {
  TW_JOINT_FIXED = 0,
  TW_JOINT_PRISMATIC = 1,
  TW_JOINT_REVOLUTE = 2,
  TW_JOINT_CONTINUOUS = 3
} tw_joint_type;

/* Role of a joint in the parallel-jaw abstraction. */
typedef enum tw_joint_role {
  TW_JOINT_OTHER = 0,   /* held at its base value (0 clamped into its limits) */
  TW_JOINT_CLOSING = 1, /* the actuated closing joint */
  TW_JOINT_COUPLED = 2, /* an independent joint driven symmetrically with it (e.g. WSG-50) */
  TW_JOINT_MIMIC = 3    /* follows another joint through <mimic> */
} tw_joint_role;

typedef struct tw_joint_info {
  size_t struct_size;
  const char* name;    /* views valid while the gripper lives */
  const char* parent;  /* parent link */
  const char* child;   /* child link */
  int32_t type;        /* tw_joint_type */
  int32_t role;        /* tw_joint_role */
  double lower, upper; /* limits (m or rad) */
  double axis[3];      /* in the joint frame */
  const char* mimic;   /* joint it follows, or NULL */
  double multiplier, offset; /* of the mimic, or of the coupling to the closing joint */
} tw_joint_info;

/* A finger pad's contact face: a width x height rectangle in its link's frame; normal points
 * towards the other finger, height_axis towards the fingertip. */
typedef struct tw_pad_info {
  size_t struct_size;
  const char* link;
  double centre[3], normal[3], width_axis[3], height_axis[3];
  double width, height; /* m */
} tw_pad_info;

typedef struct tw_gripper_info {
  size_t struct_size;
  const char* name;          /* robot name of the URDF */
  const char* root_link;
  const char* closing_joint;
  int32_t link_count, joint_count;
  double width_min, width_max; /* opening range between the pad faces (m) */
  double closing[3];           /* closing axis finger 1 -> finger 2, root frame */
  double approach[3];          /* approach axis palm -> fingertips, root frame */
  const char* derivation;      /* JSON: where closing joint, pads and axes came from */
} tw_gripper_info;

/* Fill gripper options with the defaults above. */
TW_API void tw_gripper_options_default(tw_gripper_options* options);
/* Load a URDF gripper (urdfdom; meshes via assimp) and derive its parallel jaw; options may be
 * NULL. TW_ERR_PARSE names the file and the problem, TW_ERR_IO a missing mesh. */
TW_API tw_status tw_gripper_load(const char* urdf_path, const tw_gripper_options* options, tw_gripper* out);
/* Free a gripper handle (NULL is allowed). */
TW_API void tw_gripper_release(tw_gripper gripper);
/* Name, sizes, width range and axes; info->struct_size must be set by the caller. */
TW_API tw_status tw_gripper_get_info(tw_gripper gripper, tw_gripper_info* info);
/* Joint i (URDF tree order, parents first) of the gripper. */
TW_API tw_status tw_gripper_joint(tw_gripper gripper, int32_t i, tw_joint_info* info);
/* Name of link i and whether it is ignored for collision (self-collision only). */
TW_API tw_status tw_gripper_link(tw_gripper gripper, int32_t i, const char** name, int32_t* ignored);
/* Pad face of finger 0 or 1. */
TW_API tw_status tw_gripper_pad(tw_gripper gripper, int32_t finger, tw_pad_info* info);
/* Every joint's value (joint_count doubles, mimics included) at an opening width (m). */
TW_API tw_status tw_gripper_joint_values(tw_gripper gripper, double width, double* values);
/* Opening width (m) at a closing-joint value. */
TW_API tw_status tw_gripper_width_at(tw_gripper gripper, double closing_value, double* width);
/* Row-major 4x4 TCP frame (pad-face midpoint, x closing, z approach) in the root frame at a width. */
TW_API tw_status tw_gripper_tcp(tw_gripper gripper, double width, double pose[16]);
/* Poses of every link (link_count x 16) and, if pads is not NULL, of both pad faces (2 x 16) in
 * the root frame at an opening width. */
TW_API tw_status tw_gripper_pose_at(tw_gripper gripper, double width, double* link_poses, double* pads);
/* Collision surface of link i in its link frame: with vertices/faces NULL, the counts only; else
 * caller arrays of vertex_count x 3 doubles and face_count x 3 ints. */
TW_API tw_status tw_gripper_link_surface(tw_gripper gripper, int32_t i, int32_t* vertex_count,
                                         int32_t* face_count, double* vertices, int32_t* faces);
/* Whether the gripper (root at pose, row-major 4x4 in the object frame) at a width touches the
 * mesh or lies inside it: hit 0/1 and the link found (-1 when none). */
TW_API tw_status tw_gripper_collides(tw_gripper gripper, tw_mesh mesh, const double pose[16], double width,
                                     int32_t* hit, int32_t* link);
/* Smallest distance (m, 0 when colliding) between the mesh and link (or every link when link is
 * -1) of the gripper at pose and width; nearest_link may be NULL. */
TW_API tw_status tw_gripper_distance(tw_gripper gripper, tw_mesh mesh, const double pose[16], double width,
                                     int32_t link, double* distance, int32_t* nearest_link);

/*---- Plugins ---------------------------------------------------------------------------------*/
/* Contact-patch plugins: discovery, loading, and one contact patch for testing. */

typedef struct tw_plugin_s* tw_plugin;

typedef struct tw_plugin_info {
  size_t struct_size;
  const char* name;        /* views valid while the plugin handle lives */
  const char* description;
  const char* path;        /* real path of the library file */
  uint32_t abi_version;    /* the plugin's TW_PLUGIN_ABI_VERSION (major << 16 | minor) */
} tw_plugin_info;

/* Called by tw_plugins_discover per file: info when loaded (refusal NULL), else info NULL and the
 * refusal message. Return non-zero to stop the discovery. */
typedef int (*tw_plugin_found_fn)(void* user, const char* path, const tw_plugin_info* info, const char* refusal);

/* Load a contact plugin: a path (with a '/') loads that file, a name is looked up in the plugin
 * folders; TW_ERR_PLUGIN names the file and why it was refused (ABI major, symbol, size). */
TW_API tw_status tw_plugin_load(const char* name_or_path, tw_plugin* out);
/* Free a plugin handle (NULL is allowed); the library stays loaded while something uses it. */
TW_API void tw_plugin_release(tw_plugin plugin);
/* Name, description, file and ABI version; info->struct_size must be set by the caller. */
TW_API tw_status tw_plugin_get_info(tw_plugin plugin, tw_plugin_info* info);
/* Report every plugin file in extra_paths (colon-separated files or folders, may be NULL), the
 * build's thinwall-plugins/ beside libthinwall, TW_BUILD_PLUGIN_DIR and THINWALL_PLUGIN_PATH. */
TW_API tw_status tw_plugins_discover(const char* extra_paths, tw_plugin_found_fn callback, void* user);
/* The plugin folders searched, colon-separated (a view valid until the next call on this thread). */
TW_API tw_status tw_plugin_folders(const char** folders);
/* One contact patch: creates the plugin's state from config_json (NULL = defaults), evaluates the
 * query into result (result->weights sized point_count by the caller) and frees the state. */
TW_API tw_status tw_plugin_contact_patch(tw_plugin plugin, const char* config_json,
                                         const tw_contact_query* query, tw_contact_result* result);

/*---- Planner ---------------------------------------------------------------------------------*/
/* Ranked, collision-free gripper poses on a stiffness map. */

/* Options of the gripper planner (rank.max_width is ignored: the gripper's range applies). */
typedef struct tw_plan_options {
  size_t struct_size;
  tw_rank_options rank;     /* scores (force F_G), top N, suppression, force window */
  int32_t approaches;       /* approach directions around each closing axis; 8 */
  double pregrasp_margin;   /* pre-grasp opening = contact width + this, capped at width_max (m); 0.01 */
  double approach_distance; /* straight approach along the approach axis checked for collision (m); 0.05, at most 1 */
  double approach_step;     /* spacing of the checked approach poses (m); 0 = auto (finger size); at most 1000 steps */
  double contact_clearance; /* the closed gripper opened by twice this must be collision-free (m); 5e-4 */
  uint64_t seed;            /* approach angles are jittered from this seed; 1 */
  const char* contact;      /* contact plugin name or path; NULL = "flat_pad" ("point_tip" for a
                               gripper whose pad faces have no area) */
  const char* contact_config; /* JSON settings of the plugin; NULL = its defaults */
  int32_t max_pairs;        /* antipodal pairs tried, best point-contact score first; 0 = all */
  int threads;              /* 0 = all cores; clamped to the machine */
  int ground;               /* 1: the object stands on the plane through its lowest vertex along
                               rank.scores.up, which the gripper may not reach below (pre-grasp,
                               approach and closed); 0: free space all around; 1 */
} tw_plan_options;

/* Fill plan options with the defaults above. */
TW_API void tw_plan_options_default(tw_plan_options* options);
/* Rank gripper poses on a stiffness map: antipodal pairs within the width range x approaches,
 * collision-filtered (pre-grasp, approach, closed), contact patches by the plugin, scored, NMS,
 * top N; each grasp carries the root pose, width, joint values by name, scores, provenance. */
TW_API tw_status tw_plan(tw_stiffness_map map, tw_gripper gripper, const tw_plan_options* options,
                         tw_progress_fn progress, void* user, tw_grasp_set* out);

/*---- Hands -----------------------------------------------------------------------------------*/
/* Multi-finger hands from URDF: closing, distances, the hand planner and Ferrari-Canny epsilon. */
typedef struct tw_hand_s* tw_hand;
typedef struct tw_hand_grasp_set_s* tw_hand_grasp_set;

/* Load a URDF as a hand (fingers = serial chains from the palm, docs/grippers.md); options as for
 * tw_gripper_load (config_path: the hand override file). TW_ERR_PARSE names what is missing. */
TW_API tw_status tw_hand_load(const char* urdf_path, const tw_gripper_options* options, tw_hand* out);
/* Free a hand handle (NULL is allowed). */
TW_API void tw_hand_release(tw_hand hand);
/* JSON view of the hand (joints, links, fingers with their closing joints and rates, spread joints,
 * approach axis, palm centre), valid while the hand lives. */
TW_API tw_status tw_hand_describe(tw_hand hand, const char** json);
/* Every joint's value (joint_count doubles, mimics included) at a spread drive value and one
 * closing drive per finger (finger_count doubles; NULL = all open). */
TW_API tw_status tw_hand_joint_values(tw_hand hand, double spread, const double* drives, double* values);
/* Poses of every link (link_count x 16, root frame) for every joint's value (joint_count). */
TW_API tw_status tw_hand_link_poses(tw_hand hand, const double* values, double* link_poses);
/* Collision surface of link i in its link frame, as tw_gripper_link_surface. */
TW_API tw_status tw_hand_link_surface(tw_hand hand, int32_t i, int32_t* vertex_count, int32_t* face_count,
                                      double* vertices, int32_t* faces);
/* Close every finger (GraspIt auto-grasp) with the root at pose (object frame) and the spread
 * drive at spread: drives (finger_count) where each finger stopped, touching (finger_count) 1 when
 * it touches within tolerance (m), and the smallest gap of each finger (finger_count, m). */
TW_API tw_status tw_hand_close(tw_hand hand, tw_mesh mesh, const double pose[16], double spread, double tolerance,
                               double* drives, int32_t* touching, double* gaps);

/* Smallest distance (m, 0 when touching or inside) between the mesh and link (or every link when
 * link is -1) of the hand at pose (object frame) with every joint's value (joint_count). */
TW_API tw_status tw_hand_distance(tw_hand hand, tw_mesh mesh, const double pose[16], const double* values,
                                  int32_t link, double* distance);

/* Options of the hand planner (docs/scores.md "Hands"). */
typedef struct tw_hand_plan_options {
  size_t struct_size;
  tw_score_options scores;  /* weights, grasp force F_G per contact, up axis */
  int32_t approaches;       /* approach directions on a sphere around the object; 48 */
  int32_t rolls;            /* rolls about each approach; 6 */
  int32_t spreads;          /* spread values over [0, spread range]; 3 */
  int32_t depths;           /* back-offs from the first touch over [clearance, standoff]; 2 */
  double clearance;         /* m; 0.002 */
  double standoff;          /* m; 0.02 */
  double tolerance;         /* a link nearer than this touches (m); 5e-4 */
  int palm_contact;         /* 1: the palm may touch (power grasp); 0 */
  int32_t min_contacts;     /* finger contacts needed; 0 = every finger */
  double friction;          /* mu of the friction cones for epsilon; 0.5 */
  int32_t cone_edges;       /* edges of each linearised cone; 8 */
  double epsilon_weight;    /* ranking key S_G * epsilon^weight; 0 (S_G alone) */
  int32_t top;              /* grasps kept; <= 0 keeps all; 10 */
  double nms_distance;      /* suppression radius of grasp centres (m); 0.01 */
  double nms_angle_deg;     /* and of approach axes; 30 */
  int32_t shortlist;        /* candidates re-scored through the full coupling; 0 = max(30, 3 top) */
  uint64_t seed;            /* phases of the sampling; 1 */
  int threads;              /* 0 = all cores */
  int ground;               /* 1: the hand may not reach below the object's lowest point; 1 */
  int closure_first;        /* 1: force-closed grasps (epsilon > 0) rank before the others; 1 */
} tw_hand_plan_options;

/* Fill hand plan options with the defaults above. */
TW_API void tw_hand_plan_options_default(tw_hand_plan_options* options);
/* Plan hand grasps on a model (its factorization gives the coupling matrix) and its stiffness map:
 * each grasp closed, collision-checked, scored by S_G with u = C f and by Ferrari-Canny epsilon. */
TW_API tw_status tw_hand_plan(tw_model model, tw_stiffness_map map, tw_hand hand, const tw_hand_plan_options* options,
                              tw_progress_fn progress, void* user, tw_hand_grasp_set* out);
/* Free a hand grasp set (NULL is allowed). */
TW_API void tw_hand_grasp_set_release(tw_hand_grasp_set set);
/* Number of grasps in the set. */
TW_API tw_status tw_hand_grasp_set_size(tw_hand_grasp_set set, int32_t* count);
/* The grasps as JSON (pose, joints by URDF name, contacts with forces and deformations, scores,
 * epsilon) and the provenance: a view valid while the set lives. */
TW_API tw_status tw_hand_grasp_set_json(tw_hand_grasp_set set, const char** json);
/* Ferrari-Canny epsilon of k contacts (points and outward normals k x 3): friction mu, cone_edges
 * edges per cone, torques about centre divided by torque_scale (m); 0 when not force-closed. */
TW_API tw_status tw_ferrari_canny(int32_t k, const double* points, const double* normals, double friction,
                                  int32_t cone_edges, const double centre[3], double torque_scale, double* epsilon);
/* Contact deformation through the coupling matrix: k surface points (k x 3 vertex ids and k x 3
 * barycentric weights), forces (k x 3, N) -> displacements u = G f (k x 3, m). The ids are of the
 * mesh the model was created from (for a mid-surface model the user's, each vertex taken to the
 * model vertex beneath it, as tw_hand_plan does). */
TW_API tw_status tw_model_contact_deformation(tw_model model, int32_t k, const int32_t* vertices,
                                              const double* weights, const double* forces, double* displacements);
/*---- BLAS kernel and reference timing --------------------------------------------------------*/
/* Which BLAS the library runs on, and the factorization other timings are stated against. */
/* The BLAS the library runs on. OpenBLAS picks its kernel when it loads and reads the environment
 * variable OPENBLAS_CORETYPE only then; on a CPU it does not recognise (e.g. some cloud VMs) it
 * falls back to a generic kernel (Prescott) that runs the factorization 3-10x slower. When
 * generic is 1, start the program with OPENBLAS_CORETYPE=<recommended_core>. */
typedef struct tw_blas_info {
  size_t struct_size;
  char library[256];         /* file of the loaded OpenBLAS */
  char config[128];          /* openblas_get_config(), e.g. "OpenBLAS 0.3.21 DYNAMIC_ARCH ..." */
  char core[32];             /* the kernel in use, openblas_get_corename(), e.g. "Haswell" */
  char recommended_core[32]; /* the kernel the CPU's feature flags call for ("" without AVX2) */
  int generic;               /* 1: the kernel leaves the CPU's AVX2 / AVX-512 unused */
  int threads;               /* OpenBLAS threads */
  double dgemm_gflops;       /* dgemm speed measured for dgemm_seconds (n = 1024); 0 if not asked */
} tw_blas_info;

/* Which BLAS library, kernel and threads the library runs on; with dgemm_seconds > 0 also
 * measures dgemm GFLOP/s for about that long (<= 60 s). info->struct_size must be set. */
TW_API tw_status tw_blas_get_info(double dgemm_seconds, tw_blas_info* info);

/* The benchmark unit of docs/stiffness_map.md: one CHOLMOD analyse + factor of a model's
 * stiffness without its pinch pairs (CHOLMOD's default orderings, supernodal), timed now. */
typedef struct tw_reference_factorization {
  size_t struct_size;
  double analyse_seconds, factor_seconds; /* the unit is their sum */
  int64_t nnz_factor;                     /* nonzeros of that factor */
  double flops;                           /* of that factorization (CHOLMOD's count) */
} tw_reference_factorization;

/* Reassemble the model's stiffness without the pair pattern and time CHOLMOD's analyse + factor
 * of it in this process, under its BLAS (to state other timings as ratios); out->struct_size set. */
TW_API tw_status tw_model_time_reference(tw_model model, tw_reference_factorization* out);

#ifdef __cplusplus
}
#endif

#endif /* THINWALL_THINWALL_H */
