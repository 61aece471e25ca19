// Corner tags (`t corner`, OpenSubdiv's vertex sharpness; far/internal/corner_rule.h): parsing and
// refusals, the rule read back from the refinement (the vertex point stays put for floor(s)
// levels and blends by the fraction at the next; every other point is the untagged refinement's;
// the sharpness decrements per level), the limit against OpenSubdiv's Catmull–Clark with the same
// vertex sharpness (uniform intervals: the same surface), and refined meshes that reload with the
// same surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "examples/shape/catmark_samples.h"
#include "far/error.h"
#include "far_test_support.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "mesh_generators.h"

using namespace hnuss;

namespace {

far::ObjData parse(const std::string& text) { return test::parseObjText(text); }
using test::errorOf;

using test::Grid;
Grid grid(int n) { return test::makeGrid(n); }

// The level-`level` vertex point of control vertex v (a mesh without EPs: the hybrid step is the
// identity, so vertex points chain through the origins).
int vertexPointOf(const far::Refiner& r, int v, int level) {
    for (int l = 1; l <= level; ++l) {
        const std::vector<far::ChildOrigin>& o = r.origins(l);
        int next = -1;
        for (size_t c = 0; c < o.size(); ++c)
            if (o[c].kind == far::ChildKind::Vertex && o[c].index == v) next = static_cast<int>(c);
        v = next;
    }
    return v;
}

}  // namespace

TEST(Corners, TagsParseWithOpenSubdivsCounts) {
    const std::string mesh = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    const far::ObjData one = parse(mesh + "t corner 1/1/0 2 0.5\nt corner 2/1/0 0 1 3\nt corner 2/2/0 3 1 1.5 2.5\n");
    ASSERT_EQ(one.topology.corners.size(), 5u);
    EXPECT_EQ(one.topology.corners[0].vertex, 2);
    EXPECT_EQ(one.topology.corners[0].sharpness, 0.5);
    EXPECT_EQ(one.topology.corners[2].sharpness, 3.0);
    EXPECT_EQ(one.topology.corners[3].vertex, 3);
    EXPECT_EQ(one.topology.corners[4].sharpness, 2.5);
    EXPECT_EQ(one.topology.corners[4].sourceLine, 8);
    // The last tag of a vertex wins (vertex 1: 3, then 2.5).
    EXPECT_EQ(far::Mesh::fromDescriptor(one.topology).vertexSharpness(1), 2.5);
    EXPECT_NE(errorOf([&] { parse(mesh + "t corner 2/3/0 0 1 1 2 3\n"); }).find("must be N/1/0 or N/N/0"), std::string::npos);
    EXPECT_NE(errorOf([&] { parse(mesh + "t corner 2/1/0 0 1\n"); }).find("test.obj:6: corner tag has 2 values after 2/1/0 (expected 3)"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { parse(mesh + "t corner 1/1/0 0 -1\n"); }).find("negative sharpness"), std::string::npos);
    EXPECT_NE(errorOf([&] { far::Mesh::fromDescriptor(parse(mesh + "t corner 1/1/0 4 1\n").topology); })
                  .find("test.obj:6: corner tag names vertex 4, but the mesh has 4 vertices"),
              std::string::npos);
}

TEST(Corners, WhatHasNoRuleYetIsRefusedNamingTheVertex) {
    const far::ObjData square = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val5.obj");
    auto refuse = [&](int vertex, double s) {
        far::TopologyDescriptor t = square.topology;
        t.corners = {{vertex, s, 0}};
        return errorOf([&] { far::Refiner r(far::Mesh::fromDescriptor(t)); r.refineTo(1); });
    };
    EXPECT_NE(refuse(0, 1.0).find("corner tag on vertex 0 (sharpness 1): sharpness at an extraordinary vertex (5 faces)"),
              std::string::npos);
    // Vertex 1 is on spoke 0 of the EP: the first level splits it.
    EXPECT_NE(refuse(1, 1.0).find("corner tag on vertex 1: the vertex lies on a parametric line"), std::string::npos)
        << refuse(1, 1.0);
    Grid g = grid(4);
    // A corner of one face in edge-only mode: 10 makes it the corner it is in edge-and-corner
    // (finite sharpness there: tests/test_smooth_corners.cpp).
    far::RefineOptions edgeOnly;
    edgeOnly.boundaryInterpolation = far::BoundaryInterpolation::EdgeOnly;
    g.topology.corners = {{g.at(0, 0), 10, 0}, {g.at(4, 0), 10, 0}, {g.at(4, 4), 10, 0}, {g.at(0, 4), 10, 0}};
    far::Refiner tagged(far::Mesh::fromDescriptor(g.topology), edgeOnly), plain(far::Mesh::fromDescriptor(grid(4).topology));
    tagged.refineTo(2);
    plain.refineTo(2);
    EXPECT_EQ(tagged.factorizedTable(2).weights, plain.factorizedTable(2).weights);
    EXPECT_EQ(tagged.vertexSharpness(2)[vertexPointOf(tagged, g.at(4, 4), 2)], 10.0);  // infinite stays
}

