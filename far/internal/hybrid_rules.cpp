#include "hybrid_rules.h"

#include <string>

#include "../error.h"
#include "first_level_rule.h"
#include "knot_insertion.h"

namespace hnuss::far {

namespace {

// The one-ring of v by slot, slots taken modulo the valence.
struct Ring {
    const Mesh& m;
    int v, n;
    Ring(const Mesh& mesh, int vertex) : m(mesh), v(vertex), n(mesh.valence(vertex)) {}
    int slot(int k) const { return ((k % n) + n) % n; }
    double d(int k) const { return m.edgeInterval(m.vertexEdge(v, slot(k))); }
    int nb(int k) const { return m.vertexNeighbor(v, slot(k)); }
    double beyond(int k) const { return m.intervalBeyond(m.vertexNeighbor(v, slot(k)), m.vertexEdge(v, slot(k))); }
    int diagonal(int j) const { return m.heTip(m.heNext(m.vertexCorner(v, j))); }
    // Zero insertion across the line at v towards the neighbour in slot t (opposite slot o).
    double towards(int t, int o) const {
        if (!zeroInsertionDefined(d(o), d(t), beyond(t)))
            throw Error("vertex " + std::to_string(v) +
                        ": zero-interval insertion divides by zero: intervals around it are all 0 (a knot of "
                        "multiplicity 4)");
        return zeroInsertionWeight(d(o), d(t), beyond(t));
    }
};

void unchanged(const HybridLevel&, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>&) {
    rows.add(v, 1.0);
    rows.finishRow();
}

// The first-level rule (docs/math.md §6), Section 3's where it has no solution; blended with
// Section 3's where the fold guard asks (RefineOptions::firstLevelBlends).
// An EP of infinite corner sharpness (a cone point): every wedge is the vertex itself, which the
// later levels' zero-face rule (affine in the corners) keeps (docs/math.md §10).
bool pinnedEp(const HybridLevel& h, int v, int wedges, StencilBuilder& rows) {
    if (h.mesh.vertexSharpness(v) < kInfiniteSharpness) return false;
    for (int i = 0; i < wedges; ++i) {
        rows.add(v, 1.0);
        rows.finishRow();
    }
    return true;
}

void extraordinary(const HybridLevel& h, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>& fallbacks) {
    const Ring r(h.mesh, v);
    const int n = r.n;
    if (pinnedEp(h, v, n, rows)) return;
    std::vector<double> dd(n), aa(n);
    for (int k = 0; k < n; ++k) {
        dd[k] = r.d(k);
        aa[k] = r.beyond(k);
    }
    std::string fallback;
    EpCornerWeights w = epCornerWeights(h.options.firstLevelRule, h.options.alpha, dd, aa, &fallback);
    if (!fallback.empty()) {
        fallbacks.push_back({v, fallback, 0.0, false});
    } else if (const FirstLevelBlend* b = h.blendOf[v]; b && b->weight < 1.0) {
        w = blendEpCornerWeights(w, section3EpCornerWeights(dd, aa), b->weight);
        fallbacks.push_back({v, b->reason, b->weight, true});
    }
    const int cols = 2 * n + 1;
    for (int i = 0; i < n; ++i) {  // wedge i is face i (all n slots are virtual)
        const double* row = &w[static_cast<size_t>(i) * cols];
        rows.add(v, row[0]);
        for (int k = 0; k < n; ++k) {
            rows.add(r.nb(k), row[1 + k]);
            rows.add(r.diagonal(k), row[1 + n + k]);
        }
        rows.finishRow();
    }
}

void boundaryLineEnd(const HybridLevel& h, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>&) {
    const Ring r(h.mesh, v);
    for (int side : {0, 2}) {  // copy in face 0 moves along slot 0, in face 1 along slot 2
        const double p = r.towards(side, 2 - side);
        rows.add(v, 1 - p);
        rows.add(r.nb(side), p);
        rows.finishRow();
    }
}

void onLine(const HybridLevel& h, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>&) {
    const Ring r(h.mesh, v);
    for (int s : h.virtualSlots[v]) {  // wedge starting at slot s holds faces s, s+1: moves along s+1
        const double p = r.towards(s + 1, s + 3);
        rows.add(v, 1 - p);
        rows.add(r.nb(s + 1), p);
        rows.finishRow();
    }
}

void crossing(const HybridLevel& h, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>&) {
    const Ring r(h.mesh, v);
    for (int j = 0; j < 4; ++j) {  // tensor product of two zero insertions
        const double p1 = r.towards(j, j + 2), p2 = r.towards(j + 1, j + 3);
        rows.add(v, (1 - p1) * (1 - p2));
        rows.add(r.nb(j), p1 * (1 - p2));
        rows.add(r.nb(j + 1), (1 - p1) * p2);
        rows.add(r.diagonal(j), p1 * p2);
        rows.finishRow();
    }
}

// A boundary EP with k faces (slots 0 and k the boundary edges, face j between slots j and j+1):
// wedge j is face j's corner (docs/math.md §8). The two wedges on the boundary are the copies of
// a double knot inserted into the boundary curve (§1), so the boundary stays the B-spline of the
// boundary polygon; the wedges inside are a tensor product of double-knot insertions along
// spokes j and j+1, all with the inner spokes' mean interval and mean interval beyond.
void boundaryExtraordinary(const HybridLevel& h, int v, StencilBuilder& rows, std::vector<FirstLevelFallback>&) {
    const Ring r(h.mesh, v);
    const int k = r.n - 1;
    if (pinnedEp(h, v, k, rows)) return;
    // No spoke lies opposite another at a boundary EP (the fan spans a half turn), so there is no
    // interval across V to read. Each spoke's own intervals (p = d_{j+1} / (2 d_{j+1} + a_{j+1}))
    // folded the limit on 10 of 620 random open fans (hnuss_folds --family boundary --seeds 30),
    // Section 3's reading (d_{j-1}, d_{j+2}) on more; the means fold none, and equal the
    // spokes' own wherever the inner spokes agree (uniform intervals among them).
    double spoke = 0, beyond = 0;
    for (int s = 1; s < k; ++s) {
        spoke += r.d(s);
        beyond += r.beyond(s);
    }
    spoke /= k - 1;
    beyond /= k - 1;
    const double inner = zeroInsertionWeight(spoke, spoke, beyond);
    for (int j = 0; j < k; ++j) {
        if (j == 0 || j == k - 1) {
            const int t = j == 0 ? 0 : k, o = k - t;  // along the boundary towards slot t
            const double p = r.towards(t, o);
            rows.add(v, 1 - p);
            rows.add(r.nb(t), p);
        } else {
            const double p = inner, q = inner;
            rows.add(v, (1 - p) * (1 - q));
            rows.add(r.nb(j), (1 - p) * q);
            rows.add(r.nb(j + 1), p * (1 - q));
            rows.add(r.diagonal(j), p * q);
        }
        rows.finishRow();
    }
}

// Indexed by HybridVertexClass.
const HybridVertexRuleEntry kHybridRules[kHybridVertexClasses] = {
    {HybridVertexClass::Unchanged, "unchanged", unchanged},
    {HybridVertexClass::Extraordinary, "extraordinary point", extraordinary},
    {HybridVertexClass::BoundaryLineEnd, "line end on the boundary", boundaryLineEnd},
    {HybridVertexClass::OnLine, "on a line", onLine},
    {HybridVertexClass::Crossing, "crossing of two lines", crossing},
    {HybridVertexClass::BoundaryExtraordinary, "extraordinary point on the boundary", boundaryExtraordinary},
};

}  // namespace

const HybridVertexRuleEntry& hybridVertexRule(HybridVertexClass c) {
    const HybridVertexRuleEntry& entry = kHybridRules[static_cast<int>(c)];
    if (entry.forClass != c) throw Error("internal: the first-level rule table is out of order");
    return entry;
}

}  // namespace hnuss::far
