#pragma once
// From limit samples (position, du, dv) to the vertex buffer the renderer draws: position and
// unit normal, 6 floats per sample. The normal is du x dv normalized; a rational mesh's
// homogeneous samples are projected first (quotient rule for the derivatives).
//
// Degenerate normals (du or dv zero, or parallel: a zero knot interval, a collapsed animation)
// take the normal of the nearest non-degenerate sample on the path towards the face's centre
// (TessellationLayout::towardCentre), else the previous frame's normal at that sample (unit
// length, so a frame never shows garbage), else (0, 0, 1).
#include <vector>

#include "evaluator_backend.h"
#include "limit_tessellation.h"

namespace hnuss::viewer {

// Kept from frame to frame: no allocation unless the number of samples changes.
struct SurfaceVertices {
    std::vector<float> data;   // 6 floats per sample: position, normal
    std::vector<char> valid;   // this frame's du x dv was not degenerate
    int degenerate = 0;        // samples that used the fallback this frame
};

// stride: 3, or 4 for homogeneous samples.
void updateSurfaceVertices(const LimitSamples& samples, int stride, const TessellationLayout& layout,
                           SurfaceVertices& vertices);

}  // namespace hnuss::viewer
