#include "split_classes.h"

#include <string>

#include "../error.h"
#include "smooth_corner.h"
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

// The boundary edge (face edge index) of zero face f if f is a boundary EP's k-gon, else -1. The
// k-gon has one boundary edge, and its two ends have three faces each (a face of the fan, the
// strip of the first interior spoke, the k-gon); a zero quad that a user's zero intervals make at
// the boundary has boundary corners of two faces, and keeps the tensor rules.
int boundaryNgonEdge(const Mesh& m, int f) {
    int found = -1, count = 0;
    for (int k = 0; k < m.faceSize(f); ++k)
        if (m.heTwin(m.faceOffset(f) + k) < 0) {
            found = k;
            ++count;
        }
    if (count != 1) return -1;
    const int a = m.faceVertex(f, found), b = m.faceVertex(f, (found + 1) % m.faceSize(f));
    return m.vertexFaceCount(a) == 3 && m.vertexFaceCount(b) == 3 ? found : -1;
}

// The interval of the boundary edge at boundary vertex v other than edge `except`.
double otherBoundaryInterval(const Mesh& m, int v, int except) {
    const int first = m.vertexEdge(v, 0), last = m.vertexEdge(v, m.valence(v) - 1);
    return m.edgeInterval(first == except ? last : first);
}

// The zero k-gon of a boundary EP (docs/math.md §8): weights in face-corner order.
std::vector<double> boundaryNgonWeights(const Mesh& m, int f, int boundaryEdge) {
    const int k = m.faceSize(f);
    // Z_0 follows the boundary edge, Z_{k-1} precedes it.
    const auto corner = [&](int i) { return (boundaryEdge + 1 + i) % k; };
    const int e = m.faceEdge(f, boundaryEdge);
    const double d0 = otherBoundaryInterval(m, m.faceVertex(f, corner(0)), e);
    const double dk = otherBoundaryInterval(m, m.faceVertex(f, corner(k - 1)), e);
    if (!(d0 > 0 && dk > 0))
        throw Error("zero face " + std::to_string(f) + " on the boundary: a boundary interval next to it is 0");
    const std::vector<double> z = boundaryZeroFaceCornerWeights(k, d0, dk);
    std::vector<double> w(static_cast<size_t>(k) * k);
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) w[static_cast<size_t>(corner(i)) * k + corner(j)] = z[static_cast<size_t>(i) * k + j];
    return w;
}

// Corners of extraordinary n-gons, inside or on the boundary: the zero-face rule's weights over
// the n-gon's corners.
void findZeroFaceCorners(SplitLevel& s) {
    const Mesh& m = s.mesh;
    s.ngonOf.assign(m.numVertices(), -1);
    s.cornerIndex.assign(m.numVertices(), -1);
    s.ngonWeights.assign(m.numFaces(), {});
    for (int f = 0; f < m.numFaces(); ++f) {
        const int n = m.faceSize(f);
        if (s.faces[f] != FaceClass::Zero) continue;
        const int boundaryEdge = boundaryNgonEdge(m, f);
        if (boundaryEdge >= 0) {  // a boundary EP's k-gon (a zero quad for k = 4)
            for (int k = 0; k < n; ++k) {
                const int c = m.faceVertex(f, k);
                if (s.ngonOf[c] >= 0)
                    throw Error("vertex " + std::to_string(c) + " touches two extraordinary zero faces");
                s.ngonOf[c] = f;
                s.cornerIndex[c] = k;
            }
            s.ngonWeights[f] = boundaryNgonWeights(m, f, boundaryEdge);
            continue;
        }
        if (n == 4) continue;  // a zero quad where two lines cross, or of zero intervals: tensor rules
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
        if (val == 2) return !s.smoothCorner.empty() && s.smoothCorner[v] ? VertexClass::SmoothCorner : VertexClass::BoundaryCorner;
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

bool isBoundaryNgon(const Mesh& m, int f) {
    return classifyFace(m, f) == FaceClass::Zero && boundaryNgonEdge(m, f) >= 0;
}

bool isExtraordinaryZeroFace(const Mesh& m, int f) {
    return (classifyFace(m, f) == FaceClass::Zero && m.faceSize(f) != 4) || isBoundaryNgon(m, f);
}

SplitLevel classifyForSplit(const Mesh& m, const RefineOptions& options, const std::vector<double>& sharpness,
                            const std::vector<char>* smoothCorners) {
    SplitLevel s{m, options, {}, {}, {}, {}, {}, {}, {}, {}};
    classifyFaces(s);
    findZeroFaceCorners(s);
    if (smoothCorners) {
        s.smoothCorner = *smoothCorners;
    } else if (options.boundaryInterpolation == BoundaryInterpolation::EdgeOnly) {
        s.smoothCorner.assign(m.numVertices(), 0);
        for (int v = 0; v < m.numVertices(); ++v)
            s.smoothCorner[v] = isSmoothCorner(m, v, options.boundaryInterpolation, sharpness);
    }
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
