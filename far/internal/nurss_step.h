#pragma once
// The NURSS pre-step (Section 3: "if the control grid is not all quadrilaterals, we apply a single
// NURSS refinement in advance"; rules of Section 4.1, Eqs 5-7): every face with n corners becomes n
// quads around a face point, every edge is halved. The result is all quads, ready for HNUSS.
//
// Rules: quad face points and all edge points are tensor products of the 1D knot-insertion rules
// (Eq 5 is the tensor face rule, Eq 6 the tensor edge rule) in which the interval "beyond" an EP
// along spoke i is (d_{i-2} + d_{i+2}) / 2, the average that Eq 5's ω_i puts there. Vertex points:
// the tensor rule where the 3x3 neighbourhood is a regular quad grid, Eq 7 at EPs and next to
// non-quad faces, the 1D curve rule on the boundary. The paper gives no non-uniform face point for
// a face with n != 4 corners; hnuss uses the average of its corners (Catmull–Clark's, which NURSS
// reduces to for uniform intervals). Intervals: every edge halves; the new edge from a face point
// to the midpoint of edge k is parallel to edges k-1 and k+1, so it gets half their interval: the
// face's intervals must be equal on alternate edges (all equal when n is odd), else Error.
// Zero intervals are refused in a mesh that needs this step.
#include "../mesh.h"
#include "../refine_options.h"
#include "split_step.h"

namespace hnuss::far {

// A face of more or fewer than 4 sides whose edges all have interval 0: the zero polygon that
// stands for an EP in every refined level (hybrid_step.h). A refined level written out and read
// back holds such faces; it is refined on as the level it was (no NURSS step, no hybrid step).
bool isZeroPolygon(const Mesh& mesh, int f);

// True if any face is neither a quad nor a zero polygon.
bool needsNurssStep(const Mesh& mesh);

// `mode`: EdgeOnly smooths the corners of one face (smooth_corner.h): the boundary curve's rules
// run through them; every other mode keeps them where they are.
SplitResult nurssStep(const Mesh& mesh, BoundaryInterpolation mode = BoundaryInterpolation::EdgeAndCorner);

}  // namespace hnuss::far
