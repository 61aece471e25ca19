#include "limit_elements.h"

#include <string>

#include "error.h"
#include "refiner.h"

namespace hnuss::far {

bool isExtraordinaryPoint(const Mesh& control, int v) {
    return !control.isBoundaryVertex(v) && control.valence(v) != 4;
}

std::vector<LimitElement> limitElements(const Mesh& control, int level) {
    if (level < 0 || level > Refiner::kMaxLevel)
        throw Error("limit elements: level " + std::to_string(level) + " out of range 0.." +
                    std::to_string(Refiner::kMaxLevel));
    for (int f = 0; f < control.numFaces(); ++f)
        if (control.faceSize(f) != 4)
            throw Error("limit elements: face " + std::to_string(f) + " has " +
                        std::to_string(control.faceSize(f)) + " corners (only all-quad control meshes)");
    // Next to a boundary EP the basis is not one bicubic per square of the ring around it
    // (docs/math.md §8): which squares are polynomial there is not worked out yet.
    for (int v = 0; v < control.numVertices(); ++v)
        if (control.isBoundaryVertex(v) && control.valence(v) > 3)
            throw Error("limit elements: boundary vertex " + std::to_string(v) + " has valence " +
                        std::to_string(control.valence(v)) +
                        ": elements next to extraordinary boundary vertices are not supported yet");
    const int perSide = 1 << level;
    const double size = 1.0 / perSide;
    std::vector<LimitElement> out;
    for (int f = 0; f < control.numFaces(); ++f) {
        if (control.edgeInterval(control.faceEdge(f, 0)) == 0.0 ||
            control.edgeInterval(control.faceEdge(f, 1)) == 0.0)
            continue;
        int faceEps = 0;
        for (int j = 0; j < 4; ++j)
            if (isExtraordinaryPoint(control, control.faceVertex(f, j))) faceEps |= 1 << j;
        for (int b = 0; b < perSide; ++b)
            for (int a = 0; a < perSide; ++a) {
                LimitElement e;
                e.face = f;
                e.u0 = a * size;
                e.v0 = b * size;
                e.size = size;
                // The face's corner j lies in the square at its own corner j.
                const bool low[2] = {a == 0, b == 0}, high[2] = {a == perSide - 1, b == perSide - 1};
                if ((faceEps & 1) && low[0] && low[1]) e.epCorners |= 1;
                if ((faceEps & 2) && high[0] && low[1]) e.epCorners |= 2;
                if ((faceEps & 4) && high[0] && high[1]) e.epCorners |= 4;
                if ((faceEps & 8) && low[0] && high[1]) e.epCorners |= 8;
                out.push_back(e);
            }
    }
    return out;
}

}  // namespace hnuss::far
