#pragma once
// Catmull–Clark limit samples from OpenSubdiv, the reference the fold study compares with on
// meshes with uniform knot intervals (where HNUSS's regular parts are Catmull–Clark's).
#include <string>

#include "examples/shape/fold_measure.h"
#include "examples/shape/shape_corpus.h"
#include "far/refine_options.h"

namespace hnuss::shape {

// False when this build has no OpenSubdiv.
bool haveCatmark();

// The limit of Catmull–Clark (boundary EDGE_AND_CORNER, like hnuss's mirrored phantoms for
// uniform intervals) on the mesh refined once by OpenSubdiv (so every face is a quad), sampled
// (perSide + 1)^2 times per level-1 quad with Bfr. Throws std::runtime_error without OpenSubdiv.
test::LimitSamples sampleCatmark(const test::CorpusMesh& mesh, int perSide);

// The same limit sampled on the control faces themselves ((perSide + 1)^2 per face, row-major, u
// inner, (u, v) as hnuss's: docs/conventions.md §2), for comparing with test::sampleLimit point
// by point, with OpenSubdiv's boundary interpolation of the same meaning as `boundary`; faces
// that have no limit there (OpenSubdiv's holes: VTX_BOUNDARY_NONE's faces at the boundary) get
// NaN samples; the corner tags (vertex sharpness) go to OpenSubdiv too. All faces must be quads.
test::LimitSamples sampleCatmarkOnControlFaces(const test::CorpusMesh& mesh, int perSide,
                                               far::BoundaryInterpolation boundary = far::BoundaryInterpolation::EdgeAndCorner);

}  // namespace hnuss::shape
