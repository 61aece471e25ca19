// Shape quality of the first-level rule (issue 4): the blending function of an EP on the paper's
// Fig. 9-11 configurations, Section 3 rule against the Section 4.2 rule (docs/math.md §6: the Section 3
// rule gives it two local maxima around the zero face, the Section 4.2 rule one).
//
// Configurations: an open planar fan (test::makeFan, 6 x 6 quads per sector) around an EP of
// valence 5 and 6 with interval 10 on "the edges of one strip", valence 7 with 7, 1 elsewhere. The
// strip is the one through the EP that contains the first edge of spoke 0 (EP - E_0): it runs
// through the EP's two faces on either side of spoke 0 and from there out along spokes n-1 and 1,
// so that d_0 = 10 and every other interval, the a_i included, is 1. This is the reading of examples/data/square_val*_nonuniform.obj
// ("the strip through the EP containing spoke edge 0-1"). The other reading, every strip crossing
// spoke 0 (the whole spoke line, d_0 = a_0 = ... = 10), is tested too and behaves the same.
//
// Blending function B of the EP = the weight of control vertex 0 in the limit position stencils
// (LimitStencilFactory); its derivatives are the du/dv weights. It is sampled on the 3 rings of
// faces around the EP (B vanishes on the outer boundary of that region, checked), 16 x 16 cells
// per face. Samples shared by two faces (the spokes, the EP itself) are one node of the sampling
// graph, whose edges are the 8-neighbourhoods in each sector's (s, t) grid; the EP's neighbours are
// therefore the first samples of every sector.
//
// Measures, per configuration and rule:
//  1. the strict local maxima of B on that graph (B above 1e-6 of its maximum), with their
//     topographic prominence (height above the highest saddle that joins them to a higher peak);
//  2. the normal variation of the height field (x, y, B(x, y)) over the EP's 1-ring (its n faces),
//     (x, y) the limit surface of the planar fan under the same rule (the same stencils): the area
//     of its Gauss image, i.e. the total absolute Gaussian curvature ∫|K| dA in steradians (sum of
//     the spherical areas of the normals' triangles, two per sampling cell).
// Both are stable: 8, 16 and 32 cells per face and fans of 6 or 8 quads per sector give the same
// maxima counts, and 16 and 32 cells give ∫|K| within 2%.
// ∫|K| is not a rule-independent quality measure: it grows with the height of the bump, and for
// uniform intervals the Section 4.2 rule (Catmull-Clark's limit point, B(EP) = n/(n+5)) has the
// larger ∫|K|, Section 3 (B(EP) = 4/9) the smaller (printed by the uniform test). The shape
// criterion asserted is the number of maxima; ∫|K| is compared on the paper's configurations only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "mesh_generators.h"

using namespace hnuss;
using far::FirstLevelRule;

namespace {

constexpr int kSectorSize = 6;  // quads per side of a fan sector
constexpr int kRings = 3;       // rings of faces sampled around the EP
constexpr int kCells = 16;      // sampling cells per face side

const char* name(FirstLevelRule rule) {
    return rule == FirstLevelRule::Section3 ? "Section 3  " : "Section 4.2";
}

// One sample: its node in the sampling graph, the limit position (x, y) of the planar fan, B and
// their derivatives in the face parameters (u, v).
struct Sample {
    int node = 0;
    double x = 0, y = 0, b = 0, xu = 0, xv = 0, yu = 0, yv = 0, bu = 0, bv = 0;
};

struct Field {
    int n = 0;
    int side = kRings * kCells + 1;           // samples per sector side
    std::vector<std::vector<Sample>> sector;  // [i][q * side + p]: s = p / kCells along spoke i,
                                              // t = q / kCells along spoke i + 1
    std::vector<double> b;                    // per node
    std::vector<std::vector<int>> neighbours; // per node
    size_t fallbacks = 0;                     // Refiner::firstLevelFallbacks()
    const Sample& at(int i, int p, int q) const { return sector[i][q * side + p]; }
};

// Spoke intervals of the fan: all 1, then `big` on the first edge of spoke 0 (one strip) or on
// every edge of spoke 0 (every strip crossing it).
std::vector<std::vector<double>> spokeIntervals(int n, double big, bool wholeSpoke) {
    std::vector<std::vector<double>> s(n, std::vector<double>(kSectorSize, 1.0));
    if (wholeSpoke)
        for (double& x : s[0]) x = big;
    else
        s[0][0] = big;
    return s;
}

Field sampleBlendingFunction(int n, const std::vector<std::vector<double>>& spokes, FirstLevelRule rule) {
    const int k = kSectorSize;
    test::Fan fan = test::makeFan(n, k, spokes);
    for (size_t v = 0; v < fan.positions.size(); v += 3) fan.positions[v + 2] = 0.0;  // planar
    far::RefineOptions options;
    options.firstLevelRule = rule;
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(fan.topology), options);

