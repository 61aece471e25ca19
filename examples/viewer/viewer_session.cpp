#include "viewer_session.h"

#include <chrono>

#include "far/error.h"

namespace hnuss::viewer {

ViewerSession::ViewerSession(const ViewerOptions& options, float aspect)
    : animation(options.animation), frameTimes_(options.headless ? size_t(-1) / 2 : 600) {
    style.cage = options.cage;
    style.checker = options.checker;
    cage_ = std::make_shared<const ControlCage>(loadControlCage(options.meshPath));
    if (options.checker && cage_->obj.topology.faceVarying.empty())
        throw far::Error(cage_->path + ": no texture coordinates (vt) for --checker");
    pipeline_ = std::make_unique<SurfacePipeline>(cage_, createBackend(options.backend), options.tess,
                                                  options.firstLevelRule, options.foldGuard);
    camera.fit(cage_->bounds, aspect);
    if (options.strip >= 0) {
        selectStrip(options.strip);
        setStripScale(options.stripScale);
    }
    syncRenderer();
}

void ViewerSession::loadMesh(const std::string& path, float aspect) {
    auto cage = std::make_shared<const ControlCage>(loadControlCage(path));
    auto pipeline = std::make_unique<SurfacePipeline>(cage, createBackend(pipeline_->backend().name()),
                                                      pipeline_->tessellation(), pipeline_->firstLevelRule(),
                                                      pipeline_->foldGuard());
    cage_ = std::move(cage);
    pipeline_ = std::move(pipeline);
    selectedStrip_ = -1;
    camera.fit(cage_->bounds, aspect);
    frameTimes_.clear();
    syncRenderer();
}

void ViewerSession::setBackend(const std::string& name) {
    if (name == pipeline_->backend().name()) return;
    pipeline_->setBackend(createBackend(name));
    frameTimes_.clear();
}

void ViewerSession::setTessellation(int tess) {
    pipeline_->setTessellation(tess);
    syncRenderer();
}

void ViewerSession::setFirstLevelRule(far::FirstLevelRule rule) { pipeline_->setFirstLevelRule(rule); }

void ViewerSession::selectStrip(int strip) {
    if (strip >= cage_->strips.size())
        throw far::Error("strip " + std::to_string(strip) + " out of range (the mesh has " +
                         std::to_string(cage_->strips.size()) + " knot strips)");
    selectedStrip_ = strip < 0 ? -1 : strip;
    syncRenderer();
}

double ViewerSession::stripScale() const {
    if (selectedStrip_ < 0) return 1.0;
    const double base = cage_->strips.intervals[selectedStrip_];
    return base > 0 ? pipeline_->stripIntervals()[selectedStrip_] / base : 1.0;
}

void ViewerSession::setStripScale(double scale) {
    if (selectedStrip_ < 0) return;
    const double base = cage_->strips.intervals[selectedStrip_];
    // A zero interval stays zero whatever the scale (it is a multiple knot, not a length).
    pipeline_->setStripInterval(selectedStrip_, base * scale);
}

void ViewerSession::resetIntervals() {
    for (int s = 0; s < cage_->strips.size(); ++s)
        pipeline_->setStripInterval(s, cage_->strips.intervals[s]);
}

void ViewerSession::syncRenderer() {
    const TessellationLayout& layout = pipeline_->layout();
    if (rendererCage_ != cage_.get()) {
        renderer_.setCage(*cage_);
        rendererCage_ = cage_.get();
        rendererLayoutTess_ = -1;
    }
    if (rendererLayoutTess_ != layout.tess) {
        renderer_.setSurfaceLayout(layout, pipeline_->extraordinarySamples());
        rendererLayoutTess_ = layout.tess;
    }
    static const std::vector<int> kNone;
    renderer_.setHighlightedEdges(selectedStrip_ >= 0 ? cage_->strips.edges[selectedStrip_] : kNone, *cage_);
}

FrameTimes ViewerSession::renderFrame(double seconds, int width, int height) {
    FrameTimes t;
    const auto start = std::chrono::steady_clock::now();
    animateControlPoints(cage_->obj.positions, cage_->bounds, animation, seconds, controlPoints_);
    pipeline_->evaluate(controlPoints_);
    t.eval = millisecondsSince(start);

    const auto uploadStart = std::chrono::steady_clock::now();
    renderer_.uploadSurface(pipeline_->vertices().data);
    renderer_.uploadCage(controlPoints_);
    t.upload = millisecondsSince(uploadStart);

    const auto drawStart = std::chrono::steady_clock::now();
    const float aspect = height > 0 ? float(width) / float(height) : 1.0f;
    renderer_.draw(camera.matrices(aspect), style, width, height);
    glFinish();  // so that the GPU's (here llvmpipe's) work is in the draw time
    t.draw = millisecondsSince(drawStart);
    frameTimes_.add(t);
    return t;
}

}  // namespace hnuss::viewer
