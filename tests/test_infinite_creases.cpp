// Infinitely sharp creases (far/internal/crease_slit.h, docs/scheme.md "Creases"): each side is an
// open boundary. The crease curve against an open cubic B-spline of the crease polygon written
// from the knot vector (tests/bspline_reference.h), C0 across it with a crease in the normals,
// OpenSubdiv's Catmull–Clark with the same tags on uniform intervals (a straight crease, a
// crossing and a T-junction), and refined levels read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "bspline_reference.h"
#include "crease_curve_check.h"
#include "examples/shape/catmark_samples.h"
#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far_test_support.h"
#include "mesh_generators.h"

using namespace hnuss;

namespace {

// A 6 x 6 grid folded along the column x = 3 (a roof), jittered, with crease tags of sharpness 10.
test::Grid roof(bool uniform) {
    test::Grid g = test::makeGrid(6);
    for (int j = 0; j <= 6; ++j)
        for (int i = 0; i <= 6; ++i) {
            double* p = &g.positions[3 * g.at(i, j)];
            p[2] = 0.6 * (3 - std::abs(i - 3)) + 0.05 * std::sin(1.7 * i + 2.3 * j);
        }
    if (!uniform)
        g.topology.intervals = {{g.at(0, 0), g.at(0, 1), 2.5, 0}, {g.at(0, 2), g.at(0, 3), 0.5, 0},
                                {g.at(0, 4), g.at(0, 5), 1.75, 0}, {g.at(2, 0), g.at(3, 0), 3.0, 0},
                                {g.at(3, 0), g.at(4, 0), 0.7, 0}};
    return g;
}

void addCrease(test::Grid& g, int i0, int j0, int i1, int j1) {
    const int steps = std::max(std::abs(i1 - i0), std::abs(j1 - j0));
    const int di = (i1 - i0) / steps, dj = (j1 - j0) / steps;
    for (int s = 0; s < steps; ++s)
        g.topology.creases.push_back({g.at(i0 + s * di, j0 + s * dj), g.at(i0 + (s + 1) * di, j0 + (s + 1) * dj), 10.0, 0});
}

far::LimitPoints sample(far::LimitStencilFactory& factory, const std::vector<double>& positions, int perSide) {
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < factory.numFaces(); ++f)
        for (int j = 0; j <= perSide; ++j)
            for (int i = 0; i <= perSide; ++i) at.push_back({f, double(i) / perSide, double(j) / perSide});
    return far::applyLimitTable(factory.create(at), positions, 3);
}

}  // namespace

// With uniform intervals the limit is OpenSubdiv's with the same crease tags on every face: a
// straight crease from boundary to boundary (its ends corners), two crossing (a corner of four
// sectors), a T-junction (its stem's end a corner of a two-face side: a cone point).
TEST(InfiniteCreases, UniformIntervalsGiveOpenSubdivsSurface) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "built without OpenSubdiv";
    for (int layout = 0; layout < 3; ++layout) {
        SCOPED_TRACE("layout " + std::to_string(layout));
        test::Grid g = roof(true);
        addCrease(g, 3, 0, 3, 6);
        if (layout == 1) addCrease(g, 0, 3, 6, 3);
        if (layout == 2) addCrease(g, 0, 2, 3, 2);
        test::CorpusMesh cm;
        cm.name = "roof";
        cm.topology = g.topology;
        cm.positions = g.positions;
        const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4);
        far::LimitStencilFactory factory(far::Mesh::fromDescriptor(g.topology));
        const far::LimitPoints ours = sample(factory, g.positions, 4);
        ASSERT_EQ(ours.position.size(), cc.points.position.size());
        double worst = 0, worstDu = 0;
        for (size_t k = 0; k < ours.position.size(); ++k) {
            worst = std::max(worst, std::abs(ours.position[k] - cc.points.position[k]));
            // Derivatives at the T-junction's cone point do not exist (0 here, OpenSubdiv's
            // approximation there): compared elsewhere.
            if (ours.du[k] != 0.0 || ours.dv[k] != 0.0 || layout != 2)
                worstDu = std::max({worstDu, std::abs(ours.du[k] - cc.points.du[k]), std::abs(ours.dv[k] - cc.points.dv[k])});
        }
        EXPECT_LT(worst, 1e-12);
        EXPECT_LT(worstDu, 1e-10);
        // Without the tags the roof is rounded off: the test can tell.
        far::TopologyDescriptor plain = g.topology;
        plain.creases.clear();
        far::LimitStencilFactory smooth(far::Mesh::fromDescriptor(plain));
        const far::LimitPoints round = sample(smooth, g.positions, 4);
        double moved = 0;
        for (size_t k = 0; k < round.position.size(); ++k) moved = std::max(moved, std::abs(round.position[k] - cc.points.position[k]));
        EXPECT_GT(moved, 1e-2);
    }
}

