// Which surface the shell model lives on (issue 15): the mesh as given, or the mid-surface of its
// solid wall with the map kept on the mesh the user gave.
#pragma once
#include "fem/model.hpp"
#include "mesh/midsurface.hpp"
#include "mesh/walls.hpp"

namespace tw::fem {

// The surface models (values equal tw_surface).
enum SurfaceChoice : int { kSurfaceAuto = 0, kSurfaceAsIs = 1, kSurfaceMidsurface = 2 };

// Settings of the surface choice.
struct SurfaceSettings {
  int surface = kSurfaceAuto;
  WallSettings walls;
  MidSurfaceSettings midsurface;
  bool measured_thickness = false;  // the mid-surface model takes the measured wall as thickness
};

// A model built on the chosen surface and the wall analysis that chose it.
struct SurfaceModel {
  std::shared_ptr<Model> model;
  WallAnalysis walls;
};

// Analyses the walls, then builds the model on the chosen surface. On the mid-surface every
// outer-face vertex of mesh is anchored to the model vertex beneath it (the largest barycentric
// weight: a snap, so each pair lies in the factor's pattern) and paired with the outer-face vertex
// across the object; inner, lip and solid vertices are flagged kMapInner. The thickness is the
// user's (a field is carried over from the nearest outer-face vertex) unless measured_thickness.
SurfaceModel build_surface_model(MeshPtr mesh, const ModelOptions& options, const SurfaceSettings& settings,
                                 ProgressFn progress, void* user);

}  // namespace tw::fem
