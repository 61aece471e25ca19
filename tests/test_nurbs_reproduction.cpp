// NURBS reproduction: on meshes without extraordinary vertices, HNUSS level k must equal k rounds of
// midpoint knot insertion of the tensor-product (NU)B-spline / NURBS, zero intervals included. The
// expected points come from tests/bspline_reference.h, an independent blossom-based reference that
// uses nothing from far/. Library vertices are placed in the refined tensor grid using only the
// refiner's origins (vertex / edge / face of the parent level) and our own knowledge of which knots
// are inserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bspline_reference.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "far/internal/split_step.h"
#include "far/stencil_table.h"
#include "far/topology_descriptor.h"

using hnuss::far::ChildKind;
using hnuss::far::ChildOrigin;
using hnuss::far::IntervalTag;
using hnuss::far::Mesh;
using hnuss::far::Refiner;
using hnuss::far::StencilTable;
using hnuss::far::TopologyDescriptor;

namespace {

constexpr int kLevels = 3;

// A tensor grid: vertex (i, j) = i + mu * j. ivU[e]: interval of the u-edges (e, j)-(e+1, j) (one
// strip); ivV[e]: of the v-edges (i, e)-(i, e+1). Closed directions wrap.
struct Grid {
    int mu = 0, mv = 0;
    bool closedU = false, closedV = false;
    std::vector<double> ivU, ivV;
};

Mesh buildMesh(const Grid& g) {
    TopologyDescriptor desc;
    desc.numVertices = g.mu * g.mv;
    auto vid = [&](int i, int j) { return (i % g.mu) + g.mu * (j % g.mv); };
    const int fu = g.closedU ? g.mu : g.mu - 1;
    const int fv = g.closedV ? g.mv : g.mv - 1;
    for (int j = 0; j < fv; ++j)
        for (int i = 0; i < fu; ++i) {
            desc.faceVertexCounts.push_back(4);
            for (int v : {vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)})
                desc.faceVertexIndices.push_back(v);
        }
    // One tag per strip; Mesh propagates it across the strip's quads.
    for (int e = 0; e < static_cast<int>(g.ivU.size()); ++e)
        desc.intervals.push_back(IntervalTag{vid(e, 0), vid(e + 1, 0), g.ivU[e], 0});
    for (int e = 0; e < static_cast<int>(g.ivV.size()); ++e)
        desc.intervals.push_back(IntervalTag{vid(0, e), vid(0, e + 1), g.ivV[e], 0});
    return Mesh::fromDescriptor(desc);
}

// Random intervals with ratios up to 100:1 (log-uniform in [0.03, 3]); `zeros` set to 0.
std::vector<double> randomIntervals(std::mt19937& rng, int n, const std::vector<int>& zeros) {
    std::uniform_real_distribution<double> ex(0.0, std::log(100.0));
    std::vector<double> d(static_cast<size_t>(n));
    for (double& x : d) x = 0.03 * std::exp(ex(rng));
    // Make the extreme ratio 100:1 actually occur: the largest drawn value becomes 3, the smallest
    // 0.03 (zeros excluded).
    std::vector<int> nz;
    for (int i = 0; i < n; ++i)
        if (std::find(zeros.begin(), zeros.end(), i) == zeros.end()) nz.push_back(i);
    auto cmp = [&](int a, int b) { return d[a] < d[b]; };
    if (nz.size() >= 2) {
        const int lo = *std::min_element(nz.begin(), nz.end(), cmp);
        const int hi = *std::max_element(nz.begin(), nz.end(), cmp);
        d[lo] = 0.03;
        d[hi] = 3.0;
    }
    for (int z : zeros) d[z] = 0.0;
    return d;
}

std::vector<double> randomPoints(std::mt19937& rng, int n, int dim) {
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    std::vector<double> p(static_cast<size_t>(n) * dim);
    for (double& x : p) x = u(rng);
    return p;
}

