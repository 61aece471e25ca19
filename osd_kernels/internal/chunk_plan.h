#pragma once
// How a device backend cuts a stencil table into chunks that each fit its limits (the OpenCL
// evaluator: each array within the device's largest allocation; the Vulkan evaluator: within one
// storage-buffer binding). One planner, so that the backends cut alike and each is tested once.
#include <cstdint>
#include <vector>

namespace hnuss::osd::chunks {

// The most rows (stencils) and entries (weights) one chunk may hold.
struct Limits {
    int64_t maxRows = 0, maxEntries = 0;
};

// Rows [first, end) holding `entries` weights.
struct Chunk {
    int first = 0, end = 0;
    int64_t entries = 0;
};

// Greedy: each chunk takes consecutive rows while both limits hold. An empty table gives no
// chunk. Returns false, with *tooBigRow set, when a row alone has more than maxEntries entries.
bool plan(const std::vector<int>& sizes, const Limits& limits, std::vector<Chunk>& out, int* tooBigRow);

}  // namespace hnuss::osd::chunks
