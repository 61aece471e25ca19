// The viewer's headless mode (examples/viewer), as CI runs it: under xvfb-run, for each backend,
// `hnuss_viewer --frames 5 --screenshot X.png --backend B` must write a PNG that is not blank,
// shows the surface inside the frame, and agrees with the serial backend's image pixel by pixel
// (the animation is a function of the frame index, so only the evaluators' rounding differs).
// Also: the one-line timing summary, the one-line error without a display, bad usage, and that
// scaling a knot strip's interval rebuilds the tables and moves the surface.
//
// Built with OpenCL and with the viewer (CI installs both): a missing viewer, OpenCL backend or
// xvfb-run fails with what to install, it does not skip.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

#ifdef HNUSS_VIEWER
const std::string kViewer = HNUSS_VIEWER;
#endif

// Small and short: a few seconds in all with llvmpipe.
const std::string kSize = "400x300";
constexpr int kFrames = 5;

std::string sh(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path workDir() {
    const fs::path d = fs::path(HNUSS_BINARY_DIR) / "tests" / "viewer";
    fs::create_directories(d);
    return d;
}

struct RunResult {
    int status = -1;  // exit status, -1 if it did not exit normally (a signal: a crash)
    std::string out, err;
};

RunResult run(const std::string& command, const std::string& tag) {
    const fs::path out = workDir() / (tag + ".out"), err = workDir() / (tag + ".err");
    const int w = std::system((command + " >" + sh(out.string()) + " 2>" + sh(err.string())).c_str());
    RunResult r;
    r.status = (w != -1 && WIFEXITED(w)) ? WEXITSTATUS(w) : -1;
    r.out = readText(out);
    r.err = readText(err);
    return r;
}

bool haveXvfbRun() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
    const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// libpng's simplified API; an empty image on failure (with the reason in `error`).
Image readPng(const fs::path& path, std::string& error) {
    Image img;
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str())) {
        error = png.message;
        return img;
    }
    png.format = PNG_FORMAT_RGBA;
    img.width = int(png.width);
    img.height = int(png.height);
    img.rgba.resize(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, img.rgba.data(), 0, nullptr)) {
        error = png.message;
        img = Image{};
    }
    png_image_free(&png);
    return img;
}

int channelDifference(const uint8_t* a, const uint8_t* b) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
    return d;
}

// Pixels that differ from the background (the top-left corner's colour).
struct Coverage {
    double fraction = 0;
    int minX = 0, minY = 0, maxX = -1, maxY = -1;
};
Coverage coverage(const Image& img) {
    Coverage c;
    c.minX = img.width;
    c.minY = img.height;
    const uint8_t* background = img.at(0, 0);
    long count = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (channelDifference(img.at(x, y), background) > 8) {
                ++count;
                c.minX = std::min(c.minX, x), c.maxX = std::max(c.maxX, x);
                c.minY = std::min(c.minY, y), c.maxY = std::max(c.maxY, y);
            }
    c.fraction = double(count) / (double(img.width) * img.height);
    return c;
}

struct Difference {
    double meanAbs = 0;         // over RGB channels, in 0..255 units
    double fractionOver = 0;    // pixels whose largest channel difference exceeds kPixelThreshold
    int maxChannel = 0;
};
constexpr int kPixelThreshold = 16;
Difference difference(const Image& a, const Image& b) {
    Difference d;
    long over = 0;
    double sum = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const uint8_t *p = a.at(x, y), *q = b.at(x, y);
            for (int c = 0; c < 3; ++c) sum += std::abs(int(p[c]) - int(q[c]));
            const int m = channelDifference(p, q);
            d.maxChannel = std::max(d.maxChannel, m);
            if (m > kPixelThreshold) ++over;
        }
    const double pixels = double(a.width) * a.height;
    d.meanAbs = sum / (3 * pixels);
    d.fractionOver = over / pixels;
    return d;
}