// The rule, read from the refined points of a grid with non-uniform intervals: an interior vertex
// of sharpness 2.5 and a boundary vertex (two faces) of 0.5.
TEST(Corners, TheVertexPointStaysForFloorSLevelsAndBlendsByTheFraction) {
    Grid g = grid(6);
    g.topology.intervals = {{g.at(0, 0), g.at(1, 0), 2.0, 0}, {g.at(0, 2), g.at(0, 3), 0.5, 0}, {g.at(3, 4), g.at(4, 4), 3.0, 0}};
    const far::Mesh plainMesh = far::Mesh::fromDescriptor(g.topology);
    const int inner = g.at(3, 3), edge = g.at(0, 2);
    g.topology.corners = {{inner, 2.5, 0}, {edge, 0.5, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::Refiner r(mesh), plain(plainMesh);
    r.refineTo(3);
    plain.refineTo(3);
    std::vector<std::vector<double>> p(4), q(4);
    for (int l = 0; l <= 3; ++l) {
        p[l] = far::refinePoints(r, l, g.positions, 3);
        q[l] = far::refinePoints(plain, l, g.positions, 3);
    }
    auto point = [](const std::vector<double>& x, int v) { return std::vector<double>(x.begin() + 3 * v, x.begin() + 3 * v + 3); };
    // Levels 1 and 2: the inner vertex's point stays exactly.
    for (int l : {1, 2}) EXPECT_EQ(point(p[l], vertexPointOf(r, inner, l)), point(g.positions, inner)) << "level " << l;
    // Level 3: half the point, half the smooth rule applied to level 2 (a refiner of level 2's
    // mesh without tags gives the smooth rule).
    far::Refiner smooth(r.mesh(2));
    smooth.refineTo(1);
    const std::vector<double> s3 = far::refinePoints(smooth, 1, p[2], 3);
    const int c2 = vertexPointOf(r, inner, 2), c3 = vertexPointOf(r, inner, 3);
    int smoothChild = -1;
    for (size_t c = 0; c < smooth.origins(1).size(); ++c)
        if (smooth.origins(1)[c].kind == far::ChildKind::Vertex && smooth.origins(1)[c].index == c2) smoothChild = static_cast<int>(c);
    ASSERT_GE(smoothChild, 0);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(p[3][3 * c3 + d], 0.5 * p[2][3 * c2 + d] + 0.5 * s3[3 * smoothChild + d], 1e-14);
    // The boundary vertex at level 1: half its point, half the untagged refinement's.
    const int e1 = vertexPointOf(r, edge, 1);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(p[1][3 * e1 + d], 0.5 * g.positions[3 * edge + d] + 0.5 * q[1][3 * e1 + d], 1e-15);
    // Every edge and face point of level 1 is the untagged one; the sharpness decrements.
    const std::vector<far::ChildOrigin>& o = r.origins(1);
    for (size_t c = 0; c < o.size(); ++c) {
        if (o[c].kind == far::ChildKind::Vertex) continue;
        for (int d = 0; d < 3; ++d) EXPECT_EQ(p[1][3 * c + d], q[1][3 * c + d]) << "level-1 vertex " << c;
    }
    EXPECT_EQ(r.vertexSharpness(1)[vertexPointOf(r, inner, 1)], 1.5);
    EXPECT_EQ(r.vertexSharpness(1)[e1], 0.0);
    EXPECT_EQ(r.vertexSharpness(2)[c2], 0.5);
    EXPECT_TRUE(r.vertexSharpness(3).empty());
}

// With uniform intervals the scheme is Catmull–Clark at regular vertices, and OpenSubdiv's corner
// rule is this one: the limits agree to round-off everywhere (sharpness values exact in float, as
// OpenSubdiv stores them), and differ from the untagged surface (the comparison sees the tags).
TEST(Corners, TheLimitIsOpenSubdivsWithTheSameVertexSharpness) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "this build has no OpenSubdiv";
    Grid g = grid(6);
    g.topology.corners = {{g.at(3, 3), 2.25, 0}, {g.at(1, 4), 0.5, 0}, {g.at(2, 1), 1.0, 0},
                          {g.at(0, 3), 1.75, 0}, {g.at(6, 6), 0.5, 0}};
    test::CorpusMesh cm;
    cm.name = "grid with corners";
    cm.topology = g.topology;
    cm.positions = g.positions;
    const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4);
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(g.topology));
    far::TopologyDescriptor untagged = g.topology;
    untagged.corners.clear();
    far::LimitStencilFactory plain(far::Mesh::fromDescriptor(untagged));
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < 36; ++f)
        for (int j = 0; j <= 4; ++j)
            for (int i = 0; i <= 4; ++i) at.push_back({f, i / 4.0, j / 4.0});
    const far::LimitPoints ours = far::applyLimitTable(factory.create(at), g.positions, 3);
    const far::LimitPoints smooth = far::applyLimitTable(plain.create(at), g.positions, 3);
    ASSERT_EQ(ours.position.size(), cc.points.position.size());
    double worst = 0, worstDu = 0, changed = 0;
    for (size_t k = 0; k < ours.position.size(); ++k) {
        worst = std::max(worst, std::abs(ours.position[k] - cc.points.position[k]));
        worstDu = std::max(worstDu, std::abs(ours.du[k] - cc.points.du[k]));
        changed = std::max(changed, std::abs(smooth.position[k] - cc.points.position[k]));
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(worstDu, 1e-11);
    EXPECT_GT(changed, 1e-3);
}

