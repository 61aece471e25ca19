#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_table.h"
#include "far/stencil_table.h"

using hnuss::far::composeTables;
using hnuss::far::convertTable;
using hnuss::far::Error;
using hnuss::far::identityTable;
using hnuss::far::StencilTable;

namespace {

// Random sparse table with distinct indices per row, some empty rows, and (optionally) rows that
// are not sorted by index.
StencilTable<double> randomTable(std::mt19937& rng, int rows, int sources, int maxSize) {
    StencilTable<double> t;
    t.numSources = sources;
    std::uniform_int_distribution<int> sizeDist(0, std::min(maxSize, sources));
    std::uniform_int_distribution<int> idxDist(0, sources - 1);
    std::uniform_real_distribution<double> wDist(-1.0, 1.0);
    for (int r = 0; r < rows; ++r) {
        int n = sizeDist(rng);
        std::vector<char> used(static_cast<size_t>(sources), 0);
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        int count = 0;
        while (count < n) {
            int i = idxDist(rng);
            if (used[i]) continue;
            used[i] = 1;
            t.indices.push_back(i);
            t.weights.push_back(wDist(rng));
            ++count;
        }
        t.sizes.push_back(n);
    }
    return t;
}

std::vector<double> dense(const StencilTable<double>& t) {
    std::vector<double> m(static_cast<size_t>(t.numStencils()) * t.numSources, 0.0);
    for (int r = 0; r < t.numStencils(); ++r)
        for (int k = 0; k < t.sizes[r]; ++k) {
            int64_t o = t.offsets[r] + k;
            m[static_cast<size_t>(r) * t.numSources + t.indices[o]] += t.weights[o];
        }
    return m;
}

void expectWellFormed(const StencilTable<double>& t) {
    ASSERT_EQ(t.sizes.size(), t.offsets.size());
    ASSERT_EQ(t.indices.size(), t.weights.size());
    int64_t off = 0;
    for (int r = 0; r < t.numStencils(); ++r) {
        EXPECT_EQ(t.offsets[r], off);
        for (int k = 1; k < t.sizes[r]; ++k)
            EXPECT_LT(t.indices[t.offsets[r] + k - 1], t.indices[t.offsets[r] + k]) << "row " << r;
        for (int k = 0; k < t.sizes[r]; ++k) EXPECT_NE(t.weights[t.offsets[r] + k], 0.0);
        off += t.sizes[r];
    }
    EXPECT_EQ(off, t.numWeights());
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

}  // namespace

TEST(StencilTable, ComposeMatchesDenseProduct) {
    std::mt19937 rng(12345);
    for (int trial = 0; trial < 20; ++trial) {
        int a = 1 + trial * 3, b = 2 + (trial * 7) % 23, c = 1 + (trial * 5) % 17;
        StencilTable<double> outer = randomTable(rng, a, b, 6);
        StencilTable<double> inner = randomTable(rng, b, c, 5);
        StencilTable<double> prod = composeTables(outer, inner);
        ASSERT_EQ(prod.numStencils(), a);
        ASSERT_EQ(prod.numSources, c);
        expectWellFormed(prod);

        std::vector<double> A = dense(outer), B = dense(inner), P = dense(prod);
        for (int i = 0; i < a; ++i)
            for (int j = 0; j < c; ++j) {
                double s = 0;
                for (int k = 0; k < b; ++k) s += A[i * b + k] * B[k * c + j];
                EXPECT_NEAR(P[i * c + j], s, 1e-14)
                    << "trial " << trial << " (" << i << "," << j << ")";
            }
    }
}

TEST(StencilTable, ComposeMergesAndDropsExactZeros) {
    // outer row 0 = v0 - v1 with inner rows equal: the result must be empty, not a zero weight.
    StencilTable<double> inner;
    inner.numSources = 3;
    inner.sizes = {2, 2};
    inner.offsets = {0, 2};
    inner.indices = {2, 0, 0, 2};
    inner.weights = {0.5, 0.25, 0.25, 0.5};
    StencilTable<double> outer;
    outer.numSources = 2;
    outer.sizes = {2, 2};
    outer.offsets = {0, 2};
    outer.indices = {0, 1, 1, 0};
    outer.weights = {1.0, -1.0, 2.0, 1.0};
    StencilTable<double> p = composeTables(outer, inner);
    ASSERT_EQ(p.numStencils(), 2);
    EXPECT_EQ(p.sizes[0], 0);
    ASSERT_EQ(p.sizes[1], 2);
    EXPECT_EQ(p.indices[0], 0);
    EXPECT_EQ(p.indices[1], 2);
    EXPECT_DOUBLE_EQ(p.weights[0], 0.75);
    EXPECT_DOUBLE_EQ(p.weights[1], 1.5);
}

TEST(StencilTable, ComposeIsDeterministic) {
    std::mt19937 rng(7);
    StencilTable<double> outer = randomTable(rng, 300, 200, 12);
    StencilTable<double> inner = randomTable(rng, 200, 150, 12);
    StencilTable<double> p1 = composeTables(outer, inner), p2 = composeTables(outer, inner);
    EXPECT_EQ(p1.indices, p2.indices);
    EXPECT_EQ(p1.weights, p2.weights);
    EXPECT_EQ(p1.offsets, p2.offsets);
}

TEST(StencilTable, ComposeWithIdentity) {
    std::mt19937 rng(99);
    StencilTable<double> t = randomTable(rng, 40, 30, 8);
    StencilTable<double> left = composeTables(identityTable(40), t);
    StencilTable<double> right = composeTables(t, identityTable(30));
    std::vector<double> D = dense(t);
    EXPECT_EQ(dense(left), D);
    EXPECT_EQ(dense(right), D);
}

TEST(StencilTable, ComposeSizeMismatchThrows) {
    std::mt19937 rng(1);
    StencilTable<double> outer = randomTable(rng, 5, 4, 3);
    StencilTable<double> inner = randomTable(rng, 3, 4, 3);
    std::string msg = errorOf([&] { composeTables(outer, inner); });
    EXPECT_NE(msg.find("reads 4 sources but inner table has 3 stencils"), std::string::npos) << msg;
}

TEST(StencilTable, ComposeRejectsOutOfRangeIndex) {
    StencilTable<double> outer = identityTable(2);
    outer.indices[1] = 5;
    std::string msg = errorOf([&] { composeTables(outer, identityTable(2)); });
    EXPECT_NE(msg.find("source index 5"), std::string::npos) << msg;
}

TEST(StencilTable, Identity) {
    StencilTable<double> t = identityTable(5);
    EXPECT_EQ(t.numSources, 5);
    ASSERT_EQ(t.numStencils(), 5);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(t.sizes[i], 1);
        EXPECT_EQ(t.offsets[i], i);
        EXPECT_EQ(t.indices[i], i);
        EXPECT_EQ(t.weights[i], 1.0);
    }
    EXPECT_EQ(identityTable(0).numStencils(), 0);
    EXPECT_THROW(identityTable(-1), Error);
}

