// Corner and crease tags on a mesh with non-quad faces (docs/scheme.md "Non-quad faces"): the NURSS
// step applies them as a split does, and HNUSS goes on from level 1 with what is left. With uniform
// intervals the NURSS step is Catmull–Clark's level 1, so OpenSubdiv with the same tags is an
// independent reference for it; an infinitely sharp crease's curve against the open cubic B-spline
// of its polygon written from the knot vector (tests/bspline_reference.h); level 1 written out
// reloads as the same surface; what is left at an EP is refused naming the control's vertex.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "crease_curve_check.h"
#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far_test_support.h"
#include "mesh_generators.h"
#include "opensubdiv_level1.h"

using namespace hnuss;

namespace {

// A 6 x 6 grid folded along the column i = 3 (a roof), its last quad cut into two triangles along
// the diagonal (5,5)-(6,6): (5,5) becomes a valence-5 EP and the triangles' face points valence-3
// EPs at level 1. The quads keep their face (and location) numbers; the triangles come last.
test::Grid roofWithTriangles() {
    test::Grid g = test::makeGrid(6);
    for (int j = 0; j <= 6; ++j)
        for (int i = 0; i <= 6; ++i)
            g.positions[3 * g.at(i, j) + 2] = 0.6 * (3 - std::abs(i - 3)) + 0.05 * std::sin(1.7 * i + 2.3 * j);
    auto& t = g.topology;
    t.faceVertexCounts.back() = 3;
    t.faceVertexCounts.push_back(3);
    t.faceVertexIndices.resize(t.faceVertexIndices.size() - 4);
    t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                               {g.at(5, 5), g.at(6, 5), g.at(6, 6), g.at(5, 5), g.at(6, 6), g.at(5, 6)});
    return g;
}

void addChain(test::Grid& g, std::vector<std::pair<int, int>> at, double sharpness) {
    for (size_t k = 0; k + 1 < at.size(); ++k)
        g.topology.creases.push_back({g.at(at[k].first, at[k].second), g.at(at[k + 1].first, at[k + 1].second), sharpness, 0});
}

far::ObjData objOf(const test::Grid& g) {
    far::ObjData o;
    o.topology = g.topology;
    o.positions = g.positions;
    return o;
}

// Tags of every kind the NURSS step applies, none of them left at an EP for level 1: a semi-sharp
// crease (2.5) between regular vertices off the EPs' lines, one of 0.5 at the EP (used up by the
// NURSS step), an infinitely sharp crease from boundary to boundary, corner tags of 1.5 at a
// regular vertex and 0.75 at the EP.
test::Grid taggedRoof() {
    test::Grid g = roofWithTriangles();
    addChain(g, {{1, 3}, {2, 3}, {3, 3}, {4, 3}}, 2.5);
    addChain(g, {{4, 5}, {5, 5}}, 0.5);
    addChain(g, {{2, 0}, {2, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}, {2, 6}}, 10.0);
    g.topology.corners = {{g.at(4, 1), 1.5, 0}, {g.at(5, 5), 0.75, 0}};
    return g;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    return worst;
}

}  // namespace

// With uniform intervals the NURSS step is Catmull–Clark's first level, tags included: level 1 is
// OpenSubdiv's with the same tags (to its float weights), far from the untagged one; HNUSS then
// refines on (the infinite crease slit at level 1) and the limit is finite everywhere.
TEST(NonQuadTags, LevelOneIsOpenSubdivsWithTheSameTags) {
#ifndef HNUSS_HAVE_OPENSUBDIV
    FAIL() << "OpenSubdiv (libosd-dev) was not found at configure time: this reference is required";
#else
    const test::Grid g = taggedRoof();
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::Refiner r(mesh);
    r.refineTo(1);
    const std::vector<double> ours = far::refinePoints(r, 1, g.positions, 3);
    const std::vector<double> osd = test::openSubdivLevel1(objOf(g), mesh);
    ASSERT_EQ(ours.size(), osd.size());
    EXPECT_LT(maxDifference(ours, osd), 1e-6);
    far::ObjData plain = objOf(g);
    plain.topology.creases.clear();
    plain.topology.corners.clear();
    EXPECT_GT(maxDifference(ours, test::openSubdivLevel1(plain, mesh)), 1e-2);  // the tags matter
    // What is left for HNUSS: 1.5 on the semi-sharp crease's halves, 0.5 at the corner, nothing at
    // the EP, 10 on the infinite crease.
    EXPECT_EQ(r.vertexSharpness(1)[g.at(4, 1)], 0.5);
    EXPECT_EQ(r.vertexSharpness(1)[g.at(5, 5)], 0.0);
    double least = 10, most = 0;
    for (double s : r.edgeSharpness(1))
        if (s > 0) least = std::min(least, s), most = std::max(most, s);
    EXPECT_EQ(least, 1.5);
    EXPECT_EQ(most, 10.0);
    far::LimitStencilFactory factory(mesh);
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < factory.numFaces(); ++f)
        for (double u : {0.0, 0.5, 1.0})
            for (double v : {0.0, 0.5, 1.0}) at.push_back({f, u, v});
    const far::LimitPoints p = far::applyLimitTable(factory.create(at), g.positions, 3);
    for (double x : p.position) ASSERT_TRUE(std::isfinite(x));
