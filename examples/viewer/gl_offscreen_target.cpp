#include "gl_offscreen_target.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace hnuss::viewer {

namespace {

void checkComplete(const char* which) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error(std::string("the offscreen framebuffer (") + which +
                                 ") is incomplete: status 0x" + [&] {
                                     char hex[16];
                                     std::snprintf(hex, sizeof hex, "%x", status);
                                     return std::string(hex);
                                 }());
}

}  // namespace

GlOffscreenTarget::GlOffscreenTarget(int width, int height, int samples) : width_(width), height_(height) {
    GLint maxSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    samples = std::min(samples, int(maxSamples));

    glBindRenderbuffer(GL_RENDERBUFFER, color_.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
    checkComplete("multisampled");

    glBindRenderbuffer(GL_RENDERBUFFER, resolvedColor_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, resolveFbo_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolvedColor_.id());
    checkComplete("resolve");
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void GlOffscreenTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_.id()); }

std::vector<uint8_t> GlOffscreenTarget::readPixels() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolveFbo_.id());
    std::vector<uint8_t> pixels = readBoundFramebuffer(width_, height_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return pixels;
}

std::vector<uint8_t> readBoundFramebuffer(int width, int height) {
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const size_t row = size_t(width) * 4;
    std::vector<uint8_t> bottomUp(row * size_t(height));
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    // GL's rows start at the bottom, an image's at the top.
    std::vector<uint8_t> topDown(bottomUp.size());
    for (int y = 0; y < height; ++y)
        std::memcpy(&topDown[size_t(y) * row], &bottomUp[size_t(height - 1 - y) * row], row);
    return topDown;
}

}  // namespace hnuss::viewer
