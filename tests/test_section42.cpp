// The Section 4.2 first-level rule (far/section42_rule.h) and the local schemes it is built from
// (far/internal/eigen_polyhedron_scheme.h), each checked against a computation outside that code:
// M against the NURSS step of the refiner (nurss_step.cpp), N against its defining property (the
// eigen-polyhedron scaled by λ), both against Catmull–Clark for uniform intervals, the limit point
// C against iterating M once and then N on random points, the HNUSS limit at the EP from the limit
// stencils (which read the stationary matrix out of the tables) against that C, and the tangent
// plane against the eigen-polyhedron scheme's one obtained by iteration.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "far/internal/eigen_polyhedron_scheme.h"
#include "far/internal/first_level_rule.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/internal/nurss_step.h"
#include "far/refiner.h"
#include "far/internal/section42_rule.h"
#include "local_subdivision_matrix.h"
#include "mesh_generators.h"

using namespace hnuss;
using far::AlphaVariant;
using far::FirstLevelRule;
using far::Mesh;
using far::Refiner;

namespace {

constexpr int kValences[] = {3, 5, 6, 7, 8};
const double kPi = std::acos(-1.0);

int wrap(int i, int n) { return ((i % n) + n) % n; }

// Spoke intervals d and the intervals a beyond them, with their fan (3 x 3 quads per sector, so
// that the EP's 1-ring and everything the rules around it need is interior).
struct Case {
    std::vector<double> d, a;
    std::string name;
    test::Fan fan() const {
        std::vector<std::vector<double>> s(d.size());
        for (size_t i = 0; i < d.size(); ++i) s[i] = {d[i], a[i], 1.0};
        return test::makeFan(static_cast<int>(d.size()), 3, s);
    }
};

std::vector<double> logUniform(int n, double ratio, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, std::log(ratio));
    std::vector<double> x(n);
    for (double& v : x) v = std::exp(u(rng));
    return x;
}

// Uniform intervals, then `random` sets with ratios up to 10:1 and two up to 30:1, kept where the
// rule applies (almost all: AppliesToMostRandomIntervals; the others are the policy tests' business).
std::vector<Case> cases(int n, std::mt19937& rng, int random = 5) {
    std::vector<Case> c{{std::vector<double>(n, 1.0), std::vector<double>(n, 1.0), "uniform"}};
    for (int t = 0; t < random + 2; ++t) {
        const double ratio = t < random ? 10.0 : 30.0;
        Case k{logUniform(n, ratio, rng), logUniform(n, ratio, rng),
               "random " + std::to_string(t) + " (ratio " + std::to_string(int(ratio)) + ")"};
        if (far::section42Applicable(k.d, k.a, AlphaVariant::Corrected)) c.push_back(std::move(k));
    }
    return c;
}

std::string str(const std::vector<double>& x) {
    std::string s = "(";
    for (size_t i = 0; i < x.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.4g", i ? ", " : "", x[i]);
        s += buf;
    }
    return s + ")";
}

// The fan's 1-ring around its EP (vertex 0) in the order [V, E_0..E_{n-1}, F_0..F_{n-1}].
std::vector<int> oneRing(int n, int k = 3) {
    std::vector<int> ring{0};
    for (int i = 0; i < n; ++i) ring.push_back(1 + i * k);              // first vertex on spoke i
    for (int i = 0; i < n; ++i) ring.push_back(1 + n * k + i * k * k);  // diagonal of face i
    return ring;
}

// Random 3D positions for every vertex of a fan (the plane layout plus noise).
std::vector<double> randomPositions(const test::Fan& fan, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::vector<double> p = fan.positions;
    for (double& x : p) x += u(rng);
    return p;
}

Eigen::MatrixXd ringPoints(const std::vector<double>& positions, const std::vector<int>& ring) {
    Eigen::MatrixXd P(ring.size(), 3);
    for (size_t r = 0; r < ring.size(); ++r)
        for (int c = 0; c < 3; ++c) P(r, c) = positions[3 * ring[r] + c];
    return P;
}

Eigen::MatrixXd asMatrix(const std::vector<double>& w, int rows, int cols) {
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        w.data(), rows, cols);
}

Eigen::MatrixXd eigenPolyhedronMatrix(const std::vector<double>& d) {
    Eigen::MatrixXd N;
    std::string why;
    EXPECT_TRUE(far::eigenPolyhedronMatrix(d, d, N, &why)) << str(d) << ": " << why;
    return N;
}