// One direction of the grid at some level: its intervals and the index map to the next level.
struct Direction {
    bool closed = false;
    std::vector<double> iv;  // iv[e]: edge e -> e+1 (mod n when closed)
    int size() const { return static_cast<int>(iv.size()) + (closed ? 0 : 1); }
    // New index of old point i after one midpoint insertion (a nonzero interval gains a midpoint).
    std::vector<int> vertexMap() const {
        std::vector<int> m(static_cast<size_t>(size()));
        int n = 0;
        for (int i = 0; i < size(); ++i) {
            m[i] = n;
            n += 1 + ((i < static_cast<int>(iv.size()) && iv[i] > 0) ? 1 : 0);
        }
        return m;
    }
    Direction refined() const {
        Direction r;
        r.closed = closed;
        for (double d : iv) {
            if (d > 0) {
                r.iv.push_back(d / 2);
                r.iv.push_back(d / 2);
            } else {
                r.iv.push_back(0.0);
            }
        }
        return r;
    }
    // For two adjacent grid indices a, b: the edge index (the lower end, wrapping when closed), -1
    // if not adjacent.
    int edgeBetween(int a, int b) const {
        const int n = size();
        if (b == a + 1) return a;
        if (a == b + 1) return b;
        if (closed && a == n - 1 && b == 0) return a;
        if (closed && b == n - 1 && a == 0) return b;
        return -1;
    }
};

using Pos = std::array<int, 2>;

// Tracks the (i, j) grid position of every vertex of every level, from the origins only.
struct GridPositions {
    std::vector<std::vector<Pos>> pos;     // per level
    std::vector<Direction> u, v;           // per level
};

std::string posStr(const Pos& p) { return "(" + std::to_string(p[0]) + "," + std::to_string(p[1]) + ")"; }

