#pragma once
// Limit stencil tables: weights that give the limit surface itself (not a refined approximation)
// and its derivatives at chosen locations, relative to the control vertices or to the vertices of
// a chosen refinement level. Same CSR layout as StencilTable, with derivative weights parallel to
// weights. Made by LimitStencilFactory (limit_stencil_factory.h); this header is the data only,
// what evaluators need.
//
// A location is (face, u, v) in the face parameterization of docs/conventions.md §2: for the quad with
// corners (v0, v1, v2, v3) in file order, (0,0) at v0, (1,0) at v1, (1,1) at v2, (0,1) at v3, and
// u, v map linearly onto the face's knot rectangle (its two interval values). Derivatives are with
// respect to these u, v. Faces are the control mesh's quads in input order; if the control mesh
// has non-quad faces, each of those is replaced by the quads of the NURSS pre-step, numbered after
// all control quads in input face order (face with n corners: n quads, the one at corner k first,
// (0,0) at corner k, (1,0) at the midpoint of edge k, (1,1) at the face point).
#include <vector>

#include "stencil_table.h"

namespace hnuss::far {

struct LimitLocation {
    int face = 0;
    double u = 0.0;
    double v = 0.0;
};

template <class Real>
struct LimitStencilTable : StencilTable<Real> {
    std::vector<Real> duWeights, dvWeights;                 // parallel to weights
    std::vector<Real> duuWeights, duvWeights, dvvWeights;   // empty unless requested
};

template <class Real>
LimitStencilTable<Real> convertLimitTable(const LimitStencilTable<double>& table);

// Applies a limit table to points (stride doubles per vertex): position, du, dv per stencil,
// each `stride` values (reference path for tests and the CLI).
struct LimitPoints {
    std::vector<double> position, du, dv;
};
// The same table over other sources: source s of every row becomes `sourceMap[s]` (one of
// `numSources`), the weights of sources that meet summed in every quantity (a face-varying
// channel's vertices onto its values; copies of one point onto one unknown). Throws Error for a
// map of the wrong size or an entry out of range.
void remapSources(LimitStencilTable<double>& table, const std::vector<int>& sourceMap, int numSources);

LimitPoints applyLimitTable(const LimitStencilTable<double>& table, const std::vector<double>& points,
                            int stride);

}  // namespace hnuss::far
