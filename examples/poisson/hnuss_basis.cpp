// HNUSS basis of level k: the limit stencils over the level-k vertices (far::LimitStencilFactory,
// LimitOptions::sourceLevel = k) are the level-k basis functions N_i^k and their (u, v)
// derivatives, since the limit surface is sum_i N_i^k(u, v) P_i^k. Along an infinitely sharp
// crease the level's vertices are one per side (far/internal/crease_slit.h): those copies of one
// point are one unknown here, so that the space is C0 across the crease (tieCreaseCopies).
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "discretization.h"
#include "far/error.h"
#include "far/refiner.h"

namespace hnuss::poisson {

const char* schemeName(Scheme s) { return s == Scheme::Hnuss ? "hnuss" : "catmark"; }

void requirePlanar(const far::ObjData& obj) {
    if (!obj.weights.empty())
        throw far::Error(obj.topology.sourceName + ": rational control points are not supported by the Poisson solver");
    for (size_t v = 0; 3 * v + 2 < obj.positions.size(); ++v)
        if (obj.positions[3 * v + 2] != 0.0)
            throw far::Error(obj.topology.sourceName + ": vertex " + std::to_string(v) + " has z = " +
                             std::to_string(obj.positions[3 * v + 2]) + " (the Poisson domain is a planar mesh in z = 0)");
}

namespace {

// Corner j of a face in its own (u, v): (0,0), (1,0), (1,1), (0,1) (docs/conventions.md §2).
constexpr double kCornerU[4] = {0, 1, 1, 0}, kCornerV[4] = {0, 0, 1, 1};

// Whether the side of a face along half-edge h lies on the boundary of the surface: h is a boundary
// edge, or the faces beyond it are quads of zero width across (interval 0 on their sides that cross
// h's strip) up to a boundary edge. The latter is a clamped boundary (examples/data/
// square_val*_clamped.obj): the strip crossing the outer ring has interval 0, the ring's faces
// have no area, and the boundary is the side of the next face in.
bool sideOnBoundary(const far::Mesh& m, int h) {
    for (int steps = 0; steps < m.numFaces(); ++steps) {
        const int t = m.heTwin(h);
        if (t < 0) return true;
        const int g = m.heFace(t);
        if (m.faceSize(g) != 4 || m.heInterval(m.heNext(t)) != 0.0) return false;
        h = m.heNext(m.heNext(t));  // the opposite side of g
    }
    return false;
}

// The unknowns of level `level`: one per vertex, except that the copies of a point of an infinitely
// sharp crease (one per side, coinciding for any control points) are one. Copies are the ends of
// the level's boundary edges that a second boundary edge duplicates (the crease's two sides), told
// apart by their positions for generic control points. `onBoundary`: per unknown, whether it lies
// on the domain's boundary (a boundary edge no other duplicates), not merely on the crease.
std::vector<int> tieCreaseCopies(const far::Refiner& refiner, int level, std::vector<char>& onBoundary, int& numDofs) {
    const far::Mesh& mesh = refiner.mesh(level);
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> generic(3 * static_cast<size_t>(refiner.mesh(0).numVertices()));
    for (double& x : generic) x = unit(rng);
    const std::vector<double> p = far::refinePoints(refiner, level, generic, 3);
    // Coinciding copies agree to rounding (1e-15); distinct points of generic nets are far apart.
    using Key = std::tuple<long long, long long, long long>;
    auto key = [&](int v) {
        return Key{std::llround(p[3 * v] * 1e9), std::llround(p[3 * v + 1] * 1e9), std::llround(p[3 * v + 2] * 1e9)};
    };
    std::map<std::pair<Key, Key>, int> sides;
    auto sideOf = [&](int e) {
        const auto ends = mesh.edgeVertices(e);
        const Key a = key(ends[0]), b = key(ends[1]);
        return a < b ? std::pair{a, b} : std::pair{b, a};
    };
    for (int e = 0; e < mesh.numEdges(); ++e)
        if (mesh.isBoundaryEdge(e)) ++sides[sideOf(e)];
    std::vector<char> onCrease(mesh.numVertices(), 0), onOuter(mesh.numVertices(), 0);
    for (int e = 0; e < mesh.numEdges(); ++e) {
        if (!mesh.isBoundaryEdge(e)) continue;
        const bool crease = sides[sideOf(e)] == 2;
        for (int v : mesh.edgeVertices(e)) (crease ? onCrease : onOuter)[v] = 1;
    }
    std::vector<int> dofOf(mesh.numVertices(), -1);
    std::map<Key, int> dofAt;
    numDofs = 0;
    onBoundary.clear();
    for (int v = 0; v < mesh.numVertices(); ++v) {
        if (onCrease[v]) {
            auto [it, fresh] = dofAt.emplace(key(v), numDofs);
            dofOf[v] = it->second;
            if (!fresh) {
                onBoundary[dofOf[v]] |= onOuter[v];
                continue;
            }
        } else {
            dofOf[v] = numDofs;
        }
        onBoundary.push_back(mesh.isBoundaryVertex(v) && (onOuter[v] || !onCrease[v]));
        ++numDofs;
    }
    return dofOf;
}

class HnussDiscretization : public Discretization {
public:
    HnussDiscretization(far::LimitStencilFactory& factory, const far::Mesh& control,
                        const std::vector<double>& positions, int level)
        : Discretization(Scheme::Hnuss, level), factory_(factory) {
        factory_.create({}, options());  // refines to `level` (and builds the EP schemes)
        const far::Refiner& refiner = factory_.refiner();
        const std::vector<double> points = far::refinePoints(refiner, level, positions, 3);
        const far::Mesh& mesh = refiner.mesh(level);
        int numDofs = mesh.numVertices();
        if (control.hasSharpEdges()) {
            dofOf_ = tieCreaseCopies(refiner, level, boundaryDofs_, numDofs);
        } else {
            boundaryDofs_.resize(mesh.numVertices());
            for (int v = 0; v < mesh.numVertices(); ++v) boundaryDofs_[v] = mesh.isBoundaryVertex(v) ? 1 : 0;
        }
        controlPoints_.resize(2 * static_cast<size_t>(numDofs));
        for (int v = 0; v < mesh.numVertices(); ++v) {
            const int d = dofOf_.empty() ? v : dofOf_[v];
            controlPoints_[2 * d] = points[3 * v];
            controlPoints_[2 * d + 1] = points[3 * v + 1];
        }
        elements_ = far::limitElements(control, level, factory_.refiner().options().boundaryInterpolation);
        // Boundary: the control faces' boundary edges, cut at the knots of the level (the sides
        // of the elements).
        const int pieces = 1 << level;
        for (int f = 0; f < control.numFaces(); ++f) {
            if (control.edgeInterval(control.faceEdge(f, 0)) == 0.0 ||
                control.edgeInterval(control.faceEdge(f, 1)) == 0.0)
                continue;  // no area, no boundary length (limitElements skips it too)
            for (int k = 0; k < 4; ++k) {
                if (!sideOnBoundary(control, control.faceOffset(f) + k)) continue;
                const int k1 = (k + 1) % 4;
                for (int p = 0; p < pieces; ++p) {
                    const double t0 = static_cast<double>(p) / pieces, t1 = static_cast<double>(p + 1) / pieces;
                    BoundarySegment s;
                    s.face = f;
                    s.u0 = kCornerU[k] + t0 * (kCornerU[k1] - kCornerU[k]);
                    s.v0 = kCornerV[k] + t0 * (kCornerV[k1] - kCornerV[k]);
                    s.u1 = kCornerU[k] + t1 * (kCornerU[k1] - kCornerU[k]);
                    s.v1 = kCornerV[k] + t1 * (kCornerV[k1] - kCornerV[k]);
                    boundary_.push_back(s);
                }
            }
        }
    }

