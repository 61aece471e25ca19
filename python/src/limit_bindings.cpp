// hnuss._hnuss.LimitStencilFactory (limit stencils at (face, u, v)) and limit_elements.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "csr.h"
#include "far/error.h"
#include "far/limit_elements.h"
#include "far/limit_stencil_factory.h"

namespace hnuss::python {

void bindLimit(nb::module_& m) {
    nb::class_<far::LimitStencilFactory>(m, "LimitStencilFactory", "Limit stencils of a control mesh (far::LimitStencilFactory).")
        .def(
            "__init__",
            [](far::LimitStencilFactory* self, const far::Mesh& mesh, const std::string& firstLevel, const std::string& alpha,
               const std::string& boundary, double memoryBudgetGib, long long maxVertices) {
                new (self) far::LimitStencilFactory(
                    mesh, refineOptions(firstLevel, alpha, boundary, "all", memoryBudgetGib, maxVertices));
            },
            nb::arg("mesh"), nb::arg("first_level") = "section42", nb::arg("alpha") = "corrected",
            nb::arg("boundary") = "edge-and-corner", nb::arg("memory_budget_gib") = 8.0, nb::arg("max_vertices") = 50'000'000)
        .def_prop_ro("num_faces", &far::LimitStencilFactory::numFaces)
        .def(
            "create",
            [](far::LimitStencilFactory& f, const Input<int>& faces, const Input<double>& u, const Input<double>& v,
               bool second, int sourceLevel) {
                if (faces.size() != u.size() || faces.size() != v.size())
                    throw far::Error("faces, u and v differ in length (" + std::to_string(faces.size()) + ", " +
                                     std::to_string(u.size()) + ", " + std::to_string(v.size()) + ")");
                std::vector<far::LimitLocation> at(faces.size());
                for (size_t i = 0; i < at.size(); ++i) at[i] = {faces.data()[i], u.data()[i], v.data()[i]};
                far::LimitOptions o;
                o.secondDerivatives = second;
                o.sourceLevel = sourceLevel;
                far::LimitStencilTable<double> t;
                {
                    nb::gil_scoped_release release;
                    t = f.create(at, o);
                }
                return limitTableDict(std::move(t), second);
            },
            nb::arg("faces"), nb::arg("u"), nb::arg("v"), nb::arg("second_derivatives") = false, nb::arg("source_level") = 0);
    m.def(
        "limit_elements",
        [](const far::Mesh& mesh, int level, const std::string& boundary) {
            const far::RefineOptions o = refineOptions("section42", "corrected", boundary, "all", 8.0, 50'000'000);
            std::vector<far::LimitElement> e = far::limitElements(mesh, level, o.boundaryInterpolation);
            std::vector<int> face, ep, fine;
            std::vector<double> u0, v0, size;
            for (const far::LimitElement& x : e) {
                face.push_back(x.face), u0.push_back(x.u0), v0.push_back(x.v0), size.push_back(x.size);
                ep.push_back(x.epCorners), fine.push_back(x.fineChildren);
            }
            const size_t n = e.size();
            nb::dict out;
            out["face"] = toNumpy(std::move(face), {n});
            out["u0"] = toNumpy(std::move(u0), {n});
            out["v0"] = toNumpy(std::move(v0), {n});
            out["size"] = toNumpy(std::move(size), {n});
            out["ep_corners"] = toNumpy(std::move(ep), {n});
            out["fine_children"] = toNumpy(std::move(fine), {n});
            return out;
        },
        nb::arg("mesh"), nb::arg("level"), nb::arg("boundary") = "edge-and-corner");
}

}  // namespace hnuss::python
