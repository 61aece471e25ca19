// Folds made by the scheme's own rules (issue 13, docs/shape.md), measured on the limit surface
// (examples/shape/fold_measure.h: normals of neighbouring samples that point apart, and normals
// against the outside of the surface) over generated meshes (examples/shape/shape_corpus.h):
// - the interval beyond a spoke's end at an EP is Eq 5's average, which unfolds the cubes with
//   per-axis intervals (the edge's own interval folded them from 1:2:4 on);
// - the fold guard (far/fold_guard.h) blends the Section 4.2 rule towards Section 3 at EPs whose
//   uneven sectors make it fold, and leaves every other EP alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/fold_guard.h"
#include "far/internal/hybrid_step.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/internal/vertex_limit.h"
#include "bspline_reference.h"
#include "examples/shape/fold_measure.h"
#include "examples/shape/shape_corpus.h"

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

far::RefineOptions withRule(FirstLevelRule rule) {
    far::RefineOptions o;
    o.firstLevelRule = rule;
    return o;
}

far::FoldGuardResult guard(const test::CorpusMesh& m, const far::RefineOptions& options = {}) {
    return far::guardFirstLevel(far::Mesh::fromDescriptor(m.topology), m.positions, 3, options);
}

far::RefineOptions guarded(const test::CorpusMesh& m) {
    far::RefineOptions o;
    o.firstLevelBlends = guard(m).blends;
    return o;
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

// The fold guard's limit normals at regular vertices (far/internal/vertex_limit.h) against the blossom of
// the curve, evaluated by de Boor's algorithm (tests/bspline_reference.h).
TEST(VertexLimit, PointAndTangentAreTheCurveAtTheVertexKnot) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> logInterval(std::log(0.01), std::log(100.0)), coord(-1, 1);
    for (int trial = 0; trial < 200; ++trial) {
        bspline_ref::Curve c;
        c.dim = 1;
        c.knots = {0};
        for (int k = 0; k < 6; ++k) c.knots.push_back(c.knots.back() + (trial % 7 == 3 && k == 1 ? 0.0 : std::exp(logInterval(rng))));
        for (int k = 0; k < 5; ++k) c.points.push_back(coord(rng));
        // X_1 = P_L, X_2 = P, X_3 = P_R; edge X_{j-1} X_j carries K_{j+1} - K_j.
        const double* K = c.knots.data();
        const double dLL = K[2] - K[1], dL = K[3] - K[2], dR = K[4] - K[3], dRR = K[5] - K[4];
        const auto wp = far::limitPointWeights(dLL, dL, dR, dRR), wt = far::limitTangentWeights(dLL, dL, dR, dRR);
        double point = 0, tangent = 0;
        for (int j = 0; j < 3; ++j) {
            point += wp[j] * c.points[1 + j];
            tangent += wt[j] * c.points[1 + j];
        }
        double b0, b1;  // the piece on [K_3, K_4] is affine in each argument of its blossom
        bspline_ref::blossom(c, 3, K[3], K[3], K[3], &b0);
        bspline_ref::blossom(c, 3, K[3], K[3], K[3] + 1, &b1);
        EXPECT_NEAR(point, b0, 1e-12) << "trial " << trial;
        EXPECT_NEAR(tangent, 3 * (b1 - b0), 1e-9 * (1 + std::abs(tangent))) << "trial " << trial;
    }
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
        EXPECT_TRUE(guard(cube).blends.empty()) << cube.name;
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

TEST(NoFoldsFromTheRules, OpenFansAroundBoundaryEps) {
    // Boundary valence 3 (regular) to 12, flat and curved half caps, uniform and random intervals
    // up to 10:1: no flip and no sample facing down (docs/math.md §8). Seeds 1-3, and 4, 5, 11
    // and 12, whose interval sets folded 8 fans before the inner wedges took the spokes' mean
    // intervals (hnuss_folds --family boundary --seeds 30 finds none now, docs/shape.md).
    for (int n = 2; n <= 11; ++n)
        for (double h : {0.0, 0.5})
            for (unsigned seed : {0u, 1u, 2u, 3u, 4u, 5u, 11u, 12u}) {
                const test::CorpusMesh fan = test::makeBoundaryFan(n, 4, seed == 0 ? 1 : 10, h, seed);
                const Folds f = foldsOf(fan, {});
                EXPECT_EQ(f.flips, 0) << fan.name;
                EXPECT_EQ(f.inverted, 0) << fan.name;
            }
}

// Fans whose spokes sit at random angles (sectors of any width up to 171 degrees) with uniform
// intervals: the Section 4.2 rule folds the surface around the EP, Section 3 does not (nor does
// Catmull–Clark, examples/shape); the guard unfolds every one of them.
TEST(FoldGuard, UnfoldsUnevenFansWithUniformIntervals) {
    const struct {
        int n;
        unsigned seed;
    } cases[] = {{12, 6}, {16, 6}, {20, 6}, {24, 2}, {24, 4}, {24, 6}, {30, 4}, {30, 6}};
    for (const auto& c : cases) {
        const test::CorpusMesh fan = test::makeCapFan(c.n, 4, 1, 0.5, c.seed, true);
        const Folds before = foldsOf(fan, {});
        ASSERT_GT(before.flips, 0) << fan.name << ": no longer folds without the guard; pick another case";
        EXPECT_EQ(foldsOf(fan, withRule(FirstLevelRule::Section3)).flips, 0) << fan.name;
        const far::FoldGuardResult g = guard(fan);
        ASSERT_EQ(g.blends.size(), 1u) << fan.name;
        EXPECT_EQ(g.blends[0].vertex, 0) << fan.name;
        EXPECT_LT(g.blends[0].weight, 1.0) << fan.name;
        EXPECT_GT(g.foldedBefore, 0) << fan.name;
        EXPECT_EQ(g.foldedAfter, 0) << fan.name;
        far::RefineOptions o;
        o.firstLevelBlends = g.blends;
        EXPECT_EQ(foldsOf(fan, o).flips, 0) << fan.name;
        // Reported where the Refiner reports first-level fallbacks.
        far::Refiner r(far::Mesh::fromDescriptor(fan.topology), o);
        r.refineHybrid();
        ASSERT_EQ(r.firstLevelFallbacks().size(), 1u) << fan.name;
        EXPECT_EQ(r.firstLevelFallbacks()[0].vertex, 0);
        EXPECT_NE(r.firstLevelFallbacks()[0].reason.find("folds"), std::string::npos)
            << r.firstLevelFallbacks()[0].reason;
    }
}

// The one configuration of the corpus of curved caps with random intervals up to 10:1 (valence
// 3-30, three seeds) on which the Section 4.2 rule folds; Section 3 does not.
TEST(FoldGuard, UnfoldsTheFoldingCapWithRandomIntervals) {
    const test::CorpusMesh fan = test::makeCapFan(30, 4, 10, 0.6, 3);
    ASSERT_GT(foldsOf(fan, {}).flips, 0);
    const Folds after = foldsOf(fan, guarded(fan));
    EXPECT_EQ(after.flips, 0);
    EXPECT_EQ(after.inverted, 0);
}

// Where nothing folds the guard changes nothing, so the Section 4.2 rule keeps its shape (the
// paper's Fig. 9-11 configurations, tests/test_shape.cpp) everywhere it does not fold.
TEST(FoldGuard, LeavesEveryOtherEpAlone) {
    std::vector<test::CorpusMesh> corpus;
    for (int n : {3, 5, 6, 7, 8, 12, 20, 30}) {
        corpus.push_back(test::makeCapFan(n, 4, 10, 0.3, 1));
        corpus.push_back(test::makeCapFan(n, 4, 1, 0.6, 0));
        corpus.push_back(test::makeClosedFan(n, 3, 10, 1.0, 2));
        corpus.push_back(test::makeTriangleLens(n, 3, 0.6));
    }
    corpus.push_back(test::makeIcosphere(2));
    corpus.push_back(test::makeUvSphere(20, 8, 1.0, true));
    for (const char* name : {"closed_ep56.obj", "torus_nonuniform.obj", "square_val5_nonuniform.obj",
                             "square_val6_nonuniform.obj", "square_val7_nonuniform.obj", "nonquad.obj"}) {
        const far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name);
        corpus.push_back({name, obj.topology, obj.positions, false});
    }
    for (const auto& m : corpus) {
        const far::FoldGuardResult g = guard(m);
        EXPECT_TRUE(g.blends.empty()) << m.name << ": " << (g.blends.empty() ? "" : g.blends[0].reason);
        EXPECT_EQ(g.foldedBefore, 0) << m.name;
    }
}

