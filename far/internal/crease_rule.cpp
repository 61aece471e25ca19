#include "crease_rule.h"

#include <string>
#include <utility>

#include "../error.h"
#include "crease_slit.h"
#include "corner_rule.h"
#include "knot_insertion.h"
#include "nurss_step.h"

namespace hnuss::far {

namespace {

using Row = std::vector<std::pair<int, double>>;

enum class Rule { Smooth, Crease, Corner };

// OpenSubdiv's vertex rule from the vertex's own sharpness and its number of sharp edges.
Rule ruleOf(double vertexSharpness, int sharpEdges) {
    if (vertexSharpness > 0.0 || sharpEdges > 2) return Rule::Corner;
    return sharpEdges == 2 ? Rule::Crease : Rule::Smooth;
}

Row blend(double t, const Row& a, const Row& b) {
    Row out;
    for (const auto& [i, w] : a) out.push_back({i, t * w});
    for (const auto& [i, w] : b) {
        bool merged = false;
        for (auto& [j, x] : out)
            if (j == i) {
                x += (1.0 - t) * w;
                merged = true;
            }
        if (!merged) out.push_back({i, (1.0 - t) * w});
    }
    return out;
}

std::string edgeName(const Mesh& m, int e) {
    const auto ends = m.edgeVertices(e);
    return std::to_string(ends[0]) + "-" + std::to_string(ends[1]);
}

}  // namespace

void checkCreaseTags(const Mesh& m) {
    if (!m.hasSharpEdges()) return;
    // Where the slit is not supported (a dart) the vertex is one at level 1 too: the NURSS step keeps
    // every vertex's edges.
    if (hasInfiniteCreases(m)) slitInfiniteCreases(m);  // refuses what it cannot slit
    // A mesh with non-quad faces: the NURSS step applies the tag once (Refiner), and HNUSS starts
    // from level 1 with what is left on the two halves of the edge, whose ends are the edge's
    // vertex points (each of its vertex's valence) and its edge point (regular).
    const bool nurss = needsNurssStep(m);
    for (int e = 0; e < m.numEdges(); ++e) {
        const double s = m.edgeSharpness(e);
        if (s <= 0.0 || m.isBoundaryEdge(e)) continue;
        const std::string at = "crease tag on edge " + edgeName(m, e) + " (sharpness " + sharpnessText(s) + ")";
        const double left = nurss ? childSharpness(s) : s;
        // Infinitely sharp creases are slit into boundaries before the first level (crease_slit.h,
        // which checks their vertices).
        if (left <= 0.0 || left >= kInfiniteSharpness) continue;
        if (m.edgeInterval(e) == 0.0) throw Error(at + ": a crease on an edge of interval 0 is not supported yet");
        for (int v : m.edgeVertices(e)) {
            const bool regular = m.isBoundaryVertex(v) ? m.vertexFaceCount(v) <= 2 : m.valence(v) == 4;
            if (!regular)
                throw Error(at + ": its end vertex " + std::to_string(v) + " is extraordinary" +
                            (nurss ? " and the NURSS step of this mesh with non-quad faces leaves sharpness " +
                                         sharpnessText(left) + " for the first HNUSS level"
                                   : std::string()) +
                            "; creases at extraordinary vertices are not supported yet");
        }
    }
}

std::vector<double> hybridEdgeSharpness(const Mesh& base, const std::vector<double>& baseSharpness,
                                        const Mesh& hybrid, const std::vector<int>& parents) {
    if (baseSharpness.empty()) return {};
    std::vector<int> wedges(base.numVertices(), 0), wedgeOf(base.numVertices(), -1);
    for (size_t h = 0; h < parents.size(); ++h) {
        ++wedges[parents[h]];
        wedgeOf[parents[h]] = static_cast<int>(h);
    }
    std::vector<double> out(hybrid.numEdges(), 0.0);
    for (int e = 0; e < base.numEdges(); ++e) {
        if (baseSharpness[e] <= 0.0 || base.isBoundaryEdge(e)) continue;
        const auto ends = base.edgeVertices(e);
        if (wedges[ends[0]] != 1 || wedges[ends[1]] != 1)
            throw Error("crease tag on edge " + edgeName(base, e) +
                        ": it lies on a parametric line from an extraordinary vertex, which the first level "
                        "splits; creases there are not supported yet");
        const int a = wedgeOf[ends[0]], b = wedgeOf[ends[1]];
        for (int k = 0; k < hybrid.valence(a); ++k)
            if (hybrid.vertexNeighbor(a, k) == b) out[hybrid.vertexEdge(a, k)] = baseSharpness[e];
    }
    return out;
}

std::vector<char> applyCreaseRule(SplitResult& split, const Mesh& m, const std::vector<double>& edges,
                                  const std::vector<double>& vertices) {
    std::vector<char> handled(m.numVertices(), 0);
    if (edges.empty()) return handled;
    auto crease = [&](int e) { return !m.isBoundaryEdge(e) && edges[e] > 0.0; };
    auto sharp = [&](int e, bool next) {
        return m.isBoundaryEdge(e) || (next ? childSharpness(edges[e]) > 0.0 : edges[e] > 0.0);
    };
    auto sharpEdgesAt = [&](int v, bool next) {
        std::vector<int> out;
        for (int k = 0; k < m.valence(v); ++k)
            if (sharp(m.vertexEdge(v, k), next)) out.push_back(m.vertexEdge(v, k));
        return out;
    };
    // The interval beyond w along the crease polygon through sharp edge e: the other sharp edge
    // where w has exactly two, else e's own (the mirrored phantom of an end).
    auto beyond = [&](int w, int e, bool next) {
        const std::vector<int> at = sharpEdgesAt(w, next);
        if (at.size() == 2) return m.edgeInterval(at[0] == e ? at[1] : at[0]);
        return m.edgeInterval(e);
    };
    const StencilTable<double>& in = split.table;
    auto existing = [&](int r) {
        Row row;
        for (int64_t k = in.offsets[r]; k < in.offsets[r] + in.sizes[r]; ++k) row.push_back({in.indices[k], in.weights[k]});
        return row;
    };
    auto creaseVertexRow = [&](int v, bool next) {
        const std::vector<int> two = sharpEdgesAt(v, next);
        const int L = m.otherVertex(two[0], v), R = m.otherVertex(two[1], v);
        const auto w = vertexPointWeights(beyond(L, two[0], next), m.edgeInterval(two[0]), m.edgeInterval(two[1]),
                                          beyond(R, two[1], next));
        return Row{{L, w[0]}, {v, w[1]}, {R, w[2]}};
    };
    std::vector<Row> rows(in.numStencils());
    std::vector<char> replaced(in.numStencils(), 0);
    for (int r = 0; r < in.numStencils(); ++r) {
        const ChildOrigin o = split.origins[r];
        if (o.kind == ChildKind::Edge && crease(o.index)) {
            const int e = o.index;
            const auto ends = m.edgeVertices(e);
            const auto w = edgePointWeights(beyond(ends[0], e, false), m.edgeInterval(e), beyond(ends[1], e, false));
            const Row sharpRow{{ends[0], w[0]}, {ends[1], w[1]}};
            rows[r] = edges[e] >= 1.0 ? sharpRow : blend(edges[e], sharpRow, existing(r));
            replaced[r] = 1;
        } else if (o.kind == ChildKind::Vertex) {
            const int v = o.index;
            bool onCrease = false;
            for (int k = 0; k < m.valence(v); ++k) onCrease |= crease(m.vertexEdge(v, k));
            if (!onCrease) continue;
            handled[v] = 1;
            const double pv = vertices.empty() ? 0.0 : vertices[v], cv = childSharpness(pv);
            const Rule p = ruleOf(pv, static_cast<int>(sharpEdgesAt(v, false).size()));
            const Rule c = ruleOf(cv, static_cast<int>(sharpEdgesAt(v, true).size()));
            auto mask = [&](Rule rule, bool next) {
                return rule == Rule::Smooth ? existing(r) : rule == Rule::Corner ? Row{{v, 1.0}} : creaseVertexRow(v, next);
            };
            if (p == c) {
                rows[r] = mask(p, false);
            } else {
                // Sdc's fractional weight: the mean sharpness of what becomes smooth at this level.
                double sum = 0.0;
                int count = 0;
                if (pv > 0.0 && cv <= 0.0) sum += pv, ++count;
                for (int k = 0; k < m.valence(v); ++k) {
                    const int e = m.vertexEdge(v, k);
                    if (crease(e) && childSharpness(edges[e]) <= 0.0) sum += edges[e], ++count;
                }
                const double t = count ? std::min(1.0, sum / count) : 0.0;
                rows[r] = blend(t, mask(p, false), mask(c, true));
            }
            replaced[r] = 1;
        }
    }
    StencilTable<double> out;
    out.numSources = in.numSources;
    for (int r = 0; r < in.numStencils(); ++r) {
        out.offsets.push_back(static_cast<int64_t>(out.indices.size()));
        const Row row = replaced[r] ? rows[r] : existing(r);
        for (const auto& [i, w] : row) {
            out.indices.push_back(i);
            out.weights.push_back(w);
        }
        out.sizes.push_back(static_cast<int>(row.size()));
    }
    split.table = std::move(out);
    return handled;
}

std::vector<double> childEdgeSharpness(const Mesh& parent, const std::vector<double>& edges, const Mesh& child,
                                       const std::vector<ChildOrigin>& origins) {
    if (edges.empty()) return {};
    std::vector<int> vertexChild(parent.numVertices(), -1), edgeChild(parent.numEdges(), -1);
    for (size_t c = 0; c < origins.size(); ++c) {
        if (origins[c].kind == ChildKind::Vertex) vertexChild[origins[c].index] = static_cast<int>(c);
        if (origins[c].kind == ChildKind::Edge) edgeChild[origins[c].index] = static_cast<int>(c);
    }
    std::vector<double> out(child.numEdges(), 0.0);
    bool any = false;
    for (int e = 0; e < parent.numEdges(); ++e) {
        if (edges[e] <= 0.0 || parent.isBoundaryEdge(e)) continue;
        const double s = childSharpness(edges[e]);
        const int x = edgeChild[e];
        if (s <= 0.0 || x < 0) continue;
        for (int a : parent.edgeVertices(e))
            for (int k = 0; k < child.valence(x); ++k)
                if (child.vertexNeighbor(x, k) == vertexChild[a]) {
                    out[child.vertexEdge(x, k)] = s;
                    any = true;
                }
    }
    if (!any) out.clear();
    return out;
}

}  // namespace hnuss::far