// Non-uniform intervals: the limit along the crease, from the faces on either side, is the open
// cubic B-spline of the crease polygon with its intervals (mirrored phantoms at its two corner
// ends, as at a boundary); the normals on the two sides differ (a crease, not a smooth surface).
TEST(InfiniteCreases, TheCreaseIsTheBSplineOfItsPolygonFromBothSides) {
    test::Grid g = roof(false);
    addCrease(g, 3, 0, 3, 6);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory factory(mesh);
    const test::CreaseAlongColumn c = test::checkCreaseAlongColumn(g, mesh, factory, 3);
    ASSERT_EQ(c.intervals.size(), 6u);
    EXPECT_NE(c.intervals[0], c.intervals[2]);  // non-uniform along the crease
    const double worst = c.worst, gap = c.gap, least = c.least;
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(gap, 1e-12);
    EXPECT_GT(least, 0.3);  // the roof's two slopes meet at an angle all along
}

// `hnuss refine` output of a level reads back as the same surface: the level is the slit mesh's,
// each side of the crease an open boundary (its corners keep their tags).
TEST(InfiniteCreases, RefinedLevelsReloadWithTheSameSurface) {
    test::Grid g = roof(false);
    addCrease(g, 3, 0, 3, 6);
    addCrease(g, 0, 2, 3, 2);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory original(mesh);
    const_cast<far::Refiner&>(original.refiner()).refineTo(2);
    const far::Refiner& r = original.refiner();
    const std::vector<double> points = far::refinePoints(r, 2, g.positions, 3);
    std::ostringstream out;
    far::writeObj(out, r.mesh(2), points, nullptr, far::BoundaryInterpolation::EdgeAndCorner, nullptr,
                  &r.vertexSharpness(2), &r.edgeSharpness(2));
    const far::ObjData back = test::parseObjText(out.str());
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    far::LimitStencilFactory again(reloaded);
    const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(2), g.positions, 3);
    int compared = 0;
    EXPECT_LT(test::reloadedCornerDistance(reloaded, again, points, atVertices, &compared), 1e-12);
    EXPECT_EQ(compared, reloaded.numFaces());
}

