// Refinement structure and the stationary scheme at EPs, each checked against a computation that
// does not use the rule code: counts from the topological rules of Section 3, Lemma 1 on the local
// matrix read out of the produced tables, the n = 4 zero face against the double-knot rule of
// docs/math.md §1, tables composed against sequential application.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/internal/zero_face_rule.h"
#include "far_test_support.h"
#include "local_subdivision_matrix.h"
#include "mesh_generators.h"

using namespace hnuss;
using far::Mesh;
using far::Refiner;
using test::localSubdivisionMatrix;

namespace {

std::string dataPath(const std::string& name) {
    return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name;
}

int eulerCharacteristic(const Mesh& m) { return m.numVertices() - m.numEdges() + m.numFaces(); }

std::vector<double> sortedModuli(const Eigen::MatrixXd& S) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(S);
    std::vector<double> mod;
    for (int i = 0; i < S.rows(); ++i) mod.push_back(std::abs(es.eigenvalues()[i]));
    std::sort(mod.rbegin(), mod.rend());
    return mod;
}

}  // namespace

TEST(Lemma1, EigenvaluesOfTheStationaryMatrixFromTables) {
    std::mt19937 rng(20261214);
    double worstSubdominant = 0;
    for (int n = 3; n <= 8; ++n) {
        if (n == 4) continue;  // valence 4 is regular: no EP
        for (int trial = 0; trial < 6; ++trial) {
            auto d = test::randomSpokeIntervals(n, 3, trial == 0 ? 1.0001 : 100.0, rng);
            test::Fan fan = test::makeFan(n, 3, d);
            Refiner r(Mesh::fromDescriptor(fan.topology));
            r.refineTo(3);
            const Eigen::MatrixXd S = localSubdivisionMatrix(r, 2, n);
            const std::vector<double> mod = sortedModuli(S);
            EXPECT_NEAR(mod[0], 1.0, 1e-10) << "n=" << n;
            EXPECT_NEAR(mod[1], 0.5, 1e-9) << "n=" << n;
            EXPECT_NEAR(mod[2], 0.5, 1e-9) << "n=" << n;
            EXPECT_LT(mod[3], 0.5 - 1e-9) << "n=" << n << " trial " << trial;
            worstSubdominant = std::max(worstSubdominant, mod[3]);
            // The 1/2-eigenspace must be two-dimensional (semisimple), not a Jordan block.
            Eigen::MatrixXd A = S - 0.5 * Eigen::MatrixXd::Identity(4 * n, 4 * n);
            Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
            lu.setThreshold(1e-9);
            EXPECT_EQ(lu.dimensionOfKernel(), 2) << "n=" << n;
            // Stationarity: the next level's local matrix is the same.
            r.refineTo(4);
            const Eigen::MatrixXd S3 = localSubdivisionMatrix(r, 3, n);
            EXPECT_LT((S3 - S).cwiseAbs().maxCoeff(), 1e-12) << "n=" << n;
            // Uniform intervals: 1, 1/2, 1/2, 1/4, 1/4 (docs/math.md §4).
            if (trial == 0) {
                EXPECT_NEAR(mod[3], 0.25, 1e-3) << "n=" << n;
            }
        }
    }
    RecordProperty("worst_lambda4", std::to_string(worstSubdominant));
    std::printf("largest |lambda_4| seen: %.6f\n", worstSubdominant);
}

