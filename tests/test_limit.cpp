// Limit stencils (far/limit_stencil_table.h) against independent computations:
//  1. regular meshes (closed torus grid, open grid, random non-uniform intervals, zero strips): the
//     limit and its first and second derivatives equal a tensor-product Cox-de Boor evaluation of
//     the (phantom-extended) control net written here (tests/bspline_reference.h), 1e-12 relative;
//  2. meshes with EPs: positions, along-edge tangents and unit normals from the two faces of every
//     interior edge agree (C0 / G1), also 1e-6 from an EP and at the EP, where all faces around a
//     vertex give one point and one normal;
//  3. derivatives equal central finite differences of the positions (and second derivatives those
//     of the first derivatives), near EPs too;
//  4. nestedness: the limit of level k (LimitOptions::sourceLevel) equals that of level 0; refined
//     vertex points converge to createForVertices(0);
//  5. bad locations throw Error naming the location index.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "bspline_reference.h"
#include "mesh_generators.h"
#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "far/topology_descriptor.h"

namespace far = hnuss::far;
using far::IntervalTag;
using far::LimitLocation;
using far::LimitOptions;
using far::LimitStencilFactory;
using far::LimitStencilTable;
using far::Mesh;
using far::TopologyDescriptor;

namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double angleBetween(const Vec3& a, const Vec3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }
std::string str(const Vec3& a) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", a[0], a[1], a[2]);
    return buf;
}
std::string locStr(const LimitLocation& l) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(face %d, u %.17g, v %.17g)", l.face, l.u, l.v);
    return buf;
}

std::string dataPath(const std::string& name) {
    return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name;
}

// ---------------------------------------------------------------------------------------------
// Evaluation through the library: all weight arrays applied by a plain CSR loop written here.

struct Evaluated {
    std::vector<Vec3> p, du, dv, duu, duv, dvv;
};

std::vector<Vec3> applyWeights(const LimitStencilTable<double>& t, const std::vector<double>& w,
                               const std::vector<double>& pts) {
    std::vector<Vec3> out(static_cast<size_t>(t.numStencils()), Vec3{0, 0, 0});
    for (int r = 0; r < t.numStencils(); ++r)
        for (int k = 0; k < t.sizes[r]; ++k) {
            const int64_t o = t.offsets[r] + k;
            const int src = t.indices[o];
            for (int d = 0; d < 3; ++d) out[r][d] += w[o] * pts[3 * static_cast<size_t>(src) + d];
        }
    return out;
}

// Structure of a limit table: CSR consistency, parallel arrays, affine invariance (weights sum to
// 1, derivative weights to 0). Reports at most a few failures.
void checkTableStructure(const LimitStencilTable<double>& t, int numStencils, int numSources,
                         bool second, const std::string& name) {
    ASSERT_EQ(t.numStencils(), numStencils) << name;
    ASSERT_EQ(t.numSources, numSources) << name;
    ASSERT_EQ(t.offsets.size(), t.sizes.size()) << name;
    int64_t total = 0;
    for (int r = 0; r < t.numStencils(); ++r) {
        ASSERT_EQ(t.offsets[r], total) << name << " stencil " << r;
        total += t.sizes[r];
    }
    ASSERT_EQ(static_cast<int64_t>(t.indices.size()), total) << name;
    ASSERT_EQ(static_cast<int64_t>(t.weights.size()), total) << name;
    ASSERT_EQ(static_cast<int64_t>(t.duWeights.size()), total) << name;
    ASSERT_EQ(static_cast<int64_t>(t.dvWeights.size()), total) << name;
    if (second) {
        ASSERT_EQ(static_cast<int64_t>(t.duuWeights.size()), total) << name;
        ASSERT_EQ(static_cast<int64_t>(t.duvWeights.size()), total) << name;
        ASSERT_EQ(static_cast<int64_t>(t.dvvWeights.size()), total) << name;
    }
    for (int idx : t.indices) ASSERT_TRUE(idx >= 0 && idx < numSources) << name << ": index " << idx;
    int bad = 0;
    for (int r = 0; r < t.numStencils() && bad < 5; ++r) {
        double s = 0, su = 0, sv = 0, au = 0, av = 0;
        for (int k = 0; k < t.sizes[r]; ++k) {
            const int64_t o = t.offsets[r] + k;
            s += t.weights[o];
            su += t.duWeights[o];
            sv += t.dvWeights[o];
            au += std::abs(t.duWeights[o]);
            av += std::abs(t.dvWeights[o]);
        }
        // Derivative weights: 1e-9 relative, the accuracy of the 1e-9 rad normal test (iterating a
        // local scheme k times and scaling by 2^k loses about k bits near an EP).
        if (!(std::abs(s - 1) <= 1e-12) || !(std::abs(su) <= 1e-9 * (1 + au)) ||
            !(std::abs(sv) <= 1e-9 * (1 + av))) {
            ++bad;
            ADD_FAILURE() << name << " stencil " << r << ": weight sums " << s << ", du " << su
                          << ", dv " << sv << " (want 1, 0, 0)";
        }
    }
}

Evaluated evaluate(LimitStencilFactory& factory, const std::vector<LimitLocation>& locs,
                   const std::vector<double>& pts, bool second, int sourceLevel = 0,
                   const std::string& name = "") {
    LimitOptions opts;
    opts.secondDerivatives = second;
    opts.sourceLevel = sourceLevel;
    const LimitStencilTable<double> t = factory.create(locs, opts);
    Evaluated e;
    checkTableStructure(t, static_cast<int>(locs.size()), static_cast<int>(pts.size() / 3), second,
                        name);
    if (::testing::Test::HasFatalFailure()) return e;
    e.p = applyWeights(t, t.weights, pts);
    e.du = applyWeights(t, t.duWeights, pts);
    e.dv = applyWeights(t, t.dvWeights, pts);
    if (second) {
        e.duu = applyWeights(t, t.duuWeights, pts);
        e.duv = applyWeights(t, t.duvWeights, pts);
        e.dvv = applyWeights(t, t.dvvWeights, pts);
    }
    // applyLimitTable (the library's reference path) must agree with the plain loop.
    const far::LimitPoints lp = far::applyLimitTable(t, pts, 3);
    EXPECT_EQ(lp.position.size(), locs.size() * 3) << name;
    EXPECT_EQ(lp.du.size(), locs.size() * 3) << name;
    EXPECT_EQ(lp.dv.size(), locs.size() * 3) << name;
    if (lp.position.size() == locs.size() * 3 && lp.du.size() == locs.size() * 3 &&
        lp.dv.size() == locs.size() * 3) {
        int bad = 0;
        for (size_t i = 0; i < locs.size() && bad < 3; ++i)
            for (int d = 0; d < 3; ++d) {
                const double tol = 1e-13 * (1 + std::abs(e.p[i][d]) + norm(e.du[i]) + norm(e.dv[i]));
                if (!(std::abs(lp.position[3 * i + d] - e.p[i][d]) <= tol) ||
                    !(std::abs(lp.du[3 * i + d] - e.du[i][d]) <= tol) ||
                    !(std::abs(lp.dv[3 * i + d] - e.dv[i][d]) <= tol)) {
                    ++bad;
                    ADD_FAILURE() << name << ": applyLimitTable differs from the weights at location "
                                  << i;
                    break;
                }
            }
    }
    return e;
}

// ---------------------------------------------------------------------------------------------
// Regular grids and the tensor-product reference.

// Tensor grid: vertex (i, j) = i + mu * j. ivU[e]: interval of the u-edges (e, j)-(e+1, j) (one
// strip); ivV[e]: of the v-edges (i, e)-(i, e+1). Closed directions wrap. Face (i, j) =
// i + fu * j with corners (i,j), (i+1,j), (i+1,j+1), (i,j+1): u along i, v along j.
struct Grid {
    int mu = 0, mv = 0;
    bool closedU = false, closedV = false;
    std::vector<double> ivU, ivV;
    int fu() const { return closedU ? mu : mu - 1; }
    int fv() const { return closedV ? mv : mv - 1; }
};