// The Catmull–Clark matrix on the 1-ring (face = average of the quad, edge = average of its ends
// and the two new face points, vertex = ((n-3) V + 2 R + Q) / n), built here from those rules.
Eigen::MatrixXd catmullClarkMatrix(int n) {
    const int m = 2 * n + 1;
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m), face = Eigen::MatrixXd::Zero(n, m);
    for (int i = 0; i < n; ++i) {
        face(i, 0) = face(i, 1 + i) = face(i, 1 + wrap(i + 1, n)) = face(i, 1 + n + i) = 0.25;
        S.row(1 + n + i) = face.row(i);
    }
    for (int i = 0; i < n; ++i) {
        S.row(1 + i) = 0.25 * (face.row(i) + face.row(wrap(i - 1, n)));
        S(1 + i, 0) += 0.25;
        S(1 + i, 1 + i) += 0.25;
    }
    S(0, 0) = double(n - 3) / n;
    for (int i = 0; i < n; ++i) {
        S(0, 0) += 2.0 / n * 0.5 / n;  // R = average of the edge midpoints (V + E_i) / 2
        S(0, 1 + i) += 2.0 / n * 0.5 / n;
        S.row(0) += face.row(i) / (n * double(n));
    }
    return S;
}

// The limit point of the eigen-polyhedron scheme on P: M once, then N until the 1-ring collapses.
Eigen::RowVectorXd iteratedLimit(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, Eigen::MatrixXd P) {
    P = M * P;
    for (int k = 0; k < 400; ++k) P = N * P;
    const Eigen::RowVectorXd c = P.row(0);
    EXPECT_LT((P.rowwise() - c).cwiseAbs().maxCoeff(), 1e-12) << "not converged";
    return c;
}

// Unit normal of the eigen-polyhedron scheme's tangent plane at its limit point, by iterating
// M once and then N with the 1-ring re-centred on its vertex point and scaled by 1/λ (N's rows sum
// to 1, so re-centring commutes with it): the differences converge to their λ-eigencomponent
// like (|μ|/λ)^k, μ the next eigenvalue, which must be below λ.
Eigen::Vector3d iteratedNormal(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, double lambda,
                               Eigen::MatrixXd P) {
    P = M * P;
    for (int k = 0; k < 4000; ++k) {
        P = N * P;
        const Eigen::RowVectorXd v = P.row(0);
        P = (P.rowwise() - v) / lambda;
    }
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    for (int i = 1; i < P.rows(); ++i)
        for (int j = i + 1; j < P.rows(); ++j) {
            const Eigen::Vector3d c = Eigen::Vector3d(P.row(i)).cross(Eigen::Vector3d(P.row(j)));
            if (c.norm() > best.norm()) best = c;
        }
    return best.normalized();
}

// Modulus of the largest eigenvalue of N̂ (N on differences to V) other than the double λ.
double nextEigenvalue(const Eigen::MatrixXd& N, double lambda) {
    const int m = static_cast<int>(N.rows()) - 1;
    const Eigen::MatrixXd Nhat = N.bottomRightCorner(m, m) - Eigen::VectorXd::Ones(m) * N.row(0).tail(m);
    const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(Nhat, false).eigenvalues();
    std::vector<std::complex<double>> v(mu.data(), mu.data() + m);
    std::sort(v.begin(), v.end(),
              [&](auto x, auto y) { return std::abs(x - lambda) < std::abs(y - lambda); });
    EXPECT_LT(std::abs(v[1] - lambda), 1e-8) << "λ is not a double eigenvalue";
    double next = 0;
    for (int k = 2; k < m; ++k) next = std::max(next, std::abs(v[k]));
    return next;
}

// Limit position, du, dv at the EP: corner (0, 0) of fan face 0 = (V, E_0, F_0, E_1).
struct EpLimit {
    Eigen::Vector3d position, du, dv;
};
EpLimit limitAtEp(const test::Fan& fan, const std::vector<double>& positions,
                  far::RefineOptions options = {}) {
    far::LimitStencilFactory factory(Mesh::fromDescriptor(fan.topology), options);
    EXPECT_TRUE(factory.refiner().firstLevelFallbacks().empty());
    const far::LimitPoints lp = far::applyLimitTable(factory.create({{0, 0.0, 0.0}}), positions, 3);
    EpLimit e;
    for (int c = 0; c < 3; ++c) {
        e.position[c] = lp.position[c];
        e.du[c] = lp.du[c];
        e.dv[c] = lp.dv[c];
    }
    return e;
}