TEST(ZeroFaceRule, ReducesToDoubleKnotInsertionAtValence4) {
    // docs/math.md §1: a zero-interval edge L-R moves its points by
    // L' = ((dL + 2 dR) L + dL R) / (2 (dL + dR)); the zero quad is its tensor product.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.01, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> d(4);
        for (double& x : d) x = u(rng);
        const std::vector<double> w = far::zeroFaceCornerWeights(d, far::AlphaVariant::Corrected);
        for (int j = 0; j < 4; ++j) {
            auto D = [&](int i) { return d[(i % 4 + 4) % 4]; };
            const double sx = 2 * (D(j) + D(j + 2)), sy = 2 * (D(j + 1) + D(j + 3));
            const double selfX = (2 * D(j + 2) + D(j)) / sx, otherX = D(j) / sx;  // across spoke j+1
            const double selfY = (2 * D(j + 3) + D(j + 1)) / sy, otherY = D(j + 1) / sy;  // across j
            double expected[4] = {};
            expected[j] = selfX * selfY;
            expected[(j + 1) % 4] = otherX * selfY;
            expected[(j + 3) % 4] = selfX * otherY;
            expected[(j + 2) % 4] = otherX * otherY;
            for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[j * 4 + i], expected[i], 1e-14);
        }
        // The printed alpha does not reproduce it for non-uniform intervals (docs/math.md §3).
        if (trial == 0) {
            const std::vector<double> p = far::zeroFaceCornerWeights(d, far::AlphaVariant::Printed);
            double diff = 0;
            for (int i = 0; i < 16; ++i) diff = std::max(diff, std::abs(p[i] - w[i]));
            EXPECT_GT(diff, 1e-6);
        }
    }
}

TEST(Structure, CubeLevelOne) {
    far::ObjData obj = far::readObj(dataPath("cube.obj"));
    Refiner r(Mesh::fromDescriptor(obj.topology));
    r.refineTo(2);
    const Mesh& h = r.hybridMesh();
    // 8 valence-3 EPs -> 8 zero triangles; 12 virtual edges -> 12 strips; 6 faces kept.
    EXPECT_EQ(h.numVertices(), 24);
    std::map<int, int> sizes;
    int zeroFaces = 0, strips = 0;
    for (int f = 0; f < h.numFaces(); ++f) {
        ++sizes[h.faceSize(f)];
        int zeros = 0;
        for (int k = 0; k < h.faceSize(f); ++k) zeros += h.edgeInterval(h.faceEdge(f, k)) == 0.0;
        if (zeros == h.faceSize(f)) ++zeroFaces;
        else if (zeros == 2) ++strips;
    }
    EXPECT_EQ(sizes[3], 8);
    EXPECT_EQ(sizes[4], 18);
    EXPECT_EQ(zeroFaces, 8);
    EXPECT_EQ(strips, 12);
    // Level 1: 24 vertex points + 24 nonzero edges + 6 four-way splits.
    EXPECT_EQ(r.mesh(1).numVertices(), 54);
    for (int l = 0; l <= 2; ++l) EXPECT_EQ(eulerCharacteristic(r.mesh(l)), 2);
    EXPECT_EQ(eulerCharacteristic(h), 2);
}

