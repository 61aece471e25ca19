#pragma once
// A GLFW window with an OpenGL 4.1 core context, current on this thread. Hidden windows serve the
// headless mode (which draws into an offscreen framebuffer, gl_offscreen_target.h). Failures --
// no display, no GL 4.1 core context -- throw std::runtime_error with GLFW's reason in one line.
#include <memory>
#include <string>

#include "gl_headers.h"

namespace hnuss::viewer {

struct WindowOptions {
    int width = 1280;
    int height = 800;
    bool visible = true;
    int samples = 4;  // multisampling of the default framebuffer (visible windows)
    std::string title = "hnuss viewer";
};

class GlWindow {
public:
    explicit GlWindow(const WindowOptions& options);
    ~GlWindow();
    GlWindow(const GlWindow&) = delete;
    GlWindow& operator=(const GlWindow&) = delete;

    GLFWwindow* handle() const { return window_.get(); }
    std::string glDescription() const;  // "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)"

private:
    struct Destroy {
        void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
    };
    std::unique_ptr<GLFWwindow, Destroy> window_;
};

}  // namespace hnuss::viewer
