// hnuss._hnuss.Mesh (far::Mesh: topology and knot intervals) and read_obj.
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "numpy_arrays.h"

namespace hnuss::python {

namespace {

far::Mesh meshFromArrays(int numVertices, const Input<int>& counts, const Input<int>& indices, const Input<int>& intervalEdges,
                         const Input<double>& intervalValues, const Input<int>& cornerVertices,
                         const Input<double>& cornerSharpness, const Input<int>& creaseEdges,
                         const Input<double>& creaseSharpness, const Input<int>& holes) {
    if (intervalEdges.size() != 2 * intervalValues.size())
        throw far::Error("intervals: " + std::to_string(intervalEdges.size() / 2) + " edges for " +
                         std::to_string(intervalValues.size()) + " values");
    if (cornerVertices.size() != cornerSharpness.size())
        throw far::Error("corners: " + std::to_string(cornerVertices.size()) + " vertices for " +
                         std::to_string(cornerSharpness.size()) + " sharpness values");
    if (creaseEdges.size() != 2 * creaseSharpness.size())
        throw far::Error("creases: " + std::to_string(creaseEdges.size() / 2) + " edges for " +
                         std::to_string(creaseSharpness.size()) + " sharpness values");
    far::TopologyDescriptor d;
    d.numVertices = numVertices;
    d.faceVertexCounts = toVector(counts);
    d.faceVertexIndices = toVector(indices);
    for (size_t i = 0; i < intervalValues.size(); ++i)
        d.intervals.push_back({intervalEdges.data()[2 * i], intervalEdges.data()[2 * i + 1], intervalValues.data()[i], 0});
    for (size_t i = 0; i < cornerSharpness.size(); ++i)
        d.corners.push_back({cornerVertices.data()[i], cornerSharpness.data()[i], 0});
    for (size_t i = 0; i < creaseSharpness.size(); ++i)
        d.creases.push_back({creaseEdges.data()[2 * i], creaseEdges.data()[2 * i + 1], creaseSharpness.data()[i], 0});
    d.holeFaces = toVector(holes);
    return far::Mesh::fromDescriptor(d);
}

}  // namespace

void bindMesh(nb::module_& m) {
    nb::class_<far::Mesh>(m, "Mesh", "A control mesh's topology and knot intervals (far::Mesh).")
        .def_prop_ro("num_vertices", &far::Mesh::numVertices)
        .def_prop_ro("num_faces", &far::Mesh::numFaces)
        .def_prop_ro("num_edges", &far::Mesh::numEdges)
        .def_prop_ro("face_counts",
                     [](const far::Mesh& x) {
                         std::vector<int> c(x.numFaces());
                         for (int f = 0; f < x.numFaces(); ++f) c[f] = x.faceSize(f);
                         return toNumpy(std::move(c), {static_cast<size_t>(x.numFaces())});
                     },
                     nb::rv_policy::move)
        .def_prop_ro("face_indices",
                     [](const far::Mesh& x) {
                         std::vector<int> c;
                         for (int f = 0; f < x.numFaces(); ++f)
                             for (int k = 0; k < x.faceSize(f); ++k) c.push_back(x.faceVertex(f, k));
                         const size_t n = c.size();
                         return toNumpy(std::move(c), {n});
                     },
                     nb::rv_policy::move)
        .def_prop_ro("edges",
                     [](const far::Mesh& x) {
                         std::vector<int> c;
                         for (int e = 0; e < x.numEdges(); ++e)
                             for (int v : x.edgeVertices(e)) c.push_back(v);
                         return toNumpy(std::move(c), {static_cast<size_t>(x.numEdges()), 2});
                     },
                     nb::rv_policy::move)
        .def_prop_ro("edge_intervals",
                     [](const far::Mesh& x) {
                         std::vector<double> c(x.edgeIntervals());
                         return toNumpy(std::move(c), {static_cast<size_t>(x.numEdges())});
                     },
                     nb::rv_policy::move)
        .def("is_boundary_vertex", &far::Mesh::isBoundaryVertex, nb::arg("vertex"))
        .def("valence", &far::Mesh::valence, nb::arg("vertex"));
    m.def("mesh_from_arrays", &meshFromArrays, nb::arg("num_vertices"), nb::arg("face_counts"), nb::arg("face_indices"),
          nb::arg("interval_edges"), nb::arg("interval_values"), nb::arg("corner_vertices"), nb::arg("corner_sharpness"),
          nb::arg("crease_edges"), nb::arg("crease_sharpness"), nb::arg("holes"));
    m.def(
        "read_obj",
        [](const std::string& path) {
            far::ObjData obj = far::readObj(path);
            far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
            const size_t n = obj.positions.size() / 3;
            nb::dict out;
            out["positions"] = toNumpy(std::move(obj.positions), {n, 3});
            if (!obj.weights.empty()) out["weights"] = toNumpy(std::move(obj.weights), {n});
            if (!obj.topology.faceVarying.empty()) {
                std::vector<int> idx = obj.topology.faceVarying[0].valueIndices;
                const size_t corners = idx.size(), values = obj.uvs.size() / 2;
                out["uvs"] = toNumpy(std::move(obj.uvs), {values, 2});
                out["uv_indices"] = toNumpy(std::move(idx), {corners});
            }
            if (obj.boundaryInterpolation) out["boundary"] = std::string(far::boundaryInterpolationName(*obj.boundaryInterpolation));
            if (obj.faceVarying) out["face_varying"] = std::string(far::faceVaryingInterpolationName(*obj.faceVarying));
            out["warnings"] = obj.warnings;
            out["mesh"] = std::move(mesh);
            return out;
        },
        nb::arg("path"), "Reads an OBJ with hnuss's tags: a dict with mesh, positions and what the file has.");
}

}  // namespace hnuss::python
