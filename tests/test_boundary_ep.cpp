// Extraordinary boundary vertices (boundary vertices with k >= 3 faces) through refinement
// (docs/math.md §8): the boundary stays the B-spline of the boundary polygon (Cox–de Boor on the
// refined boundary against the control boundary, tests/bspline_reference.h, which uses nothing
// from far/), the zero k-gon's corner rule has the eigenvalues it is designed for (read from the
// refinement tables), the whole local scheme has 1/2 dominant, the refined nets of open fans with
// random intervals do not fold, and the limit there (limit stencils, as at interior EPs) is the
// boundary's B-spline on the boundary, the limit of refinement, watertight and G1 at the EP.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bspline_reference.h"
#include "mesh_generators.h"
#include "examples/shape/catmark_samples.h"
#include "examples/shape/fold_measure.h"
#include "examples/shape/shape_corpus.h"
#include "far/error.h"
#include "far/limit_holes.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "far/topology_descriptor.h"

using namespace hnuss;
using far::Mesh;
using far::Refiner;

namespace {

const double kPi = std::acos(-1.0);

using test::Fan;

Fan halfFan(int k, double h, double ratio, unsigned seed, int g = 2, double turn = kPi) {
    return test::makeHalfFan(k, h, ratio, seed, g, turn);
}

// An open triangle mesh: a disk of 6 + 12 triangles around a valence-6 centre on a paraboloid;
// its boundary vertices have 3 triangles or 2.
Fan triangleDisk() {
    Fan disk;
    far::TopologyDescriptor& d = disk.topology;
    std::vector<double>& p = disk.positions;
    p = {0, 0, 0};
    for (int ring = 1; ring <= 2; ++ring)
        for (int i = 0; i < 6 * ring; ++i) {
            const double r = 0.5 * ring, t = 2 * kPi * i / (6 * ring);
            p.insert(p.end(), {r * std::cos(t), r * std::sin(t), 0.2 * r * r});
        }
    d.numVertices = 19;
    const auto tri = [&](int a, int b, int c) {
        d.faceVertexCounts.push_back(3);
        d.faceVertexIndices.insert(d.faceVertexIndices.end(), {a, b, c});
    };
    for (int i = 0; i < 6; ++i) tri(0, 1 + i, 1 + (i + 1) % 6);
    for (int i = 0; i < 6; ++i) {
        const int a = 1 + i, b = 1 + (i + 1) % 6, o = 7 + 2 * i;
        tri(a, o, o + 1);
        tri(a, o + 1, b);
        tri(b, o + 1, 7 + (2 * i + 2) % 12);
    }
    return disk;
}

// The boundary chain from the vertex at (x0, 0) to the one at (-x0, 0) along the x axis.
std::vector<int> axisChain(const Mesh& m, const std::vector<double>& p, double x0) {
    int start = -1;
    for (int v = 0; v < m.numVertices(); ++v)
        if (m.isBoundaryVertex(v) && std::abs(p[3 * v] - x0) < 1e-12 && std::abs(p[3 * v + 1]) < 1e-12) start = v;
    std::vector<int> chain = {start};
    if (start < 0) return chain;
    int prev = -1, cur = start;
    while (std::abs(p[3 * cur] + x0) > 1e-12) {
        int next = -1;
        for (int slot : {0, m.valence(cur) - 1}) {
            const int w = m.vertexNeighbor(cur, slot);
            if (w != prev && std::abs(p[3 * w + 1]) < 1e-12) next = w;
        }
        if (next < 0 || chain.size() > static_cast<size_t>(m.numVertices())) return {};
        prev = cur;
        cur = next;
        chain.push_back(cur);
    }
    return chain;
}

bspline_ref::Curve chainCurve(const Mesh& m, const std::vector<double>& p, const std::vector<int>& chain) {
    std::vector<double> pts, iv;
    for (size_t i = 0; i < chain.size(); ++i) {
        pts.insert(pts.end(), {p[3 * chain[i]], p[3 * chain[i] + 1], p[3 * chain[i] + 2]});
        if (i > 0) {
            int e = -1;
            for (int s = 0; s < m.valence(chain[i]); ++s)
                if (m.vertexNeighbor(chain[i], s) == chain[i - 1]) e = m.vertexEdge(chain[i], s);
            iv.push_back(m.edgeInterval(e));
        }
    }
    return bspline_ref::extendOpen(pts, static_cast<int>(chain.size()), 3, iv);
}

TEST(BoundaryEp, TheBoundaryIsTheBSplineOfTheBoundaryPolygon) {
    for (int k = 3; k <= 7; ++k)
        for (unsigned seed : {1u, 2u}) {
            SCOPED_TRACE("k = " + std::to_string(k) + ", seed " + std::to_string(seed));
            const Fan fan = halfFan(k, 0.3, 10.0, seed);
            const Mesh control = Mesh::fromDescriptor(fan.topology);
            Refiner refiner(control);
            constexpr int kLevel = 3;
            refiner.refineTo(kLevel);
            const std::vector<double> refined = far::refinePoints(refiner, kLevel, fan.positions, 3);
            const std::vector<int> c0 = axisChain(control, fan.positions, 1.0);
            const std::vector<int> cL = axisChain(refiner.mesh(kLevel), refined, 1.0);
            ASSERT_EQ(c0.size(), 5u);
            ASSERT_GT(cL.size(), 8u * 4);
            const bspline_ref::Curve a = chainCurve(control, fan.positions, c0);
            const bspline_ref::Curve b = chainCurve(refiner.mesh(kLevel), refined, cL);
            const int na = a.numPoints(), nb = b.numPoints();
            // Each split halves every interval into two: the knot domain stays the same.
            ASSERT_NEAR(b.knots[nb - 1] - b.knots[2], a.knots[na - 1] - a.knots[2], 1e-12);
            for (int s = 0; s <= 200; ++s) {
                const double t = a.knots[2] + (a.knots[na - 1] - a.knots[2]) * s / 200.0;
                const std::vector<double> pa = bspline_ref::evaluate(a, t);
                const std::vector<double> pb = bspline_ref::evaluate(b, b.knots[2] + (t - a.knots[2]));
                for (int d = 0; d < 3; ++d) ASSERT_NEAR(pa[d], pb[d], 1e-12) << "sample " << s;
            }
        }
}

// The corners of the boundary k-gon at level 3 map to themselves at level 4 (a vertex point keeps
// its index) with rows over the k-gon's corners only; that k x k block must have eigenvalues
// 1, 1/2, 1/2 (the limit point and the tangent plane, which contains the boundary tangent) and
// 1/4 for the rest.
TEST(BoundaryEp, TheZeroPolygonRuleHasItsDesignedEigenvalues) {
    for (int k = 3; k <= 8; ++k) {
        SCOPED_TRACE("k = " + std::to_string(k));
        const Fan fan = halfFan(k, 0.0, 10.0, 7);
        Refiner refiner(Mesh::fromDescriptor(fan.topology));
        refiner.refineTo(4);
        const Mesh& m = refiner.mesh(3);
        int ngon = -1;
        for (int f = 0; f < m.numFaces(); ++f) {
            bool zero = true, boundary = false;
            for (int e = 0; e < m.faceSize(f); ++e) {
                zero = zero && m.edgeInterval(m.faceEdge(f, e)) == 0.0;
                boundary = boundary || m.heTwin(m.faceOffset(f) + e) < 0;
            }
            if (zero && boundary && m.faceSize(f) == k) ngon = f;
        }
        ASSERT_GE(ngon, 0) << "no zero " << k << "-gon on the boundary at level 3";
        const far::StencilTable<double>& t = refiner.levelTable(4);
        Eigen::MatrixXd W = Eigen::MatrixXd::Zero(k, k);
        for (int i = 0; i < k; ++i) {
            const int row = m.faceVertex(ngon, i);
            for (int q = 0; q < t.sizes[row]; ++q) {
                const int src = t.indices[t.offsets[row] + q];
                int j = -1;
                for (int c = 0; c < k; ++c)
                    if (m.faceVertex(ngon, c) == src) j = c;
                ASSERT_GE(j, 0) << "corner " << i << " reads vertex " << src << ", not a corner";
                W(i, j) += t.weights[t.offsets[row] + q];
            }
        }
        const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(W, false).eigenvalues();
        std::vector<double> mod;
        for (int i = 0; i < k; ++i) {
            EXPECT_NEAR(ev[i].imag(), 0.0, 1e-12);
            mod.push_back(ev[i].real());
        }
        std::sort(mod.rbegin(), mod.rend());
        EXPECT_NEAR(mod[0], 1.0, 1e-12);
        EXPECT_NEAR(mod[1], 0.5, 1e-12);
        EXPECT_NEAR(mod[2], 0.5, 1e-12);
        for (int i = 3; i < k; ++i) EXPECT_NEAR(mod[i], 0.25, 1e-12);
    }
}

// The boundary k-gon's zero face (a boundary edge, every interval 0, k corners) at a level.
int boundaryNgon(const Mesh& m, int k, int* boundaryEdge) {
    for (int f = 0; f < m.numFaces(); ++f) {
        if (m.faceSize(f) != k) continue;
        bool zero = true;
        int b = -1;
        for (int e = 0; e < k; ++e) {
            zero = zero && m.edgeInterval(m.faceEdge(f, e)) == 0.0;
            if (m.heTwin(m.faceOffset(f) + e) < 0) b = e;
        }
        if (zero && b >= 0) {
            *boundaryEdge = b;
            return f;
        }
    }
    return -1;
}

// The vertices within `radius` edges of the k-gon, in an order fixed by the topology alone: the
// corners from Z_0 (after the boundary edge), then breadth first, each vertex's neighbours in
// rotation order from the edge it was reached by. Two levels with the same local structure list
// corresponding vertices at the same positions.
std::vector<int> canonicalRing(const Mesh& m, int k, int radius) {
    int b = -1;
    const int f = boundaryNgon(m, k, &b);
    if (f < 0) return {};
    std::vector<int> order, from, dist(m.numVertices(), -1);
    for (int i = 0; i < k; ++i) {
        const int v = m.faceVertex(f, (b + 1 + i) % k), next = m.faceVertex(f, (b + 2 + i) % k);
        order.push_back(v);
        dist[v] = 0;
        int slot = -1;
        for (int q = 0; q < m.valence(v); ++q)
            if (m.vertexNeighbor(v, q) == next) slot = q;
        from.push_back(slot);
    }
    for (size_t at = 0; at < order.size(); ++at) {
        const int u = order[at], n = m.valence(u);
        if (dist[u] == radius) continue;
        for (int step = 1; step <= n; ++step) {
            const int w = m.vertexNeighbor(u, (from[at] + step) % n);
            if (dist[w] >= 0) continue;
            dist[w] = dist[u] + 1;
            order.push_back(w);
            int back = -1;
            for (int q = 0; q < m.valence(w); ++q)
                if (m.vertexNeighbor(w, q) == u) back = q;
            from.push_back(back);
        }
    }
    return order;
}

// The local subdivision matrix around the boundary k-gon from level L to L+1 (rows: the ring at
// L+1, columns: the ring at L, both in canonical order); empty if a stencil reads outside the ring.
Eigen::MatrixXd localMatrix(Refiner& r, int k, int level, int radius) {
    const std::vector<int> coarse = canonicalRing(r.mesh(level), k, radius);
    const std::vector<int> fine = canonicalRing(r.mesh(level + 1), k, radius);
    if (coarse.empty() || coarse.size() != fine.size()) return {};
    std::vector<int> position(r.mesh(level).numVertices(), -1);
    for (size_t j = 0; j < coarse.size(); ++j) position[coarse[j]] = static_cast<int>(j);
    const far::StencilTable<double>& t = r.levelTable(level + 1);
    const int n = static_cast<int>(coarse.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
        const int row = fine[i];
        for (int q = 0; q < t.sizes[row]; ++q) {
            const int j = position[t.indices[t.offsets[row] + q]];
            if (j < 0) return {};
            A(i, j) += t.weights[t.offsets[row] + q];
        }
    }
    return A;
}

// The whole local scheme around the boundary k-gon (the k-gon's corners and two rings of points
// that follow the tensor rules), read from the tables at levels 3 -> 4 and checked stationary
// against 4 -> 5: eigenvalues 1, 1/2, 1/2 and the rest strictly below 1/2 in modulus, as Lemma 1
// asks at interior EPs, so that the limit has a tangent plane containing the boundary tangent.
// Measured: the fourth is (2 + sqrt 2) / 8 = 0.4268 with uniform intervals at every k = 3..11, at
// most 0.479 with random intervals up to 10:1.
TEST(BoundaryEp, TheLocalSchemeHasSubdominantEigenvalueOneHalf) {
    double worst = 0;
    for (int k = 3; k <= 11; ++k)
        for (double ratio : {1.0, 10.0})
            for (unsigned seed : {1u, 2u, 3u}) {
                if (ratio == 1.0 && seed > 1) continue;
                SCOPED_TRACE("k = " + std::to_string(k) + ", ratio " + std::to_string(ratio) + ", seed " +
                             std::to_string(seed));
                const Fan fan = halfFan(k, 0.0, ratio, seed);
                Refiner r(Mesh::fromDescriptor(fan.topology));
                r.refineTo(5);
                const Eigen::MatrixXd A = localMatrix(r, k, 3, 3), B = localMatrix(r, k, 4, 3);
                ASSERT_GT(A.rows(), 0) << "the ring is not closed under refinement";
                ASSERT_EQ(A.rows(), B.rows());
                EXPECT_LT((A - B).cwiseAbs().maxCoeff(), 1e-12) << "not stationary";
                const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
                std::vector<double> mod;
                for (int i = 0; i < ev.size(); ++i) mod.push_back(std::abs(ev[i]));
                std::sort(mod.rbegin(), mod.rend());
                EXPECT_NEAR(mod[0], 1.0, 1e-9);
                EXPECT_NEAR(mod[1], 0.5, 1e-9);
                EXPECT_NEAR(mod[2], 0.5, 1e-9);
                EXPECT_LT(mod[3], 0.5 - 1e-6) << "a fourth eigenvalue reaches 1/2";
                if (ratio == 1.0) {  // measured: (2 + sqrt 2) / 8 = 0.4268 at every k
                    EXPECT_NEAR(mod[3], (2 + std::sqrt(2.0)) / 8, 1e-9) << "uniform intervals";
                }
                worst = std::max(worst, mod[3]);
            }
    std::printf("largest fourth eigenvalue: %.4f\n", worst);
}

// The level-4 net of open fans of boundary valence 4-12 (k = 3-11 faces), flat and curved,
// uniform and 12 sets of random intervals up to 10:1 each: every quad's normal (the cross product
// of its diagonals) points up. With each inner wedge's own spokes' intervals (before the means,
// docs/math.md §8) the fan k = 11 with seed 3 (sectors of 16 degrees, adjacent spokes 6.9 and
// 1.6) folded at both heights.
TEST(BoundaryEp, RefinedNetsOfOpenFansDoNotFold) {
    std::vector<std::string> folding;
    for (int k = 3; k <= 11; ++k)
        for (double h : {0.0, 0.3})
            for (double ratio : {1.0, 10.0})
                for (unsigned seed = 1; seed <= 12; ++seed) {
                    if (ratio == 1.0 && seed > 1) continue;
                    const Fan fan = halfFan(k, h, ratio, seed);
                    Refiner refiner(Mesh::fromDescriptor(fan.topology));
                    refiner.refineTo(4);
                    const std::vector<double> p = far::refinePoints(refiner, 4, fan.positions, 3);
                    const Mesh& m = refiner.mesh(4);
                    int down = 0;
                    for (int f = 0; f < m.numFaces(); ++f) {
                        if (m.faceSize(f) != 4) continue;
                        const int a = m.faceVertex(f, 0), b = m.faceVertex(f, 1), c = m.faceVertex(f, 2),
                                  d = m.faceVertex(f, 3);
                        const double u[2] = {p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1]};
                        const double v[2] = {p[3 * d] - p[3 * b], p[3 * d + 1] - p[3 * b + 1]};
                        // Zero faces (zero strips, the k-gon) shrink only in the limit: at level 4
                        // their corners are apart, and a fold is a clear reversal, not round-off.
                        if (u[0] * v[1] - u[1] * v[0] < -1e-12) ++down;
                    }
                    if (down > 0)
                        folding.push_back("k " + std::to_string(k) + " h " + std::to_string(h) + " ratio " +
                                          std::to_string(ratio) + " seed " + std::to_string(seed) + ": " +
                                          std::to_string(down) + " quads");
                }
    std::string list;
    for (const std::string& f : folding) list += f + "\n";
    EXPECT_TRUE(folding.empty()) << list;
}