TopologyDescriptor gridDescriptor(const Grid& g) {
    TopologyDescriptor desc;
    desc.numVertices = g.mu * g.mv;
    auto vid = [&](int i, int j) { return (i % g.mu) + g.mu * (j % g.mv); };
    for (int j = 0; j < g.fv(); ++j)
        for (int i = 0; i < g.fu(); ++i) {
            desc.faceVertexCounts.push_back(4);
            for (int v : {vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)})
                desc.faceVertexIndices.push_back(v);
        }
    for (int e = 0; e < static_cast<int>(g.ivU.size()); ++e)  // one tag per strip
        desc.intervals.push_back(IntervalTag{vid(e, 0), vid(e + 1, 0), g.ivU[e], 0});
    for (int e = 0; e < static_cast<int>(g.ivV.size()); ++e)
        desc.intervals.push_back(IntervalTag{vid(0, e), vid(0, e + 1), g.ivV[e], 0});
    return desc;
}

// Random intervals, log-uniform with ratios up to 100:1 (the extremes 0.03 and 3 both occur);
// indices in `zeros` set to 0.
std::vector<double> randomIntervals(std::mt19937& rng, int n, const std::vector<int>& zeros = {}) {
    std::uniform_real_distribution<double> ex(0.0, std::log(100.0));
    std::vector<double> d(static_cast<size_t>(n));
    for (double& x : d) x = 0.03 * std::exp(ex(rng));
    std::vector<int> nz;
    for (int i = 0; i < n; ++i)
        if (std::find(zeros.begin(), zeros.end(), i) == zeros.end()) nz.push_back(i);
    auto cmp = [&](int a, int b) { return d[a] < d[b]; };
    if (nz.size() >= 2) {
        d[*std::min_element(nz.begin(), nz.end(), cmp)] = 0.03;
        d[*std::max_element(nz.begin(), nz.end(), cmp)] = 3.0;
    }
    for (int z : zeros) d[z] = 0.0;
    return d;
}

std::vector<double> randomPoints(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    std::vector<double> p(static_cast<size_t>(n) * 3);
    for (double& x : p) x = u(rng);
    return p;
}

// One direction of a grid as a cubic B-spline: the extended control sequence Q_0..Q_{N-1} (each a
// combination of grid indices: the mirrored phantoms 2 P_0 - P_1 at open ends, wrapped copies when
// closed), its knots K_0..K_{N+1} (Q_k = b(K_k, K_{k+1}, K_{k+2})), the standard knot vector, and
// per face (the piece between grid points i and i+1) its span.
struct Axis {
    std::vector<std::vector<std::pair<int, double>>> ctrl;
    std::vector<double> K, u;
    std::vector<int> faceSpan;
    std::vector<double> faceLen;
};

Axis makeAxis(int m, bool closed, const std::vector<double>& iv) {
    Axis a;
    std::vector<double> gaps;  // gaps[k] = K_{k+1} - K_k = interval of edge Q_{k-1} Q_k
    if (closed) {
        const int W = 3;
        auto mod = [m](int x) { return ((x % m) + m) % m; };
        const int N = m + 2 * W;
        for (int k = 0; k < N; ++k) a.ctrl.push_back({{mod(k - W), 1.0}});
        for (int k = 0; k <= N; ++k) gaps.push_back(iv[mod(k - 1 - W)]);
        for (int i = 0; i < m; ++i) a.faceSpan.push_back(i + W + 2);  // Q_{i+W}..Q_{i+W+1}
    } else {
        a.ctrl.push_back({{0, 2.0}, {1, -1.0}});
        for (int i = 0; i < m; ++i) a.ctrl.push_back({{i, 1.0}});
        a.ctrl.push_back({{m - 1, 2.0}, {m - 2, -1.0}});
        gaps.push_back(iv[1]);  // beyond the phantom
        gaps.push_back(iv[0]);  // the phantom edge
        for (double d : iv) gaps.push_back(d);
        gaps.push_back(iv[m - 2]);
        gaps.push_back(iv[m - 3]);
        for (int i = 0; i + 1 < m; ++i) a.faceSpan.push_back(i + 3);  // Q_{i+1}..Q_{i+2}
    }
    a.K.push_back(0.0);
    for (double g : gaps) a.K.push_back(a.K.back() + g);
    a.u = bspline_ref::standardKnots(a.K);
    for (int s : a.faceSpan) a.faceLen.push_back(a.u[s + 1] - a.u[s]);
    return a;
}

// Basis values and derivatives with respect to the face parameter x in [0, 1] on face i. A face of
// zero length (zero-interval strip, a multiple knot) is the single knot value: the basis there is
// taken from the nearest span of positive length (any side gives the same values: the basis is
// continuous), and every derivative in this direction is 0 (d/dx = length * d/dt).
void axisBasis(const Axis& a, int face, double x, std::vector<double>* N, std::vector<double>* dN,
               std::vector<double>* ddN) {
    const int span = a.faceSpan[face];
    const double len = a.faceLen[face];
    if (len > 0) {
        const double t = a.u[span] + x * len;
        bspline_ref::cubicBasisOnSpan(a.u, span, t, N, dN, ddN);
        for (double& d : *dN) d *= len;
        for (double& d : *ddN) d *= len * len;
        return;
    }
    const double t = a.u[span];
    int s = span - 1;
    while (s >= 0 && !(a.u[s + 1] > a.u[s])) --s;
    bspline_ref::cubicBasisOnSpan(a.u, s, t, N, dN, ddN);
    std::fill(dN->begin(), dN->end(), 0.0);
    std::fill(ddN->begin(), ddN->end(), 0.0);
}

// Expected limit quantities at (face, u, v) of a grid: position, du, dv, duu, duv, dvv, and for
// each the magnitude of its terms (sum of |basis| * |control point|), used to scale tolerances.
struct Expected {
    std::array<Vec3, 6> value;
    std::array<double, 6> magnitude;
};

Expected tensorReference(const Grid& g, const Axis& au, const Axis& av, const std::vector<double>& pts,
                         int fi, int fj, double u, double v) {
    std::vector<double> Nu, dNu, ddNu, Nv, dNv, ddNv;
    axisBasis(au, fi, u, &Nu, &dNu, &ddNu);
    axisBasis(av, fj, v, &Nv, &dNv, &ddNv);
    Expected e;
    for (auto& x : e.value) x = {0, 0, 0};
    e.magnitude.fill(0.0);
    for (size_t a = 0; a < Nu.size(); ++a) {
        if (Nu[a] == 0 && dNu[a] == 0 && ddNu[a] == 0) continue;
        for (size_t b = 0; b < Nv.size(); ++b) {
            if (Nv[b] == 0 && dNv[b] == 0 && ddNv[b] == 0) continue;
            Vec3 C{0, 0, 0};
            for (const auto& [x, cx] : au.ctrl[a])
                for (const auto& [y, cy] : av.ctrl[b]) {
                    const size_t vid = static_cast<size_t>(x + g.mu * y);
                    for (int d = 0; d < 3; ++d) C[d] += cx * cy * pts[3 * vid + d];
                }
            const double w[6] = {Nu[a] * Nv[b],  dNu[a] * Nv[b],  Nu[a] * dNv[b],
                                 ddNu[a] * Nv[b], dNu[a] * dNv[b], Nu[a] * ddNv[b]};
            for (int q = 0; q < 6; ++q) {
                e.value[q] = add(e.value[q], scale(C, w[q]));
                e.magnitude[q] += std::abs(w[q]) * norm(C);
            }
        }
    }
    return e;
}

