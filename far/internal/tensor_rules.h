#pragma once
// Tensor products of the 1D knot-insertion rules on a regular quad neighbourhood: Eq (3) for a
// vertex point (3x3 grid), Eq (1) for a face point. `beyond(w, e)` gives the interval past vertex w
// along edge e's line; the split step and the NURSS step differ only there.
#include "knot_insertion.h"
#include "../mesh.h"
#include "stencil_builder.h"

namespace hnuss::far {

// Vertex point of an interior valence-4 vertex whose four faces are quads. Returns false (adding
// nothing) when the intervals make a rule divide by zero.
template <class Beyond>
bool addTensorVertexPoint(const Mesh& m, int v, Beyond&& beyond, StencilBuilder& rows) {
    auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(v, k)); };
    auto bey = [&](int k) { return beyond(m.vertexNeighbor(v, k), m.vertexEdge(v, k)); };
    if (!vertexPointDefined(bey(2), d(2), d(0), bey(0)) || !vertexPointDefined(bey(3), d(3), d(1), bey(1)))
        return false;
    const auto wu = vertexPointWeights(bey(2), d(2), d(0), bey(0));  // n2, v, n0
    const auto wv = vertexPointWeights(bey(3), d(3), d(1), bey(1));  // n3, v, n1
    rows.add(v, wu[1] * wv[1]);
    rows.add(m.vertexNeighbor(v, 0), wu[2] * wv[1]);
    rows.add(m.vertexNeighbor(v, 2), wu[0] * wv[1]);
    rows.add(m.vertexNeighbor(v, 1), wu[1] * wv[2]);
    rows.add(m.vertexNeighbor(v, 3), wu[1] * wv[0]);
    // Diagonal c_k of face k = (v, n_k, c_k, n_{k+1}).
    const double diag[4] = {wu[2] * wv[2], wu[0] * wv[2], wu[0] * wv[0], wu[2] * wv[0]};
    for (int k = 0; k < 4; ++k) rows.add(m.heTip(m.heNext(m.vertexCorner(v, k))), diag[k]);
    return true;
}

// Face point of quad f with four nonzero edges: weights on its corners c0..c3, from the two
// lines through corner `first` (the intervals beyond the far ends of those lines are read at
// first's neighbours; in a regular region the parallel lines have the same ones).
template <class Beyond>
std::array<double, 4> tensorFacePointWeights(const Mesh& m, int f, Beyond&& beyond, int first = 0) {
    const int c0 = m.faceVertex(f, first), c1 = m.faceVertex(f, (first + 1) % 4),
              c3 = m.faceVertex(f, (first + 3) % 4);
    const int e0 = m.faceEdge(f, first), e3 = m.faceEdge(f, (first + 3) % 4);
    const auto wu = edgePointWeights(beyond(c0, e0), m.edgeInterval(e0), beyond(c1, e0));  // c0, c1
    const auto wv = edgePointWeights(beyond(c0, e3), m.edgeInterval(e3), beyond(c3, e3));  // c0, c3
    std::array<double, 4> w{};
    const double local[4] = {wu[0] * wv[0], wu[1] * wv[0], wu[1] * wv[1], wu[0] * wv[1]};
    for (int k = 0; k < 4; ++k) w[(first + k) % 4] = local[k];
    return w;
}

}  // namespace hnuss::far