// Fills positions for levels 0..refiner.maxLevel(); reports (via gtest) any origin that does not fit the grid.
GridPositions trackPositions(const Refiner& refiner, const Grid& g) {
    GridPositions gp;
    gp.u.push_back(Direction{g.closedU, g.ivU});
    gp.v.push_back(Direction{g.closedV, g.ivV});
    std::vector<Pos> p0(static_cast<size_t>(g.mu) * g.mv);
    for (int j = 0; j < g.mv; ++j)
        for (int i = 0; i < g.mu; ++i) p0[i + g.mu * j] = {i, j};
    gp.pos.push_back(p0);

    // Level 1's parent is the hybrid mesh, identical to the control mesh without EPs.
    const Mesh& hybrid = refiner.hybridMesh();
    EXPECT_EQ(hybrid.numVertices(), g.mu * g.mv);
    EXPECT_EQ(hybrid.numFaces(), refiner.mesh(0).numFaces());
    EXPECT_EQ(hybrid.numEdges(), refiner.mesh(0).numEdges());
    const std::vector<int>& hp = refiner.hybridParents();
    EXPECT_EQ(static_cast<int>(hp.size()), g.mu * g.mv);
    for (int i = 0; i < static_cast<int>(hp.size()); ++i) EXPECT_EQ(hp[i], i) << "hybrid vertex " << i;

    for (int k = 1; k <= refiner.maxLevel(); ++k) {
        const Mesh& parent = k == 1 ? hybrid : refiner.mesh(k - 1);
        const std::vector<Pos>& pp = gp.pos[k - 1];
        const Direction& du = gp.u[k - 1];
        const Direction& dv = gp.v[k - 1];
        const std::vector<int> mapU = du.vertexMap(), mapV = dv.vertexMap();
        const Direction nu = du.refined(), nv = dv.refined();
        const std::vector<ChildOrigin>& org = refiner.origins(k);
        EXPECT_EQ(static_cast<int>(org.size()), refiner.mesh(k).numVertices());
        std::vector<Pos> pos(org.size(), Pos{-1, -1});
        for (size_t c = 0; c < org.size(); ++c) {
            const ChildOrigin& o = org[c];
            const std::string what = "level " + std::to_string(k) + " vertex " + std::to_string(c);
            if (o.kind == ChildKind::Vertex) {
                const Pos& q = pp[o.index];
                pos[c] = {mapU[q[0]], mapV[q[1]]};
            } else if (o.kind == ChildKind::Edge) {
                const std::array<int, 2> ev = parent.edgeVertices(o.index);
                const Pos& a = pp[ev[0]];
                const Pos& b = pp[ev[1]];
                if (a[1] == b[1]) {
                    const int e = du.edgeBetween(a[0], b[0]);
                    if (e < 0 || !(du.iv[e] > 0)) {
                        ADD_FAILURE() << what << ": edge point of a non-splittable u-edge " << posStr(a)
                                      << "-" << posStr(b);
                        continue;
                    }
                    pos[c] = {mapU[e] + 1, mapV[a[1]]};
                } else if (a[0] == b[0]) {
                    const int e = dv.edgeBetween(a[1], b[1]);
                    if (e < 0 || !(dv.iv[e] > 0)) {
                        ADD_FAILURE() << what << ": edge point of a non-splittable v-edge " << posStr(a)
                                      << "-" << posStr(b);
                        continue;
                    }
                    pos[c] = {mapU[a[0]], mapV[e] + 1};
                } else {
                    ADD_FAILURE() << what << ": parent edge is not a grid edge";
                }
            } else {
                if (parent.faceSize(o.index) != 4) {
                    ADD_FAILURE() << what << ": face point of a non-quad";
                    continue;
                }
                std::vector<int> is, js;
                for (int m = 0; m < 4; ++m) {
                    const Pos& q = pp[parent.faceVertex(o.index, m)];
                    is.push_back(q[0]);
                    js.push_back(q[1]);
                }
                std::sort(is.begin(), is.end());
                std::sort(js.begin(), js.end());
                const int eu = du.edgeBetween(is.front(), is.back());
                const int ev = dv.edgeBetween(js.front(), js.back());
                if (eu < 0 || ev < 0 || !(du.iv[eu] > 0) || !(dv.iv[ev] > 0)) {
                    ADD_FAILURE() << what << ": face point of a face that does not split in 4";
                    continue;
                }
                pos[c] = {mapU[eu] + 1, mapV[ev] + 1};
            }
        }
        // The placement must be a bijection onto the refined grid.
        std::vector<int> hits(static_cast<size_t>(nu.size()) * nv.size(), 0);
        for (const Pos& q : pos)
            if (q[0] >= 0 && q[0] < nu.size() && q[1] >= 0 && q[1] < nv.size())
                ++hits[q[0] + static_cast<size_t>(nu.size()) * q[1]];
        for (size_t h = 0; h < hits.size(); ++h)
            EXPECT_EQ(hits[h], 1) << "level " << k << " grid position " << h % nu.size() << ","
                                  << h / nu.size();
        EXPECT_EQ(static_cast<int>(pos.size()), nu.size() * nv.size()) << "level " << k;
        // Intervals of the refined mesh must be those of the refined knot vectors.
        const Mesh& child = refiner.mesh(k);
        for (int e = 0; e < child.numEdges(); ++e) {
            const std::array<int, 2> ev = child.edgeVertices(e);
            const Pos& a = pos[ev[0]];
            const Pos& b = pos[ev[1]];
            double expected = -1;
            if (a[1] == b[1] && nu.edgeBetween(a[0], b[0]) >= 0) expected = nu.iv[nu.edgeBetween(a[0], b[0])];
            else if (a[0] == b[0] && nv.edgeBetween(a[1], b[1]) >= 0) expected = nv.iv[nv.edgeBetween(a[1], b[1])];
            if (expected < 0) {
                ADD_FAILURE() << "level " << k << " edge " << e << " is not a grid edge: " << posStr(a)
                              << "-" << posStr(b);
                continue;
            }
            EXPECT_NEAR(child.edgeInterval(e), expected, 1e-15 * (1 + expected))
                << "level " << k << " edge " << e << " " << posStr(a) << "-" << posStr(b);
        }
        gp.pos.push_back(pos);
        gp.u.push_back(nu);
        gp.v.push_back(nv);
    }
    return gp;
}

