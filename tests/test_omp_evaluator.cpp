// Threaded CPU evaluator against the serial reference: every stencil is computed by one thread
// with the serial kernel's order of operations, so the results must be bit-identical (a stronger
// check than a tolerance), for random descriptors, subranges, float and double, per-level and
// factorized refinement tables of bundled meshes and a large synthetic table.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"

namespace {

using hnuss::far::StencilTable;
using hnuss::osd::BufferDescriptor;
using hnuss::osd::CpuEvaluator;
using hnuss::osd::OmpEvaluator;

std::string dataPath(const std::string& f) { return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + f; }

// Random sparse table: `n` stencils of 1..20 entries over `sources` vertices.
StencilTable<double> syntheticTable(int n, int sources, std::mt19937& rng) {
    StencilTable<double> t;
    t.numSources = sources;
    std::uniform_int_distribution<int> size(1, 20), src(0, sources - 1);
    std::uniform_real_distribution<double> w(-1.0, 1.0);
    for (int r = 0; r < n; ++r) {
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        t.sizes.push_back(size(rng));
        for (int k = 0; k < t.sizes.back(); ++k) {
            t.indices.push_back(src(rng));
            t.weights.push_back(w(rng));
        }
    }
    return t;
}

std::vector<StencilTable<double>> tables(std::mt19937& rng) {
    std::vector<StencilTable<double>> out;
    for (const char* f : {"closed_ep56.obj", "torus_nonuniform.obj", "square_val5_nonuniform.obj"}) {
        hnuss::far::Refiner r(hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath(f)).topology));
        r.refineTo(4);
        out.push_back(r.levelTable(4));
        out.push_back(r.factorizedTable(4));
    }
    out.push_back(syntheticTable(200000, 50000, rng));
    return out;
}

template <class Real>
void compareOn(const StencilTable<double>& table64, std::mt19937& rng, int& runs) {
    const StencilTable<Real> table = hnuss::far::convertTable<Real>(table64);
    std::uniform_int_distribution<int> length(1, 16), pad(0, 5), offset(0, 7);
    std::uniform_real_distribution<double> value(-10.0, 10.0);
    for (int trial = 0; trial < 4; ++trial) {
        const int len = length(rng);
        const BufferDescriptor sd(offset(rng), len, len + pad(rng)), dd(offset(rng), len, len + pad(rng));
        std::vector<Real> src(static_cast<size_t>(sd.offset + int64_t(table.numSources) * sd.stride));
        for (Real& x : src) x = static_cast<Real>(value(rng));
        const int n = table.numStencils();
        std::uniform_int_distribution<int> cut(0, n);
        int a = cut(rng), b = cut(rng);
        if (trial == 0) a = 0, b = n;
        if (a > b) std::swap(a, b);
        const size_t dstSize = static_cast<size_t>(dd.offset + int64_t(n) * dd.stride);
        std::vector<Real> serial(dstSize, Real(-7)), threaded(dstSize, Real(-7));
        CpuEvaluator::evalStencils(src.data(), int64_t(src.size()), sd, serial.data(), int64_t(dstSize), dd,
                                   table, a, b);
        OmpEvaluator::evalStencils(src.data(), int64_t(src.size()), sd, threaded.data(), int64_t(dstSize),
                                   dd, table, a, b);
        ASSERT_TRUE(serial == threaded) << "length " << len << " range [" << a << ", " << b << ") of " << n;
        ++runs;
    }
}

TEST(OmpEvaluator, BitIdenticalToTheSerialReference) {
    omp_set_num_threads(4);  // several blocks even on a one-core machine
    ASSERT_GE(OmpEvaluator::numThreads(), 2);
    std::mt19937 rng(2024);
    int runs = 0;
    for (const StencilTable<double>& t : tables(rng)) {
        compareOn<float>(t, rng, runs);
        compareOn<double>(t, rng, runs);
    }
    std::printf("  %d evaluations, threaded == serial bit for bit (%d threads)\n", runs,
                OmpEvaluator::numThreads());
}

