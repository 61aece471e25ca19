#include "surface_pipeline.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "far/error.h"
#include "far/face_varying.h"
#include "far/fold_guard.h"

namespace hnuss::viewer {

namespace {

// Control points as far refines them: (x, y, z), or (w x, w y, w z, w) for a rational cage.
std::vector<double> restPoints(const ControlCage& cage) {
    if (!cage.isRational()) return cage.obj.positions;
    std::vector<double> p(cage.obj.weights.size() * 4);
    for (size_t v = 0; v < cage.obj.weights.size(); ++v) {
        const double w = cage.obj.weights[v];
        for (int c = 0; c < 3; ++c) p[4 * v + c] = w * cage.obj.positions[3 * v + c];
        p[4 * v + 3] = w;
    }
    return p;
}

}  // namespace

SurfacePipeline::SurfacePipeline(std::shared_ptr<const ControlCage> cage,
                                 std::unique_ptr<EvaluatorBackend> backend, int tess,
                                 far::FirstLevelRule rule, bool foldGuard)
    : cage_(std::move(cage)), backend_(std::move(backend)), foldGuard_(foldGuard) {
    stride_ = cage_->isRational() ? 4 : 3;
    sources_.assign(size_t(cage_->numVertices()) * stride_, 0.0f);
    rebuild(tess, rule, cage_->strips.intervals);
}

SurfacePipeline::~SurfacePipeline() = default;

void SurfacePipeline::setTessellation(int tess) {
    if (tess != layout_.tess) rebuild(tess, rule_, intervals_);
}

void SurfacePipeline::setFirstLevelRule(far::FirstLevelRule rule) {
    if (rule != rule_) rebuild(layout_.tess, rule, intervals_);
}

void SurfacePipeline::setStripInterval(int strip, double interval) {
    if (strip < 0 || strip >= cage_->strips.size())
        throw far::Error("strip " + std::to_string(strip) + " out of range (" +
                         std::to_string(cage_->strips.size()) + " strips)");
    std::vector<double> intervals = intervals_;
    intervals[strip] = interval;
    if (intervals != intervals_) rebuild(layout_.tess, rule_, intervals);
}

void SurfacePipeline::setBackend(std::unique_ptr<EvaluatorBackend> backend) {
    backend->setTable(table_, cage_->numVertices(), stride_);
    backend_ = std::move(backend);
    samples_ = {};  // the new backend sizes them
}

void SurfacePipeline::rebuild(int tess, far::FirstLevelRule rule, const std::vector<double>& intervals) {
    const auto start = std::chrono::steady_clock::now();
    RebuildInfo info;
    // Everything is made in locals and committed at the end, so a failure changes nothing.
    std::unique_ptr<far::Mesh> mesh;
    std::unique_ptr<far::LimitStencilFactory> factory;
    TessellationLayout layout;
    std::shared_ptr<const LimitTable> table;
    try {
        const bool newMesh = !mesh_ || intervals != intervals_;
        if (newMesh || !factory_ || rule != rule_) {
            mesh = std::make_unique<far::Mesh>(
                newMesh ? far::Mesh::fromDescriptor(withStripIntervals(cage_->obj.topology, cage_->mesh,
                                                                       cage_->strips, intervals))
                        : *mesh_);
            far::RefineOptions options;
            options.firstLevelRule = rule;
            options.boundaryInterpolation =
                cage_->obj.boundaryInterpolation.value_or(far::BoundaryInterpolation::EdgeAndCorner);
            // The guard looks at the rest pose (the file's points); the animation then moves them.
            if (foldGuard_) options.firstLevelBlends = far::guardFirstLevel(*mesh, restPoints(*cage_), stride_, options).blends;
            factory = std::make_unique<far::LimitStencilFactory>(*mesh, options);
            info.factoryRebuilt = true;
        }
        far::LimitStencilFactory& f = factory ? *factory : *factory_;
        std::vector<char> holes(f.numFaces());
        for (int i = 0; i < f.numFaces(); ++i) holes[i] = f.isHole(i);
        layout = makeTessellationLayout(f.numFaces(), tess, holes);
        // Refinement (and so far's checks of the intervals near EPs) happens here.
        table = std::make_shared<const LimitTable>(f.createAs<float>(layout.locations));
        // The texture coordinates' limit (far/face_varying.h), once per layout: they do not move.
        if (!cage_->obj.topology.faceVarying.empty()) {
            far::RefineOptions channelOptions;
            channelOptions.boundaryInterpolation =
                cage_->obj.boundaryInterpolation.value_or(far::BoundaryInterpolation::EdgeAndCorner);
            channelOptions.faceVarying = cage_->obj.faceVarying.value_or(far::FaceVaryingInterpolation::LinearAll);
            far::FaceVaryingRefiner uv(mesh ? *mesh : *mesh_, cage_->obj.topology.faceVarying[0], channelOptions);
            const std::vector<double> st = far::applyTable(uv.limitStencils(layout.locations), cage_->obj.uvs, 2);
            layout.texture.assign(st.begin(), st.end());
        }
    } catch (const far::Error& e) {
        throw far::Error(withMeshName(cage_->path, e.what()));
    }
    backend_->setTable(table, cage_->numVertices(), stride_);

    if (mesh) mesh_ = std::move(mesh);
    if (factory) factory_ = std::move(factory);
    intervals_ = intervals;
    rule_ = rule;
    layout_ = std::move(layout);
    epSamples_ = viewer::extraordinarySamples(cage_->mesh, layout_);
    table_ = std::move(table);
    for (const far::FirstLevelFallback& f : factory_->refiner().firstLevelFallbacks())
        ++(f.foldGuard ? info.foldGuardBlends : info.firstLevelFallbacks);
    info.tableEntries = int64_t(table_->weights.size());
    info.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    lastRebuild_ = info;
}

void SurfacePipeline::evaluate(const std::vector<float>& controlPoints) {
    const size_t n = size_t(cage_->numVertices());
    if (controlPoints.size() != 3 * n)
        throw far::Error("internal error: " + std::to_string(controlPoints.size() / 3) +
                         " control points for a mesh of " + std::to_string(n));
    if (stride_ == 3) {
        std::copy(controlPoints.begin(), controlPoints.end(), sources_.begin());
    } else {
        // Rational: homogeneous (w x, w y, w z, w), the form the stencils apply to (Remark 2).
        for (size_t v = 0; v < n; ++v) {
            const float w = float(cage_->obj.weights[v]);
            for (int c = 0; c < 3; ++c) sources_[4 * v + c] = w * controlPoints[3 * v + c];
            sources_[4 * v + 3] = w;
        }
    }
    backend_->evaluate(sources_.data(), samples_);
    updateSurfaceVertices(samples_, stride_, layout_, vertices_);
}

}  // namespace hnuss::viewer