far::EpCornerWeights section42(const Case& c) {
    far::EpCornerWeights w;
    std::string why;
    EXPECT_TRUE(far::section42EpCornerWeights(c.d, c.a, AlphaVariant::Corrected, w, &why))
        << c.name << " d=" << str(c.d) << ": " << why;
    return w;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The local schemes.

TEST(NurssMatrix, EqualsTheNurssStepOfTheRefinerOnAFan) {
    std::mt19937 rng(41);
    double worst = 0;
    for (int n = 3; n <= 8; ++n)
        for (const Case& c : cases(n, rng, 3)) {
            const test::Fan fan = c.fan();
            const Mesh mesh = Mesh::fromDescriptor(fan.topology);
            const far::SplitResult s = far::nurssStep(mesh);  // vertex, edge, then face points
            const std::vector<int> ring = oneRing(n);
            std::vector<int> rows{0};
            for (int i = 0; i < n; ++i)
                for (int k = 0; k < n; ++k)
                    if (mesh.vertexNeighbor(0, k) == ring[1 + i])
                        rows.push_back(mesh.numVertices() + mesh.vertexEdge(0, k));
            for (int i = 0; i < n; ++i) rows.push_back(mesh.numVertices() + mesh.numEdges() + i * 9);
            ASSERT_EQ(static_cast<int>(rows.size()), 2 * n + 1);
            const Eigen::MatrixXd M = far::nurssMatrix(c.d, c.a);
            for (int r = 0; r < 2 * n + 1; ++r) {
                Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(2 * n + 1);
                double outside = 0;
                for (int k = 0; k < s.table.sizes[rows[r]]; ++k) {
                    const int src = s.table.indices[s.table.offsets[rows[r]] + k];
                    const double w = s.table.weights[s.table.offsets[rows[r]] + k];
                    const auto it = std::find(ring.begin(), ring.end(), src);
                    if (it == ring.end()) outside += std::abs(w);
                    else row[it - ring.begin()] += w;
                }
                EXPECT_EQ(outside, 0.0) << "n=" << n << " row " << r;
                const double err = (row - M.row(r)).cwiseAbs().maxCoeff();
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-14) << "n=" << n << " " << c.name << " row " << r;
            }
        }
    std::printf("M vs the NURSS step: max |difference| %.2e\n", worst);
}

// Which corner a quad's corner list starts at is a labelling, not geometry: the NURSS step's
// face and vertex points must not depend on it (Eq 5 is written from the EP's side of a face).
TEST(NurssMatrix, NurssStepDoesNotDependOnTheFirstCornerOfEachQuad) {
    std::mt19937 rng(43);
    double worst = 0;
    for (int n : {3, 5, 6, 7})
        for (const Case& c : cases(n, rng, 2)) {
            const test::Fan fan = c.fan();
            const Mesh mesh = Mesh::fromDescriptor(fan.topology);
            const int nv = mesh.numVertices();
            std::vector<double> pts(3 * static_cast<size_t>(nv));
            std::uniform_real_distribution<double> u(-1, 1);
            for (double& x : pts) x = u(rng);
            auto pointsOf = [&](const Mesh& m) {
                const far::SplitResult s = far::nurssStep(m);  // vertex, edge, then face points
                const std::vector<double> q = far::applyTable(s.table, pts, 3);
                std::vector<double> out(q.begin(), q.begin() + 3 * nv);  // vertex points
                const size_t faces = 3 * (static_cast<size_t>(nv) + m.numEdges());
                out.insert(out.end(), q.begin() + static_cast<std::ptrdiff_t>(faces), q.end());
                return out;
            };
            const std::vector<double> reference = pointsOf(mesh);
            for (int shift = 1; shift < 4; ++shift) {
                far::TopologyDescriptor rotated = fan.topology;
                for (size_t f = 0; f < rotated.faceVertexCounts.size(); ++f)
                    std::rotate(rotated.faceVertexIndices.begin() + 4 * f,
                                rotated.faceVertexIndices.begin() + 4 * f + shift,
                                rotated.faceVertexIndices.begin() + 4 * f + 4);
                const std::vector<double> got = pointsOf(Mesh::fromDescriptor(rotated));
                ASSERT_EQ(got.size(), reference.size());
                double err = 0;
                for (size_t i = 0; i < got.size(); ++i) err = std::max(err, std::abs(got[i] - reference[i]));
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-14) << "n=" << n << " " << c.name << " shift " << shift;
            }
        }
    std::printf("NURSS step, corners rotated: max |difference| %.2e\n", worst);
}

