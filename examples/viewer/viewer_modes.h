#pragma once
// The two ways the viewer runs. Both return the process exit status and throw on failure
// (main prints the one-line message).
#include "viewer_options.h"

namespace hnuss::viewer {

// --frames N [--screenshot OUT.png]: a hidden window, N frames into an offscreen framebuffer at
// times frame / 60 s (the same images on every backend and run), the last one written as a PNG,
// and one line of median timings on standard output.
int runHeadless(const ViewerOptions& options);

// A window with the panel, mouse orbit and keys (viewerUsage()).
int runInteractive(const ViewerOptions& options);

}  // namespace hnuss::viewer
