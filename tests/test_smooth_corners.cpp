// Corners of one face in OpenSubdiv's edge-only boundary mode (far/internal/smooth_corner.h,
// docs/scheme.md "Smooth corners", docs/math.md §9): the boundary curve runs through them. The
// limit's boundary against a closed cubic B-spline of the boundary polygon written from the knot
// vector (tests/bspline_reference.h), the corner's tangent against that curve's, shared edges,
// derivative stencils against differences of position stencils, OpenSubdiv's edge-only
// Catmull–Clark with uniform intervals, corner tags there, and refined levels read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bspline_reference.h"
#include "examples/shape/catmark_samples.h"
#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far_test_support.h"
#include "mesh_generators.h"

using namespace hnuss;
using far::BoundaryInterpolation;

namespace {

far::RefineOptions edgeOnly() {
    far::RefineOptions o;
    o.boundaryInterpolation = BoundaryInterpolation::EdgeOnly;
    return o;
}

// An n x n grid, curved and jittered, with non-uniform intervals on its strips (ratios up to 4:1)
// unless `uniform`.
test::Grid curvedGrid(int n, bool uniform, unsigned seed) {
    test::Grid g = test::makeGrid(n);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15), interval(0.25, 1.0);
    for (double& x : g.positions) x += jitter(rng);
    if (!uniform)
        for (int k = 0; k < n; ++k) {
            g.topology.intervals.push_back({g.at(k, 0), g.at(k + 1, 0), 4 * interval(rng)});
            g.topology.intervals.push_back({g.at(0, k), g.at(0, k + 1), 4 * interval(rng)});
        }
    return g;
}

// The boundary polygon of the grid, counter-clockwise from vertex (0, 0).
std::vector<int> boundaryLoop(const test::Grid& g) {
    std::vector<int> loop;
    const int n = g.n;
    for (int i = 0; i < n; ++i) loop.push_back(g.at(i, 0));
    for (int j = 0; j < n; ++j) loop.push_back(g.at(n, j));
    for (int i = n; i > 0; --i) loop.push_back(g.at(i, n));
    for (int j = n; j > 0; --j) loop.push_back(g.at(0, j));
    return loop;
}

// Face and local (u, v) of the point a fraction t along the boundary edge a -> b.
far::LimitLocation onEdge(const far::Mesh& m, int a, int b, double t) {
    const std::vector<far::LimitLocation> at = test::locationsOnEdge(m, a, b, t);
    if (at.empty()) {
        ADD_FAILURE() << "no face holds edge " << a << "-" << b;
        return {0, 0, 0};
    }
    return at[0];
}

double edgeInterval(const far::Mesh& m, int a, int b) {
    for (int k = 0; k < m.valence(a); ++k)
        if (m.vertexNeighbor(a, k) == b) return m.edgeInterval(m.vertexEdge(a, k));
    ADD_FAILURE() << "no edge " << a << "-" << b;
    return 0;
}

}  // namespace

