#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "far/refine_options.h"
#include "gl_offscreen_target.h"
#include "gl_window.h"
#include "png_file.h"
#include "viewer_modes.h"
#include "viewer_panel.h"
#include "viewer_session.h"

namespace hnuss::viewer {

namespace {

// Keys arrive in a GLFW callback during glfwPollEvents; they are handled after it, with the rest
// of the frame's input.
std::vector<int>& pendingKeys(GLFWwindow* window) {
    return *static_cast<std::vector<int>*>(glfwGetWindowUserPointer(window));
}

void onKey(GLFWwindow* window, int key, int, int action, int) {
    if (action == GLFW_PRESS || action == GLFW_REPEAT) pendingKeys(window).push_back(key);
}

template <class T>
int cycle(const std::vector<T>& items, const T& current, int step) {
    const auto it = std::find(items.begin(), items.end(), current);
    const int n = int(items.size());
    const int i = it == items.end() ? 0 : int(it - items.begin());
    return ((i + step) % n + n) % n;
}

// What a key asks of the frame loop besides changing the session.
struct KeyRequests {
    bool screenshot = false;
};

void handleKey(int key, GLFWwindow* window, ViewerSession& session, PanelState& panel, float aspect,
               KeyRequests& requests) {
    const SurfacePipeline& p = session.pipeline();
    try {
        switch (key) {
            case GLFW_KEY_ESCAPE:
            case GLFW_KEY_Q: glfwSetWindowShouldClose(window, GLFW_TRUE); break;
            case GLFW_KEY_SPACE: session.animation.enabled = !session.animation.enabled; break;
            case GLFW_KEY_W:
                session.animation.kind =
                    session.animation.kind == AnimationKind::Twist ? AnimationKind::Wave : AnimationKind::Twist;
                break;
            case GLFW_KEY_B: {
                const auto names = backendNames();
                session.setBackend(names[size_t(cycle(names, p.backend().name(), 1))]);
                break;
            }
            case GLFW_KEY_EQUAL:
            case GLFW_KEY_KP_ADD: session.setTessellation(std::min(kMaxTess, p.tessellation() + 1)); break;
            case GLFW_KEY_MINUS:
            case GLFW_KEY_KP_SUBTRACT: session.setTessellation(std::max(kMinTess, p.tessellation() - 1)); break;
            case GLFW_KEY_R:
                session.setFirstLevelRule(p.firstLevelRule() == far::FirstLevelRule::Section42
                                              ? far::FirstLevelRule::Section3
                                              : far::FirstLevelRule::Section42);
                break;
            case GLFW_KEY_RIGHT_BRACKET:
                session.selectStrip((session.selectedStrip() + 1) % session.cage().strips.size());
                break;
            case GLFW_KEY_LEFT_BRACKET:
                session.selectStrip(session.selectedStrip() <= 0 ? session.cage().strips.size() - 1
                                                                 : session.selectedStrip() - 1);
                break;
            case GLFW_KEY_PERIOD: session.setStripScale(session.stripScale() * 1.25); break;
            case GLFW_KEY_COMMA: session.setStripScale(session.stripScale() / 1.25); break;
            case GLFW_KEY_C: session.style.cage = !session.style.cage; break;
            case GLFW_KEY_T: session.style.checker = !session.style.checker; break;
            case GLFW_KEY_E: session.style.extraordinaryPoints = !session.style.extraordinaryPoints; break;
            case GLFW_KEY_L: session.style.patchLines = !session.style.patchLines; break;
            case GLFW_KEY_H: panel.visible = !panel.visible; break;
            case GLFW_KEY_S: requests.screenshot = true; break;
            case GLFW_KEY_N:
            case GLFW_KEY_P:
                if (!panel.models.empty())
                    session.loadMesh(panel.models[size_t(cycle(panel.models, session.cage().path,
                                                               key == GLFW_KEY_N ? 1 : -1))],
                                     aspect);
                break;
            default: return;
        }
        panel.message.clear();
    } catch (const std::exception& e) {
        panel.message = e.what();
    }
}

}  // namespace

int runInteractive(const ViewerOptions& options) {
    WindowOptions windowOptions;
    windowOptions.width = options.width;
    windowOptions.height = options.height;
    GlWindow window(windowOptions);
    glfwSwapInterval(1);
    std::vector<int> keys;
    glfwSetWindowUserPointer(window.handle(), &keys);
    // Set before ImGui's backend, which then chains to it.
    glfwSetKeyCallback(window.handle(), &onKey);

    ViewerSession session(options, float(options.width) / float(options.height));
    ImGuiLayer imgui(window.handle(), true);
    PanelState panel;
    panel.models = meshesIn(bundledMeshDirectory());

    double animationTime = 0, last = glfwGetTime();
    int screenshots = 0;
    while (!glfwWindowShouldClose(window.handle())) {
        glfwPollEvents();
        int width = 0, height = 0;
        glfwGetFramebufferSize(window.handle(), &width, &height);
        const float aspect = height > 0 ? float(width) / float(height) : 1.0f;

        KeyRequests requests;
        for (int key : keys)
            if (!imgui.wantsKeyboard()) handleKey(key, window.handle(), session, panel, aspect, requests);
        keys.clear();
        const ImGuiIO& io = ImGui::GetIO();
        if (!imgui.wantsMouse()) {
            if (io.MouseDown[0]) session.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
            if (io.MouseWheel != 0) session.camera.zoom(io.MouseWheel);
        }

        const double now = glfwGetTime();
        if (session.animation.enabled) animationTime += now - last;
        last = now;

        if (width > 0 && height > 0) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            session.renderFrame(animationTime, width, height);
        }
        imgui.beginFrame();
        drawViewerPanel(session, panel, aspect);
        imgui.endFrame();
        if (requests.screenshot && width > 0 && height > 0) {
            // Numbered files in the working directory, the window as shown (panel included).
            const std::string path = "hnuss_viewer_" + std::to_string(++screenshots) + ".png";
            try {
                writePng(path, width, height, readBoundFramebuffer(width, height));
                panel.message = "wrote " + path;
            } catch (const std::exception& e) {
                panel.message = e.what();
            }
        }
        glfwSwapBuffers(window.handle());
    }
    return 0;
}

}  // namespace hnuss::viewer
