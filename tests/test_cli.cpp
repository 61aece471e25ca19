// End-to-end tests of the `hnuss` command-line tool: runs the built binary on the meshes of
// examples/data and on bad inputs written to a temporary directory, and checks exit statuses
// (0 ok, 1 input/computation error, 2 bad usage), one-line messages that name the problem, and
// that `refine` and `limit` output reloads; `eval` and `limit` are checked for line counts,
// finite numbers, the rational quotient rule, and boundaries shared by two faces.
// The binary and the Cli fixture: cli_support.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace fs = std::filesystem;

namespace {

using namespace hnuss::test;

// The value of `"key": <number>` in flat JSON text (first occurrence after `from`), or NaN.
double jsonValue(const std::string& json, const std::string& key, size_t from = 0) {
    const std::string k = "\"" + key + "\": ";
    size_t p = json.find(k, from);
    if (p == std::string::npos) return std::nan("");
    return std::strtod(json.c_str() + p + k.size(), nullptr);
}

// The object following `"key": ` (from '{' to the matching '}'), or "".
std::string jsonObject(const std::string& json, const std::string& key) {
    size_t p = json.find("\"" + key + "\": {");
    if (p == std::string::npos) return "";
    p = json.find('{', p);
    int depth = 0;
    for (size_t i = p; i < json.size(); ++i) {
        if (json[i] == '{') ++depth;
        if (json[i] == '}' && --depth == 0) return json.substr(p, i - p + 1);
    }
    return "";
}

// "v" lines of an OBJ file: the numbers after "v".
std::vector<std::vector<double>> objVertices(const std::string& text) {
    std::vector<std::vector<double>> v;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, 2, "v ") != 0) continue;
        std::istringstream ls(line.substr(2));
        std::vector<double> row;
        double x;
        while (ls >> x) row.push_back(x);
        v.push_back(row);
    }
    return v;
}

int countLines(const std::string& text, const std::string& prefix) {
    int n = 0;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.compare(0, prefix.size(), prefix) == 0) ++n;
    return n;
}

// Whitespace-separated numbers of each line (a token that is not a number reads as NaN).
std::vector<std::vector<double>> numberLines(const std::string& text) {
    std::vector<std::vector<double>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::vector<double> row;
        std::string tok;
        while (ls >> tok) {
            char* end = nullptr;
            row.push_back(std::strtod(tok.c_str(), &end));
            if (*end != '\0') row.back() = std::nan("");
        }
        rows.push_back(row);
    }
    return rows;
}

bool allFinite(const std::vector<double>& row) {
    for (double x : row)
        if (!std::isfinite(x)) return false;
    return true;
}

// The lines of an OBJ text that start with "KEYWORD ": their fields after the keyword.
std::vector<std::vector<std::string>> objRecords(const std::string& text, const std::string& keyword) {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, keyword.size() + 1, keyword + " ") != 0) continue;
        std::istringstream ls(line.substr(keyword.size() + 1));
        std::vector<std::string> row;
        std::string tok;
        while (ls >> tok) row.push_back(tok);
        out.push_back(row);
    }
    return out;
}

std::vector<std::vector<double>> objNumbers(const std::string& text, const std::string& keyword) {
    std::vector<std::vector<double>> out;
    for (const auto& r : objRecords(text, keyword)) {
        std::vector<double> row;
        for (const auto& t : r) row.push_back(std::strtod(t.c_str(), nullptr));
        out.push_back(row);
    }
    return out;
}

double dist(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t c = 0; c < 3; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
    return std::sqrt(s);
}

// A copy of an OBJ text with a weight on every "v" line: 1 + 0.5 (i % 3) for vertex i.
std::string withWeights(const std::string& obj) {
    std::string out, line;
    std::istringstream in(obj);
    int v = 0;
    while (std::getline(in, line)) {
        if (line.compare(0, 2, "v ") == 0) {
            std::ostringstream w;
            w << line << " " << 1.0 + 0.5 * (v++ % 3) << "\n";
            out += w.str();
        } else {
            out += line + "\n";
        }
    }
    return out;
}


using Cli = CliTest;

// --- help -----------------------------------------------------------------------------------

TEST_F(Cli, HelpListsCommandsAndSchemeFlags) {
    for (const char* form : {"--help", "help", "-h"}) {
        Result r = expectSuccess(form);
        for (const char* word : {"info", "refine", "eval", "limit", "stencils", "bench", "--alpha",
                                 "corrected", "printed", "--first-level", "section42", "section3", "default"})
            EXPECT_TRUE(contains(r.out, word)) << form << ": '" << word << "' missing";
    }
}

TEST_F(Cli, CommandHelp) {
    Result a = expectSuccess("refine --help");
    EXPECT_TRUE(contains(a.out, "--level"));
    EXPECT_TRUE(contains(a.out, "-o OUT.obj"));
    EXPECT_TRUE(contains(a.out, "--alpha"));
    Result b = expectSuccess("help refine");
    EXPECT_EQ(a.out, b.out);
    EXPECT_TRUE(contains(expectSuccess("stencils --help").out, "--factorize"));
    EXPECT_TRUE(contains(expectSuccess("info -h").out, "--json"));
    EXPECT_TRUE(contains(expectSuccess("eval --help").out, "--derivs"));
    EXPECT_TRUE(contains(expectSuccess("eval --help").out, "--at LOCS.txt"));
    EXPECT_TRUE(contains(expectSuccess("limit --help").out, "--tess K"));
    EXPECT_TRUE(contains(expectSuccess("help limit").out, "--first-level"));
}

// --- info -----------------------------------------------------------------------------------

TEST_F(Cli, InfoBackendsListsEveryEvaluator) {
    Result r = expectSuccess("info --backends");
    for (const char* line : {"serial CPU:   yes", "threaded CPU: yes (OpenMP, ", "OpenCL:", "Vulkan:"})
        EXPECT_TRUE(contains(r.out, line)) << line << " missing in\n" << r.out;
#ifdef HNUSS_HAVE_OPENCL
    // Built with OpenCL: CI installs PoCL, so a device must be there (else the line says why).
    EXPECT_TRUE(contains(r.out, "OpenCL:       yes (")) << r.out;
#endif
#ifdef HNUSS_HAVE_VULKAN
    // Built with Vulkan: CI installs lavapipe (mesa-vulkan-drivers), so a device must be there.
    EXPECT_TRUE(contains(r.out, "Vulkan:       yes (Vulkan 1.")) << r.out;
#endif
    EXPECT_FALSE(contains(r.out, "not implemented")) << r.out;
    Result both = expectSuccess("info --backends " + sh(dataMesh("cube.obj")));
    EXPECT_TRUE(contains(both.out, "threaded CPU:") && contains(both.out, "vertices:")) << both.out;
    // JSON is one object: with a mesh too it used to print the backends as text, then the JSON.
    expectFailure("info --backends " + sh(dataMesh("cube.obj")) + " --json", 2, {"--backends --json"});
}

TEST_F(Cli, InfoCube) {
    Result r = expectSuccess("info " + sh(dataMesh("cube.obj")));
    EXPECT_TRUE(contains(r.out, "vertices:")) << r.out;
    EXPECT_TRUE(contains(r.out, "EPs:")) << r.out;
    Result j = expectSuccess("info " + sh(dataMesh("cube.obj")) + " --json");
    EXPECT_EQ(jsonValue(j.out, "vertices"), 8) << j.out;
    EXPECT_EQ(jsonValue(j.out, "faces"), 6);
    EXPECT_EQ(jsonValue(j.out, "edges"), 12);
    EXPECT_EQ(jsonValue(j.out, "boundaryVertices"), 0);
    const std::string eps = jsonObject(j.out, "eps");
    EXPECT_EQ(jsonValue(eps, "count"), 8) << eps;
    EXPECT_EQ(jsonValue(eps, "3"), 8) << eps;
    EXPECT_EQ(jsonValue(jsonObject(j.out, "faceSizes"), "4"), 6);
    EXPECT_TRUE(contains(j.out, "\"rational\": false"));
    const std::string iv = jsonObject(j.out, "intervals");
    EXPECT_EQ(jsonValue(iv, "distinct"), 1) << iv;
    EXPECT_EQ(jsonValue(iv, "min"), 1);
    EXPECT_EQ(jsonValue(iv, "max"), 1);
}

