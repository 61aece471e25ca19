#include "stencil_table.h"

#include <algorithm>
#include <string>

#include "error.h"

namespace hnuss::far {

namespace {

// Shape and index checks, O(rows + weights): cheap next to any use of a table, and they turn a
// malformed table into a message instead of an out-of-bounds access.
template <class Real>
void validateTable(const StencilTable<Real>& t, const char* what) {
    const std::string name = what;
    if (t.numSources < 0)
        throw Error(name + ": negative numSources " + std::to_string(t.numSources));
    if (t.offsets.size() != t.sizes.size())
        throw Error(name + ": " + std::to_string(t.sizes.size()) + " sizes but " +
                    std::to_string(t.offsets.size()) + " offsets");
    if (t.indices.size() != t.weights.size())
        throw Error(name + ": " + std::to_string(t.indices.size()) + " indices but " +
                    std::to_string(t.weights.size()) + " weights");
    const int64_t nw = t.numWeights();
    for (size_t r = 0; r < t.sizes.size(); ++r) {
        if (t.sizes[r] < 0 || t.offsets[r] < 0 || t.offsets[r] > nw - t.sizes[r])
            throw Error(name + ": stencil " + std::to_string(r) + " (offset " +
                        std::to_string(t.offsets[r]) + ", size " + std::to_string(t.sizes[r]) +
                        ") lies outside its " + std::to_string(nw) + " weights");
    }
    for (size_t k = 0; k < t.indices.size(); ++k) {
        if (static_cast<unsigned>(t.indices[k]) >= static_cast<unsigned>(t.numSources))
            throw Error(name + ": source index " + std::to_string(t.indices[k]) + " at weight " +
                        std::to_string(k) + " out of range (" + std::to_string(t.numSources) +
                        " sources)");
    }
}

// Distinct sources of row r of outer ∘ inner, marked in `stamp` with r (inner.numSources
// entries; a row never sees its own mark from before, so rows need no clearing in between).
int64_t distinctSourcesOfRow(const StencilTable<double>& outer, const StencilTable<double>& inner, int r,
                             std::vector<int>& stamp) {
    int64_t count = 0;
    const int64_t b = outer.offsets[r], e = b + outer.sizes[r];
    for (int64_t k = b; k < e; ++k) {
        const int j = outer.indices[k];
        const int64_t ib = inner.offsets[j], ie = ib + inner.sizes[j];
        for (int64_t m = ib; m < ie; ++m) {
            const int i = inner.indices[m];
            if (stamp[i] != r) {
                stamp[i] = r;
                ++count;
            }
        }
    }
    return count;
}

// Entries of outer ∘ inner (tables already validated): the unmerged count is an exact upper
// bound but can overshoot several-fold (merging is the point of factorizing), so estimate from a
// symbolic pass over evenly spaced rows (with a 1/16 margin); `stamp` (inner.numSources entries,
// all -1) is scratch and left all -1.
int64_t composedEntries(const StencilTable<double>& outer, const StencilTable<double>& inner,
                        std::vector<int>& stamp) {
    const int rows = outer.numStencils();
    int64_t upper = 0;
    for (int r = 0; r < rows; ++r) {
        const int64_t b = outer.offsets[r], e = b + outer.sizes[r];
        for (int64_t k = b; k < e; ++k) upper += inner.sizes[outer.indices[k]];
    }
    const int samples = std::min(rows, 512);
    if (samples == 0 || rows <= samples) return upper;
    int64_t sampled = 0;
    for (int s = 0; s < samples; ++s) {
        const int r = static_cast<int>(static_cast<int64_t>(s) * rows / samples);
        sampled += distinctSourcesOfRow(outer, inner, r, stamp);
    }
    std::fill(stamp.begin(), stamp.end(), -1);
    return std::min(upper, sampled * rows / samples + sampled * rows / samples / 16 + 64);
}

// The exact number of distinct (row, source) pairs of outer ∘ inner: an upper bound of its entries
// (exact cancellations are dropped after), so the product is allocated once. A symbolic pass
// over every row, about 15% of the product's time (level 7 of the torus: 140 of 920 ms); a short
// estimate instead cost a reallocation near the end, twice the table's memory for a moment.
int64_t exactComposedEntries(const StencilTable<double>& outer, const StencilTable<double>& inner,
                             std::vector<int>& stamp) {
    int64_t total = 0;
    for (int r = 0; r < outer.numStencils(); ++r) total += distinctSourcesOfRow(outer, inner, r, stamp);
    std::fill(stamp.begin(), stamp.end(), -1);
    return total;
}

}  // namespace

int64_t estimateComposedEntries(const StencilTable<double>& outer, const StencilTable<double>& inner) {
    if (outer.numSources != inner.numStencils())
        throw Error("estimateComposedEntries: outer table reads " + std::to_string(outer.numSources) +
                    " sources but inner table has " + std::to_string(inner.numStencils()) +
                    " stencils");
    validateTable(outer, "estimateComposedEntries (outer)");
    validateTable(inner, "estimateComposedEntries (inner)");
    std::vector<int> stamp(static_cast<size_t>(inner.numSources), -1);
    return composedEntries(outer, inner, stamp);
}

template <class Real>
int64_t StencilTable<Real>::byteSize() const {
    return static_cast<int64_t>(sizes.size() * sizeof(int) + offsets.size() * sizeof(int64_t) +
                                indices.size() * sizeof(int) + weights.size() * sizeof(Real));
}

template struct StencilTable<float>;
template struct StencilTable<double>;

template <class Real>
StencilTable<Real> convertTable(const StencilTable<double>& table) {
    StencilTable<Real> out;
    out.numSources = table.numSources;
    out.sizes = table.sizes;
    out.offsets = table.offsets;
    out.indices = table.indices;
    out.weights.assign(table.weights.begin(), table.weights.end());
    return out;
}

template StencilTable<float> convertTable<float>(const StencilTable<double>&);
template StencilTable<double> convertTable<double>(const StencilTable<double>&);

StencilTable<double> composeTables(const StencilTable<double>& outer,
                                   const StencilTable<double>& inner) {
    if (outer.numSources != inner.numStencils())
        throw Error("composeTables: outer table reads " + std::to_string(outer.numSources) +
                    " sources but inner table has " + std::to_string(inner.numStencils()) +
                    " stencils");
    validateTable(outer, "composeTables (outer)");
    validateTable(inner, "composeTables (inner)");

    const int rows = outer.numStencils();
    const int n = inner.numSources;
    StencilTable<double> out;
    out.numSources = n;
    out.sizes.resize(static_cast<size_t>(rows));
    out.offsets.resize(static_cast<size_t>(rows));

    // Dense scatter row over inner's sources; `stamp[i] == r` marks i as touched by row r, so
    // neither array needs clearing between rows.
    std::vector<double> acc(static_cast<size_t>(n), 0.0);
    std::vector<int> stamp(static_cast<size_t>(n), -1);
    std::vector<int> touched;

    const int64_t entries = exactComposedEntries(outer, inner, stamp);
    out.indices.reserve(static_cast<size_t>(entries));
    out.weights.reserve(static_cast<size_t>(entries));

    for (int r = 0; r < rows; ++r) {
        touched.clear();
        const int64_t b = outer.offsets[r], e = b + outer.sizes[r];
        for (int64_t k = b; k < e; ++k) {
            const int j = outer.indices[k];
            const double w = outer.weights[k];
            const int64_t ib = inner.offsets[j], ie = ib + inner.sizes[j];
            for (int64_t m = ib; m < ie; ++m) {
                const int i = inner.indices[m];
                const double x = w * inner.weights[m];
                if (stamp[i] != r) {
                    stamp[i] = r;
                    acc[i] = x;
                    touched.push_back(i);
                } else {
                    acc[i] += x;
                }
            }
        }
        // Sorted output: deterministic and cache-friendly for the evaluators.
        std::sort(touched.begin(), touched.end());
        const size_t size = out.indices.size();
        out.offsets[r] = static_cast<int64_t>(size);
        for (int i : touched) {
            if (acc[i] == 0.0) continue;  // exact cancellation
            out.indices.push_back(i);
            out.weights.push_back(acc[i]);
        }
        out.sizes[r] = static_cast<int>(static_cast<int64_t>(out.indices.size()) - out.offsets[r]);
    }
    // Give back a large overshoot of the reservation (many exact cancellations).
    if (out.indices.capacity() > out.indices.size() + out.indices.size() / 4 + 1024) {
        out.indices.shrink_to_fit();
        out.weights.shrink_to_fit();
    }
    return out;
}

StencilTable<double> identityTable(int n) {
    if (n < 0) throw Error("identityTable: negative size " + std::to_string(n));
    StencilTable<double> t;
    t.numSources = n;
    t.sizes.assign(static_cast<size_t>(n), 1);
    t.offsets.resize(static_cast<size_t>(n));
    t.indices.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        t.offsets[i] = i;
        t.indices[i] = i;
    }
    t.weights.assign(static_cast<size_t>(n), 1.0);
    return t;
}