void expectRowSumsOne(const StencilTable<double>& t, const std::string& name) {
    int bad = 0;
    for (int r = 0; r < t.numStencils(); ++r) {
        double s = 0;
        for (int k = 0; k < t.sizes[r]; ++k) s += t.weights[t.offsets[r] + k];
        if (std::abs(s - 1.0) > 1e-13 && bad++ < 5)
            ADD_FAILURE() << name << " stencil " << r << " sums to " << s;
    }
    EXPECT_EQ(bad, 0) << name;
}

double maxAbs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// Compares library points (indexed by level-k vertex, `stride` doubles; projected when rational)
// with the reference grid.
void compareToReference(const std::vector<double>& lib, int stride, bool rational,
                        const std::vector<Pos>& pos, const std::vector<double>& ref, int MU,
                        const std::string& name) {
    ASSERT_EQ(lib.size(), pos.size() * stride) << name;
    const double scale = 1.0 + maxAbs(ref);
    double worst = 0;
    size_t worstVertex = 0;
    for (size_t c = 0; c < pos.size(); ++c) {
        if (pos[c][0] < 0) continue;  // already reported
        const size_t r = (pos[c][0] + static_cast<size_t>(MU) * pos[c][1]) * 3;
        const double w = rational ? lib[c * stride + 3] : 1.0;
        for (int d = 0; d < 3; ++d) {
            const double diff = std::abs(lib[c * stride + d] / w - ref[r + d]);
            if (!(diff <= worst)) {
                worst = diff;
                worstVertex = c;
            }
        }
    }
    EXPECT_LE(worst, 1e-12 * scale) << name << ": worst vertex " << worstVertex << " at grid "
                                    << posStr(pos[worstVertex]);
}

struct Case {
    const char* name;
    Grid grid;
};

void runCase(const Grid& g, unsigned seed, const std::string& name) {
    std::mt19937 rng(seed);
    const int n = g.mu * g.mv;
    const std::vector<double> pts = randomPoints(rng, n, 3);
    // Rational: homogeneous (w x, w y, w z, w), weights in [0.5, 2].
    std::uniform_real_distribution<double> wd(0.5, 2.0);
    std::vector<double> hom(static_cast<size_t>(n) * 4);
    for (int i = 0; i < n; ++i) {
        const double w = wd(rng);
        for (int d = 0; d < 3; ++d) hom[i * 4 + d] = w * pts[i * 3 + d];
        hom[i * 4 + 3] = w;
    }

    Refiner refiner(buildMesh(g));
    refiner.refineTo(kLevels);
    const GridPositions gp = trackPositions(refiner, g);
    ASSERT_EQ(static_cast<int>(gp.pos.size()), kLevels + 1);

    expectRowSumsOne(refiner.hybridTable(), name + " hybrid table");
    for (int k = 1; k <= kLevels; ++k) {
        const std::string lv = name + " level " + std::to_string(k);
        int MU = 0, MV = 0;
        const std::vector<double> ref =
            bspline_ref::refineGrid(pts, g.mu, g.mv, 3, g.ivU, g.closedU, g.ivV, g.closedV, k, &MU, &MV);
        ASSERT_EQ(MU, gp.u[k].size());
        ASSERT_EQ(MV, gp.v[k].size());
        compareToReference(hnuss::far::refinePoints(refiner, k, pts, 3), 3, false, gp.pos[k], ref, MU,
                           lv + " refinePoints");
        const StencilTable<double> fact = refiner.factorizedTable(k);
        compareToReference(hnuss::far::applyTable(fact, pts, 3), 3, false, gp.pos[k], ref, MU,
                           lv + " factorized table");
        expectRowSumsOne(refiner.levelTable(k), lv + " level table");
        expectRowSumsOne(fact, lv + " factorized table");

        // Rational (Remark 2): reference on homogeneous coordinates, then projected.
        int MU4 = 0, MV4 = 0;
        const std::vector<double> ref4 = bspline_ref::refineGrid(hom, g.mu, g.mv, 4, g.ivU, g.closedU,
                                                                 g.ivV, g.closedV, k, &MU4, &MV4);
        std::vector<double> proj(static_cast<size_t>(MU4) * MV4 * 3);
        for (int r = 0; r < MU4 * MV4; ++r)
            for (int d = 0; d < 3; ++d) proj[r * 3 + d] = ref4[r * 4 + d] / ref4[r * 4 + 3];
        compareToReference(hnuss::far::refinePoints(refiner, k, hom, 4), 4, true, gp.pos[k], proj, MU4,
                           lv + " rational refinePoints");
        compareToReference(hnuss::far::applyTable(fact, hom, 4), 4, true, gp.pos[k], proj, MU4,
                           lv + " rational factorized table");
    }
}

