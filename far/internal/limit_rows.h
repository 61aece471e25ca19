// Rows of a limit stencil as the limit factory builds them: sparse weight lists over a level's
// vertices, and the dense accumulator one location's stencil is summed in. Internal to far.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace hnuss::far::limit {

// (vertex, weight) pairs; after compress() sorted by vertex, one entry each, no zeros.
using Sparse = std::vector<std::pair<int, double>>;

void compress(Sparse& v);

// Quantities a location needs: position, du, dv, duu, duv, dvv.
constexpr int kPos = 0, kDu = 1, kDv = 2, kDuu = 3, kDuv = 4, kDvv = 5, kQuantities = 6;

// One limit stencil being assembled: the union of the sources of all quantities, scattered
// densely (no sorting; each source's weights side by side). Only the quantities asked for are
// accumulated: position, du, dv (3), or with the second derivatives (6).
struct RowAccumulator {
    std::vector<int> slot;     // per source: index into touched, or -1
    std::vector<int> touched;  // sources in first-touch order
    std::vector<double> acc;   // `quantities` per touched source
    int quantities = 3;
    RowAccumulator(int numSources, int quantities) : slot(numSources, -1), quantities(quantities) {}
    double* at(int v) {
        if (slot[v] < 0) {
            slot[v] = static_cast<int>(touched.size());
            touched.push_back(v);
            acc.insert(acc.end(), quantities, 0.0);
        }
        return &acc[static_cast<size_t>(slot[v]) * quantities];
    }
    void clear() {
        for (int v : touched) slot[v] = -1;
        touched.clear();
        acc.clear();
    }
};

}  // namespace hnuss::far::limit
