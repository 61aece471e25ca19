#pragma once
// Elements of the limit basis of a refinement level: the parameter squares on which the level-k
// basis functions (the limit stencils over level k, LimitOptions::sourceLevel = k) are bicubic
// polynomials, for integrating with them (isogeometric analysis, examples/poisson).
//
// Each split halves every knot interval (midpoint insertion), and a face's (u, v) maps linearly
// onto its knot rectangle (limit_stencil_table.h), so the knot lines of level k cut control quad
// f into the 2^k x 2^k squares of side 2^-k: the regular faces of level k, on each of which the
// basis is one bicubic B-spline patch, except on the square at an EP corner of its control face:
// that square touches the extraordinary zero n-gon, and there the basis is made of infinitely many
// polynomial rings shrinking to the EP (Section 3, the stationary local scheme of the Appendix).
// Such a square has its corner flagged: integrate it by subdividing towards that corner (its
// child at the corner is again such a square, the other three are bicubic, except the ones named
// by `fineChildren`, below). This holds at level 0 too: the level-1 points whose functions reach a face that does not touch an EP
// are all knot insertions of the control points (only the n corners of a zero n-gon are not, and
// their functions stay within the faces around the EP), so each level-0 function is one bicubic
// there.
// Next to an extraordinary boundary vertex (a boundary vertex with 3 faces or more, docs/math.md
// §8) the knot structure of the first and last interior spokes is not a tensor product at one
// square's scale: the square that continues the EP's corner square along such a spoke is bicubic
// only on its four children, at every depth (measured: docs/math.md §8,
// tests/test_limit_elements.cpp). So that
// square is listed as its four children (at level 0 it lies in the next face along the spoke),
// and the corner square names its children along such spokes in `fineChildren`. A corner of one
// face that edge-only smooths (docs/math.md §9) is flagged like an EP, and there the same holds
// along both boundary edges: the squares that continue its corner square along them are split.
// A cone point (an infinitely sharp corner tag at a regular vertex) is flagged too; only its
// corner squares are not bicubic (measured, docs/math.md §10). Beside an infinitely sharp crease
// (a boundary on each side) the corners are read from the mesh slit along it, so each face corner
// is flagged as its side is. A boundary EP held by an infinite corner tag has a boundary EP's
// elements (measured; some of its corner squares are bicubic: a conservative flag).
// The zero-width strips and zero n-gons of the hybrid mesh have no parameter area and so no
// elements. tests/test_limit_elements.cpp checks that the basis is polynomial on every square
// that has no flagged corner (levels 0-2, non-uniform intervals too) and not on flagged ones.
#include <vector>

#include "mesh.h"
#include "refine_options.h"

namespace hnuss::far {

struct LimitElement {
    int face = 0;       // control quad (LimitLocation::face)
    double u0 = 0.0;    // the square [u0, u0 + size] x [v0, v0 + size] of the face's (u, v)
    double v0 = 0.0;
    double size = 1.0;
    // Bit j set: corner j of the square ((0,0), (1,0), (1,1), (0,1) in the face's frame, as the
    // face's own corners) is an extraordinary point, where the basis is not polynomial.
    int epCorners = 0;
    // Bit j set (only with epCorners): when the square is split towards its EP corner, its child j
    // is bicubic only on its own four children. The child at the EP corner carries the same bits
    // (the rings of the stationary scheme repeat).
    int fineChildren = 0;
};

// Elements of `level` (>= 0): per control face in order, the squares row by row (v outer, u
// inner), a square split next to a boundary EP as its four children in place (children in the
// order of their corners). Together they tile each face. Control faces with a zero knot interval
// span no area of the limit surface (a multiple knot) and are skipped, and so are the faces that
// are not part of it with boundary interpolation `mode` (limit_holes.h). Throws Error for a mesh
// with non-quad faces (its NURSS pre-step changes the location faces) or a level out of range.
std::vector<LimitElement> limitElements(const Mesh& control, int level,
                                        BoundaryInterpolation mode = BoundaryInterpolation::EdgeAndCorner);

// Whether vertex v of a control mesh is an extraordinary point: interior with valence != 4, or on
// the boundary with 3 faces or more, or (in edge-only) a corner of one face that it smooths, or
// an infinitely sharp corner at a regular vertex (a cone point, docs/math.md §10).
bool isExtraordinaryPoint(const Mesh& control, int v, BoundaryInterpolation mode = BoundaryInterpolation::EdgeAndCorner);

}  // namespace hnuss::far
