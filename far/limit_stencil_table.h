#pragma once
// Limit stencils: weights that give the limit surface itself (not a refined approximation) and its
// derivatives at chosen locations, relative to the control vertices or to the vertices of a chosen
// refinement level. Same CSR layout as StencilTable, with derivative weights parallel to weights.
//
// A location is (face, u, v) in the face parameterization of design.md: for the quad with
// corners (v0, v1, v2, v3) in file order, (0,0) at v0, (1,0) at v1, (1,1) at v2, (0,1) at v3, and
// u, v map linearly onto the face's knot rectangle (its two interval values). Derivatives are with
// respect to these u, v. Faces are the control mesh's quads in input order; if the control mesh
// has non-quad faces, each of those is replaced by the quads of the NURSS pre-step, numbered after
// all control quads in input face order (face with n corners: n quads, the one at corner k first,
// (0,0) at corner k, (1,0) at the midpoint of edge k, (1,1) at the face point).
//
// Exact evaluation: where a face's 4x4 neighbourhood is a regular grid, the limit is the
// non-uniform bicubic B-spline patch of those 16 points with their knot intervals (Cox–de Boor).
// Elsewhere the face is subdivided (the same tables as refinement) until the location lies in a
// regular patch; near an extraordinary n-gon the stationary local scheme of the Appendix is
// iterated (a matrix read from the tables, checked closed and stationary), and the EP itself is
// the limit of that iteration with its tangents from the 1/2-eigenspace projector: du is the
// one-sided derivative along the face's edge v = 0, dv along u = 0 (the face parameterization is
// only C0 at an EP; the surface is G1, so du x dv is the normal). Locations closer to the EP than
// 2^-60 in (u, v) are the EP (the difference is below rounding). Second derivatives do not exist
// at an EP; there the table holds those at (2^-61, 2^-61), a documented stand-in.
#include <vector>

#include "mesh.h"
#include "refine_options.h"
#include "refiner.h"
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

struct LimitOptions {
    bool secondDerivatives = false;
    int sourceLevel = 0;  // stencils over the vertices of this refinement level
};

// Builds and owns the refinement it needs; create() may be called many times, from one thread at
// a time (it refines and caches on demand). The tables it returns can be evaluated from any.
class LimitStencilFactory {
public:
    // With localRefinement (the default), locations on faces whose 4x4 block is not a regular
    // grid of the control mesh (near EPs) are evaluated on a submesh around those faces
    // (local_submesh.h) instead of refining the whole mesh; the tables are the same (tests
    // compare both). Stencils over a refined level (LimitOptions::sourceLevel > 0) always use
    // the whole mesh.
    explicit LimitStencilFactory(const Mesh& control, RefineOptions options = {},
                                 bool localRefinement = true);
    ~LimitStencilFactory();
    LimitStencilFactory(const LimitStencilFactory&) = delete;
    LimitStencilFactory& operator=(const LimitStencilFactory&) = delete;

    // Number of faces a LimitLocation may name.
    int numFaces() const;

    // Throws Error for a bad location (face out of range, u or v outside [0, 1], NaN), naming its
    // index in the list.
    LimitStencilTable<double> create(const std::vector<LimitLocation>& locations,
                                     const LimitOptions& options = {});
    // The same stencils stored as Real (float or double): computed in double, rounded once.
    // Cheaper than create + convertLimitTable for large float tables (half the output bytes).
    template <class Real>
    LimitStencilTable<Real> createAs(const std::vector<LimitLocation>& locations,
                                     const LimitOptions& options = {});

    // Limit position, du and dv of every vertex of `level`, at the location of that vertex (for
    // drawing a refined mesh on the limit surface; normal = du x dv).
    LimitStencilTable<double> createForVertices(int level, const LimitOptions& options = {});

    const Refiner& refiner() const;
    // Whether irregular faces are evaluated on a submesh (false: the submesh would be most of the
    // mesh, localRefinement was off, or the mesh has no irregular face).
    bool usesLocalRefinement() const;

private:
    struct Impl;
    Impl* impl_;
};

// Applies a limit table to points (stride doubles per vertex): position, du, dv per stencil,
// each `stride` values (reference path for tests and the CLI).
struct LimitPoints {
    std::vector<double> position, du, dv;
};
LimitPoints applyLimitTable(const LimitStencilTable<double>& table, const std::vector<double>& points,
                            int stride);

}  // namespace hnuss::far
