#pragma once
// Sparse stencil tables in CSR form (sizes, offsets, indices, weights), the layout that uploads to
// a device unchanged. Row r says: destination vertex r = sum_k weights[offsets[r]+k] *
// source[indices[offsets[r]+k]], k < sizes[r]. Offsets are 64-bit so that tables with more than
// 2^31 weights stay addressable; vertex indices are 32-bit (a level has < 2^31 vertices).
#include <cstdint>
#include <vector>

namespace hnuss::far {

template <class Real>
struct StencilTable {
    int numSources = 0;              // vertices the indices refer to
    std::vector<int> sizes;          // one per stencil (destination vertex)
    std::vector<int64_t> offsets;    // one per stencil, offsets[r] = sum of sizes before r
    std::vector<int> indices;        // sources
    std::vector<Real> weights;

    int numStencils() const { return static_cast<int>(sizes.size()); }
    int64_t numWeights() const { return static_cast<int64_t>(weights.size()); }
    // Bytes of sizes + offsets + indices + weights.
    int64_t byteSize() const;
};

// A table of doubles (the exact one the rules produce) converted to Real.
template <class Real>
StencilTable<Real> convertTable(const StencilTable<double>& table);

// Composition: result = outer ∘ inner (rows of outer over inner's sources). Entries with equal
// source index are merged; exact zeros are dropped. Throws Error if sizes mismatch.
StencilTable<double> composeTables(const StencilTable<double>& outer,
                                   const StencilTable<double>& inner);

// Estimated number of entries of composeTables(outer, inner), from a symbolic pass over up to
// 512 evenly spaced rows (exact for smaller tables, sampled with a 1/16 margin otherwise): the
// memory check before a factorized table is composed.
int64_t estimateComposedEntries(const StencilTable<double>& outer, const StencilTable<double>& inner);

// Identity over n vertices (each stencil one weight 1).
StencilTable<double> identityTable(int n);
// True if stencil i is exactly vertex i with weight 1 for every i (composing with it is a copy).
bool isIdentity(const StencilTable<double>& t);

// Applies a table to interleaved points with `stride` doubles per vertex (reference, used by
// refinement and tests; the evaluators of osd_kernels are the product path).
std::vector<double> applyTable(const StencilTable<double>& table, const std::vector<double>& points,
                               int stride);

}  // namespace hnuss::far