    Field f;
    f.n = n;
    const int side = f.side, inner = side - 1;
    // Node ids: the EP 0; point p >= 1 of spoke i; then the sector interiors. Sector i's edge
    // q = 0 is spoke i, its edge p = 0 is spoke i + 1.
    auto node = [&](int i, int p, int q) {
        if (p == 0 && q == 0) return 0;
        if (q == 0) return 1 + i * inner + p - 1;
        if (p == 0) return 1 + ((i + 1) % n) * inner + q - 1;
        return 1 + n * inner + (i * inner + q - 1) * inner + p - 1;
    };
    const int numNodes = 1 + n * inner + n * inner * inner;

    // makeFan: face (a, b) of sector i is i k^2 + a k + b, corners (a, b), (a+1, b), (a+1, b+1),
    // (a, b+1), so u runs along spoke i and v along spoke i + 1; the EP is (0, 0) of face i k^2.
    std::vector<far::LimitLocation> locations;
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p) {
                const int a = std::min(p / kCells, kRings - 1), b = std::min(q / kCells, kRings - 1);
                locations.push_back({i * k * k + a * k + b, double(p) / kCells - a, double(q) / kCells - b});
            }
    const far::LimitStencilTable<double> table = factory.create(locations);
    const far::LimitPoints limit = far::applyLimitTable(table, fan.positions, 3);
    f.fallbacks = factory.refiner().firstLevelFallbacks().size();

    f.b.assign(numNodes, 0.0);
    std::vector<char> seen(numNodes, 0);
    f.neighbours.assign(numNodes, {});
    f.sector.assign(n, std::vector<Sample>(size_t(side) * side));
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p) {
                const size_t r = (size_t(i) * side + q) * side + p;
                Sample& s = f.sector[i][q * side + p];
                s.node = node(i, p, q);
                for (int64_t w = table.offsets[r]; w < table.offsets[r] + table.sizes[r]; ++w)
                    if (table.indices[w] == 0) {
                        s.b += table.weights[w];
                        s.bu += table.duWeights[w];
                        s.bv += table.dvWeights[w];
                    }
                s.x = limit.position[3 * r];
                s.y = limit.position[3 * r + 1];
                s.xu = limit.du[3 * r];
                s.yu = limit.du[3 * r + 1];
                s.xv = limit.dv[3 * r];
                s.yv = limit.dv[3 * r + 1];
                if (seen[s.node]) {  // a spoke or the EP: the same from every face that holds it
                    EXPECT_NEAR(f.b[s.node], s.b, 1e-12) << "node " << s.node;
                }
                f.b[s.node] = s.b;
                seen[s.node] = 1;
            }
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p)
                for (int dq = -1; dq <= 1; ++dq)
                    for (int dp = -1; dp <= 1; ++dp) {
                        const int pp = p + dp, qq = q + dq;
                        if (pp < 0 || qq < 0 || pp >= side || qq >= side || (dp == 0 && dq == 0)) continue;
                        f.neighbours[node(i, p, q)].push_back(node(i, pp, qq));
                    }
    for (auto& v : f.neighbours) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    return f;
}

struct Peak {
    int node = 0;
    double b = 0, prominence = 0;
};

// Strict local maxima of B (above 1e-6 of its maximum), highest first, with their prominence
// (the highest one: its value). Prominence by the usual sweep: nodes from high to low, joining
// components; where two meet, the lower peak's prominence is its height above that node.
std::vector<Peak> localMaxima(const Field& f) {
    const int m = static_cast<int>(f.b.size());
    std::vector<int> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int c) { return f.b[a] > f.b[c] || (f.b[a] == f.b[c] && a < c); });
    std::vector<int> parent(m, -1), peak(m, -1);
    std::vector<double> prominence(m, -1);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (int v : order) {
        parent[v] = v;
        peak[v] = v;
        for (int w : f.neighbours[v]) {
            if (parent[w] < 0) continue;
            const int rv = find(v), rw = find(w);
            if (rv == rw) continue;
            const int hi = f.b[peak[rv]] >= f.b[peak[rw]] ? peak[rv] : peak[rw];
            const int lo = hi == peak[rv] ? peak[rw] : peak[rv];
            if (lo != v) prominence[lo] = f.b[lo] - f.b[v];
            parent[rv] = rw;
            peak[rw] = hi;
        }
    }
    const double top = f.b[order[0]];
    std::vector<Peak> out;
    for (int v : order) {
        bool strict = f.b[v] > 1e-6 * top;
        for (int w : f.neighbours[v]) strict = strict && f.b[w] < f.b[v];
        if (strict) out.push_back({v, f.b[v], prominence[v] >= 0 ? prominence[v] : f.b[v]});
    }
    return out;
}