TEST_F(Cli, InfoTorusNonuniform) {
    Result j = expectSuccess("info " + sh(dataMesh("torus_nonuniform.obj")) + " --json");
    EXPECT_EQ(jsonValue(j.out, "vertices"), 96) << j.out;
    EXPECT_EQ(jsonValue(j.out, "faces"), 96);
    EXPECT_EQ(jsonValue(j.out, "edges"), 192);
    EXPECT_EQ(jsonValue(jsonObject(j.out, "eps"), "count"), 0);
    EXPECT_EQ(jsonValue(jsonObject(j.out, "valences"), "4"), 96);
    const std::string iv = jsonObject(j.out, "intervals");
    EXPECT_GT(jsonValue(iv, "distinct"), 1) << iv;
    EXPECT_LT(jsonValue(iv, "min"), jsonValue(iv, "max"));
}

TEST_F(Cli, InfoOpenMeshHasBoundary) {
    Result j = expectSuccess("info " + sh(dataMesh("grid_open_6x5.obj")) + " --json");
    EXPECT_GT(jsonValue(j.out, "boundaryVertices"), 0) << j.out;
    EXPECT_GT(jsonValue(j.out, "boundaryEdges"), 0);
}

// --- refine ---------------------------------------------------------------------------------

TEST_F(Cli, RefineCubeLevel1Has54Vertices) {
    // 8 valence-3 EPs become triangles: 24 hybrid vertices + 24 edge points + 6 face points.
    const std::string out = tmp("cube1.obj");
    Result r = expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(out));
    EXPECT_TRUE(contains(r.out, "54 vertices")) << r.out;
    const std::string text = readFile(out);
    EXPECT_EQ(countLines(text, "v "), 54);
    EXPECT_GT(countLines(text, "t interval "), 0);
    Result j = expectSuccess("info " + sh(out) + " --json");
    EXPECT_EQ(jsonValue(j.out, "vertices"), 54) << j.out;
    EXPECT_EQ(jsonValue(jsonObject(j.out, "faceSizes"), "3"), 8) << j.out;
    EXPECT_EQ(jsonValue(jsonObject(j.out, "eps"), "count"), 0) << j.out;
}

// Level 1 of a mesh with non-quad faces is the NURSS step alone (no hybrid step yet): the face
// count is one quad per corner, and its next level is the original's level 2.
TEST_F(Cli, RefineNonQuadLevel1IsTheNurssStep) {
    const std::string one = tmp("nonquad1.obj"), two = tmp("nonquad2.obj"), again = tmp("nonquad1to2.obj");
    Result r = expectSuccess("refine " + sh(dataMesh("nonquad.obj")) + " --level 1 -o " + sh(one));
    EXPECT_TRUE(contains(r.out, "24 faces")) << r.out;  // 4 quads x 4 + pentagon 5 + triangle 3
    expectSuccess("refine " + sh(dataMesh("nonquad.obj")) + " --level 2 -o " + sh(two));
    expectSuccess("refine " + sh(one) + " --level 1 -o " + sh(again));
    EXPECT_EQ(objVertices(readFile(again)), objVertices(readFile(two)));
}

// Texture coordinates (far/face_varying.h): info names the channel and its seams; limit writes the
// channel's limit per vertex ("linear all": bilinear, so vertex (i, j) of face k is its atlas
// square's point (i/K, j/K)); refine writes the level's values ("f v/vt") and they reload.
TEST_F(Cli, TextureCoordinatesGoThroughInfoLimitAndRefine) {
    Result j = expectSuccess("info " + sh(dataMesh("cube_uv.obj")) + " --json");
    const std::string fv = j.out.substr(j.out.find("\"faceVarying\""));
    EXPECT_EQ(jsonValue(fv, "values"), 24) << j.out;
    EXPECT_EQ(jsonValue(fv, "seamEdges"), 12) << j.out;
    EXPECT_TRUE(contains(expectSuccess("info " + sh(dataMesh("cube_uv.obj"))).out, "uv: 24 values, 12 seam edges"));
    const std::string lim = tmp("cube_uv_limit.obj");
    expectSuccess("limit " + sh(dataMesh("cube_uv.obj")) + " --tess 2 -o " + sh(lim));
    const std::string text = readFile(lim);
    const std::vector<std::vector<double>> vt = objNumbers(text, "vt");
    ASSERT_EQ(vt.size(), 6u * 9u);
    double worst = 0;
    for (int face = 0; face < 6; ++face)
        for (int jj = 0; jj <= 2; ++jj)
            for (int i = 0; i <= 2; ++i) {
                const std::vector<double>& uv = vt[face * 9 + jj * 3 + i];
                worst = std::max({worst, std::abs(uv[0] - (face % 3 + i / 2.0) / 3.0), std::abs(uv[1] - (face / 3 + jj / 2.0) / 2.0)});
            }
    EXPECT_LT(worst, 1e-12);  // the file's thirds have 12 digits
    EXPECT_TRUE(contains(text, "f 1/1/1 2/2/2 5/5/5 4/4/4")) << text.substr(0, 200);
    const std::string one = tmp("cube_uv1.obj");
    expectSuccess("refine " + sh(dataMesh("cube_uv.obj")) + " --level 1 -o " + sh(one));
    const std::string refined = readFile(one);
    EXPECT_EQ(objNumbers(refined, "vt").size(), 6u * 9u);  // each face's square: 3 x 3 values
    Result again = expectSuccess("info " + sh(one) + " --json");
    EXPECT_EQ(jsonValue(again.out.substr(again.out.find("\"faceVarying\"")), "values"), 54) << again.out;
    // eval --channel: the channel's limit; face 5's square is column 2, row 1 of the atlas.
    const std::string locs = tmp("uv_locs.txt"), values = tmp("uv_values.txt");
    writeFile(locs, "5 0.5 0.25\n");
    expectSuccess("eval " + sh(dataMesh("cube_uv.obj")) + " --at " + sh(locs) + " --channel uv --derivs -o " + sh(values));
    const std::vector<std::vector<double>> st = numberLines(readFile(values));
    ASSERT_EQ(st.size(), 1u);
    ASSERT_EQ(st[0].size(), 6u);
    EXPECT_NEAR(st[0][0], (2 + 0.5) / 3, 1e-12);
    EXPECT_NEAR(st[0][1], (1 + 0.25) / 2, 1e-12);
    EXPECT_NEAR(st[0][2], 1.0 / 3, 1e-12);  // d/du of s: the square's width
    EXPECT_NEAR(st[0][5], 0.5, 1e-12);      // d/dv of t: its height
    expectFailure("eval " + sh(dataMesh("cube_uv.obj")) + " --at " + sh(locs) + " --channel st -o " + sh(values), 1,
                  {"cube_uv.obj", "no face-varying channel 'st' (the mesh has uv)"});
    // The option travels with the file (OpenSubdiv's tag and numbers: none is 0).
    const std::string smooth = tmp("cube_uv1_none.obj");
    expectSuccess("refine " + sh(dataMesh("cube_uv.obj")) + " --level 1 --face-varying none -o " + sh(smooth));
    EXPECT_TRUE(contains(readFile(smooth), "t facevaryinginterpolateboundary 1/0/0 0\n"));
    EXPECT_TRUE(contains(expectSuccess("info " + sh(smooth) + " --json").out, "\"faceVaryingInterpolation\": \"none\""));
    EXPECT_TRUE(contains(again.out, "\"faceVaryingInterpolation\": \"all\""));
    const std::string linear = tmp("cube_uv1_boundaries.obj");
    expectSuccess("refine " + sh(dataMesh("cube_uv.obj")) + " --level 1 --face-varying boundaries -o " + sh(linear));
    EXPECT_TRUE(contains(readFile(linear), "t facevaryinginterpolateboundary 1/0/0 4\n"));
    EXPECT_TRUE(contains(expectSuccess("info " + sh(linear) + " --json").out, "\"faceVaryingInterpolation\": \"boundaries\""));
    // A bad option is named, with the ones there are.
    expectFailure("refine " + sh(dataMesh("cube_uv.obj")) + " --level 1 --face-varying sideways -o " + sh(one), 2,
                  {"unknown value 'sideways' for --face-varying", "corners-plus2|boundaries"});
}

