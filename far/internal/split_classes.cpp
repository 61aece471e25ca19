#include "split_classes.h"

#include <string>

#include "../error.h"
#include "zero_face_rule.h"

namespace hnuss::far {

FaceClass classifyFace(const Mesh& m, int f) {
    const int n = m.faceSize(f);
    if (n != 4) {
        for (int k = 0; k < n; ++k)
            if (m.edgeInterval(m.faceEdge(f, k)) != 0.0) return FaceClass::NonQuadWithInterval;
        return FaceClass::Zero;
    }
    double d[4];
    for (int k = 0; k < 4; ++k) d[k] = m.edgeInterval(m.faceEdge(f, k));
    if (d[0] != d[2] || d[1] != d[3]) return FaceClass::UnequalOpposite;
    if (d[0] > 0 && d[1] > 0) return FaceClass::SplitIn4;
    if (d[0] > 0) return FaceClass::SplitIn2Even;
    if (d[1] > 0) return FaceClass::SplitIn2Odd;
    return FaceClass::Zero;
}

namespace {

void classifyFaces(SplitLevel& s) {
    const Mesh& m = s.mesh;
    s.faces.resize(m.numFaces());
    for (int f = 0; f < m.numFaces(); ++f) {
        s.faces[f] = classifyFace(m, f);
        if (s.faces[f] == FaceClass::NonQuadWithInterval)
            throw Error("face " + std::to_string(f) + " has " + std::to_string(m.faceSize(f)) +
                        " sides and a nonzero interval: only zero faces may be non-quads");
        if (s.faces[f] == FaceClass::UnequalOpposite)
            throw Error("face " + std::to_string(f) + ": opposite edges have different intervals");
    }
}

// Corners of extraordinary n-gons: the zero-face rule's weights over the n-gon's corners.
void findZeroFaceCorners(SplitLevel& s) {
    const Mesh& m = s.mesh;
    s.ngonOf.assign(m.numVertices(), -1);
    s.cornerIndex.assign(m.numVertices(), -1);
    s.ngonWeights.assign(m.numFaces(), {});
    for (int f = 0; f < m.numFaces(); ++f) {
        const int n = m.faceSize(f);
        if (n == 4) continue;
        std::vector<double> d(n);
        for (int k = 0; k < n; ++k) {
            const int t = m.heTwin(m.faceOffset(f) + k);
            if (t < 0) throw Error("zero face " + std::to_string(f) + " lies on the boundary");
            // Strip across n-gon edge k (corners k, k+1) carries spoke interval d_{k+1}.
            d[(k + 1) % n] = m.heInterval(m.heNext(t));
        }
        for (int k = 0; k < n; ++k) {
            if (!(d[k] > 0))
                throw Error("zero face " + std::to_string(f) + ": spoke interval 0 next to it");
            const int c = m.faceVertex(f, k);
            if (s.ngonOf[c] >= 0)
                throw Error("vertex " + std::to_string(c) + " touches two extraordinary zero faces");
            s.ngonOf[c] = f;
            s.cornerIndex[c] = k;
        }
        s.ngonWeights[f] = zeroFaceCornerWeights(d, s.options.alpha);
    }
}

VertexClass classifyVertex(const SplitLevel& s, int v) {
    const Mesh& m = s.mesh;
    const int val = m.valence(v);
    if (s.ngonOf[v] >= 0) return VertexClass::ZeroFaceCorner;
    if (m.isBoundaryVertex(v)) {
        if (val == 2) return VertexClass::BoundaryCorner;
        if (val == 3) return VertexClass::BoundaryCurve;
        throw Error("boundary vertex " + std::to_string(v) + " has valence " + std::to_string(val) +
                    " after the first level");
    }
    if (val != 4)
        throw Error("vertex " + std::to_string(v) + " has valence " + std::to_string(val) +
                    " after the first level (expected 4)");
    return VertexClass::Interior;
}

}  // namespace

SplitLevel classifyForSplit(const Mesh& m, const RefineOptions& options) {
    SplitLevel s{m, options, {}, {}, {}, {}, {}, {}, {}};
    classifyFaces(s);
    findZeroFaceCorners(s);
    s.vertices.resize(m.numVertices());
    for (int v = 0; v < m.numVertices(); ++v) s.vertices[v] = classifyVertex(s, v);
    s.edges.resize(m.numEdges());
    s.beyondEnd.resize(2 * static_cast<size_t>(m.numEdges()));
    for (int e = 0; e < m.numEdges(); ++e) {
        const int h = m.edgeHalfEdge(e);
        s.edges[e] = !(m.edgeInterval(e) > 0) ? EdgeClass::Unsplit
                     : m.heTwin(h) < 0        ? EdgeClass::Boundary
                                              : EdgeClass::Interior;
        const auto ends = m.edgeVertices(e);
        s.beyondEnd[2 * e] = m.intervalBeyond(ends[0], e);
        s.beyondEnd[2 * e + 1] = m.intervalBeyond(ends[1], e);
    }
    return s;
}

}  // namespace hnuss::far