Grid torusGrid(std::mt19937& rng, std::vector<int> zerosU, std::vector<int> zerosV) {
    Grid g;
    g.mu = 7;
    g.mv = 6;
    g.closedU = g.closedV = true;
    g.ivU = randomIntervals(rng, g.mu, zerosU);
    g.ivV = randomIntervals(rng, g.mv, zerosV);
    return g;
}

Grid openGrid(std::mt19937& rng, std::vector<int> zerosU, std::vector<int> zerosV) {
    Grid g;
    g.mu = 6;
    g.mv = 5;
    g.ivU = randomIntervals(rng, g.mu - 1, zerosU);
    g.ivV = randomIntervals(rng, g.mv - 1, zerosV);
    return g;
}

// ---------------------------------------------------------------------------------------------
// The reference itself, checked against definitions it does not use to refine.

// Knot insertion does not change the curve: Cox-de Boor evaluation of the refined curve equals
// that of the original at sample parameters (open with phantoms, closed unwrapped, double and
// triple knots).
TEST(BSplineReference, RefinementPreservesTheCurve) {
    std::mt19937 rng(7);
    struct C1 {
        bool closed;
        std::vector<double> iv;
    };
    const std::vector<C1> cases = {
        {false, {1, 1, 1, 1, 1}},
        {false, {0.3, 2.0, 0.05, 4.0, 1.0, 0.7}},
        {false, {0.3, 0.0, 1.5, 0.0, 4.0, 1.0}},       // double knots, next to the end
        {false, {0.3, 2.0, 0.0, 0.0, 4.0, 1.0, 0.2}},  // triple knot
        {true, {0.3, 2.0, 0.05, 4.0, 1.0, 0.7, 3.0}},
        {true, {0.0, 2.0, 0.05, 0.0, 1.0, 0.7, 3.0}},
        {true, {0.5, 2.0, 0.0, 0.0, 1.0, 0.7, 3.0, 1.1}},  // triple knot
    };
    for (const C1& c : cases) {
        const int m = static_cast<int>(c.iv.size()) + (c.closed ? 0 : 1);
        const std::vector<double> pts = randomPoints(rng, m, 3);
        const bspline_ref::Curve curve =
            c.closed ? bspline_ref::unwrapClosed(pts, m, 3, c.iv, 4) : bspline_ref::extendOpen(pts, m, 3, c.iv);
        const int N = curve.numPoints();
        const double t0 = curve.knots[2], t1 = curve.knots[N - 1];
        for (int k = 1; k <= 3; ++k) {
            const bspline_ref::Curve r = bspline_ref::refineMidpoints(curve, k);
            std::uniform_real_distribution<double> ut(t0, t1);
            for (int s = 0; s < 50; ++s) {
                const double t = ut(rng);
                const std::vector<double> a = bspline_ref::evaluate(curve, t);
                const std::vector<double> b = bspline_ref::evaluate(r, t);
                for (int d = 0; d < 3; ++d) EXPECT_NEAR(a[d], b[d], 1e-12 * (1 + std::abs(a[d])));
            }
        }
        // The open phantom end condition is the natural one: zero second derivative at both ends
        // of the domain. The end pieces are exact cubics: fit one through 4 samples inside the
        // piece and differentiate it at the end.
        if (!c.closed) {
            for (int end = 0; end < 2; ++end) {
                const double a = end == 0 ? t0 : t1;
                const double len = end == 0 ? curve.knots[3] - curve.knots[2]
                                            : curve.knots[N - 1] - curve.knots[N - 2];
                const double h = (end == 0 ? 0.25 : -0.25) * len;
                std::vector<double> f[4];
                for (int q = 0; q < 4; ++q) f[q] = bspline_ref::evaluate(curve, a + (q + 0.5) * h);
                for (int d = 0; d < 3; ++d) {
                    // Newton form on nodes x = 0.5, 1.5, 2.5, 3.5 (units of h), p''(0) / h^2.
                    const double f0 = f[0][d], f1 = f[1][d], f2 = f[2][d], f3 = f[3][d];
                    const double d2 = (f2 - 2 * f1 + f0) / 2, d3 = (f3 - 3 * f2 + 3 * f1 - f0) / 6;
                    const double second = (2 * d2 + 2 * d3 * (-0.5 - 1.5 - 2.5)) / (h * h);
                    EXPECT_NEAR(second, 0.0, 1e-9 * (1 + maxAbs(pts)) / (len * len)) << "end " << end;
                }
            }
        }
    }
}