TEST_F(Cli, RefinedTorusReloadsWithHalvedIntervals) {
    Result c = expectSuccess("info " + sh(dataMesh("torus_nonuniform.obj")) + " --json");
    const std::string out = tmp("torus2.obj");
    expectSuccess("refine " + sh(dataMesh("torus_nonuniform.obj")) + " --level=2 -o " + sh(out));
    Result j = expectSuccess("info " + sh(out) + " --json");
    // No EPs: level 2 is two rounds of midpoint knot insertion.
    EXPECT_EQ(jsonValue(j.out, "vertices"), 96 * 16) << j.out;
    EXPECT_EQ(jsonValue(j.out, "faces"), 96 * 16);
    const std::string iv0 = jsonObject(c.out, "intervals"), iv2 = jsonObject(j.out, "intervals");
    EXPECT_DOUBLE_EQ(jsonValue(iv2, "min"), jsonValue(iv0, "min") / 4) << iv0 << " / " << iv2;
    EXPECT_DOUBLE_EQ(jsonValue(iv2, "max"), jsonValue(iv0, "max") / 4);
    EXPECT_EQ(jsonValue(iv2, "distinct"), jsonValue(iv0, "distinct"));
}

TEST_F(Cli, RefineLevel0RoundTrips) {
    const std::string out = tmp("torus0.obj");
    expectSuccess("refine " + sh(dataMesh("torus_nonuniform.obj")) + " --level 0 -o " + sh(out));
    Result a = expectSuccess("info " + sh(dataMesh("torus_nonuniform.obj")) + " --json");
    Result b = expectSuccess("info " + sh(out) + " --json");
    // Identical apart from the file name.
    EXPECT_EQ(a.out.substr(a.out.find("\"vertices\"")), b.out.substr(b.out.find("\"vertices\"")));
}

TEST_F(Cli, RefineToStandardOutput) {
    Result r = expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o -");
    EXPECT_EQ(countLines(r.out, "v "), 54);
    EXPECT_GT(countLines(r.out, "f "), 0);
    EXPECT_GT(countLines(r.out, "t interval "), 0);
}

TEST_F(Cli, RefineRationalProjectsBack) {
    // Every weight 2: the projected points equal the non-rational ones, and w stays 2.
    std::string cube = readFile(dataMesh("cube.obj")), weighted;
    std::istringstream in(cube);
    std::string line;
    while (std::getline(in, line)) weighted += line + (line.compare(0, 2, "v ") == 0 ? " 2\n" : "\n");
    const std::string src = tmp("cube_w.obj");
    writeFile(src, weighted);
    Result i = expectSuccess("info " + sh(src) + " --json");
    EXPECT_TRUE(contains(i.out, "\"rational\": true")) << i.out;

    const std::string outW = tmp("cube_w2.obj"), out = tmp("cube2.obj");
    expectSuccess("refine " + sh(src) + " --level 2 -o " + sh(outW));
    expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 2 -o " + sh(out));
    auto vw = objVertices(readFile(outW)), v = objVertices(readFile(out));
    ASSERT_EQ(vw.size(), v.size());
    ASSERT_FALSE(v.empty());
    for (size_t k = 0; k < v.size(); ++k) {
        ASSERT_EQ(vw[k].size(), 4u) << "vertex " << k;
        ASSERT_EQ(v[k].size(), 3u) << "vertex " << k;
        EXPECT_NEAR(vw[k][3], 2.0, 1e-12) << "vertex " << k;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(vw[k][c], v[k][c], 1e-12) << "vertex " << k;
    }
    Result j = expectSuccess("info " + sh(outW) + " --json");
    EXPECT_TRUE(contains(j.out, "\"rational\": true")) << j.out;
}

TEST_F(Cli, SchemeFlagsAccepted) {
    const std::string out = tmp("x.obj");
    expectSuccess("refine " + sh(dataMesh("square_val5.obj")) + " --level 1 --alpha printed -o " +
                  sh(out));
    expectSuccess("refine " + sh(dataMesh("square_val5.obj")) +
                  " --level 1 --alpha=corrected --first-level section3 -o " + sh(out));
    expectSuccess("info " + sh(dataMesh("cube.obj")) + " --alpha printed");
    writeFile(tmp("locs.txt"), "0 0.5 0.5\n");
    expectSuccess("eval " + sh(dataMesh("square_val5.obj")) + " --at " + sh(tmp("locs.txt")) +
                  " --alpha printed --first-level=section3 -o " + sh(tmp("x.txt")));
    expectSuccess("limit " + sh(dataMesh("square_val5.obj")) + " --tess 2 --alpha=printed -o " +
                  sh(out));
}

TEST_F(Cli, FirstLevelFallbackIsAWarning) {
    // Spokes 0 and 2 of the valence-5 EP at 10, the others 1: the eigen-polyhedron scheme is
    // unstable there, so section42 falls back to section3 at vertex 0 and says so on stderr.
    const std::string mesh = tmp("unstable.obj");
    writeFile(mesh, readFile(dataMesh("square_val5_nonuniform.obj")) + "t interval 2/1/0 0 5 10\n");
    const std::string out = tmp("x.obj");
    for (const std::string& cmd : {"refine " + sh(mesh) + " --level 1 -o " + sh(out),
                                   "stencils " + sh(mesh) + " --level 1",
                                   "limit " + sh(mesh) + " --tess 2 -o " + sh(out)}) {
        SCOPED_TRACE(cmd);
        Result r = run(cmd);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(contains(r.err, "warning")) << r.err;
        EXPECT_TRUE(contains(r.err, "vertex 0")) << r.err;
        EXPECT_TRUE(contains(r.err, "unstable")) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line per EP: " << r.err;
    }
    expectSuccess("refine " + sh(mesh) + " --level 1 --first-level section3 -o " + sh(out));
}

// --- stencils -------------------------------------------------------------------------------

TEST_F(Cli, StencilsPerLevelAndFactorized) {
    Result t = expectSuccess("stencils " + sh(dataMesh("cube.obj")) + " --level 2");
    EXPECT_TRUE(contains(t.out, "stencils")) << t.out;
    EXPECT_TRUE(contains(t.out, "build ms")) << t.out;

    Result j = expectSuccess("stencils " + sh(dataMesh("cube.obj")) + " --level 2 --json");
    EXPECT_TRUE(contains(j.out, "\"mode\": \"per-level\"")) << j.out;
    const size_t t1 = j.out.find("{\"level\": 1"), t2 = j.out.find("{\"level\": 2");
    ASSERT_NE(t1, std::string::npos) << j.out;
    ASSERT_NE(t2, std::string::npos) << j.out;
    EXPECT_EQ(jsonValue(j.out, "sources", t1), 8);
    EXPECT_EQ(jsonValue(j.out, "stencils", t1), 54);
    EXPECT_EQ(jsonValue(j.out, "sources", t2), 54);
    const double level2 = jsonValue(j.out, "stencils", t2);
    for (size_t at : {t1, t2}) {
        EXPECT_LT(jsonValue(j.out, "bytesFloat", at), jsonValue(j.out, "bytesDouble", at));
        EXPECT_GE(jsonValue(j.out, "buildMs", at), 0);
        EXPECT_GE(jsonValue(j.out, "maxSize", at), jsonValue(j.out, "averageSize", at));
    }

    Result f = expectSuccess("stencils " + sh(dataMesh("cube.obj")) + " --level 2 --factorize --json");
    EXPECT_TRUE(contains(f.out, "\"mode\": \"factorized\"")) << f.out;
    const size_t ft = f.out.find("{\"level\": 2");
    ASSERT_NE(ft, std::string::npos) << f.out;
    EXPECT_EQ(jsonValue(f.out, "sources", ft), 8);
    EXPECT_EQ(jsonValue(f.out, "stencils", ft), level2);
    EXPECT_EQ(f.out.find("{\"level\": 1"), std::string::npos);
}

// --- eval -----------------------------------------------------------------------------------

// Locations on the torus (96 regular faces), with comments, blank lines and a CR LF line end.
const char* const kTorusLocs =
    "# face u v\n"
    "0 0 0\n"
    "\n"
    "  5 0.5 0.25   # inside a face\n"
    "95 1 1\r\n"
    "17 0.125 1\n";

TEST_F(Cli, EvalTorusPositions) {
    const std::string locs = tmp("locs.txt"), out = tmp("out.txt");
    writeFile(locs, kTorusLocs);
    const std::string torus = sh(dataMesh("torus_nonuniform.obj"));
    Result r = expectSuccess("eval " + torus + " --at " + sh(locs) + " -o " + sh(out));
    EXPECT_TRUE(contains(r.out, "4 locations")) << r.out;
    const std::string text = readFile(out);
    const auto rows = numberLines(text);
    ASSERT_EQ(rows.size(), 4u) << text;
    for (const auto& row : rows) {
        EXPECT_EQ(row.size(), 3u) << text;
        EXPECT_TRUE(allFinite(row)) << text;
        EXPECT_LT(dist(row, {0, 0, 0}), 100.0) << text;
    }
    // '-' writes the same text to standard output, without the summary line.
    EXPECT_EQ(expectSuccess("eval " + torus + " --at " + sh(locs) + " -o -").out, text);
}

