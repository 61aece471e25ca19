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

#include "../mesh.h"
#include "split_step.h"

namespace hnuss::far {

// Replaces the rows of `split` (a split of `parent`, whose vertices have `sharpness`, empty for
// none) for the parent's boundary edges (the midpoint of the two ends) and boundary vertices: held
// ones stay put, the others take the cubic vertex rule fed by those midpoints, which leaves every
// point on a line where it is (linear_boundary.cpp).
void applyLinearBoundaries(SplitResult& split, const Mesh& parent, const std::vector<double>& sharpness);

}  // namespace hnuss::far
