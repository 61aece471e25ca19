#include "hybrid_step.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "../error.h"
#include "first_level_rule.h"
#include "knot_insertion.h"
#include "stencil_builder.h"

namespace hnuss::far {

namespace {

bool isExtraordinary(const Mesh& m, int v) { return !m.isBoundaryVertex(v) && m.valence(v) != 4; }

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}


void validate(const Mesh& m) {
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.faceSize(f) != 4)
            throw Error("face " + std::to_string(f) + " has " + std::to_string(m.faceSize(f)) +
                        " sides: only quad control meshes are supported so far (the NURSS "
                        "pre-step for other faces is not implemented)");
    for (int v = 0; v < m.numVertices(); ++v) {
        const int n = m.valence(v);
        if (m.isBoundaryVertex(v)) {
            if (n > 3)
                throw Error("boundary vertex " + std::to_string(v) + " has valence " +
                            std::to_string(n) + ": extraordinary boundary vertices are not supported "
                            "(boundary vertices need valence 3, corners valence 2)");
            continue;
        }
        if (n < 3)
            throw Error("interior vertex " + std::to_string(v) + " has valence " + std::to_string(n));
        if (n == 4) continue;
        for (int k = 0; k < n; ++k)
            if (!(m.edgeInterval(m.vertexEdge(v, k)) > 0.0))
                throw Error("extraordinary vertex " + std::to_string(v) + " (valence " +
                            std::to_string(n) + "): spoke edge " + std::to_string(v) + "-" +
                            std::to_string(m.vertexNeighbor(v, k)) +
                            " has interval 0; intervals at EPs must be positive (Theorem 1; "
                            "Lemma 1 fails for some zero patterns)");
    }
}

std::vector<char> traceVirtualEdges(const Mesh& m) {
    std::vector<char> virt(m.numEdges(), 0);
    for (int v = 0; v < m.numVertices(); ++v) {
        if (!isExtraordinary(m, v)) continue;
        for (int k = 0; k < m.valence(v); ++k) {
            int e = m.vertexEdge(v, k), cur = v;
            // A line never repeats an edge, so at most numEdges steps; an edge already marked
            // means this line was traced from its other end.
            for (int steps = 0; steps <= m.numEdges() && !virt[e]; ++steps) {
                virt[e] = 1;
                const int w = m.otherVertex(e, cur);
                if (isExtraordinary(m, w) || m.isBoundaryVertex(w)) break;
                const int next = m.continuationEdge(w, e);
                if (next < 0) break;
                cur = w;
                e = next;
            }
        }
    }
    return virt;
}

}  // namespace

