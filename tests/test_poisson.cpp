// The Poisson example (examples/poisson): Galerkin solutions on HNUSS and Catmull–Clark bases.
//  1. quadrature: Gauss rules, the EP sub-elements, and errors that do not change with more of them;
//  2. patch test u = x + y on every bundled square mesh, both schemes: exact (isoparametric), and
//     on flat open fans around a boundary EP (whose elements split next to the EP);
//     the functions of interior vertices vanish on the boundary;
//  3. regular mesh: both schemes are the same bicubic B-splines; sin converges at the optimal 4 / 3;
//     exp only at 2.5 / 1.5, limited by the boundary's end condition (see the comment there), and
//     at the optimal rates with a clamped boundary (interval 0 across the outer ring);
//  4. valence 6-8: HNUSS rates against Catmull–Clark's, and the paper's claim (disabled: it fails
//     on these meshes, see the comments); clamped HNUSS against Catmull–Clark's natural boundary.
// Measured values are in examples/poisson/README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "discretization.h"
#include "far/obj_io.h"
#include "mesh_generators.h"
#include "poisson.h"

namespace far = hnuss::far;
namespace poisson = hnuss::poisson;

namespace {

std::string dataPath(const std::string& name) { return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name; }

std::vector<const poisson::Solution*> solutions(const std::vector<std::string>& names) {
    std::vector<const poisson::Solution*> s;
    for (const auto& n : names) s.push_back(&poisson::manufacturedSolution(n));
    return s;
}

// Results of levels first..last of one mesh and scheme.
std::vector<poisson::LevelResult> study(const std::string& mesh, poisson::Scheme scheme, int first, int last,
                                        const std::vector<std::string>& names, poisson::SolveOptions o = {}) {
    const far::ObjData obj = far::readObj(dataPath(mesh));
    std::vector<poisson::LevelResult> out;
    std::unique_ptr<poisson::HnussBasisFamily> family;
    if (scheme == poisson::Scheme::Hnuss) family = std::make_unique<poisson::HnussBasisFamily>(obj);
    for (int l = first; l <= last; ++l) {
        auto d = scheme == poisson::Scheme::Hnuss ? family->atLevel(l) : poisson::catmarkDiscretization(obj, l);
        out.push_back(poisson::solvePoisson(*d, solutions(names), o));
    }
    return out;
}

// Observed rates between the last two levels.
double rateL2(const std::vector<poisson::LevelResult>& r, int s) {
    return std::log2(r[r.size() - 2].errors[s].l2 / r.back().errors[s].l2);
}
double rateH1(const std::vector<poisson::LevelResult>& r, int s) {
    return std::log2(r[r.size() - 2].errors[s].h1 / r.back().errors[s].h1);
}

const std::vector<std::string> kMeshes = {"square_val3.obj", "square_val4.obj", "square_val5.obj",
                                          "square_val6.obj", "square_val7.obj", "square_val8.obj",
                                          "square_val5_nonuniform.obj", "square_val6_nonuniform.obj",
                                          "square_val7_nonuniform.obj"};

std::vector<poisson::Scheme> schemes() {
    std::vector<poisson::Scheme> s{poisson::Scheme::Hnuss};
    if (poisson::haveCatmark()) s.push_back(poisson::Scheme::Catmark);
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. Quadrature

TEST(PoissonQuadrature, GaussLegendreIsExactToDegreeTwoNMinusOne) {
    for (int n = 1; n <= 8; ++n) {
        std::vector<double> x, w;
        poisson::gaussLegendre01(n, x, w);
        for (int degree = 0; degree <= 2 * n - 1; ++degree) {
            double sum = 0;
            for (int i = 0; i < n; ++i) sum += w[i] * std::pow(x[i], degree);
            EXPECT_NEAR(sum, 1.0 / (degree + 1), 1e-15) << "n " << n << " degree " << degree;
        }
    }
}

TEST(PoissonQuadrature, ElementAtAnEpHasThreeSPlusOneSubElements) {
    for (int s : {0, 1, 4}) {
        std::vector<far::LimitLocation> loc;
        std::vector<double> w;
        const far::LimitElement e{3, 0.25, 0.5, 0.25, 1};  // EP at its corner 0, (0.25, 0.5)
        poisson::elementQuadrature(e, 4, s, loc, w);
        ASSERT_EQ(loc.size(), 16u * (3 * s + 1));
        double sum = 0, nearest = 1;
        for (size_t i = 0; i < loc.size(); ++i) {
            sum += w[i];
            EXPECT_EQ(loc[i].face, 3);
            EXPECT_TRUE(loc[i].u > 0.25 && loc[i].u < 0.5 && loc[i].v > 0.5 && loc[i].v < 0.75);
            nearest = std::min(nearest, std::max(loc[i].u - 0.25, loc[i].v - 0.5));
        }
        EXPECT_NEAR(sum, 0.25 * 0.25, 1e-16);
        // The innermost sub-element has side 0.25 / 2^s.
        EXPECT_NEAR(nearest, 0.25 * std::ldexp(1.0, -s) * 0.0694318442029737, 1e-15);
    }
}

TEST(PoissonQuadrature, ChildrenNamedFineAreSplitOnceMore) {
    // Next to a boundary EP (far/limit_elements.h): children 1 and 3 of each ring are bicubic only
    // on their own four children, so each ring has 1 + 4 + 4 sub-elements.
    for (int s : {0, 1, 3}) {
        std::vector<far::LimitLocation> loc;
        std::vector<double> w;
        far::LimitElement e{2, 0.0, 0.0, 0.5, 1};
        e.fineChildren = 2 | 8;
        poisson::elementQuadrature(e, 3, s, loc, w);
        ASSERT_EQ(loc.size(), 9u * (9 * s + 1));
        double sum = 0;
        for (size_t i = 0; i < loc.size(); ++i) {
            sum += w[i];
            EXPECT_TRUE(loc[i].u > 0 && loc[i].u < 0.5 && loc[i].v > 0 && loc[i].v < 0.5);
        }
        EXPECT_NEAR(sum, 0.25, 1e-15);
    }
}

// The error at an EP does not change with more sub-elements than the default (16), and does
// without them (so the subdivision is needed and enough).
TEST(PoissonQuadrature, EpSubdivisionsDoNotLimitTheError) {
    for (poisson::Scheme scheme : schemes()) {
        auto with = [&](int s) {
            poisson::SolveOptions o;
            o.epSubdivisions = s;
            return study("square_val8.obj", scheme, 3, 3, {"sin", "bubble"}, o)[0];
        };
        const auto none = with(0), standard = with(16), more = with(22);
        for (int k = 0; k < 2; ++k) {
            EXPECT_NEAR(standard.errors[k].l2, more.errors[k].l2, 1e-7 * more.errors[k].l2) << schemeName(scheme);
            EXPECT_NEAR(standard.errors[k].h1, more.errors[k].h1, 1e-9 * more.errors[k].h1) << schemeName(scheme);
            EXPECT_GT(std::abs(none.errors[k].l2 - more.errors[k].l2), 1e-2 * more.errors[k].l2) << schemeName(scheme);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Patch test

// HNUSS to the bounds (measured: below 5e-14 in L2 and 5e-13 in H1). Catmull–Clark to
// 1e-9 in L2 (measured up to 1.9e-10 at valence 8, level 0): OpenSubdiv's Bfr ends its exact
// refinement at an EP at depth 15 (the most Far allows) with a Gregory patch, which is not exactly
// the limit nor exactly conforming; the residual falls with that depth (3.7e-9 at depth 12), not
// with more sub-elements, and grows with the valence (lambda > 1/2 amplifies derivatives there).
TEST(PoissonPatchTest, LinearSolutionIsExactOnEveryMeshAndScheme) {
    for (const std::string& mesh : kMeshes)
        for (poisson::Scheme scheme : schemes())
            for (const auto& r : study(mesh, scheme, 0, 2, {"linear"})) {
                const std::string where = mesh + " " + schemeName(scheme) + " level " + std::to_string(r.level);
                EXPECT_LT(r.errors[0].l2, scheme == poisson::Scheme::Hnuss ? 1e-10 : 1e-9) << where;
                EXPECT_LT(r.errors[0].h1, 1e-8) << where;
                // Only boundary vertices' functions are nonzero on the boundary (so fixing their
                // coefficients imposes the Dirichlet data and nothing else).
                EXPECT_LT(r.maxInteriorTrace, 1e-12) << where;
            }
}

// Next to an extraordinary boundary vertex (5 faces, uniform and random intervals up to 10:1) the
// elements' splits (far/limit_elements.h) make the quadrature exact for the linear solution:
// ignoring `fineChildren` gave L2 errors up to 9e-7 and H1 up to 9e-6.
// And with the boundary EP held by a corner tag of 10 (its elements: far/limit_elements.h).
TEST(PoissonPatchTest, LinearSolutionIsExactNextToABoundaryEp) {
    for (double ratio : {1.0, 10.0, -1.0}) {
        const hnuss::test::Fan fan = hnuss::test::makeHalfFan(5, 0.0, std::abs(ratio), 3, 3);
        far::ObjData obj;
        obj.topology = fan.topology;
        obj.positions = fan.positions;
        if (ratio < 0) obj.topology.corners = {{0, 10.0, 0}};  // held
        poisson::HnussBasisFamily family(obj);
        for (int level : {0, 1, 2}) {
            const poisson::LevelResult r = poisson::solvePoisson(*family.atLevel(level), solutions({"linear"}), {});
            const std::string where = "ratio " + std::to_string(ratio) + " level " + std::to_string(level);
            EXPECT_LT(r.errors[0].l2, 1e-10) << where;
            EXPECT_LT(r.errors[0].h1, 1e-8) << where;
            EXPECT_LT(r.maxInteriorTrace, 1e-12) << where;
        }
    }
}

// The clamped meshes (interval 0 across the outer ring; HNUSS only: Catmull–Clark has no knot
// intervals). The ring's faces have no area; the boundary is the side of the next faces in.
TEST(PoissonPatchTest, LinearSolutionIsExactOnTheClampedMeshes) {
    for (int n = 3; n <= 8; ++n) {
        const std::string mesh = "square_val" + std::to_string(n) + "_clamped.obj";
        for (const auto& r : study(mesh, poisson::Scheme::Hnuss, 0, 2, {"linear"})) {
            const std::string where = mesh + " level " + std::to_string(r.level);
            EXPECT_LT(r.errors[0].l2, 1e-10) << where;
            EXPECT_LT(r.errors[0].h1, 1e-8) << where;
            EXPECT_LT(r.maxInteriorTrace, 1e-12) << where;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Regular mesh

TEST(PoissonRegular, BothSchemesAreTheSameBSplinesAndSinIsOptimal) {
    const auto h = study("square_val4.obj", poisson::Scheme::Hnuss, 3, 5, {"sin"});
    EXPECT_NEAR(rateL2(h, 0), 4.0, 0.3);
    EXPECT_NEAR(rateH1(h, 0), 3.0, 0.3);
    if (!poisson::haveCatmark()) GTEST_SKIP() << "no OpenSubdiv: Catmull-Clark not compared";
    const auto c = study("square_val4.obj", poisson::Scheme::Catmark, 3, 5, {"sin"});
    for (size_t l = 0; l < h.size(); ++l) {
        EXPECT_EQ(h[l].dofs, c[l].dofs);
        // Equal up to the rounding of two different evaluations and solves.
        EXPECT_NEAR(h[l].errors[0].l2, c[l].errors[0].l2, 1e-6 * c[l].errors[0].l2);
        EXPECT_NEAR(h[l].errors[0].h1, c[l].errors[0].h1, 1e-6 * c[l].errors[0].h1);
    }
}

// Why exp is not optimal: at an open boundary both schemes extend the net by the mirrored phantom
// P_-1 = 2 P_0 - P_1 (docs/scheme.md "Open boundaries"; OpenSubdiv's boundary patches do the same), so
// every function of the space has a zero second derivative across the boundary in the parameter:
// the natural end condition. exp has u_nn = u / 4 there, which no function of the space matches:
// a layer of width h with an O(1) second-derivative error, O(h^2.5) in L2 and O(h^1.5) in H1.
// sin(pi x) sin(pi y) has u_nn = 0 on the square's sides and is optimal on this grid; on the EP
// meshes the sectors meet the boundary obliquely, u_nt != 0 enters the parameter's second
// derivative, and sin is limited the same way (examples/poisson/README.md).
TEST(PoissonRegular, ExpIsLimitedByTheNaturalEndConditionAtTheBoundary) {
    for (poisson::Scheme scheme : schemes()) {
        const auto r = study("square_val4.obj", scheme, 3, 5, {"exp", "bubble"});
        EXPECT_NEAR(rateL2(r, 0), 2.5, 0.1) << schemeName(scheme);
        EXPECT_NEAR(rateH1(r, 0), 1.5, 0.1) << schemeName(scheme);
        // A solution that vanishes to second order on the boundary is not limited.
        EXPECT_GT(rateL2(r, 1), 3.8) << schemeName(scheme);
        EXPECT_GT(rateH1(r, 1), 2.9) << schemeName(scheme);
    }
}

// The claim (exp within 0.3 of the optimal 4 / 3 on the regular mesh) holds with a
// clamped boundary: square_val4_clamped.obj is square_val4.obj with interval 0 on the strips that
// cross the outer ring of faces, so d_1 = 0 and the mirrored phantom gives a triple knot at the
// boundary, i.e. the open-knot (clamped) cubic B-spline of standard NURBS IGA, with no natural end
// condition (tests/test_nurbs_reproduction.cpp: ZeroEndIntervalIsTheClampedSpline,
// OpenGridClampedAtTheBoundary). Measured at levels 4 -> 5: exp 3.95 / 2.97, sin 3.90 / 2.94.
TEST(PoissonRegular, ClampedBoundaryGivesOptimalExpAndSinRates) {
    const auto r = study("square_val4_clamped.obj", poisson::Scheme::Hnuss, 3, 5, {"exp", "sin"});
    for (int s = 0; s < 2; ++s) {
        EXPECT_NEAR(rateL2(r, s), 4.0, 0.3) << s;
        EXPECT_NEAR(rateH1(r, s), 3.0, 0.3) << s;
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Valence 6-8: HNUSS against Catmull–Clark

class PoissonHighValence : public ::testing::TestWithParam<int> {};

namespace {
// Catmull–Clark's subdominant eigenvalue at an interior vertex of valence n.
double catmarkLambda(int n) {
    const double pi = std::acos(-1.0), c = std::cos(2 * pi / n), h = std::cos(pi / n);
    return (5 + c + h * std::sqrt(18 + 2 * c)) / 16;
}
}  // namespace

// Rates at levels 4 -> 5 (examples/poisson/README.md has levels 0-6). With the bubble, which no
// boundary limits, the rates are those of the EP: an O(h^2) pointwise error (linear precision
// only) on the EP's rings, whose size is h for HNUSS (subdominant eigenvalue 1/2 at every
// valence, Lemma 1) and h^e for Catmull–Clark, e = log2(1 / lambda_n) < 1 (0.787, 0.741, 0.711
// for n = 6, 7, 8): HNUSS tends to 3 (L2) / 2 (H1), Catmull–Clark to 3 e / 2 e (measured to 0.01).
// With sin and exp the boundary caps both at 2.5 / 1.5 (above): HNUSS is at that cap, Catmull–
// Clark's L2 rate falls below it as 3 e < 2.5 takes over; in H1 both stay at the cap (2 e > 1.5
// for n <= 6, 2 e = 1.48 and 1.42 for n = 7, 8: barely below).
TEST_P(PoissonHighValence, HnussRatesExceedCatmullClarks) {
    if (!poisson::haveCatmark()) GTEST_SKIP() << "no OpenSubdiv: Catmull-Clark not compared";
    const int n = GetParam();
    const std::string mesh = "square_val" + std::to_string(n) + ".obj";
    const std::vector<std::string> names = {"sin", "exp", "bubble"};
    const auto h = study(mesh, poisson::Scheme::Hnuss, 4, 5, names);
    const auto c = study(mesh, poisson::Scheme::Catmark, 4, 5, names);
    for (int s = 0; s < 3; ++s) {
        const std::string where = mesh + " " + names[s];
        EXPECT_GT(rateL2(h, s), rateL2(c, s)) << where;
        EXPECT_LT(h.back().errors[s].l2, c.back().errors[s].l2) << where;
        EXPECT_LT(h.back().errors[s].h1, c.back().errors[s].h1) << where;
    }
    for (int s = 0; s < 2; ++s) {  // sin, exp: at the boundary's cap
        EXPECT_NEAR(rateL2(h, s), 2.5, 0.05) << mesh << " " << names[s];
        EXPECT_NEAR(rateH1(h, s), 1.5, 0.05) << mesh << " " << names[s];
        EXPECT_GT(rateH1(h, s), rateH1(c, s) - 0.01) << mesh << " " << names[s];  // equal, or better
    }
    // Boundary-free: the EP rates, HNUSS well above Catmull–Clark's, which match 3 e and 2 e.
    const double e = std::log2(1 / catmarkLambda(n));
    EXPECT_GT(rateL2(h, 2), 2.7) << mesh;
    EXPECT_GT(rateH1(h, 2), 1.85) << mesh;
    EXPECT_NEAR(rateL2(c, 2), 3 * e, 0.05) << mesh;
    EXPECT_NEAR(rateH1(c, 2), 2 * e, 0.05) << mesh;
    EXPECT_GT(rateL2(h, 2), rateL2(c, 2) + 0.4) << mesh;
    EXPECT_GT(rateH1(h, 2), rateH1(c, 2) + 0.3) << mesh;
}

// The paper: "HNUSS converges one order faster than Catmull–Clark" at valence 6-8 with Eqs (14)
// and (15). Not what these meshes give (the boundary caps both schemes); kept as stated.
TEST_P(PoissonHighValence, DISABLED_PaperClaimOneOrderFasterWithSinAndExp) {
    if (!poisson::haveCatmark()) GTEST_SKIP() << "no OpenSubdiv: Catmull-Clark not compared";
    const std::string mesh = "square_val" + std::to_string(GetParam()) + ".obj";
    const auto h = study(mesh, poisson::Scheme::Hnuss, 4, 5, {"sin", "exp"});
    const auto c = study(mesh, poisson::Scheme::Catmark, 4, 5, {"sin", "exp"});
    for (int s = 0; s < 2; ++s) {
        EXPECT_GT(rateL2(h, s), rateL2(c, s) + 0.8) << mesh;
        EXPECT_GT(rateH1(h, s), rateH1(c, s) + 0.8) << mesh;
    }
}

// Clamped boundary (square_val<n>_clamped.obj, HNUSS) against Catmull–Clark on square_val<n>.obj:
// a comparison of different boundary treatments (Catmull–Clark has no knot intervals, so no
// clamped variant: OpenSubdiv keeps its natural, crease-rule boundary), levels 4 -> 5, sin and exp.
// With the boundary's cap gone HNUSS reaches its EP rates 3 / 2 (measured 2.83-2.97 / 1.92-1.99),
// Catmull–Clark stays at its boundary / EP cap (L2 min(2.5, 3 e), H1 1.5): HNUSS ahead by about
// 0.45-0.7 in L2 and 0.45-0.5 in H1, still not "one order".
TEST_P(PoissonHighValence, ClampedHnussRatesExceedCatmullClarksOnTheNaturalBoundary) {
    if (!poisson::haveCatmark()) GTEST_SKIP() << "no OpenSubdiv: Catmull-Clark not compared";
    const int n = GetParam();
    const std::string mesh = "square_val" + std::to_string(n);
    const std::vector<std::string> names = {"sin", "exp"};
    const auto h = study(mesh + "_clamped.obj", poisson::Scheme::Hnuss, 4, 5, names);
    const auto c = study(mesh + ".obj", poisson::Scheme::Catmark, 4, 5, names);
    for (int s = 0; s < 2; ++s) {
        const std::string where = mesh + " " + names[s];
        EXPECT_GT(rateL2(h, s), 2.75) << where;
        EXPECT_GT(rateH1(h, s), 1.85) << where;
        EXPECT_GT(rateL2(h, s), rateL2(c, s) + 0.3) << where;
        EXPECT_GT(rateH1(h, s), rateH1(c, s) + 0.3) << where;
        EXPECT_LT(h.back().errors[s].l2, c.back().errors[s].l2) << where;
        EXPECT_LT(h.back().errors[s].h1, c.back().errors[s].h1) << where;
    }
}

INSTANTIATE_TEST_SUITE_P(Valence, PoissonHighValence, ::testing::Values(6, 7, 8));

// Smooth corners (edge-only): the linear solution is exact there too (far/limit_elements.h flags
// the corners and splits the squares along their edges).
TEST(PoissonPatchTest, LinearSolutionIsExactWithSmoothCorners) {
    hnuss::test::Grid g = hnuss::test::makeGrid(4);
    for (size_t k = 2; k < g.positions.size(); k += 3) g.positions[k] = 0.0;
    g.topology.intervals = {{g.at(0, 0), g.at(1, 0), 2.0, 0}, {g.at(0, 1), g.at(0, 2), 0.6, 0}};
    far::ObjData obj;
    obj.topology = g.topology;
    obj.positions = g.positions;
    obj.boundaryInterpolation = far::BoundaryInterpolation::EdgeOnly;
    poisson::HnussBasisFamily family(obj);
    for (int level : {0, 1, 2}) {
        const poisson::LevelResult r = poisson::solvePoisson(*family.atLevel(level), solutions({"linear"}), {});
        EXPECT_LT(r.errors[0].l2, 1e-10) << "level " << level;
        EXPECT_LT(r.errors[0].h1, 1e-8) << "level " << level;
    }
}

namespace {

// The unit square as an n x n grid with an infinitely sharp crease along column i = c (boundary to
// boundary), and with `turn` a second one along row j = c from the first to the right boundary (a
// T-junction: a corner of the crease).
far::ObjData creasedSquare(int n, int c, bool turn) {
    hnuss::test::Grid g = hnuss::test::makeGrid(n);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            double* p = &g.positions[3 * g.at(i, j)];
            p[0] = double(i) / n, p[1] = double(j) / n, p[2] = 0.0;
        }
    for (int j = 0; j < n; ++j) g.topology.creases.push_back({g.at(c, j), g.at(c, j + 1), 10.0, 0});
    if (turn)
        for (int i = c; i < n; ++i) g.topology.creases.push_back({g.at(i, c), g.at(i + 1, c), 10.0, 0});
    far::ObjData obj;
    obj.topology = g.topology;
    obj.positions = g.positions;
    return obj;
}

}  // namespace

// Infinitely sharp creases: the refined levels have one vertex per side of a crease, and their
// copies of one point are one unknown (examples/poisson/hnuss_basis.cpp), so the space is C0
// across the crease. The linear solution is exact (the two sides agree on the crease: a space
// that kept the copies apart, or tied them wrongly, would not be conforming) and only the outer
// boundary's unknowns are fixed. sin converges, at the rates the natural end condition allows: each
// side of the crease is an open boundary with the mirrored phantom (OpenSubdiv's meaning of an
// infinitely sharp crease), so every function of the space has a zero second derivative across
// it in the parameter, where sin's is -pi^2 sin: the O(h^2.5) / O(h^1.5) layer that exp meets at
// the boundary (PoissonRegular.ExpIsLimitedByTheNaturalEndConditionAtTheBoundary), against 4 and 3
// without the crease.
TEST(PoissonCreases, CopiesAlongAnInfiniteCreaseAreOneUnknown) {
    for (bool turn : {false, true}) {
        const far::ObjData obj = creasedSquare(4, 2, turn);
        poisson::HnussBasisFamily family(obj);
        for (int level : {0, 1, 2}) {
            const poisson::LevelResult r = poisson::solvePoisson(*family.atLevel(level), solutions({"linear"}), {});
            const std::string where = std::string(turn ? "T-junction" : "straight") + " level " + std::to_string(level);
            EXPECT_LT(r.errors[0].l2, 1e-10) << where;
            EXPECT_LT(r.errors[0].h1, 1e-8) << where;
            EXPECT_LT(r.maxInteriorTrace, 1e-12) << where;
        }
        // Unknowns: level 1 of the straight crease's 4 x 4 grid has 9 x 9 vertices and 9 more
        // along the crease (its second side), which are tied back: 81.
        if (!turn) {
            EXPECT_EQ(family.atLevel(1)->numDofs(), 81);
        }
    }
    std::vector<poisson::LevelResult> creased, plain;
    poisson::HnussBasisFamily withCrease(creasedSquare(4, 2, false));
    far::ObjData flat = creasedSquare(4, 2, false);
    flat.topology.creases.clear();
    poisson::HnussBasisFamily without(flat);
    for (int level : {2, 3, 4}) {
        creased.push_back(poisson::solvePoisson(*withCrease.atLevel(level), solutions({"sin"}), {}));
        plain.push_back(poisson::solvePoisson(*without.atLevel(level), solutions({"sin"}), {}));
    }
    std::printf("[ poisson  ] sin on a creased square: L2 rate %.2f, H1 rate %.2f (without the crease %.2f, %.2f)\n",
                rateL2(creased, 0), rateH1(creased, 0), rateL2(plain, 0), rateH1(plain, 0));
    EXPECT_NEAR(rateL2(creased, 0), 2.5, 0.1);
    EXPECT_NEAR(rateH1(creased, 0), 1.5, 0.1);
    EXPECT_NEAR(rateL2(plain, 0), 4.0, 0.3);
    EXPECT_NEAR(rateH1(plain, 0), 3.0, 0.3);
    EXPECT_LT(creased.back().errors[0].h1, creased.front().errors[0].h1 / 8);  // it converges
}