// The test's own check of the reference: partition of unity and derivatives against finite
// differences of the basis, on a knot vector with double and triple knots.
TEST(LimitReference, CoxDeBoorDerivativesMatchFiniteDifferences) {
    const std::vector<double> u = {-1, 0, 0.5, 0.5, 2, 2.1, 2.1, 2.1, 5, 6, 6.2, 9, 10};
    std::vector<double> N, dN, ddN, Np, dNp, ddNp, Nm, dNm, ddNm;
    const double h = 1e-5;
    int spans = 0;
    for (int s = 3; s + 4 < static_cast<int>(u.size()); ++s) {
        if (!(u[s + 1] > u[s])) continue;
        ++spans;
        for (double x : {0.1, 0.5, 0.9}) {
            const double t = u[s] + x * (u[s + 1] - u[s]);
            bspline_ref::cubicBasisOnSpan(u, s, t, &N, &dN, &ddN);
            bspline_ref::cubicBasisOnSpan(u, s, t + h, &Np, &dNp, &ddNp);
            bspline_ref::cubicBasisOnSpan(u, s, t - h, &Nm, &dNm, &ddNm);
            double sum = 0;
            for (size_t j = 0; j < N.size(); ++j) {
                sum += N[j];
                EXPECT_NEAR(dN[j], (Np[j] - Nm[j]) / (2 * h), 1e-6) << "span " << s << " j " << j;
                EXPECT_NEAR(ddN[j], (dNp[j] - dNm[j]) / (2 * h), 1e-5) << "span " << s << " j " << j;
                EXPECT_NEAR(ddN[j], (Np[j] - 2 * N[j] + Nm[j]) / (h * h), 1e-3) << "span " << s;
            }
            EXPECT_NEAR(sum, 1.0, 1e-14) << "span " << s;
        }
    }
    EXPECT_EQ(spans, 4);
    // At a double knot the basis is C1 (left and right pieces agree in value and slope), at a
    // triple knot C0.
    bspline_ref::cubicBasisOnSpan(u, 1, 0.5, &N, &dN, &ddN);  // [0, 0.5] right end
    bspline_ref::cubicBasisOnSpan(u, 3, 0.5, &Np, &dNp, &ddNp);  // [0.5, 2] left end
    for (size_t j = 0; j < N.size(); ++j) {
        EXPECT_NEAR(N[j], Np[j], 1e-14);
        EXPECT_NEAR(dN[j], dNp[j], 1e-13);
    }
}

std::vector<std::pair<double, double>> sampleParameters(std::mt19937& rng, int randomCount) {
    std::vector<std::pair<double, double>> uv = {{0, 0},   {1, 0},   {1, 1},   {0, 1},  {0.5, 0},
                                                 {1, 0.5}, {0.5, 1}, {0, 0.5}, {0.5, 0.5}};
    std::uniform_real_distribution<double> r(0.0, 1.0);
    for (int k = 0; k < randomCount; ++k) uv.push_back({r(rng), r(rng)});
    return uv;
}

void checkGridAgainstReference(const Grid& g, unsigned seed, const std::string& name) {
    std::mt19937 rng(seed);
    const Mesh mesh = Mesh::fromDescriptor(gridDescriptor(g));
    ASSERT_EQ(mesh.numFaces(), g.fu() * g.fv()) << name;
    // The strips must carry the intervals we asked for (else the reference would be off).
    for (int j = 0; j < g.fv(); ++j)
        for (int i = 0; i < g.fu(); ++i) {
            const int f = i + g.fu() * j;
            ASSERT_EQ(mesh.edgeInterval(mesh.faceEdge(f, 0)), g.ivU[i]) << name << " face " << f;
            ASSERT_EQ(mesh.edgeInterval(mesh.faceEdge(f, 1)), g.ivV[j]) << name << " face " << f;
        }
    const std::vector<double> pts = randomPoints(rng, g.mu * g.mv);
    const Axis au = makeAxis(g.mu, g.closedU, g.ivU);
    const Axis av = makeAxis(g.mv, g.closedV, g.ivV);

    std::vector<LimitLocation> locs;
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (const auto& [u, v] : sampleParameters(rng, 3)) locs.push_back({f, u, v});

    LimitStencilFactory factory(mesh);
    ASSERT_EQ(factory.numFaces(), mesh.numFaces()) << name;
    const Evaluated ev = evaluate(factory, locs, pts, /*second=*/true, 0, name);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const char* what[6] = {"position", "du", "dv", "duu", "duv", "dvv"};
    const std::vector<Vec3>* got[6] = {&ev.p, &ev.du, &ev.dv, &ev.duu, &ev.duv, &ev.dvv};
    int bad = 0;
    double worst = 0;
    for (size_t i = 0; i < locs.size(); ++i) {
        const int fi = locs[i].face % g.fu(), fj = locs[i].face / g.fu();
        const Expected e = tensorReference(g, au, av, pts, fi, fj, locs[i].u, locs[i].v);
        for (int q = 0; q < 6; ++q) {
            const double err = norm(sub((*got[q])[i], e.value[q]));
            const double tol = 1e-12 * std::max(e.magnitude[q], 1e-3);
            worst = std::max(worst, err / std::max(e.magnitude[q], 1e-3));
            if (!(err <= tol) && bad++ < 8)
                ADD_FAILURE() << name << ": " << what[q] << " at location " << i << " "
                              << locStr(locs[i]) << " (grid face " << fi << "," << fj
                              << "): expected " << str(e.value[q]) << ", got " << str((*got[q])[i])
                              << ", error " << err << " > " << tol;
        }
    }
    EXPECT_EQ(bad, 0) << name << ": " << bad << " mismatches; worst relative error " << worst;
}

TEST(LimitRegular, ClosedTorusGridMatchesTensorBSpline) {
    std::mt19937 rng(101);
    Grid g;
    g.mu = 7;
    g.mv = 6;
    g.closedU = g.closedV = true;
    g.ivU = randomIntervals(rng, 7);
    g.ivV = randomIntervals(rng, 6);
    checkGridAgainstReference(g, 1, "torus 7x6 random intervals");
}

TEST(LimitRegular, OpenGridMatchesPhantomExtendedTensorBSpline) {
    Grid uniform;  // the smallest open grid, uniform intervals
    uniform.mu = uniform.mv = 4;
    uniform.ivU.assign(3, 1.0);
    uniform.ivV.assign(3, 1.0);
    checkGridAgainstReference(uniform, 6, "open 4x4 uniform intervals");
    std::mt19937 rng(202);
    Grid g;
    g.mu = 7;
    g.mv = 5;
    g.ivU = randomIntervals(rng, 6);
    g.ivV = randomIntervals(rng, 4);
    checkGridAgainstReference(g, 2, "open 7x5 random intervals");
    Grid small;  // the smallest open grid: 4 x 4 points, one interior face, every face at the boundary
    small.mu = small.mv = 4;
    small.ivU = randomIntervals(rng, 3);
    small.ivV = randomIntervals(rng, 3);
    checkGridAgainstReference(small, 3, "open 4x4 random intervals");
}

// Zero-interval strips away from EPs are multiple knots. A face of a zero strip has a degenerate
// knot rectangle: its limit is the knot line itself, independent of the zero-width parameter, and
// every derivative in that direction is 0 (the face interval is a factor). Next to the strip the
// faces are ordinary pieces of the spline with a double (one zero strip) or triple (two adjacent
// zero strips) knot; each face uses its own piece, so one-sided derivatives are well defined.
TEST(LimitRegular, ZeroIntervalStripsAreMultipleKnots) {
    std::mt19937 rng(303);
    Grid g;
    g.mu = 8;
    g.mv = 7;
    g.closedU = g.closedV = true;
    g.ivU = randomIntervals(rng, 8, {3});      // double knot in u
    g.ivV = randomIntervals(rng, 7, {1, 2});   // triple knot in v
    checkGridAgainstReference(g, 4, "torus 8x7 with zero strips");
    Grid o;
    o.mu = 8;
    o.mv = 6;
    o.ivU = randomIntervals(rng, 7, {3});
    o.ivV = randomIntervals(rng, 5, {2});
    checkGridAgainstReference(o, 5, "open 8x6 with zero strips");
}

// ---------------------------------------------------------------------------------------------
// Meshes with EPs: continuity across edges and at vertices.

struct TestMesh {
    std::string name;
    TopologyDescriptor desc;
    std::vector<double> positions;
};

TestMesh loadMesh(const std::string& file) {
    far::ObjData d = far::readObj(dataPath(file));
    return {file, d.topology, d.positions};
}