// Uniform intervals: cubic B-spline subdivision masks (1, 6, 1)/8 and (1, 1)/2; at an open end
// with the phantom rule the end point stays put.
TEST(BSplineReference, UniformMasks) {
    std::mt19937 rng(3);
    const int m = 6;
    const std::vector<double> p = randomPoints(rng, m, 1);
    const std::vector<double> closed = bspline_ref::refinePolygon(p, m, 1, std::vector<double>(m, 2.0), true, 1);
    ASSERT_EQ(static_cast<int>(closed.size()), 2 * m);
    for (int i = 0; i < m; ++i) {
        const double a = p[(i + m - 1) % m], b = p[i], c = p[(i + 1) % m];
        EXPECT_NEAR(closed[2 * i], (a + 6 * b + c) / 8, 1e-14);
        EXPECT_NEAR(closed[2 * i + 1], (b + c) / 2, 1e-14);
    }
    const std::vector<double> open = bspline_ref::refinePolygon(p, m, 1, std::vector<double>(m - 1, 0.5), false, 1);
    ASSERT_EQ(static_cast<int>(open.size()), 2 * m - 1);
    EXPECT_NEAR(open[0], p[0], 1e-14);
    EXPECT_NEAR(open[2 * m - 2], p[m - 1], 1e-14);
    for (int i = 1; i + 1 < m; ++i) EXPECT_NEAR(open[2 * i], (p[i - 1] + 6 * p[i] + p[i + 1]) / 8, 1e-14);
    for (int i = 0; i + 1 < m; ++i) EXPECT_NEAR(open[2 * i + 1], (p[i] + p[i + 1]) / 2, 1e-14);
}

