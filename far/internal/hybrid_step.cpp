#include "hybrid_step.h"

#include <string>

#include "../error.h"
#include "hybrid_classes.h"
#include "hybrid_rules.h"
#include "split_classes.h"
#include "stencil_builder.h"

namespace hnuss::far {

bool isRefinedLevel(const Mesh& m) {
    for (int f = 0; f < m.numFaces(); ++f)
        if (isExtraordinaryZeroFace(m, f)) return true;
    return false;
}

HybridResult hybridStep(const Mesh& m, const RefineOptions& options) {
    if (isRefinedLevel(m)) {
        // The first level was made already: the corners of its zero polygons are no EPs to
        // replace (a boundary k-gon's corner looks like one); the splits take it from here.
        HybridResult same{m, identityTable(m.numVertices()), {}, {}};
        same.parents.resize(m.numVertices());
        for (int v = 0; v < m.numVertices(); ++v) same.parents[v] = v;
        return same;
    }
    // Validation, the virtual lines and every vertex's class, once; rules are looked up by class.
    const HybridLevel level = classifyForHybrid(m, options);
    const std::vector<char>& virt = level.virtualEdge;

    // Wedges: the new vertex of each face corner (corner = half-edge leaving the vertex).
    std::vector<int> wedgeOfCorner(m.numHalfEdges(), -1);
    std::vector<int> parents;
    std::vector<int> firstWedge(m.numVertices() + 1, 0);
    for (int v = 0; v < m.numVertices(); ++v) {
        const std::vector<int>& slots = level.virtualSlots[v];
        const int faces = m.vertexFaceCount(v);
        const int base = static_cast<int>(parents.size());
        int count = 1;
        if (m.isBoundaryVertex(v)) {
            // Boundary: only interior slots can be virtual; wedge = virtual slots at or before j.
            count = 1 + static_cast<int>(slots.size());
            for (int j = 0; j < faces; ++j) {
                int w = 0;
                for (int s : slots) w += (s >= 1 && s <= j);
                wedgeOfCorner[m.vertexCorner(v, j)] = base + w;
            }
        } else if (slots.empty()) {
            for (int j = 0; j < faces; ++j) wedgeOfCorner[m.vertexCorner(v, j)] = base;
        } else {
            count = static_cast<int>(slots.size());
            for (int j = 0; j < faces; ++j) {
                int w = count - 1;  // faces before the first virtual slot belong to the last wedge
                for (int i = 0; i < count; ++i)
                    if (slots[i] <= j) w = i;
                wedgeOfCorner[m.vertexCorner(v, j)] = base + w;
            }
        }
        parents.insert(parents.end(), count, v);
        firstWedge[v + 1] = static_cast<int>(parents.size());
    }

    // Geometry: one stencil per wedge, in wedge order.
    StencilBuilder rows(m.numVertices(), static_cast<int>(parents.size()));
    std::vector<FirstLevelFallback> fallbacks;
    for (int v = 0; v < m.numVertices(); ++v) hybridVertexRule(level.vertices[v]).rule(level, v, rows, fallbacks);

    // Topology: control faces, then one strip per virtual edge, then the zero faces.
    std::vector<int> counts, indices;
    std::vector<double> intervals;
    counts.reserve(m.numFaces() + m.numEdges());
    for (int f = 0; f < m.numFaces(); ++f) {
        counts.push_back(m.faceSize(f));
        for (int k = 0; k < m.faceSize(f); ++k) {
            indices.push_back(wedgeOfCorner[m.faceOffset(f) + k]);
            intervals.push_back(m.edgeInterval(m.faceEdge(f, k)));
        }
    }
    for (int e = 0; e < m.numEdges(); ++e) {
        if (!virt[e]) continue;
        const int h = m.edgeHalfEdge(e), t = m.heTwin(h);
        const int a1 = wedgeOfCorner[h], b1 = wedgeOfCorner[m.heNext(h)];
        const int b2 = wedgeOfCorner[t], a2 = wedgeOfCorner[m.heNext(t)];
        const double d = m.edgeInterval(e);
        counts.push_back(4);
        indices.insert(indices.end(), {b1, a1, a2, b2});
        intervals.insert(intervals.end(), {d, 0.0, d, 0.0});
    }
    for (int v = 0; v < m.numVertices(); ++v) {
        const int wedges = firstWedge[v + 1] - firstWedge[v];
        if (wedges < 3) continue;
        counts.push_back(wedges);
        for (int w = firstWedge[v]; w < firstWedge[v + 1]; ++w) {
            indices.push_back(w);
            intervals.push_back(0.0);
        }
    }

    HybridResult result{Mesh::fromFacesAndIntervals(static_cast<int>(parents.size()), counts, indices,
                                                    intervals),
                        rows.take(), std::move(parents), std::move(fallbacks)};
    return result;
}

}  // namespace hnuss::far
