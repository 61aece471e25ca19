// The chunk planner the device backends share (osd_kernels/internal/chunk_plan.h): chunks cover
// the rows in order, each within both limits, each as long as the limits allow (the next row
// would break one), and a row too big for any chunk is named.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "osd_kernels/internal/chunk_plan.h"

using namespace hnuss::osd;

TEST(ChunkPlan, CoversTheRowsGreedilyWithinBothLimits) {
    std::mt19937 rng(4);
    for (int trial = 0; trial < 300; ++trial) {
        std::uniform_int_distribution<int> size(0, 12), rows(0, 200);
        std::vector<int> sizes(static_cast<size_t>(rows(rng)));
        for (int& s : sizes) s = size(rng);
        const chunks::Limits limits{1 + trial % 17, 12 + trial % 40};
        std::vector<chunks::Chunk> plan;
        int tooBig = -1;
        ASSERT_TRUE(chunks::plan(sizes, limits, plan, &tooBig));
        int next = 0;
        for (size_t c = 0; c < plan.size(); ++c) {
            const chunks::Chunk& k = plan[c];
            ASSERT_EQ(k.first, next);
            ASSERT_GT(k.end, k.first);
            int64_t entries = 0;
            for (int r = k.first; r < k.end; ++r) entries += sizes[r];
            EXPECT_EQ(k.entries, entries);
            EXPECT_LE(k.end - k.first, limits.maxRows);
            EXPECT_LE(entries, limits.maxEntries);
            if (k.end < static_cast<int>(sizes.size())) {  // the next row does not fit
                EXPECT_TRUE(k.end - k.first + 1 > limits.maxRows || entries + sizes[k.end] > limits.maxEntries);
            }
            next = k.end;
        }
        EXPECT_EQ(next, static_cast<int>(sizes.size()));
    }
}

TEST(ChunkPlan, AnEmptyTableHasNoChunkAndATooBigRowIsNamed) {
    std::vector<chunks::Chunk> plan{{1, 2, 3}};
    int tooBig = -1;
    EXPECT_TRUE(chunks::plan({}, {4, 4}, plan, &tooBig));
    EXPECT_TRUE(plan.empty());
    EXPECT_FALSE(chunks::plan({1, 2, 9, 1}, {4, 8}, plan, &tooBig));
    EXPECT_EQ(tooBig, 2);
    EXPECT_TRUE(plan.empty());
}
