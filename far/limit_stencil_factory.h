#pragma once
// Builds limit stencil tables (limit_stencil_table.h) for a control mesh.
//
// Exact evaluation: where a face's 4x4 neighbourhood is a regular grid, the limit is the
// non-uniform bicubic B-spline patch of those 16 points with their knot intervals (Cox–de Boor).
// Elsewhere the face is subdivided (the same tables as refinement) until the location lies in a
// regular patch; near an extraordinary n-gon the stationary local scheme of the Appendix is
// iterated (a matrix read from the tables, checked closed and stationary), and the EP itself is
// the limit of that iteration with its tangents from the 1/2-eigenspace projector: du is the
// one-sided derivative along the face's edge v = 0, dv along u = 0 (the face parameterization is
// only C0 at an EP; the surface is G1, so du x dv is the normal). Locations closer to the EP than
// 2^-60 in (u, v) are the EP (the difference is below rounding; an EP held by a corner tag of 10
// is a corner, with derivatives 0 at the point). Second derivatives do not exist
// at an EP; there the table holds those at (2^-61, 2^-61), a documented stand-in (0 at a held EP).
#include <memory>
#include <string>
#include <vector>

#include "limit_stencil_table.h"
#include "mesh.h"
#include "refine_options.h"
#include "refiner.h"

namespace hnuss::far {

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
    // Whether a location face is not part of the limit surface (limit_holes.h), or a face without
    // area of a reloaded refined level (zero polygon, strip, zero quad): create() refuses
    // locations on it; createForVertices() does not mask holes.
    bool isHole(int face) const;
    // Why (one line, "" if it is no hole): "face 3 is tagged as a hole", ...
    std::string holeReason(int face) const;

    // Throws Error for a bad location (face out of range, u or v outside [0, 1], NaN, on a hole),
    // naming its index in the list.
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
    std::unique_ptr<Impl> impl_;
};

}  // namespace hnuss::far