// Limit tables: serial and threaded evaluators against far::applyLimitTable (the reference path
// of the limit tests, an independent loop): positions, du and dv, xyz (the fused kernel) and
// other lengths, subranges; threaded bit-identical to serial.
TEST(OmpEvaluator, LimitTablesMatchTheReferenceAndTheSerialEvaluator) {
    omp_set_num_threads(4);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const char* f : {"closed_ep56.obj", "square_val5_nonuniform.obj"}) {
        const hnuss::far::Mesh mesh = hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath(f)).topology);
        hnuss::far::LimitStencilFactory factory(mesh);
        std::vector<hnuss::far::LimitLocation> locs;
        for (int r = 0; r < 12000; ++r)
            locs.push_back({static_cast<int>(r % factory.numFaces()), unit(rng), unit(rng)});
        const hnuss::far::LimitStencilTable<double> t = factory.create(locs);
        for (int len : {3, 1, 4, 7}) {
            const int n = t.numStencils();
            std::vector<double> src(static_cast<size_t>(t.numSources) * len);
            for (double& x : src) x = unit(rng) * 4 - 2;
            const hnuss::far::LimitPoints ref = hnuss::far::applyLimitTable(t, src, len);
            const BufferDescriptor d(0, len, len);
            const int64_t count = int64_t(n) * len;
            std::vector<double> p(count), u(count), v(count), p2(count), u2(count), v2(count);
            CpuEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, p.data(), count, d, u.data(), count, d,
                                            v.data(), count, d, t);
            OmpEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, p2.data(), count, d, u2.data(), count,
                                            d, v2.data(), count, d, t);
            EXPECT_TRUE(p == p2 && u == u2 && v == v2) << f << " length " << len;
            double worst = 0;
            for (int64_t i = 0; i < count; ++i)
                worst = std::max({worst, std::abs(p[i] - ref.position[i]) / (1 + std::abs(ref.position[i])),
                                  std::abs(u[i] - ref.du[i]) / (1 + std::abs(ref.du[i])),
                                  std::abs(v[i] - ref.dv[i]) / (1 + std::abs(ref.dv[i]))});
            EXPECT_LT(worst, 1e-12) << f << " length " << len;
            // A subrange writes only its rows; du and dv may be skipped with a plain nullptr (the
            // element type comes from the other arguments; this did not compile before).
            std::vector<double> q(count, -7.0), serial(count, -7.0);
            OmpEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, q.data(), count, d, nullptr, 0, d,
                                            nullptr, 0, d, t, n / 3, 2 * n / 3);
            CpuEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, serial.data(), count, d, nullptr, 0, d,
                                            nullptr, 0, d, t, n / 3, 2 * n / 3);
            EXPECT_EQ(q, serial);
            for (int r = 0; r < n; ++r)
                for (int i = 0; i < len; ++i) {
                    const size_t at = static_cast<size_t>(r) * len + i;
                    if (r < n / 3 || r >= 2 * n / 3) ASSERT_EQ(q[at], -7.0);
                    else ASSERT_EQ(q[at], p[at]);
                }
        }
    }
}