// A closed torus-like grid (regular, random non-uniform intervals) with torus positions.
TestMesh torusGrid(unsigned seed, int mu, int mv) {
    std::mt19937 rng(seed);
    Grid g;
    g.mu = mu;
    g.mv = mv;
    g.closedU = g.closedV = true;
    g.ivU = randomIntervals(rng, mu);
    g.ivV = randomIntervals(rng, mv);
    TestMesh t;
    t.name = "torus grid " + std::to_string(mu) + "x" + std::to_string(mv) + " random intervals";
    t.desc = gridDescriptor(g);
    const double pi = std::acos(-1.0);
    for (int j = 0; j < mv; ++j)
        for (int i = 0; i < mu; ++i) {
            const double a = 2 * pi * i / mu, b = 2 * pi * j / mv;
            t.positions.insert(t.positions.end(), {(3 + std::cos(b)) * std::cos(a),
                                                   (3 + std::cos(b)) * std::sin(a), std::sin(b)});
        }
    return t;
}

double meshSize(const std::vector<double>& pts) {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (size_t i = 0; i + 2 < pts.size(); i += 3)
        for (int d = 0; d < 3; ++d) {
            lo[d] = std::min(lo[d], pts[i + d]);
            hi[d] = std::max(hi[d], pts[i + d]);
        }
    return norm(sub(hi, lo));
}

// Positions moved by up to 5% of the mesh size (fixed seed): the planar meshes become curved, so
// that normals carry information.
std::vector<double> perturbed(const std::vector<double>& pts, unsigned seed) {
    std::mt19937 rng(seed);
    const double s = 0.05 * meshSize(pts);
    std::uniform_real_distribution<double> r(-s, s);
    std::vector<double> out = pts;
    for (double& x : out) x += r(rng);
    return out;
}

// (u, v) of the point at parameter s in [0, 1] along edge k of a quad (from corner k to k+1); and
// (alongEdge) the derivative d/ds there from du, dv.
LimitLocation edgeLocation(int face, int k, double s) {
    switch (k) {
        case 0: return {face, s, 0.0};
        case 1: return {face, 1.0, s};
        case 2: return {face, 1.0 - s, 1.0};
        default: return {face, 0.0, 1.0 - s};
    }
}
Vec3 alongEdge(int k, const Vec3& du, const Vec3& dv) {
    switch (k) {
        case 0: return du;
        case 1: return dv;
        case 2: return scale(du, -1);
        default: return scale(dv, -1);
    }
}
// (u, v) of corner k of a quad.
LimitLocation cornerLocation(int face, int k) { return edgeLocation(face, k, 0.0); }

std::vector<TestMesh> epMeshes() {
    std::vector<TestMesh> m;
    for (const char* f : {"cube.obj", "cube_nonuniform.obj", "closed_ep56.obj", "square_val3.obj",
                          "square_val5.obj", "square_val6.obj", "square_val7.obj", "square_val8.obj",
                          "square_val5_nonuniform.obj", "square_val6_nonuniform.obj",
                          "square_val7_nonuniform.obj", "torus_nonuniform.obj"})
        m.push_back(loadMesh(f));
    m.push_back(torusGrid(404, 6, 5));
    return m;
}

// C0 and G1 across every interior edge: the two faces' points, along-edge tangents (the edge has
// one interval, so both faces parameterize the edge curve the same way) and unit normals at
// matching parameters, near and at the end vertices (EPs) included; then at every vertex, all the
// faces around it give one point and one normal.
void checkContinuity(const TestMesh& tm, const std::vector<double>& pts, const std::string& name) {
    const Mesh mesh = Mesh::fromDescriptor(tm.desc);
    const double size = meshSize(pts);
    LimitStencilFactory factory(mesh);
    ASSERT_EQ(factory.numFaces(), mesh.numFaces()) << name;

    // Dyadic, so that 1 - s is exact and both faces name the same point; 3 * 2^-22 ~ 7e-7 and
    // 3 * 2^-32 ~ 7e-10 from the end vertices, inside (not at the corner of) a sub-patch.
    const double nearA = 3 * std::ldexp(1.0, -22), nearB = 3 * std::ldexp(1.0, -32);
    const std::vector<double> params = {0.0,  nearB,        nearA,        0.125, 0.5,
                                        0.8125, 1 - nearA, 1 - nearB, 1.0};
    struct Pair {
        int edge, kA, kB;
        double s;
    };
    std::vector<LimitLocation> locs;
    std::vector<Pair> pairs;
    for (int e = 0; e < mesh.numEdges(); ++e) {
        const int h = mesh.edgeHalfEdge(e), t = mesh.heTwin(h);
        if (t < 0) continue;
        const int fA = mesh.heFace(h), fB = mesh.heFace(t);
        const int kA = h - mesh.faceOffset(fA), kB = t - mesh.faceOffset(fB);
        for (double s : params) {
            pairs.push_back({e, kA, kB, s});
            locs.push_back(edgeLocation(fA, kA, s));
            locs.push_back(edgeLocation(fB, kB, 1.0 - s));  // the twin runs the other way
        }
    }
    std::vector<std::vector<int>> vertexLocs(static_cast<size_t>(mesh.numVertices()));
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            vertexLocs[mesh.faceVertex(f, k)].push_back(static_cast<int>(locs.size()));
            locs.push_back(cornerLocation(f, k));
        }

    const Evaluated ev = evaluate(factory, locs, pts, false, 0, name);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    auto normalAt = [&](size_t i) { return cross(ev.du[i], ev.dv[i]); };
    int bad = 0;
    double worstPos = 0, worstAngle = 0, worstTangent = 0;
    for (size_t p = 0; p < pairs.size(); ++p) {
        const size_t a = 2 * p, b = 2 * p + 1;
        const double dp = norm(sub(ev.p[a], ev.p[b]));
        const Vec3 tA = alongEdge(pairs[p].kA, ev.du[a], ev.dv[a]);
        const Vec3 tB = alongEdge(pairs[p].kB, ev.du[b], ev.dv[b]);  // d/ds_B = -d/ds
        const double dt = norm(add(tA, tB));
        const double tScale = std::max(norm(tA), 1e-3 * size);
        const Vec3 nA = normalAt(a), nB = normalAt(b);
        const double ang = angleBetween(nA, nB);
        worstPos = std::max(worstPos, dp / size);
        worstTangent = std::max(worstTangent, dt / tScale);
        if (std::isfinite(ang)) worstAngle = std::max(worstAngle, ang);
        const bool degenerate = !(norm(nA) > 1e-9 * size * size) || !(norm(nB) > 1e-9 * size * size);
        if ((!(dp <= 1e-12 * size) || !(dt <= 1e-9 * tScale) || !(ang <= 1e-9) || degenerate) &&
            bad++ < 8) {
            const std::array<int, 2> ev2 = mesh.edgeVertices(pairs[p].edge);
            ADD_FAILURE() << name << ": edge " << pairs[p].edge << " (" << ev2[0] << "-" << ev2[1]
                          << ", valences " << mesh.valence(ev2[0]) << "," << mesh.valence(ev2[1])
                          << ") s = " << pairs[p].s << ": locations " << a << " " << locStr(locs[a])
                          << " and " << b << " " << locStr(locs[b]) << "\n  points " << str(ev.p[a])
                          << " vs " << str(ev.p[b]) << " (distance " << dp << ")\n  along-edge tangents "
                          << str(tA) << " vs " << str(scale(tB, -1)) << " (difference " << dt
                          << ")\n  normals " << str(nA) << " vs " << str(nB) << " (angle " << ang
                          << " rad)";
        }
    }
    EXPECT_EQ(bad, 0) << name << ": " << bad << " edge mismatches";
    int badV = 0;
    for (int v = 0; v < mesh.numVertices(); ++v) {
        const std::vector<int>& L = vertexLocs[v];
        for (size_t k = 1; k < L.size(); ++k) {
            const double dp = norm(sub(ev.p[L[k]], ev.p[L[0]]));
            const double ang = angleBetween(normalAt(L[k]), normalAt(L[0]));
            worstPos = std::max(worstPos, dp / size);
            if (std::isfinite(ang)) worstAngle = std::max(worstAngle, ang);
            if ((!(dp <= 1e-12 * size) || !(ang <= 1e-9)) && badV++ < 8)
                ADD_FAILURE() << name << ": vertex " << v << " (valence " << mesh.valence(v)
                              << (mesh.isBoundaryVertex(v) ? ", boundary" : "") << "): locations "
                              << L[0] << " " << locStr(locs[L[0]]) << " and " << L[k] << " "
                              << locStr(locs[L[k]]) << " give points " << str(ev.p[L[0]]) << " vs "
                              << str(ev.p[L[k]]) << " (distance " << dp << "), normals "
                              << str(normalAt(L[0])) << " vs " << str(normalAt(L[k])) << " (angle "
                              << ang << " rad)";
        }
    }
    EXPECT_EQ(badV, 0) << name << ": " << badV << " vertex mismatches";
    std::printf("  %-44s worst: point %.2e, along-edge tangent %.2e, normal angle %.2e rad\n",
                name.c_str(), worstPos, worstTangent, worstAngle);
}