#endif
}

// Non-uniform intervals across the crease: the limit along an infinitely sharp crease, from the
// quads on either side, is the open cubic B-spline of the crease polygon with its intervals; the
// two slopes meet at an angle (C0, not smooth).
TEST(NonQuadTags, AnInfiniteCreaseIsTheBSplineOfItsPolygon) {
    test::Grid g = roofWithTriangles();
    // Row strips 1-3 non-uniform (strip 5 runs through the triangles, whose edges must be equal).
    g.topology.intervals = {{g.at(0, 1), g.at(0, 2), 2.5, 0}, {g.at(0, 2), g.at(0, 3), 0.5, 0},
                            {g.at(0, 3), g.at(0, 4), 1.75, 0}};
    addChain(g, {{3, 0}, {3, 1}, {3, 2}, {3, 3}, {3, 4}, {3, 5}, {3, 6}}, 10.0);
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory factory(mesh);
    const test::CreaseAlongColumn c = test::checkCreaseAlongColumn(g, mesh, factory, 3);
    ASSERT_EQ(c.intervals, (std::vector<double>{1, 2.5, 0.5, 1.75, 1, 1}));
    const double worst = c.worst, gap = c.gap, least = c.least;
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(gap, 1e-12);
    EXPECT_GT(least, 0.3);
}

// Level 1 written with its tags (what the NURSS step left) reads back as the same surface: its next
// level is the original's level 2 bit for bit, and its limit at its quads' corners the original's.
TEST(NonQuadTags, LevelOneReloadsWithItsTags) {
    const test::Grid g = taggedRoof();
    const far::Mesh mesh = far::Mesh::fromDescriptor(g.topology);
    far::LimitStencilFactory original(mesh);
    const_cast<far::Refiner&>(original.refiner()).refineTo(2);
    const far::Refiner& r = original.refiner();
    const std::vector<double> points = far::refinePoints(r, 1, g.positions, 3);
    std::ostringstream out;
    far::writeObj(out, r.mesh(1), points, nullptr, far::BoundaryInterpolation::EdgeAndCorner, nullptr,
                  &r.vertexSharpness(1), &r.edgeSharpness(1));
    const far::ObjData back = test::parseObjText(out.str());
    EXPECT_FALSE(back.topology.creases.empty());
    EXPECT_FALSE(back.topology.corners.empty());
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    far::Refiner again(reloaded);
    again.refineTo(1);
    EXPECT_EQ(far::refinePoints(again, 1, back.positions, 3), far::refinePoints(r, 2, g.positions, 3));
    far::LimitStencilFactory limitAgain(reloaded);
    const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(1), g.positions, 3);
    int compared = 0;
    EXPECT_LT(test::reloadedCornerDistance(reloaded, limitAgain, points, atVertices, &compared), 1e-12);
    EXPECT_GT(compared, 100);
}

// Sharpness the NURSS step leaves at an EP for level 1 has no rule yet: refused at construction,
// naming the control's edge or vertex and what is left; a tag on a line that the first level
// splits is refused at level 1, saying how that level is numbered.
TEST(NonQuadTags, WhatHasNoRuleYetIsRefusedNamingTheControlMesh) {
    const int ep = roofWithTriangles().at(5, 5);
    test::Grid g = roofWithTriangles();
    addChain(g, {{4, 5}, {5, 5}}, 2.5);
    std::string e = test::errorOf([&] { far::Refiner r(far::Mesh::fromDescriptor(g.topology)); });
    EXPECT_EQ(e.find("crease tag on edge "), 0u) << e;
    EXPECT_NE(e.find(std::to_string(g.at(4, 5))), std::string::npos) << e;
    EXPECT_NE(e.find(" (sharpness 2.5): its end vertex " + std::to_string(ep) +
                     " is extraordinary and the NURSS step of this mesh with non-quad faces leaves sharpness 1.5"),
              std::string::npos)
        << e;
    g = roofWithTriangles();
    g.topology.corners = {{ep, 2.0, 0}};
    e = test::errorOf([&] { far::Refiner r(far::Mesh::fromDescriptor(g.topology)); });
    EXPECT_NE(e.find("corner tag on vertex " + std::to_string(ep) +
                     " (sharpness 2): sharpness at an extraordinary vertex (5 faces) is not supported yet (the NURSS "
                     "step of this mesh with non-quad faces leaves 1 for the first HNUSS level)"),
              std::string::npos)
        << e;
    // Row 5 is the EP's line: the first level splits its vertices into wedges.
    g = roofWithTriangles();
    addChain(g, {{2, 5}, {3, 5}}, 2.5);
    far::Refiner r(far::Mesh::fromDescriptor(g.topology));
    e = test::errorOf([&] { r.refineTo(2); });
    EXPECT_NE(e.find("it lies on a parametric line from an extraordinary vertex"), std::string::npos) << e;
    EXPECT_NE(e.find("(at level 1, after the NURSS step of a mesh with non-quad faces: vertices 0-48 are the control's"),
              std::string::npos)
        << e;
    // The refusal leaves no half-made level behind: asking again refuses again.
    EXPECT_EQ(test::errorOf([&] { r.refineTo(2); }), e);
}
