// Pins the coefficients of the EP rules at valence 5 and above, where NURBS reproduction (valence
// 4) says nothing about them (issue 13): the zero-face rule's α_j (docs/math.md §3: the corrected
// d_j d_{j+1} numerator, not the printed d_{j-1} d_{j+2}) and the Section 4.2 rule's row factors
// c_i (docs/math.md §6). Each test fails under the printed α, resp. under c_i swapped for a
// neighbour's, and computes its expectation from the paper's formulas in the test itself.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "far/internal/eigen_polyhedron_scheme.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "far/internal/section42_rule.h"
#include "mesh_generators.h"

using namespace hnuss;

namespace {

const double kPi = std::acos(-1.0);

double at(const std::vector<double>& d, int i) {
    const int n = static_cast<int>(d.size());
    return d[((i % n) + n) % n];
}

// The zero-face rule as the paper prints it (Section 3, Eq 4), with α_j from docs/math.md §3:
// P̄_j = (P_j + C) / 2 + α_j (-n P_j + Σ_i (1 + 2 cos(2π(j - i)/n)) P_i), C = Σ_i β_i P_i,
// β from Eq 4. Row j over P_0..P_{n-1}; d_j is spoke j, P_j lies between spokes j and j + 1.
Eigen::MatrixXd zeroFaceRule(const std::vector<double>& d, bool printedAlpha) {
    const int n = static_cast<int>(d.size());
    double den = 0;
    for (int j = 0; j < n; ++j) den += (at(d, j) + at(d, j + 2)) * (at(d, j - 1) + at(d, j + 3));
    Eigen::VectorXd beta = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {  // (d_{i-1} + d_{i+3}) (d_i P_{i+1} + d_{i+2} P_i) / den
        beta[(i + 1) % n] += (at(d, i - 1) + at(d, i + 3)) * at(d, i) / den;
        beta[i] += (at(d, i - 1) + at(d, i + 3)) * at(d, i + 2) / den;
    }
    Eigen::MatrixXd S(n, n);
    for (int j = 0; j < n; ++j) {
        const double num = printedAlpha ? at(d, j - 1) * at(d, j + 2) : at(d, j) * at(d, j + 1);
        const double alpha = num / (n * (at(d, j - 1) + at(d, j + 1)) * (at(d, j) + at(d, j + 2)));
        for (int i = 0; i < n; ++i)
            S(j, i) = 0.5 * beta[i] + alpha * (1 + 2 * std::cos(2 * kPi * (j - i) / n)) + (i == j ? 0.5 - n * alpha : 0);
    }
    return S;
}

// The rows of the zero n-gon's corners in the level-2 table of an open fan whose EP has spoke
// intervals d (one strip each): over the level-1 vertices, which must be those corners only.
Eigen::MatrixXd ngonRowsOfTheTables(const std::vector<double>& d) {
    const int n = static_cast<int>(d.size()), k = 4;
    std::vector<std::vector<double>> spokes(n, std::vector<double>(k, 1.0));
    for (int i = 0; i < n; ++i) spokes[i][0] = d[i];
    const test::Fan fan = test::makeFan(n, k, spokes);
    far::Refiner r(far::Mesh::fromDescriptor(fan.topology));
    r.refineTo(2);
    // Level 1 keeps the hybrid numbering's first vertices: the EP's n wedges, wedge i in sector i
    // (between spokes i and i + 1), i.e. the paper's P_i.
    const far::StencilTable<double>& t = r.levelTable(2);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j)
        for (int64_t e = t.offsets[j]; e < t.offsets[j] + t.sizes[j]; ++e) {
            EXPECT_LT(t.indices[e], n) << "corner " << j << " reads a vertex outside the n-gon";
            if (t.indices[e] < n) S(j, t.indices[e]) += t.weights[e];
        }
    return S;
}

}  // namespace

TEST(ZeroFaceAlpha, TheTablesFollowTheCorrectedAlphaAtValence5To8) {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> interval(0.2, 5.0);
    for (int n = 5; n <= 8; ++n)
        for (int trial = 0; trial < 4; ++trial) {
            std::vector<double> d(n);
            for (double& x : d) x = interval(rng);
            const Eigen::MatrixXd tables = ngonRowsOfTheTables(d);
            // Level-1 spokes are half the control ones: the rule is scale invariant.
            EXPECT_LT((tables - zeroFaceRule(d, false)).cwiseAbs().maxCoeff(), 1e-14) << "n " << n;
            // The printed α is a different rule here: the test can tell them apart.
            EXPECT_GT((tables - zeroFaceRule(d, true)).cwiseAbs().maxCoeff(), 1e-3) << "n " << n;
        }
}

