// hnuss._hnuss.Refiner: uniform refinement, per-level and factorized stencil tables, refined points.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "csr.h"
#include "far/error.h"
#include "far/refiner.h"

namespace hnuss::python {

void bindRefiner(nb::module_& m) {
    nb::class_<far::Refiner>(m, "Refiner", "Uniform refinement of a control mesh (far::Refiner).")
        .def(
            "__init__",
            [](far::Refiner* self, const far::Mesh& mesh, const std::string& firstLevel, const std::string& alpha,
               const std::string& boundary, double memoryBudgetGib, long long maxVertices) {
                new (self) far::Refiner(mesh, refineOptions(firstLevel, alpha, boundary, "all", memoryBudgetGib, maxVertices));
            },
            nb::arg("mesh"), nb::arg("first_level") = "section42", nb::arg("alpha") = "corrected",
            nb::arg("boundary") = "edge-and-corner", nb::arg("memory_budget_gib") = 8.0, nb::arg("max_vertices") = 50'000'000)
        // Refinement can take seconds to minutes: other Python threads run meanwhile.
        .def("refine_to", &far::Refiner::refineTo, nb::arg("level"), nb::call_guard<nb::gil_scoped_release>())
        .def_prop_ro("max_level", &far::Refiner::maxLevel)
        .def("mesh", &far::Refiner::mesh, nb::arg("level"), nb::rv_policy::reference_internal)
        .def(
            "level_table",
            [](const far::Refiner& r, int level) {
                far::StencilTable<double> t = r.levelTable(level);
                return csrOf(std::move(t));
            },
            nb::arg("level"))
        .def(
            "factorized_table",
            [](const far::Refiner& r, int level) {
                far::StencilTable<double> t;
                {
                    nb::gil_scoped_release release;
                    t = r.factorizedTable(level);
                }
                return csrOf(std::move(t));
            },
            nb::arg("level"))
        .def(
            "origins",
            [](const far::Refiner& r, int level) {
                const std::vector<far::ChildOrigin>& o = r.origins(level);
                std::vector<int8_t> kind(o.size());
                std::vector<int> index(o.size());
                for (size_t i = 0; i < o.size(); ++i) kind[i] = static_cast<int8_t>(o[i].kind), index[i] = o[i].index;
                return nb::make_tuple(toNumpy(std::move(kind), {o.size()}), toNumpy(std::move(index), {o.size()}));
            },
            nb::arg("level"))
        .def_prop_ro("hybrid_base_level", &far::Refiner::hybridBaseLevel)
        .def_prop_ro("hybrid_parents",
                     [](far::Refiner& r) {
                         r.refineHybrid();
                         std::vector<int> p = r.hybridParents();
                         const size_t n = p.size();
                         return toNumpy(std::move(p), {n});
                     },
                     nb::rv_policy::move)
        .def(
            "refine_points",
            [](const far::Refiner& r, int level, const Input<double>& points) {
                if (points.ndim() != 2) throw far::Error("points must be a 2D array (vertices x coordinates)");
                const int stride = static_cast<int>(points.shape(1));
                if (points.shape(0) != static_cast<size_t>(r.mesh(0).numVertices()))
                    throw far::Error("points: " + std::to_string(points.shape(0)) + " rows for the mesh's " +
                                     std::to_string(r.mesh(0).numVertices()) + " vertices");
                std::vector<double> out = far::refinePoints(r, level, toVector(points), stride);
                const size_t rows = out.size() / static_cast<size_t>(stride);
                return toNumpy(std::move(out), {rows, static_cast<size_t>(stride)});
            },
            nb::arg("level"), nb::arg("points"));
}

}  // namespace hnuss::python
