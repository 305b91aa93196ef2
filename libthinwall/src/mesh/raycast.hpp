// Ray casts against the mesh (Embree): antipodes for paired pinch loads.
#pragma once
#include <cstdint>

#include "mesh/mesh.hpp"

namespace tw {

// Antipode of every vertex per DESIGN.md §5: first exit of the ray from x along -n(x); under
// TW_PINCH_AUTO, retried along -n projected perpendicular to up; a partner farther than
// max_pinch_width does not count (the next rule is tried, else none). Outputs (each may be null):
// partner vertex (nearest vertex of the hit face, -1 if none), hit point (nv x 3), distance, rule
// (tw_antipode_rule); hit point and distance are NaN where no rule found a partner.
void compute_antipodes(const Mesh& mesh, const tw_antipode_options& options, int32_t* partner,
                       double* hit_point, double* distance, int32_t* rule);

}  // namespace tw
