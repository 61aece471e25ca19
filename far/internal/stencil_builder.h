#pragma once
// Accumulates one stencil row at a time (a rule adds weighted source vertices; repeated sources,
// which happen on small closed meshes, are merged) and appends rows to a CSR table.
#include <vector>

#include "../stencil_table.h"

namespace hnuss::far {

class StencilBuilder {
public:
    explicit StencilBuilder(int numSources, int expectedRows = 0) {
        table_.numSources = numSources;
        table_.sizes.reserve(expectedRows);
        table_.offsets.reserve(expectedRows);
        table_.indices.reserve(static_cast<size_t>(expectedRows) * 9);
        table_.weights.reserve(static_cast<size_t>(expectedRows) * 9);
    }

    void add(int source, double weight) {
        if (weight == 0.0) return;
        table_.indices.push_back(source);
        table_.weights.push_back(weight);
    }

    // Ends the current row (merging repeated sources, which rules only produce on tiny closed
    // meshes) and returns its index. Rows are short (<= 16), so a quadratic merge beats sorting.
    int finishRow() {
        const size_t start = rowStart_, end = table_.indices.size();
        table_.offsets.push_back(static_cast<int64_t>(start));
        size_t out = start;
        for (size_t k = start; k < end; ++k) {
            const int src = table_.indices[k];
            size_t j = start;
            while (j < out && table_.indices[j] != src) ++j;
            if (j < out) {
                table_.weights[j] += table_.weights[k];
            } else {
                table_.indices[out] = src;
                table_.weights[out] = table_.weights[k];
                ++out;
            }
        }
        // Drop entries that cancelled to exactly zero.
        size_t kept = start;
        for (size_t k = start; k < out; ++k)
            if (table_.weights[k] != 0.0) {
                table_.indices[kept] = table_.indices[k];
                table_.weights[kept] = table_.weights[k];
                ++kept;
            }
        table_.indices.resize(kept);
        table_.weights.resize(kept);
        table_.sizes.push_back(static_cast<int>(kept - start));
        rowStart_ = kept;
        return static_cast<int>(table_.sizes.size()) - 1;
    }

    StencilTable<double> take() { return std::move(table_); }

private:
    StencilTable<double> table_;
    size_t rowStart_ = 0;
};

}  // namespace hnuss::far