    far::LimitStencilTable<double> evaluate(const std::vector<far::LimitLocation>& locations) override {
        far::LimitStencilTable<double> t = factory_.create(locations, options());
        // A crease point's copies into its one unknown: their weights summed.
        if (!dofOf_.empty()) far::remapSources(t, dofOf_, numDofs());
        return t;
    }

private:
    far::LimitOptions options() const {
        far::LimitOptions o;
        o.sourceLevel = level_;
        return o;
    }
    far::LimitStencilFactory& factory_;
    std::vector<int> dofOf_;  // level vertex -> unknown where creases tie copies, else empty
};

}  // namespace

HnussBasisFamily::HnussBasisFamily(const far::ObjData& obj, far::RefineOptions options)
    : control_(far::Mesh::fromDescriptor(obj.topology)), positions_(obj.positions) {
    requirePlanar(obj);
    // The file's boundary mode, as every hnuss command reads it (edge-only smooths its corners).
    if (obj.boundaryInterpolation) options.boundaryInterpolation = *obj.boundaryInterpolation;
    factory_ = std::make_unique<far::LimitStencilFactory>(control_, options);
}

HnussBasisFamily::~HnussBasisFamily() = default;

std::unique_ptr<Discretization> HnussBasisFamily::atLevel(int level) {
    return std::make_unique<HnussDiscretization>(*factory_, control_, positions_, level);
}

}  // namespace hnuss::poisson
