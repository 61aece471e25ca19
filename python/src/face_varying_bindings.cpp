// hnuss._hnuss.FaceVaryingRefiner (far::FaceVaryingRefiner): a face-varying channel (texture
// coordinates with seams) refined on its own topology, its tables and its limit stencils.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "csr.h"
#include "far/error.h"
#include "far/face_varying.h"
#include "far/refiner.h"

namespace hnuss::python {

void bindFaceVarying(nb::module_& m) {
    nb::class_<far::FaceVaryingRefiner>(m, "FaceVaryingRefiner", "A face-varying channel (far::FaceVaryingRefiner).")
        .def(
            "__init__",
            [](far::FaceVaryingRefiner* self, const far::Mesh& mesh, const Input<int>& valueIndices, int numValues,
               const std::string& name, const std::string& faceVarying, const std::string& firstLevel,
               const std::string& alpha, const std::string& boundary, double memoryBudgetGib, long long maxVertices) {
                far::FaceVaryingChannel c;
                c.name = name;
                c.numValues = numValues;
                c.valueIndices = toVector(valueIndices);
                new (self) far::FaceVaryingRefiner(
                    mesh, c, refineOptions(firstLevel, alpha, boundary, faceVarying, memoryBudgetGib, maxVertices));
            },
            nb::arg("mesh"), nb::arg("value_indices"), nb::arg("num_values"), nb::arg("name"), nb::arg("face_varying"),
            nb::arg("first_level"), nb::arg("alpha"), nb::arg("boundary"), nb::arg("memory_budget_gib"),
            nb::arg("max_vertices"))
        .def_prop_ro("num_values", &far::FaceVaryingRefiner::numValues)
        .def_prop_ro("num_seam_edges", &far::FaceVaryingRefiner::numSeamEdges)
        .def_prop_ro("num_channel_vertices", &far::FaceVaryingRefiner::numChannelVertices)
        .def_prop_ro("seam_edges",
                     [](const far::FaceVaryingRefiner& r) {
                         std::vector<int> seams;
                         const std::vector<char>& s = r.seamEdges();
                         for (size_t e = 0; e < s.size(); ++e)
                             if (s[e]) seams.push_back(static_cast<int>(e));
                         const size_t n = seams.size();
                         return toNumpy(std::move(seams), {n});
                     },
                     nb::rv_policy::move)
        .def("refine_to", &far::FaceVaryingRefiner::refineTo, nb::arg("level"), nb::call_guard<nb::gil_scoped_release>())
        .def("mesh", &far::FaceVaryingRefiner::mesh, nb::arg("level"), nb::rv_policy::reference_internal)
        .def(
            "level_table", [](const far::FaceVaryingRefiner& r, int level) { return csrOf(r.levelTable(level)); },
            nb::arg("level"))
        .def(
            "factorized_table", [](const far::FaceVaryingRefiner& r, int level) { return csrOf(r.factorizedTable(level)); },
            nb::arg("level"))
        .def(
            "limit_stencils",
            [](far::FaceVaryingRefiner& r, const Input<int>& faces, const Input<double>& u, const Input<double>& v,
               bool second) {
                if (faces.size() != u.size() || faces.size() != v.size())
                    throw far::Error("faces, u and v differ in length (" + std::to_string(faces.size()) + ", " +
                                     std::to_string(u.size()) + ", " + std::to_string(v.size()) + ")");
                std::vector<far::LimitLocation> at(faces.size());
                for (size_t i = 0; i < at.size(); ++i) at[i] = {faces.data()[i], u.data()[i], v.data()[i]};
                far::LimitStencilTable<double> t;
                {
                    nb::gil_scoped_release release;
                    t = r.limitStencils(at, second);
                }
                return limitTableDict(std::move(t), second);
            },
            nb::arg("faces"), nb::arg("u"), nb::arg("v"), nb::arg("second_derivatives") = false);
    m.def(
        "channel_corners",
        [](const far::Refiner& mesh, const far::FaceVaryingRefiner& channel, int level) {
            std::vector<int> c = far::channelCorners(mesh, channel, level);
            const size_t n = c.size();
            return toNumpy(std::move(c), {n});
        },
        nb::arg("refiner"), nb::arg("channel"), nb::arg("level"));
}

}  // namespace hnuss::python