// Interval 0 on the first and last edge of an open polygon (d_1 = 0) with the mirrored phantom is
// the clamped cubic B-spline: the same curve as P_0..P_{m-1} on the open knot vector
// [0, 0, 0, 0, d_2, d_2 + d_3, ..., T, T, T, T] (no phantom), by a Cox-de Boor recursion written
// here on that knot vector. (The phantom's basis function vanishes on the domain; the knot at the
// end is triple, and the fourth copy of the clamped vector does not change the functions there.)
TEST(BSplineReference, ZeroEndIntervalIsTheClampedSpline) {
    std::mt19937 rng(17);
    const int m = 8;
    std::vector<double> iv = randomIntervals(rng, m - 1, {0, m - 2});
    const std::vector<double> pts = randomPoints(rng, m, 3);
    const bspline_ref::Curve curve = bspline_ref::extendOpen(pts, m, 3, iv);
    // Open knot vector, m + 4 knots.
    std::vector<double> u(4, 0.0);
    for (int e = 1; e <= m - 3; ++e) u.push_back(u.back() + iv[e]);
    const double T = u.back();
    for (int r = 0; r < 3; ++r) u.push_back(T);
    ASSERT_EQ(static_cast<int>(u.size()), m + 4);
    const double t0 = curve.knots[2];  // the reference's domain is [t0, t0 + T]
    ASSERT_EQ(curve.knots[1], t0);    // triple knot: K_1 = K_2 = K_3
    ASSERT_EQ(curve.knots[3], t0);
    ASSERT_NEAR(curve.knots[curve.numPoints() - 1] - t0, T, 1e-12);
    auto clamped = [&](double t) {
        const int nb = m + 3;
        std::vector<double> B(static_cast<size_t>(nb), 0.0);
        for (int q = 0; q < nb; ++q) B[q] = (u[q] <= t && t < u[q + 1]) ? 1.0 : 0.0;
        for (int p = 1; p <= 3; ++p)
            for (int q = 0; q + p < nb; ++q) {
                double v = 0.0;
                if (u[q + p] > u[q]) v += (t - u[q]) / (u[q + p] - u[q]) * B[q];
                if (u[q + p + 1] > u[q + 1]) v += (u[q + p + 1] - t) / (u[q + p + 1] - u[q + 1]) * B[q + 1];
                B[q] = v;
            }
        std::vector<double> out(3, 0.0);
        for (int j = 0; j < m; ++j)
            for (int d = 0; d < 3; ++d) out[d] += B[j] * pts[j * 3 + d];
        return out;
    };
    double worst = 0;
    for (int s = 0; s < 400; ++s) {
        const double t = T * s / 400.0;  // t = 0 included: P_0 interpolated
        const std::vector<double> a = bspline_ref::evaluate(curve, t0 + t), b = clamped(t);
        for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(a[d] - b[d]));
    }
    EXPECT_LE(worst, 1e-13 * (1 + maxAbs(pts)));
    std::printf("d_1 = 0 against the clamped spline: max |difference| %.3g over 400 samples\n", worst);
    const std::vector<double> p0 = bspline_ref::evaluate(curve, t0);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(p0[d], pts[d], 1e-14 * (1 + maxAbs(pts)));
    // The natural end condition is gone: the second derivative at t = 0 is not 0 (it is
    // 6 (P_0 - (1 + d_2/d_3) P_1 + (d_2/d_3) P_2) / d_2^2 for the clamped spline).
    const double h = 1e-3 * iv[1];
    const std::vector<double> f0 = bspline_ref::evaluate(curve, t0), f1 = bspline_ref::evaluate(curve, t0 + h),
                              f2 = bspline_ref::evaluate(curve, t0 + 2 * h);
    double second = 0;
    for (int d = 0; d < 3; ++d) second = std::max(second, std::abs(f0[d] - 2 * f1[d] + f2[d]) / (h * h));
    EXPECT_GT(second, 1e-2);
}

// ---------------------------------------------------------------------------------------------
// The library against the reference.

TEST(NurbsReproduction, TorusNonUniform) {
    std::mt19937 rng(101);
    runCase(torusGrid(rng, {}, {}), 11, "torus 7x6");
}

TEST(NurbsReproduction, TorusWithZeroIntervals) {
    std::mt19937 rng(102);
    runCase(torusGrid(rng, {2, 5}, {1, 4}), 12, "torus 7x6 zeros u{2,5} v{1,4}");
    std::mt19937 rng2(103);
    runCase(torusGrid(rng2, {0}, {3}), 13, "torus 7x6 zeros u{0} v{3}");
}