TEST(FoldGuard, BlendWeightsMixTheTwoRulesEntryByEntry) {
    const test::CorpusMesh fan = test::makeCapFan(7, 3, 10, 0.5, 4);
    const far::Mesh m = far::Mesh::fromDescriptor(fan.topology);
    auto hybridTable = [&](FirstLevelRule rule, double weight) {
        far::RefineOptions o = withRule(rule);
        if (weight < 1) o.firstLevelBlends.push_back({0, weight, "test"});
        return far::hybridStep(m, o).table;
    };
    const auto t42 = hybridTable(FirstLevelRule::Section42, 1), t3 = hybridTable(FirstLevelRule::Section3, 1);
    // Rows of the EP's wedges (its n points come first: vertex 0's wedges).
    for (double w : {0.0, 0.25, 0.5}) {
        const auto t = hybridTable(FirstLevelRule::Section42, w);
        ASSERT_EQ(t.numStencils(), t42.numStencils());
        for (int r = 0; r < 7; ++r) {
            std::vector<double> mixed(m.numVertices(), 0.0), expect(m.numVertices(), 0.0);
            for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k) mixed[t.indices[k]] += t.weights[k];
            for (int64_t k = t42.offsets[r]; k < t42.offsets[r] + t42.sizes[r]; ++k)
                expect[t42.indices[k]] += w * t42.weights[k];
            for (int64_t k = t3.offsets[r]; k < t3.offsets[r] + t3.sizes[r]; ++k)
                expect[t3.indices[k]] += (1 - w) * t3.weights[k];
            for (int v = 0; v < m.numVertices(); ++v) EXPECT_NEAR(mixed[v], expect[v], 1e-14) << "w " << w << " row " << r;
        }
        // The other rows do not depend on the EP's rule.
        for (int r = 7; r < t.numStencils(); ++r) {
            ASSERT_EQ(t.sizes[r], t42.sizes[r]);
            for (int j = 0; j < t.sizes[r]; ++j) {
                EXPECT_EQ(t.indices[t.offsets[r] + j], t42.indices[t42.offsets[r] + j]);
                EXPECT_EQ(t.weights[t.offsets[r] + j], t42.weights[t42.offsets[r] + j]);
            }
        }
    }
}