// The whole boundary of a grid whose four corners are smooth is one closed polygon: the limit
// there is its closed cubic B-spline with the edges' intervals as knot spacing, through the
// corners too, and the derivative along a boundary edge is the curve's times the interval.
TEST(SmoothCorners, BoundaryIsTheClosedBSplineOfTheBoundaryPolygon) {
    for (int n : {1, 2, 3})
        for (bool uniform : {true, false}) {
            const test::Grid g = curvedGrid(n, uniform, 7 + n);
            const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
            const std::vector<int> loop = boundaryLoop(g);
            const int m = static_cast<int>(loop.size());
            std::vector<double> pts, intervals;
            for (int i = 0; i < m; ++i) {
                pts.insert(pts.end(), g.positions.begin() + 3 * loop[i], g.positions.begin() + 3 * loop[i] + 3);
                intervals.push_back(edgeInterval(mesh, loop[i], loop[(i + 1) % m]));
            }
            const int W = 3;  // wrapped points on each side of the unwrapped closed polygon
            const bspline_ref::Curve curve = bspline_ref::unwrapClosed(pts, m, 3, intervals, W);
            std::vector<far::LimitLocation> at;
            std::vector<double> params, scale;
            for (int i = 0; i < m; ++i)
                for (double t : {0.0, 0.125, 0.5, 0.8}) {
                    at.push_back(onEdge(mesh, loop[i], loop[(i + 1) % m], t));
                    const double k0 = curve.knots[i + W + 1], k1 = curve.knots[i + W + 2];
                    params.push_back(k0 + t * (k1 - k0));
                    scale.push_back(k1 - k0);
                }
            far::LimitStencilFactory factory(mesh, edgeOnly());
            const far::LimitPoints p = far::applyLimitTable(factory.create(at), g.positions, 3);
            double worst = 0, worstTangent = 0;
            for (size_t k = 0; k < at.size(); ++k) {
                const std::vector<double> x = bspline_ref::evaluate(curve, params[k]);
                const double h = 1e-6;
                const std::vector<double> xp = bspline_ref::evaluate(curve, params[k] + h),
                                          xm = bspline_ref::evaluate(curve, params[k] - h);
                // d/dt along the edge a -> b: +-du or +-dv of the face, whichever runs along it.
                const far::LimitLocation next = onEdge(mesh, loop[k / 4], loop[(k / 4 + 1) % m], 1.0);
                const far::LimitLocation first = onEdge(mesh, loop[k / 4], loop[(k / 4 + 1) % m], 0.0);
                const double su = next.u - first.u, sv = next.v - first.v;
                for (int d = 0; d < 3; ++d) {
                    worst = std::max(worst, std::abs(p.position[3 * k + d] - x[d]));
                    const double along = su * p.du[3 * k + d] + sv * p.dv[3 * k + d];
                    worstTangent = std::max(worstTangent, std::abs(along - scale[k] * (xp[d] - xm[d]) / (2 * h)));
                }
            }
            EXPECT_LT(worst, 1e-12) << n << " x " << n << (uniform ? " uniform" : " non-uniform");
            EXPECT_LT(worstTangent, 1e-7) << n << " x " << n << (uniform ? " uniform" : " non-uniform");
        }
}

// The two faces of every interior edge give the same points along it; derivative stencils are the
// derivatives of the position stencils (central differences), near the corner too.
TEST(SmoothCorners, LimitIsWatertightAndItsDerivativesAreItsOwn) {
    const test::Grid g = curvedGrid(3, false, 11);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory factory(mesh, edgeOnly());
    auto eval = [&](const std::vector<far::LimitLocation>& at) {
        return far::applyLimitTable(factory.create(at), g.positions, 3);
    };
    double gap = 0;
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            const int h = mesh.faceOffset(f) + k, t = mesh.heTwin(h);
            if (t < 0) continue;
            const int a = mesh.heVertex(h), b = mesh.heTip(h);
            for (double s : {0.0, 0.3, 0.7, 1.0}) {
                // The same point from the two faces of the edge.
                const std::vector<far::LimitLocation> both = test::locationsOnEdge(mesh, a, b, s);
                ASSERT_EQ(both.size(), 2u);
                const far::LimitPoints p = eval(both);
                for (int d = 0; d < 3; ++d) gap = std::max(gap, std::abs(p.position[d] - p.position[3 + d]));
            }
        }
    EXPECT_LT(gap, 1e-12);

    const int cornerFace = 0;  // holds vertex (0, 0) at its corner 0
    double worst = 0;
    for (const auto& uv : std::vector<std::array<double, 2>>{{0.01, 0.02}, {0.2, 0.05}, {0.3, 0.6}, {0.7, 0.2}}) {
        const double h = 1e-6;
        const far::LimitPoints p = eval({{cornerFace, uv[0], uv[1]},
                                         {cornerFace, uv[0] + h, uv[1]},
                                         {cornerFace, uv[0] - h, uv[1]},
                                         {cornerFace, uv[0], uv[1] + h},
                                         {cornerFace, uv[0], uv[1] - h}});
        for (int d = 0; d < 3; ++d) {
            worst = std::max(worst, std::abs(p.du[d] - (p.position[3 + d] - p.position[6 + d]) / (2 * h)));
            worst = std::max(worst, std::abs(p.dv[d] - (p.position[9 + d] - p.position[12 + d]) / (2 * h)));
        }
    }
    EXPECT_LT(worst, 1e-6);
}