#ifdef HNUSS_VIEWER

// Renders with `flags`, checks the run, and returns the image (empty after a failure).
Image screenshot(const std::string& tag, const std::string& flags, RunResult* result = nullptr,
                 int frames = kFrames) {
    const fs::path png = workDir() / (tag + ".png");
    fs::remove(png);
    const RunResult r = run("xvfb-run -a " + sh(kViewer) + " --frames " + std::to_string(frames) +
                                " --size " + kSize + " --screenshot " + sh(png.string()) + " " + flags,
                            tag);
    if (result) *result = r;
    EXPECT_EQ(r.status, 0) << tag << ": " << r.err;
    if (r.status != 0) return {};
    std::string error;
    Image img = readPng(png, error);
    EXPECT_FALSE(img.rgba.empty()) << png << ": " << error;
    EXPECT_EQ(img.width, 400);
    EXPECT_EQ(img.height, 300);
    return img;
}

// Not blank, and the surface inside the frame with a margin on every side.
void expectSurfaceInFrame(const Image& img, const std::string& tag) {
    const Coverage c = coverage(img);
    std::printf("[ viewer   ] %s: %.1f%% of the pixels are not background, box x %d..%d, y %d..%d\n",
                tag.c_str(), 100 * c.fraction, c.minX, c.maxX, c.minY, c.maxY);
    EXPECT_GT(c.fraction, 0.10) << tag << ": the image is (nearly) blank";
    const int mx = img.width / 50, my = img.height / 50;  // 2% margins
    EXPECT_GE(c.minX, mx) << tag << ": the surface touches the left border";
    EXPECT_GE(c.minY, my) << tag << ": the surface touches the top border";
    EXPECT_LT(c.maxX, img.width - mx) << tag << ": the surface touches the right border";
    EXPECT_LT(c.maxY, img.height - my) << tag << ": the surface touches the bottom border";
}

class ViewerBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(ViewerBackend, ScreenshotShowsTheSurfaceAndAgreesWithSerial) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth (apt-get install xvfb "
                                  "xauth; see .ci/install-deps.sh)";
    const std::string backend = GetParam();
    RunResult r;
    const Image img = screenshot(backend, "--backend " + backend, &r);
    ASSERT_FALSE(img.rgba.empty());
    expectSurfaceInFrame(img, backend);

    // One line: "frames 5, eval X ms, upload Y ms, draw Z ms (median per frame), backend B, ...".
    const std::regex summary("^frames " + std::to_string(kFrames) +
                             ", eval [0-9.e+-]+ ms, upload [0-9.e+-]+ ms, draw [0-9.e+-]+ ms \\(median "
                             "per frame\\), backend " + backend + "(,[^\n]*)?\n$");
    EXPECT_TRUE(std::regex_match(r.out, summary)) << "summary line: " << r.out;
    std::printf("[ viewer   ] %s", r.out.c_str());

    if (backend == "serial") return;
    const Image reference = screenshot("serial-reference-for-" + backend, "--backend serial");
    ASSERT_FALSE(reference.rgba.empty());
    const Difference d = difference(img, reference);
    std::printf("[ viewer   ] %s vs serial: mean |difference| %.4f / 255, %.3f%% of the pixels differ "
                "by more than %d / 255, largest %d / 255\n",
                backend.c_str(), d.meanAbs, 100 * d.fractionOver, kPixelThreshold, d.maxChannel);
    EXPECT_LT(d.meanAbs, 1.0) << backend << " and serial disagree";
    EXPECT_LT(d.fractionOver, 0.005) << backend << " and serial disagree";
}

INSTANTIATE_TEST_SUITE_P(Backends, ViewerBackend,
                         ::testing::Values("serial", "openmp", "opencl", "vulkan"),
                         [](const auto& info) { return info.param; });