TEST(StencilTable, ByteSize) {
    StencilTable<double> t = identityTable(10);
    EXPECT_EQ(t.byteSize(), 10 * (4 + 8 + 4 + 8));
    StencilTable<float> f = convertTable<float>(t);
    EXPECT_EQ(f.byteSize(), 10 * (4 + 8 + 4 + 4));
}

TEST(StencilTable, ConvertTable) {
    std::mt19937 rng(3);
    StencilTable<double> t = randomTable(rng, 20, 10, 5);
    StencilTable<float> f = convertTable<float>(t);
    EXPECT_EQ(f.numSources, t.numSources);
    EXPECT_EQ(f.sizes, t.sizes);
    EXPECT_EQ(f.offsets, t.offsets);
    EXPECT_EQ(f.indices, t.indices);
    ASSERT_EQ(f.weights.size(), t.weights.size());
    for (size_t k = 0; k < t.weights.size(); ++k)
        EXPECT_EQ(f.weights[k], static_cast<float>(t.weights[k]));
    StencilTable<double> d = convertTable<double>(t);
    EXPECT_EQ(d.weights, t.weights);
}

TEST(StencilTable, ApplyTable) {
    std::mt19937 rng(5);
    const int stride = 4;
    StencilTable<double> t = randomTable(rng, 25, 12, 6);
    std::vector<double> pts(12 * stride);
    std::uniform_real_distribution<double> dist(-10, 10);
    for (double& x : pts) x = dist(rng);
    std::vector<double> out = hnuss::far::applyTable(t, pts, stride);
    ASSERT_EQ(out.size(), static_cast<size_t>(25 * stride));
    for (int r = 0; r < 25; ++r)
        for (int c = 0; c < stride; ++c) {
            long double s = 0;
            for (int k = 0; k < t.sizes[r]; ++k) {
                int64_t o = t.offsets[r] + k;
                s += static_cast<long double>(t.weights[o]) * pts[t.indices[o] * stride + c];
            }
            EXPECT_NEAR(out[r * stride + c], static_cast<double>(s), 1e-12);
        }
    // Applying a composition equals applying the factors in turn.
    StencilTable<double> outer = randomTable(rng, 30, 25, 6);
    std::vector<double> twoStep = hnuss::far::applyTable(outer, out, stride);
    std::vector<double> oneStep = hnuss::far::applyTable(composeTables(outer, t), pts, stride);
    ASSERT_EQ(twoStep.size(), oneStep.size());
    for (size_t i = 0; i < oneStep.size(); ++i) EXPECT_NEAR(oneStep[i], twoStep[i], 1e-12);
}