// An open triangle mesh (a disk: 6 + 12 triangles around a valence-6 centre; its boundary vertices
// have 3 triangles or 2): the NURSS step makes boundary EPs of the first kind, which then refine.
// Before, "boundary vertex 8 has valence 4" stopped it, as every such mesh. The level-3 net is not
// folded (all 1710 quads face up on this paraboloid).
TEST(BoundaryEp, OpenTriangleMeshesRefine) {
    const Fan disk = triangleDisk();
    const far::TopologyDescriptor& d = disk.topology;
    const std::vector<double>& p = disk.positions;
    Refiner refiner(Mesh::fromDescriptor(d));
    ASSERT_NO_THROW(refiner.refineTo(3));
    const std::vector<double> q = far::refinePoints(refiner, 3, p, 3);
    const Mesh& m = refiner.mesh(3);
    int quads = 0, down = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
        if (m.faceSize(f) != 4) continue;
        ++quads;
        const int a = m.faceVertex(f, 0), b = m.faceVertex(f, 1), c = m.faceVertex(f, 2), e = m.faceVertex(f, 3);
        const double u0 = q[3 * c] - q[3 * a], u1 = q[3 * c + 1] - q[3 * a + 1];
        const double v0 = q[3 * e] - q[3 * b], v1 = q[3 * e + 1] - q[3 * b + 1];
        if (u0 * v1 - u1 * v0 < -1e-12) ++down;
    }
    EXPECT_EQ(quads, 1710);
    EXPECT_EQ(down, 0);
}