TEST(EigenPolyhedronMatrix, ScalesTheEigenPolyhedronByLambda) {
    std::mt19937 rng(42);
    double worst = 0;
    for (int n = 3; n <= 8; ++n)
        for (const Case& c : cases(n, rng)) {
            const Eigen::MatrixXd N = eigenPolyhedronMatrix(c.d);
            const Eigen::MatrixX2d hat = far::eigenPolyhedron(c.d);
            const double lambda = far::eigenPolyhedronLambda(n);
            // Eqs 9 and 13: N P̂ = V̄ + λ P̂ row by row, V̄ = the new vertex point.
            const Eigen::MatrixX2d image = N * hat;
            const Eigen::RowVector2d newV = image.row(0);
            const Eigen::MatrixX2d expected = (lambda * hat).rowwise() + newV;
            const double err = (image - expected).cwiseAbs().maxCoeff();
            worst = std::max(worst, err);
            EXPECT_LT(err, 1e-12) << "n=" << n << " " << c.name;
            EXPECT_LT((N.rowwise().sum().array() - 1).abs().maxCoeff(), 1e-13);
        }
    // λ is Catmull–Clark's subdominant eigenvalue (5 + c + cos(π/n) sqrt(2 (9 + c))) / 16.
    for (int n = 3; n <= 12; ++n) {
        const double c = std::cos(2 * kPi / n);
        const double catmullClark = (5 + c + std::cos(kPi / n) * std::sqrt(2 * (9 + c))) / 16;
        EXPECT_NEAR(far::eigenPolyhedronLambda(n), catmullClark, 1e-15) << n;
    }
    std::printf("N P̂ - (V̄ + λ P̂): max %.2e\n", worst);
}

TEST(EigenPolyhedronMatrix, UniformIntervalsGiveCatmullClark) {
    for (int n = 3; n <= 8; ++n) {
        const std::vector<double> one(n, 1.0), two(n, 2.0);
        const Eigen::MatrixXd cc = catmullClarkMatrix(n);
        EXPECT_LT((far::nurssMatrix(one, one) - cc).cwiseAbs().maxCoeff(), 1e-15) << n;
        EXPECT_LT((eigenPolyhedronMatrix(one) - cc).cwiseAbs().maxCoeff(), 1e-14) << n;
        EXPECT_LT((eigenPolyhedronMatrix(two) - cc).cwiseAbs().maxCoeff(), 1e-14) << n;
    }
}

TEST(EigenPolyhedronMatrix, IsTensorKnotInsertionAtValence4) {
    // M(d, a) at n = 4 is the tensor rule (the NURSS-step test pins it); N(d, d) must equal it.
    std::mt19937 rng(43);
    for (int t = 0; t < 20; ++t) {
        const std::vector<double> d = logUniform(4, 10.0, rng);
        EXPECT_LT((eigenPolyhedronMatrix(d) - far::nurssMatrix(d, d)).cwiseAbs().maxCoeff(), 1e-13)
            << str(d);
    }
}

// ---------------------------------------------------------------------------------------------
// The rule.

TEST(Section42, WeightsSumToOneAndAreAffineInvariant) {
    std::mt19937 rng(44);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Matrix3d A;
    A << 1.3, 0.2, -0.5, 0.1, 0.7, 0.4, -0.3, 0.6, 1.1;
    const Eigen::RowVector3d b(5.0, -2.0, 0.25);
    double worstSum = 0, worstAffine = 0;
    for (int n : kValences)
        for (const Case& c : cases(n, rng)) {
            const Eigen::MatrixXd W = asMatrix(section42(c), n, 2 * n + 1);
            worstSum = std::max(worstSum, (W.rowwise().sum().array() - 1).abs().maxCoeff());
            Eigen::MatrixXd P(2 * n + 1, 3);
            for (int r = 0; r < P.rows(); ++r)
                for (int k = 0; k < 3; ++k) P(r, k) = u(rng);
            const Eigen::MatrixXd moved = (P * A.transpose()).rowwise() + b;
            const Eigen::MatrixXd lhs = W * moved, rhs = ((W * P) * A.transpose()).rowwise() + b;
            worstAffine = std::max(worstAffine, (lhs - rhs).cwiseAbs().maxCoeff());
        }
    EXPECT_LT(worstSum, 1e-12);
    EXPECT_LT(worstAffine, 1e-12);
    std::printf("row sums - 1: max %.2e; affine: max %.2e\n", worstSum, worstAffine);
}

