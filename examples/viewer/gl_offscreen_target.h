#pragma once
// A framebuffer object to draw the headless frames into (multisampled colour and depth), and its
// resolve into a single-sampled one to read back: a hidden window's own framebuffer may not own
// its pixels, an FBO always does.
#include <cstdint>
#include <vector>

#include "gl_objects.h"

namespace hnuss::viewer {

class GlOffscreenTarget {
public:
    // Throws std::runtime_error if the driver cannot make such a framebuffer.
    GlOffscreenTarget(int width, int height, int samples = 4);
    void bind() const;  // as the draw framebuffer
    // Resolves and reads the colour: RGBA, 8 bits per channel, rows top to bottom.
    std::vector<uint8_t> readPixels() const;
    int width() const { return width_; }
    int height() const { return height_; }

private:
    int width_, height_;
    GlFramebuffer drawFbo_, resolveFbo_;
    GlRenderbuffer color_, depth_, resolvedColor_;
};

// The same read-back from the bound framebuffer (e.g. a window's, before the swap): RGBA rows top
// to bottom. A multisampled window framebuffer is resolved by the read.
std::vector<uint8_t> readBoundFramebuffer(int width, int height);

}  // namespace hnuss::viewer
