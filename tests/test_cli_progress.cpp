// The progress line of long operations: printed as lines on stderr with --progress where stderr
// is not a terminal, and nothing without it (every other CLI test checks that stderr is empty).
#include <gtest/gtest.h>

#include <string>

#include "cli_support.h"

using namespace hnuss::test;

namespace {

using CliProgress = CliTest;

TEST_F(CliProgress, ForcedProgressGoesToStderrAndNothingElseChanges) {
    const std::string cube = sh(dataMesh("cube.obj"));
    const Result quiet = expectSuccess("refine " + cube + " --level 3 -o " + sh(tmp("a.obj")));
    const Result shown = run("refine " + cube + " --level 3 -o " + sh(tmp("b.obj")) + " --progress");
    EXPECT_EQ(shown.status, 0) << shown.err;
    EXPECT_EQ(shown.err.find("hnuss refine: level 1 of 3, "), 0u) << shown.err;
    EXPECT_EQ(readFile(tmp("a.obj")), readFile(tmp("b.obj")));
    const Result limit = run("limit " + cube + " --tess 4 -o " + sh(tmp("c.obj")) + " --progress");
    EXPECT_EQ(limit.status, 0) << limit.err;
    EXPECT_TRUE(contains(limit.err, "hnuss limit: faces 0 to ")) << limit.err;
    EXPECT_TRUE(contains(expectSuccess("--help").out, "--progress"));
}

}  // namespace