// Where a node is: "EP", "spoke i s=..", "sector i (s, t)".
std::string where(const Field& f, int node) {
    for (int i = 0; i < f.n; ++i)
        for (int q = 0; q < f.side; ++q)
            for (int p = 0; p < f.side; ++p)
                if (f.at(i, p, q).node == node) {
                    char buf[64];
                    if (p == 0 && q == 0) return "EP";
                    if (q == 0) std::snprintf(buf, sizeof buf, "spoke %d s=%.3g", i, double(p) / kCells);
                    else if (p == 0) std::snprintf(buf, sizeof buf, "spoke %d s=%.3g", (i + 1) % f.n, double(q) / kCells);
                    else std::snprintf(buf, sizeof buf, "sector %d (%.3g, %.3g)", i, double(p) / kCells, double(q) / kCells);
                    return buf;
                }
    return "?";
}

// Unit normal of the height field (x, y, B): (-∇B, 1) normalized, ∇B from the chain rule.
void heightNormal(const Sample& s, double n[3]) {
    const double det = s.xu * s.yv - s.xv * s.yu;
    const double gx = (s.bu * s.yv - s.bv * s.yu) / det, gy = (s.bv * s.xu - s.bu * s.xv) / det;
    const double l = std::sqrt(gx * gx + gy * gy + 1);
    n[0] = -gx / l;
    n[1] = -gy / l;
    n[2] = 1 / l;
}

// Area of the spherical triangle of three unit vectors (Van Oosterom-Strackee).
double sphericalArea(const double a[3], const double b[3], const double c[3]) {
    const double triple = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                          a[2] * (b[0] * c[1] - b[1] * c[0]);
    auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    return std::abs(2 * std::atan2(triple, 1 + dot(a, b) + dot(b, c) + dot(c, a)));
}

// ∫|K| dA of the height field over the EP's 1-ring (face (0, 0) of every sector).
double gaussImageArea(const Field& f) {
    double sum = 0;
    for (int i = 0; i < f.n; ++i)
        for (int q = 0; q < kCells; ++q)
            for (int p = 0; p < kCells; ++p) {
                double a[3], b[3], c[3], d[3];
                heightNormal(f.at(i, p, q), a);
                heightNormal(f.at(i, p + 1, q), b);
                heightNormal(f.at(i, p + 1, q + 1), c);
                heightNormal(f.at(i, p, q + 1), d);
                sum += sphericalArea(a, b, c) + sphericalArea(a, c, d);
            }
    return sum;
}

// Largest |B| on the outer boundary of the sampled region.
double boundaryMax(const Field& f) {
    double m = 0;
    for (int i = 0; i < f.n; ++i)
        for (int j = 0; j < f.side; ++j)
            m = std::max({m, std::abs(f.at(i, f.side - 1, j).b), std::abs(f.at(i, j, f.side - 1).b)});
    return m;
}

struct Measure {
    std::vector<Peak> maxima;
    double epValue = 0, gaussArea = 0, boundary = 0;
    size_t fallbacks = 0;
    double secondProminence() const {  // of the most prominent maximum after the highest one
        double p = 0;
        for (size_t k = 1; k < maxima.size(); ++k) p = std::max(p, maxima[k].prominence);
        return p;
    }
};

