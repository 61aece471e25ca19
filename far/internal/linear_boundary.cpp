#include "linear_boundary.h"

#include "stencil_builder.h"

namespace hnuss::far {

void applyLinearBoundaries(SplitResult& split, const Mesh& parent, const std::vector<double>& sharpness) {
    const StencilTable<double>& in = split.table;
    StencilBuilder rows(in.numSources, in.numStencils());
    for (int r = 0; r < in.numStencils(); ++r) {
        const ChildOrigin o = split.origins[r];
        const bool held = o.kind == ChildKind::Vertex && !sharpness.empty() && sharpness[o.index] >= kInfiniteSharpness;
        if (o.kind == ChildKind::Vertex && parent.isBoundaryVertex(o.index) && !held) {
            // The 1D vertex rule (docs/math.md §1) with the new edge points E_L, E_R the midpoints:
            // V = (d_R E_L + d_L E_R) / (2 (d_L + d_R)) + P / 2, which is P when P_L, P, P_R are
            // on a line at their parameters (every boundary point below level 0 is). Not the
            // identity: its row keeps the boundary's eigenvalues those of the cubic rule, so the
            // local schemes near it see no spurious fixed points (limit_ep_schemes.cpp).
            int ends[2] = {-1, -1};
            double d[2] = {0, 0};
            int found = 0;
            for (int q = 0; q < parent.valence(o.index) && found < 2; ++q) {
                const int e = parent.vertexEdge(o.index, q);
                if (!parent.isBoundaryEdge(e)) continue;
                const std::array<int, 2> ev = parent.edgeVertices(e);
                ends[found] = ev[0] == o.index ? ev[1] : ev[0];
                d[found++] = parent.edgeInterval(e);
            }
            if (found < 2 || d[0] + d[1] <= 0.0) {
                rows.add(o.index, 1.0);  // no boundary curve through it (a corner of one face): held
            } else {
                // E_L = (P_L + P) / 2 with weight d_R, E_R = (P + P_R) / 2 with weight d_L.
                const double s = 2.0 * (d[0] + d[1]);
                rows.add(ends[0], 0.5 * d[1] / s);
                rows.add(ends[1], 0.5 * d[0] / s);
                rows.add(o.index, 0.5 + 0.5 * (d[0] + d[1]) / s);
            }
        } else if (o.kind == ChildKind::Vertex && parent.isBoundaryVertex(o.index)) {
            rows.add(o.index, 1.0);
        } else if (o.kind == ChildKind::Edge && parent.isBoundaryEdge(o.index)) {
            for (int v : parent.edgeVertices(o.index)) rows.add(v, 0.5);
        } else {
            for (int k = 0; k < in.sizes[r]; ++k) rows.add(in.indices[in.offsets[r] + k], in.weights[in.offsets[r] + k]);
        }
        rows.finishRow();
    }
    split.table = rows.take();
}

}  // namespace hnuss::far
