// Semi-sharp crease tags (`t crease`, OpenSubdiv's edge sharpness; far/internal/crease_rule.h):
// parsing and refusals; the sharp edge point read back from the refinement against the 1D knot
// insertion written out here; the limit against OpenSubdiv's Catmull–Clark with the same creases
// (uniform intervals: the same surface) for straight, turning, dart, boundary-reaching and crossing
// creases, with and without corners; the surface tends to the untagged one as s -> 0 and moves
// away as s grows; refined meshes reload with the same surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "examples/shape/catmark_samples.h"
#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far_test_support.h"
#include "mesh_generators.h"

using namespace hnuss;
using test::errorOf;
using test::Grid;

namespace {

// Limit positions and du of the whole grid at 5 x 5 samples per face.
far::LimitPoints limitOf(const far::TopologyDescriptor& t, const std::vector<double>& positions, int faces) {
    far::LimitStencilFactory f(far::Mesh::fromDescriptor(t));
    std::vector<far::LimitLocation> at;
    for (int face = 0; face < faces; ++face)
        for (int j = 0; j <= 4; ++j)
            for (int i = 0; i <= 4; ++i) at.push_back({face, i / 4.0, j / 4.0});
    return far::applyLimitTable(f.create(at), positions, 3);
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    return worst;
}

// A 7 x 7 grid with a straight crease (row j = 3 from i = 1 to 5), a turning one, a dart, one
// reaching the boundary and a corner tag where two meet. Sharpness values exact in float.
Grid creasedGrid(double s) {
    Grid g = test::makeGrid(7);
    auto chain = [&](std::vector<std::pair<int, int>> at, double sharpness) {
        for (size_t k = 0; k + 1 < at.size(); ++k)
            g.topology.creases.push_back(
                {g.at(at[k].first, at[k].second), g.at(at[k + 1].first, at[k + 1].second), sharpness, 0});
    };
    chain({{1, 3}, {2, 3}, {3, 3}, {4, 3}, {5, 3}}, 2.5 * s);  // straight, ends in darts
    chain({{2, 5}, {3, 5}, {3, 6}, {3, 7}}, 1.25 * s);         // turns, reaches the boundary
    chain({{5, 5}, {6, 5}}, 0.75 * s);                          // a dart of one edge
    chain({{3, 1}, {3, 2}, {3, 3}}, 1.5 * s);                   // meets the straight one at (3, 3)
    return g;
}

}  // namespace

TEST(Creases, TagsParseWithOpenSubdivsCounts) {
    const std::string mesh = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    const far::ObjData d = test::parseObjText(mesh + "t crease 3/1/0 0 1 2 2.5\nt crease 3/2/0 2 3 0 1 0.5\n");
    ASSERT_EQ(d.topology.creases.size(), 4u);
    EXPECT_EQ(d.topology.creases[1].vertex0, 1);
    EXPECT_EQ(d.topology.creases[1].vertex1, 2);
    EXPECT_EQ(d.topology.creases[1].sharpness, 2.5);
    EXPECT_EQ(d.topology.creases[3].sharpness, 0.5);
    EXPECT_NE(errorOf([&] { test::parseObjText(mesh + "t crease 1/1/0 0 1\n"); }).find("must be N/1/0 or N/(N-1)/0"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { test::parseObjText(mesh + "t crease 2/1/0 0 1 -1\n"); }).find("negative sharpness"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { far::Mesh::fromDescriptor(test::parseObjText(mesh + "t crease 2/1/0 0 2 1\n").topology); })
                  .find("test.obj:6: crease tag on edge 0-2: these vertices share no edge"),
              std::string::npos);
}

TEST(Creases, WhatHasNoRuleYetIsRefusedNamingTheEdge) {
    Grid g = test::makeGrid(4);
    // An infinitely sharp crease that ends inside (a dart).
    g.topology.creases = {{g.at(1, 2), g.at(2, 2), 10.0, 0}};
    std::string e = errorOf([&] { far::Refiner r(far::Mesh::fromDescriptor(g.topology)); });
    EXPECT_NE(e.find("crease tag on edge "), std::string::npos) << e;
    EXPECT_NE(e.find("(sharpness 10): its vertex " + std::to_string(g.at(1, 2)) + " ends the crease inside the surface (a dart)"),
              std::string::npos) << e;
    const far::ObjData square = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val5.obj");
    far::TopologyDescriptor t = square.topology;
    t.creases = {{0, 1, 1.0, 0}};
    EXPECT_NE(errorOf([&] { far::Refiner r(far::Mesh::fromDescriptor(t)); }).find("its end vertex 0 is extraordinary"),
              std::string::npos);
}

