#pragma once
// A corner of one face that OpenSubdiv's edge-only boundary mode smooths (docs/scheme.md "Smooth
// corners"): the boundary curve runs through it as through any boundary vertex, so the curve's
// rules there see the other boundary edge where edge-and-corner sees the mirrored phantom. A
// corner tag of sharpness 10 or more makes it an interpolated corner again. The one-face sides of
// turning infinite creases are smooth corners too (crease_slit.h); Refiner::smoothCorners has
// both, per level.
#include <vector>

#include "../mesh.h"
#include "../refine_options.h"

namespace hnuss::far {

// `sharpness`: the level's vertex sharpness (empty: none).
inline bool isSmoothCorner(const Mesh& m, int v, BoundaryInterpolation mode, const std::vector<double>& sharpness) {
    return mode == BoundaryInterpolation::EdgeOnly && m.isBoundaryVertex(v) && m.vertexFaceCount(v) == 1 &&
           (sharpness.empty() || sharpness[v] < kInfiniteSharpness);
}

}  // namespace hnuss::far