TEST(LimitEP, PositionsTangentsAndNormalsAgreeAcrossEdgesAndAtVertices) {
    for (const TestMesh& tm : epMeshes()) {
        checkContinuity(tm, tm.positions, tm.name);
        checkContinuity(tm, perturbed(tm.positions, 7), tm.name + " (perturbed)");
    }
}

// ---------------------------------------------------------------------------------------------
// Derivatives against finite differences.

TEST(LimitEP, DerivativesMatchCentralDifferences) {
    std::mt19937 rng(505);
    const double h = 1e-6;
    for (const TestMesh& tm : epMeshes()) {
        const Mesh mesh = Mesh::fromDescriptor(tm.desc);
        const std::vector<double> pts = perturbed(tm.positions, 11);
        const double size = meshSize(pts);
        LimitStencilFactory factory(mesh);
        // Random interior locations, and locations 1e-2 and 1e-3 from every EP corner.
        std::vector<LimitLocation> base;
        std::uniform_real_distribution<double> r(0.02, 0.98);
        std::uniform_int_distribution<int> rf(0, mesh.numFaces() - 1);
        for (int k = 0; k < 12; ++k) base.push_back({rf(rng), r(rng), r(rng)});
        for (int f = 0; f < mesh.numFaces(); ++f)
            for (int k = 0; k < 4; ++k) {
                const int v = mesh.faceVertex(f, k);
                const bool ep = !mesh.isBoundaryVertex(v) && mesh.valence(v) != 4;
                if (!ep) continue;
                for (double d : {1e-2, 1e-3}) {
                    const LimitLocation c = cornerLocation(f, k);
                    // Step into the face from corner k: (d, 2d) in corner-local coordinates.
                    const double a = d, b = 2 * d;
                    LimitLocation l{f, c.u == 0 ? a : 1 - a, c.v == 0 ? b : 1 - b};
                    base.push_back(l);
                }
            }
        // Each base location with its four neighbours at +-h in u and v.
        std::vector<LimitLocation> locs;
        for (const LimitLocation& l : base) {
            locs.push_back(l);
            locs.push_back({l.face, l.u + h, l.v});
            locs.push_back({l.face, l.u - h, l.v});
            locs.push_back({l.face, l.u, l.v + h});
            locs.push_back({l.face, l.u, l.v - h});
        }
        const Evaluated ev = evaluate(factory, locs, pts, true, 0, tm.name);
        ASSERT_FALSE(::testing::Test::HasFatalFailure());
        int bad = 0;
        for (size_t i = 0; i < base.size(); ++i) {
            const size_t o = 5 * i;
            const Vec3 fu = scale(sub(ev.p[o + 1], ev.p[o + 2]), 1 / (2 * h));
            const Vec3 fv = scale(sub(ev.p[o + 3], ev.p[o + 4]), 1 / (2 * h));
            const double s1 = std::max({norm(ev.du[o]), norm(ev.dv[o]), 1e-3 * size});
            const double eu = norm(sub(fu, ev.du[o])), evv = norm(sub(fv, ev.dv[o]));
            // Second derivatives from the first derivatives' differences (the limit is C2 away from
            // EPs and from the virtual lines, which lie on control edges; these locations keep off
            // both by much more than h).
            const Vec3 fuu = scale(sub(ev.du[o + 1], ev.du[o + 2]), 1 / (2 * h));
            const Vec3 fuv = scale(sub(ev.dv[o + 1], ev.dv[o + 2]), 1 / (2 * h));
            const Vec3 fvu = scale(sub(ev.du[o + 3], ev.du[o + 4]), 1 / (2 * h));
            const Vec3 fvv = scale(sub(ev.dv[o + 3], ev.dv[o + 4]), 1 / (2 * h));
            const double s2 = std::max({norm(ev.duu[o]), norm(ev.duv[o]), norm(ev.dvv[o]), s1});
            const double e2 = std::max({norm(sub(fuu, ev.duu[o])), norm(sub(fuv, ev.duv[o])),
                                        norm(sub(fvu, ev.duv[o])), norm(sub(fvv, ev.dvv[o]))});
            const bool nearEP = i >= 12;
            const double tol2 = nearEP ? 1e-4 : 1e-5;
            if ((!(eu <= 1e-5 * s1) || !(evv <= 1e-5 * s1) || !(e2 <= tol2 * s2)) && bad++ < 8)
                ADD_FAILURE() << tm.name << ": location " << locStr(base[i])
                              << (nearEP ? " (near an EP)" : "") << "\n  du " << str(ev.du[o])
                              << " vs difference " << str(fu) << "\n  dv " << str(ev.dv[o])
                              << " vs difference " << str(fv) << "\n  duu " << str(ev.duu[o])
                              << " vs " << str(fuu) << "\n  duv " << str(ev.duv[o]) << " vs "
                              << str(fuv) << " / " << str(fvu) << "\n  dvv " << str(ev.dvv[o])
                              << " vs " << str(fvv);
        }
        EXPECT_EQ(bad, 0) << tm.name;
    }
}

// At the EP itself the tangents must be true derivatives too: along each spoke edge the limit
// curve is C + s T + o(s). With uniform intervals the next eigenvalue is 1/4, so the one-sided
// difference quotient converges like s: check it at s = 1e-6 and 1e-5.
TEST(LimitEP, TangentsAtTheEPAreOneSidedDerivatives) {
    for (const char* file : {"cube.obj", "square_val3.obj", "square_val5.obj", "square_val6.obj",
                             "square_val8.obj", "closed_ep56.obj"}) {
        TestMesh tm = loadMesh(file);
        const bool uniform = tm.desc.intervals.empty();
        const Mesh mesh = Mesh::fromDescriptor(tm.desc);
        const std::vector<double> pts = perturbed(tm.positions, 13);
        const double size = meshSize(pts);
        LimitStencilFactory factory(mesh);
        std::vector<LimitLocation> locs;
        std::vector<int> corner;
        for (int f = 0; f < mesh.numFaces(); ++f)
            for (int k = 0; k < 4; ++k) {
                const int v = mesh.faceVertex(f, k);
                if (mesh.isBoundaryVertex(v) || mesh.valence(v) == 4) continue;
                corner.push_back(k);
                locs.push_back(cornerLocation(f, k));
                for (double s : {1e-6, 1e-5}) {
                    locs.push_back(edgeLocation(f, k, s));            // along edge k (out of the EP)
                    locs.push_back(edgeLocation(f, (k + 3) % 4, 1 - s));  // along edge k-1 (into it)
                }
            }
        const Evaluated ev = evaluate(factory, locs, pts, false, 0, file);
        ASSERT_FALSE(::testing::Test::HasFatalFailure());
        int bad = 0;
        for (size_t c = 0; c < corner.size(); ++c) {
            const size_t o = 5 * c;
            const int k = corner[c];
            // Derivatives at corner k in the directions of edge k and of edge k-1 reversed.
            const Vec3 t1 = alongEdge(k, ev.du[o], ev.dv[o]);
            const Vec3 t2 = scale(alongEdge((k + 3) % 4, ev.du[o], ev.dv[o]), -1);
            const double sc = std::max(norm(t1), norm(t2));
            const Vec3 q1a = scale(sub(ev.p[o + 1], ev.p[o]), 1 / 1e-6);
            const Vec3 q2a = scale(sub(ev.p[o + 2], ev.p[o]), 1 / 1e-6);
            const Vec3 q1b = scale(sub(ev.p[o + 3], ev.p[o]), 1 / 1e-5);
            const Vec3 q2b = scale(sub(ev.p[o + 4], ev.p[o]), 1 / 1e-5);
            const double tol = uniform ? 1e-4 : 3e-2;
            const double e1 = norm(sub(q1a, t1)), e2 = norm(sub(q2a, t2));
            // The error must also shrink from s = 1e-5 to 1e-6 (a wrong tangent does not), up to
            // the quotient noise of positions good to 1e-12 of the mesh size: 2e-12 size / 1e-6.
            const double e1b = norm(sub(q1b, t1)), e2b = norm(sub(q2b, t2));
            const double noise = 2e-12 * size / 1e-6;
            if ((!(e1 <= tol * sc) || !(e2 <= tol * sc) || !(e1 <= e1b + noise) ||
                 !(e2 <= e2b + noise)) &&
                bad++ < 6)
                ADD_FAILURE() << file << ": EP corner " << locStr(locs[o]) << ": tangent along edge "
                              << k << " " << str(t1) << " vs difference quotients " << str(q1a)
                              << " (s=1e-6), " << str(q1b) << " (s=1e-5); along edge " << (k + 3) % 4
                              << " reversed " << str(t2) << " vs " << str(q2a) << ", " << str(q2b);
        }
        EXPECT_EQ(bad, 0) << file;
    }
}

