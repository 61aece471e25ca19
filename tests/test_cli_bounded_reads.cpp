// Every read of the command-line tool is bounded: a file of locations without a newline
// (/dev/zero, one huge line) is refused after 4096 bytes, and an endless stream of locations
// once their list would pass the memory budget, each with one line naming the input and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli_support.h"

using namespace hnuss::test;

namespace {

using CliBoundedReads = CliTest;

TEST_F(CliBoundedReads, AFileWithoutNewlinesIsRefusedAtOnce) {
    // Before: /dev/zero was read into memory up to 1 GiB and then reported as "read failed".
    expectFailure("eval " + sh(dataMesh("cube.obj")) + " --at /dev/zero -o " + sh(tmp("out.txt")), 1,
                  {"/dev/zero:1", "line longer than 4096 bytes"});
    writeFile(tmp("long.txt"), "0 0.5 0.5\n" + std::string(1 << 20, '0'));
    expectFailure("eval " + sh(dataMesh("cube.obj")) + " --at " + sh(tmp("long.txt")) + " -o " + sh(tmp("out.txt")), 1,
                  {"long.txt:2", "line longer than 4096 bytes"});
}

TEST_F(CliBoundedReads, LocationsBeyondTheMemoryBudgetAreRefused) {
    // 2^20 locations need 28 MiB of list: refused under a budget of 0.01 GiB (10.7 MB, 383479
    // locations of 28 bytes), naming the first line beyond it.
    std::string text;
    for (int i = 0; i < (1 << 20); ++i) text += "0 0.5 0.5\n";
    writeFile(tmp("many.txt"), text);
    expectFailure("eval " + sh(dataMesh("cube.obj")) + " --at " + sh(tmp("many.txt")) + " -o /dev/null --memory-budget 0.01",
                  1, {"many.txt:383480", "more than 383479 locations", "--memory-budget"});
}

TEST_F(CliBoundedReads, BlankLinesAndCommentsStillCount) {
    writeFile(tmp("locs.txt"), "\n# a comment\n0 0.5 0.5\r\n\n");
    const Result r = expectSuccess("eval " + sh(dataMesh("cube.obj")) + " --at " + sh(tmp("locs.txt")) + " -o -");
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

}  // namespace
