#include "refine_options.h"

namespace hnuss::far {

int boundaryInterpolationTagValue(BoundaryInterpolation b) {
    // OpenSubdiv's shapes (and RenderMan's tag) number them this way, not in enum order.
    switch (b) {
        case BoundaryInterpolation::None: return 0;
        case BoundaryInterpolation::EdgeAndCorner: return 1;
        case BoundaryInterpolation::EdgeOnly: return 2;
    }
    return 1;
}

const char* boundaryInterpolationName(BoundaryInterpolation b) {
    switch (b) {
        case BoundaryInterpolation::None: return "none";
        case BoundaryInterpolation::EdgeOnly: return "edge-only";
        case BoundaryInterpolation::EdgeAndCorner: return "edge-and-corner";
    }
    return "edge-and-corner";
}

const char* faceVaryingInterpolationName(FaceVaryingInterpolation f) {
    switch (f) {
        case FaceVaryingInterpolation::LinearNone: return "none";
        case FaceVaryingInterpolation::LinearCornersOnly: return "corners-only";
        case FaceVaryingInterpolation::LinearCornersPlus1: return "corners-plus1";
        case FaceVaryingInterpolation::LinearCornersPlus2: return "corners-plus2";
        case FaceVaryingInterpolation::LinearBoundaries: return "boundaries";
        case FaceVaryingInterpolation::LinearAll: return "all";
    }
    return "all";
}

}  // namespace hnuss::far