// --- the limit ---------------------------------------------------------------------------------
// Through the local scheme's eigenstructure, as at interior EPs; within a ring of the k-gon the
// scheme's patches are taken one level further out (docs/math.md §8).

const double kCornerUV[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

far::LimitPoints limitAt(const Fan& fan, const std::vector<far::LimitLocation>& at) {
    far::LimitStencilFactory factory(Mesh::fromDescriptor(fan.topology));
    return far::applyLimitTable(factory.create(at), fan.positions, 3);
}

// The limit along the x axis (spokes 0 and k and the boundary edges beyond) is the B-spline of
// the control boundary, position and tangent, at the knot parameter each location stands for.
TEST(BoundaryEp, TheLimitBoundaryIsTheBSplineCurve) {
    for (int k = 3; k <= 7; ++k)
        for (unsigned seed : {1u, 2u}) {
            SCOPED_TRACE("k = " + std::to_string(k) + ", seed " + std::to_string(seed));
            const Fan fan = halfFan(k, 0.3, 10.0, seed);
            const Mesh m = Mesh::fromDescriptor(fan.topology);
            const std::vector<int> chain = axisChain(m, fan.positions, 1.0);
            const bspline_ref::Curve curve = chainCurve(m, fan.positions, chain);
            std::vector<int> position(m.numVertices(), -1);
            for (size_t i = 0; i < chain.size(); ++i) position[chain[i]] = static_cast<int>(i);
            // Every face edge between two chain vertices, sampled at 9 points.
            std::vector<far::LimitLocation> at;
            std::vector<double> knot;
            for (int f = 0; f < m.numFaces(); ++f)
                for (int c = 0; c < 4; ++c) {
                    const int a = m.faceVertex(f, c), b = m.faceVertex(f, (c + 1) % 4);
                    if (position[a] < 0 || position[b] < 0 || !m.isBoundaryEdge(m.faceEdge(f, c))) continue;
                    const double ta = curve.knots[position[a] + 2], tb = curve.knots[position[b] + 2];
                    for (int q = 0; q <= 8; ++q) {
                        const double s = q / 8.0;
                        at.push_back({f, (1 - s) * kCornerUV[c][0] + s * kCornerUV[(c + 1) % 4][0],
                                      (1 - s) * kCornerUV[c][1] + s * kCornerUV[(c + 1) % 4][1]});
                        knot.push_back((1 - s) * ta + s * tb);
                    }
                }
            ASSERT_EQ(at.size(), 4u * 9);
            const far::LimitPoints lp = limitAt(fan, at);
            for (size_t i = 0; i < at.size(); ++i) {
                const std::vector<double> expected = bspline_ref::evaluate(curve, knot[i]);
                for (int d = 0; d < 3; ++d) EXPECT_NEAR(lp.position[3 * i + d], expected[d], 1e-12) << "location " << i;
            }
        }
}

// Neighbouring faces agree on their shared edges (positions to 1e-12), and their normals agree
// there too (G1 across the spokes next to the EP, to 1e-7 rad); at the EP itself the k faces'
// normals at their corner agree to 1e-7 rad (one tangent plane).
TEST(BoundaryEp, TheLimitIsWatertightAndG1AtTheBoundaryEp) {
    double worstGap = 0, worstAngle = 0, worstAtEp = 0;
    for (int k = 3; k <= 7; ++k)
        for (double ratio : {1.0, 10.0}) {
            SCOPED_TRACE("k = " + std::to_string(k) + ", ratio " + std::to_string(ratio));
            const Fan fan = halfFan(k, 0.3, ratio, 5);
            const Mesh m = Mesh::fromDescriptor(fan.topology);
            std::vector<far::LimitLocation> at;
            for (int e = 0; e < m.numEdges(); ++e) {
                if (m.isBoundaryEdge(e)) continue;
                const int h = m.edgeHalfEdge(e), t = m.heTwin(h);
                const int f1 = m.heFace(h), c1 = h - m.faceOffset(f1), f2 = m.heFace(t), c2 = t - m.faceOffset(f2);
                for (double s : {0.0, 1e-6, 0.01, 0.25, 0.5, 0.75, 1.0}) {
                    // Half-edge h runs corner c1 -> c1 + 1 in f1; its twin c2 -> c2 + 1 the other way.
                    at.push_back({f1, (1 - s) * kCornerUV[c1][0] + s * kCornerUV[(c1 + 1) % 4][0],
                                  (1 - s) * kCornerUV[c1][1] + s * kCornerUV[(c1 + 1) % 4][1]});
                    at.push_back({f2, s * kCornerUV[c2][0] + (1 - s) * kCornerUV[(c2 + 1) % 4][0],
                                  s * kCornerUV[c2][1] + (1 - s) * kCornerUV[(c2 + 1) % 4][1]});
                }
            }
            for (int f = 0; f < m.numFaces(); ++f)  // every face's corner at the EP (vertex 0)
                for (int c = 0; c < 4; ++c)
                    if (m.faceVertex(f, c) == 0) at.push_back({f, kCornerUV[c][0], kCornerUV[c][1]});
            const far::LimitPoints lp = limitAt(fan, at);
            const auto normal = [&](size_t i) {
                const double* u = &lp.du[3 * i];
                const double* v = &lp.dv[3 * i];
                std::array<double, 3> n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
                const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                for (double& x : n) x /= len;
                return n;
            };
            const auto angle = [&](size_t i, size_t j) {
                const auto a = normal(i), b = normal(j);
                const double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
                const double sx = a[1] * b[2] - a[2] * b[1], sy = a[2] * b[0] - a[0] * b[2], sz = a[0] * b[1] - a[1] * b[0];
                return std::atan2(std::sqrt(sx * sx + sy * sy + sz * sz), c);
            };
            const size_t pairs = (at.size() - k) / 2;
            for (size_t p = 0; p < pairs; ++p) {
                double gap = 0;
                for (int d = 0; d < 3; ++d) gap = std::max(gap, std::abs(lp.position[6 * p + d] - lp.position[6 * p + 3 + d]));
                worstGap = std::max(worstGap, gap);
                worstAngle = std::max(worstAngle, angle(2 * p, 2 * p + 1));
            }
            for (size_t i = 2 * pairs + 1; i < at.size(); ++i) worstAtEp = std::max(worstAtEp, angle(2 * pairs, i));
        }
    EXPECT_LT(worstGap, 1e-12);
    EXPECT_LT(worstAngle, 1e-7);
    EXPECT_LT(worstAtEp, 1e-7);
    std::printf("largest gap %.2e, normal angle across edges %.2e rad, at the EP %.2e rad\n", worstGap, worstAngle,
                worstAtEp);
}

// The limit is the limit of refinement: the level-L point of every control vertex (its first
// wedge keeps its index through the splits) approaches the limit stencils' value at that vertex
// (like 2^-L: wedges and EPs close in linearly), the boundary EP included. And the derivative stencils are the derivatives of the
// position stencils (central differences, h = 1e-5).
TEST(BoundaryEp, TheLimitIsWhereRefinementGoesAndDerivativesMatchPositions) {
    for (int k : {3, 5})
        for (double ratio : {1.0, 10.0}) {
            SCOPED_TRACE("k = " + std::to_string(k) + ", ratio " + std::to_string(ratio));
            const Fan fan = halfFan(k, 0.3, ratio, 2);
            const Mesh m = Mesh::fromDescriptor(fan.topology);
            std::vector<far::LimitLocation> at;
            std::vector<int> vertexOf;
            for (int f = 0; f < m.numFaces(); ++f)
                for (int c = 0; c < 4; ++c) {
                    at.push_back({f, kCornerUV[c][0], kCornerUV[c][1]});
                    vertexOf.push_back(m.faceVertex(f, c));
                }
            const far::LimitPoints lp = limitAt(fan, at);
            Refiner r(m);
            r.refineTo(7);
            std::vector<int> wedge(m.numVertices(), -1);
            for (int w = static_cast<int>(r.hybridParents().size()) - 1; w >= 0; --w) wedge[r.hybridParents()[w]] = w;
            double previous = 0;
            for (int level : {5, 7}) {
                const std::vector<double> q = far::refinePoints(r, level, fan.positions, 3);
                double worst = 0;
                for (size_t i = 0; i < at.size(); ++i)
                    for (int d = 0; d < 3; ++d)
                        worst = std::max(worst, std::abs(q[3 * wedge[vertexOf[i]] + d] - lp.position[3 * i + d]));
                if (level == 7) {  // copies of a vertex (wedges, EPs) close in like 2^-level
                    EXPECT_LT(worst, previous / 3.5) << "not converging to the limit stencils";
                }
                previous = worst;
            }
            EXPECT_LT(previous, 4e-3);
            // Derivatives against positions, inside faces next to V and away from it.
            std::vector<far::LimitLocation> fd;
            const double h = 1e-5;
            for (int f = 0; f < m.numFaces(); ++f)
                for (const auto& uv : {std::array<double, 2>{0.3, 0.2}, {0.05, 0.6}, {0.01, 0.02}}) {
                    fd.push_back({f, uv[0], uv[1]});
                    fd.push_back({f, uv[0] + h, uv[1]});
                    fd.push_back({f, uv[0] - h, uv[1]});
                    fd.push_back({f, uv[0], uv[1] + h});
                    fd.push_back({f, uv[0], uv[1] - h});
                }
            const far::LimitPoints fp = limitAt(fan, fd);
            double worst = 0;
            for (size_t i = 0; i < fd.size(); i += 5)
                for (int d = 0; d < 3; ++d) {
                    const double du = (fp.position[3 * (i + 1) + d] - fp.position[3 * (i + 2) + d]) / (2 * h);
                    const double dv = (fp.position[3 * (i + 3) + d] - fp.position[3 * (i + 4) + d]) / (2 * h);
                    worst = std::max({worst, std::abs(du - fp.du[3 * i + d]), std::abs(dv - fp.dv[3 * i + d])});
                }
            EXPECT_LT(worst, 1e-6);
        }
}

// `hnuss limit`'s path: an open triangle mesh (boundary EPs after the NURSS step) is watertight.
TEST(BoundaryEp, TheLimitOfAnOpenTriangleMeshIsWatertight) {
    const Fan disk = triangleDisk();
    const far::TopologyDescriptor& d = disk.topology;
    const std::vector<double>& p = disk.positions;
    // After the NURSS step each triangle is 3 quads: location face 3 t + c is corner c's quad,
    // (0, 0) at the triangle's corner, (1, 1) at its centre; neighbouring quads of one triangle
    // share the edge from the edge midpoint to the centre.
    far::LimitStencilFactory factory(Mesh::fromDescriptor(d));
    std::vector<far::LimitLocation> at;
    for (int t = 0; t < 18; ++t)
        for (int c = 0; c < 3; ++c)
            for (double s : {0.0, 0.3, 0.7, 1.0}) {
                // Quad c's edge (1, 0)-(1, 1) is quad c+1's edge (0, 1)-(1, 1).
                at.push_back({3 * t + c, 1.0, s});
                at.push_back({3 * t + (c + 1) % 3, s, 1.0});
            }
    const far::LimitPoints lp = far::applyLimitTable(factory.create(at), p, 3);
    double worst = 0;
    for (size_t i = 0; i < at.size(); i += 2)
        for (int dd = 0; dd < 3; ++dd) worst = std::max(worst, std::abs(lp.position[3 * i + dd] - lp.position[3 * i + 3 + dd]));
    EXPECT_LT(worst, 1e-12);
}

// With uniform intervals HNUSS and OpenSubdiv's Catmull–Clark (edge and corner) are one bicubic
// B-spline wherever a face's 4 x 4 grid holds no EP: on the open fans around boundary EPs they
// agree there to round-off, and differ near the EP (the schemes' rules there are not the same).
TEST(BoundaryEp, UniformFansAreCatmullClarkAwayFromTheEp) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "this build has no OpenSubdiv";
    for (int n = 2; n <= 7; ++n)
        for (double h : {0.0, 0.5}) {
            const test::CorpusMesh fan = test::makeBoundaryFan(n, 4, 1, h, 0);
            SCOPED_TRACE(fan.name);
            const Mesh mesh = Mesh::fromDescriptor(fan.topology);
            const test::LimitSamples ours = test::sampleLimit(mesh, fan.positions, {}, 4);
            const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(fan, 4);
            ASSERT_EQ(ours.points.position.size(), cc.points.position.size());
            double away = 0, near = 0;
            for (int f = 0; f < mesh.numFaces(); ++f) {
                bool nearEp = false;  // the 4 x 4 grid holds vertex 0, the EP (n >= 3)
                for (int c = 0; c < 4; ++c) {
                    const int v = mesh.faceVertex(f, c);
                    for (int q = 0; q < mesh.vertexFaceCount(v); ++q)
                        for (int j = 0; j < 4; ++j) nearEp = nearEp || mesh.faceVertex(mesh.vertexFace(v, q), j) == 0;
                }
                for (size_t k = 25 * 3 * static_cast<size_t>(f); k < 25 * 3 * static_cast<size_t>(f + 1); ++k) {
                    const double d = std::abs(ours.points.position[k] - cc.points.position[k]);
                    double& worst = nearEp && n >= 3 ? near : away;
                    worst = std::max(worst, d);
                }
            }
            EXPECT_LT(away, 1e-12);
            if (n >= 3) {
                EXPECT_GT(near, 1e-4) << "the comparison sees no difference even at the EP";
            }
        }
}

