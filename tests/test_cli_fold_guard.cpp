// The fold guard through the command-line tool (issue 13): on by default for section42, a warning
// per blended EP, --fold-guard off to build the rule as it is.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.h"
#include "examples/shape/shape_corpus.h"
#include "far/mesh.h"
#include "far/obj_io.h"

using namespace hnuss::test;

namespace {

class CliFoldGuard : public CliTest {
protected:
    // An open fan of valence 24 with spokes at uneven angles and uniform intervals: the Section
    // 4.2 rule folds the surface around its EP (tests/test_folds.cpp).
    std::string unevenFan() {
        const CorpusMesh fan = makeCapFan(24, 4, 1, 0.5, 6, true);
        const std::string path = tmp("uneven_fan.obj");
        std::ofstream out(path);
        hnuss::far::writeObj(out, hnuss::far::Mesh::fromDescriptor(fan.topology), fan.positions);
        return path;
    }
};

TEST_F(CliFoldGuard, BlendedEpsAreWarnedAboutOnEveryCommand) {
    const std::string mesh = unevenFan(), out = tmp("x.obj");
    writeFile(tmp("locs.txt"), "0 0.5 0.5\n");
    for (const std::string& cmd : {"refine " + sh(mesh) + " --level 1 -o " + sh(out),
                                   "stencils " + sh(mesh) + " --level 1",
                                   "eval " + sh(mesh) + " --at " + sh(tmp("locs.txt")) + " -o " + sh(tmp("x.txt")),
                                   "limit " + sh(mesh) + " --tess 2 -o " + sh(out)}) {
        SCOPED_TRACE(cmd);
        const Result r = run(cmd);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(contains(r.err, "warning: uneven_fan.obj: vertex 0: fold guard: the Section 4.2 rule folds"))
            << r.err;
        EXPECT_TRUE(contains(r.err, "of the Section 3 rule")) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line per EP: " << r.err;
        expectSuccess(cmd + " --fold-guard off");  // no warning at all
    }
}

TEST_F(CliFoldGuard, OffBuildsTheRuleAsItIs) {
    const std::string mesh = unevenFan();
    run("refine " + sh(mesh) + " --level 1 -o " + sh(tmp("on.obj")));
    expectSuccess("refine " + sh(mesh) + " --level 1 --fold-guard off -o " + sh(tmp("off.obj")));
    expectSuccess("refine " + sh(mesh) + " --level 1 --first-level section3 -o " + sh(tmp("s3.obj")));
    const std::string on = readFile(tmp("on.obj")), off = readFile(tmp("off.obj")), s3 = readFile(tmp("s3.obj"));
    EXPECT_NE(on, off);
    EXPECT_NE(on, s3);
    // A mesh where nothing folds is the same either way.
    expectSuccess("refine " + sh(dataMesh("closed_ep56.obj")) + " --level 2 -o " + sh(tmp("a.obj")));
    expectSuccess("refine " + sh(dataMesh("closed_ep56.obj")) + " --level 2 --fold-guard off -o " + sh(tmp("b.obj")));
    EXPECT_EQ(readFile(tmp("a.obj")), readFile(tmp("b.obj")));
}

TEST_F(CliFoldGuard, BadValueIsAUsageError) {
    expectFailure("info " + sh(dataMesh("cube.obj")) + " --fold-guard maybe", 2,
                  {"--fold-guard", "'maybe'", "on|off"});
    const Result r = run("--help");
    EXPECT_TRUE(contains(r.out, "--fold-guard on|off")) << r.out;
}

}  // namespace
