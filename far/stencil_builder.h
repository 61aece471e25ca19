#pragma once
// Accumulates one stencil row at a time (a rule adds weighted source vertices; repeated sources,
// which happen on small closed meshes, are merged) and appends rows to a CSR table.
#include <utility>
#include <vector>

#include "stencil_table.h"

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
        if (weight != 0.0) row_.emplace_back(source, weight);
    }

    // Ends the current row (merging repeated sources, which rules only produce on tiny closed
    // meshes) and returns its index. Rows are short (<= 16), so a quadratic merge beats sorting.
    int finishRow() {
        table_.offsets.push_back(static_cast<int64_t>(table_.indices.size()));
        const size_t start = table_.indices.size();
        for (const auto& [src, w] : row_) {
            size_t k = start;
            while (k < table_.indices.size() && table_.indices[k] != src) ++k;
            if (k < table_.indices.size()) {
                table_.weights[k] += w;
            } else {
                table_.indices.push_back(src);
                table_.weights.push_back(w);
            }
        }
        // Drop entries that cancelled to exactly zero.
        size_t out = start;
        for (size_t k = start; k < table_.indices.size(); ++k)
            if (table_.weights[k] != 0.0) {
                table_.indices[out] = table_.indices[k];
                table_.weights[out] = table_.weights[k];
                ++out;
            }
        table_.indices.resize(out);
        table_.weights.resize(out);
        table_.sizes.push_back(static_cast<int>(out - start));
        row_.clear();
        return static_cast<int>(table_.sizes.size()) - 1;
    }

    StencilTable<double> take() { return std::move(table_); }

private:
    StencilTable<double> table_;
    std::vector<std::pair<int, double>> row_;
};

}  // namespace hnuss::far
