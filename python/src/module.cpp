// hnuss._hnuss: the module, its exception type and the scheme options (bindings.h).
#include <nanobind/nanobind.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "far/error.h"

namespace hnuss::python {

namespace {

template <class E>
E byName(const std::string& what, const std::string& name, const std::vector<std::pair<const char*, E>>& values) {
    std::string known;
    for (const auto& [n, e] : values) {
        if (name == n) return e;
        known += (known.empty() ? "" : ", ") + std::string(n);
    }
    throw nb::value_error(("unknown " + what + " '" + name + "' (expected one of " + known + ")").c_str());
}

}  // namespace

far::RefineOptions refineOptions(const std::string& firstLevel, const std::string& alpha, const std::string& boundary,
                                 const std::string& faceVarying, double memoryBudgetGib, long long maxVertices) {
    using F = far::FaceVaryingInterpolation;
    using B = far::BoundaryInterpolation;
    far::RefineOptions o;
    o.firstLevelRule = byName<far::FirstLevelRule>(
        "first_level", firstLevel, {{"section42", far::FirstLevelRule::Section42}, {"section3", far::FirstLevelRule::Section3}});
    o.alpha = byName<far::AlphaVariant>("alpha", alpha,
                                        {{"corrected", far::AlphaVariant::Corrected}, {"printed", far::AlphaVariant::Printed}});
    o.boundaryInterpolation = byName<B>("boundary", boundary,
                                        {{"edge-and-corner", B::EdgeAndCorner}, {"edge-only", B::EdgeOnly}, {"none", B::None}});
    o.faceVarying = byName<F>("face_varying", faceVarying,
                              {{"all", F::LinearAll},
                               {"none", F::LinearNone},
                               {"corners-only", F::LinearCornersOnly},
                               {"corners-plus1", F::LinearCornersPlus1},
                               {"corners-plus2", F::LinearCornersPlus2},
                               {"boundaries", F::LinearBoundaries}});
    if (!(memoryBudgetGib > 0.0) || memoryBudgetGib > 1e6)
        throw nb::value_error(("memory_budget_gib must be in (0, 1e6], got " + std::to_string(memoryBudgetGib)).c_str());
    o.memoryBudgetBytes = static_cast<int64_t>(memoryBudgetGib * double(int64_t(1) << 30));
    if (maxVertices < 1) throw nb::value_error("max_vertices must be positive");
    o.maxVertices = maxVertices;
    return o;
}

}  // namespace hnuss::python

NB_MODULE(_hnuss, m) {
    m.doc() = "hnuss's C++ core (far): meshes, refinement, stencil tables, limit stencils. Use the hnuss package.";
    // hnuss's one-line messages (file:line, vertex, edge, face) as hnuss.Error.
    nanobind::exception<hnuss::far::Error>(m, "Error", PyExc_ValueError);
    hnuss::python::bindMesh(m);
    hnuss::python::bindRefiner(m);
    hnuss::python::bindLimit(m);
    hnuss::python::bindEvaluators(m);
    hnuss::python::bindFaceVarying(m);
}
