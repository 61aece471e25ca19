#pragma once
// Infinitely sharp creases (`t crease ... s`, s >= 10) as boundaries (docs/scheme.md "Creases"):
// before the first level the mesh is slit along them, each vertex on one becoming a copy per
// sector of its faces between crease edges, so that each side of a crease is an open boundary
// whose curve is the B-spline of the crease polygon with its intervals (both sides: the same
// points, the same rules, so the surface is C0 across). A vertex where three or more sharp edges
// meet (boundary edges count) or that carries a corner tag is a corner: its copies get sharpness
// 10, as OpenSubdiv's corner rule. Finite creases and corner tags elsewhere carry over.
//
// Not yet (refused, naming the vertex): an infinite crease that ends inside the surface (a dart),
// one that turns at a vertex of valence 4 (a sector of one face would have to follow the crease
// curve), crease vertices that are EPs or boundary vertices of three faces or more.
#include <vector>

#include "../mesh.h"

namespace hnuss::far {

bool hasInfiniteCreases(const Mesh& m);

struct CreaseSlit {
    Mesh mesh;                    // the same faces, crease vertices split into copies
    std::vector<int> parent;      // vertex of `m` of each copy
    std::vector<double> sharpness;      // per copy (corners: 10), empty when none
    std::vector<double> edgeSharpness;  // per edge of `mesh` (finite creases), empty when none
    // Per copy, or empty: a side of one face where the crease turns at a vertex that is no
    // corner; the crease curve runs on through it (a smooth corner, smooth_corner.h).
    std::vector<char> smoothCorner;
};

// Throws Error naming the vertex where the slit is not supported yet.
CreaseSlit slitInfiniteCreases(const Mesh& m);

}  // namespace hnuss::far
