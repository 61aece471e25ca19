#pragma once
// Accumulates one stencil row at a time (a rule adds weighted source vertices; repeated sources,
// which happen on small closed meshes, are merged) and appends rows to a CSR table.
#include <algorithm>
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

    // Ends the current row (merging duplicates) and returns its index.
    int finishRow() {
        std::sort(row_.begin(), row_.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        table_.offsets.push_back(static_cast<int64_t>(table_.indices.size()));
        int size = 0;
        for (size_t k = 0; k < row_.size();) {
            const int src = row_[k].first;
            double w = 0.0;
            for (; k < row_.size() && row_[k].first == src; ++k) w += row_[k].second;
            if (w == 0.0) continue;
            table_.indices.push_back(src);
            table_.weights.push_back(w);
            ++size;
        }
        table_.sizes.push_back(size);
        row_.clear();
        return static_cast<int>(table_.sizes.size()) - 1;
    }

    StencilTable<double> take() { return std::move(table_); }

private:
    StencilTable<double> table_;
    std::vector<std::pair<int, double>> row_;
};

}  // namespace hnuss::far
