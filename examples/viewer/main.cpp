// hnuss_viewer: the limit surface of a control mesh with knot intervals, animated and evaluated
// every frame by one of hnuss's backends (serial, OpenMP, OpenCL). See viewerUsage() and the
// README section "Real-time viewer".
#include <cstdio>
#include <exception>

#include "viewer_modes.h"
#include "viewer_options.h"

int main(int argc, char** argv) {
    using namespace hnuss::viewer;
    ViewerOptions options;
    try {
        options = parseViewerOptions(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "hnuss_viewer: %s\n", e.what());
        return 2;
    }
    if (options.help) {
        std::fputs(viewerUsage().c_str(), stdout);
        return 0;
    }
    try {
        return options.headless ? runHeadless(options) : runInteractive(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hnuss_viewer: %s\n", e.what());
        return 1;
    }
}