// ---------------------------------------------------------------------------------------------
// Nestedness and convergence of refined points.

std::vector<LimitLocation> nestednessLocations(const Mesh& mesh, std::mt19937& rng) {
    std::vector<LimitLocation> locs;
    std::uniform_real_distribution<double> r(0.0, 1.0);
    for (int f = 0; f < mesh.numFaces(); ++f) {
        for (int k = 0; k < 3; ++k) locs.push_back({f, r(rng), r(rng)});
        for (int k = 0; k < 4; ++k) {
            locs.push_back(cornerLocation(f, k));
            locs.push_back(edgeLocation(f, k, 1e-6));
            const LimitLocation c = cornerLocation(f, k);
            locs.push_back({f, c.u == 0 ? 1e-6 : 1 - 1e-6, c.v == 0 ? 3e-6 : 1 - 3e-6});
        }
    }
    return locs;
}

TEST(LimitNested, SourceLevelKGivesTheSameLimit) {
    std::mt19937 rng(606);
    std::vector<TestMesh> meshes = {loadMesh("cube_nonuniform.obj"), loadMesh("closed_ep56.obj"),
                                    loadMesh("square_val5_nonuniform.obj"),
                                    loadMesh("square_val3.obj"), torusGrid(707, 5, 4)};
    {
        Grid g;  // an open regular grid with random intervals
        g.mu = 6;
        g.mv = 5;
        g.ivU = randomIntervals(rng, 5);
        g.ivV = randomIntervals(rng, 4);
        TestMesh t{"open grid 6x5 random intervals", gridDescriptor(g), randomPoints(rng, 30)};
        meshes.push_back(t);
    }
    for (const TestMesh& tm : meshes) {
        const Mesh mesh = Mesh::fromDescriptor(tm.desc);
        const std::vector<double> pts = perturbed(tm.positions, 17);
        const double size = meshSize(pts);
        LimitStencilFactory factory(mesh);
        const std::vector<LimitLocation> locs = nestednessLocations(mesh, rng);
        const Evaluated e0 = evaluate(factory, locs, pts, false, 0, tm.name + " level 0");
        ASSERT_FALSE(::testing::Test::HasFatalFailure());
        far::Refiner refiner(mesh);
        const int maxK = mesh.numFaces() <= 24 ? 3 : 2;
        refiner.refineTo(maxK);
        for (int k = 1; k <= maxK; ++k) {
            const std::string name = tm.name + " sourceLevel " + std::to_string(k);
            const std::vector<double> refined = far::refinePoints(refiner, k, pts, 3);
            const Evaluated ek = evaluate(factory, locs, refined, false, k, name);
            ASSERT_FALSE(::testing::Test::HasFatalFailure());
            int bad = 0;
            for (size_t i = 0; i < locs.size(); ++i) {
                const double s1 = std::max({norm(e0.du[i]), norm(e0.dv[i]), size});
                const double dp = norm(sub(ek.p[i], e0.p[i]));
                const double du = norm(sub(ek.du[i], e0.du[i])), dv = norm(sub(ek.dv[i], e0.dv[i]));
                if ((!(dp <= 1e-10 * size) || !(du <= 1e-10 * s1) || !(dv <= 1e-10 * s1)) && bad++ < 6)
                    ADD_FAILURE() << name << ": location " << i << " " << locStr(locs[i])
                                  << ": level-0 point " << str(e0.p[i]) << ", level-" << k << " point "
                                  << str(ek.p[i]) << " (distance " << dp << "); du " << str(e0.du[i])
                                  << " vs " << str(ek.du[i]) << "; dv " << str(e0.dv[i]) << " vs "
                                  << str(ek.dv[i]);
            }
            EXPECT_EQ(bad, 0) << name;
        }
    }
}

