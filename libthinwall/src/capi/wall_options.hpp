// Translation of tw_wall_options into the mesh room's settings (shared by the mesh and model APIs).
#pragma once
#include <string>

#include "capi/guard.hpp"
#include "mesh/midsurface.hpp"
#include "mesh/walls.hpp"

namespace tw::capi {

// Checks a tw_wall_options (argument named for the caller) and splits it into the analysis and
// mid-surface settings.
inline void translate_walls(const tw_wall_options& o, const char* function, const char* argument, WallSettings& walls,
                            MidSurfaceSettings& mid) {
  const std::string name = std::string(argument) + ".";
  if (o.struct_size != sizeof(tw_wall_options))
    throw Error(tw::Status::invalid_argument, std::string(function) + ": " + argument +
                                             ".struct_size is not valid (fill it with tw_wall_options_default)");
  require_finite(o.max_wall, function, (name + "max_wall").c_str(), true);
  require_finite(o.max_angle_deg, function, (name + "max_angle_deg").c_str(), true);
  require_finite(o.min_wall_share, function, (name + "min_wall_share").c_str());
  require_finite(o.target_edge, function, (name + "target_edge").c_str());
  if (o.target_edge < 0)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": " + name + "target_edge must be >= 0 (0 = mean edge)");
  if (o.remesh_iterations < 1 || o.remesh_iterations > 100)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": " + name + "remesh_iterations " +
                                             std::to_string(o.remesh_iterations) + " must be in 1..100");
  walls.max_wall = o.max_wall;
  walls.max_angle_deg = o.max_angle_deg;
  walls.escape_rays = o.escape_rays;
  walls.min_wall_share = o.min_wall_share;
  mid.target_edge = o.target_edge;
  mid.remesh_iterations = o.remesh_iterations;
}

}  // namespace tw::capi
