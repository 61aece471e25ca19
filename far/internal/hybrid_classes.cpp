#include "hybrid_classes.h"

#include <cstdio>

#include "../error.h"
#include "nurss_step.h"

namespace hnuss::far {

namespace {

bool isExtraordinary(const Mesh& m, int v) { return !m.isBoundaryVertex(v) && m.valence(v) != 4; }

// Virtual lines start at interior and boundary EPs.
bool startsLines(const Mesh& m, int v) { return isExtraordinary(m, v) || isBoundaryExtraordinary(m, v); }

void checkSpokes(const Mesh& m, int v, const char* what) {
    const int n = m.valence(v);
    for (int k = 0; k < n; ++k)
        if (!(m.edgeInterval(m.vertexEdge(v, k)) > 0.0))
            throw Error(std::string(what) + " " + std::to_string(v) + " (valence " + std::to_string(n) +
                        "): spoke edge " + std::to_string(v) + "-" + std::to_string(m.vertexNeighbor(v, k)) +
                        " has interval 0; intervals at EPs must be positive (Theorem 1; "
                        "Lemma 1 fails for some zero patterns)");
}

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

void validate(const Mesh& m) {
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.faceSize(f) != 4 && !isZeroPolygon(m, f))
            throw Error("face " + std::to_string(f) + " has " + std::to_string(m.faceSize(f)) +
                        " sides: only quad control meshes are supported so far (the NURSS "
                        "pre-step for other faces is not implemented)");
    for (int v = 0; v < m.numVertices(); ++v) {
        const int n = m.valence(v);
        if (m.isBoundaryVertex(v)) {
            if (n > 3) checkSpokes(m, v, "boundary extraordinary vertex");
            continue;
        }
        if (n < 3)
            throw Error("interior vertex " + std::to_string(v) + " has valence " + std::to_string(n) +
                        ": not supported yet (the first level would replace it by a zero " + std::to_string(n) +
                        "-gon, which is no face)");
        if (n == 4) continue;
        checkSpokes(m, v, "extraordinary vertex");
    }
}

std::vector<char> traceVirtualEdges(const Mesh& m) {
    std::vector<char> virt(m.numEdges(), 0);
    for (int v = 0; v < m.numVertices(); ++v) {
        if (!startsLines(m, v)) continue;
        // At a boundary EP only the interior spokes start lines (the boundary is a line already).
        const bool boundary = m.isBoundaryVertex(v);
        for (int k = boundary ? 1 : 0; k < m.valence(v) - (boundary ? 1 : 0); ++k) {
            int e = m.vertexEdge(v, k), cur = v;
            // A line never repeats an edge, so at most numEdges steps; an edge already marked
            // means this line was traced from its other end.
            for (int steps = 0; steps <= m.numEdges() && !virt[e]; ++steps) {
                virt[e] = 1;
                const int w = m.otherVertex(e, cur);
                if (startsLines(m, w) || m.isBoundaryVertex(w)) break;
                const int next = m.continuationEdge(w, e);
                if (next < 0) break;
                cur = w;
                e = next;
            }
        }
    }
    return virt;
}

HybridVertexClass classifyVertex(const Mesh& m, int v, const std::vector<int>& slots) {
    if (slots.empty()) return HybridVertexClass::Unchanged;
    if (isExtraordinary(m, v)) return HybridVertexClass::Extraordinary;
    if (isBoundaryExtraordinary(m, v)) {
        if (static_cast<int>(slots.size()) != m.valence(v) - 2) throw Error("internal: boundary EP wedges");
        return HybridVertexClass::BoundaryExtraordinary;
    }
    if (m.isBoundaryVertex(v)) {
        if (m.valence(v) != 3 || slots.size() != 1 || slots[0] != 1) throw Error("internal: boundary wedge");
        return HybridVertexClass::BoundaryLineEnd;
    }
    if (slots.size() == 2 && slots[1] == slots[0] + 2) return HybridVertexClass::OnLine;
    if (slots.size() == 4) return HybridVertexClass::Crossing;
    throw Error("internal: vertex " + std::to_string(v) + " has an unexpected virtual-edge pattern");
}

}  // namespace

bool isBoundaryExtraordinary(const Mesh& m, int v) { return m.isBoundaryVertex(v) && m.valence(v) > 3; }

HybridLevel classifyForHybrid(const Mesh& m, const RefineOptions& options) {
    validate(m);
    HybridLevel h{m, options, traceVirtualEdges(m), {}, {}, {}};
    h.virtualSlots.resize(m.numVertices());
    for (int v = 0; v < m.numVertices(); ++v)
        for (int k = 0; k < m.valence(v); ++k)
            if (h.virtualEdge[m.vertexEdge(v, k)]) h.virtualSlots[v].push_back(k);
    h.blendOf.assign(m.numVertices(), nullptr);
    for (const FirstLevelBlend& b : options.firstLevelBlends) {
        if (b.vertex < 0 || b.vertex >= m.numVertices() || !isExtraordinary(m, b.vertex))
            throw Error("first-level blend for vertex " + std::to_string(b.vertex) +
                        ", which is not an extraordinary point of the mesh the hybrid step is applied to");
        if (!(b.weight >= 0.0 && b.weight <= 1.0))
            throw Error("first-level blend for vertex " + std::to_string(b.vertex) +
                        ": weight " + number(b.weight) + " is outside [0, 1]");
        h.blendOf[b.vertex] = &b;
    }
    h.vertices.resize(m.numVertices());
    for (int v = 0; v < m.numVertices(); ++v) h.vertices[v] = classifyVertex(m, v, h.virtualSlots[v]);
    return h;
}

}  // namespace hnuss::far