// `hnuss refine` writes the level's decremented sharpness as corner tags: the reloaded level has
// the same limit at every vertex of every face.
TEST(Corners, RefinedMeshesReloadWithTheSameSurface) {
    Grid g = grid(5);
    g.topology.intervals = {{g.at(0, 0), g.at(1, 0), 2.0, 0}, {g.at(0, 1), g.at(0, 2), 0.5, 0}};
    g.topology.corners = {{g.at(2, 2), 2.5, 0}, {g.at(0, 3), 1.25, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory original(mesh);
    const_cast<far::Refiner&>(original.refiner()).refineTo(1);
    const far::Refiner& r = original.refiner();
    const std::vector<double> points = far::refinePoints(r, 1, g.positions, 3);
    std::ostringstream out;
    far::writeObj(out, r.mesh(1), points, nullptr, far::BoundaryInterpolation::EdgeAndCorner, nullptr,
                  &r.vertexSharpness(1));
    const far::ObjData back = parse(out.str());
    ASSERT_EQ(back.topology.corners.size(), 2u);  // 1.5 and 0.25
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    EXPECT_EQ(reloaded.vertexSharpness(vertexPointOf(r, g.at(2, 2), 1)), 1.5);
    EXPECT_EQ(reloaded.vertexSharpness(vertexPointOf(r, g.at(0, 3), 1)), 0.25);
    far::LimitStencilFactory again(reloaded);
    const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(1), g.positions, 3);
    EXPECT_LT(test::reloadedCornerDistance(reloaded, again, points, atVertices), 1e-12);
}
namespace {

// The limit on every control face of `g` (lifted at vertex `lifted`) sampled 5 x 5, against
// OpenSubdiv's with the same corner tags (uniform intervals).
struct ConeComparison {
    double position = 0, derivative = 0;  // largest differences, derivatives away from `cone`
};
ConeComparison compareWithCatmark(const Grid& g, const std::vector<double>& positions, int cone) {
    test::CorpusMesh cm;
    cm.name = "grid with a cone point";
    cm.topology = g.topology;
    cm.positions = positions;
    const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory factory(mesh);
    std::vector<far::LimitLocation> at;
    std::vector<char> atCone;
    const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int j = 0; j <= 4; ++j)
            for (int i = 0; i <= 4; ++i) {
                at.push_back({f, i / 4.0, j / 4.0});
                bool here = false;
                for (int k = 0; k < 4; ++k) here |= mesh.faceVertex(f, k) == cone && cu[k] == i / 4.0 && cv[k] == j / 4.0;
                atCone.push_back(here);
            }
    const far::LimitPoints ours = far::applyLimitTable(factory.create(at), positions, 3);
    ConeComparison c;
    for (size_t s = 0; s < at.size(); ++s)
        for (int d = 0; d < 3; ++d) {
            const size_t k = 3 * s + d;
            c.position = std::max(c.position, std::abs(ours.position[k] - cc.points.position[k]));
            if (atCone[s]) {
                // No derivatives at the cone point: zero, and the point is the vertex itself.
                EXPECT_EQ(ours.du[k], 0.0);
                EXPECT_EQ(ours.dv[k], 0.0);
                EXPECT_EQ(ours.position[k], positions[3 * cone + d]);
                continue;
            }
            c.derivative = std::max({c.derivative, std::abs(ours.du[k] - cc.points.du[k]), std::abs(ours.dv[k] - cc.points.dv[k])});
        }
    return c;
}

// |du| + |dv| at distance r from the corner of a face at vertex v.
double derivativeNear(far::LimitStencilFactory& factory, const far::Mesh& mesh, const std::vector<double>& positions,
                      int v, double r) {
    const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k)
            if (mesh.faceVertex(f, k) == v) {
                const double u = cu[k] + (cu[k] ? -r : r), w = cv[k] + (cv[k] ? -r : r);
                const far::LimitPoints p = far::applyLimitTable(factory.create({{f, u, w}}), positions, 3);
                return std::hypot(p.du[0], p.du[1], p.du[2]) + std::hypot(p.dv[0], p.dv[1], p.dv[2]);
            }
    return 0;
}

}  // namespace