TEST(Structure, SingleEpFansAndBundledSquares) {
    for (int n = 3; n <= 8; ++n) {
        for (int k : {2, 3}) {
            std::vector<std::vector<double>> d(n, std::vector<double>(k, 1.0));
            test::Fan fan = test::makeFan(n, k, d);
            const Mesh control = Mesh::fromDescriptor(fan.topology);
            Refiner r(control);
            r.refineTo(3);
            const Mesh& h = r.hybridMesh();
            // n spokes of k edges reach the boundary: EP -> n wedges, each of the n(k-1) interior
            // spoke vertices and n boundary ends -> 2 wedges; one strip per virtual edge.
            // (n = 4 is regular: no lines, the hybrid mesh is the control mesh.)
            EXPECT_EQ(h.numVertices(), control.numVertices() + (n == 4 ? 0 : (n - 1) + n * k)) << n;
            EXPECT_EQ(h.numFaces(), control.numFaces() + (n == 4 ? 0 : n * k + 1)) << n;
            int ngons = 0;
            for (int f = 0; f < h.numFaces(); ++f) ngons += h.faceSize(f) == n && n != 4;
            EXPECT_EQ(ngons, n == 4 ? 0 : 1);
            for (int f = 0; f < h.numFaces(); ++f) {
                if (h.faceSize(f) == 4) continue;
                for (int c = 0; c < h.faceSize(f); ++c) EXPECT_EQ(h.edgeInterval(h.faceEdge(f, c)), 0.0);
            }
            // Subsequent levels: a face splits by its nonzero edges (4, 2 or 1 children).
            for (int l = 1; l <= 3; ++l) {
                const Mesh& p = l == 1 ? h : r.mesh(l - 1);
                int nonzeroEdges = 0, four = 0, two = 0, one = 0;
                for (int e = 0; e < p.numEdges(); ++e) nonzeroEdges += p.edgeInterval(e) > 0;
                for (int f = 0; f < p.numFaces(); ++f) {
                    int nz = 0;
                    for (int c = 0; c < p.faceSize(f); ++c) nz += p.edgeInterval(p.faceEdge(f, c)) > 0;
                    (nz == 4 ? four : nz == 2 ? two : one) += 1;
                }
                EXPECT_EQ(r.mesh(l).numVertices(), p.numVertices() + nonzeroEdges + four);
                EXPECT_EQ(r.mesh(l).numFaces(), 4 * four + 2 * two + one);
                EXPECT_EQ(eulerCharacteristic(r.mesh(l)), 1);
            }
        }
    }
    for (int n : {3, 5, 6, 7, 8}) {
        far::ObjData obj = far::readObj(dataPath("square_val" + std::to_string(n) + ".obj"));
        Refiner r(Mesh::fromDescriptor(obj.topology));
        r.refineTo(2);
        int ngons = 0;
        for (int f = 0; f < r.hybridMesh().numFaces(); ++f) ngons += r.hybridMesh().faceSize(f) == n;
        EXPECT_EQ(ngons, 1) << n;
    }
}

TEST(Tables, SequentialEqualsFactorizedAndSumsToOne) {
    const char* meshes[] = {"cube_nonuniform.obj", "closed_ep56.obj", "torus_nonuniform.obj",
                            "grid_open_6x5.obj",   "square_val5_nonuniform.obj",
                            "square_val7_nonuniform.obj", "square_val3.obj"};
    for (const char* name : meshes) {
        far::ObjData obj = far::readObj(dataPath(name));
        Refiner r(Mesh::fromDescriptor(obj.topology));
        r.refineTo(3);
        for (int l = 1; l <= 3; ++l) {
            const auto& t = r.levelTable(l);
            for (int s = 0; s < t.numStencils(); ++s) {
                double sum = 0;
                for (int k = 0; k < t.sizes[s]; ++k) sum += t.weights[t.offsets[s] + k];
                ASSERT_NEAR(sum, 1.0, 1e-13) << name << " level " << l << " stencil " << s;
            }
        }
        const auto seq = far::refinePoints(r, 3, obj.positions, 3);
        const auto fact = far::applyTable(r.factorizedTable(3), obj.positions, 3);
        ASSERT_EQ(seq.size(), fact.size());
        double scale = 1, diff = 0;
        for (size_t i = 0; i < seq.size(); ++i) {
            scale = std::max(scale, std::abs(seq[i]));
            diff = std::max(diff, std::abs(seq[i] - fact[i]));
        }
        EXPECT_LT(diff, 1e-12 * scale) << name;
        const auto ft = r.factorizedTable(3);
        for (int s = 0; s < ft.numStencils(); ++s) {
            double sum = 0;
            for (int k = 0; k < ft.sizes[s]; ++k) sum += ft.weights[ft.offsets[s] + k];
            ASSERT_NEAR(sum, 1.0, 1e-13) << name << " factorized stencil " << s;
        }
    }
}