TEST(NurbsReproduction, OpenGridNonUniform) {
    std::mt19937 rng(201);
    runCase(openGrid(rng, {}, {}), 21, "open 6x5");
}

TEST(NurbsReproduction, OpenGridWithZeroIntervals) {
    std::mt19937 rng(202);
    runCase(openGrid(rng, {1, 3}, {2}), 22, "open 6x5 zeros u{1,3} v{2}");
    std::mt19937 rng2(203);
    runCase(openGrid(rng2, {2}, {1}), 23, "open 6x5 zeros u{2} v{1}");
}

// Clamped (open knot vector) boundary: interval 0 on the first and last strip in both directions,
// so every boundary edge and corner carries a triple knot (the corner faces have zero area).
TEST(NurbsReproduction, OpenGridClampedAtTheBoundary) {
    std::mt19937 rng(204);
    runCase(openGrid(rng, {0, 4}, {0, 3}), 24, "open 6x5 clamped u{0,4} v{0,3}");
    Grid g;  // uniform interior, as the clamped Poisson meshes
    g.mu = 6;
    g.mv = 6;
    g.ivU = {0, 1, 1, 1, 0};
    g.ivV = {0, 1, 1, 1, 0};
    runCase(g, 25, "open 6x6 uniform clamped");
}

TEST(NurbsReproduction, CylinderNonUniform) {
    std::mt19937 rng(301);
    Grid g;
    g.mu = 7;
    g.mv = 5;
    g.closedU = true;
    g.ivU = randomIntervals(rng, g.mu, {3});
    g.ivV = randomIntervals(rng, g.mv - 1, {2});
    runCase(g, 31, "cylinder 7x5 zeros u{3} v{2}");
}

// Guard against a comparison that cannot fail: non-uniform intervals change the table, and the
// reference for uniform intervals does not match the non-uniform refinement.
TEST(NurbsReproduction, NonUniformDiffersFromUniform) {
    std::mt19937 rng(401);
    const Grid g = openGrid(rng, {2}, {});
    Grid uni = g;
    std::fill(uni.ivU.begin(), uni.ivU.end(), 1.0);
    std::fill(uni.ivV.begin(), uni.ivV.end(), 1.0);
    // The uniform grid must have the same refined topology for a like-for-like comparison, so keep
    // the zero strip.
    uni.ivU[2] = 0.0;
    const std::vector<double> pts = randomPoints(rng, g.mu * g.mv, 3);
    Refiner a(buildMesh(g)), b(buildMesh(uni));
    a.refineTo(1);
    b.refineTo(1);
    const StencilTable<double> ta = a.factorizedTable(1), tb = b.factorizedTable(1);
    ASSERT_EQ(ta.numStencils(), tb.numStencils());
    const std::vector<double> pa = hnuss::far::applyTable(ta, pts, 3);
    const std::vector<double> pb = hnuss::far::applyTable(tb, pts, 3);
    double diff = 0;
    for (size_t i = 0; i < pa.size(); ++i) diff = std::max(diff, std::abs(pa[i] - pb[i]));
    EXPECT_GT(diff, 1e-2);

    // The uniform reference placed on the non-uniform library result must be detected as wrong.
    const GridPositions gp = trackPositions(a, g);
    int MU = 0, MV = 0;
    const std::vector<double> refUni =
        bspline_ref::refineGrid(pts, uni.mu, uni.mv, 3, uni.ivU, false, uni.ivV, false, 1, &MU, &MV);
    double worst = 0;
    for (size_t c = 0; c < gp.pos[1].size(); ++c)
        for (int d = 0; d < 3; ++d)
            worst = std::max(worst, std::abs(pa[c * 3 + d] - refUni[(gp.pos[1][c][0] + MU * gp.pos[1][c][1]) * 3 + d]));
    EXPECT_GT(worst, 1e-2);
}

}  // namespace
