// Folds made by the scheme's own rules (issue 13, docs/shape.md), measured on the limit surface
// (tests/fold_measure.h: normals of neighbouring samples that point apart, and normals against the
// outside of the surface) over generated meshes (tests/shape_corpus.h):
// - the interval beyond a spoke's end at an EP is Eq 5's average, which unfolds the cubes with
//   per-axis intervals (the edge's own interval folded them from 1:2:4 on);
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_table.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "fold_measure.h"
#include "shape_corpus.h"

using namespace hnuss;
using far::FirstLevelRule;

namespace {

constexpr int kSamples = 8;  // per face side: fine enough that neighbours differ by a few degrees

struct Folds {
    long flips = 0, inverted = 0;
};

Folds foldsOf(const test::CorpusMesh& m, const far::RefineOptions& options) {
    const test::LimitSamples s =
        test::sampleLimit(far::Mesh::fromDescriptor(m.topology), m.positions, options, kSamples);
    return {test::countFlips(s), test::countInverted(s, m.radialReference)};
}

}  // namespace

TEST(IntervalBeyond, AtAnEpItIsTheAverageOfEq5) {
    // Cube vertex 1 = (+1, -1, -1): spokes along x (interval 1, to vertex 0), y (2), z (4). The
    // line of the x edge ends at vertex 1; Eq 5's ω_i there has (d_{i-2} + d_{i+2}) / 2, which at
    // valence 3 is the mean of the two other spokes.
    const test::CorpusMesh cube = test::makeCube(1, 2, 4);
    const far::Mesh m = far::Mesh::fromDescriptor(cube.topology);
    for (int k = 0; k < 3; ++k) {
        const int e = m.vertexEdge(1, k);
        const double d = m.edgeInterval(e), others = 1 + 2 + 4 - d;
        EXPECT_DOUBLE_EQ(m.intervalBeyond(1, e), others / 2) << "spoke of interval " << d;
    }
    // Valence 5 (an open fan): spokes i-2 and i+2, not the neighbours i-1, i+1.
    test::CorpusMesh fan = test::makeCapFan(5, 3, 1, 0.5, 0);
    const double spoke[5] = {1, 2, 3, 5, 7};
    for (int i = 0; i < 5; ++i) fan.topology.intervals.push_back({0, 1 + i * 3, spoke[i], 0});
    const far::Mesh f = far::Mesh::fromDescriptor(fan.topology);
    for (int k = 0; k < 5; ++k) {
        const int e = f.vertexEdge(0, k);
        const int i = f.otherVertex(e, 0) == 1 ? 0 : (f.otherVertex(e, 0) - 1) / 3;  // spoke index
        EXPECT_DOUBLE_EQ(f.intervalBeyond(0, e), (spoke[(i + 3) % 5] + spoke[(i + 2) % 5]) / 2) << "spoke " << i;
    }
    // Where the line goes on, the next edge's interval; where it ends at the boundary, the edge's
    // own (the mirrored phantom). Spoke 0 is vertices 0, 1, 2, 3 (3 on the boundary).
    fan.topology.intervals.push_back({2, 3, 9, 0});
    const far::Mesh g = far::Mesh::fromDescriptor(fan.topology);
    auto edge = [&](int a, int b) {
        for (int k = 0; k < g.valence(a); ++k)
            if (g.vertexNeighbor(a, k) == b) return g.vertexEdge(a, k);
        return -1;
    };
    EXPECT_DOUBLE_EQ(g.intervalBeyond(1, edge(0, 1)), 1.0);  // edge 1-2, untagged
    EXPECT_DOUBLE_EQ(g.intervalBeyond(2, edge(2, 3)), 1.0);  // edge 1-2
    EXPECT_DOUBLE_EQ(g.intervalBeyond(3, edge(2, 3)), 9.0);  // the boundary: its own
    EXPECT_DOUBLE_EQ(g.intervalBeyond(2, edge(1, 2)), 9.0);  // edge 2-3
}

TEST(NoFoldsFromTheRules, CubesWithIntervalsUpTo1to4to16) {
    // Every vertex an EP, every edge between two EPs: the case the interval beyond decides. With
    // the edge's own interval the limit folded from 1:2:4 on (cube_nonuniform.obj: 166 of 486
    // samples inward, 56 flips).
    std::vector<test::CorpusMesh> cubes;
    for (double r : {1.0, 1.5, 2.0, 3.0, 4.0}) cubes.push_back(test::makeCube(1, r, r * r));
    for (double r : {2.0, 4.0, 8.0, 16.0}) {
        cubes.push_back(test::makeCube(1, 1, r));
        cubes.push_back(test::makeCube(1, r, r));
    }
    for (const auto& cube : cubes) {
        const Folds f = foldsOf(cube, {});
        EXPECT_EQ(f.flips, 0) << cube.name;
        EXPECT_EQ(f.inverted, 0) << cube.name;
    }
}

TEST(NoFoldsFromTheRules, BundledCubeNonuniformAndClosedEp56) {
    for (const char* name : {"cube_nonuniform.obj", "closed_ep56.obj"}) {
        const far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name);
        test::CorpusMesh m{name, obj.topology, obj.positions, true};
        const Folds f = foldsOf(m, {});
        EXPECT_EQ(f.flips, 0) << name;
        EXPECT_EQ(f.inverted, 0) << name;
    }
}

