#pragma once
// far's CSR stencil tables as numpy arrays (indptr int64, indices int32, data float64): the
// Python layer makes scipy.sparse.csr_matrix of them (rows: stencils, columns: sources).
#include <nanobind/nanobind.h>

#include <utility>
#include <vector>

#include "far/limit_stencil_table.h"
#include "far/stencil_table.h"
#include "numpy_arrays.h"

namespace hnuss::python {

inline Array<int64_t> indptrOf(const far::StencilTable<double>& t) {
    std::vector<int64_t> p(t.offsets.size() + 1, 0);
    for (size_t r = 0; r < t.offsets.size(); ++r) p[r + 1] = t.offsets[r] + t.sizes[r];
    const size_t n = p.size();
    return toNumpy(std::move(p), {n});
}

// (indptr, indices, data, (rows, columns)); takes the table's arrays, leaving it empty.
inline nb::tuple csrOf(far::StencilTable<double>&& t) {
    Array<int64_t> indptr = indptrOf(t);
    const size_t nnz = t.indices.size(), rows = t.offsets.size();
    const int cols = t.numSources;
    return nb::make_tuple(indptr, toNumpy(std::move(t.indices), {nnz}), toNumpy(std::move(t.weights), {nnz}),
                          nb::make_tuple(rows, cols));
}

// A limit table as a dict: indptr, indices, shape and one weight array per quantity (P, du, dv;
// duu, duv, dvv with `second`); takes the table's arrays.
inline nb::dict limitTableDict(far::LimitStencilTable<double>&& t, bool second) {
    nb::dict out;
    const size_t nnz = t.indices.size();
    out["indptr"] = indptrOf(t);
    out["shape"] = nb::make_tuple(t.offsets.size(), t.numSources);
    out["du"] = toNumpy(std::move(t.duWeights), {nnz});
    out["dv"] = toNumpy(std::move(t.dvWeights), {nnz});
    if (second) {
        out["duu"] = toNumpy(std::move(t.duuWeights), {nnz});
        out["duv"] = toNumpy(std::move(t.duvWeights), {nnz});
        out["dvv"] = toNumpy(std::move(t.dvvWeights), {nnz});
    }
    out["P"] = toNumpy(std::move(t.weights), {nnz});
    out["indices"] = toNumpy(std::move(t.indices), {nnz});
    return out;
}

}  // namespace hnuss::python
