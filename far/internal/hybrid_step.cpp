#include "hybrid_step.h"

#include <string>

#include "../error.h"
#include "corner_rule.h"
#include "crease_rule.h"
#include "crease_slit.h"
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

namespace {

// The hybrid step of the mesh slit along its infinitely sharp creases, its rows and parents taken
// back to the control vertices (every copy is its vertex: a row of one source).
HybridResult hybridStepOfSlit(const Mesh& m, const RefineOptions& options) {
    const CreaseSlit slit = slitInfiniteCreases(m);
    std::vector<int> firstCopy(m.numVertices(), -1);
    for (int c = static_cast<int>(slit.parent.size()) - 1; c >= 0; --c) firstCopy[slit.parent[c]] = c;
    RefineOptions inner = options;  // per-EP blends name control vertices; an EP is never slit
    for (FirstLevelBlend& b : inner.firstLevelBlends)
        if (b.vertex >= 0 && b.vertex < m.numVertices()) b.vertex = firstCopy[b.vertex];
    HybridResult h = hybridStep(slit.mesh, inner);
    HybridResult out;
    out.slit = true;
    out.vertexSharpness = hybridSharpness(slit.sharpness, h.parents, h.table);
    out.edgeSharpness = hybridEdgeSharpness(slit.mesh, slit.edgeSharpness, h.mesh, h.parents);
    if (!slit.smoothCorner.empty()) {
        out.smoothCorners.assign(h.parents.size(), 0);
        for (size_t w = 0; w < h.parents.size(); ++w) out.smoothCorners[w] = slit.smoothCorner[h.parents[w]];
    }
    StencilBuilder rows(m.numVertices(), static_cast<int>(h.parents.size()));
    for (int r = 0; r < h.table.numStencils(); ++r) {
        for (int k = 0; k < h.table.sizes[r]; ++k) {
            const int64_t x = h.table.offsets[r] + k;
            rows.add(slit.parent[h.table.indices[x]], h.table.weights[x]);
        }
        rows.finishRow();
    }
    out.table = rows.take();
    for (int p : h.parents) out.parents.push_back(slit.parent[p]);
    for (FirstLevelFallback f : h.fallbacks) {
        f.vertex = slit.parent[f.vertex];
        out.fallbacks.push_back(f);
    }
    out.mesh = std::move(h.mesh);
    return out;
}

}  // namespace

HybridResult hybridStep(const Mesh& m, const RefineOptions& options) {
    if (hasInfiniteCreases(m) && !isRefinedLevel(m)) return hybridStepOfSlit(m, options);
    if (isRefinedLevel(m)) {
        // The first level was made already: the corners of its zero polygons are no EPs to
        // replace (a boundary k-gon's corner looks like one); the splits take it from here.
        HybridResult same{m, identityTable(m.numVertices()), {}, {}, false, {}, {}, {}};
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
                        rows.take(), std::move(parents), std::move(fallbacks), false, {}, {}, {}};
    return result;
}

}  // namespace hnuss::far
