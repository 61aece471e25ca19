#include "fuzz_targets.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/face_varying.h"
#include "far/fold_guard.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "osd_kernels/cpu_evaluator.h"

namespace hnuss::fuzz {

namespace {

// Caps of the pipeline target: small meshes and valences keep one input in milliseconds (the
// dense EP algebra grows like valence^3; larger meshes only repeat the same rules).
constexpr int kMaxVertices = 256;
constexpr int kMaxFaces = 128;
constexpr int kMaxValence = 12;
constexpr int kMaxLimitFaces = 8;

[[noreturn]] void fail(const std::string& what) { throw OracleFailure(what); }

far::ObjData parse(const uint8_t* data, size_t size, const char* name) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    return far::parseObj(in, name);
}

// Every weight finite, and the weights of each row sum to `sum` (1 for positions: affine
// invariance; 0 for derivatives) up to rounding relative to the row's absolute sum.
template <class Table>
void checkRows(const Table& t, const std::vector<double>& weights, double sum, const std::string& what) {
    for (int r = 0; r < t.numStencils(); ++r) {
        double s = 0, a = 0;
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k) {
            const double w = weights[static_cast<size_t>(k)];
            if (!std::isfinite(w)) fail(what + ": stencil " + std::to_string(r) + " has a non-finite weight");
            s += w;
            a += std::abs(w);
        }
        if (!(std::abs(s - sum) <= 1e-9 * std::max(1.0, a)))
            fail(what + ": weights of stencil " + std::to_string(r) + " sum to " + std::to_string(s) +
                 " (expected " + std::to_string(sum) + ")");
    }
}

// Largest sum of |weights| over the rows of t (with one of its weight arrays).
double maxRowAbsSum(const far::StencilTable<double>& t, const std::vector<double>& weights) {
    double m = 0;
    for (int r = 0; r < t.numStencils(); ++r) {
        double a = 0;
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k) a += std::abs(weights[k]);
        m = std::max(m, a);
    }
    return m;
}
double maxRowAbsSum(const far::StencilTable<double>& t) { return maxRowAbsSum(t, t.weights); }

double maxAbs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

void expectClose(const std::vector<double>& got, const std::vector<double>& want, double tol,
                 const std::string& what) {
    if (got.size() != want.size()) fail(what + ": size " + std::to_string(got.size()));
    for (size_t i = 0; i < got.size(); ++i)
        if (!(std::abs(got[i] - want[i]) <= tol))
            fail(what + ": value " + std::to_string(i) + " is " + std::to_string(got[i]) + ", reference " +
                 std::to_string(want[i]));
}

}  // namespace

bool runObjReader(const uint8_t* data, size_t size) {
    if (size > kMaxReaderInputBytes) return false;
    far::ObjData obj;
    far::Mesh mesh;
    try {
        obj = parse(data, size, "fuzz.obj");
        mesh = far::Mesh::fromDescriptor(obj.topology);
    } catch (const far::Error&) {
        return false;  // refused with a message: expected
    }
    // Accepted: writeObj must write what reloads as the same mesh.
    std::ostringstream out;
    try {
        far::writeObj(out, mesh, obj.positions, obj.weights.empty() ? nullptr : &obj.weights);
    } catch (const far::Error& e) {
        fail(std::string("writeObj refused an accepted mesh: ") + e.what());
    }
    const std::string text = out.str();
    far::ObjData again;
    far::Mesh reloaded;
    try {
        again = parse(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "rewritten.obj");
        reloaded = far::Mesh::fromDescriptor(again.topology);
    } catch (const far::Error& e) {
        fail(std::string("the written mesh does not reload: ") + e.what());
    }
    const auto& a = obj.topology;
    const auto& b = again.topology;
    if (a.numVertices != b.numVertices || a.faceVertexCounts != b.faceVertexCounts ||
        a.faceVertexIndices != b.faceVertexIndices)
        fail("the reloaded mesh has other faces");
    if (obj.positions != again.positions) fail("the reloaded mesh has other positions");
    if (obj.weights != again.weights) fail("the reloaded mesh has other weights");
    if (reloaded.numEdges() != mesh.numEdges()) fail("the reloaded mesh has other edges");
    for (int e = 0; e < mesh.numEdges(); ++e)
        if (reloaded.edgeInterval(e) != mesh.edgeInterval(e))
            fail("edge " + std::to_string(e) + " reloads with interval " +
                 std::to_string(reloaded.edgeInterval(e)) + " instead of " +
                 std::to_string(mesh.edgeInterval(e)));
    return true;
}