TEST(Viewer, ScalingAStripIntervalMovesTheSurface) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const Image base = screenshot("strip-base", "--backend serial --no-cage");
    const Image pulled = screenshot("strip-scaled", "--backend serial --no-cage --strip 0 --scale 8");
    ASSERT_FALSE(base.rgba.empty());
    ASSERT_FALSE(pulled.rgba.empty());
    expectSurfaceInFrame(pulled, "strip 0 x 8");
    const Difference d = difference(base, pulled);
    std::printf("[ viewer   ] strip 0 x 8 vs file intervals: %.2f%% of the pixels differ by more than %d\n",
                100 * d.fractionOver, kPixelThreshold);
    EXPECT_GT(d.fractionOver, 0.02) << "the interval change did not show";
}

// OpenSubdiv's boundary mode none masks the faces at the boundary: the viewer takes the mode from
// the file and draws less of the same open grid (12 of its 30 faces).
TEST(Viewer, BoundaryModeNoneLeavesTheBoundaryFacesOut) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const std::string grid = std::string(HNUSS_SOURCE_DIR) + "/examples/data/grid_open_6x5.obj";
    const fs::path none = workDir() / "grid_none.obj";
    {
        std::ifstream in(grid);
        std::ofstream out(none);
        out << in.rdbuf() << "t interpolateboundary 1/0/0 0\n";
    }
    const Image all = screenshot("grid-all", "--backend serial --no-cage " + sh(grid));
    const Image masked = screenshot("grid-none", "--backend serial --no-cage " + sh(none.string()));
    ASSERT_FALSE(all.rgba.empty());
    ASSERT_FALSE(masked.rgba.empty());
    const Coverage a = coverage(all), m = coverage(masked);
    std::printf("[ viewer   ] open grid: %.1f%% of the pixels drawn, with boundary mode none %.1f%%\n",
                100 * a.fraction, 100 * m.fraction);
    EXPECT_GT(m.fraction, 0.02) << "nothing drawn with mode none";
    EXPECT_LT(m.fraction, 0.8 * a.fraction) << "mode none drew the boundary faces";
}

// Cage edges with crease tags are drawn in their own colour (scene_renderer.cpp's kCrease,
// (0.1, 0.75, 0.3): green well above red and blue, which nothing else drawn is); without tags no
// pixel is.
TEST(Viewer, CreaseEdgesAreDrawnOnTheCage) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const std::string grid = std::string(HNUSS_SOURCE_DIR) + "/examples/data/grid_open_6x5.obj";
    const fs::path creased = workDir() / "grid_creased.obj";
    {
        std::ifstream in(grid);
        std::ofstream out(creased);
        out << in.rdbuf() << "t crease 5/1/0 15 16 17 18 19 2.5\n";  // along the third row of vertices
    }
    auto creasePixels = [](const Image& img) {
        int n = 0;
        for (size_t p = 0; p + 3 < img.rgba.size(); p += 4)
            n += img.rgba[p + 1] > img.rgba[p] + 60 && img.rgba[p + 1] > img.rgba[p + 2] + 40;  // green above all
        return n;
    };
    const Image tagged = screenshot("grid-creased", "--backend serial " + sh(creased.string()));
    const Image plain = screenshot("grid-plain", "--backend serial " + sh(grid));
    ASSERT_FALSE(tagged.rgba.empty());
    ASSERT_FALSE(plain.rgba.empty());
    std::printf("[ viewer   ] crease colour: %d pixels with the tags, %d without\n", creasePixels(tagged), creasePixels(plain));
    EXPECT_GT(creasePixels(tagged), 50);
    EXPECT_EQ(creasePixels(plain), 0);
}