// With uniform intervals the rules are OpenSubdiv's edge-only Catmull–Clark (the crease rule
// along the boundary, corners included). Its Bfr evaluates the faces at a smooth corner by an
// approximation; elsewhere the two limits are the same surface.
TEST(SmoothCorners, UniformIntervalsGiveOpenSubdivsEdgeOnlySurface) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "built without OpenSubdiv";
    const test::Grid g = curvedGrid(5, true, 3);
    test::CorpusMesh cm;
    cm.name = "edge-only grid";
    cm.topology = g.topology;
    cm.positions = g.positions;
    const int perSide = 4;
    const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, perSide, BoundaryInterpolation::EdgeOnly);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory factory(mesh, edgeOnly());
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int j = 0; j <= perSide; ++j)
            for (int i = 0; i <= perSide; ++i) at.push_back({f, double(i) / perSide, double(j) / perSide});
    const far::LimitPoints ours = far::applyLimitTable(factory.create(at), g.positions, 3);
    ASSERT_EQ(ours.position.size(), cc.points.position.size());
    const int per = (perSide + 1) * (perSide + 1);
    double worstCorner = 0, worstElsewhere = 0, worstDerivative = 0;
    for (int f = 0; f < mesh.numFaces(); ++f) {
        const int i = f % g.n, j = f / g.n;
        const bool atCorner = (i == 0 || i == g.n - 1) && (j == 0 || j == g.n - 1);
        for (int s = 0; s < per; ++s)
            for (int d = 0; d < 3; ++d) {
                const size_t k = 3 * (static_cast<size_t>(f) * per + s) + d;
                double& worst = atCorner ? worstCorner : worstElsewhere;
                worst = std::max(worst, std::abs(ours.position[k] - cc.points.position[k]));
                worstDerivative = std::max({worstDerivative, std::abs(ours.du[k] - cc.points.du[k]),
                                            std::abs(ours.dv[k] - cc.points.dv[k])});
            }
    }
    // Bfr is exact at smooth corners too (measured 1.3e-15; edge-and-corner's limit is 0.2 away
    // on the corner faces of this mesh).
    EXPECT_LT(worstCorner, 1e-12);
    EXPECT_LT(worstElsewhere, 1e-12);
    EXPECT_LT(worstDerivative, 1e-10);
}

// A corner tag of finite sharpness s on a smooth corner holds it for floor(s) splits, as at any
// vertex (far/internal/corner_rule.h), and the surface is then OpenSubdiv's edge-only one with the
// same tag; sharpness 10 makes it edge-and-corner's interpolated corner.
TEST(SmoothCorners, CornerTagsHoldTheCornerForTheirLevels) {
    test::Grid g = curvedGrid(4, true, 5);
    const int v = g.at(0, 0);
    g.topology.corners = {{v, 2.0, 0}};
    far::Refiner r(far::Mesh::fromDescriptor(g.topology), edgeOnly());
    r.refineTo(3);
    std::vector<double> x = g.positions;
    std::vector<double> held;
    for (int level = 1; level <= 3; ++level) {
        x = far::refinePoints(r, level, g.positions, 3);
        held.push_back(std::abs(x[3 * v] - g.positions[3 * v]) + std::abs(x[3 * v + 1] - g.positions[3 * v + 1]) +
                       std::abs(x[3 * v + 2] - g.positions[3 * v + 2]));
    }
    EXPECT_EQ(held[0], 0.0);
    EXPECT_EQ(held[1], 0.0);
    EXPECT_GT(held[2], 1e-3);  // smoothed at the third split

    if (!shape::haveCatmark()) GTEST_SKIP() << "built without OpenSubdiv";
    for (double s : {2.0, 0.5, 10.0}) {
        g.topology.corners = {{v, s, 0}};
        test::CorpusMesh cm;
        cm.name = "edge-only grid with a corner tag";
        cm.topology = g.topology;
        cm.positions = g.positions;
        const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4, BoundaryInterpolation::EdgeOnly);
        far::LimitStencilFactory factory(far::Mesh::fromDescriptor(g.topology), edgeOnly());
        std::vector<far::LimitLocation> at;
        for (int f = 0; f < factory.numFaces(); ++f)
            for (int j = 0; j <= 4; ++j)
                for (int i = 0; i <= 4; ++i) at.push_back({f, i / 4.0, j / 4.0});
        const far::LimitPoints ours = far::applyLimitTable(factory.create(at), g.positions, 3);
        double worst = 0;
        for (size_t k = 0; k < ours.position.size(); ++k) worst = std::max(worst, std::abs(ours.position[k] - cc.points.position[k]));
        EXPECT_LT(worst, 1e-12) << "sharpness " << s;
    }
}

