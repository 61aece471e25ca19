#pragma once
// The on-screen panel (Dear ImGui, Debian's libimgui-dev with its GLFW and OpenGL 3 backends):
// model, backend, tessellation, first-level rule, animation, knot strip and its interval,
// display switches, and the frame time split into evaluation, upload and draw.
#include <string>
#include <vector>

#include "gl_headers.h"
#include "viewer_session.h"

namespace hnuss::viewer {

// ImGui's context and its GLFW + OpenGL backends for one window (installCallbacks: let ImGui see
// input; off for the headless screenshot, which has none).
class ImGuiLayer {
public:
    ImGuiLayer(GLFWwindow* window, bool installCallbacks);
    ~ImGuiLayer();
    ImGuiLayer(const ImGuiLayer&) = delete;
    ImGuiLayer& operator=(const ImGuiLayer&) = delete;
    void beginFrame();
    void endFrame();  // renders into the bound framebuffer
    bool wantsMouse() const;
    bool wantsKeyboard() const;
};

// What the panel keeps between frames besides the session.
struct PanelState {
    std::vector<std::string> models;  // paths offered in the model list
    std::string message;              // last error (one line), shown until the next change
    bool visible = true;
};

// The panel's widgets; changes go straight to the session (errors land in state.message).
void drawViewerPanel(ViewerSession& session, PanelState& state, float aspect);

// The *.obj files of a directory, sorted (the bundled models).
std::vector<std::string> meshesIn(const std::string& directory);

}  // namespace hnuss::viewer
