#pragma once
// The extension module hnuss._hnuss (nanobind): far's meshes, refinement, stencil tables and limit
// stencils over numpy arrays. The Python package (python/hnuss/__init__.py) turns the raw CSR
// arrays returned here into scipy.sparse matrices and documents the public API.
#include <nanobind/nanobind.h>

#include <string>

#include "far/refine_options.h"

namespace hnuss::python {

namespace nb = nanobind;

// RefineOptions from the keyword names the Python API uses (first_level, alpha, boundary,
// face_varying: hnuss's command-line names; memory_budget_gib; max_vertices). Raises ValueError
// naming an unknown value and listing the known ones.
far::RefineOptions refineOptions(const std::string& firstLevel, const std::string& alpha, const std::string& boundary,
                                 const std::string& faceVarying, double memoryBudgetGib, long long maxVertices);

void bindMesh(nb::module_& m);
void bindRefiner(nb::module_& m);
void bindLimit(nb::module_& m);
void bindEvaluators(nb::module_& m);
void bindFaceVarying(nb::module_& m);

}  // namespace hnuss::python