TEST_F(Cli, EvalDerivsHasNineNumbersPerLine) {
    const std::string locs = tmp("locs.txt"), out = tmp("out.txt"), outD = tmp("outd.txt");
    writeFile(locs, kTorusLocs);
    const std::string torus = sh(dataMesh("torus_nonuniform.obj"));
    expectSuccess("eval " + torus + " --at " + sh(locs) + " -o " + sh(out));
    expectSuccess("eval " + torus + " --at " + sh(locs) + " --derivs -o " + sh(outD));
    const auto p = numberLines(readFile(out)), d = numberLines(readFile(outD));
    ASSERT_EQ(d.size(), 4u);
    ASSERT_EQ(p.size(), 4u);
    for (size_t i = 0; i < d.size(); ++i) {
        ASSERT_EQ(d[i].size(), 9u) << "line " << i + 1;
        EXPECT_TRUE(allFinite(d[i])) << "line " << i + 1;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(d[i][c], p[i][c]) << "line " << i + 1;
        EXPECT_GT(dist({d[i][3], d[i][4], d[i][5]}, {0, 0, 0}), 1e-6) << "du, line " << i + 1;
        EXPECT_GT(dist({d[i][6], d[i][7], d[i][8]}, {0, 0, 0}), 1e-6) << "dv, line " << i + 1;
    }
}

TEST_F(Cli, EvalDerivativesMatchFiniteDifferences) {
    // Central differences of the positions against the derivatives, on the torus and on the torus
    // with varying weights (the quotient rule of the rational projection).
    const std::string weighted = tmp("torus_w.obj");
    writeFile(weighted, withWeights(readFile(dataMesh("torus_nonuniform.obj"))));
    const double h = 1e-4;
    const double at[][3] = {{0, 0.5, 0.5}, {13, 0.25, 0.75}, {60, 0.9, 0.1}};
    std::string locs;
    for (const auto& a : at) {
        std::ostringstream s;
        s.precision(17);
        s << a[0] << " " << a[1] << " " << a[2] << "\n";
        s << a[0] << " " << a[1] + h << " " << a[2] << "\n" << a[0] << " " << a[1] - h << " " << a[2] << "\n";
        s << a[0] << " " << a[1] << " " << a[2] + h << "\n" << a[0] << " " << a[1] << " " << a[2] - h << "\n";
        locs += s.str();
    }
    writeFile(tmp("fd.txt"), locs);
    for (const std::string& mesh : {dataMesh("torus_nonuniform.obj"), weighted}) {
        SCOPED_TRACE(mesh);
        const std::string out = tmp("fd_out.txt");
        expectSuccess("eval " + sh(mesh) + " --at " + sh(tmp("fd.txt")) + " --derivs -o " + sh(out));
        const auto rows = numberLines(readFile(out));
        ASSERT_EQ(rows.size(), 5 * std::size(at));
        for (size_t k = 0; k < std::size(at); ++k) {
            const auto& c = rows[5 * k];
            ASSERT_EQ(c.size(), 9u);
            for (int i = 0; i < 3; ++i) {
                const double du = (rows[5 * k + 1][i] - rows[5 * k + 2][i]) / (2 * h);
                const double dv = (rows[5 * k + 3][i] - rows[5 * k + 4][i]) / (2 * h);
                EXPECT_NEAR(du, c[3 + i], 1e-6) << "location " << k << ", component " << i;
                EXPECT_NEAR(dv, c[6 + i], 1e-6) << "location " << k << ", component " << i;
            }
        }
    }
    // Weighted and plain surfaces differ (the weights are not all equal).
    const std::string a = tmp("a.txt"), b = tmp("b.txt");
    expectSuccess("eval " + sh(dataMesh("torus_nonuniform.obj")) + " --at " + sh(tmp("fd.txt")) + " -o " + sh(a));
    expectSuccess("eval " + sh(weighted) + " --at " + sh(tmp("fd.txt")) + " -o " + sh(b));
    EXPECT_NE(readFile(a), readFile(b));
}

TEST_F(Cli, EvalConstantWeightsEqualPlain) {
    std::string cube = readFile(dataMesh("cube.obj")), weighted, line;
    std::istringstream in(cube);
    while (std::getline(in, line)) weighted += line + (line.compare(0, 2, "v ") == 0 ? " 2\n" : "\n");
    writeFile(tmp("cube_w.obj"), weighted);
    writeFile(tmp("locs.txt"), "0 0 0\n1 0.5 0.5\n5 0.25 1\n3 0.75 0.125\n");
    expectSuccess("eval " + sh(dataMesh("cube.obj")) + " --at " + sh(tmp("locs.txt")) +
                  " --derivs -o " + sh(tmp("a.txt")));
    Result r = expectSuccess("eval " + sh(tmp("cube_w.obj")) + " --at " + sh(tmp("locs.txt")) +
                             " --derivs -o " + sh(tmp("b.txt")));
    EXPECT_TRUE(contains(r.out, "rational")) << r.out;
    const auto a = numberLines(readFile(tmp("a.txt"))), b = numberLines(readFile(tmp("b.txt")));
    ASSERT_EQ(a.size(), 4u);
    ASSERT_EQ(b.size(), 4u);
    for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].size(), 9u);
        ASSERT_EQ(b[i].size(), 9u);
        // Not bit-equal: at an EP (line 1) the derivatives come from eigenvectors, good to ~1e-12.
        for (size_t c = 0; c < 9; ++c) EXPECT_NEAR(a[i][c], b[i][c], 1e-10) << "line " << i + 1;
    }
}

TEST_F(Cli, EvalBadLocationNamesLocsLine) {
    const std::string cube = sh(dataMesh("cube.obj")), locs = tmp("bad.txt"), out = tmp("out.txt");
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"0 0 0\n# ok\n0 0.5\n", {"bad.txt:3:", "face u v"}},
        {"0 0 0\nzero 0 0\n", {"bad.txt:2:", "'zero'"}},
        {"0 0 0 0\n", {"bad.txt:1:", "face u v"}},
        {"0.5 0 0\n", {"bad.txt:1:", "'0.5'", "integer"}},
        {"0 0.5 0.5\n\n6 0.5 0.5\n", {"bad.txt:3:", "'6'", "out of range"}},
        {"-1 0 0\n", {"bad.txt:1:", "'-1'", "out of range"}},
        {"99999999999999999999 0 0\n", {"bad.txt:1:"}},
        {"0 1.5 0.5\n", {"bad.txt:1:", "u", "'1.5'"}},
        {"0 0.5 -0.25\n", {"bad.txt:1:", "v", "'-0.25'"}},
        {"0 nan 0\n", {"bad.txt:1:", "'nan'"}},
        {"0 0 inf\n", {"bad.txt:1:", "'inf'"}},
        {"0 0x1 0\n", {"bad.txt:1:", "'0x1'"}},
        {"0 0 0\n1 1 1 \xff\n", {"bad.txt:2:"}},
    };
    for (const auto& [text, names] : cases) {
        SCOPED_TRACE(text);
        writeFile(locs, text);
        expectFailure("eval " + cube + " --at " + sh(locs) + " -o " + sh(out), 1, names);
        expectFailure("eval " + cube + " --at " + sh(locs) + " --derivs -o " + sh(out), 1, names);
        EXPECT_FALSE(fs::exists(out)) << "a failed eval left its output behind";
    }
}