TEST(Section42, DoesNotDependOnWhereTheIndicesStartOrTheirOrientation) {
    std::mt19937 rng(45);
    for (int n : kValences)
        for (const Case& c : cases(n, rng, 2)) {
            const int cols = 2 * n + 1;
            const Eigen::MatrixXd W = asMatrix(section42(c), n, cols);
            for (int shift : {1, 2}) {
                // Spoke i of the rotated labelling is spoke i + shift.
                Case r{c.d, c.a, c.name};
                for (int i = 0; i < n; ++i) {
                    r.d[i] = c.d[wrap(i + shift, n)];
                    r.a[i] = c.a[wrap(i + shift, n)];
                }
                const Eigen::MatrixXd R = asMatrix(section42(r), n, cols);
                double err = 0;
                for (int i = 0; i < n; ++i) {
                    const int j = wrap(i + shift, n);
                    err = std::max(err, std::abs(R(i, 0) - W(j, 0)));
                    for (int k = 0; k < n; ++k) {
                        const int kk = wrap(k + shift, n);
                        err = std::max(err, std::abs(R(i, 1 + k) - W(j, 1 + kk)));
                        err = std::max(err, std::abs(R(i, 1 + n + k) - W(j, 1 + n + kk)));
                    }
                }
                EXPECT_LT(err, 1e-12) << "n=" << n << " " << c.name << " rotated by " << shift;
            }
            // Reflection: spoke i -> spoke -i; face i (spokes i, i+1) -> face -i-1; P^{0,0}_i too.
            Case m{c.d, c.a, c.name};
            for (int i = 0; i < n; ++i) {
                m.d[i] = c.d[wrap(-i, n)];
                m.a[i] = c.a[wrap(-i, n)];
            }
            const Eigen::MatrixXd R = asMatrix(section42(m), n, cols);
            double err = 0;
            for (int i = 0; i < n; ++i) {
                const int j = wrap(-i - 1, n);
                err = std::max(err, std::abs(R(i, 0) - W(j, 0)));
                for (int k = 0; k < n; ++k) {
                    err = std::max(err, std::abs(R(i, 1 + k) - W(j, 1 + wrap(-k, n))));
                    err = std::max(err, std::abs(R(i, 1 + n + k) - W(j, 1 + n + wrap(-k - 1, n))));
                }
            }
            EXPECT_LT(err, 1e-12) << "n=" << n << " " << c.name << " reflected";
        }
}

TEST(Section42, ValenceFourKeepsTheTensorRule) {
    // Double-knot insertion at V (docs/math.md §1): the copy towards E_{i+1} moves by
    // p = d_{i-1} / (d_{i-1} + d_{i+1} + a_{i+1}), towards E_i by q = d_{i+2} / (d_{i+2} + d_i + a_i).
    std::mt19937 rng(46);
    for (int t = 0; t < 20; ++t) {
        const std::vector<double> d = logUniform(4, 10.0, rng), a = logUniform(4, 10.0, rng);
        std::string fallback = "unset";
        const far::EpCornerWeights w =
            far::epCornerWeights(FirstLevelRule::Section42, AlphaVariant::Corrected, d, a, &fallback);
        EXPECT_EQ(fallback, "") << "valence 4 is not a fallback";
        for (int i = 0; i < 4; ++i) {
            auto D = [&](int k) { return d[wrap(k, 4)]; };
            const double p = D(i - 1) / (D(i - 1) + D(i + 1) + a[wrap(i + 1, 4)]);
            const double q = D(i + 2) / (D(i + 2) + D(i) + a[i]);
            std::vector<double> expected(9, 0.0);
            expected[0] = (1 - p) * (1 - q);
            expected[1 + i] = (1 - p) * q;
            expected[1 + wrap(i + 1, 4)] = p * (1 - q);
            expected[5 + i] = p * q;
            for (int k = 0; k < 9; ++k) EXPECT_NEAR(w[i * 9 + k], expected[k], 1e-15) << str(d);
        }
        std::string why;
        EXPECT_FALSE(far::section42Applicable(d, a, AlphaVariant::Corrected, &why));
        EXPECT_NE(why.find("valence 4"), std::string::npos) << why;
    }
}

