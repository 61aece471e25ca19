#include "split_step.h"

#include <string>
#include <utility>

#include "../error.h"
#include "knot_insertion.h"
#include "stencil_builder.h"
#include "tensor_rules.h"
#include "zero_face_rule.h"

namespace hnuss::far {

namespace {


enum class FaceSplit : unsigned char { Keep, TwoEven, TwoOdd, Four };

[[noreturn]] void multiplicity4(const std::string& where) {
    throw Error(where + ": the intervals around it make a knot of multiplicity 4 (0/0 in the "
                        "knot-insertion rule)");
}

}  // namespace

SplitResult splitStep(const Mesh& m, const RefineOptions& options) {
    const int nv = m.numVertices();

    // Faces: how each splits; extraordinary zero n-gons keep their corners' special rule.
    std::vector<FaceSplit> split(m.numFaces(), FaceSplit::Keep);
    for (int f = 0; f < m.numFaces(); ++f) {
        const int n = m.faceSize(f);
        if (n != 4) {
            for (int k = 0; k < n; ++k)
                if (m.edgeInterval(m.faceEdge(f, k)) != 0.0)
                    throw Error("face " + std::to_string(f) + " has " + std::to_string(n) +
                                " sides and a nonzero interval: only zero faces may be non-quads");
            continue;
        }
        double d[4];
        for (int k = 0; k < 4; ++k) d[k] = m.edgeInterval(m.faceEdge(f, k));
        if (d[0] != d[2] || d[1] != d[3])
            throw Error("face " + std::to_string(f) + ": opposite edges have different intervals");
        if (d[0] > 0 && d[1] > 0) split[f] = FaceSplit::Four;
        else if (d[0] > 0) split[f] = FaceSplit::TwoEven;
        else if (d[1] > 0) split[f] = FaceSplit::TwoOdd;
    }

    // New vertex numbering: vertex points, edge points (nonzero edges), face points (4-splits).
    std::vector<ChildOrigin> origins;
    origins.reserve(static_cast<size_t>(nv) + m.numEdges() + m.numFaces());
    for (int v = 0; v < nv; ++v) origins.push_back({ChildKind::Vertex, v});
    std::vector<int> edgePoint(m.numEdges(), -1), facePoint(m.numFaces(), -1);
    for (int e = 0; e < m.numEdges(); ++e)
        if (m.edgeInterval(e) > 0) {
            edgePoint[e] = static_cast<int>(origins.size());
            origins.push_back({ChildKind::Edge, e});
        }
    for (int f = 0; f < m.numFaces(); ++f)
        if (split[f] == FaceSplit::Four) {
            facePoint[f] = static_cast<int>(origins.size());
            origins.push_back({ChildKind::Face, f});
        }

    // Corners of extraordinary n-gons: zero-face rule, weights over the n-gon's corners.
    std::vector<int> ngonOf(nv, -1), cornerIndex(nv, -1);
    std::vector<std::vector<double>> ngonWeights(m.numFaces());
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
            if (ngonOf[c] >= 0)
                throw Error("vertex " + std::to_string(c) + " touches two extraordinary zero faces");
            ngonOf[c] = f;
            cornerIndex[c] = k;
        }
        ngonWeights[f] = zeroFaceCornerWeights(d, options.alpha);
    }

    StencilBuilder rows(nv, static_cast<int>(origins.size()));
    // Interval beyond each end of each edge, looked up once per level (the rules ask ~20 times
    // per new vertex).
    std::vector<double> beyondEnd(2 * static_cast<size_t>(m.numEdges()));
    for (int e = 0; e < m.numEdges(); ++e) {
        const auto ends = m.edgeVertices(e);
        beyondEnd[2 * e] = m.intervalBeyond(ends[0], e);
        beyondEnd[2 * e + 1] = m.intervalBeyond(ends[1], e);
    }
    auto beyondM = [&](int w, int e) {
        return beyondEnd[2 * static_cast<size_t>(e) + (m.heVertex(m.edgeHalfEdge(e)) == w ? 0 : 1)];
    };

    // Vertex points.
    for (int v = 0; v < nv; ++v) {
        const int val = m.valence(v);
        auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(v, k % val)); };
        auto beyond = [&](int k) {
            k %= val;
            return beyondM(m.vertexNeighbor(v, k), m.vertexEdge(v, k));
        };
        if (ngonOf[v] >= 0) {
            const int f = ngonOf[v], n = m.faceSize(f), j = cornerIndex[v];
            for (int i = 0; i < n; ++i)
                rows.add(m.faceVertex(f, i), ngonWeights[f][static_cast<size_t>(j) * n + i]);
        } else if (m.isBoundaryVertex(v)) {
            if (val == 2) {
                rows.add(v, 1.0);  // corner: fixed in both directions (mirrored phantoms)
            } else if (val == 3) {
                // Along the boundary curve; transversally a mirrored phantom keeps it in place.
                if (!vertexPointDefined(beyond(2), d(2), d(0), beyond(0)))
                    multiplicity4("vertex " + std::to_string(v));
                const auto w = vertexPointWeights(beyond(2), d(2), d(0), beyond(0));
                rows.add(m.vertexNeighbor(v, 2), w[0]);
                rows.add(v, w[1]);
                rows.add(m.vertexNeighbor(v, 0), w[2]);
            } else {
                throw Error("boundary vertex " + std::to_string(v) + " has valence " +
                            std::to_string(val) + " after the first level");
            }
        } else {
            if (val != 4)
                throw Error("vertex " + std::to_string(v) + " has valence " + std::to_string(val) +
                            " after the first level (expected 4)");
            if (!addTensorVertexPoint(m, v, beyondM, rows)) multiplicity4("vertex " + std::to_string(v));
        }
        rows.finishRow();
    }

    // Edge points: 1D edge rule along the edge times the vertex rule across it (Eq 2).
    for (int e = 0; e < m.numEdges(); ++e) {
        if (edgePoint[e] < 0) continue;
        const int h = m.edgeHalfEdge(e);
        const int a = m.heVertex(h), b = m.heTip(h);
        const double dA = beyondM(a, e), dB = beyondM(b, e);
        if (!edgePointDefined(dA, m.edgeInterval(e), dB)) multiplicity4("edge " + std::to_string(e));
        const auto we = edgePointWeights(dA, m.edgeInterval(e), dB);  // a, b
        const int t = m.heTwin(h);
        if (t < 0) {
            rows.add(a, we[0]);
            rows.add(b, we[1]);
        } else {
            // Face 1: a->b->x->y; face 2: b->a->p->q. Rows parallel to the edge: (y,x), (a,b), (p,q).
            const int hx = m.heNext(h), hy = m.heNext(hx);
            const int x = m.heVertex(hy), y = m.heTip(hy);
            const int tp = m.heNext(t), tq = m.heNext(tp);
            const int p = m.heTip(tp), q = m.heTip(tq);
            const int eY = m.heEdge(m.heNext(hy)), eP = m.heEdge(tp);
            const double dY = m.edgeInterval(eY), dP = m.edgeInterval(eP);
            const double bY = beyondM(y, eY), bP = beyondM(p, eP);
            if (!vertexPointDefined(bY, dY, dP, bP)) multiplicity4("edge " + std::to_string(e));
            const auto wt = vertexPointWeights(bY, dY, dP, bP);  // y-row, a-row, p-row
            rows.add(y, wt[0] * we[0]);
            rows.add(x, wt[0] * we[1]);
            rows.add(a, wt[1] * we[0]);
            rows.add(b, wt[1] * we[1]);
            rows.add(p, wt[2] * we[0]);
            rows.add(q, wt[2] * we[1]);
        }
        rows.finishRow();
    }

    // Face points: tensor product of two edge rules (Eq 1).
    for (int f = 0; f < m.numFaces(); ++f) {
        if (facePoint[f] < 0) continue;
        const auto w = tensorFacePointWeights(m, f, beyondM);
        for (int k = 0; k < 4; ++k) rows.add(m.faceVertex(f, k), w[k]);
        rows.finishRow();
    }

    // Topology of the refined mesh, children of each face in face order.
    std::vector<int> counts, indices;
    std::vector<double> intervals;  // two per child face (edges 0 and 1; opposite edges equal)
    counts.reserve(static_cast<size_t>(m.numFaces()) * 4);
    indices.reserve(static_cast<size_t>(m.numFaces()) * 16);
    intervals.reserve(static_cast<size_t>(m.numFaces()) * 8);
    std::vector<int> childFaceOffsets;
    childFaceOffsets.reserve(static_cast<size_t>(m.numFaces()) + 1);
    auto addFace = [&](std::initializer_list<int> vs, double d0, double d1) {
        counts.push_back(static_cast<int>(vs.size()));
        indices.insert(indices.end(), vs);
        intervals.push_back(d0);
        intervals.push_back(d1);
    };
    for (int f = 0; f < m.numFaces(); ++f) {
        childFaceOffsets.push_back(static_cast<int>(counts.size()));
        const int n = m.faceSize(f);
        if (split[f] == FaceSplit::Keep) {
            counts.push_back(n);  // a zero face (non-quads are all zero, checked above)
            for (int k = 0; k < n; ++k) indices.push_back(m.faceVertex(f, k));
            intervals.push_back(m.edgeInterval(m.faceEdge(f, 0)));
            intervals.push_back(m.edgeInterval(m.faceEdge(f, 1)));
            continue;
        }
        int c[4], mid[4];
        double d[4];
        for (int k = 0; k < 4; ++k) {
            c[k] = m.faceVertex(f, k);
            mid[k] = edgePoint[m.faceEdge(f, k)];
            d[k] = m.edgeInterval(m.faceEdge(f, k));
        }
        if (split[f] == FaceSplit::Four) {
            const int F = facePoint[f];
            for (int k = 0; k < 4; ++k) {
                const int kp = (k + 1) % 4;
                addFace({c[k], mid[k], F, mid[(k + 3) % 4]}, d[k] / 2, d[kp] / 2);
            }
        } else {
            const int r = split[f] == FaceSplit::TwoEven ? 0 : 1;  // nonzero edges r and r+2
            const int a = c[r], b = c[(r + 1) % 4], cc = c[(r + 2) % 4], dd = c[(r + 3) % 4];
            const int ma = mid[r], mc = mid[(r + 2) % 4];
            const double h = d[r] / 2;
            addFace({a, ma, mc, dd}, h, 0.0);
            addFace({ma, b, cc, mc}, h, 0.0);
        }
    }
    childFaceOffsets.push_back(static_cast<int>(counts.size()));

    SplitResult result{FaceList{static_cast<int>(origins.size()), std::move(counts), std::move(indices), {},
                                std::move(intervals)},
                       rows.take(), std::move(origins), std::move(childFaceOffsets)};
    return result;
}

}  // namespace hnuss::far