// OpenSubdiv's VTX_BOUNDARY_NONE on the same meshes (uniform intervals): it masks exactly the faces
// hnuss masks (its holes sample as NaN), and on the others the two limits agree to round-off
// wherever a face's 4 x 4 grid holds no EP (open fans around a boundary EP; a disk around an
// interior EP of valence 5).
TEST(BoundaryEp, ModeNoneMasksTheFacesOpenSubdivMasksAndIsCatmullClarkAwayFromEps) {
    if (!shape::haveCatmark()) GTEST_SKIP() << "this build has no OpenSubdiv";
    std::vector<test::CorpusMesh> meshes;
    for (int n : {3, 5}) meshes.push_back(test::makeBoundaryFan(n, 4, 1, 0.5, 0));
    {
        const test::Fan disk = test::makeFan(5, 4, std::vector<std::vector<double>>(5, std::vector<double>(4, 1.0)));
        test::CorpusMesh m;
        m.name = "disk around an interior EP of valence 5";
        m.topology = disk.topology;
        m.positions = disk.positions;
        meshes.push_back(m);
    }
    far::RefineOptions none;
    none.boundaryInterpolation = far::BoundaryInterpolation::None;
    for (const test::CorpusMesh& cm : meshes) {
        SCOPED_TRACE(cm.name);
        const Mesh mesh = Mesh::fromDescriptor(cm.topology);
        const std::vector<char> holes = far::limitHoles(mesh, none.boundaryInterpolation);
        const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(cm, 4, none.boundaryInterpolation);
        far::LimitStencilFactory factory(mesh, none);
        double away = 0;
        int visible = 0, compared = 0;
        for (int f = 0; f < mesh.numFaces(); ++f) {
            const size_t first = 25 * 3 * static_cast<size_t>(f);
            EXPECT_EQ(std::isnan(cc.points.position[first]), holes[f] != 0) << "face " << f;
            if (holes[f]) continue;
            ++visible;
            bool nearEp = false;  // the 4 x 4 grid holds an EP (interior valence != 4, boundary >= 3 faces)
            for (int c = 0; c < 4; ++c) {
                const int v = mesh.faceVertex(f, c);
                for (int q = 0; q < mesh.vertexFaceCount(v); ++q)
                    for (int j = 0; j < 4; ++j) {
                        const int w = mesh.faceVertex(mesh.vertexFace(v, q), j);
                        nearEp = nearEp || (mesh.isBoundaryVertex(w) ? mesh.vertexFaceCount(w) >= 3 : mesh.valence(w) != 4);
                    }
            }
            if (nearEp) continue;
            std::vector<far::LimitLocation> at;
            for (int j = 0; j <= 4; ++j)
                for (int i = 0; i <= 4; ++i) at.push_back({f, i / 4.0, j / 4.0});
            const far::LimitPoints p = far::applyLimitTable(factory.create(at), cm.positions, 3);
            for (size_t k = 0; k < p.position.size(); ++k)
                away = std::max(away, std::abs(p.position[k] - cc.points.position[first + k]));
            ++compared;
        }
        EXPECT_GT(visible, 0);
        EXPECT_GT(compared, 0);
        EXPECT_LT(away, 1e-12);
    }
}

}  // namespace
