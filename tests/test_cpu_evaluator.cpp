#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/stencil_table.h"
#include "osd_kernels/cpu_evaluator.h"

using hnuss::far::Error;
using hnuss::far::StencilTable;
using hnuss::osd::BufferDescriptor;
using hnuss::osd::CpuEvaluator;

namespace {

StencilTable<double> randomTable(std::mt19937& rng, int rows, int sources, int maxSize) {
    StencilTable<double> t;
    t.numSources = sources;
    std::uniform_int_distribution<int> sizeDist(0, maxSize);
    std::uniform_int_distribution<int> idxDist(0, sources - 1);
    std::uniform_real_distribution<double> wDist(-1.0, 1.0);
    for (int r = 0; r < rows; ++r) {
        int n = sizeDist(rng);
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        for (int k = 0; k < n; ++k) {  // repeated indices are legal for the evaluator
            t.indices.push_back(idxDist(rng));
            t.weights.push_back(wDist(rng));
        }
        t.sizes.push_back(n);
    }
    return t;
}

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no error>";
}

constexpr double kSentinel = -12345.678;

template <class Real>
void checkRandom(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> lenDist(1, 16), extraDist(0, 5), offDist(0, 9);
    std::uniform_real_distribution<double> xDist(-100.0, 100.0);
    for (int trial = 0; trial < 60; ++trial) {
        const int numSources = 1 + trial % 37;
        const int numStencils = 1 + (trial * 13) % 53;
        StencilTable<double> td = randomTable(rng, numStencils, numSources, 1 + trial % 12);
        StencilTable<Real> table = hnuss::far::convertTable<Real>(td);

        const int length = lenDist(rng);
        BufferDescriptor srcDesc(offDist(rng), length, length + extraDist(rng));
        BufferDescriptor dstDesc(offDist(rng), length, length + extraDist(rng));
        // Exact sizes (tail included), so the size check is tight and a kernel overrun shows up
        // under a sanitizer.
        const int64_t srcCount =
            srcDesc.offset + (numSources - 1) * int64_t(srcDesc.stride) + length;
        const int64_t dstCount =
            dstDesc.offset + (numStencils - 1) * int64_t(dstDesc.stride) + length;
        std::vector<Real> src(static_cast<size_t>(srcCount));
        for (Real& x : src) x = static_cast<Real>(xDist(rng));
        std::vector<Real> dst(static_cast<size_t>(dstCount), static_cast<Real>(kSentinel));

        int start = 0, end = -1;
        if (trial % 3 == 1) {
            start = std::uniform_int_distribution<int>(0, numStencils)(rng);
            end = std::uniform_int_distribution<int>(start, numStencils)(rng);
        } else if (trial % 3 == 2) {
            start = std::uniform_int_distribution<int>(0, numStencils)(rng);
        }
        const int realEnd = end < 0 ? numStencils : end;

        CpuEvaluator::evalStencils<Real>(src.data(), srcCount, srcDesc, dst.data(), dstCount,
                                         dstDesc, table, start, end);

        // Every element not written by a stencil in [start, end) must keep its sentinel.
        std::vector<char> written(dst.size(), 0);
        for (int r = start; r < realEnd; ++r) {
            for (int c = 0; c < length; ++c) {
                const size_t at =
                    static_cast<size_t>(dstDesc.offset + int64_t(r) * dstDesc.stride + c);
                written[at] = 1;
                long double ref = 0, mag = 0;
                for (int k = 0; k < table.sizes[r]; ++k) {
                    const int64_t o = table.offsets[r] + k;
                    const long double w = table.weights[o];
                    const long double x =
                        src[srcDesc.offset + int64_t(table.indices[o]) * srcDesc.stride + c];
                    ref += w * x;
                    mag += std::fabs(w * x);
                }
                const double eps = std::numeric_limits<Real>::epsilon();
                const double tol =
                    4.0 * eps * (static_cast<double>(mag) + 1e-300) * (table.sizes[r] + 1);
                EXPECT_NEAR(static_cast<double>(dst[at]), static_cast<double>(ref), tol)
                    << "trial " << trial << " stencil " << r << " element " << c;
            }
        }
        for (size_t i = 0; i < dst.size(); ++i) {
            if (!written[i]) {
                ASSERT_EQ(dst[i], static_cast<Real>(kSentinel))
                    << "trial " << trial << ": element " << i << " written outside [" << start
                    << ", " << realEnd << ")";
            }
        }
    }
}

}  // namespace

TEST(CpuEvaluator, RandomDouble) { checkRandom<double>(1); }
TEST(CpuEvaluator, RandomFloat) { checkRandom<float>(2); }

