#include "gl_window.h"

#include <stdexcept>

namespace hnuss::viewer {

namespace {

// GLFW reports the reason of a failure through its error callback, not the failing call.
std::string& lastGlfwError() {
    static std::string message;
    return message;
}

void recordGlfwError(int, const char* description) { lastGlfwError() = description ? description : ""; }

std::string reason() {
    return lastGlfwError().empty() ? std::string("no reason given") : lastGlfwError();
}

}  // namespace

GlWindow::GlWindow(const WindowOptions& options) {
    glfwSetErrorCallback(&recordGlfwError);
    lastGlfwError().clear();
    if (!glfwInit())
        throw std::runtime_error("cannot open a window: " + reason() +
                                 " (without a display, run under xvfb-run -a)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SAMPLES, options.visible ? options.samples : 0);
    window_.reset(glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr));
    if (!window_) {
        const std::string why = reason();
        glfwTerminate();
        throw std::runtime_error("cannot create an OpenGL 4.1 core context: " + why);
    }
    glfwMakeContextCurrent(window_.get());
    if (epoxy_gl_version() < 41) {
        const std::string version = glDescription();
        window_.reset();
        glfwTerminate();
        throw std::runtime_error("the OpenGL context is " + version + ", the viewer needs 4.1 core");
    }
}

GlWindow::~GlWindow() {
    window_.reset();  // before the library goes
    glfwTerminate();
}

std::string GlWindow::glDescription() const {
    auto text = [](GLenum e) {
        const GLubyte* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return text(GL_VERSION) + ", " + text(GL_RENDERER);
}

}  // namespace hnuss::viewer