// --checker draws an 8 x 8 checker through the texture coordinates' limit (cube_uv.obj: each face
// its own atlas square): the dark squares change much of the surface; a mesh without vt is refused.
TEST(Viewer, TheCheckerFollowsTheTextureCoordinates) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const std::string mesh = sh(std::string(HNUSS_SOURCE_DIR) + "/examples/data/cube_uv.obj");
    const Image plain = screenshot("uv-plain", "--backend serial --no-cage --animation none " + mesh);
    const Image checker = screenshot("uv-checker", "--backend serial --no-cage --animation none --checker " + mesh);
    ASSERT_FALSE(plain.rgba.empty());
    ASSERT_FALSE(checker.rgba.empty());
    const Coverage a = coverage(plain), b = coverage(checker);
    const Difference d = difference(plain, checker);
    std::printf("[ viewer   ] checker: %.1f%% of the pixels differ by more than %d (surface %.1f%%)\n",
                100 * d.fractionOver, kPixelThreshold, 100 * a.fraction);
    EXPECT_NEAR(a.fraction, b.fraction, 0.01);       // the same surface
    EXPECT_GT(d.fractionOver, 0.25 * a.fraction);    // about half of it darkened
    EXPECT_LT(d.fractionOver, 0.75 * a.fraction);
    const fs::path png = workDir() / "uv-none.png";
    const RunResult r = run("xvfb-run -a " + sh(kViewer) + " --frames 1 --screenshot " + sh(png.string()) + " --checker " +
                                sh(std::string(HNUSS_SOURCE_DIR) + "/examples/data/cube.obj"),
                            "uv-none");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("cube.obj: no texture coordinates (vt) for --checker"), std::string::npos) << r.err;
}

TEST(Viewer, APanelScreenshotOfOneFrameShowsThePanel) {
    // Dear ImGui draws a new window from its second frame: --frames 1 --panel used to be the
    // picture without the panel.
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const Image plain = screenshot("one-frame", "--backend serial", nullptr, 1);
    const Image withPanel = screenshot("one-frame-panel", "--backend serial --panel", nullptr, 1);
    ASSERT_FALSE(plain.rgba.empty());
    ASSERT_FALSE(withPanel.rgba.empty());
    const Difference d = difference(plain, withPanel);
    std::printf("[ viewer   ] one frame with the panel vs without: %.2f%% of the pixels differ by more than %d\n",
                100 * d.fractionOver, kPixelThreshold);
    EXPECT_GT(d.fractionOver, 0.02) << "the panel did not show in a one-frame screenshot";
}

TEST(Viewer, NoDisplayIsAOneLineError) {
    const fs::path png = workDir() / "no-display.png";
    fs::remove(png);
    const RunResult r = run("env -u DISPLAY -u WAYLAND_DISPLAY " + sh(kViewer) +
                                " --frames 1 --screenshot " + sh(png.string()),
                            "no-display");
    EXPECT_EQ(r.status, 1) << "stderr: " << r.err;  // not a crash (-1), not success
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("hnuss_viewer: cannot open a window"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png));
}

TEST(Viewer, BadUsageIsAOneLineError) {
    for (const std::string flags : {"--backend nonsense", "--tess 0", "--size 12", "--frobnicate",
                                    "--scale 2", "a.obj b.obj"}) {
        const RunResult r = run(sh(kViewer) + " " + flags, "usage");
        EXPECT_EQ(r.status, 2) << flags << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << flags << ": " << r.err;
        EXPECT_EQ(r.err.rfind("hnuss_viewer: ", 0), 0u) << flags << ": " << r.err;
    }
}

TEST(Viewer, BadMeshIsAOneLineError) {
    ASSERT_TRUE(haveXvfbRun()) << "xvfb-run not found: install xvfb and xauth";
    const RunResult r = run("xvfb-run -a " + sh(kViewer) + " /nonexistent/mesh.obj --frames 1", "bad-mesh");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("mesh.obj"), std::string::npos) << r.err;
}

#else

TEST(Viewer, Built) {
    FAIL() << "hnuss_viewer was not built: install " HNUSS_VIEWER_MISSING
              " (see .ci/install-deps.sh) and reconfigure";
}

#endif

}  // namespace
