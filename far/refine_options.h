#pragma once
// Scheme options shared by the API and every CLI command.
#include <cstdint>
#include <string>
#include <vector>

namespace hnuss::far {

// Rule for the EP points P^{0,0} of the first level. Section42 (default): the points are placed in
// the tangent plane of the eigen-polyhedron scheme so that the limit at the EP is its limit point
// (section42_rule.h); where that rule cannot be applied an EP falls back to Section3, and the
// Refiner lists it (Refiner::firstLevelFallbacks). Section3: p_i, q_i of Section 3.
enum class FirstLevelRule { Section42, Section3 };

// alpha_j of the zero-face rule (Section 3, after Eq 4). Corrected: d_j d_{j+1} in the numerator,
// which reproduces bicubic NURBS at n = 4 (docs/math.md §3); Printed: d_{j-1} d_{j+2} as printed.
enum class AlphaVariant { Corrected, Printed };

// What the limit does at an open boundary, with OpenSubdiv's names and meaning
// (Sdc::Options::VtxBoundaryInterpolation; OBJ tag `t interpolateboundary 1/0/0 N` with
// N = 0, 1, 2 as in OpenSubdiv's shapes: docs/conventions.md §1). EdgeAndCorner (hnuss's default):
// the boundary is the B-spline curve of the boundary polygon and corners (one face) are
// interpolated (docs/scheme.md "Open boundaries"). EdgeOnly: the same, except that corners are
// smoothed: the boundary curve runs through them (docs/scheme.md "Smooth corners").
// None: every face with a boundary vertex is not part of the limit (a hole, limit_holes.h); the
// other faces' surface does not depend on the boundary rules, and refinement uses
// EdgeAndCorner's for the points it still makes there. On a closed mesh the three agree.
enum class BoundaryInterpolation { None, EdgeOnly, EdgeAndCorner };
// OpenSubdiv's tag value of each mode (0 none, 1 edge and corner, 2 edge only), and its name on
// hnuss's command lines ("none", "edge-only", "edge-and-corner").
int boundaryInterpolationTagValue(BoundaryInterpolation b);
const char* boundaryInterpolationName(BoundaryInterpolation b);

// How face-varying channels (face_varying.h) are interpolated, with OpenSubdiv's names, meaning and
// default (Sdc::Options::FVarLinearInterpolation; default FVAR_LINEAR_ALL). LinearAll: bilinear
// on every face (the channel's value at (u, v) is the bilinear blend of the face's corner values).
// LinearNone: the scheme itself on the channel's own topology, seams being its boundaries, their
// corners smoothed (edge-only). LinearCornersOnly: the same with the channel's corners of one
// face interpolated (edge-and-corner). LinearCornersPlus1: also every run at a junction of three
// charts or more held; LinearCornersPlus2: also both runs where one is a corner of one face, and
// the end of a seam inside (a dart); LinearBoundaries: every channel boundary value held and every
// boundary of a chart the polyline of its values (linear between them), darts included.
// (In this order: OpenSubdiv's shapes number them 0 to 5 so, "t facevaryinginterpolateboundary".)
enum class FaceVaryingInterpolation { LinearNone, LinearCornersOnly, LinearCornersPlus1, LinearCornersPlus2, LinearBoundaries, LinearAll };
// Its name on hnuss's command lines: "none", "corners-only", "corners-plus1", "corners-plus2",
// "boundaries", "all".
const char* faceVaryingInterpolationName(FaceVaryingInterpolation f);

// A per-EP mixture of the selected first-level rule with Section 3's: the EP's points are
// weight * (selected rule) + (1 - weight) * (Section 3). Made by guardFirstLevel (fold_guard.h)
// where the selected rule would fold the surface around that EP.
struct FirstLevelBlend {
    int vertex = 0;       // the EP, a vertex of the level the hybrid step is applied to
    double weight = 1.0;  // in [0, 1]
    std::string reason;   // reported by Refiner::firstLevelFallbacks
};

struct RefineOptions {
    FirstLevelRule firstLevelRule = FirstLevelRule::Section42;
    AlphaVariant alpha = AlphaVariant::Corrected;
    BoundaryInterpolation boundaryInterpolation = BoundaryInterpolation::EdgeAndCorner;
    FaceVaryingInterpolation faceVarying = FaceVaryingInterpolation::LinearAll;
    // Boundary curves are the polylines of their control points: every boundary vertex is held
    // and every boundary edge point is its edge's midpoint, at every level. A face-varying
    // channel's refinement under `boundaries` sets it (internal/linear_boundary.h); the limit
    // factory needs it with every control boundary vertex held as well (corner tag 10).
    bool linearBoundaryCurves = false;
    // A level with more vertices than this is refused before it is allocated (about 230 bytes
    // per vertex of tables and topology were measured on a 256x256 grid at level 3).
    long long maxVertices = 50'000'000;
    // Refinement (all levels a Refiner keeps), a factorized table or a limit table whose estimated
    // memory (memory_estimate.h) exceeds this is refused before it is allocated. Default: a fixed
    // 8 GiB rather than a fraction of this machine's memory, so that a command is accepted or
    // refused the same way everywhere (tests, CI, users' reports); `hnuss --memory-budget GIB`.
    int64_t memoryBudgetBytes = int64_t(8) << 30;
    // What the caller holds besides the Refiner, counted against the same budget by refinement's
    // estimate: bytes held already (the control points it will refine, say), and bytes per vertex
    // of the finest level requested (refinePoints' output and the level before it: 4 doubles per
    // vertex for 3-element points, 9 for homogeneous ones that are then projected). The tools set
    // them so that --memory-budget bounds the whole command, not the Refiner alone.
    int64_t callerHeldBytes = 0;
    int64_t callerBytesPerFinestVertex = 0;
    // Refinement refuses a vertex of higher valence and a face with more corners (whose NURSS
    // face point would have that valence). An EP of valence n builds dense local matrices of
    // order ~10 n (2n x 2n for the Section 4.2 rule, the stationary local scheme of limit
    // evaluation): measured on one EP of a fan, limit evaluation took 1.1 s at n = 64, 10 s at
    // 128 and 135 s (0.9 GB) at 256, refinement to level 2 0.8 s at 256 and 10 s at 512.
    // 64 keeps one EP around a second; real meshes rarely exceed valence 10-20.
    int maxValence = 64;
    // Per-EP blends of the first-level rule towards Section 3 (guardFirstLevel makes them from
    // the control points; empty: the selected rule everywhere).
    std::vector<FirstLevelBlend> firstLevelBlends;
};

}  // namespace hnuss::far
