#pragma once
// Small helpers of the far tests: an OBJ text parsed as the file "test.obj", the message of the
// far::Error a call throws ("<no error>" if it throws none), the locations of a point on an edge
// from the faces beside it, and the distance of a reloaded refined level's limit from the
// original's.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"

namespace hnuss::test {

inline far::ObjData parseObjText(const std::string& text) {
    std::istringstream in(text);
    return far::parseObj(in, "test.obj");
}

template <class F>
std::string errorOf(F&& f) {
    try {
        std::forward<F>(f)();
    } catch (const far::Error& e) {
        return e.what();
    }
    return "<no error>";
}

// The point a fraction t of the way from vertex a to vertex b, as a location on every quad of `m`
// that has a and b as neighbouring corners (one on the boundary, two inside).
inline std::vector<far::LimitLocation> locationsOnEdge(const far::Mesh& m, int a, int b, double t) {
    const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::vector<far::LimitLocation> out;
    for (int f = 0; f < m.numFaces(); ++f) {
        if (m.faceSize(f) != 4) continue;
        int ia = -1, ib = -1;
        for (int k = 0; k < 4; ++k) {
            if (m.faceVertex(f, k) == a) ia = k;
            if (m.faceVertex(f, k) == b) ib = k;
        }
        if (ia < 0 || ib < 0 || (ib - ia + 4) % 2 != 1) continue;
        out.push_back({f, corner[ia][0] + t * (corner[ib][0] - corner[ia][0]), corner[ia][1] + t * (corner[ib][1] - corner[ia][1])});
    }
    return out;
}

// A refined level written out and read back (`reloaded`, evaluated by `again` with control points
// `points`) against the original: the largest distance between the reloaded limit at the corners
// of its faces and `atVertices`, the original's limit at those vertices (createForVertices).
// Faces that are no locations (holes, no area) and faces of a zero interval are skipped;
// `compared` counts the faces that were not.
inline double reloadedCornerDistance(const far::Mesh& reloaded, far::LimitStencilFactory& again,
                                     const std::vector<double>& points, const far::LimitPoints& atVertices,
                                     int* compared = nullptr) {
    const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    double worst = 0;
    int faces = 0;
    for (int f = 0; f < reloaded.numFaces(); ++f) {
        if (again.isHole(f) || reloaded.edgeInterval(reloaded.faceEdge(f, 0)) == 0 ||
            reloaded.edgeInterval(reloaded.faceEdge(f, 1)) == 0)
            continue;
        std::vector<far::LimitLocation> at;
        for (const auto& c : corner) at.push_back({f, c[0], c[1]});
        const far::LimitPoints p = far::applyLimitTable(again.create(at), points, 3);
        for (int c = 0; c < 4; ++c)
            for (int d = 0; d < 3; ++d)
                worst = std::max(worst, std::abs(p.position[3 * c + d] - atVertices.position[3 * reloaded.faceVertex(f, c) + d]));
        ++faces;
    }
    if (compared) *compared = faces;
    return worst;
}

}  // namespace hnuss::test