bool isIdentity(const StencilTable<double>& t) {
    if (t.numStencils() != t.numSources) return false;
    for (int i = 0; i < t.numStencils(); ++i)
        if (t.sizes[i] != 1 || t.indices[t.offsets[i]] != i || t.weights[t.offsets[i]] != 1.0) return false;
    return true;
}

std::vector<double> applyTable(const StencilTable<double>& table, const std::vector<double>& points,
                               int stride) {
    if (stride <= 0) throw Error("applyTable: stride " + std::to_string(stride) + " must be > 0");
    const size_t expected = static_cast<size_t>(table.numSources < 0 ? 0 : table.numSources) *
                            static_cast<size_t>(stride);
    if (points.size() != expected)
        throw Error("applyTable: " + std::to_string(points.size()) + " values for " +
                    std::to_string(table.numSources) + " sources of stride " +
                    std::to_string(stride) + " (expected " + std::to_string(expected) + ")");
    validateTable(table, "applyTable");
    const int rows = table.numStencils();
    std::vector<double> out(static_cast<size_t>(rows) * static_cast<size_t>(stride), 0.0);
    for (int r = 0; r < rows; ++r) {
        double* d = &out[static_cast<size_t>(r) * stride];
        const int64_t b = table.offsets[r], e = b + table.sizes[r];
        for (int64_t k = b; k < e; ++k) {
            const double w = table.weights[k];
            const double* s = &points[static_cast<size_t>(table.indices[k]) * stride];
            for (int c = 0; c < stride; ++c) d[c] += w * s[c];
        }
    }
    return out;
}

}  // namespace hnuss::far
