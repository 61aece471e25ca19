#pragma once
// Linear boundary curves (RefineOptions::linearBoundaryCurves; face-varying `boundaries`, which is
// OpenSubdiv's FVAR_LINEAR_BOUNDARIES): every boundary vertex keeps its point at each split and
// every boundary edge point is the midpoint of its edge, so the boundary is the polyline of its
// control points, linear in the parameter (the degree-1 B-spline of the polygon: midpoint insertion
// does not read the intervals). With uniform intervals the cubic boundary rules already give this
// once the control boundary vertices are held (collinear, evenly spaced points are a fixed point of
// them); with others the edge points next to a held vertex read the interval beyond it, and these
// rows replace them (docs/scheme.md "Face-varying data").
#include <vector>

#include "../child_origin.h"
#include "../mesh.h"
#include "split_step.h"

namespace hnuss::far {

// Only the control mesh's boundary is linear: the boundaries that the slit of infinitely sharp
// creases adds before the first level keep the crease rules (B-spline crease curves). Edges are
// flagged per level (`linear`, one per edge of the mesh at hand).

// Replaces the rows of `split` (a split of `parent`, whose vertices have `sharpness`, empty for
// none) for the parent's linear edges (the midpoint of the two ends) and the vertices between two
// of them: held ones stay put, the others take the cubic vertex rule fed by those midpoints,
// which leaves every point on a line where it is (linear_boundary.cpp).
void applyLinearBoundaries(SplitResult& split, const Mesh& parent, const std::vector<double>& sharpness,
                           const std::vector<char>& linear);

// The linear edges of a split's child mesh: the halves of the parent's linear edges.
std::vector<char> childLinearEdges(const Mesh& child, const std::vector<ChildOrigin>& origins,
                                   const std::vector<char>& parentLinear);

// The linear edges of the hybrid mesh from its base level's: a boundary edge between copies of
// the two ends of a linear edge, or between two copies of one vertex on one.
std::vector<char> hybridLinearEdges(const Mesh& base, const std::vector<char>& baseLinear, const Mesh& hybrid,
                                    const std::vector<int>& parents);

}  // namespace hnuss::far