TEST_F(Cli, EvalUsageAndFiles) {
    const std::string cube = sh(dataMesh("cube.obj")), locs = tmp("locs.txt");
    writeFile(locs, "0 0.5 0.5\n");
    expectFailure("eval " + cube + " -o " + sh(tmp("x.txt")), 2, {"--at"});
    expectFailure("eval " + cube + " --at " + sh(locs), 2, {"-o"});
    expectFailure("eval " + cube + " --at " + sh(locs) + " --derivs=1 -o " + sh(tmp("x.txt")), 2, {"--derivs"});
    expectFailure("eval --at " + sh(locs) + " -o " + sh(tmp("x.txt")), 2, {"MESH.obj"});
    expectFailure("eval " + cube + " --at " + sh(tmp("none.txt")) + " -o " + sh(tmp("x.txt")), 1,
                  {"none.txt", "cannot open"});
    expectFailure("eval " + sh(tmp("none.obj")) + " --at " + sh(locs) + " -o " + sh(tmp("x.txt")), 1,
                  {"none.obj"});
    const std::string unwritable = (dir / "no_such_dir" / "out.txt").string();
    expectFailure("eval " + cube + " --at " + sh(locs) + " -o " + sh(unwritable), 1, {unwritable});
    EXPECT_FALSE(fs::exists(tmp("x.txt")));
    // No locations (comments only): an empty output.
    writeFile(locs, "# nothing here\n\n");
    Result r = expectSuccess("eval " + cube + " --at " + sh(locs) + " -o " + sh(tmp("x.txt")));
    EXPECT_TRUE(contains(r.out, "0 locations")) << r.out;
    EXPECT_EQ(readFile(tmp("x.txt")), "");
}

// --- limit ----------------------------------------------------------------------------------

TEST_F(Cli, LimitCubeTess4) {
    const std::string out = tmp("cube_limit.obj");
    Result r = expectSuccess("limit " + sh(dataMesh("cube.obj")) + " --tess 4 -o " + sh(out));
    EXPECT_TRUE(contains(r.out, "150 vertices")) << r.out;
    const std::string text = readFile(out);
    EXPECT_EQ(text.compare(0, 1, "#"), 0);
    const std::string header = text.substr(0, text.find("\nv "));
    EXPECT_TRUE(contains(header, "cube.obj")) << header;
    EXPECT_TRUE(contains(header, "tess 4")) << header;
    EXPECT_TRUE(contains(header, "150 vertices")) << header;
    EXPECT_TRUE(contains(header, "96 quads")) << header;
    EXPECT_EQ(countLines(text, "t "), 0);

    const auto v = objNumbers(text, "v"), n = objNumbers(text, "vn");
    const auto f = objRecords(text, "f");
    ASSERT_EQ(v.size(), 6u * 25);
    ASSERT_EQ(n.size(), 6u * 25);
    ASSERT_EQ(f.size(), 6u * 16);
    for (size_t i = 0; i < n.size(); ++i) {
        ASSERT_EQ(v[i].size(), 3u);
        ASSERT_EQ(n[i].size(), 3u);
        EXPECT_TRUE(allFinite(v[i]) && allFinite(n[i])) << "vertex " << i + 1;
        EXPECT_NEAR(dist(n[i], {0, 0, 0}), 1.0, 1e-12) << "normal " << i + 1;
        // The cube is centred at the origin with outward-facing faces: so are the normals.
        EXPECT_GT(n[i][0] * v[i][0] + n[i][1] * v[i][1] + n[i][2] * v[i][2], 0) << "vertex " << i + 1;
    }
    for (size_t q = 0; q < f.size(); ++q) {
        ASSERT_EQ(f[q].size(), 4u) << "quad " << q;
        int idx[4];
        for (int k = 0; k < 4; ++k) {
            const std::string& c = f[q][k];
            const size_t s = c.find("//");
            ASSERT_NE(s, std::string::npos) << c;
            EXPECT_EQ(c.substr(0, s), c.substr(s + 2)) << c;
            idx[k] = std::stoi(c.substr(0, s)) - 1;
            ASSERT_GE(idx[k], 0);
            ASSERT_LT(idx[k], static_cast<int>(v.size()));
        }
        // Quad (i,j) of face f: corners (i,j) (i+1,j) (i+1,j+1) (i,j+1) of that face's grid.
        const int face = static_cast<int>(q) / 16, i = static_cast<int>(q) % 16 % 4, j = static_cast<int>(q) % 16 / 4;
        EXPECT_EQ(idx[0], face * 25 + j * 5 + i) << "quad " << q;
        EXPECT_EQ(idx[1], idx[0] + 1);
        EXPECT_EQ(idx[2], idx[0] + 6);
        EXPECT_EQ(idx[3], idx[0] + 5);
        // Oriented like the control faces (outward): diagonals' cross product along the normal.
        const auto& a = v[idx[0]];
        const auto& b = v[idx[1]];
        const auto& c = v[idx[2]];
        const auto& d = v[idx[3]];
        const double e[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double g[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
        const double x[3] = {e[1] * g[2] - e[2] * g[1], e[2] * g[0] - e[0] * g[2], e[0] * g[1] - e[1] * g[0]};
        double dot = 0;
        for (int k = 0; k < 4; ++k)
            for (int m = 0; m < 3; ++m) dot += x[m] * n[idx[k]][m];
        EXPECT_GT(dot, 0) << "quad " << q;
    }

    // The output has no interval tags and still loads.
    Result j = expectSuccessWithWarning("info " + sh(out) + " --json", {"'vn' normals ignored"});
    EXPECT_EQ(jsonValue(j.out, "vertices"), 150) << j.out;
    EXPECT_EQ(jsonValue(j.out, "faces"), 96);
    EXPECT_EQ(jsonValue(jsonObject(j.out, "faceSizes"), "4"), 96);
}

class CliLimit : public Cli {
protected:
    // Along an edge shared by faces A and B (corner k to k+1 in A, the other way in B), sample t
    // of A's tessellation is sample K - t of B's (the control mesh must be all quads).
    void expectSharedEdgesCoincide(const std::string& name);
};

TEST_F(CliLimit, SharedEdgesCoincide) {
    for (const char* name : {"cube.obj", "cube_nonuniform.obj", "closed_ep56.obj",
                             "torus_nonuniform.obj", "grid_open_6x5.obj"})
        expectSharedEdgesCoincide(name);
}

TEST_F(CliLimit, SharedEdgesCoincideInOpenFans) {
    // An interior EP (or none: valence 4) in a fan of 2 x 2-quad sectors with an open boundary,
    // whose border vertices include valence-2 corners in the middle of a side.
    for (const char* name : {"square_val3.obj", "square_val4.obj", "square_val5.obj",
                             "square_val6.obj", "square_val7.obj", "square_val8.obj",
                             "square_val5_nonuniform.obj", "square_val6_nonuniform.obj",
                             "square_val7_nonuniform.obj"})
        expectSharedEdgesCoincide(name);
}

void CliLimit::expectSharedEdgesCoincide(const std::string& name) {
    SCOPED_TRACE(name);
    const int K = 3, k1 = K + 1;
    std::vector<std::vector<int>> faces;
    for (const auto& r : objRecords(readFile(dataMesh(name)), "f")) {
        faces.emplace_back();
        for (const auto& c : r) faces.back().push_back(std::stoi(c) - 1);
        ASSERT_EQ(faces.back().size(), 4u) << "a quad mesh is expected";
    }
    const std::string out = tmp("limit.obj");
    expectSuccess("limit " + sh(dataMesh(name)) + " --tess " + std::to_string(K) + " -o " + sh(out));
    const auto v = objNumbers(readFile(out), "v");
    ASSERT_EQ(v.size(), faces.size() * k1 * k1);
    auto sample = [&](size_t f, int k, int t) {  // t-th sample from corner k to corner k+1
        const int i[4] = {t, K, K - t, 0}, j[4] = {0, t, K, K - t};
        return v[f * k1 * k1 + j[k] * k1 + i[k]];
    };
    std::map<std::pair<int, int>, std::pair<size_t, int>> edges;  // directed edge -> (face, k)
    for (size_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 4; ++k) edges[{faces[f][k], faces[f][(k + 1) % 4]}] = {f, k};
    int shared = 0;
    for (const auto& [e, fk] : edges) {
        auto twin = edges.find({e.second, e.first});
        if (twin == edges.end() || e.first > e.second) continue;
        ++shared;
        double worst = 0;
        int worstT = 0;
        for (int t = 0; t <= K; ++t) {
            const double d = dist(sample(fk.first, fk.second, t),
                                  sample(twin->second.first, twin->second.second, K - t));
            if (d > worst) worst = d, worstT = t;
        }
        EXPECT_LT(worst, 1e-10) << "edge " << e.first << "-" << e.second << " of faces " << fk.first
                                << " and " << twin->second.first << ": sample " << worstT << " of "
                                << K;
    }
    EXPECT_GT(shared, 0);
}

TEST_F(Cli, LimitMatchesEval) {
    // Vertex (i, j) of face f is the limit at (f, i/K, j/K); its normal is du x dv normalized.
    const std::string cube = sh(dataMesh("cube_nonuniform.obj")), out = tmp("l.obj");
    expectSuccess("limit " + cube + " --tess 2 -o " + sh(out));
    const auto v = objNumbers(readFile(out), "v"), n = objNumbers(readFile(out), "vn");
    ASSERT_EQ(v.size(), 54u);
    const int at[][3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 0}, {3, 0, 2}, {5, 1, 2}};
    std::string locs;
    for (const auto& a : at)
        locs += std::to_string(a[0]) + " " + std::to_string(a[1] / 2.0) + " " + std::to_string(a[2] / 2.0) + "\n";
    writeFile(tmp("locs.txt"), locs);
    expectSuccess("eval " + cube + " --at " + sh(tmp("locs.txt")) + " --derivs -o " + sh(tmp("e.txt")));
    const auto e = numberLines(readFile(tmp("e.txt")));
    ASSERT_EQ(e.size(), std::size(at));
    for (size_t k = 0; k < std::size(at); ++k) {
        const size_t idx = at[k][0] * 9 + at[k][2] * 3 + at[k][1];
        ASSERT_EQ(e[k].size(), 9u);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[idx][c], e[k][c], 1e-14) << "location " << k;
        const double* du = &e[k][3];
        const double* dv = &e[k][6];
        std::vector<double> x = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2],
                                 du[0] * dv[1] - du[1] * dv[0]};
        const double len = dist(x, {0, 0, 0});
        ASSERT_GT(len, 0);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[idx][c], x[c] / len, 1e-12) << "location " << k;
    }
}

