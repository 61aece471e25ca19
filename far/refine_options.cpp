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

}  // namespace hnuss::far