Measure measure(int n, const std::vector<std::vector<double>>& spokes, FirstLevelRule rule,
                const std::string& label) {
    const Field f = sampleBlendingFunction(n, spokes, rule);
    Measure m;
    m.maxima = localMaxima(f);
    m.epValue = f.b[0];
    m.gaussArea = gaussImageArea(f);
    m.boundary = boundaryMax(f);
    m.fallbacks = f.fallbacks;
    std::printf("%-22s %s: %zu max, B(EP) %.4f, integral |K| over the 1-ring %.3f sr;", label.c_str(),
                name(rule), m.maxima.size(), m.epValue, m.gaussArea);
    for (const Peak& p : m.maxima)
        std::printf(" [B %.4f prominence %.4f at %s]", p.b, p.prominence, where(f, p.node).c_str());
    std::printf("\n");
    EXPECT_TRUE(std::isfinite(m.gaussArea)) << label << " " << name(rule);
    EXPECT_EQ(m.boundary, 0.0) << label << ": B does not vanish on the boundary of the sampled rings";
    return m;
}

struct Config {
    int n;
    double big;
};
// Figs 9, 10, 11.
constexpr Config kPaper[] = {{5, 10.0}, {6, 10.0}, {7, 7.0}};

void checkPaperConfigurations(bool wholeSpoke) {
    for (const Config& c : kPaper) {
        char label[64];
        std::snprintf(label, sizeof label, "n=%d, %g on %s", c.n, c.big, wholeSpoke ? "spoke 0" : "1 strip");
        const auto spokes = spokeIntervals(c.n, c.big, wholeSpoke);
        const Measure s3 = measure(c.n, spokes, FirstLevelRule::Section3, label);
        const Measure s42 = measure(c.n, spokes, FirstLevelRule::Section42, label);
        EXPECT_EQ(s42.fallbacks, 0u) << label << ": the Section 4.2 rule applies here";
        // One maximum with Section 4.2; Section 3 at least two, the second one a real bump (at
        // least 5% of the function's maximum above its saddle; measured 8-22%), not sampling noise.
        EXPECT_EQ(s42.maxima.size(), 1u) << label;
        EXPECT_GE(s3.maxima.size(), 2u) << label;
        if (!s3.maxima.empty()) {
            EXPECT_GT(s3.secondProminence(), 0.05 * s3.maxima[0].b) << label;
        }
        // Normal variation over the 1-ring: measured 0.56 to 0.78 times Section 3's.
        EXPECT_LT(s42.gaussArea, 0.85 * s3.gaussArea) << label;
        std::printf("%-22s Section 4.2 / Section 3: integral |K| ratio %.2f\n", label, s42.gaussArea / s3.gaussArea);
    }
}

}  // namespace

TEST(ShapeQuality, PaperConfigurationsOneStrip) { checkPaperConfigurations(false); }

TEST(ShapeQuality, PaperConfigurationsWholeSpokeLine) { checkPaperConfigurations(true); }

TEST(ShapeQuality, Section42IsUnimodalForValences3To8) {
    // Interval 10 on one strip at every valence 3..8 (the Section 3 counts are printed only: 1 at
    // n = 3; at n = 8 several, some of them on an almost flat ridge).
    for (int n = 3; n <= 8; ++n) {
        if (n == 4) continue;
        const std::string label = "n=" + std::to_string(n) + ", 10 on 1 strip";
        const auto spokes = spokeIntervals(n, 10.0, false);
        measure(n, spokes, FirstLevelRule::Section3, label);
        const Measure s42 = measure(n, spokes, FirstLevelRule::Section42, label);
        EXPECT_EQ(s42.fallbacks, 0u) << label;
        EXPECT_EQ(s42.maxima.size(), 1u) << label;
    }
}

TEST(ShapeQuality, UniformIntervalsAreUnimodalWithTheKnownValueAtTheEp) {
    // Uniform intervals: one maximum, at the EP, for both rules. Its value is the weight of V in
    // the limit point: Catmull-Clark's n / (n + 5) for Section 4.2, (1 - 1/3)^2 = 4/9 for Section 3
    // (p = q = 1/3 in every P^{0,0}_i).
    for (int n = 3; n <= 8; ++n) {
        if (n == 4) continue;
        const std::string label = "n=" + std::to_string(n) + ", uniform";
        const auto spokes = spokeIntervals(n, 1.0, false);
        const Measure s3 = measure(n, spokes, FirstLevelRule::Section3, label);
        const Measure s42 = measure(n, spokes, FirstLevelRule::Section42, label);
        for (const Measure* m : {&s3, &s42}) {
            ASSERT_EQ(m->maxima.size(), 1u) << label;
            EXPECT_EQ(m->maxima[0].node, 0) << label << ": the maximum is not at the EP";
        }
        EXPECT_NEAR(s3.epValue, 4.0 / 9.0, 1e-12) << label;
        EXPECT_NEAR(s42.epValue, n / (n + 5.0), 1e-12) << label;
    }
}
