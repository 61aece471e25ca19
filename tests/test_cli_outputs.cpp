// Outputs of the command-line tool are never written in place (examples/common/output_file.h):
// a failed or killed command leaves the target as it was, a symbolic link stays a link, two runs
// writing one path leave one complete file, and a refined mesh that was cut short is refused when
// it is read back (its first line gives the counts, its last line ends it).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli_support.h"

using namespace hnuss::test;

namespace {

class CliOutputs : public CliTest {
protected:
    // Files in the test's folder whose name marks them as an output's temporary file.
    int temporaries() const {
        int n = 0;
        for (const auto& e : fs::directory_iterator(dir))
            n += e.path().filename().string().find(".hnuss-") != std::string::npos;
        return n;
    }
    // The cube with every coordinate scaled to +-1.7e308: it reads and refines, but the limit's
    // derivatives (weights of magnitude above 1) overflow, after the output was opened.
    std::string hugeCube(const std::string& name) const {
        std::string text = readFile(dataMesh("cube.obj")), out;
        size_t from = 0;
        while (from < text.size()) {
            const size_t end = text.find('\n', from);
            std::string line = text.substr(from, end - from);
            if (line.compare(0, 2, "v ") == 0) {
                double x = 0, y = 0, z = 0;
                std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
                char buf[128];
                std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g", x * 1.7e308, y * 1.7e308, z * 1.7e308);
                line = buf;
            }
            out += line + "\n";
            from = end == std::string::npos ? text.size() : end + 1;
        }
        writeFile(tmp(name), out);
        return tmp(name);
    }
    // Runs a shell command line (for what CliTest::run cannot express); the exit status, -1 if
    // killed by a signal.
    static int shell(const std::string& line) {
        const int w = std::system(line.c_str());
        return (w != -1 && WIFEXITED(w)) ? WEXITSTATUS(w) : -1;
    }
};

TEST_F(CliOutputs, AFailedRefineLeavesItsInputAsItWas) {
    // Refused by the memory budget once the mesh is read; the output is the input.
    const std::string mesh = tmp("cube.obj");
    fs::copy_file(dataMesh("cube.obj"), mesh);
    const std::string before = readFile(mesh);
    expectFailure("refine " + sh(mesh) + " --level 11 -o " + sh(mesh), 1, {"level 11"});
    EXPECT_EQ(readFile(mesh), before);
    EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutputs, AFailedEvalLeavesItsLocationsAsTheyWere) {
    const std::string mesh = hugeCube("cube.obj"), locs = tmp("locs.txt");
    writeFile(locs, "0 0.5 0.5\n");
    expectFailure("eval " + sh(mesh) + " --at " + sh(locs) + " --derivs -o " + sh(locs), 1,
                  {"locs.txt:1", "not finite"});
    EXPECT_EQ(readFile(locs), "0 0.5 0.5\n");
    EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutputs, ALinkedOutputReplacesTheFileAndKeepsTheLink) {
    const fs::path real = dir / "real.obj", link = dir / "link.obj";
    writeFile(real, "old\n");
    std::error_code ec;
    fs::create_symlink(real.filename(), link, ec);  // relative, as links usually are
    if (ec) GTEST_SKIP() << "cannot create a symbolic link: " << ec.message();
    expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(link.string()));
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(readFile(real).compare(0, 9, "# hnuss: "), 0) << readFile(real).substr(0, 80);
    // A failure through the link leaves the file it names alone.
    const std::string written = readFile(real);
    expectFailure("refine " + sh(dataMesh("cube.obj")) + " --level 11 -o " + sh(link.string()), 1, {"level 11"});
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(readFile(real), written);
    EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutputs, PermissionsOfAnExistingOutputAreKeptAndNewOnesFollowTheUmask) {
    const std::string kept = tmp("kept.obj"), fresh = tmp("fresh.obj");
    writeFile(kept, "old\n");
    fs::permissions(kept, fs::perms::owner_read | fs::perms::owner_write);
    expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(kept));
    EXPECT_EQ(fs::status(kept).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
    expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 1 -o " + sh(fresh));
    const mode_t mask = ::umask(0);
    ::umask(mask);
    EXPECT_EQ(static_cast<mode_t>(fs::status(fresh).permissions() & fs::perms::all), 0666 & ~mask);
}