// `hnuss refine` keeps the mode: a level written out and read back is the same surface.
TEST(SmoothCorners, RefinedLevelsReloadWithTheSameSurface) {
    const test::Grid g = curvedGrid(3, false, 17);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory original(mesh, edgeOnly());
    const_cast<far::Refiner&>(original.refiner()).refineTo(2);
    const far::Refiner& r = original.refiner();
    const std::vector<double> points = far::refinePoints(r, 2, g.positions, 3);
    std::ostringstream out;
    far::writeObj(out, r.mesh(2), points, nullptr, BoundaryInterpolation::EdgeOnly);
    const far::ObjData back = test::parseObjText(out.str());
    ASSERT_EQ(back.boundaryInterpolation, BoundaryInterpolation::EdgeOnly);
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    far::LimitStencilFactory again(reloaded, edgeOnly());
    const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(2), g.positions, 3);
    int compared = 0;
    EXPECT_LT(test::reloadedCornerDistance(reloaded, again, points, atVertices, &compared), 1e-12);
    EXPECT_EQ(compared, reloaded.numFaces());
}

// On a mesh with triangles the NURSS step runs the boundary curve through the smooth corners too
// (far/internal/nurss_step.h): the boundary is the closed B-spline of the boundary polygon. A
// triangle's location faces are its NURSS quads, (c_k, mid_k, F, mid_k-1): a boundary edge
// c_k -> c_k+1 is u = 0..1 at v = 0 of quad k, then v = 1..0 at u = 0 of quad k + 1.
TEST(SmoothCorners, TrianglesThroughTheNurssStep) {
    // A quad and two triangles: the boundary polygon 0 1 2 3 4 (corners 0, 2, 4 of one face).
    const std::string text =
        "v 0 0 0\nv 1 0 0.1\nv 2 0.2 0\nv 1.1 1 0.3\nv 0 1.2 0\nv 1 0.5 0.2\n"
        "f 1 2 6 5\nf 2 3 6\nf 3 4 6\nf 4 5 6\n";  // a triangle's edges share one interval: 1 here
    far::ObjData obj = test::parseObjText(text);
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    far::LimitStencilFactory factory(mesh, edgeOnly());
    const std::vector<int> loop = {0, 1, 2, 3, 4};
    const int m = 5, W = 3;
    std::vector<double> pts, intervals;
    for (int i = 0; i < m; ++i) {
        pts.insert(pts.end(), obj.positions.begin() + 3 * loop[i], obj.positions.begin() + 3 * loop[i] + 3);
        intervals.push_back(edgeInterval(mesh, loop[i], loop[(i + 1) % m]));
    }
    const bspline_ref::Curve curve = bspline_ref::unwrapClosed(pts, m, 3, intervals, W);
    // Location faces: quad 0 is control face 0; triangles 1, 2, 3 give quads 1-3, 4-6, 7-9.
    std::vector<far::LimitLocation> at;
    std::vector<double> params;
    auto add = [&](int edge, double t, far::LimitLocation l) {
        const double k0 = curve.knots[edge + W + 1], k1 = curve.knots[edge + W + 2];
        at.push_back(l);
        params.push_back(k0 + t * (k1 - k0));
    };
    for (double t : {0.0, 0.3, 0.7}) {
        add(0, t, {0, t, 0.0});      // 0 -> 1: the quad's first edge
        add(4, t, {0, 0.0, 1 - t});  // 4 -> 0: the quad's last edge, reversed
    }
    // Triangle (1, 2, 5) is control face 1, quads 1..3 with corners 1, 2, 5: edge 1 -> 2.
    // Triangle (2, 3, 5): quads 4..6, edge 2 -> 3. Triangle (3, 4, 5): quads 7..9, edge 3 -> 4.
    for (int tri = 0; tri < 3; ++tri)
        for (double t : {0.0, 0.2, 0.5, 0.8}) {
            const int first = 1 + 3 * tri;
            if (t < 0.5) add(1 + tri, t, {first, 2 * t, 0.0});
            else add(1 + tri, t, {first + 1, 0.0, 2 - 2 * t});
        }
    const far::LimitPoints p = far::applyLimitTable(factory.create(at), obj.positions, 3);
    double worst = 0;
    for (size_t k = 0; k < at.size(); ++k) {
        const std::vector<double> x = bspline_ref::evaluate(curve, params[k]);
        for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(p.position[3 * k + d] - x[d]));
    }
    EXPECT_LT(worst, 1e-12);
}
