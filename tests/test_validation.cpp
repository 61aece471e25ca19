// One test per class of bad topology or intervals: each must be refused with a one-line message
// that names the place, never a crash or a silently wrong mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "mesh_generators.h"

using namespace hnuss;
using far::Mesh;
using far::TopologyDescriptor;

namespace {

TopologyDescriptor grid(int nx, int ny) {
    TopologyDescriptor d;
    d.numVertices = (nx + 1) * (ny + 1);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int a = j * (nx + 1) + i;
            d.faceVertexCounts.push_back(4);
            d.faceVertexIndices.insert(d.faceVertexIndices.end(), {a, a + 1, a + nx + 2, a + nx + 1});
        }
    return d;
}

// Runs f, expects far::Error whose message contains every fragment and is one line.
template <class F>
void expectError(F&& f, std::initializer_list<const char*> fragments) {
    try {
        f();
        ADD_FAILURE() << "no error thrown";
    } catch (const far::Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        for (const char* frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << msg;
    }
}

void build(const TopologyDescriptor& d) { Mesh::fromDescriptor(d); }
void refine(const TopologyDescriptor& d, int level = 1) {
    far::Refiner r(Mesh::fromDescriptor(d));
    r.refineTo(level);
}

}  // namespace

TEST(Validation, IndexOutOfRange) {
    TopologyDescriptor d = grid(2, 2);
    d.faceVertexIndices[5] = 42;
    expectError([&] { build(d); }, {"face 1", "vertex 42", "out of range"});
}

TEST(Validation, DegenerateFace) {
    TopologyDescriptor d = grid(2, 2);
    d.faceVertexIndices[2] = d.faceVertexIndices[0];
    expectError([&] { build(d); }, {"face 0", "degenerate"});
    TopologyDescriptor t = grid(1, 1);
    t.faceVertexCounts = {2, 2};
    expectError([&] { build(t); }, {"face 0", "at least 3"});
}

TEST(Validation, FaceLinesAppearInMessages) {
    TopologyDescriptor d = grid(2, 2);
    d.sourceName = "mesh.obj";
    d.faceSourceLines = {10, 11, 12, 13};
    d.faceVertexIndices[13] = 99;
    expectError([&] { build(d); }, {"mesh.obj:13", "face 3"});
}

TEST(Validation, FlippedFace) {
    TopologyDescriptor d = grid(2, 2);
    std::swap(d.faceVertexIndices[4 + 1], d.faceVertexIndices[4 + 3]);  // face 1 reversed
    expectError([&] { build(d); }, {"same direction", "inconsistent orientation"});
}

TEST(Validation, NonManifoldEdge) {
    TopologyDescriptor d = grid(1, 1);  // vertices 0 1 3 2
    d.numVertices = 6;
    // Two more faces on edge 0-1: one in each direction is impossible, so one repeats it.
    d.faceVertexCounts.insert(d.faceVertexCounts.end(), {4, 4});
    d.faceVertexIndices.insert(d.faceVertexIndices.end(), {1, 0, 4, 5, 0, 1, 5, 4});
    expectError([&] { build(d); }, {"edge 0-1", "non-manifold"});
}

TEST(Validation, NonManifoldVertex) {
    // Two quads touching at one vertex only (bow tie).
    TopologyDescriptor d;
    d.numVertices = 7;
    d.faceVertexCounts = {4, 4};
    d.faceVertexIndices = {0, 1, 2, 3, 0, 4, 5, 6};
    expectError([&] { build(d); }, {"non-manifold vertex 0"});
}

TEST(Validation, UnusedVertex) {
    TopologyDescriptor d = grid(1, 1);
    d.numVertices = 5;
    expectError([&] { build(d); }, {"vertex 4", "used by no face"});
}

TEST(Validation, NegativeNanInfiniteIntervals) {
    for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
        TopologyDescriptor d = grid(2, 2);
        d.intervals.push_back({0, 1, bad, 7});
        d.sourceName = "x.obj";
        expectError([&] { build(d); }, {"x.obj:7", "edge 0-1"});
    }
}

