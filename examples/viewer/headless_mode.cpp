#include <cstdio>
#include <memory>
#include <string>

#include "gl_offscreen_target.h"
#include "gl_window.h"
#include "png_file.h"
#include "viewer_modes.h"
#include "viewer_panel.h"
#include "viewer_session.h"

namespace hnuss::viewer {

namespace {
constexpr double kFramesPerSecond = 60.0;
}  // namespace

int runHeadless(const ViewerOptions& options) {
    WindowOptions windowOptions;
    windowOptions.width = options.width;
    windowOptions.height = options.height;
    windowOptions.visible = false;
    GlWindow window(windowOptions);
    const float aspect = float(options.width) / float(options.height);
    ViewerSession session(options, aspect);
    GlOffscreenTarget target(options.width, options.height);

    std::unique_ptr<ImGuiLayer> imgui;
    PanelState panel;
    if (options.panel) {
        imgui = std::make_unique<ImGuiLayer>(window.handle(), false);
        panel.models = meshesIn(bundledMeshDirectory());
        // Dear ImGui lays a new window out in its first frame and draws it from the second: one
        // frame first (its pixels are cleared by the scene's first frame), so that even
        // --frames 1 screenshots the panel.
        target.bind();
        imgui->beginFrame();
        drawViewerPanel(session, panel, aspect);
        imgui->endFrame();
    }
    for (int frame = 0; frame < options.frames; ++frame) {
        target.bind();
        session.renderFrame(frame / kFramesPerSecond, options.width, options.height);
        if (imgui) {
            imgui->beginFrame();
            drawViewerPanel(session, panel, aspect);
            imgui->endFrame();
        }
    }
    if (!options.screenshotPath.empty())
        writePng(options.screenshotPath, options.width, options.height, target.readPixels());

    const SurfacePipeline& p = session.pipeline();
    char tables[64];
    std::snprintf(tables, sizeof tables, "%.1f ms", p.lastRebuild().milliseconds);
    std::printf("%s, tess %d, %d samples, tables %s\n",
                timingSummary(session.frameTimes(), p.backend().name()).c_str(), p.tessellation(),
                p.layout().numSamples(), tables);
    return 0;
}

}  // namespace hnuss::viewer