bool runPipeline(const uint8_t* data, size_t size) {
    if (size > kMaxPipelineInputBytes) return false;
    try {
        far::ObjData obj = parse(data, size, "fuzz.obj");
        if (obj.topology.numVertices > kMaxVertices ||
            obj.topology.faceVertexCounts.size() > static_cast<size_t>(kMaxFaces))
            return false;
        far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);

        // Scheme options from the input's size, so that mutations reach every combination.
        far::RefineOptions options;
        options.firstLevelRule = (size & 1) ? far::FirstLevelRule::Section3 : far::FirstLevelRule::Section42;
        options.alpha = (size & 2) ? far::AlphaVariant::Printed : far::AlphaVariant::Corrected;
        options.maxValence = kMaxValence;
        options.maxVertices = 200000;
        options.memoryBudgetBytes = int64_t(256) << 20;
        if (obj.boundaryInterpolation) options.boundaryInterpolation = *obj.boundaryInterpolation;

        // Control points: xyz, or homogeneous (w x, w y, w z, w) for rational meshes.
        const int stride = obj.weights.empty() ? 3 : 4;
        const int nv = obj.topology.numVertices;
        std::vector<double> points(static_cast<size_t>(nv) * stride);
        for (int v = 0; v < nv; ++v) {
            const double w = obj.weights.empty() ? 1.0 : obj.weights[v];
            for (int c = 0; c < 3; ++c) points[size_t(v) * stride + c] = w * obj.positions[size_t(v) * 3 + c];
            if (stride == 4) points[size_t(v) * 4 + 3] = w;
        }
        // The fold guard on these points (section42): its blends must be EPs with weights in [0, 1],
        // which the refiner below validates again, and the whole pipeline then runs with them.
        if (options.firstLevelRule == far::FirstLevelRule::Section42) {
            const far::FoldGuardResult guard = far::guardFirstLevel(mesh, points, stride, options);
            for (const far::FirstLevelBlend& b : guard.blends)
                if (!(b.weight >= 0.0 && b.weight < 1.0))
                    fail("fold guard: weight " + std::to_string(b.weight) + " for vertex " + std::to_string(b.vertex));
            if (guard.blends.empty() && guard.foldedAfter != guard.foldedBefore)
                fail("fold guard: the folds changed without a blend");
            options.firstLevelBlends = guard.blends;
        }

        far::Refiner refiner(mesh, options);
        refiner.refineTo(2);
        for (int k = 1; k <= 2; ++k) {
            const auto& t = refiner.levelTable(k);
            checkRows(t, t.weights, 1.0, "level " + std::to_string(k) + " table");
        }
        const far::StencilTable<double> table = refiner.factorizedTable(2);
        checkRows(table, table.weights, 1.0, "factorized table");

        const std::vector<double> reference = far::refinePoints(refiner, 2, points, stride);
        std::vector<double> evaluated(static_cast<size_t>(table.numStencils()) * stride);
        const osd::BufferDescriptor desc(0, stride, stride);
        osd::CpuEvaluator::evalStencils(points.data(), static_cast<int64_t>(points.size()), desc,
                                        evaluated.data(), static_cast<int64_t>(evaluated.size()), desc,
                                        table);
        // The product of the level tables against applying them one after the other: rounding
        // differs, bounded by the rows' absolute sums.
        const double tol = 1e-12 * (1.0 + maxAbs(points)) * (1.0 + maxRowAbsSum(refiner.levelTable(1))) *
                           (1.0 + maxRowAbsSum(refiner.levelTable(2))) * 64.0;
        expectClose(evaluated, reference, tol, "factorized table on CpuEvaluator");

        // Limit stencils at a few locations of the first faces, corners and edges included.
        far::LimitStencilFactory factory(mesh, options);
        std::vector<far::LimitLocation> locations;
        const double uv[][2] = {{0, 0}, {1, 0.5}, {0.3, 0.7}, {1, 1}};
        for (int f = 0; f < std::min(factory.numFaces(), kMaxLimitFaces); ++f)
            if (!factory.isHole(f))  // holes and faces without area are no locations
                for (const auto& p : uv) locations.push_back({f, p[0], p[1]});
        far::LimitOptions limitOptions;
        limitOptions.secondDerivatives = (size & 4) != 0;
        const far::LimitStencilTable<double> limit = factory.create(locations, limitOptions);
        if (limit.numStencils() != static_cast<int>(locations.size()))
            fail("limit table has " + std::to_string(limit.numStencils()) + " stencils for " +
                 std::to_string(locations.size()) + " locations");
        checkRows(limit, limit.weights, 1.0, "limit table");
        checkRows(limit, limit.duWeights, 0.0, "limit table du");
        checkRows(limit, limit.dvWeights, 0.0, "limit table dv");
        if (limitOptions.secondDerivatives) {
            checkRows(limit, limit.duuWeights, 0.0, "limit table duu");
            checkRows(limit, limit.duvWeights, 0.0, "limit table duv");
            checkRows(limit, limit.dvvWeights, 0.0, "limit table dvv");
        }
        const far::LimitPoints want = far::applyLimitTable(limit, points, stride);
        const size_t n = static_cast<size_t>(limit.numStencils()) * stride;
        std::vector<double> pos(n), du(n), dv(n);
        osd::CpuEvaluator::evalLimitStencils(points.data(), static_cast<int64_t>(points.size()), desc,
                                             pos.data(), int64_t(n), desc, du.data(), int64_t(n), desc,
                                             dv.data(), int64_t(n), desc, limit);
        double rowAbs = 0;
        for (const auto* w : {&limit.weights, &limit.duWeights, &limit.dvWeights})
            rowAbs = std::max(rowAbs, maxRowAbsSum(limit, *w));
        const double limitTol = 1e-12 * (1.0 + maxAbs(points)) * (1.0 + rowAbs) * 64.0;
        expectClose(pos, want.position, limitTol, "limit positions on CpuEvaluator");
        expectClose(du, want.du, limitTol, "limit du on CpuEvaluator");
        expectClose(dv, want.dv, limitTol, "limit dv on CpuEvaluator");

        // Texture coordinates (far/face_varying.h), with an option from the input's size: level 2
        // and its corners on the channel's vertices, and the limit at the same locations; every
        // row an affine combination (bilinear: a convex one) of the file's values.
        if (!obj.topology.faceVarying.empty()) {
            using F = far::FaceVaryingInterpolation;
            const F modes[] = {F::LinearAll,          F::LinearNone,          F::LinearCornersOnly,
                               F::LinearCornersPlus1, F::LinearCornersPlus2, F::LinearBoundaries};
            options.faceVarying = modes[(size >> 3) % 6];
            options.firstLevelBlends.clear();
            far::FaceVaryingRefiner uv(mesh, obj.topology.faceVarying[0], options);
            uv.refineTo(2);
            const far::StencilTable<double> values = uv.factorizedTable(2);
            checkRows(values, values.weights, 1.0, "face-varying level 2");
            if (values.numSources != obj.topology.faceVarying[0].numValues) fail("face-varying table's sources");
            for (int c : far::channelCorners(refiner, uv, 2))
                if (c < 0 || c >= values.numStencils()) fail("face-varying corner on channel vertex " + std::to_string(c));
            const far::LimitStencilTable<double> st = uv.limitStencils(locations, limitOptions.secondDerivatives);
            if (st.numStencils() != static_cast<int>(locations.size())) fail("face-varying limit table's size");
            checkRows(st, st.weights, 1.0, "face-varying limit");
            checkRows(st, st.duWeights, 0.0, "face-varying limit du");
            checkRows(st, st.dvWeights, 0.0, "face-varying limit dv");
            if (options.faceVarying == F::LinearAll)
                for (double w : st.weights)
                    if (!(w >= -1e-15 && w <= 1.0 + 1e-15)) fail("bilinear face-varying weight " + std::to_string(w));
        }
    } catch (const far::Error&) {
        return false;  // refused with a message: expected
    }
    return true;
}

}  // namespace hnuss::fuzz
