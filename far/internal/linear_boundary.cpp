#include "linear_boundary.h"

#include "stencil_builder.h"

namespace hnuss::far {

namespace {

// The two linear edges at vertex v of `m` (on its boundary), or fewer.
int linearEdgesAt(const Mesh& m, int v, const std::vector<char>& linear, int ends[2], double d[2]) {
    int found = 0;
    for (int q = 0; q < m.valence(v) && found < 2; ++q) {
        const int e = m.vertexEdge(v, q);
        if (!m.isBoundaryEdge(e) || !linear[e]) continue;
        const std::array<int, 2> ev = m.edgeVertices(e);
        ends[found] = ev[0] == v ? ev[1] : ev[0];
        d[found++] = m.edgeInterval(e);
    }
    return found;
}

}  // namespace

void applyLinearBoundaries(SplitResult& split, const Mesh& parent, const std::vector<double>& sharpness,
                           const std::vector<char>& linear) {
    const StencilTable<double>& in = split.table;
    StencilBuilder rows(in.numSources, in.numStencils());
    for (int r = 0; r < in.numStencils(); ++r) {
        const ChildOrigin o = split.origins[r];
        const bool held = o.kind == ChildKind::Vertex && !sharpness.empty() && sharpness[o.index] >= kInfiniteSharpness;
        int ends[2] = {-1, -1};
        double d[2] = {0, 0};
        const bool between =
            o.kind == ChildKind::Vertex && parent.isBoundaryVertex(o.index) && linearEdgesAt(parent, o.index, linear, ends, d) == 2;
        if (between && held) {
            rows.add(o.index, 1.0);
        } else if (between && d[0] + d[1] > 0.0) {
            // The 1D vertex rule (docs/math.md §1) with the new edge points E_L, E_R the midpoints:
            // V = (d_R E_L + d_L E_R) / (2 (d_L + d_R)) + P / 2, which is P when P_L, P, P_R are
            // on a line at their parameters (every boundary point below level 0 is). Not the
            // identity: its row keeps the boundary's eigenvalues those of the cubic rule, so the
            // local schemes near it see no spurious fixed points (limit_ep_schemes.cpp).
            // E_L = (P_L + P) / 2 with weight d_R, E_R = (P + P_R) / 2 with weight d_L.
            const double s = 2.0 * (d[0] + d[1]);
            rows.add(ends[0], 0.5 * d[1] / s);
            rows.add(ends[1], 0.5 * d[0] / s);
            rows.add(o.index, 0.5 + 0.5 * (d[0] + d[1]) / s);
        } else if (o.kind == ChildKind::Edge && parent.isBoundaryEdge(o.index) && linear[o.index]) {
            for (int v : parent.edgeVertices(o.index)) rows.add(v, 0.5);
        } else {
            for (int k = 0; k < in.sizes[r]; ++k) rows.add(in.indices[in.offsets[r] + k], in.weights[in.offsets[r] + k]);
        }
        rows.finishRow();
    }
    split.table = rows.take();
}

std::vector<char> childLinearEdges(const Mesh& child, const std::vector<ChildOrigin>& origins,
                                   const std::vector<char>& parentLinear) {
    std::vector<char> out(child.numEdges(), 0);
    for (int e = 0; e < child.numEdges(); ++e) {
        if (!child.isBoundaryEdge(e)) continue;
        // A boundary edge of a split joins a vertex point and the edge point of a boundary edge.
        for (int v : child.edgeVertices(e))
            if (origins[v].kind == ChildKind::Edge && parentLinear[origins[v].index]) out[e] = 1;
    }
    return out;
}

std::vector<char> hybridLinearEdges(const Mesh& base, const std::vector<char>& baseLinear, const Mesh& hybrid,
                                    const std::vector<int>& parents) {
    std::vector<char> onLinear(base.numVertices(), 0);
    for (int e = 0; e < base.numEdges(); ++e)
        if (baseLinear[e])
            for (int v : base.edgeVertices(e)) onLinear[v] = 1;
    std::vector<char> out(hybrid.numEdges(), 0);
    for (int e = 0; e < hybrid.numEdges(); ++e) {
        if (!hybrid.isBoundaryEdge(e)) continue;
        const std::array<int, 2> h = hybrid.edgeVertices(e);
        const int p = parents[h[0]], q = parents[h[1]];
        if (p == q) {
            out[e] = onLinear[p];
            continue;
        }
        for (int k = 0; k < base.valence(p) && !out[e]; ++k) {
            const int b = base.vertexEdge(p, k);
            const std::array<int, 2> ends = base.edgeVertices(b);
            out[e] = baseLinear[b] && (ends[0] == q || ends[1] == q);
        }
    }
    return out;
}

}  // namespace hnuss::far
