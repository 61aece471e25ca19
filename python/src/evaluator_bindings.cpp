// hnuss._hnuss.StencilTable / LimitTable: far tables built once from CSR arrays, applied to numpy
// buffers by the CPU evaluators (osd::CpuEvaluator, the serial reference, or osd::OmpEvaluator).
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "far/error.h"
#include "far/limit_stencil_table.h"
#include "far/stencil_table.h"
#include "numpy_arrays.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"

namespace hnuss::python {

namespace {

// Rows from CSR arrays, checked: indptr monotone from 0 to nnz, indices in [0, columns).
template <class Table>
void fillRows(Table& t, const Input<int64_t>& indptr, const Input<int>& indices, int64_t columns) {
    const size_t rows = indptr.size() ? indptr.size() - 1 : 0;
    if (indptr.size() == 0 || indptr.data()[0] != 0 || static_cast<size_t>(indptr.data()[rows]) != indices.size())
        throw far::Error("table: indptr must run from 0 to the number of entries (" + std::to_string(indices.size()) + ")");
    if (columns < 0 || columns > INT32_MAX) throw far::Error("table: " + std::to_string(columns) + " columns");
    for (size_t r = 0; r < rows; ++r) {
        const int64_t a = indptr.data()[r], b = indptr.data()[r + 1];
        if (b < a || b - a > INT32_MAX) throw far::Error("table: indptr decreases at row " + std::to_string(r));
        t.offsets.push_back(a);
        t.sizes.push_back(static_cast<int>(b - a));
    }
    for (size_t k = 0; k < indices.size(); ++k)
        if (indices.data()[k] < 0 || indices.data()[k] >= columns)
            throw far::Error("table: column index " + std::to_string(indices.data()[k]) + " at entry " + std::to_string(k) +
                             " outside [0, " + std::to_string(columns) + ")");
    t.indices = toVector(indices);
    t.numSources = static_cast<int>(columns);
}

std::vector<double> weightsOf(const Input<double>& w, size_t entries, const char* name) {
    if (w.size() != entries)
        throw far::Error(std::string("table: ") + name + " has " + std::to_string(w.size()) + " weights for " +
                         std::to_string(entries) + " entries");
    return toVector(w);
}

bool useOmp(const std::string& backend) {
    if (backend == "cpu") return false;
    if (backend == "omp") return true;
    throw nb::value_error(("unknown backend '" + backend + "' (expected cpu or omp)").c_str());
}

// Points as (sources, width) doubles; checks the rows against the table's columns.
int widthOf(const Input<double>& points, int sources) {
    if (points.ndim() != 2) throw far::Error("points must be a 2D array (vertices x coordinates)");
    if (points.shape(0) != static_cast<size_t>(sources))
        throw far::Error("points: " + std::to_string(points.shape(0)) + " rows for the table's " + std::to_string(sources) +
                         " columns");
    if (points.shape(1) < 1 || points.shape(1) > 4096) throw far::Error("points: width must be in [1, 4096]");
    return static_cast<int>(points.shape(1));
}

struct LimitTable {
    far::LimitStencilTable<double> table;
    bool second = false;
};

}  // namespace

void bindEvaluators(nb::module_& m) {
    nb::class_<far::StencilTable<double>>(m, "StencilTable", "A stencil table for the CPU evaluators.")
        .def(
            "__init__",
            [](far::StencilTable<double>* self, const Input<int64_t>& indptr, const Input<int>& indices,
               const Input<double>& data, int64_t columns) {
                far::StencilTable<double> t;
                fillRows(t, indptr, indices, columns);
                t.weights = weightsOf(data, t.indices.size(), "data");
                new (self) far::StencilTable<double>(std::move(t));
            },
            nb::arg("indptr"), nb::arg("indices"), nb::arg("data"), nb::arg("columns"))
        .def(
            "apply",
            [](const far::StencilTable<double>& t, const Input<double>& points, const std::string& backend) {
                const int w = widthOf(points, t.numSources);
                const bool omp = useOmp(backend);
                std::vector<double> out(static_cast<size_t>(t.numStencils()) * w);
                {
                    nb::gil_scoped_release release;
                    const osd::BufferDescriptor d(0, w, w);
                    const int64_t n = static_cast<int64_t>(points.size()), m = static_cast<int64_t>(out.size());
                    if (omp) osd::OmpEvaluator::evalStencils(points.data(), n, d, out.data(), m, d, t);
                    else osd::CpuEvaluator::evalStencils(points.data(), n, d, out.data(), m, d, t);
                }
                return toNumpy(std::move(out), {static_cast<size_t>(t.numStencils()), static_cast<size_t>(w)});
            },
            nb::arg("points"), nb::arg("backend") = "cpu");
    nb::class_<LimitTable>(m, "LimitTable", "A limit stencil table (P, du, dv; second derivatives) for the CPU evaluators.")
        .def(
            "__init__",
            [](LimitTable* self, const Input<int64_t>& indptr, const Input<int>& indices, const Input<double>& p,
               const Input<double>& du, const Input<double>& dv, const Input<double>& duu, const Input<double>& duv,
               const Input<double>& dvv, int64_t columns) {
                LimitTable x;
                fillRows(x.table, indptr, indices, columns);
                const size_t n = x.table.indices.size();
                x.table.weights = weightsOf(p, n, "P");
                x.table.duWeights = weightsOf(du, n, "du");
                x.table.dvWeights = weightsOf(dv, n, "dv");
                x.second = duu.size() || duv.size() || dvv.size();
                if (x.second) {
                    x.table.duuWeights = weightsOf(duu, n, "duu");
                    x.table.duvWeights = weightsOf(duv, n, "duv");
                    x.table.dvvWeights = weightsOf(dvv, n, "dvv");
                }
                new (self) LimitTable(std::move(x));
            },
            nb::arg("indptr"), nb::arg("indices"), nb::arg("P"), nb::arg("du"), nb::arg("dv"), nb::arg("duu"),
            nb::arg("duv"), nb::arg("dvv"), nb::arg("columns"))
        .def(
            "apply",
            [](const LimitTable& x, const Input<double>& points, const std::string& backend) {
                const far::LimitStencilTable<double>& t = x.table;
                const int w = widthOf(points, t.numSources);
                const bool omp = useOmp(backend);
                const size_t rows = static_cast<size_t>(t.numStencils()), size = rows * w;
                std::vector<std::vector<double>> out(x.second ? 6 : 3, std::vector<double>(size));
                {
                    nb::gil_scoped_release release;
                    const osd::BufferDescriptor d(0, w, w);
                    const int64_t n = static_cast<int64_t>(points.size()), m = static_cast<int64_t>(size);
                    auto first = [&](auto evaluator) {
                        evaluator.evalLimitStencils(points.data(), n, d, out[0].data(), m, d, out[1].data(), m, d,
                                                    out[2].data(), m, d, t);
                        if (x.second)
                            evaluator.evalLimitSecondDerivatives(points.data(), n, d, out[3].data(), m, d, out[4].data(), m,
                                                                 d, out[5].data(), m, d, t);
                    };
                    if (omp) first(osd::OmpEvaluator{});
                    else first(osd::CpuEvaluator{});
                }
                nb::list result;
                for (auto& o : out) result.append(toNumpy(std::move(o), {rows, static_cast<size_t>(w)}));
                return nb::tuple(result);
            },
            nb::arg("points"), nb::arg("backend") = "cpu");
}

}  // namespace hnuss::python