TEST(FoldGuard, LocalAndWholeMeshLimitTablesAgreeWithBlends) {
    // Large enough that the submesh around the EP is less than half of it. The blends name
    // control vertices; the submesh factory must get them in its own numbering.
    // The EP is renumbered last, so that the submesh (numbered by first appearance) differs.
    test::CorpusMesh fan = test::makeCapFan(7, 8, 10, 0.5, 2);
    const int last = fan.topology.numVertices - 1;
    for (int& v : fan.topology.faceVertexIndices) v = last - v;
    for (auto& tag : fan.topology.intervals) tag.vertex0 = last - tag.vertex0, tag.vertex1 = last - tag.vertex1;
    const far::Mesh m = far::Mesh::fromDescriptor(fan.topology);
    far::RefineOptions o;
    o.firstLevelBlends.push_back({last, 0.5, "test"});
    far::LimitStencilFactory local(m, o, true), whole(m, o, false);
    ASSERT_TRUE(local.usesLocalRefinement());
    std::vector<far::LimitLocation> locations;
    for (int f = 0; f < 7 * 64; f += 5) locations.push_back({f, 0.3, 0.7});
    locations.push_back({0, 0.0, 0.0});
    const auto a = local.create(locations), b = whole.create(locations);
    ASSERT_EQ(a.numStencils(), b.numStencils());
    // Row by row (the two paths may order a row's sources differently).
    auto dense = [&](const far::LimitStencilTable<double>& t, int r, const std::vector<double>& w) {
        std::vector<double> row(m.numVertices(), 0.0);
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k) row[t.indices[k]] += w[k];
        return row;
    };
    for (int r = 0; r < a.numStencils(); ++r)
        for (int q = 0; q < 3; ++q) {
            const auto& wa = q == 0 ? a.weights : q == 1 ? a.duWeights : a.dvWeights;
            const auto& wb = q == 0 ? b.weights : q == 1 ? b.duWeights : b.dvWeights;
            const auto ra = dense(a, r, wa), rb = dense(b, r, wb);
            for (int v = 0; v < m.numVertices(); ++v) EXPECT_NEAR(ra[v], rb[v], 1e-12) << "row " << r << " quantity " << q;
        }
}

TEST(FoldGuard, BadBlendsAreErrorsNamingTheVertex) {
    const test::CorpusMesh fan = test::makeCapFan(5, 3, 1, 0.5, 0);
    const far::Mesh m = far::Mesh::fromDescriptor(fan.topology);
    auto refuse = [&](int vertex, double weight, const std::string& words) {
        far::RefineOptions o;
        o.firstLevelBlends.push_back({vertex, weight, ""});
        try {
            far::hybridStep(m, o);
            ADD_FAILURE() << "accepted vertex " << vertex << " weight " << weight;
        } catch (const far::Error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    refuse(1, 0.5, "vertex 1, which is not an extraordinary point");
    refuse(-3, 0.5, "vertex -3");
    refuse(0, 1.5, "weight 1.5 is outside [0, 1]");
    refuse(0, std::nan(""), "is outside [0, 1]");
}

TEST(FoldGuard, OnlyGuardsTheSection42Rule) {
    const test::CorpusMesh fan = test::makeCapFan(24, 4, 1, 0.5, 6, true);
    EXPECT_TRUE(guard(fan, withRule(FirstLevelRule::Section3)).blends.empty());
    EXPECT_FALSE(guard(fan).blends.empty());
}
