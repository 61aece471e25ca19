#include "limit_holes.h"

#include "refiner.h"

namespace hnuss::far {

namespace {

// A boundary vertex of face f, or -1.
int boundaryVertexOf(const Mesh& m, int f) {
    for (int k = 0; k < m.faceSize(f); ++k)
        if (m.isBoundaryVertex(m.faceVertex(f, k))) return m.faceVertex(f, k);
    return -1;
}

// Hybrid-mesh faces from the flags of the faces of the level it was made from: its first faces
// are those faces (hybrid_step.h), the rest have no area and are holes where every face at their
// vertices' parents is one.
std::vector<char> hybridHoles(const Refiner& r, const std::vector<char>& base) {
    const Mesh& baseMesh = r.mesh(r.hybridBaseLevel());
    const Mesh& hybrid = r.hybridMesh();
    const std::vector<int>& parents = r.hybridParents();
    std::vector<char> out(hybrid.numFaces(), 1);
    for (int f = 0; f < hybrid.numFaces(); ++f) {
        if (f < baseMesh.numFaces()) {
            out[f] = base[f];
            continue;
        }
        for (int k = 0; k < hybrid.faceSize(f) && out[f]; ++k) {
            const int w = parents[hybrid.faceVertex(f, k)];
            for (int j = 0; j < baseMesh.vertexFaceCount(w); ++j)
                if (!base[baseMesh.vertexFace(w, j)]) out[f] = 0;
        }
    }
    return out;
}

}  // namespace

std::vector<char> limitHoles(const Mesh& control, BoundaryInterpolation mode) {
    std::vector<char> holes(control.numFaces(), 0);
    for (int f = 0; f < control.numFaces(); ++f)
        holes[f] = control.isHole(f) || (mode == BoundaryInterpolation::None && boundaryVertexOf(control, f) >= 0);
    return holes;
}

std::string holeReason(const Mesh& control, BoundaryInterpolation mode, int f) {
    if (control.isHole(f)) return "face " + std::to_string(f) + " is tagged as a hole";
    const int v = mode == BoundaryInterpolation::None ? boundaryVertexOf(control, f) : -1;
    if (v >= 0)
        return "face " + std::to_string(f) + " touches the boundary at vertex " + std::to_string(v) +
               " and the boundary interpolation is none";
    return "";
}

std::vector<char> levelHoles(const Refiner& refiner, int level) {
    std::vector<char> flags = limitHoles(refiner.mesh(0), refiner.options().boundaryInterpolation);
    for (int l = 1; l <= level; ++l) {
        if (l == refiner.hybridBaseLevel() + 1) flags = hybridHoles(refiner, flags);
        const std::vector<int>& off = refiner.childFaceOffsets(l);
        std::vector<char> children(static_cast<size_t>(off.back()), 0);
        for (size_t f = 0; f + 1 < off.size(); ++f)
            for (int c = off[f]; c < off[f + 1]; ++c) children[static_cast<size_t>(c)] = flags[f];
        flags = std::move(children);
    }
    return flags;
}

}  // namespace hnuss::far