// Through an EP: a crease along two opposite spokes of a valence-6 EP splits it into two boundary
// EPs of three faces (docs/math.md §8), and the crease curve through it is still the B-spline of
// the crease polygon, from both sides.
TEST(InfiniteCreases, ThroughAnExtraordinaryVertex) {
    far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val6.obj");
    for (size_t v = 0; v < obj.positions.size() / 3; ++v)
        obj.positions[3 * v + 2] = 0.4 * std::abs(obj.positions[3 * v]  - 0.5) + 0.1 * obj.positions[3 * v + 1];
    const far::Mesh plain = far::Mesh::fromDescriptor(obj.topology);
    ASSERT_EQ(plain.valence(0), 6);
    // The crease polygon: from the boundary along spoke 3's line to the EP, on along spoke 0's.
    std::vector<int> polygon;
    for (int slot : {3, 0}) {
        std::vector<int> line{0};
        int e = plain.vertexEdge(0, slot), cur = 0;
        while (e >= 0) {
            const int w = plain.otherVertex(e, cur);
            line.push_back(w);
            e = plain.isBoundaryVertex(w) ? -1 : plain.continuationEdge(w, e);
            cur = w;
        }
        if (slot == 3) polygon.assign(line.rbegin(), line.rend());
        else polygon.insert(polygon.end(), line.begin() + 1, line.end());
    }
    ASSERT_GE(polygon.size(), 5u);
    for (size_t i = 0; i + 1 < polygon.size(); ++i) obj.topology.creases.push_back({polygon[i], polygon[i + 1], 10.0, 0});
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    far::LimitStencilFactory factory(mesh);
    std::vector<double> pts, intervals;
    for (int v : polygon) pts.insert(pts.end(), obj.positions.begin() + 3 * v, obj.positions.begin() + 3 * v + 3);
    for (size_t i = 0; i + 1 < polygon.size(); ++i)
        for (int k = 0; k < mesh.valence(polygon[i]); ++k)
            if (mesh.vertexNeighbor(polygon[i], k) == polygon[i + 1]) intervals.push_back(mesh.edgeInterval(mesh.vertexEdge(polygon[i], k)));
    const int m = static_cast<int>(polygon.size());
    const bspline_ref::Curve curve = bspline_ref::extendOpen(pts, m, 3, intervals);
    double worst = 0, gap = 0;
    for (int i = 0; i + 1 < m; ++i) {
        const int a = polygon[i], b = polygon[i + 1];
        for (double t : {0.0, 0.4, 0.75}) {
            // Both faces of the edge, each with the point a fraction t from a to b.
            const std::vector<far::LimitLocation> at = test::locationsOnEdge(mesh, a, b, t);
            ASSERT_EQ(at.size(), 2u);
            const far::LimitPoints p = far::applyLimitTable(factory.create(at), obj.positions, 3);
            const double k0 = curve.knots[i + 2], k1 = curve.knots[i + 3];
            const std::vector<double> x = bspline_ref::evaluate(curve, k0 + t * (k1 - k0));
            for (int d = 0; d < 3; ++d) {
                worst = std::max(worst, std::abs(p.position[d] - x[d]));
                gap = std::max(gap, std::abs(p.position[d] - p.position[3 + d]));
            }
        }
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(gap, 1e-12);
}

// A crease that turns at a vertex that is no corner leaves a side of one face there: its copy is a
// smooth corner (docs/math.md §9), through which the crease curve runs on. On a cube creased like
// OpenSubdiv's catmark_cube_creases2 (two opposite squares of edges and two edges joining them;
// the shape itself adds a semi-sharp crease at an EP) every corner is either such a turn at a
// valence-3 vertex (sides of 1 and 2 faces) or a corner of three crease edges, so no EP is left
// and with uniform intervals the surface is OpenSubdiv's.
TEST(InfiniteCreases, TurningCreasesOnACubeAreOpenSubdivs) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "built without OpenSubdiv";
    far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/cube.obj");
    for (size_t k = 0; k < obj.positions.size(); ++k) obj.positions[k] += 0.1 * std::sin(3.0 * k);
    const far::Mesh plain = far::Mesh::fromDescriptor(obj.topology);
    // Face 0's four edges, the opposite face's four, and two edges joining them.
    const int f0 = 0;
    int opposite = -1;
    for (int f = 0; f < plain.numFaces() && opposite < 0; ++f) {
        bool shares = false;
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) shares |= plain.faceVertex(f, a) == plain.faceVertex(f0, b);
        if (!shares) opposite = f;
    }
    ASSERT_GE(opposite, 0);
    for (int f : {f0, opposite})
        for (int k = 0; k < 4; ++k)
            obj.topology.creases.push_back({plain.faceVertex(f, k), plain.faceVertex(f, (k + 1) % 4), 10.0, 0});
    int joined = 0;
    for (int e = 0; e < plain.numEdges() && joined < 2; ++e) {
        const auto ends = plain.edgeVertices(e);
        bool in0 = false, inOpp = false;
        for (int k = 0; k < 4; ++k) {
            in0 |= plain.faceVertex(f0, k) == ends[0] || plain.faceVertex(f0, k) == ends[1];
            inOpp |= plain.faceVertex(opposite, k) == ends[0] || plain.faceVertex(opposite, k) == ends[1];
        }
        // An edge from face 0 to the opposite face, the two joined ones not sharing a vertex.
        if (in0 && inOpp && (joined == 0 || (ends[0] != obj.topology.creases.back().vertex0 &&
                                              ends[0] != obj.topology.creases.back().vertex1 &&
                                              ends[1] != obj.topology.creases.back().vertex0 &&
                                              ends[1] != obj.topology.creases.back().vertex1))) {
            obj.topology.creases.push_back({ends[0], ends[1], 10.0, 0});
            ++joined;
        }
    }
    ASSERT_EQ(joined, 2);
    test::CorpusMesh cm;
    cm.name = "creased cube";
    cm.topology = obj.topology;
    cm.positions = obj.positions;
    const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4);
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(obj.topology));
    const far::LimitPoints ours = sample(factory, obj.positions, 4);
    double worst = 0;
    for (size_t k = 0; k < ours.position.size(); ++k) worst = std::max(worst, std::abs(ours.position[k] - cc.points.position[k]));
    EXPECT_LT(worst, 1e-12);
}