TEST_F(CliOutputs, AKilledRunLeavesTheTargetWhole) {
    // A file-size limit kills the process (SIGXFSZ) in the middle of writing a level-3 cube.
    const std::string out = tmp("out.obj");
    writeFile(out, "old\n");
    const int status = shell("ulimit -f 8; exec " + sh(kCli) + " refine " + sh(dataMesh("cube.obj")) +
                             " --level 4 -o " + sh(out) + " >/dev/null 2>&1");
    EXPECT_NE(status, 0);
    EXPECT_EQ(readFile(out), "old\n");
}

TEST_F(CliOutputs, TwoRunsWritingOnePathLeaveOneCompleteFile) {
    const std::string out = tmp("out.obj"), cube = sh(dataMesh("cube.obj"));
    const std::string cli = sh(kCli);
    // Written in place, the shorter level-4 file overwrote the start of the level-5 one.
    ASSERT_EQ(shell("(" + cli + " refine " + cube + " --level 5 -o " + sh(out) + " & " + cli + " refine " + cube +
                    " --level 4 -o " + sh(out) + " & wait) >/dev/null 2>&1"),
              0);
    const Result r = expectSuccess("info " + sh(out));
    EXPECT_TRUE(contains(r.out, "vertices")) << r.out;
    EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutputs, ARefinedMeshCutShortIsRefusedWhenRead) {
    const std::string full = tmp("full.obj");
    expectSuccess("refine " + sh(dataMesh("cube.obj")) + " --level 2 -o " + sh(full));
    const std::string text = readFile(full);
    ASSERT_EQ(text.compare(0, 9, "# hnuss: "), 0);
    // Cut inside the tags: without the end line the reader would take missing strips as 1.
    const size_t tags = text.find("\nt interval");
    ASSERT_NE(tags, std::string::npos);
    const size_t cut = text.find('\n', tags + (text.size() - tags) / 2) + 1;
    writeFile(tmp("cut.obj"), text.substr(0, cut));
    expectFailure("info " + sh(tmp("cut.obj")), 1, {"cut.obj", "cut short"});
    // One tag line removed but the end line kept: the counts of the first line disagree.
    std::string missing = text;
    const size_t line = missing.find("t interval");
    missing.erase(line, missing.find('\n', line) + 1 - line);
    writeFile(tmp("missing.obj"), missing);
    expectFailure("info " + sh(tmp("missing.obj")), 1, {"missing.obj:1", "interval tags"});
    // Anything after the end line.
    writeFile(tmp("after.obj"), text + "v 0 0 0\n");
    expectFailure("info " + sh(tmp("after.obj")), 1, {"after.obj", "after the end line"});
    // The complete file reads back.
    expectSuccess("info " + sh(full));
}

}  // namespace

namespace {

TEST_F(CliOutputs, JsonStaysValidForFileNamesThatAreNotUtf8) {
    // "café.obj" in Latin-1 (0xE9) next to "ü.obj" in UTF-8: the first byte becomes U+FFFD, the
    // second name is kept; nothing else of the output changes.
    const std::string latin1 = tmp("caf\xe9.obj"), utf8 = tmp("\xc3\xbc.obj");
    fs::copy_file(dataMesh("cube.obj"), latin1);
    fs::copy_file(dataMesh("cube.obj"), utf8);
    const Result a = expectSuccess("info " + sh(latin1) + " --json");
    EXPECT_TRUE(contains(a.out, "caf\\ufffd.obj")) << a.out.substr(0, 200);
    for (unsigned char c : a.out) EXPECT_LT(c, 0x80) << "a raw non-ASCII byte in: " << a.out.substr(0, 200);
    const Result b = expectSuccess("info " + sh(utf8) + " --json");
    EXPECT_TRUE(contains(b.out, "\xc3\xbc.obj")) << b.out.substr(0, 200);
}

}  // namespace
