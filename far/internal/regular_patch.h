// Regular faces as bicubic B-spline patches: the 4x4 control grid around a face with its knot
// intervals, mirrored phantoms beyond open boundaries, and the tensor-product weights
// (docs/math.md §1). Internal to far (the limit factory).
#pragma once

#include <array>

#include "../mesh.h"
#include "limit_rows.h"

namespace hnuss::far::limit {

// The 4x4 control grid of a regular face in its own frame: grid (a, b), a, b in -1..2, (0,0) at
// corner 0, (1,0) at corner 1, (0,1) at corner 3; points beyond an open boundary are the mirrored
// phantoms 2 P_0 - P_1. intervalsU/V: (beyond, -1..0, face, 1..2, beyond) as in patch_basis.h.
struct Patch {
    std::array<Sparse, 16> points;  // index (b + 1) * 4 + (a + 1)
    double intervalsU[5], intervalsV[5];
};

// Regular: valence 4 inside, at most 3 on a boundary.
bool isRegularVertex(const Mesh& m, int v);

// The vertices of the grid, vertex[(b + 1) * 4 + (a + 1)], -1 where an open boundary leaves a
// cell empty, and the knot intervals (as in Patch).
struct PatchGrid {
    int vertex[16];
    double intervalsU[5], intervalsV[5];
};

// Fills `out` if face f is regular: every corner regular with only quads around it, so that the
// 3x3 faces around f are quads (no extraordinary n-gon). Before the hybrid level (strictEps) all
// 16 points must also be regular: an EP in the block is replaced by a zero n-gon whose first-level
// points do not follow knot insertion.
bool gatherGrid(const Mesh& m, int f, bool strictEps, PatchGrid& out);

// gatherGrid, with the mirrored phantoms beyond open boundaries as combinations of grid points.
bool gatherPatch(const Mesh& m, int f, bool strictEps, Patch& out);

// Weights of the 16 patch points for each quantity at (u, v) of the patch's face.
// Without `second`, the second-derivative weights are left 0.
std::array<std::array<double, 16>, kQuantities> patchWeights(const Patch& p, double u, double v,
                                                            bool second = true);

}  // namespace hnuss::far::limit
