#include "nurss_step.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "../error.h"
#include "knot_insertion.h"
#include "smooth_corner.h"
#include "stencil_builder.h"
#include "tensor_rules.h"

namespace hnuss::far {

namespace {

using Row = std::vector<std::pair<int, double>>;

// Interval beyond vertex w along edge e (Mesh::intervalBeyond: at an EP Eq 5's average).
double beyond(const Mesh& m, int w, int e) { return m.intervalBeyond(w, e); }

void validate(const Mesh& m) {
    for (int e = 0; e < m.numEdges(); ++e)
        if (!(m.edgeInterval(e) > 0.0)) {
            const auto ends = m.edgeVertices(e);
            throw Error("edge " + std::to_string(ends[0]) + "-" + std::to_string(ends[1]) +
                        " has interval 0: zero intervals are not supported in a mesh with non-quad "
                        "faces (its NURSS pre-step splits every edge)");
        }
    for (int v = 0; v < m.numVertices(); ++v) {
        const int n = m.valence(v);
        if (!m.isBoundaryVertex(v) && n < 3)
            throw Error("interior vertex " + std::to_string(v) + " has valence " + std::to_string(n) +
                        ": not supported yet (the first level would replace it by a zero " + std::to_string(n) +
                        "-gon, which is no face)");
    }
    for (int f = 0; f < m.numFaces(); ++f) {
        const int n = m.faceSize(f);
        for (int k = 0; k < n; ++k) {
            const double a = m.edgeInterval(m.faceEdge(f, (k + n - 1) % n));
            const double b = m.edgeInterval(m.faceEdge(f, (k + 1) % n));
            if (a != b)
                throw Error("face " + std::to_string(f) + " (" + std::to_string(n) +
                            " sides): intervals of edges " + std::to_string((k + n - 1) % n) + " and " +
                            std::to_string((k + 1) % n) + " differ (" + std::to_string(a) + " vs " +
                            std::to_string(b) + "); the NURSS pre-step needs equal intervals on "
                            "alternate edges of a non-quad face");
        }
    }
}

bool regularGrid(const Mesh& m, int v) {
    if (m.isBoundaryVertex(v) || m.valence(v) != 4) return false;
    for (int k = 0; k < 4; ++k)
        if (m.faceSize(m.vertexFace(v, k)) != 4) return false;
    return true;
}

}  // namespace

bool isZeroPolygon(const Mesh& mesh, int f) {
    if (mesh.faceSize(f) == 4) return false;
    for (int k = 0; k < mesh.faceSize(f); ++k)
        if (mesh.edgeInterval(mesh.faceEdge(f, k)) != 0.0) return false;
    return true;
}

bool needsNurssStep(const Mesh& mesh) {
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (mesh.faceSize(f) != 4 && !isZeroPolygon(mesh, f)) return true;
    return false;
}

SplitResult nurssStep(const Mesh& m, BoundaryInterpolation mode) {
    validate(m);
    const int nv = m.numVertices(), ne = m.numEdges(), nf = m.numFaces();

    auto beyondN = [&m](int w, int e) { return beyond(m, w, e); };
    // Along the boundary curve: through a corner that edge-only smooths the curve goes on along
    // the corner's other edge (as SplitLevel::curveBeyond in the later levels).
    std::vector<char> smooth(nv, 0);
    for (int v = 0; v < nv; ++v) smooth[v] = isSmoothCorner(m, v, mode, {}) && m.vertexSharpness(v) < kInfiniteSharpness;
    auto curveBeyond = [&](int w, int e) {
        if (!smooth[w]) return beyond(m, w, e);
        const int first = m.vertexEdge(w, 0);
        return m.edgeInterval(first == e ? m.vertexEdge(w, 1) : first);
    };

    // Face points.
    std::vector<Row> faceRows(nf);
    for (int f = 0; f < nf; ++f) {
        Row& row = faceRows[f];
        const int n = m.faceSize(f);
        if (n != 4) {
            for (int k = 0; k < n; ++k) row.emplace_back(m.faceVertex(f, k), 1.0 / n);
            continue;
        }
        // Eq 5 is the tensor rule read from the EP's corner of the face (its ω uses the EP's
        // averaged interval beyond V); from another corner the far lines' intervals differ. A
        // face with several EP corners averages their readings (the paper gives one EP per
        // face), so the result does not depend on which corner the face lists first.
        std::array<double, 4> w{};
        int eps = 0;
        for (int k = 0; k < 4; ++k) {
            const int c = m.faceVertex(f, k);
            if (m.isBoundaryVertex(c) || m.valence(c) == 4) continue;
            const auto wk = tensorFacePointWeights(m, f, beyondN, k);
            for (int j = 0; j < 4; ++j) w[j] += wk[j];
            ++eps;
        }
        if (eps == 0) w = tensorFacePointWeights(m, f, beyondN);
        else
            for (double& x : w) x /= eps;
        for (int k = 0; k < 4; ++k) row.emplace_back(m.faceVertex(f, k), w[k]);
    }
    // Midpoint rule along an edge (M_i of Eqs 6-7): weights on (a, b).
    auto midpoint = [&](int e, int a, int b) {
        return edgePointWeights(beyond(m, a, e), m.edgeInterval(e), beyond(m, b, e));
    };

    StencilBuilder rows(nv, nv + ne + nf);
    auto addRow = [&](const Row& r, double s) {
        for (const auto& [src, w] : r) rows.add(src, s * w);
    };

    // Vertex points.
    for (int v = 0; v < nv; ++v) {
        const int n = m.valence(v);
        auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(v, ((k % n) + n) % n)); };
        if (m.isBoundaryVertex(v)) {
            if (n == 2 && !smooth[v]) {
                rows.add(v, 1.0);
            } else {
                // The boundary curve's rule along the two boundary edges (slots 0 and n-1), for
                // any number of faces: the boundary stays the B-spline of the boundary polygon.
                const int l = n - 1, e0 = m.vertexEdge(v, 0), el = m.vertexEdge(v, l);
                const auto w = vertexPointWeights(curveBeyond(m.vertexNeighbor(v, l), el), d(l), d(0),
                                                  curveBeyond(m.vertexNeighbor(v, 0), e0));
                rows.add(m.vertexNeighbor(v, l), w[0]);
                rows.add(v, w[1]);
                rows.add(m.vertexNeighbor(v, 0), w[2]);
            }
        } else if (regularGrid(m, v)) {
            addTensorVertexPoint(m, v, beyondN, rows);  // Eq 3; intervals are positive here
        } else {
            // Eq 7: V̄ = (n-3)/n V + 3/n Σ(m_i M_i + f_i F̄_i) / Σ(m_i + f_i),
            // f_i = d_{i-1} d_{i+2} (face i between spokes i and i+1), m_i = f_i + f_{i-1}.
            std::vector<double> f(n), mm(n);
            for (int i = 0; i < n; ++i) f[i] = d(i - 1) * d(i + 2);
            double total = 0;
            for (int i = 0; i < n; ++i) {
                mm[i] = f[i] + f[(i + n - 1) % n];
                total += mm[i] + f[i];
            }
            rows.add(v, double(n - 3) / n);
            const double s = 3.0 / (n * total);
            for (int i = 0; i < n; ++i) {
                const int e = m.vertexEdge(v, i), w = m.vertexNeighbor(v, i);
                const auto mw = midpoint(e, v, w);
                rows.add(v, s * mm[i] * mw[0]);
                rows.add(w, s * mm[i] * mw[1]);
                addRow(faceRows[m.vertexFace(v, i)], s * f[i]);
            }
        }
        rows.finishRow();
    }

    // Edge points (Eq 6): Ē = (dR F̄_1 + dL F̄_2) / (2 (dL + dR)) + M / 2; on the boundary Ē = M.
    std::vector<ChildOrigin> origins;
    origins.reserve(static_cast<size_t>(nv) + ne + nf);
    for (int v = 0; v < nv; ++v) origins.push_back({ChildKind::Vertex, v});
    for (int e = 0; e < ne; ++e) {
        origins.push_back({ChildKind::Edge, e});
        const int h = m.edgeHalfEdge(e), t = m.heTwin(h);
        const int a = m.heVertex(h), b = m.heTip(h);
        const auto mw = midpoint(e, a, b);
        if (t < 0) {
            const auto curve = edgePointWeights(curveBeyond(a, e), m.edgeInterval(e), curveBeyond(b, e));
            rows.add(a, curve[0]);
            rows.add(b, curve[1]);
        } else {
            const double dL = m.heInterval(m.hePrev(h)), dR = m.heInterval(m.heNext(t));
            const double s = 1.0 / (2.0 * (dL + dR));
            addRow(faceRows[m.heFace(h)], dR * s);
            addRow(faceRows[m.heFace(t)], dL * s);
            rows.add(a, 0.5 * mw[0]);
            rows.add(b, 0.5 * mw[1]);
        }
        rows.finishRow();
    }
    for (int f = 0; f < nf; ++f) {
        origins.push_back({ChildKind::Face, f});
        addRow(faceRows[f], 1.0);
        rows.finishRow();
    }

    // Topology: face f with corners c_k becomes quads (c_k, mid_k, F, mid_{k-1}).
    std::vector<int> counts, indices;
    std::vector<double> intervals;
    std::vector<int> childFaceOffsets;
    for (int f = 0; f < nf; ++f) {
        childFaceOffsets.push_back(static_cast<int>(counts.size()));
        const int n = m.faceSize(f), F = nv + ne + f;
        for (int k = 0; k < n; ++k) {
            const int km = (k + n - 1) % n, kp = (k + 1) % n;
            const double dk = m.edgeInterval(m.faceEdge(f, k));
            counts.push_back(4);
            indices.insert(indices.end(), {m.faceVertex(f, k), nv + m.faceEdge(f, k), F,
                                           nv + m.faceEdge(f, km)});
            intervals.insert(intervals.end(), {dk / 2, m.edgeInterval(m.faceEdge(f, kp)) / 2, dk / 2,
                                               m.edgeInterval(m.faceEdge(f, km)) / 2});
        }
    }
    childFaceOffsets.push_back(static_cast<int>(counts.size()));
    SplitResult result{FaceList{nv + ne + nf, std::move(counts), std::move(indices), std::move(intervals), {}},
                       rows.take(), std::move(origins), std::move(childFaceOffsets)};
    return result;
}

}  // namespace hnuss::far
