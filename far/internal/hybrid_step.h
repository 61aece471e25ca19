#pragma once
// The paper's first level (Section 3, Fig. 3): parametric lines are traced from every EP through
// regular vertices to an EP or the boundary ("virtual" edges). Around each vertex, its faces are
// grouped into wedges separated by virtual edges; each wedge becomes one new vertex. An EP's n
// wedges form a zero-interval n-gon, a crossing of two lines a zero quad, and every virtual edge a
// strip of zero width; all other edges keep their intervals.
#include <vector>

#include "first_level_rule.h"
#include "../mesh.h"
#include "../refine_options.h"
#include "../stencil_table.h"

namespace hnuss::far {

struct HybridResult {
    Mesh mesh;
    StencilTable<double> table;  // hybrid vertices from control vertices
    std::vector<int> parents;    // control vertex of each hybrid vertex
    std::vector<FirstLevelFallback> fallbacks;  // EPs where the selected rule fell back to Section 3
    // Set where the control mesh was slit along infinitely sharp creases first (crease_slit.h):
    // the hybrid vertices' and edges' sharpness then comes from the slit mesh, not the control's.
    bool slit = false;
    std::vector<double> vertexSharpness, edgeSharpness;
    std::vector<char> smoothCorners;  // per hybrid vertex: a one-face side of a turning crease
};

// Whether `m` is a refined level read back (it holds an extraordinary zero face, split_classes.h):
// then the hybrid step is the identity.
bool isRefinedLevel(const Mesh& m);

// Checks what the rules need (all faces quads, no EP on the boundary, positive spoke intervals at
// EPs, no rule dividing by zero). Throws Error naming the vertex / face.
HybridResult hybridStep(const Mesh& control, const RefineOptions& options);

}  // namespace hnuss::far