TEST(Validation, TagOnNonEdge) {
    TopologyDescriptor d = grid(2, 2);
    d.intervals.push_back({0, 4, 2.0, 3});
    expectError([&] { build(d); }, {"edge 0-4", "share no edge"});
}

TEST(Validation, ConflictingIntervalsAlongAStrip) {
    TopologyDescriptor d = grid(3, 2);
    // Edges 0-1 and 8-9 are opposite edges of one strip (x from 0 to 1).
    d.intervals.push_back({0, 1, 2.0, 4});
    d.intervals.push_back({8, 9, 3.0, 5});
    d.sourceName = "s.obj";
    expectError([&] { build(d); }, {"s.obj:5", "edge 8-9", "conflicts", "edge 0-1", "same strip"});
    // Equal values on one strip are fine.
    d.intervals[1].value = 2.0;
    EXPECT_NO_THROW(build(d));
}

TEST(Validation, ZeroSpokeAtAnExtraordinaryVertex) {
    std::vector<std::vector<double>> iv(5, std::vector<double>(2, 1.0));
    iv[2][0] = 0.0;
    test::Fan fan = test::makeFan(5, 2, iv);
    expectError([&] { refine(fan.topology); }, {"extraordinary vertex 0", "interval 0", "positive"});
}

TEST(Validation, BoundaryExtraordinaryVertex) {
    // Half a fan: 3 sectors of a valence-6 fan around vertex 0 leave it on the boundary with
    // valence 4 and 3 faces.
    std::vector<std::vector<double>> iv(6, std::vector<double>(2, 1.0));
    test::Fan fan = test::makeFan(6, 2, iv);
    TopologyDescriptor d = fan.topology;
    d.faceVertexCounts.resize(3 * 4);
    d.faceVertexIndices.resize(3 * 4 * 4);
    d.intervals.clear();
    // Keep only used vertices: remap.
    std::vector<int> map(d.numVertices, -1);
    int next = 0;
    for (int& v : d.faceVertexIndices) {
        if (map[v] < 0) map[v] = next++;
        v = map[v];
    }
    d.numVertices = next;
    // Refined, and its limit evaluated (docs/math.md §8, tests/test_boundary_ep.cpp).
    EXPECT_NO_THROW(refine(d));
    far::LimitStencilFactory f(Mesh::fromDescriptor(d));
    EXPECT_EQ(f.create({{0, 0.0, 0.0}, {1, 0.5, 0.5}}).numStencils(), 2);
    // Its spokes must be positive, as at an interior EP.
    d.intervals.push_back({0, d.faceVertexIndices[1], 0.0, 0});
    expectError([&] { refine(d); }, {"boundary extraordinary vertex 0", "has interval 0"});
}

TEST(Validation, ZeroIntervalsAwayFromEpsAreMultipleKnots) {
    // Policy: zeros away from EPs are multiple knots. Two zero strips side by side make a triple
    // knot, which the curve interpolates: on a grid with x = column index, the vertex points of
    // the middle column keep x exactly. Three make a knot of multiplicity 4 (C^-1, as in NURBS):
    // still finite, no division by zero.
    for (int zeros : {2, 3}) {
        TopologyDescriptor d = grid(7, 3);
        for (int i = 2; i < 2 + zeros; ++i) d.intervals.push_back({i, i + 1, 0.0, 0});
        far::Refiner r(Mesh::fromDescriptor(d));
        r.refineTo(2);
        std::vector<double> p;
        for (int v = 0; v < d.numVertices; ++v) p.insert(p.end(), {double(v % 8), double(v / 8), 0.0});
        const auto q = far::refinePoints(r, 1, p, 3);
        for (double x : q) EXPECT_TRUE(std::isfinite(x));
        if (zeros == 2) {
            for (int j = 0; j <= 3; ++j) EXPECT_DOUBLE_EQ(q[3 * (j * 8 + 3)], 3.0) << "row " << j;
        }
    }
}

