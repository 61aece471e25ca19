#pragma once
// The state both modes drive: the loaded cage, the surface pipeline (intervals, rule,
// tessellation, backend), the renderer, the camera, the animation and display settings, and the
// frame-time log. renderFrame() is one frame; the setters are what the panel and keys call.
// Needs a current GL context.
#include <memory>
#include <string>
#include <vector>

#include "animation.h"
#include "frame_timing.h"
#include "orbit_camera.h"
#include "scene_renderer.h"
#include "surface_pipeline.h"
#include "viewer_options.h"

namespace hnuss::viewer {

class ViewerSession {
public:
    // Loads options.meshPath and builds everything; throws far::Error / std::runtime_error.
    ViewerSession(const ViewerOptions& options, float aspect);

    // Animate at `seconds`, evaluate, upload, draw into the bound framebuffer; logged and returned.
    FrameTimes renderFrame(double seconds, int width, int height);

    // Each throws (far::Error, std::runtime_error) and then leaves the state as it was.
    void loadMesh(const std::string& path, float aspect);
    void setBackend(const std::string& name);
    void setTessellation(int tess);
    void setFirstLevelRule(far::FirstLevelRule rule);
    void selectStrip(int strip);  // -1: none
    // The selected strip's interval as a multiple of the file's value.
    void setStripScale(double scale);
    void resetIntervals();

    const ControlCage& cage() const { return *cage_; }
    const SurfacePipeline& pipeline() const { return *pipeline_; }
    int selectedStrip() const { return selectedStrip_; }
    double stripScale() const;  // of the selected strip, 1 if none
    const FrameTimeLog& frameTimes() const { return frameTimes_; }
    FrameTimeLog& frameTimes() { return frameTimes_; }

    AnimationSettings animation;
    SceneStyle style;
    OrbitCamera camera;

private:
    void syncRenderer();  // after the layout or the selection changed

    std::shared_ptr<const ControlCage> cage_;
    std::unique_ptr<SurfacePipeline> pipeline_;
    SceneRenderer renderer_;
    int selectedStrip_ = -1;
    std::vector<float> controlPoints_;
    FrameTimeLog frameTimes_;
    int rendererLayoutTess_ = -1;
    const void* rendererCage_ = nullptr;
};

}  // namespace hnuss::viewer