TEST(Section42, LimitAtTheEpIsTheEigenPolyhedronLimit) {
    std::mt19937 rng(47);
    double worstWeights = 0, worstRefined = 0;
    for (int n : kValences)
        for (const Case& c : cases(n, rng, 4)) {
            const test::Fan fan = c.fan();
            const std::vector<double> pos = randomPositions(fan, rng);
            const Eigen::MatrixXd P = ringPoints(pos, oneRing(n));
            const double size = P.cwiseAbs().maxCoeff();
            // C independently: NURSS once, then N until the 1-ring collapses.
            const Eigen::RowVectorXd C =
                iteratedLimit(far::nurssMatrix(c.d, c.a), eigenPolyhedronMatrix(c.d), P);
            // C as the rule computes it (L0 M).
            std::vector<double> cw;
            std::string why;
            ASSERT_TRUE(far::eigenPolyhedronLimitWeights(c.d, c.a, cw, &why)) << why;
            const Eigen::RowVectorXd Cw = Eigen::Map<const Eigen::RowVectorXd>(cw.data(), cw.size()) * P;
            worstWeights = std::max(worstWeights, (Cw - C).cwiseAbs().maxCoeff() / size);
            // The HNUSS limit at the EP with the default (Section 4.2) rule.
            const EpLimit e = limitAtEp(fan, pos);
            const double err = (e.position.transpose() - C).cwiseAbs().maxCoeff() / size;
            worstRefined = std::max(worstRefined, err);
            EXPECT_LT(err, 1e-11) << "n=" << n << " " << c.name << " d=" << str(c.d)
                                  << " a=" << str(c.a);
            // Step 3 uses the zero-face limit of the α in use: the printed α keeps C too.
            far::RefineOptions printed;
            printed.alpha = AlphaVariant::Printed;
            const EpLimit p = limitAtEp(fan, pos, printed);
            EXPECT_LT((p.position.transpose() - C).cwiseAbs().maxCoeff() / size, 1e-11)
                << "printed alpha, n=" << n << " " << c.name;
        }
    EXPECT_LT(worstWeights, 1e-12);
    std::printf("C: L0 M vs iteration %.2e; HNUSS limit at the EP vs iteration %.2e (relative)\n",
                worstWeights, worstRefined);
}

TEST(Section42, UniformIntervalsGiveTheCatmullClarkLimitPoint) {
    // For uniform intervals M and N are Catmull–Clark, whose limit point of a valence-n vertex is
    // (n^2 V + 4 Σ E_i + Σ F_i) / (n (n + 5)).
    std::mt19937 rng(48);
    for (int n : kValences) {
        const Case c{std::vector<double>(n, 1.0), std::vector<double>(n, 1.0), "uniform"};
        const test::Fan fan = c.fan();
        const std::vector<double> pos = randomPositions(fan, rng);
        const Eigen::MatrixXd P = ringPoints(pos, oneRing(n));
        Eigen::RowVector3d cc = n * n * P.row(0);
        for (int i = 0; i < n; ++i) cc += 4 * P.row(1 + i) + P.row(1 + n + i);
        cc /= n * (n + 5.0);
        const EpLimit e = limitAtEp(fan, pos);
        EXPECT_LT((e.position.transpose() - cc).cwiseAbs().maxCoeff(), 1e-12) << n;
        // The Section 3 rule's limit is another point (it equals Catmull–Clark's at n = 4 only).
        far::RefineOptions s3;
        s3.firstLevelRule = FirstLevelRule::Section3;
        EXPECT_GT((limitAtEp(fan, pos, s3).position.transpose() - cc).norm(), 1e-4) << n;
    }
}