TEST(Validation, NonQuadFaceGoesThroughTheNurssStep) {
    TopologyDescriptor d;
    d.numVertices = 3;
    d.faceVertexCounts = {3};
    d.faceVertexIndices = {0, 1, 2};
    far::Refiner r(Mesh::fromDescriptor(d));
    r.refineTo(2);
    EXPECT_EQ(r.hybridBaseLevel(), 1);
    EXPECT_EQ(r.mesh(1).numFaces(), 3);
}

TEST(Validation, LevelLimits) {
    TopologyDescriptor d = grid(1, 1);
    far::Refiner r(Mesh::fromDescriptor(d));
    expectError([&] { r.refineTo(-1); }, {"negative"});
    expectError([&] { r.refineTo(far::Refiner::kMaxLevel + 1); }, {"exceeds the maximum"});
    expectError([&] { r.levelTable(1); }, {"level 1"});
}

TEST(Validation, RefusesALevelAboveTheVertexBudgetBeforeAllocating) {
    TopologyDescriptor d = grid(64, 64);  // 4225 vertices; level 2 has 66049
    far::RefineOptions options;
    options.maxVertices = 20000;
    far::Refiner r(Mesh::fromDescriptor(d), options);
    EXPECT_NO_THROW(r.refineTo(1));  // 16641 vertices
    expectError([&] { r.refineTo(2); }, {"level 2", "above the limit of 20000", "maxVertices"});
    EXPECT_EQ(r.maxLevel(), 1);
}

// Knots of multiplicity 5 or more (far/internal/knot_multiplicity.h): four zero strips in a row, two at an
// open boundary (the mirrored phantom repeats them), on open and on closed (periodic) lines. One
// fewer is a valid B-spline (multiplicity 4 inside, a clamped end at the boundary).
TEST(Validation, KnotMultiplicityAboveFourIsRefused) {
    auto withZeros = [](TopologyDescriptor d, std::initializer_list<std::pair<int, int>> edges) {
        for (const auto& e : edges) d.intervals.push_back({e.first, e.second, 0.0, 0});
        return d;
    };
    // Row 0 of an 8 x 2 grid: vertex i at x = i.
    const TopologyDescriptor g = grid(8, 2);
    EXPECT_NO_THROW(build(withZeros(g, {{2, 3}, {3, 4}, {4, 5}})));
    expectError([&] { build(withZeros(g, {{2, 3}, {3, 4}, {4, 5}, {5, 6}})); },
                {"edge 2-3", "4 zero intervals in a row", "multiplicity 5"});
    EXPECT_NO_THROW(build(withZeros(g, {{0, 1}})));                           // clamped end
    EXPECT_NO_THROW(build(withZeros(g, {{0, 1}, {7, 8}, {3, 4}, {4, 5}})));   // both ends, 2 inside
    expectError([&] { build(withZeros(g, {{7, 8}, {6, 7}})); },
                {"2 zero intervals in a row", "2 more from the mirrored phantom beyond boundary vertex 8",
                 "multiplicity 5"});
    expectError([&] { build(withZeros(g, {{0, 1}, {1, 2}, {2, 3}})); }, {"edge 0-1", "multiplicity 6"});
    // A closed line: the strips around a torus of 6 x 3 quads (test::makeQuadSphere is closed
    // too, but its lines end at EPs).
    TopologyDescriptor torus;
    const int nu = 6, nv = 3;
    torus.numVertices = nu * nv;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            auto at = [&](int a, int b) { return ((b + nv) % nv) * nu + (a + nu) % nu; };
            torus.faceVertexCounts.push_back(4);
            torus.faceVertexIndices.insert(torus.faceVertexIndices.end(),
                                           {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    // Around u: edges (i, i+1) of ring 0, i = 0..5; runs wrap around the end of the numbering.
    EXPECT_NO_THROW(build(withZeros(torus, {{5, 0}, {0, 1}, {1, 2}})));
    expectError([&] { build(withZeros(torus, {{4, 5}, {5, 0}, {0, 1}, {1, 2}})); },
                {"4 zero intervals in a row", "multiplicity 5"});
    expectError([&] { build(withZeros(torus, {{0, 6}, {6, 12}, {12, 0}})); },
                {"every interval of its closed line of 3 edges is 0"});
}
