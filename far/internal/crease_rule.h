#pragma once
// OpenSubdiv's semi-sharp creases (`t crease`, TopologyDescriptor::creases) at regular vertices:
// at each split an edge of sharpness S > 0 gets the sharp edge point (S >= 1; S P_sharp + (1 - S)
// P_smooth below 1) and its two children S - 1 (uniform decay); a vertex's point follows
// OpenSubdiv's rule from its sharp edges (boundary edges count, being infinitely sharp) and its
// own sharpness: smooth with none or one (a dart), the crease rule with two, fixed with more or
// when the vertex is sharp itself; where the rule changes from this level to the next, the two
// are blended by the mean sharpness of what runs out (Sdc's fractional weight). The sharp rules
// are this scheme's boundary rules along the crease polygon: the 1D knot insertions of
// knot_insertion.h with the crease's own intervals (an end of the polygon, at a dart or a corner,
// sees the mirrored phantom as at a boundary), so with uniform intervals they are Catmull–Clark's
// (tests/test_creases.cpp against OpenSubdiv).
//
// Infinitely sharp creases are slit into boundaries before the first level (crease_slit.h), and
// these rules never see them, except in the NURSS step of a mesh with non-quad faces, which
// applies every tag once (Refiner) before level 1 is slit. Not yet (refused, naming the edge):
// semi-sharp creases at EPs or on an EP's parametric line (for a mesh with non-quad faces: what
// the NURSS step leaves), edges of interval 0. A crease tag on a boundary edge changes nothing
// (it is sharp already).
#include <vector>

#include "../mesh.h"
#include "split_step.h"

namespace hnuss::far {

// Throws Error naming the first tagged edge whose sharpness hnuss cannot honour yet.
void checkCreaseTags(const Mesh& control);

// Sharpness of the hybrid mesh's edges from the base level's (empty stays empty); throws Error if
// a sharp edge's end became more than one wedge.
std::vector<double> hybridEdgeSharpness(const Mesh& base, const std::vector<double>& baseSharpness,
                                        const Mesh& hybrid, const std::vector<int>& parents);

// Applies the sharp rules to a split of `parent` (edge sharpness `edges`, vertex sharpness
// `vertices`, either empty for none): the points of crease edges and of vertices on them. Returns
// per parent vertex whether its vertex point was set here (the corner rule leaves those alone).
std::vector<char> applyCreaseRule(SplitResult& split, const Mesh& parent, const std::vector<double>& edges,
                                  const std::vector<double>& vertices);

// The children's edge sharpness (empty when none is left).
std::vector<double> childEdgeSharpness(const Mesh& parent, const std::vector<double>& edges, const Mesh& child,
                                       const std::vector<ChildOrigin>& origins);

}  // namespace hnuss::far
