#pragma once
// A spline space for the Poisson solver: the limit basis functions of the vertices of one
// refinement level of a planar control mesh, with what the solver needs to integrate with them.
// Two implementations: HNUSS (far::LimitStencilFactory over level k) and Catmull-Clark
// (OpenSubdiv's Bfr on OpenSubdiv's level-k mesh), so that both schemes go through the same
// quadrature, assembly, boundary fit and error code (poisson.h).
#include <memory>
#include <string>
#include <vector>

#include "far/limit_elements.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"

namespace hnuss::poisson {

enum class Scheme { Hnuss, Catmark };
const char* schemeName(Scheme s);

// A piece of the domain's boundary in one face's parameters: from (u0, v0) to (u1, v1), a straight
// parameter segment on which the basis is polynomial.
struct BoundarySegment {
    int face = 0;
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
};

class Discretization {
public:
    virtual ~Discretization() = default;

    Scheme scheme() const { return scheme_; }
    int level() const { return level_; }
    int numDofs() const { return static_cast<int>(controlPoints_.size() / 2); }
    // (x, y) of each DOF's control point, the vertices of the level: the planar geometry is
    // x(u, v) = sum_i N_i(u, v) P_i (isoparametric: the same N_i as the solution).
    const std::vector<double>& controlPoints() const { return controlPoints_; }
    // DOFs whose basis function is nonzero on the boundary (the boundary vertices of the level:
    // with the mirrored-phantom / crease end condition the functions of interior vertices vanish
    // on the boundary; tests/test_poisson.cpp checks it). Their coefficients are fixed by the fit.
    const std::vector<char>& boundaryDofs() const { return boundaryDofs_; }
    // Squares on which the basis is polynomial except at flagged EP corners (far/limit_elements.h);
    // `face` indexes this discretization's own faces.
    const std::vector<far::LimitElement>& elements() const { return elements_; }
    const std::vector<BoundarySegment>& boundarySegments() const { return boundary_; }
    // Values and first parametric derivatives of the basis at the locations: row r holds the
    // nonzero N_i(u, v), dN_i/du, dN_i/dv at location r (the far::LimitStencilTable layout).
    virtual far::LimitStencilTable<double> evaluate(const std::vector<far::LimitLocation>& locations) = 0;

protected:
    Discretization(Scheme scheme, int level) : scheme_(scheme), level_(level) {}
    Scheme scheme_;
    int level_;
    std::vector<double> controlPoints_;
    std::vector<char> boundaryDofs_;
    std::vector<far::LimitElement> elements_;
    std::vector<BoundarySegment> boundary_;
};

// The HNUSS basis of every level of one control mesh: holds the limit-stencil factory (and its
// refinement), which is reused from level to level.
class HnussBasisFamily {
public:
    HnussBasisFamily(const far::ObjData& obj, far::RefineOptions options = {});
    ~HnussBasisFamily();
    std::unique_ptr<Discretization> atLevel(int level);

private:
    far::Mesh control_;
    std::vector<double> positions_;
    std::unique_ptr<far::LimitStencilFactory> factory_;
};

// Throws far::Error unless every control point lies in the plane z = 0 (the solver's domain).
void requirePlanar(const far::ObjData& obj);

// Whether this build has the Catmull-Clark basis (OpenSubdiv found at configure time).
bool haveCatmark();
// Catmull-Clark basis of level k of the same control mesh (boundary interpolation
// EDGE_AND_CORNER: boundary edges are infinitely sharp creases, valence-2 corners interpolated;
// knot intervals are ignored). Throws far::Error if this build has no OpenSubdiv.
std::unique_ptr<Discretization> catmarkDiscretization(const far::ObjData& obj, int level);

}  // namespace hnuss::poisson