TEST(Section42, PointsLieInTheEigenPolyhedronTangentPlane) {
    std::mt19937 rng(49);
    double worstPlane = 0, worstNormal = 0, worstRatio = 0;
    int compared = 0;
    for (int n : kValences)
        for (const Case& c : cases(n, rng, 4)) {
            const Eigen::MatrixXd N = eigenPolyhedronMatrix(c.d);
            const double lambda = far::eigenPolyhedronLambda(n);
            const double ratio = nextEigenvalue(N, lambda) / lambda;
            // Only where λ dominates is the λ-plane that scheme's tangent plane (and can be found
            // by iteration); 4000 steps resolve it to 1e-10 while the ratio is below 0.994.
            if (ratio > 0.99) continue;
            worstRatio = std::max(worstRatio, ratio);
            ++compared;
            const test::Fan fan = c.fan();
            const std::vector<double> pos = randomPositions(fan, rng);
            const Eigen::MatrixXd P = ringPoints(pos, oneRing(n));
            const Eigen::Vector3d normal = iteratedNormal(far::nurssMatrix(c.d, c.a), N, lambda, P);
            const Eigen::RowVectorXd C = iteratedLimit(far::nurssMatrix(c.d, c.a), N, P);
            const Eigen::MatrixXd P00 = asMatrix(section42(c), n, 2 * n + 1) * P;
            for (int i = 0; i < n; ++i) {
                const Eigen::Vector3d v = (P00.row(i) - C).transpose();
                worstPlane = std::max(worstPlane, std::abs(v.dot(normal)) / v.norm());
            }
            // The HNUSS surface's normal at the EP is that normal too.
            const EpLimit e = limitAtEp(fan, pos);
            const Eigen::Vector3d hnussNormal = e.du.cross(e.dv).normalized();
            worstNormal = std::max(worstNormal, hnussNormal.cross(normal).norm());
        }
    EXPECT_GT(compared, 20);
    EXPECT_LT(worstPlane, 1e-8);
    EXPECT_LT(worstNormal, 1e-8);
    std::printf("%d cases (|mu|/lambda up to %.3f): P00 - C off the plane %.2e, normals apart %.2e\n",
                compared, worstRatio, worstPlane, worstNormal);
}

TEST(Section42, Lemma1HoldsOnTheTablesItProduces) {
    // The first-level rule does not enter S_n; check it on the tables of the default scheme.
    std::mt19937 rng(50);
    for (int n : kValences)
        for (const Case& c : cases(n, rng, 2)) {
            const test::Fan fan = c.fan();
            Refiner r(Mesh::fromDescriptor(fan.topology));
            r.refineTo(3);
            EXPECT_TRUE(r.firstLevelFallbacks().empty());
            const Eigen::MatrixXd S = test::localSubdivisionMatrix(r, 2, n);
            const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(S, false).eigenvalues();
            std::vector<double> mod;
            for (int k = 0; k < ev.size(); ++k) mod.push_back(std::abs(ev[k]));
            std::sort(mod.rbegin(), mod.rend());
            EXPECT_NEAR(mod[0], 1.0, 1e-10) << n << " " << c.name;
            EXPECT_NEAR(mod[1], 0.5, 1e-9) << n << " " << c.name;
            EXPECT_NEAR(mod[2], 0.5, 1e-9) << n << " " << c.name;
            EXPECT_LT(mod[3], 0.5 - 1e-9) << n << " " << c.name;
            Eigen::FullPivLU<Eigen::MatrixXd> lu(S - 0.5 * Eigen::MatrixXd::Identity(4 * n, 4 * n));
            lu.setThreshold(1e-9);
            EXPECT_EQ(lu.dimensionOfKernel(), 2) << n << " " << c.name;
        }
}

TEST(Section42, DiffersFromTheSection3Limit) {
    // The paper's valence-5 configuration (Fig. 9: one spoke line of interval 10, the others 1).
    const Case c{{10, 1, 1, 1, 1}, {10, 1, 1, 1, 1}, "fig 9"};
    std::mt19937 rng(51);
    const test::Fan fan = c.fan();
    const std::vector<double> pos = randomPositions(fan, rng);
    far::RefineOptions s3;
    s3.firstLevelRule = FirstLevelRule::Section3;
    const Eigen::Vector3d c42 = limitAtEp(fan, pos).position, c3 = limitAtEp(fan, pos, s3).position;
    const Eigen::MatrixXd P = ringPoints(pos, oneRing(5));
    const double spoke = (P.row(1) - P.row(0)).norm();
    std::vector<double> cw;
    ASSERT_TRUE(far::eigenPolyhedronLimitWeights(c.d, c.a, cw));
    std::printf("n=5 d=%s: limit weight of V %.4f (Section 4.2); |C42 - C3| = %.3f x |E_0 - V|\n",
                str(c.d).c_str(), cw[0], (c42 - c3).norm() / spoke);
    EXPECT_GT((c42 - c3).norm(), 1e-3 * spoke);
}

// ---------------------------------------------------------------------------------------------
// Where the rule cannot be applied.