// Second derivatives: each output against an independent long-double sum over the table's
// duu / duv / dvv weights, threaded bit-identical to serial, interleaved outputs in one buffer, a
// table without those weights refused.
TEST(OmpEvaluator, SecondDerivativesMatchTheReferenceAndTheSerialEvaluator) {
    omp_set_num_threads(4);
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const hnuss::far::Mesh mesh =
        hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath("closed_ep56.obj")).topology);
    hnuss::far::LimitStencilFactory factory(mesh);
    std::vector<hnuss::far::LimitLocation> locs;
    for (int r = 0; r < 9000; ++r) locs.push_back({static_cast<int>(r % factory.numFaces()), unit(rng), unit(rng)});
    hnuss::far::LimitOptions second;
    second.secondDerivatives = true;
    const hnuss::far::LimitStencilTable<double> t = factory.create(locs, second);
    const int n = t.numStencils(), len = 3;
    std::vector<double> src(static_cast<size_t>(t.numSources) * len);
    for (double& x : src) x = unit(rng) * 4 - 2;
    // duu, duv, dvv interleaved in one buffer: vertex r at 9r, 9r + 3, 9r + 6.
    const int64_t count = int64_t(n) * 9;
    const BufferDescriptor s(0, len, len), duu(0, len, 9), duv(3, len, 9), dvv(6, len, 9);
    std::vector<double> a(count, -7.0), b(count, -7.0);
    CpuEvaluator::evalLimitSecondDerivatives(src.data(), int64_t(src.size()), s, a.data(), count, duu, a.data(), count,
                                             duv, a.data(), count, dvv, t);
    OmpEvaluator::evalLimitSecondDerivatives(src.data(), int64_t(src.size()), s, b.data(), count, duu, b.data(), count,
                                             duv, b.data(), count, dvv, t);
    EXPECT_TRUE(a == b);
    double worst = 0;
    const std::vector<double>* weights[] = {&t.duuWeights, &t.duvWeights, &t.dvvWeights};
    for (int r = 0; r < n; ++r)
        for (int o = 0; o < 3; ++o)
            for (int i = 0; i < len; ++i) {
                long double ref = 0, mag = 0;
                for (int k = 0; k < t.sizes[r]; ++k) {
                    const int64_t e = t.offsets[r] + k;
                    const long double term = (long double)(*weights[o])[size_t(e)] * src[size_t(t.indices[e]) * len + i];
                    ref += term;
                    mag += std::abs(term);
                }
                const double err = std::abs(a[size_t(r) * 9 + 3 * o + i] - double(ref));
                worst = std::max(worst, err / (double(mag) * 1e-16 * (t.sizes[r] + 1) + 1e-300));
                ASSERT_LE(err, double(mag) * 4e-16 * (t.sizes[r] + 1) + 1e-300) << "stencil " << r << " output " << o;
            }
    std::printf("  %d locations, worst error / (|terms| x 1e-16 x size) %.3f\n", n, worst);
    // Only dvv, a subrange: nothing else written.
    std::vector<double> c(count, -7.0);
    OmpEvaluator::evalLimitSecondDerivatives(src.data(), int64_t(src.size()), s, nullptr, 0, duu,
                                             nullptr, 0, duv, c.data(), count, dvv, t, n / 4,
                                             n / 2);
    for (int64_t i = 0; i < count; ++i) {
        const int r = int(i / 9), o = int(i % 9) / 3;
        if (o == 2 && r >= n / 4 && r < n / 2) ASSERT_EQ(c[size_t(i)], a[size_t(i)]);
        else ASSERT_EQ(c[size_t(i)], -7.0) << "element " << i;
    }
    // A table built without second derivatives.
    const hnuss::far::LimitStencilTable<double> firstOnly = factory.create(locs);
    try {
        CpuEvaluator::evalLimitSecondDerivatives(src.data(), int64_t(src.size()), s, a.data(), count, duu,
                                                 nullptr, 0, duv, nullptr,
                                                 0, dvv, firstOnly);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("LimitOptions::secondDerivatives"), std::string::npos) << e.what();
    }
}

TEST(OmpEvaluator, ErrorsAreTheSerialOnesAndLeaveNoThreadBehind) {
    omp_set_num_threads(4);
    std::mt19937 rng(7);
    StencilTable<double> t = syntheticTable(100000, 1000, rng);
    t.indices[t.offsets[70000]] = 1000;  // one source out of range, in a later block
    std::vector<double> src(3000), dst(300000);
    const BufferDescriptor d(0, 3, 3);
    try {
        OmpEvaluator::evalStencils(src.data(), int64_t(src.size()), d, dst.data(), int64_t(dst.size()), d, t);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("OmpEvaluator: stencil 70000 reads source 1000"), std::string::npos)
            << e.what();
    }
    // Buffer checks happen before any thread starts, with the serial evaluator's wording.
    try {
        OmpEvaluator::evalStencils(src.data(), 10, d, dst.data(), int64_t(dst.size()), d, t);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("OmpEvaluator: source buffer too small"), std::string::npos)
            << e.what();
    }
}

}  // namespace
