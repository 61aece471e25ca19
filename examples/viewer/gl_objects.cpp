#include "gl_objects.h"

#include <stdexcept>
#include <vector>

namespace hnuss::viewer {

namespace {

std::string firstLine(std::string log) {
    const size_t end = log.find('\n');
    if (end != std::string::npos) log.resize(end);
    return log.empty() ? "no log" : log;
}

GLuint compileShader(const char* name, GLenum type, const char* source) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok) return shader;
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(size_t(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
    glDeleteShader(shader);
    throw std::runtime_error(std::string("shader ") + name +
                             (type == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") + ": " +
                             firstLine(log.data()));
}

}  // namespace

GlProgram buildProgram(const char* name, const char* vertexSource, const char* fragmentSource) {
    GlProgram program;
    const GLuint vs = compileShader(name, GL_VERTEX_SHADER, vertexSource);
    GLuint fs = 0;
    try {
        fs = compileShader(name, GL_FRAGMENT_SHADER, fragmentSource);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    glAttachShader(program.id(), vs);
    glAttachShader(program.id(), fs);
    glLinkProgram(program.id());
    glDeleteShader(vs);  // flagged; freed with the program
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(size_t(length > 0 ? length : 1), '\0');
        glGetProgramInfoLog(program.id(), GLsizei(log.size()), nullptr, log.data());
        throw std::runtime_error(std::string("shader ") + name + " (link): " + firstLine(log.data()));
    }
    return program;
}

}  // namespace hnuss::viewer
