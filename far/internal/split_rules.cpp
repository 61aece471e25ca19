#include "split_rules.h"

#include <string>

#include "../error.h"
#include "knot_insertion.h"
#include "tensor_rules.h"

namespace hnuss::far {

namespace {

[[noreturn]] void multiplicity4(const std::string& where) {
    throw Error(where + ": the intervals around it make a knot of multiplicity 4 (0/0 in the "
                        "knot-insertion rule)");
}

// The zero-face rule (docs/math.md §3): weights over the corners of the n-gon.
void zeroFaceCorner(const SplitLevel& s, int v, StencilBuilder& rows) {
    const Mesh& m = s.mesh;
    const int f = s.ngonOf[v], n = m.faceSize(f), j = s.cornerIndex[v];
    for (int i = 0; i < n; ++i) rows.add(m.faceVertex(f, i), s.ngonWeights[f][static_cast<size_t>(j) * n + i]);
}

// Fixed in both directions by the mirrored phantoms beyond a corner.
void boundaryCorner(const SplitLevel&, int v, StencilBuilder& rows) { rows.add(v, 1.0); }

// Knot insertion along the boundary curve; transversally a mirrored phantom keeps it in place.
void boundaryCurve(const SplitLevel& s, int v, StencilBuilder& rows) {
    const Mesh& m = s.mesh;
    auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(v, k)); };
    auto beyond = [&](int k) { return s.curveBeyond(m.vertexNeighbor(v, k), m.vertexEdge(v, k)); };
    const int last = m.valence(v) - 1;  // the other boundary edge: slot 2, or 1 at a smooth corner
    if (!vertexPointDefined(beyond(last), d(last), d(0), beyond(0))) multiplicity4("vertex " + std::to_string(v));
    const auto w = vertexPointWeights(beyond(last), d(last), d(0), beyond(0));
    rows.add(m.vertexNeighbor(v, last), w[0]);
    rows.add(v, w[1]);
    rows.add(m.vertexNeighbor(v, 0), w[2]);
}

// Tensor product of the vertex rules along its two lines (Eq 3).
void interior(const SplitLevel& s, int v, StencilBuilder& rows) {
    auto beyond = [&](int w, int e) { return s.beyond(w, e); };
    if (!addTensorVertexPoint(s.mesh, v, beyond, rows)) multiplicity4("vertex " + std::to_string(v));
}

// Indexed by VertexClass.
const SplitVertexRuleEntry kVertexRules[kVertexClasses] = {
    {VertexClass::ZeroFaceCorner, "zero-face corner", zeroFaceCorner},
    {VertexClass::BoundaryCorner, "boundary corner", boundaryCorner},
    {VertexClass::BoundaryCurve, "boundary curve", boundaryCurve},
    {VertexClass::Interior, "interior (tensor)", interior},
    {VertexClass::SmoothCorner, "smooth corner (boundary curve)", boundaryCurve},
};

}  // namespace

const SplitVertexRuleEntry& vertexRule(VertexClass c) {
    const SplitVertexRuleEntry& entry = kVertexRules[static_cast<int>(c)];
    if (entry.forClass != c) throw Error("internal: the split rule table is out of order");
    return entry;
}

void edgePointRule(const SplitLevel& s, int e, StencilBuilder& rows) {
    const Mesh& m = s.mesh;
    const int h = m.edgeHalfEdge(e);
    const int a = m.heVertex(h), b = m.heTip(h);
    const bool boundary = s.edges[e] == EdgeClass::Boundary;
    const double dA = boundary ? s.curveBeyond(a, e) : s.beyond(a, e), dB = boundary ? s.curveBeyond(b, e) : s.beyond(b, e);
    if (!edgePointDefined(dA, m.edgeInterval(e), dB)) multiplicity4("edge " + std::to_string(e));
    const auto we = edgePointWeights(dA, m.edgeInterval(e), dB);  // a, b
    if (boundary) {
        rows.add(a, we[0]);
        rows.add(b, we[1]);
        return;
    }
    // Face 1: a->b->x->y; face 2: b->a->p->q. Rows parallel to the edge: (y,x), (a,b), (p,q).
    const int t = m.heTwin(h);
    const int hx = m.heNext(h), hy = m.heNext(hx);
    const int x = m.heVertex(hy), y = m.heTip(hy);
    const int tp = m.heNext(t), tq = m.heNext(tp);
    const int p = m.heTip(tp), q = m.heTip(tq);
    const int eY = m.heEdge(m.heNext(hy)), eP = m.heEdge(tp);
    const double dY = m.edgeInterval(eY), dP = m.edgeInterval(eP);
    const double bY = s.beyond(y, eY), bP = s.beyond(p, eP);
    if (!vertexPointDefined(bY, dY, dP, bP)) multiplicity4("edge " + std::to_string(e));
    const auto wt = vertexPointWeights(bY, dY, dP, bP);  // y-row, a-row, p-row
    rows.add(y, wt[0] * we[0]);
    rows.add(x, wt[0] * we[1]);
    rows.add(a, wt[1] * we[0]);
    rows.add(b, wt[1] * we[1]);
    rows.add(p, wt[2] * we[0]);
    rows.add(q, wt[2] * we[1]);
}

void facePointRule(const SplitLevel& s, int f, StencilBuilder& rows) {
    auto beyond = [&](int w, int e) { return s.beyond(w, e); };
    const auto w = tensorFacePointWeights(s.mesh, f, beyond);
    for (int k = 0; k < 4; ++k) rows.add(s.mesh.faceVertex(f, k), w[k]);
}

}  // namespace hnuss::far