TEST_F(Cli, LimitRationalAndStandardOutput) {
    const std::string weighted = tmp("torus_w.obj");
    writeFile(weighted, withWeights(readFile(dataMesh("torus_nonuniform.obj"))));
    Result r = expectSuccess("limit " + sh(weighted) + " --tess 2 -o -");
    EXPECT_EQ(countLines(r.out, "v "), 96 * 9);
    EXPECT_EQ(countLines(r.out, "vn "), 96 * 9);
    EXPECT_EQ(countLines(r.out, "f "), 96 * 4);
    for (const auto& row : objNumbers(r.out, "v")) {
        EXPECT_EQ(row.size(), 3u);  // projected: no weights in the output
        EXPECT_TRUE(allFinite(row));
    }
}

TEST_F(Cli, LimitPlanarMeshesHaveUpNormals) {
    // Planar meshes (z = 0, counter-clockwise faces): the limit is in the plane and every normal
    // is +z, the degenerate ones too (du parallel to dv at a valence-2 corner on a straight side,
    // replaced by the fallback). nonquad.obj: 4 quads + pentagon (5 NURSS quads) + triangle (3).
    for (const auto& [name, faces] : std::vector<std::pair<std::string, int>>{
             {"nonquad.obj", 4 + 5 + 3}, {"square_val5.obj", 20}, {"grid_open_6x5.obj", 30}}) {
        SCOPED_TRACE(name);
        const std::string out = tmp("planar.obj");
        Result r = expectSuccess("limit " + sh(dataMesh(name)) + " --tess 3 -o " + sh(out));
        EXPECT_TRUE(contains(r.out, std::to_string(faces) + " faces")) << r.out;
        const std::string text = readFile(out);
        const auto v = objNumbers(text, "v"), n = objNumbers(text, "vn");
        ASSERT_EQ(v.size(), static_cast<size_t>(faces) * 16);
        ASSERT_EQ(n.size(), v.size());
        EXPECT_EQ(countLines(text, "f "), faces * 9);
        for (size_t i = 0; i < v.size(); ++i) {
            EXPECT_TRUE(allFinite(v[i])) << "vertex " << i + 1;
            EXPECT_NEAR(v[i][2], 0.0, 1e-12) << "vertex " << i + 1;
            EXPECT_NEAR(dist(n[i], {0, 0, 1}), 0.0, 1e-9) << "normal " << i + 1;
        }
        expectSuccessWithWarning("info " + sh(out), {"'vn' normals ignored"});
    }
}

TEST_F(Cli, LimitZeroIntervalFacesGetFallbackNormals) {
    // A 4 x 3 planar grid whose third column of faces has knot interval 0 across: those faces
    // are curves on the limit surface (du = 0), so their normals come from the fallback (+z, from
    // the neighbouring faces' samples at the same points), and their samples lie on the
    // neighbours' shared boundary.
    std::ostringstream grid;
    const int nx = 4, ny = 3;
    for (int y = 0; y <= ny; ++y)
        for (int x = 0; x <= nx; ++x) grid << "v " << x << " " << y << " 0\n";
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            const int a = y * (nx + 1) + x + 1;
            grid << "f " << a << " " << a + 1 << " " << a + nx + 2 << " " << a + nx + 1 << "\n";
        }
    grid << "t interval 2/1/0 2 3 0\n";
    writeFile(tmp("zero.obj"), grid.str());
    const std::string out = tmp("zero_limit.obj");
    Result r = expectSuccess("limit " + sh(tmp("zero.obj")) + " --tess 4 -o " + sh(out));
    EXPECT_TRUE(contains(r.out, "75 degenerate normals replaced")) << r.out;  // 3 faces x 25
    const std::string text = readFile(out);
    EXPECT_TRUE(contains(text, "75 from the fallback")) << text.substr(0, 400);
    const auto v = objNumbers(text, "v"), n = objNumbers(text, "vn");
    ASSERT_EQ(n.size(), 12u * 25);
    for (size_t i = 0; i < n.size(); ++i)
        EXPECT_NEAR(dist(n[i], {0, 0, 1}), 0.0, 1e-9) << "normal " << i + 1;
    // Face 2 (zero width in u): sample (i, j) is at face 1's sample (4, j) and face 3's (0, j).
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) {
            EXPECT_LT(dist(v[2 * 25 + j * 5 + i], v[1 * 25 + j * 5 + 4]), 1e-10) << i << " " << j;
            EXPECT_LT(dist(v[2 * 25 + j * 5 + i], v[3 * 25 + j * 5 + 0]), 1e-10) << i << " " << j;
        }
    expectSuccessWithWarning("info " + sh(out), {"'vn' normals ignored"});
}

TEST_F(Cli, LimitBadTess) {
    const std::string cube = sh(dataMesh("cube.obj")), out = tmp("x.obj");
    for (const char* bad : {"0", "-1", "257", "1.5", "abc", "''", "99999999999999999999"})
        expectFailure("limit " + cube + " --tess " + bad + " -o " + sh(out), 2, {"--tess"});
    expectFailure("limit " + cube + " -o " + sh(out), 2, {"--tess"});
    expectFailure("limit " + cube + " --tess 2", 2, {"-o"});
    const std::string unwritable = (dir / "no_such_dir" / "out.obj").string();
    expectFailure("limit " + cube + " --tess 2 -o " + sh(unwritable), 1, {unwritable});
    EXPECT_FALSE(fs::exists(out));

    // Too many vertices in all: refused before anything is allocated or written.
    std::ostringstream grid;
    const int nx = 20, ny = 15;
    for (int y = 0; y <= ny; ++y)
        for (int x = 0; x <= nx; ++x) grid << "v " << x << " " << y << " 0\n";
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            const int a = y * (nx + 1) + x + 1;
            grid << "f " << a << " " << a + 1 << " " << a + nx + 2 << " " << a + nx + 1 << "\n";
        }
    writeFile(tmp("grid.obj"), grid.str());
    expectFailure("limit " + sh(tmp("grid.obj")) + " --tess 256 -o " + sh(out), 1,
                  {"grid.obj", "300 faces", "--tess"});
    EXPECT_FALSE(fs::exists(out));
}

// --- bench ----------------------------------------------------------------------------------