// An infinitely sharp corner at a regular vertex (inside, or two faces on the boundary) is a cone
// point: interpolated, with no derivatives there (they grow without bound towards it:
// docs/math.md §10). With uniform intervals the limit is OpenSubdiv's on every face.
TEST(Corners, InfinitelySharpCornersAtRegularVerticesAreConePoints) {
    for (bool boundary : {false, true}) {
        SCOPED_TRACE(boundary ? "on the boundary" : "inside");
        Grid g = grid(6);
        const int v = boundary ? g.at(3, 0) : g.at(3, 3);
        g.topology.corners = {{v, 10, 0}};
        std::vector<double> positions = g.positions;
        positions[3 * v + 2] += 0.8;
        const ConeComparison c = compareWithCatmark(g, positions, v);
        EXPECT_LT(c.position, 1e-12);
        EXPECT_LT(c.derivative, 1e-10);
        // Towards the point the derivatives grow: like r^-0.39 inside (the subdominant eigenvalue
        // (3 + sqrt 5) / 8 > 1/2), like log(1/r) across the boundary (1/2 is defective there).
        const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
        far::LimitStencilFactory factory(mesh);
        const double near4 = derivativeNear(factory, mesh, positions, v, 1e-4),
                     near8 = derivativeNear(factory, mesh, positions, v, 1e-8);
        EXPECT_GT(near8, near4 * (boundary ? 1.3 : 20.0));
    }
}

// With non-uniform intervals: the point is interpolated, neighbouring faces meet, and the
// derivative stencils near it are the derivatives of the position stencils.
namespace {

// Around held vertex v of `mesh` (lifted in `positions`): how far the limit at v is from it, how
// far apart the two faces at each of v's edges are along it (at 1e-6, 0.01, 0.3 from v), and how
// far derivative stencils beside v are from central differences of position stencils.
struct HeldVertexCheck {
    double interpolated = 0, gap = 0, worst = 0;
};
HeldVertexCheck checkHeldVertex(const far::Mesh& mesh, const std::vector<double>& positions, int v) {
    far::LimitStencilFactory factory(mesh);
    HeldVertexCheck c;
    const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            if (mesh.faceVertex(f, k) != v) continue;
            // Along the face's two edges at v, from both sides; and v itself.
            const far::LimitPoints p = far::applyLimitTable(factory.create({{f, cu[k], cv[k]}}), positions, 3);
            for (int d = 0; d < 3; ++d) c.interpolated = std::max(c.interpolated, std::abs(p.position[d] - positions[3 * v + d]));
            for (int side : {0, 3}) {
                const int h = mesh.faceOffset(f) + (k + side) % 4;
                const int a = mesh.heVertex(h), b = mesh.heTip(h);
                for (double s : {1e-6, 0.01, 0.3}) {
                    const std::vector<far::LimitLocation> both = test::locationsOnEdge(mesh, a, b, a == v ? s : 1 - s);
                    EXPECT_EQ(both.size(), 2u);
                    if (both.size() != 2) continue;
                    const far::LimitPoints q = far::applyLimitTable(factory.create(both), positions, 3);
                    for (int d = 0; d < 3; ++d) c.gap = std::max(c.gap, std::abs(q.position[d] - q.position[3 + d]));
                }
            }
            const double h = 1e-7, u = cu[k] + (cu[k] ? -0.01 : 0.01), w = cv[k] + (cv[k] ? -0.02 : 0.02);
            const far::LimitPoints q = far::applyLimitTable(
                factory.create({{f, u, w}, {f, u + h, w}, {f, u - h, w}, {f, u, w + h}, {f, u, w - h}}), positions, 3);
            for (int d = 0; d < 3; ++d) {
                c.worst = std::max(c.worst, std::abs(q.du[d] - (q.position[3 + d] - q.position[6 + d]) / (2 * h)));
                c.worst = std::max(c.worst, std::abs(q.dv[d] - (q.position[9 + d] - q.position[12 + d]) / (2 * h)));
            }
        }
    return c;
}

}  // namespace