TEST(Tables, AffineInvariance) {
    far::ObjData obj = far::readObj(dataPath("closed_ep56.obj"));
    Refiner r(Mesh::fromDescriptor(obj.topology));
    r.refineTo(2);
    // x -> A x + b with a fixed non-orthogonal A.
    const double A[3][3] = {{1.3, 0.2, -0.5}, {0.1, 0.7, 0.4}, {-0.3, 0.6, 1.1}};
    const double b[3] = {5.0, -2.0, 0.25};
    auto transform = [&](const std::vector<double>& p) {
        std::vector<double> q(p.size());
        for (size_t v = 0; v < p.size() / 3; ++v)
            for (int i = 0; i < 3; ++i)
                q[3 * v + i] = A[i][0] * p[3 * v] + A[i][1] * p[3 * v + 1] + A[i][2] * p[3 * v + 2] + b[i];
        return q;
    };
    const auto a = far::refinePoints(r, 2, transform(obj.positions), 3);
    const auto c = transform(far::refinePoints(r, 2, obj.positions, 3));
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], c[i], 1e-12);
}

TEST(Tables, HybridWeightsAreConvexOnAUniformFan) {
    // Every first-level point is a convex combination (zero insertion moves a point towards its
    // neighbours, the Section 3 EP rule is a bilinear blend of V, E_i, E_{i+1}, F_i).
    std::vector<std::vector<double>> d(5, std::vector<double>(3, 1.0));
    test::Fan fan = test::makeFan(5, 3, d);
    far::RefineOptions section3;
    section3.firstLevelRule = far::FirstLevelRule::Section3;
    Refiner r(Mesh::fromDescriptor(fan.topology), section3);
    r.refineTo(1);
    const auto& t = r.hybridTable();
    for (int s = 0; s < t.numStencils(); ++s)
        for (int k = 0; k < t.sizes[s]; ++k) EXPECT_GT(t.weights[t.offsets[s] + k], 0.0);
}

// A refined level written out (zero polygons, strips and all) reads back as that level: refining
// it once more gives the next level of the original bit for bit, and its limit at the corners of
// its quads is the original's limit at those vertices (interior EPs, boundary EPs of 3 and 4
// faces, non-uniform intervals). Faces without area are not locations, and say so.
TEST(Refinement, RefinedLevelsWithEpsReloadAsThemselves) {
    std::vector<std::pair<std::string, far::ObjData>> meshes;
    meshes.push_back({"square_val5_nonuniform",
                      far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/square_val5_nonuniform.obj")});
    for (int k : {3, 4}) {
        const test::Fan fan = test::makeHalfFan(k, 0.3, 10.0, 2);
        far::ObjData obj;
        obj.topology = fan.topology;
        obj.positions = fan.positions;
        meshes.push_back({"half fan of " + std::to_string(k) + " sectors", obj});
    }
    for (const auto& [name, obj] : meshes) {
        SCOPED_TRACE(name);
        const Mesh control = Mesh::fromDescriptor(obj.topology);
        far::LimitStencilFactory original(control);
        const_cast<Refiner&>(original.refiner()).refineTo(3);
        const Refiner& r = original.refiner();
        const std::vector<double> level2 = far::refinePoints(r, 2, obj.positions, 3);
        std::ostringstream out;
        far::writeObj(out, r.mesh(2), level2);
        std::istringstream in(out.str());
        const Mesh reloaded = Mesh::fromDescriptor(far::parseObj(in, "level2.obj").topology);
        Refiner again(reloaded);
        again.refineTo(1);
        EXPECT_EQ(far::refinePoints(again, 1, level2, 3), far::refinePoints(r, 3, obj.positions, 3));
        far::LimitStencilFactory limit(reloaded);
        const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(2), obj.positions, 3);
        int quads = 0, noArea = 0;
        for (int f = 0; f < reloaded.numFaces(); ++f) noArea += limit.isHole(f);
        EXPECT_LT(test::reloadedCornerDistance(reloaded, limit, level2, atVertices, &quads), 1e-12);
        EXPECT_GT(noArea, 0);
        EXPECT_EQ(quads, 16 * control.numFaces());  // every control quad's 16 grandchildren
        int strip = 0;
        while (!limit.isHole(strip)) ++strip;
        try {
            limit.create({{strip, 0.5, 0.5}});
            ADD_FAILURE() << "a face without area was evaluated";
        } catch (const far::Error& e) {
            EXPECT_NE(std::string(e.what()).find("has no area"), std::string::npos) << e.what();
        }
    }
}