TEST(ZeroFaceAlpha, LimitOfTheValence5FaceOfFig9) {
    // d = (10, 1, 1, 1, 1): the zero face's limit point is l · P with l the left eigenvector of
    // eigenvalue 1 of the rule (docs/math.md §5, computed independently with numpy:
    // (.035, .360, .211, .360, .035); Eq 4's β = (.044, .337, .239, .337, .044) is not it).
    // The test iterates the tables' own rows.
    const std::vector<double> d = {10, 1, 1, 1, 1};
    Eigen::MatrixXd S = ngonRowsOfTheTables(d), power = Eigen::MatrixXd::Identity(5, 5);
    for (int k = 0; k < 80; ++k) power = S * power;  // subdominant eigenvalue 1/2 (Lemma 1)
    const double l[5] = {0.0346, 0.3602, 0.2105, 0.3602, 0.0346};
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) EXPECT_NEAR(power(j, i), l[i], 1e-4) << "row " << j;
    // With the printed α it would be (.071, .265, .328, .265, .071).
    Eigen::MatrixXd printed = zeroFaceRule(d, true), p = Eigen::MatrixXd::Identity(5, 5);
    for (int k = 0; k < 80; ++k) p = printed * p;
    EXPECT_GT(std::abs(p(0, 0) - l[0]), 0.03);
}

// Section 4.2, step 2: V̄_i = c_{n+i} [Q M̂ P̂]_{n+i}. Take the 1-ring P whose NURSS step M P is
// the eigen-polyhedron itself (centred at 0): then M̂ P̂ lies in the eigenspace Q projects onto,
// so V̄_i = c_{n+i} F̂_i, and the new points differ by c_{n+i} F̂_i - c_n F̂_0 (the shift of step 3
// is common to all of them). F̂, c from the paper's formulas (Section 4.1; docs/math.md §6):
// c_i = 2 d_i^- / (2 d_i^- + d_i), c_{n+i} = (c_i + c_{i+1}) / 2, d_i^- as in l_i.
TEST(Section42RowFactors, NewPointsAreScaledFacePointsOfTheEigenPolyhedron) {
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> interval(0.5, 2.0);
    int checked = 0;
    for (int n = 5; n <= 8; ++n)
        for (int trial = 0; trial < 6; ++trial) {
            std::vector<double> d(n), a(n);
            for (double& x : d) x = interval(rng);
            for (double& x : a) x = interval(rng);
            far::EpCornerWeights w;
            if (!far::section42EpCornerWeights(d, a, far::AlphaVariant::Corrected, w)) continue;
            const double cosine = std::cos(2 * kPi / n);
            const double gamma = 4 / (cosine + 1 + std::sqrt((cosine + 9) * (cosine + 1)));
            std::vector<double> dMinus(n), c(n);
            for (int i = 0; i < n; ++i) {
                dMinus[i] = (at(d, i - 2) * at(d, i + 1) + at(d, i + 2) * at(d, i - 1)) / (at(d, i - 1) + at(d, i + 1));
                c[i] = 2 * dMinus[i] / (2 * dMinus[i] + d[i]);
            }
            Eigen::MatrixX2d E(n, 2), F(n, 2);
            for (int i = 0; i < n; ++i) {
                const double li = (2 * d[i] + dMinus[i]) / 3;
                E.row(i) << li * std::cos(2 * kPi * i / n), li * std::sin(2 * kPi * i / n);
            }
            for (int i = 0; i < n; ++i) F.row(i) = gamma * (E.row(i) + E.row((i + 1) % n));
            Eigen::MatrixX2d target = Eigen::MatrixX2d::Zero(2 * n + 1, 2);
            target.block(1, 0, n, 2) = E;
            target.block(1 + n, 0, n, 2) = F;
            const Eigen::MatrixXd M = far::nurssMatrix(d, a);
            const Eigen::MatrixX2d P = M.colPivHouseholderQr().solve(target);
            ASSERT_LT((M * P - target).cwiseAbs().maxCoeff(), 1e-10) << "n " << n;
            const int cols = 2 * n + 1;
            const Eigen::MatrixXd W = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                                                   Eigen::RowMajor>>(w.data(), n, cols);
            const Eigen::MatrixX2d X = W * P;
            for (int i = 1; i < n; ++i) {
                const Eigen::RowVector2d expected =
                    0.5 * (c[i] + c[(i + 1) % n]) * F.row(i) - 0.5 * (c[0] + c[1]) * F.row(0);
                EXPECT_LT((X.row(i) - X.row(0) - expected).norm(), 1e-10 * F.norm()) << "n " << n << " i " << i;
                // A neighbour's factor (c_{i-1} + c_i) / 2 is measurably different.
                const Eigen::RowVector2d swapped =
                    0.5 * (c[i] + c[(i + n - 1) % n]) * F.row(i) - 0.5 * (c[0] + c[n - 1]) * F.row(0);
                if (i == 1) {
                    EXPECT_GT((expected - swapped).norm(), 1e-4 * F.norm()) << "n " << n;
                }
            }
            ++checked;
        }
    EXPECT_GE(checked, 20);
}