TEST(Corners, ConePointsWithNonUniformIntervals) {
    Grid g = grid(6);
    g.topology.intervals = {{g.at(2, 0), g.at(3, 0), 2.5, 0}, {g.at(0, 3), g.at(0, 4), 0.4, 0}};
    const int v = g.at(3, 3);
    g.topology.corners = {{v, 10, 0}};
    std::vector<double> positions = g.positions;
    positions[3 * v + 2] += 0.8;
    const HeldVertexCheck c = checkHeldVertex(far::Mesh::fromDescriptor(g.topology), positions, v);
    EXPECT_EQ(c.interpolated, 0.0);
    EXPECT_LT(c.gap, 1e-12);
    EXPECT_LT(c.worst, 1e-5);
}

// A held vertex on an EP's parametric line: the first level makes two copies of it across the
// zero strip it inserts there, and both stay at the vertex at every level (corner_rule.h
// hybridSharpness); the limit's local scheme serves the two together (docs/math.md §10).
TEST(Corners, HeldVerticesOnAnEPsLineStayPutOnBothSides) {
    far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val5_nonuniform.obj");
    const int v = 1;  // on spoke 0 of the EP (vertex 0)
    obj.topology.corners = {{v, 10, 0}};
    std::vector<double> positions = obj.positions;
    positions[3 * v + 2] += 0.6;
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    far::Refiner r(mesh);
    r.refineTo(3);
    for (int level = 1; level <= 3; ++level) {
        const std::vector<double> x = far::refinePoints(r, level, positions, 3);
        int copies = 0;
        for (size_t i = 0; i < x.size() / 3; ++i)
            copies += x[3 * i] == positions[3 * v] && x[3 * i + 1] == positions[3 * v + 1] && x[3 * i + 2] == positions[3 * v + 2];
        EXPECT_EQ(copies, 2) << "level " << level;
    }
    const HeldVertexCheck c = checkHeldVertex(mesh, positions, v);
    std::printf("[ corners  ] held vertex on an EP's line: interpolated to %.1e, faces meet to %.1e, derivatives %.1e "
                "from central differences\n", c.interpolated, c.gap, c.worst);
    EXPECT_EQ(c.interpolated, 0.0);
    EXPECT_LT(c.gap, 1e-12);
    EXPECT_LT(c.worst, 1e-5);
}

namespace {

double angleBetween(const double* a, const double* b) {
    const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return std::acos(std::max(-1.0, std::min(1.0, d / (std::hypot(a[0], a[1], a[2]) * std::hypot(b[0], b[1], b[2])))));
}

}  // namespace

