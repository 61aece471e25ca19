#include "viewer_options.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <vector>

#include "evaluator_backend.h"
#include "examples/common/data_directory.h"
#include "limit_tessellation.h"

#ifndef HNUSS_VIEWER_DATA_DIR
#define HNUSS_VIEWER_DATA_DIR "examples/data"
#endif

namespace hnuss::viewer {

namespace {

// Whole-string integer in [lo, hi], else UsageError naming the flag.
int parseInt(const std::string& flag, const std::string& text, int lo, int hi) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
        throw UsageError(flag + " must be an integer from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", got '" + text + "'");
    return int(v);
}

double parsePositive(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v > 0) || v > 1e6)
        throw UsageError(flag + " must be a number > 0, got '" + text + "'");
    return v;
}

void parseSize(const std::string& text, int& width, int& height) {
    const size_t x = text.find('x');
    if (x == std::string::npos) throw UsageError("--size must be WxH (e.g. 800x600), got '" + text + "'");
    width = parseInt("--size width", text.substr(0, x), 16, 8192);
    height = parseInt("--size height", text.substr(x + 1), 16, 8192);
}

}  // namespace

std::string bundledMeshDirectory() { return examples::bundledDataDirectory(HNUSS_VIEWER_DATA_DIR); }
std::string defaultMeshPath() { return bundledMeshDirectory() + "/closed_ep56.obj"; }

std::string viewerUsage() {
    std::string backends;
    for (const auto& b : backendNames()) backends += (backends.empty() ? "" : "|") + b;
    return "usage: hnuss_viewer [MESH.obj] [options]\n"
           "  MESH.obj                 OBJ with 't interval' tags (default: " + defaultMeshPath() + ")\n"
           "  --backend " + backends + "  evaluator (default serial)\n"
           "  --tess K                 samples per face side, " + std::to_string(kMinTess) + " to " +
           std::to_string(kMaxTess) + " (default 16)\n"
           "  --first-level section42|section3   first-level rule at EPs (default section42)\n"
           "  --fold-guard on|off      blend section42 with section3 at EPs where it folds the rest\n"
           "                           pose (default on)\n"
           "  --animation twist|wave|none         (default twist)\n"
           "  --strip S --scale X      multiply knot strip S's interval by X\n"
           "  --size WxH               window / image size (default 1280x800, headless 800x600)\n"
           "headless (no window shown; needs a display, e.g. xvfb-run -a):\n"
           "  --frames N               render N frames (time = frame / 60 s), print median timings\n"
           "  --screenshot OUT.png     write the last frame as a PNG\n"
           "  --panel                  draw the panel into the screenshot too\n"
           "  --no-cage                hide the control cage\n"
           "  --checker                an 8 x 8 checker through the mesh's texture coordinates (vt;\n"
           "                           their limit, bilinear as OpenSubdiv's default), key T\n"
           "interactive keys: mouse drag orbit, wheel zoom, space animation, W twist/wave,\n"
           "  B backend, +/- tessellation, R first-level rule, [ ] strip, , . interval,\n"
           "  C cage, E EPs, L patch lines, N/P next/previous bundled mesh, H panel,\n"
           "  S screenshot (hnuss_viewer_N.png in the working directory), Esc quit\n";
}

ViewerOptions parseViewerOptions(int argc, char** argv) {
    ViewerOptions o;
    std::vector<std::string> args(argv + 1, argv + argc);
    bool scaleGiven = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
            return args[++i];
        };
        if (a == "-h" || a == "--help") {
            o.help = true;
        } else if (a == "--backend") {
            o.backend = value();
        } else if (a == "--tess") {
            o.tess = parseInt(a, value(), kMinTess, kMaxTess);
        } else if (a == "--first-level") {
            const std::string& v = value();
            if (v == "section42") o.firstLevelRule = far::FirstLevelRule::Section42;
            else if (v == "section3") o.firstLevelRule = far::FirstLevelRule::Section3;
            else throw UsageError("--first-level must be section42 or section3, got '" + v + "'");
        } else if (a == "--fold-guard") {
            const std::string& v = value();
            if (v == "on") o.foldGuard = true;
            else if (v == "off") o.foldGuard = false;
            else throw UsageError("--fold-guard must be on or off, got '" + v + "'");
        } else if (a == "--animation") {
            const std::string& v = value();
            if (v == "twist") o.animation.kind = AnimationKind::Twist;
            else if (v == "wave") o.animation.kind = AnimationKind::Wave;
            else if (v == "none") o.animation.enabled = false;
            else throw UsageError("--animation must be twist, wave or none, got '" + v + "'");
        } else if (a == "--strip") {
            o.strip = parseInt(a, value(), 0, 1 << 30);
        } else if (a == "--scale") {
            o.stripScale = parsePositive(a, value());
            scaleGiven = true;
        } else if (a == "--size") {
            parseSize(value(), o.width, o.height);
        } else if (a == "--frames") {
            o.frames = parseInt(a, value(), 1, 1000000);
            o.headless = true;
        } else if (a == "--screenshot") {
            o.screenshotPath = value();
            o.headless = true;
        } else if (a == "--panel") {
            o.panel = true;
        } else if (a == "--no-cage") {
            o.cage = false;
        } else if (a == "--checker") {
            o.checker = true;
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError("unknown option '" + a + "' (see --help)");
        } else if (o.meshPath.empty()) {
            o.meshPath = a;
        } else {
            throw UsageError("one mesh only, got '" + o.meshPath + "' and '" + a + "'");
        }
    }
    if (scaleGiven && o.strip < 0) throw UsageError("--scale needs --strip S");
    // An unknown backend is bad usage, found before any window opens.
    const std::vector<std::string> names = backendNames();
    if (std::find(names.begin(), names.end(), o.backend) == names.end()) {
        try {
            createBackend(o.backend);  // throws the reason: unknown, or not in this build
        } catch (const std::exception& e) {
            throw UsageError(e.what());
        }
    }
    if (o.meshPath.empty()) o.meshPath = defaultMeshPath();
    if (o.width == 0) {
        o.width = o.headless ? 800 : 1280;
        o.height = o.headless ? 600 : 800;
    }
    return o;
}

}  // namespace hnuss::viewer