TEST(Section42Policy, UnstableEigenPolyhedronSchemeFallsBackToSection3) {
    const std::vector<double> d{10, 1, 10, 1, 1};
    std::string why;
    EXPECT_FALSE(far::section42Applicable(d, d, AlphaVariant::Corrected, &why));
    EXPECT_NE(why.find("unstable"), std::string::npos) << why;
    std::string fallback;
    const far::EpCornerWeights w =
        far::epCornerWeights(FirstLevelRule::Section42, AlphaVariant::Corrected, d, d, &fallback);
    EXPECT_EQ(fallback, why);
    EXPECT_EQ(w, far::section3EpCornerWeights(d, d));

    // Through the refiner: the EP is listed, its stencils are the Section 3 ones, all finite.
    const Case c{d, d, "unstable"};
    const test::Fan fan = c.fan();
    Refiner r42(Mesh::fromDescriptor(fan.topology));
    far::RefineOptions s3;
    s3.firstLevelRule = FirstLevelRule::Section3;
    Refiner r3(Mesh::fromDescriptor(fan.topology), s3);
    r42.refineTo(2);
    r3.refineTo(2);
    ASSERT_EQ(r42.firstLevelFallbacks().size(), 1u);
    EXPECT_EQ(r42.firstLevelFallbacks()[0].vertex, 0);
    EXPECT_EQ(r42.firstLevelFallbacks()[0].reason, why);
    EXPECT_TRUE(r3.firstLevelFallbacks().empty());
    EXPECT_EQ(r42.hybridTable().weights, r3.hybridTable().weights);
    for (double x : r42.levelTable(2).weights) EXPECT_TRUE(std::isfinite(x));
}

TEST(Section42Policy, EveryReasonIsReportedAndNoneGivesNaN) {
    struct Bad {
        std::vector<double> d, a;
        const char* reason;
    };
    const std::vector<Bad> bad = {
        {{100, 1, 10, 1, 1}, {1, 1, 1, 1, 1}, "Eq 13"},          // no real root
        {{100, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 1, 1}, "Eq 9"},      // no real root
        {{100, 1, 1, 1, 1}, {1, 1, 1, 1, 1}, "unstable"},        // spectral radius 3.4
        {{1, 0, 1, 1, 1}, {1, 1, 1, 1, 1}, "not positive"},      // zero spoke interval
        {{1, 1, 1, 1, 1}, {1, -1, 1, 1, 1}, "negative"},
        {{1, 1, 1, 1}, {1, 1, 1, 1}, "valence 4"},
    };
    for (const Bad& b : bad) {
        std::string why;
        EXPECT_FALSE(far::section42Applicable(b.d, b.a, AlphaVariant::Corrected, &why)) << str(b.d);
        EXPECT_NE(why.find(b.reason), std::string::npos) << str(b.d) << ": " << why;
        far::EpCornerWeights w{42.0};
        EXPECT_FALSE(far::section42EpCornerWeights(b.d, b.a, AlphaVariant::Corrected, w));
        EXPECT_EQ(w, far::EpCornerWeights{42.0}) << "weights touched on failure";
        if (b.d[1] > 0) {
            const far::EpCornerWeights s =
                far::epCornerWeights(FirstLevelRule::Section42, AlphaVariant::Corrected, b.d, b.a);
            for (double x : s) EXPECT_TRUE(std::isfinite(x)) << str(b.d);
        }
    }
    // Stable, but λ is not dominant: applied (the λ-plane guides; documented in section42_rule.h).
    const std::vector<double> d{10, 1, 10, 1, 1, 1};
    EXPECT_GT(nextEigenvalue(eigenPolyhedronMatrix(d), far::eigenPolyhedronLambda(6)), 0.7);
    EXPECT_TRUE(far::section42Applicable(d, d, AlphaVariant::Corrected));
}

TEST(Section42Policy, AppliesToMostRandomIntervals) {
    // 2000 random interval sets per valence with ratios up to 10:1: the rule applies to all but a
    // few (an unstable eigen-polyhedron scheme, seen at n = 8 only, about 1 in 1000).
    std::mt19937 rng(52);
    for (int n : kValences) {
        int refused = 0;
        for (int t = 0; t < 2000; ++t) {
            const std::vector<double> d = logUniform(n, 10.0, rng), a = logUniform(n, 10.0, rng);
            std::string why;
            if (far::section42Applicable(d, a, AlphaVariant::Corrected, &why)) continue;
            ++refused;
            EXPECT_NE(why.find("unstable"), std::string::npos)
                << "n=" << n << " d=" << str(d) << ": " << why;
        }
        EXPECT_LE(refused, 10) << n;
        std::printf("n=%d: %d of 2000 random interval sets (up to 10:1) fall back\n", n, refused);
    }
}
