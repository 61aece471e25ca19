#pragma once
// OpenSubdiv's vertex sharpness (`t corner`, TopologyDescriptor::corners) where its meaning needs
// no rule beyond the vertex point's: at regular vertices (valence 4 inside, two faces on the
// boundary) and at corners of one face. A vertex of sharpness s keeps its vertex point where it is
// (P' = P) at each split while s >= 1, blends P' = s P + (1 - s) P'_smooth at the split where
// 0 < s < 1, and is smooth after; its vertex point carries s - 1 to the next level (s >= 10 is
// infinite and stays). Edge and face points never change, as in OpenSubdiv. At a regular vertex
// the smooth rule is the tensor product of knot insertions, Catmull–Clark's with uniform intervals,
// so with uniform intervals this is OpenSubdiv's surface (tests/test_corners.cpp). Level 1's split
// is the first to use s: the hybrid step leaves a vertex that is on no EP's parametric line
// where it is (checked: its hybrid row is the identity).
//
// Infinite sharpness at a regular vertex makes a cone point (isInfiniteCorner); at an EP the first
// level puts its zero polygon at the vertex (hybrid_rules.cpp), which holds it; on an EP's
// parametric line both copies the hybrid step makes of the vertex are the vertex and held
// (hybridSharpness; docs/math.md §10). Not yet (refused, naming the vertex): finite sharpness at
// EPs and at vertices the hybrid step splits. On a mesh with
// non-quad faces the NURSS step applies the tag first (Refiner) and the rest of it is checked for
// level 1. A corner of one face is interpolated in edge-and-corner and none at
// every level already (its split row is P' = P, which the rule leaves so); in edge-only the tag
// holds its smooth corner as at any vertex, and an infinite sharpness makes it the interpolated
// corner again (smooth_corner.h).
#include <string>
#include <vector>

#include "../mesh.h"
#include "../refine_options.h"
#include "../stencil_table.h"
#include "split_step.h"

namespace hnuss::far {

// Throws Error naming the first tagged vertex whose sharpness hnuss cannot honour yet.
void checkCornerTags(const Mesh& control);

// An infinitely sharp corner at a regular vertex (valence 4 inside, two faces on the boundary) of a
// level with `sharpness` (empty: none): a cone point, whose neighbourhood is no B-spline patch at
// any depth; the limit factory gives it a local scheme (docs/math.md §10).
inline bool isInfiniteCorner(const Mesh& m, int v, double sharpness) {
    if (sharpness < kInfiniteSharpness) return false;
    return m.isBoundaryVertex(v) ? m.vertexFaceCount(v) == 2 : m.valence(v) == 4;
}
inline bool isInfiniteCorner(const Mesh& m, int v, const std::vector<double>& sharpness) {
    return !sharpness.empty() && isInfiniteCorner(m, v, sharpness[v]);
}

// A sharpness as messages print it ("2.5", "10").
std::string sharpnessText(double s);

// The next level's sharpness of a vertex point.
inline double childSharpness(double s) { return s >= kInfiniteSharpness ? kInfiniteSharpness : (s > 1.0 ? s - 1.0 : 0.0); }

// Sharpness of the hybrid mesh's vertices from their parents' (empty stays empty). A vertex of
// infinite sharpness that the hybrid step copied across a zero strip (an EP's line) has every
// copy's row in `hybridTable` replaced by the vertex itself, and each copy keeps the sharpness.
// Throws Error if a vertex of finite sharpness became more than one wedge or moved.
std::vector<double> hybridSharpness(const std::vector<double>& base, const std::vector<int>& parents,
                                    StencilTable<double>& hybridTable);

// Applies the rule to a split of `parent` whose vertices have `sharpness` (empty: none) and
// returns the new level's sharpness (empty when none is left). Vertices flagged in `keep` (the
// crease rule set their points, crease_rule.h) keep their rows; their sharpness still decrements.
std::vector<double> applyCornerRule(SplitResult& split, const std::vector<double>& sharpness,
                                    const std::vector<char>& keep = {});

}  // namespace hnuss::far