HybridResult hybridStep(const Mesh& m, const RefineOptions& options) {
    validate(m);
    const std::vector<char> virt = traceVirtualEdges(m);

    // Wedges: the new vertex of each face corner (corner = half-edge leaving the vertex).
    std::vector<int> wedgeOfCorner(m.numHalfEdges(), -1);
    std::vector<int> parents;
    std::vector<int> firstWedge(m.numVertices() + 1, 0);
    std::vector<std::vector<int>> virtualSlots(m.numVertices());
    for (int v = 0; v < m.numVertices(); ++v) {
        std::vector<int>& slots = virtualSlots[v];
        for (int k = 0; k < m.valence(v); ++k)
            if (virt[m.vertexEdge(v, k)]) slots.push_back(k);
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
    std::vector<const FirstLevelBlend*> blendOf(m.numVertices(), nullptr);
    for (const FirstLevelBlend& b : options.firstLevelBlends) {
        if (b.vertex < 0 || b.vertex >= m.numVertices() || !isExtraordinary(m, b.vertex))
            throw Error("first-level blend for vertex " + std::to_string(b.vertex) +
                        ", which is not an extraordinary point of the mesh the hybrid step is applied to");
        if (!(b.weight >= 0.0 && b.weight <= 1.0))
            throw Error("first-level blend for vertex " + std::to_string(b.vertex) +
                        ": weight " + number(b.weight) + " is outside [0, 1]");
        blendOf[b.vertex] = &b;
    }
    auto fail = [](int v, const std::string& what) {
        throw Error("vertex " + std::to_string(v) + ": " + what + " (a knot of multiplicity 4)");
    };
    for (int v = 0; v < m.numVertices(); ++v) {
        const std::vector<int>& slots = virtualSlots[v];
        const int n = m.valence(v);
        auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(v, ((k % n) + n) % n)); };
        auto nb = [&](int k) { return m.vertexNeighbor(v, ((k % n) + n) % n); };
        auto beyond = [&](int k) {
            k = ((k % n) + n) % n;
            return m.intervalBeyond(m.vertexNeighbor(v, k), m.vertexEdge(v, k));
        };
        auto diagonal = [&](int j) { return m.heTip(m.heNext(m.vertexCorner(v, j))); };
        // Zero insertion across the line at v towards the neighbour in slot t (opposite slot o).
        auto towards = [&](int t, int o) {
            if (!zeroInsertionDefined(d(o), d(t), beyond(t)))
                fail(v, "zero-interval insertion divides by zero: intervals around it are all 0");
            return zeroInsertionWeight(d(o), d(t), beyond(t));
        };

        if (slots.empty()) {
            rows.add(v, 1.0);
            rows.finishRow();
        } else if (isExtraordinary(m, v)) {
            std::vector<double> dd(n), aa(n);
            for (int k = 0; k < n; ++k) {
                dd[k] = d(k);
                aa[k] = beyond(k);
            }
            std::string fallback;
            EpCornerWeights w = epCornerWeights(options.firstLevelRule, options.alpha, dd, aa, &fallback);
            if (!fallback.empty()) {
                fallbacks.push_back({v, fallback, 0.0, false});
            } else if (const FirstLevelBlend* b = blendOf[v]; b && b->weight < 1.0) {
                w = blendEpCornerWeights(w, section3EpCornerWeights(dd, aa), b->weight);
                fallbacks.push_back({v, b->reason, b->weight, true});
            }
            const int cols = 2 * n + 1;
            for (int i = 0; i < n; ++i) {  // wedge i is face i (all n slots are virtual)
                const double* row = &w[static_cast<size_t>(i) * cols];
                rows.add(v, row[0]);
                for (int k = 0; k < n; ++k) {
                    rows.add(nb(k), row[1 + k]);
                    rows.add(diagonal(k), row[1 + n + k]);
                }
                rows.finishRow();
            }
        } else if (m.isBoundaryVertex(v)) {
            if (n != 3 || slots.size() != 1 || slots[0] != 1) throw Error("internal: boundary wedge");
            for (int side : {0, 2}) {  // copy in face 0 moves along slot 0, in face 1 along slot 2
                const double p = towards(side, 2 - side);
                rows.add(v, 1 - p);
                rows.add(nb(side), p);
                rows.finishRow();
            }
        } else if (slots.size() == 2 && slots[1] == slots[0] + 2) {
            for (int s : slots) {  // wedge starting at slot s holds faces s, s+1: moves along s+1
                const double p = towards(s + 1, s + 3);
                rows.add(v, 1 - p);
                rows.add(nb(s + 1), p);
                rows.finishRow();
            }
        } else if (slots.size() == 4) {
            for (int j = 0; j < 4; ++j) {  // crossing: tensor product of two zero insertions
                const double p1 = towards(j, j + 2), p2 = towards(j + 1, j + 3);
                rows.add(v, (1 - p1) * (1 - p2));
                rows.add(nb(j), p1 * (1 - p2));
                rows.add(nb(j + 1), (1 - p1) * p2);
                rows.add(diagonal(j), p1 * p2);
                rows.finishRow();
            }
        } else {
            throw Error("internal: vertex " + std::to_string(v) + " has an unexpected virtual-edge pattern");
        }
    }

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
