#pragma once
// Owning handles of GL objects (move-only; deleted with their context's functions), and a
// shader program built from vertex and fragment sources.
#include <string>
#include <utility>

#include "gl_headers.h"

namespace hnuss::viewer {

template <class Kind>
class GlObject {
public:
    GlObject() : id_(Kind::create()) {}
    ~GlObject() {
        if (id_) Kind::destroy(id_);
    }
    GlObject(GlObject&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
    GlObject& operator=(GlObject&& o) noexcept {
        if (this != &o) {
            if (id_) Kind::destroy(id_);
            id_ = std::exchange(o.id_, 0);
        }
        return *this;
    }
    GlObject(const GlObject&) = delete;
    GlObject& operator=(const GlObject&) = delete;
    GLuint id() const { return id_; }

private:
    GLuint id_ = 0;
};

struct GlBufferKind {
    static GLuint create() { GLuint n = 0; glGenBuffers(1, &n); return n; }
    static void destroy(GLuint n) { glDeleteBuffers(1, &n); }
};
struct GlVertexArrayKind {
    static GLuint create() { GLuint n = 0; glGenVertexArrays(1, &n); return n; }
    static void destroy(GLuint n) { glDeleteVertexArrays(1, &n); }
};
struct GlFramebufferKind {
    static GLuint create() { GLuint n = 0; glGenFramebuffers(1, &n); return n; }
    static void destroy(GLuint n) { glDeleteFramebuffers(1, &n); }
};
struct GlRenderbufferKind {
    static GLuint create() { GLuint n = 0; glGenRenderbuffers(1, &n); return n; }
    static void destroy(GLuint n) { glDeleteRenderbuffers(1, &n); }
};
struct GlProgramKind {
    static GLuint create() { return glCreateProgram(); }
    static void destroy(GLuint n) { glDeleteProgram(n); }
};

using GlBuffer = GlObject<GlBufferKind>;
using GlVertexArray = GlObject<GlVertexArrayKind>;
using GlFramebuffer = GlObject<GlFramebufferKind>;
using GlRenderbuffer = GlObject<GlRenderbufferKind>;
using GlProgram = GlObject<GlProgramKind>;

// Compiles and links; throws std::runtime_error with the first line of the driver's log.
GlProgram buildProgram(const char* name, const char* vertexSource, const char* fragmentSource);

}  // namespace hnuss::viewer