// With non-uniform intervals: an L-shaped crease turning at a valence-4 vertex (sides of one and
// three faces: a smooth corner and a boundary EP) is still one B-spline of its polygon from both
// sides.
TEST(InfiniteCreases, ATurningCreaseIsTheBSplineOfItsPolygon) {
    test::Grid g = roof(false);
    addCrease(g, 3, 0, 3, 3);
    addCrease(g, 3, 3, 6, 3);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    std::vector<int> polygon;
    for (int j = 0; j <= 3; ++j) polygon.push_back(g.at(3, j));
    for (int i = 4; i <= 6; ++i) polygon.push_back(g.at(i, 3));
    std::vector<double> pts, intervals;
    for (int v : polygon) pts.insert(pts.end(), g.positions.begin() + 3 * v, g.positions.begin() + 3 * v + 3);
    for (size_t i = 0; i + 1 < polygon.size(); ++i)
        for (int k = 0; k < mesh.valence(polygon[i]); ++k)
            if (mesh.vertexNeighbor(polygon[i], k) == polygon[i + 1]) intervals.push_back(mesh.edgeInterval(mesh.vertexEdge(polygon[i], k)));
    const int m = static_cast<int>(polygon.size());
    ASSERT_EQ(intervals.size(), 6u);
    const bspline_ref::Curve curve = bspline_ref::extendOpen(pts, m, 3, intervals);
    far::LimitStencilFactory factory(mesh);
    double worst = 0, gap = 0;
    for (int i = 0; i + 1 < m; ++i) {
        const int a = polygon[i], b = polygon[i + 1];
        for (double t : {0.0, 0.3, 0.8}) {
            const std::vector<far::LimitLocation> at = test::locationsOnEdge(mesh, a, b, t);
            ASSERT_EQ(at.size(), 2u);
            const far::LimitPoints p = far::applyLimitTable(factory.create(at), g.positions, 3);
            const double k0 = curve.knots[i + 2], k1 = curve.knots[i + 3];
            const std::vector<double> x = bspline_ref::evaluate(curve, k0 + t * (k1 - k0));
            for (int d = 0; d < 3; ++d) {
                worst = std::max(worst, std::abs(p.position[d] - x[d]));
                gap = std::max(gap, std::abs(p.position[d] - p.position[3 + d]));
            }
        }
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(gap, 1e-12);
}