TEST(StencilTable, ApplyTableSizeMismatchThrows) {
    StencilTable<double> t = identityTable(4);
    std::vector<double> pts(11);
    std::string msg = errorOf([&] { hnuss::far::applyTable(t, pts, 3); });
    EXPECT_NE(msg.find("11 values for 4 sources of stride 3 (expected 12)"), std::string::npos)
        << msg;
    EXPECT_THROW(hnuss::far::applyTable(t, std::vector<double>(), 0), Error);
}

TEST(StencilTable, ComposeLargeChain) {
    // A few thousand rows through several compositions: exercises the reservation heuristics.
    std::mt19937 rng(2024);
    StencilTable<double> acc = identityTable(500);
    int sources = 500;
    for (int level = 0; level < 3; ++level) {
        int rows = sources * 4;
        StencilTable<double> step = randomTable(rng, rows, sources, 9);
        StencilTable<double> next = composeTables(step, acc);
        expectWellFormed(next);
        // Spot check a few rows against an explicit accumulation.
        for (int r = 0; r < rows; r += rows / 7) {
            std::vector<double> row(500, 0.0);
            for (int k = 0; k < step.sizes[r]; ++k) {
                int64_t o = step.offsets[r] + k;
                int j = step.indices[o];
                for (int m = 0; m < acc.sizes[j]; ++m) {
                    int64_t q = acc.offsets[j] + m;
                    row[acc.indices[q]] += step.weights[o] * acc.weights[q];
                }
            }
            std::vector<double> got(500, 0.0);
            for (int k = 0; k < next.sizes[r]; ++k)
                got[next.indices[next.offsets[r] + k]] = next.weights[next.offsets[r] + k];
            for (int i = 0; i < 500; ++i) EXPECT_NEAR(got[i], row[i], 1e-12);
        }
        acc = std::move(next);
        sources = rows;
    }
}

// remapSources: sources meeting on one target are summed in every quantity, against the sums
// written out here; rows keep their order; a bad map is an error.
TEST(LimitStencilTable, RemapSourcesSumsWhatMeets) {
    hnuss::far::LimitStencilTable<double> t;
    t.numSources = 4;
    t.sizes = {3, 2};
    t.offsets = {0, 3};
    t.indices = {0, 1, 2, 3, 1};
    t.weights = {0.5, 0.25, 0.25, 0.75, 0.25};
    t.duWeights = {1, -2, 1, 3, -3};
    t.dvWeights = {0, 1, -1, 0, 0};
    // 0 and 2 meet on target 0, 1 and 3 on target 1.
    hnuss::far::remapSources(t, {0, 1, 0, 1}, 2);
    EXPECT_EQ(t.numSources, 2);
    EXPECT_EQ(t.sizes, (std::vector<int>{2, 1}));
    EXPECT_EQ(t.offsets, (std::vector<int64_t>{0, 2}));
    EXPECT_EQ(t.indices, (std::vector<int>{0, 1, 1}));
    EXPECT_EQ(t.weights, (std::vector<double>{0.75, 0.25, 1.0}));
    EXPECT_EQ(t.duWeights, (std::vector<double>{2, -2, 0}));
    EXPECT_EQ(t.dvWeights, (std::vector<double>{-1, 1, 0}));
    EXPECT_THROW(hnuss::far::remapSources(t, {0}, 2), hnuss::far::Error);
    EXPECT_THROW(hnuss::far::remapSources(t, {0, 2}, 2), hnuss::far::Error);
}