TEST(CpuEvaluator, StencilWritesItsOwnVertex) {
    // Stencil r copies source r: with start > 0 the first written vertex must be `start`, not 0.
    StencilTable<double> t = hnuss::far::identityTable(6);
    std::vector<double> src = {10, 11, 12, 13, 14, 15};
    std::vector<double> dst(6, -1.0);
    BufferDescriptor d(0, 1, 1);
    CpuEvaluator::evalStencils<double>(src.data(), 6, d, dst.data(), 6, d, t, 2, 4);
    EXPECT_EQ(dst, (std::vector<double>{-1, -1, 12, 13, -1, -1}));
    CpuEvaluator::evalStencils<double>(src.data(), 6, d, dst.data(), 6, d, t, 4);
    EXPECT_EQ(dst, (std::vector<double>{-1, -1, 12, 13, 14, 15}));
    // Empty range: nothing written.
    std::vector<double> untouched(6, 7.0);
    CpuEvaluator::evalStencils<double>(src.data(), 6, d, untouched.data(), 6, d, t, 3, 3);
    EXPECT_EQ(untouched, std::vector<double>(6, 7.0));
}

TEST(CpuEvaluator, EmptyStencilWritesZero) {
    StencilTable<float> t;
    t.numSources = 1;
    t.sizes = {0};
    t.offsets = {0};
    std::vector<float> src = {3.0f, 4.0f};
    std::vector<float> dst = {9.0f, 9.0f, 9.0f};
    CpuEvaluator::evalStencils<float>(src.data(), 2, BufferDescriptor(0, 2, 2), dst.data(), 3,
                                      BufferDescriptor(1, 2, 2), t);
    EXPECT_EQ(dst, (std::vector<float>{9.0f, 0.0f, 0.0f}));
}

TEST(CpuEvaluator, SizeErrors) {
    StencilTable<double> t = hnuss::far::identityTable(4);
    std::vector<double> buf(64, 0.0);
    BufferDescriptor d3(0, 3, 3);
    // 4 vertices of stride 3 need 12 elements; with offset 1, 13.
    std::string msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 11, d3, buf.data() + 32, 12, d3, t);
    });
    EXPECT_NE(msg.find("source buffer too small"), std::string::npos) << msg;
    EXPECT_NE(msg.find("need 12 elements but it has 11"), std::string::npos) << msg;

    msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 12, d3, buf.data() + 32, 12,
                                           BufferDescriptor(1, 3, 3), t);
    });
    EXPECT_NE(msg.find("destination buffer too small"), std::string::npos) << msg;
    EXPECT_NE(msg.find("need 13 elements but it has 12"), std::string::npos) << msg;

    // The destination must hold every stencil even when only a subrange is evaluated.
    msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 12, d3, buf.data() + 32, 9, d3, t, 0, 2);
    });
    EXPECT_NE(msg.find("destination buffer too small"), std::string::npos) << msg;

    // Last vertex needs only `length`, not `stride`, elements.
    EXPECT_NO_THROW(CpuEvaluator::evalStencils<double>(buf.data(), 3 * 4 + 2,
                                                       BufferDescriptor(0, 2, 4), buf.data() + 32,
                                                       14, BufferDescriptor(0, 2, 4), t));

    msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 64, BufferDescriptor(0, 3, 2),
                                           buf.data() + 32, 32, d3, t);
    });
    EXPECT_NE(msg.find("invalid source buffer descriptor"), std::string::npos) << msg;
    msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 64, d3, buf.data() + 32, 32,
                                           BufferDescriptor(-1, 3, 3), t);
    });
    EXPECT_NE(msg.find("invalid destination buffer descriptor"), std::string::npos) << msg;
    msg = errorOf([&] {
        CpuEvaluator::evalStencils<double>(buf.data(), 64, d3, buf.data() + 32, 32,
                                           BufferDescriptor(0, 2, 3), t);
    });
    EXPECT_NE(msg.find("source length 3 differs from destination length 2"), std::string::npos)
        << msg;
}

TEST(CpuEvaluator, RangeErrors) {
    StencilTable<double> t = hnuss::far::identityTable(4);
    std::vector<double> src(4), dst(4);
    BufferDescriptor d(0, 1, 1);
    for (auto [s, e] :
         {std::pair{-1, 2}, std::pair{3, 2}, std::pair{0, 5}, std::pair{5, -1}, std::pair{0, -2}}) {
        std::string msg = errorOf([&] {
            CpuEvaluator::evalStencils<double>(src.data(), 4, d, dst.data(), 4, d, t, s, e);
        });
        EXPECT_NE(msg.find("stencil range"), std::string::npos) << s << " " << e << ": " << msg;
    }
}

TEST(CpuEvaluator, BadTableErrors) {
    StencilTable<double> t = hnuss::far::identityTable(4);
    t.indices[2] = 4;
    std::vector<double> src(4), dst(4);
    BufferDescriptor d(0, 1, 1);
    std::string msg =
        errorOf([&] { CpuEvaluator::evalStencils<double>(src.data(), 4, d, dst.data(), 4, d, t); });
    EXPECT_NE(msg.find("stencil 2 reads source 4"), std::string::npos) << msg;
    t = hnuss::far::identityTable(4);
    t.sizes[3] = 2;
    msg =
        errorOf([&] { CpuEvaluator::evalStencils<double>(src.data(), 4, d, dst.data(), 4, d, t); });
    EXPECT_NE(msg.find("stencil 3"), std::string::npos) << msg;
}
