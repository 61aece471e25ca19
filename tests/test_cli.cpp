// End-to-end tests of the `hnuss` command-line tool: runs the built binary on the meshes of
// examples/data and on bad inputs written to a temporary directory, and checks exit statuses
// (0 ok, 1 input/computation error, 2 bad usage), one-line messages that name the problem, and
// that `refine` output reloads.
//
// The binary: HNUSS_CLI_PATH if defined, else HNUSS_CLI (tests/CMakeLists.txt defines it when
// the tool is built), else "${HNUSS_SOURCE_DIR}/build/hnuss" (skipped if that does not exist).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef _WIN32
#include <sys/wait.h>
#include <unistd.h>
#endif

namespace fs = std::filesystem;

namespace {

#ifdef HNUSS_SOURCE_DIR
const std::string kSourceDir = HNUSS_SOURCE_DIR;
#else
const std::string kSourceDir = ".";
#endif

#if defined(HNUSS_CLI_PATH)
const std::string kCli = HNUSS_CLI_PATH;
const bool kCliConfigured = true;
#elif defined(HNUSS_CLI)
const std::string kCli = HNUSS_CLI;
const bool kCliConfigured = true;
#else
const std::string kCli = kSourceDir + "/build/hnuss";
const bool kCliConfigured = false;
#endif

std::string dataMesh(const std::string& name) { return kSourceDir + "/examples/data/" + name; }

// Single-quoted for /bin/sh.
std::string sh(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

struct Result {
    int status = -1;      // exit status; -1 if the process did not exit normally (signal)
    std::string out, err;
};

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

class Cli : public ::testing::Test {
protected:
    fs::path dir;

    void SetUp() override {
#ifdef _WIN32
        GTEST_SKIP() << "the CLI tests use /bin/sh redirection";
#else
        if (!fs::exists(kCli)) {
            if (kCliConfigured) FAIL() << "hnuss tool not found at " << kCli;
            GTEST_SKIP() << "hnuss tool not built (" << kCli << ")";
        }
        std::random_device rd;
        dir = fs::temp_directory_path() /
              ("hnuss_test_cli_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
        fs::create_directories(dir);
#endif
    }

    void TearDown() override {
        std::error_code ec;
        if (!dir.empty()) fs::remove_all(dir, ec);
    }

    std::string tmp(const std::string& name) const { return (dir / name).string(); }

    // Runs `hnuss ARGS` (ARGS already quoted for the shell where needed).
    Result run(const std::string& args) {
        Result r;
#ifndef _WIN32
        const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
        const std::string cmd =
            sh(kCli) + " " + args + " >" + sh(out.string()) + " 2>" + sh(err.string()) + " </dev/null";
        const int w = std::system(cmd.c_str());
        r.status = (w != -1 && WIFEXITED(w)) ? WEXITSTATUS(w) : -1;
        r.out = readFile(out);
        r.err = readFile(err);
#else
        (void)args;
#endif
        return r;
    }

    // A failure: the given status, nothing on stdout, exactly one line "hnuss: ..." on stderr
    // that contains every one of `names`.
    static void checkFailure(const Result& r, int status, const std::vector<std::string>& names) {
        EXPECT_EQ(r.status, status) << "stderr: " << r.err;
        EXPECT_EQ(r.out, "");
        EXPECT_EQ(r.err.compare(0, 7, "hnuss: "), 0) << "stderr: " << r.err;
        ASSERT_FALSE(r.err.empty());
        EXPECT_EQ(r.err.back(), '\n');
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
        for (const auto& n : names) EXPECT_TRUE(contains(r.err, n)) << "'" << n << "' not in: " << r.err;
    }
    void expectFailure(const std::string& args, int status, const std::vector<std::string>& names) {
        SCOPED_TRACE("hnuss " + args);
        checkFailure(run(args), status, names);
    }

    Result expectSuccess(const std::string& args) {
        SCOPED_TRACE("hnuss " + args);
        Result r = run(args);
        EXPECT_EQ(r.status, 0) << "stderr: " << r.err;
        EXPECT_EQ(r.err, "");
        return r;
    }
};

// --- help -----------------------------------------------------------------------------------

TEST_F(Cli, HelpListsCommandsAndSchemeFlags) {
    for (const char* form : {"--help", "help", "-h"}) {
        Result r = expectSuccess(form);
        for (const char* word : {"info", "refine", "eval", "limit", "stencils", "bench", "--alpha",
                                 "corrected", "printed", "--first-level", "section3", "default"})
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
}

// --- info -----------------------------------------------------------------------------------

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

// --- not implemented yet --------------------------------------------------------------------

TEST_F(Cli, PendingCommandsExit2) {
    expectFailure("eval " + sh(dataMesh("cube.obj")), 2, {"'eval' is not implemented yet"});
    expectFailure("limit " + sh(dataMesh("cube.obj")) + " --tess 4 -o x.obj", 2,
                  {"'limit' is not implemented yet"});
    expectFailure("bench", 2, {"'bench' is not implemented yet"});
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

TEST_F(Cli, UnwritableOutput) {
    const std::string out = (dir / "no_such_dir" / "out.obj").string();
    expectFailure("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(out), 1, {out});
}

TEST_F(Cli, RefinementErrorNamesTheMesh) {
    // A boundary vertex of valence 4 (three quads fanned around it): not supported by the rules
    // (yet), so refine must fail cleanly, naming the file.
    const std::string fan = tmp("fan.obj");
    writeFile(fan,
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 1 0\nv -1 0 0\nv -1 -1 0\nv 0 -1 0\n"
              "f 1 2 3 4\nf 1 4 5 6\nf 1 6 7 8\n");
    const std::string out = tmp("fan1.obj");
    Result r = run("refine " + sh(fan) + " --level 1 -o " + sh(out));
    if (r.status == 0) return;  // boundary EPs are supported now
    checkFailure(r, 1, {"fan.obj"});
    EXPECT_FALSE(fs::exists(out)) << "a failed refine left its output behind";
}

TEST_F(Cli, GarbageNeverCrashes) {
    const std::string bin = tmp("garbage.obj");
    std::string bytes;
    std::mt19937 rng(7);
    for (int k = 0; k < 4096; ++k) bytes += static_cast<char>(rng() & 0xff);
    writeFile(bin, bytes);
    for (const std::string& cmd : {"info " + sh(bin), "info " + sh(bin) + " --json",
                                   "refine " + sh(bin) + " --level 2 -o " + sh(tmp("g.obj")),
                                   "stencils " + sh(bin) + " --level 1 --factorize"}) {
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