// createForVertices(0): one stencil per control vertex, at that vertex's location. It must be the
// limit at the vertex's corner of each face around it (the point; the normal du x dv), and the
// refined vertex points must converge to it. Level k's vertex h (k >= 1) is the vertex point of
// hybrid vertex h (splits keep vertex indices), a wedge of control vertex hybridParents()[h]; all
// wedges of a vertex converge to its limit point. Rates: a vertex point is the blossom
// b(t - h1, t, t + h2) (tensor), at distance O(h^2) from the limit when the neighbouring intervals
// are equal (h1 = h2) and O(|h2 - h1|) otherwise; EP wedges (corners of the zero n-gon) and the
// two wedges of a vertex on a virtual line sit O(h) away. So the distance shrinks 4x per level for
// single-wedge vertices with symmetric intervals (expectFour: uniform meshes), 2x for several
// wedges, and asymptotically 2x for single wedges with non-uniform intervals. Positions are
// perturbed (a planar mesh with linear precision would converge exactly).
void checkVertexLimits(const TestMesh& tm, int maxLevel, bool expectFour, const std::string& name) {
    const Mesh mesh = Mesh::fromDescriptor(tm.desc);
    const std::vector<double> pts = perturbed(tm.positions, 19);
    const double size = meshSize(pts);
    LimitStencilFactory factory(mesh);
    const LimitStencilTable<double> vt = factory.createForVertices(0);
    checkTableStructure(vt, mesh.numVertices(), mesh.numVertices(), false, name + " forVertices");
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const std::vector<Vec3> L = applyWeights(vt, vt.weights, pts);
    const std::vector<Vec3> Ldu = applyWeights(vt, vt.duWeights, pts);
    const std::vector<Vec3> Ldv = applyWeights(vt, vt.dvWeights, pts);

    // Against create() at the face corners.
    std::vector<LimitLocation> locs;
    std::vector<int> owner;
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            locs.push_back(cornerLocation(f, k));
            owner.push_back(mesh.faceVertex(f, k));
        }
    const Evaluated ec = evaluate(factory, locs, pts, false, 0, name + " corners");
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    int bad = 0;
    for (size_t i = 0; i < locs.size(); ++i) {
        const int v = owner[i];
        const double dp = norm(sub(ec.p[i], L[v]));
        const double ang = angleBetween(cross(ec.du[i], ec.dv[i]), cross(Ldu[v], Ldv[v]));
        if ((!(dp <= 1e-12 * size) || !(ang <= 1e-9)) && bad++ < 6)
            ADD_FAILURE() << name << ": vertex " << v << ": createForVertices gives " << str(L[v])
                          << " normal " << str(cross(Ldu[v], Ldv[v])) << ", create at "
                          << locStr(locs[i]) << " gives " << str(ec.p[i]) << " normal "
                          << str(cross(ec.du[i], ec.dv[i])) << " (angle " << ang << ")";
    }
    EXPECT_EQ(bad, 0) << name;

    far::Refiner refiner(mesh);
    refiner.refineTo(maxLevel);
    const std::vector<int>& parents = refiner.hybridParents();
    ASSERT_EQ(static_cast<int>(parents.size()), refiner.hybridMesh().numVertices());
    std::vector<std::vector<double>> dist(3);  // levels maxLevel-2 .. maxLevel, per hybrid vertex
    for (int k = maxLevel - 2; k <= maxLevel; ++k) {
        const std::vector<double> rp = far::refinePoints(refiner, k, pts, 3);
        ASSERT_GE(rp.size(), parents.size() * 3);
        for (size_t h = 0; h < parents.size(); ++h) {
            const Vec3 q{rp[3 * h], rp[3 * h + 1], rp[3 * h + 2]};
            dist[k - (maxLevel - 2)].push_back(norm(sub(q, L[parents[h]])));
        }
    }
    std::vector<int> wedges(static_cast<size_t>(mesh.numVertices()), 0);
    for (int p : parents) ++wedges[p];
    int badRate = 0;
    double minRatio = 1e300, maxRatio = 0;
    for (size_t h = 0; h < parents.size(); ++h) {
        const double d0 = dist[0][h], d1 = dist[1][h], d2 = dist[2][h];
        const int v = parents[h];
        if (d0 <= 1e-12 * size) {  // interpolated (corners of an open grid): must stay put
            if (!(d2 <= 1e-12 * size) && badRate++ < 6)
                ADD_FAILURE() << name << ": hybrid vertex " << h << " (control vertex " << v
                              << ") moved away from its limit: " << d0 << " -> " << d2;
            continue;
        }
        const double r1 = d0 / d1, r2 = d1 / d2;
        minRatio = std::min({minRatio, r1, r2});
        maxRatio = std::max({maxRatio, r1, r2});
        const bool several = wedges[v] > 1, four = expectFour && !several;
        const double lo = several ? 1.8 : 3.5, hi = several ? 2.25 : 4.5;
        // Single wedge, non-uniform intervals: the rate crosses over from 4x to the asymptotic 2x
        // around these levels, and the two error terms (vectors) can cancel for a level (seen on
        // an open grid with 4:1 intervals: 2.48e-3, 2.60e-3, 1.74e-3, then 2x from level 7 on), so
        // only require convergence over the two levels; a wrong limit point gives ratio ~1.
        const bool ok = (several || four) ? (r1 >= lo && r1 <= hi && r2 >= lo && r2 <= hi)
                                          : (d2 <= 0.8 * d0 && d2 < d1);
        if (!ok && badRate++ < 6)
            ADD_FAILURE() << name << ": hybrid vertex " << h << " (control vertex " << v << ", valence "
                          << mesh.valence(v) << ", " << wedges[v] << " wedge(s)): distances to the limit "
                          << "point " << str(L[v]) << " at levels " << maxLevel - 2 << ".." << maxLevel
                          << ": " << d0 << ", " << d1 << ", " << d2 << " (ratios " << r1 << ", " << r2
                          << "; want " << ((several || four) ? std::to_string(lo) + ".." + std::to_string(hi)
                                                             : std::string("d6 <= 0.8 d4 and d6 < d5"))
                          << ")";
    }
    EXPECT_EQ(badRate, 0) << name << ": ratios seen " << minRatio << ".." << maxRatio;
}

TEST(LimitNested, RefinedVertexPointsConvergeToVertexLimits) {
    // Uniform intervals: regular single-wedge vertices converge 4x per level.
    {
        Grid g;
        g.mu = 6;
        g.mv = 5;
        g.closedU = g.closedV = true;
        g.ivU.assign(6, 1.0);
        g.ivV.assign(5, 1.0);
        TestMesh t = torusGrid(1, 6, 5);
        t.desc = gridDescriptor(g);
        t.name = "uniform torus grid 6x5";
        checkVertexLimits(t, 6, true, t.name);
    }
    checkVertexLimits(loadMesh("square_val5.obj"), 6, true, "square_val5.obj");
    checkVertexLimits(loadMesh("cube.obj"), 6, true, "cube.obj");
    // Non-uniform: at least 2x per level.
    checkVertexLimits(torusGrid(808, 6, 5), 6, false, "torus grid 6x5 random intervals");
    checkVertexLimits(loadMesh("closed_ep56.obj"), 6, false, "closed_ep56.obj");
    checkVertexLimits(loadMesh("square_val6_nonuniform.obj"), 6, false, "square_val6_nonuniform.obj");
    {
        // Ratios up to 4:1 here: with 100:1 some vertices are not yet in the asymptotic regime at
        // levels 4..6 (seen: distances 3.36e-3, 3.39e-3, 2.27e-3, then halving from level 7 on).
        std::mt19937 rng(909);
        std::uniform_real_distribution<double> r(1.0, 4.0);
        Grid g;
        g.mu = 6;
        g.mv = 5;
        for (int e = 0; e < 5; ++e) g.ivU.push_back(r(rng));
        for (int e = 0; e < 4; ++e) g.ivV.push_back(r(rng));
        TestMesh t{"open grid 6x5 random intervals", gridDescriptor(g), randomPoints(rng, 30)};
        checkVertexLimits(t, 6, false, t.name);
    }
    {
        Grid g;  // uniform open grid: 4x
        g.mu = 6;
        g.mv = 5;
        g.ivU.assign(5, 1.0);
        g.ivV.assign(4, 1.0);
        std::mt19937 rng(910);
        TestMesh t{"uniform open grid 6x5", gridDescriptor(g), randomPoints(rng, 30)};
        checkVertexLimits(t, 6, true, t.name);
    }
}

// createForVertices(1) on a regular open mesh (level 1 = one midpoint insertion): vertex points sit
// at face corners, edge points at edge midpoints, face points at face centres (origins(1)); the
// limit there is create() at that location and the tensor B-spline.
TEST(LimitNested, CreateForVerticesOfLevelOneOnARegularMesh) {
    std::mt19937 rng(1001);
    Grid g;
    g.mu = 6;
    g.mv = 5;
    g.ivU = randomIntervals(rng, 5);
    g.ivV = randomIntervals(rng, 4);
    const Mesh mesh = Mesh::fromDescriptor(gridDescriptor(g));
    const std::vector<double> pts = randomPoints(rng, 30);
    const double size = meshSize(pts);
    LimitStencilFactory factory(mesh);
    const LimitStencilTable<double> vt = factory.createForVertices(1);
    far::Refiner refiner(mesh);
    refiner.refineTo(1);
    const std::vector<far::ChildOrigin>& org = refiner.origins(1);
    checkTableStructure(vt, static_cast<int>(org.size()), mesh.numVertices(), false, "level 1");
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    std::vector<LimitLocation> locs;
    for (const far::ChildOrigin& o : org) {
        if (o.kind == far::ChildKind::Vertex) {
            const int h = mesh.vertexCorner(o.index, 0);
            const int f = mesh.heFace(h);
            locs.push_back(cornerLocation(f, h - mesh.faceOffset(f)));
        } else if (o.kind == far::ChildKind::Edge) {
            const int h = mesh.edgeHalfEdge(o.index);
            const int f = mesh.heFace(h);
            locs.push_back(edgeLocation(f, h - mesh.faceOffset(f), 0.5));
        } else {
            locs.push_back({o.index, 0.5, 0.5});
        }
    }
    const std::vector<Vec3> L = applyWeights(vt, vt.weights, pts);
    const Evaluated ec = evaluate(factory, locs, pts, false, 0, "level 1 locations");
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const Axis au = makeAxis(g.mu, false, g.ivU), av = makeAxis(g.mv, false, g.ivV);
    int bad = 0;
    for (size_t i = 0; i < locs.size(); ++i) {
        const Expected e = tensorReference(g, au, av, pts, locs[i].face % g.fu(), locs[i].face / g.fu(),
                                           locs[i].u, locs[i].v);
        const double dp = norm(sub(L[i], ec.p[i])), dr = norm(sub(L[i], e.value[0]));
        if ((!(dp <= 1e-12 * size) || !(dr <= 1e-12 * std::max(e.magnitude[0], 1e-3))) && bad++ < 6)
            ADD_FAILURE() << "level-1 vertex " << i << " at " << locStr(locs[i])
                          << ": createForVertices " << str(L[i]) << ", create " << str(ec.p[i])
                          << ", tensor B-spline " << str(e.value[0]);
    }
    EXPECT_EQ(bad, 0);
}