// Small run (tiny triad, few repeats): the report's structure and its ratios, not speed.
TEST_F(Cli, BenchReportsEveryBackendOpenSubdivAndTheTriad) {
    const Result r = expectSuccess("bench --sphere 3 --level 2 --repeat 3 --lengths 3,4 --limit 2000 --triad-mib 8 --json");
    const std::string& j = r.out;
    EXPECT_EQ(jsonValue(j, "level"), 2) << j;
    EXPECT_EQ(jsonValue(j, "faces"), 54);
    const std::string hf = jsonObject(jsonObject(j, "hnuss"), "float");
    EXPECT_GT(jsonValue(hf, "stencils"), 0) << j;
    EXPECT_GT(jsonValue(hf, "weights"), jsonValue(hf, "stencils"));
    // sizes (4) + offsets (8) per stencil, index (4) + weight (4) per entry
    EXPECT_EQ(jsonValue(hf, "bytes"), 12 * jsonValue(hf, "stencils") + 8 * jsonValue(hf, "weights"));
    EXPECT_GT(jsonValue(jsonObject(j, "triad"), "gbPerSecond"), 0);
    // Each evaluator in each precision and length, with its measurements.
    for (const char* row : {"\"library\": \"hnuss\", \"backend\": \"serial\", \"precision\": \"float\"",
                            "\"library\": \"hnuss\", \"backend\": \"openmp\", \"precision\": \"double\"",
                            "\"library\": \"opensubdiv\", \"backend\": \"cpu\"",
                            "\"library\": \"opensubdiv\", \"backend\": \"openmp\""}) {
        const size_t at = j.find(row);
        ASSERT_NE(at, std::string::npos) << row << " missing in " << j;
        EXPECT_GT(jsonValue(j, "medianMs", at), 0);
        EXPECT_GT(jsonValue(j, "gbPerSecond", at), 0);
    }
    // The serial row is its own reference.
    EXPECT_EQ(jsonValue(j, "speedupVsSerial", j.find("\"backend\": \"serial\"")), 1);
#ifdef HNUSS_HAVE_OPENCL
    // PoCL is installed wherever the tests run: the OpenCL rows must be measured, not skipped.
    const size_t cl = j.find("\"backend\": \"opencl\", \"precision\": \"float\", \"available\": true");
    EXPECT_NE(cl, std::string::npos) << j;
#endif
#ifdef HNUSS_HAVE_VULKAN
    // lavapipe likewise.
    const size_t vk = j.find("\"backend\": \"vulkan\", \"precision\": \"double\", \"available\": true");
    EXPECT_NE(vk, std::string::npos) << j;
    EXPECT_NE(jsonObject(j, "limit").find("\"backend\": \"vulkan\", \"available\": true"), std::string::npos);
#endif
    const std::string limit = jsonObject(j, "limit");
    EXPECT_GE(jsonValue(limit, "locations"), 2000) << j;
    EXPECT_NE(limit.find("\"backend\": \"openmp\", \"available\": true"), std::string::npos) << limit;

    const Result text = expectSuccess("bench --torus 6 --level 1 --repeat 1 --lengths 3 --triad-mib 1");
    for (const char* word : {"hnuss table", "OpenSubdiv", "triad", "serial", "openmp", "%triad"})
        EXPECT_TRUE(contains(text.out, word)) << word << " not in " << text.out;
}

TEST_F(Cli, BenchUsageErrors) {
    expectFailure("bench", 2, {"MESH.obj", "--grid"});
    expectFailure("bench --grid 4 --torus 4", 2, {"one mesh"});
    expectFailure("bench --grid 0", 2, {"--grid"});
    expectFailure("bench --grid 4 --lengths 3,x", 2, {"--lengths"});
    expectFailure("bench --grid 4 --level 0", 2, {"--level"});
    expectFailure("bench " + sh(tmp("missing.obj")), 1, {"missing.obj"});
}

// --- errors ---------------------------------------------------------------------------------

TEST_F(Cli, BadUsage) {
    const std::string cube = sh(dataMesh("cube.obj"));
    expectFailure("", 2, {"command"});
    expectFailure("frobnicate", 2, {"frobnicate"});
    expectFailure(cube, 2, {"unknown command"});
    expectFailure("--frob", 2, {"--frob"});
    expectFailure("help nosuch", 2, {"nosuch"});
    expectFailure("info", 2, {"MESH.obj"});
    expectFailure("info " + cube + " --frob", 2, {"--frob"});
    expectFailure("info " + cube + " other.obj", 2, {"other.obj"});
    expectFailure("info " + cube + " --alpha wrong", 2, {"--alpha", "wrong"});
    expectFailure("info " + cube + " --first-level nope", 2, {"--first-level", "nope"});
    expectFailure("refine " + cube + " -o " + sh(tmp("x.obj")), 2, {"--level"});
    expectFailure("refine " + cube + " --level 1", 2, {"-o"});
    expectFailure("refine " + cube + " --level", 2, {"--level"});
    expectFailure("refine " + cube + " --level 1 -o", 2, {"-o"});
    for (const char* bad : {"abc", "-1", "1.5", "1e2", "''", "99", "99999999999999999999"})
        expectFailure("refine " + cube + " --level " + bad + " -o " + sh(tmp("x.obj")), 2,
                      {"--level"});
    expectFailure("stencils " + cube, 2, {"--level"});
    expectFailure("stencils " + cube + " --level 1 --json=yes", 2, {"--json"});
    EXPECT_FALSE(fs::exists(tmp("x.obj")));
}

TEST_F(Cli, MissingFile) {
    const std::string missing = tmp("no_such_mesh.obj");
    expectFailure("info " + sh(missing), 1, {missing, "cannot open"});
    expectFailure("refine " + sh(missing) + " --level 1 -o " + sh(tmp("x.obj")), 1, {missing});
    expectFailure("stencils " + sh(missing) + " --level 1", 1, {missing});
    expectFailure("info " + sh(dir.string()), 1, {"directory"});
}