// An infinitely sharp corner at an EP, inside (valence 5, non-uniform intervals) and on the
// boundary (a half fan of 4 faces): the first level puts every corner of its zero polygon at the
// vertex, and the zero-face rule keeps them there, so every level holds the vertex and the limit
// interpolates it; each face at it has its own normal there (a corner, not a smooth point), and
// the derivatives vanish towards it (docs/math.md §10). Measured |du| + |dv| at r = 1e-2, 1e-4,
// 1e-6: 0.049, 4.9e-4, 4.9e-6 inside; 0.69, 0.28, 0.12 on the boundary.
TEST(Corners, InfinitelySharpExtraordinaryVerticesAreHeldCorners) {
    for (bool boundary : {false, true}) {
        SCOPED_TRACE(boundary ? "boundary EP" : "interior EP");
        far::TopologyDescriptor t;
        std::vector<double> positions;
        if (boundary) {
            const test::Fan fan = test::makeHalfFan(4, 0.0, 3.0, 2);
            t = fan.topology;
            positions = fan.positions;
        } else {
            const far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val5_nonuniform.obj");
            t = obj.topology;
            positions = obj.positions;
        }
        const int v = 0;  // the EP in both
        positions[3 * v + 2] += 0.5;
        t.corners = {{v, 10, 0}};
        const far::Mesh mesh = far::Mesh::fromDescriptor(t);
        far::Refiner r(mesh);
        r.refineTo(3);
        // Every point of every level that descends from the EP alone is the EP.
        for (int level = 1; level <= 3; ++level) {
            const std::vector<double> x = far::refinePoints(r, level, positions, 3);
            const far::Mesh& m = r.mesh(level);
            int ngon = -1;
            for (int f = 0; f < m.numFaces(); ++f)
                if (m.edgeInterval(m.faceEdge(f, 0)) == 0.0 && m.edgeInterval(m.faceEdge(f, 1)) == 0.0 &&
                    (m.faceSize(f) != 4 || boundary))
                    ngon = f;
            ASSERT_GE(ngon, 0);
            for (int k = 0; k < m.faceSize(ngon); ++k)
                for (int d = 0; d < 3; ++d)
                    EXPECT_NEAR(x[3 * m.faceVertex(ngon, k) + d], positions[3 * v + d], 1e-14) << "level " << level;
        }
        far::LimitStencilFactory factory(mesh);
        const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
        std::vector<std::vector<double>> normals;
        double gap = 0;
        for (int f = 0; f < mesh.numFaces(); ++f)
            for (int k = 0; k < 4; ++k) {
                if (mesh.faceVertex(f, k) != v) continue;
                auto at = [&](double s) {
                    return far::LimitLocation{f, cu[k] + (cu[k] ? -s : s), cv[k] + (cv[k] ? -s : s)};
                };
                const far::LimitPoints p = far::applyLimitTable(factory.create({at(0), at(1e-4), at(1e-6)}), positions, 3);
                // Second derivatives: none at the point (0: its stand-in there was rounding amplified
                // by 4^60, with weights summing to 256), translation-invariant beside it.
                far::LimitOptions second;
                second.secondDerivatives = true;
                const far::LimitStencilTable<double> t2 = factory.create({at(0), at(1e-4)}, second);
                for (int64_t j = 0; j < t2.sizes[0]; ++j) {
                    EXPECT_EQ(t2.duuWeights[t2.offsets[0] + j], 0.0);
                    EXPECT_EQ(t2.dvvWeights[t2.offsets[0] + j], 0.0);
                }
                double sum = 0, size = 0;
                for (int64_t j = t2.offsets[1]; j < t2.offsets[1] + t2.sizes[1]; ++j)
                    sum += t2.duuWeights[j], size += std::abs(t2.duuWeights[j]);
                EXPECT_LT(std::abs(sum), 1e-9 * size);
                for (int d = 0; d < 3; ++d) {
                    EXPECT_NEAR(p.position[d], positions[3 * v + d], 1e-14);  // interpolated
                    EXPECT_NEAR(p.du[d], 0.0, 1e-12);
                    EXPECT_NEAR(p.dv[d], 0.0, 1e-12);
                    gap = std::max(gap, std::abs(p.position[6 + d] - positions[3 * v + d]));
                }
                // The derivatives vanish towards the point (like r inside; slowly on the boundary,
                // where the scheme's next eigenvalue is just below 1/2); the normal converges
                // within the face.
                const double du4 = std::hypot(p.du[3], p.du[4], p.du[5]), du6 = std::hypot(p.du[6], p.du[7], p.du[8]);
                EXPECT_LT(du6, du4);
                if (!boundary) {
                    EXPECT_LT(du6, 1e-4);
                }
                double n4[3], n6[3];
                for (int q = 0; q < 2; ++q) {
                    const double* a = &p.du[3 * (1 + q)];
                    const double* b = &p.dv[3 * (1 + q)];
                    double* n = q == 0 ? n4 : n6;
                    n[0] = a[1] * b[2] - a[2] * b[1];
                    n[1] = a[2] * b[0] - a[0] * b[2];
                    n[2] = a[0] * b[1] - a[1] * b[0];
                }
                EXPECT_LT(angleBetween(n4, n6), 1e-2);
                normals.push_back({n6[0], n6[1], n6[2]});
            }
        EXPECT_LT(gap, 1e-5);
        double widest = 0;
        for (const auto& a : normals)
            for (const auto& b : normals) widest = std::max(widest, angleBetween(a.data(), b.data()));
        EXPECT_GT(widest, 0.3);  // the faces meet at a corner
    }
}