// ---------------------------------------------------------------------------------------------
// Bad locations.

// ---------------------------------------------------------------------------------------------
// Local refinement: irregular faces evaluated on a submesh give the tables of whole-mesh
// refinement.

// Max over locations and sources of |a - b| per quantity, relative to the largest weight of that
// quantity in the row.
double maxRowDifference(const LimitStencilTable<double>& a, const LimitStencilTable<double>& b) {
    double worst = 0;
    for (int s = 0; s < a.numStencils(); ++s) {
        std::map<int, std::array<double, 3>> diff;
        double scale[3] = {0, 0, 0};
        auto add = [&](const LimitStencilTable<double>& t, double sign) {
            for (int64_t e = t.offsets[s]; e < t.offsets[s] + t.sizes[s]; ++e) {
                const double w[3] = {t.weights[e], t.duWeights[e], t.dvWeights[e]};
                for (int q = 0; q < 3; ++q) {
                    diff[t.indices[e]][q] += sign * w[q];
                    scale[q] = std::max(scale[q], std::abs(w[q]));
                }
            }
        };
        add(a, 1.0);
        add(b, -1.0);
        for (const auto& [v, d] : diff)
            for (int q = 0; q < 3; ++q) worst = std::max(worst, std::abs(d[q]) / std::max(scale[q], 1e-300));
    }
    return worst;
}

TEST(LimitLocal, SubmeshEvaluationEqualsWholeMeshRefinement) {
    struct Input {
        std::string name;
        TopologyDescriptor desc;
    };
    std::vector<Input> inputs;
    inputs.push_back({"quad sphere 16, uniform", hnuss::test::makeQuadSphere(16, 1.0, 0).topology});
    inputs.push_back({"quad sphere 16, intervals up to 10:1", hnuss::test::makeQuadSphere(16, 10.0, 3).topology});
    inputs.push_back({"quad sphere 20, intervals up to 100:1", hnuss::test::makeQuadSphere(20, 100.0, 4).topology});
    std::mt19937 rng(77);
    for (int n : {3, 5, 6, 8})
        inputs.push_back({"open fan n = " + std::to_string(n) + " of 8x8 sectors, intervals up to 10:1",
                          hnuss::test::makeFan(n, 8, hnuss::test::randomSpokeIntervals(n, 8, 10.0, rng)).topology});
    // Zero-interval strips (double and triple knots) one and two edges from the EP.
    for (int n : {5, 7}) {
        auto d = hnuss::test::randomSpokeIntervals(n, 8, 10.0, rng);
        d[0][1] = 0.0;
        d[2][2] = 0.0;
        d[2][3] = 0.0;
        inputs.push_back({"open fan n = " + std::to_string(n) + " with zero strips near the EP",
                          hnuss::test::makeFan(n, 8, d).topology});
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const Input& in : inputs) {
        const Mesh mesh = Mesh::fromDescriptor(in.desc);
        LimitStencilFactory local(mesh), whole(mesh, {}, false);
        EXPECT_TRUE(local.usesLocalRefinement()) << in.name;
        EXPECT_FALSE(whole.usesLocalRefinement()) << in.name;
        // Every face: its corners, random points, and points 2^-20 from each corner.
        std::vector<LimitLocation> locs;
        for (int f = 0; f < mesh.numFaces(); ++f) {
            for (int k = 0; k < 4; ++k) {
                locs.push_back(cornerLocation(f, k));
                const LimitLocation c = cornerLocation(f, k);
                const double e = std::ldexp(1.0, -20);
                locs.push_back({f, c.u == 0 ? e : 1 - e, c.v == 0 ? e : 1 - e});
            }
            for (int r = 0; r < 4; ++r) locs.push_back({f, unit(rng), unit(rng)});
        }
        const LimitStencilTable<double> a = local.create(locs), b = whole.create(locs);
        ASSERT_EQ(a.numStencils(), b.numStencils());
        const double d = maxRowDifference(a, b);
        EXPECT_LE(d, 1e-12) << in.name;
        std::printf("  %-56s %zu locations, max relative weight difference %.2e\n", in.name.c_str(),
                    locs.size(), d);
    }
}

TEST(LimitFloat, CreateAsFloatRoundsTheDoubleTableOnce) {
    for (const char* f : {"closed_ep56.obj", "square_val5_nonuniform.obj", "torus_nonuniform.obj"}) {
        const TestMesh tm = loadMesh(f);
        const Mesh mesh = Mesh::fromDescriptor(tm.desc);
        LimitStencilFactory factory(mesh);
        std::mt19937 rng(9);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        std::vector<LimitLocation> locs;
        for (int face = 0; face < mesh.numFaces(); ++face)
            for (int r = 0; r < 8; ++r) locs.push_back({face, unit(rng), unit(rng)});
        for (bool second : {false, true}) {
            LimitOptions o;
            o.secondDerivatives = second;
            const LimitStencilTable<float> expected = far::convertLimitTable<float>(factory.create(locs, o));
            const LimitStencilTable<float> got = factory.createAs<float>(locs, o);
            EXPECT_EQ(got.sizes, expected.sizes) << f;
            EXPECT_EQ(got.offsets, expected.offsets) << f;
            EXPECT_EQ(got.indices, expected.indices) << f;
            EXPECT_EQ(got.weights, expected.weights) << f;
            EXPECT_EQ(got.duWeights, expected.duWeights) << f;
            EXPECT_EQ(got.dvWeights, expected.dvWeights) << f;
            EXPECT_EQ(got.duuWeights, expected.duuWeights) << f;
            EXPECT_EQ(got.dvvWeights, expected.dvvWeights) << f;
        }
    }
}

TEST(LimitErrors, BadLocationsNameTheirIndex) {
    const Mesh mesh = Mesh::fromDescriptor(far::readObj(dataPath("cube.obj")).topology);
    LimitStencilFactory factory(mesh);
    ASSERT_EQ(factory.numFaces(), 6);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<LimitLocation> good;
    for (int i = 0; i < 13; ++i) good.push_back({i % 6, 0.25, 0.75});
    good.push_back({5, 1.0, 0.0});  // index 13: the bounds themselves are fine
    EXPECT_NO_THROW(factory.create(good));
    const LimitLocation badOnes[] = {{-1, 0.5, 0.5},  {6, 0.5, 0.5},  {99, 0.5, 0.5},
                                     {2, -0.25, 0.5}, {2, 1.25, 0.5}, {2, 0.5, -1e-9},
                                     {2, 0.5, 2.0},   {2, nan, 0.5},  {2, 0.5, nan},
                                     {2, inf, 0.5},   {2, 0.5, -inf}};
    const std::regex index(R"((^|[^0-9.])14([^0-9]|$))");
    for (const LimitLocation& b : badOnes) {
        std::vector<LimitLocation> locs = good;
        locs.push_back(b);                 // index 14
        locs.push_back({0, 0.5, 0.5});     // a good one after it
        try {
            factory.create(locs);
            ADD_FAILURE() << "no Error for location 14 " << locStr(b);
        } catch (const far::Error& e) {
            EXPECT_TRUE(std::regex_search(std::string(e.what()), index))
                << "message does not name location 14 for " << locStr(b) << ": " << e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a far::Error for " << locStr(b) << ": " << e.what();
        }
    }
    // The factory stays usable after an error.
    EXPECT_NO_THROW(factory.create(good));
}

}  // namespace