TEST_F(Cli, MalformedObjNamesLine) {
    const std::string bad = tmp("bad.obj");
    writeFile(bad, "# a comment\nv 0 0 0\nv 1 0 zero\nv 1 1 0\nf 1 2 3\n");
    expectFailure("info " + sh(bad), 1, {"bad.obj:3:", "zero"});
    expectFailure("refine " + sh(bad) + " --level 1 -o " + sh(tmp("x.obj")), 1, {"bad.obj:3:"});

    const std::string range = tmp("range.obj");
    writeFile(range, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 4 7\n");
    expectFailure("info " + sh(range), 1, {"range.obj:6:", "7"});

    const std::string tag = tmp("tag.obj");
    writeFile(tag, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nt interval 2/1/0 0 1 -1\n");
    expectFailure("info " + sh(tag), 1, {"tag.obj:6:"});

    const std::string conflict = tmp("conflict.obj");
    writeFile(conflict,
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
              "t interval 2/1/0 0 1 2\nt interval 2/1/0 3 2 3\n");
    expectFailure("info " + sh(conflict), 1, {"conflict.obj:6", "conflict.obj:7"});

    const std::string nonManifold = tmp("nm.obj");
    writeFile(nonManifold, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 2 3 4\n");
    expectFailure("info " + sh(nonManifold), 1, {"nm.obj"});
}

TEST_F(Cli, MemoryBudgetFlag) {
    const std::string cube = sh(dataMesh("cube.obj")), out = sh(tmp("x.obj"));
    EXPECT_TRUE(contains(expectSuccess("--help").out, "--memory-budget GIB"));
    EXPECT_TRUE(contains(expectSuccess("refine --help").out, "default 8"));
    // Refused before allocating, naming the estimate, the budget and the level.
    expectFailure("refine " + cube + " --level 7 -o " + out + " --memory-budget 0.01", 1,
                  {"cube.obj", "refining to level 7", "needs an estimated", "MiB", "memory budget of 10.2 MiB",
                   "--memory-budget"});
    EXPECT_FALSE(fs::exists(tmp("x.obj")));
    expectFailure("stencils " + cube + " --level 6 --factorize --memory-budget 0.003", 1,
                  {"memory budget of 3.1 MiB"});
    expectFailure("limit " + cube + " --tess 64 -o " + out + " --memory-budget 0.001", 1,
                  {"limit stencils at", "locations need an estimated"});
    expectSuccess("refine " + cube + " --level 2 -o " + out + " --memory-budget 0.5");
    for (const char* bad : {"0", "-1", "abc", "1e3", "inf", "nan", "2000000", ".", "1..2"})
        expectFailure("refine " + cube + " --level 1 -o " + out + " --memory-budget " + sh(bad), 2,
                      {"--memory-budget"});
    // The default (8 GiB) refuses what would need more, whatever the vertex limit says.
    expectFailure("refine " + sh(dataMesh("torus_nonuniform.obj")) + " --level 11 -o " + out, 1,
                  {"refining to level 11"});
    // stencils refines one level at a time, but the whole request is estimated first: before, it
    // built levels 1 to 10 (seconds, gigabytes) and was refused at level 11.
    expectFailure("stencils " + cube + " --level 12", 1, {"refining to level 12", "needs an estimated"});
}

TEST_F(Cli, UnwritableOutput) {
    const std::string out = (dir / "no_such_dir" / "out.obj").string();
    expectFailure("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(out), 1, {out});
}

TEST_F(Cli, WriteFailureIsReportedAndDevicesAreKept) {
    // A failed write is an error naming the file; what is removed afterwards is a half-written
    // regular file, never a device (here a link to /dev/full, which fails every write).
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    const fs::path link = dir / "full";
    std::error_code ec;
    fs::create_symlink("/dev/full", link, ec);
    if (ec) GTEST_SKIP() << "cannot create a symbolic link: " << ec.message();
    writeFile(tmp("locs.txt"), "0 0.5 0.5\n");
    const std::string cube = sh(dataMesh("cube.obj")), out = sh(link.string());
    for (const std::string& cmd : {"limit " + cube + " --tess 8 -o " + out,
                                   "eval " + cube + " --at " + sh(tmp("locs.txt")) + " -o " + out,
                                   "refine " + cube + " --level 2 -o " + out}) {
        SCOPED_TRACE(cmd);
        checkFailure(run(cmd), 1, {link.string(), "write"});
        EXPECT_TRUE(fs::is_symlink(link)) << "the output link was removed";
    }
}

TEST_F(Cli, RefinementErrorNamesTheMesh) {
    // A corner tag on an EP (a cube corner): read fine, refused by the rules (not supported
    // yet), so refine must fail cleanly, naming the file and the vertex, and leave no output.
    const std::string corner = tmp("corner.obj");
    writeFile(corner, readFile(dataMesh("cube.obj")) + "t corner 1/1/0 0 1\n");
    const std::string out = tmp("corner1.obj");
    checkFailure(run("refine " + sh(corner) + " --level 1 -o " + sh(out)), 1,
                 {"corner.obj", "corner tag on vertex 0", "extraordinary vertex"});
    EXPECT_FALSE(fs::exists(out)) << "a failed refine left its output behind";
}

TEST_F(Cli, RefineKeepsTheBoundaryModeAndTheFlagOverridesTheFile) {
    // The mode travels with the refined mesh (OpenSubdiv's tag), so that it reloads the same.
    expectSuccess("refine " + sh(dataMesh("grid_open_6x5.obj")) + " --level 1 -o " + sh(tmp("g1.obj")));
    EXPECT_TRUE(contains(readFile(tmp("g1.obj")), "\nt interpolateboundary 1/0/0 1\n"));
    // Edge only smooths the corners and is kept; the flag overrides the file's tag.
    writeFile(tmp("edge_only.obj"), readFile(dataMesh("grid_open_6x5.obj")) + "t interpolateboundary 1/0/0 2\n");
    expectSuccess("refine " + sh(tmp("edge_only.obj")) + " --level 1 -o " + sh(tmp("x.obj")));
    EXPECT_TRUE(contains(readFile(tmp("x.obj")), "\nt interpolateboundary 1/0/0 2\n"));
    const std::string smoothed = readFile(tmp("x.obj"));
    expectSuccess("refine " + sh(tmp("edge_only.obj")) + " --level 1 --boundary-interpolation edge-and-corner -o " +
                  sh(tmp("x.obj")));
    EXPECT_TRUE(contains(readFile(tmp("x.obj")), "\nt interpolateboundary 1/0/0 1\n"));
    // Vertex 0 is a corner: edge-and-corner keeps it at the origin, edge-only moves it.
    const auto firstVertex = [](const std::string& obj) { return obj.substr(obj.find("\nv "), obj.find('\n', obj.find("\nv ") + 1) - obj.find("\nv ")); };
    EXPECT_EQ(firstVertex(readFile(tmp("x.obj"))), "\nv 0 0 0");
    EXPECT_NE(firstVertex(smoothed), "\nv 0 0 0");
    // On a closed mesh every mode is accepted and kept.
    writeFile(tmp("torus_none.obj"), readFile(dataMesh("torus_nonuniform.obj")) + "t interpolateboundary 1/0/0 0\n");
    expectSuccess("refine " + sh(tmp("torus_none.obj")) + " --level 1 -o " + sh(tmp("c1.obj")));
    EXPECT_TRUE(contains(readFile(tmp("c1.obj")), "\nt interpolateboundary 1/0/0 0\n"));
    expectSuccess("refine " + sh(tmp("c1.obj")) + " --level 1 -o " + sh(tmp("c2.obj")));
    expectFailure("refine " + sh(tmp("c1.obj")) + " --level 1 --boundary-interpolation corners -o " + sh(tmp("c2.obj")),
                  2, {"--boundary-interpolation", "edge-and-corner|edge-only|none"});
}

TEST_F(Cli, RefineWritesTheLevelsCornersAndHoles) {
    // Corner sharpness decrements per level (OpenSubdiv's), hole tags go to the children, and the
    // refined file reloads (tests/test_corners.cpp and test_boundary_interpolation.cpp compare the
    // surfaces).
    writeFile(tmp("tags.obj"), readFile(dataMesh("grid_open_6x5.obj")) + "t corner 1/1/0 17 2.5\nt hole 1/0/0 8\n");
    expectSuccess("refine " + sh(tmp("tags.obj")) + " --level 1 -o " + sh(tmp("tags1.obj")));
    const std::string level1 = readFile(tmp("tags1.obj"));
    EXPECT_TRUE(contains(level1, " 1.5\n")) << "no corner tag of sharpness 1.5";
    size_t holes = 0;
    for (size_t at = level1.find("\nt hole 1/0/0 "); at != std::string::npos; at = level1.find("\nt hole 1/0/0 ", at + 1)) ++holes;
    EXPECT_EQ(holes, 4u);
    expectSuccess("refine " + sh(tmp("tags1.obj")) + " --level 1 -o " + sh(tmp("tags2.obj")));
    const std::string level2 = readFile(tmp("tags2.obj"));
    EXPECT_TRUE(contains(level2, "\nt corner 1/1/0 ")) << "the 0.5 left after two levels";
    expectSuccess("refine " + sh(tmp("tags2.obj")) + " --level 1 -o " + sh(tmp("tags3.obj")));
    EXPECT_FALSE(contains(readFile(tmp("tags3.obj")), "\nt corner ")) << "sharpness 2.5 lasts three levels";
    expectSuccess("limit " + sh(tmp("tags1.obj")) + " --tess 2 -o " + sh(tmp("tags1_limit.obj")));
}

TEST_F(Cli, EvalOnAHoleNamesTheLineOfTheLocation) {
    writeFile(tmp("locs_hole.txt"), "14 0.5 0.5\n# a comment\n0 0.5 0.5\n");
    checkFailure(run("eval " + sh(dataMesh("grid_open_6x5.obj")) + " --boundary-interpolation none --at " +
                     sh(tmp("locs_hole.txt")) + " -o " + sh(tmp("hole_out.txt"))),
                 1, {"locs_hole.txt:3:", "not on the limit surface", "face 0 touches the boundary at vertex 0"});
    EXPECT_FALSE(fs::exists(tmp("hole_out.txt")));
}

TEST_F(Cli, GarbageNeverCrashes) {
    const std::string bin = tmp("garbage.obj");
    std::string bytes;
    std::mt19937 rng(7);
    for (int k = 0; k < 4096; ++k) bytes += static_cast<char>(rng() & 0xff);
    writeFile(bin, bytes);
    for (const std::string& cmd : {"info " + sh(bin), "info " + sh(bin) + " --json",
                                   "refine " + sh(bin) + " --level 2 -o " + sh(tmp("g.obj")),
                                   "stencils " + sh(bin) + " --level 1 --factorize",
                                   "eval " + sh(bin) + " --at " + sh(bin) + " -o " + sh(tmp("g.txt")),
                                   "eval " + sh(dataMesh("cube.obj")) + " --at " + sh(bin) + " -o " +
                                       sh(tmp("g.txt")),
                                   "limit " + sh(bin) + " --tess 2 -o " + sh(tmp("g.obj"))}) {
        Result r = run(cmd);
        EXPECT_EQ(r.status, 1) << cmd << ": " << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    }
    // An empty and a comment-only file are not crashes either (whatever they are judged to be).
    const std::string empty = tmp("empty.obj");
    writeFile(empty, "# nothing\n");
    for (const std::string& cmd : {"info " + sh(empty), "refine " + sh(empty) + " --level 1 -o " +
                                                             sh(tmp("e.obj"))}) {
        Result r = run(cmd);
        EXPECT_TRUE(r.status == 0 || r.status == 1) << cmd << ": " << r.status << " " << r.err;
    }
}

}  // namespace