// The sharp edge point at level 1 is the 1D knot insertion along the crease polygon, with the
// crease's own intervals (computed here from the formula, Sederberg's edge rule).
TEST(Creases, TheSharpEdgePointIsKnotInsertionAlongTheCrease) {
    Grid g = test::makeGrid(6);
    g.topology.intervals = {{g.at(1, 0), g.at(2, 0), 0.5, 0}, {g.at(0, 0), g.at(0, 1), 2.0, 0},
                            {g.at(2, 0), g.at(3, 0), 3.0, 0}};
    const int a = g.at(2, 3), b = g.at(3, 3), c = g.at(1, 3), d = g.at(4, 3);
    g.topology.creases = {{c, a, 1.0, 0}, {a, b, 2.0, 0}, {b, d, 1.0, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::Refiner r(mesh);
    r.refineTo(1);
    const std::vector<double> p1 = far::refinePoints(r, 1, g.positions, 3);
    const double dL = 0.5, dm = 3.0, dR = 1.0;  // intervals of c-a, a-b, b-d (their column strips)
    int edgeChild = -1;
    for (size_t x = 0; x < r.origins(1).size(); ++x)
        if (r.origins(1)[x].kind == far::ChildKind::Edge) {
            const auto ends = mesh.edgeVertices(r.origins(1)[x].index);
            if ((ends[0] == a && ends[1] == b) || (ends[0] == b && ends[1] == a)) edgeChild = static_cast<int>(x);
        }
    ASSERT_GE(edgeChild, 0);
    for (int k = 0; k < 3; ++k) {
        const double want = ((dm + 2 * dR) * g.positions[3 * a + k] + (dm + 2 * dL) * g.positions[3 * b + k]) /
                            (2 * (dL + dm + dR));
        EXPECT_NEAR(p1[3 * edgeChild + k], want, 1e-15);
    }
    EXPECT_EQ(mesh.edgeInterval(mesh.faceEdge(1, 0)), 0.5);  // the strips are as intended
    EXPECT_EQ(mesh.edgeInterval(mesh.faceEdge(2, 0)), 3.0);
}

// With uniform intervals HNUSS is Catmull–Clark at regular vertices, and the sharp rules are its
// crease rules: the limits agree to round-off on every face; they differ from the untagged
// surface (the comparison sees the tags); as s -> 0 the surface tends to the untagged one.
TEST(Creases, TheLimitIsOpenSubdivsWithTheSameCreases) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "this build has no OpenSubdiv";
    double previousChange = -1;
    for (double s : {1.0, 0.5, 0.125}) {  // every sharpness exact in float
        SCOPED_TRACE("sharpness scale " + std::to_string(s));
        Grid g = creasedGrid(s);
        if (s == 1.0) g.topology.corners = {{g.at(5, 5), 1.5, 0}};
        test::CorpusMesh cm;
        cm.name = "creased grid";
        cm.topology = g.topology;
        cm.positions = g.positions;
        const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4);
        const far::LimitPoints ours = limitOf(g.topology, g.positions, 49);
        far::TopologyDescriptor plain = g.topology;
        plain.creases.clear();
        plain.corners.clear();
        const far::LimitPoints smooth = limitOf(plain, g.positions, 49);
        // At 0.125 a vertex blends by the mean of three sharpnesses (0.8125 / 3), which Sdc computes
        // in float: 3e-11 there; every other weight is exact in both.
        const double tol = s == 0.125 ? 1e-10 : 1e-12;
        EXPECT_LT(maxDifference(ours.position, cc.points.position), tol);
        EXPECT_LT(maxDifference(ours.du, cc.points.du), 10 * tol);
        const double change = maxDifference(ours.position, smooth.position);
        std::printf("[ creases  ] sharpness x %.2f: distance to OpenSubdiv %.2e, to the untagged surface %.3e\n", s,
                    maxDifference(ours.position, cc.points.position), change);
        EXPECT_GT(change, 1e-5);
        if (previousChange >= 0) {
            EXPECT_LT(change, previousChange);
        }
        previousChange = change;
    }
}

// `hnuss refine` writes the level's crease sharpness (decremented): the reloaded level has the same
// limit at every vertex of every face.
TEST(Creases, RefinedMeshesReloadWithTheSameSurface) {
    Grid g = creasedGrid(1.0);
    g.topology.intervals = {{g.at(0, 0), g.at(1, 0), 2.0, 0}, {g.at(0, 1), g.at(0, 2), 0.5, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory original(mesh);
    const_cast<far::Refiner&>(original.refiner()).refineTo(1);
    const far::Refiner& r = original.refiner();
    const std::vector<double> points = far::refinePoints(r, 1, g.positions, 3);
    std::ostringstream out;
    far::writeObj(out, r.mesh(1), points, nullptr, std::nullopt, nullptr, nullptr, &r.edgeSharpness(1));
    const far::ObjData back = test::parseObjText(out.str());
    EXPECT_FALSE(back.topology.creases.empty());
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    far::LimitStencilFactory again(reloaded);
    const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(1), g.positions, 3);
    EXPECT_LT(test::reloadedCornerDistance(reloaded, again, points, atVertices), 1e-12);
}
