// --memory-budget bounds the whole command, not the Refiner alone: a `hnuss refine` that is
// accepted peaks below its budget (its input points, its mesh and its refined points count too).
// The budget at which refine starts to accept is found by bisection; every accepted run's peak
// resident size (wait4's ru_maxrss of that child alone) must stay under the budget it was given,
// and every refused run must say so in one line. Before, a 1000 x 1000 grid to level 1 under a
// budget of 1.765 GiB peaked at 1.82 GiB (the control mesh was copied into the Refiner and the
// refined points were not counted); on this test's 400 x 400 grid, 0.286 GiB peaked at 0.303.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cli_support.h"

#ifndef _WIN32
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

using namespace hnuss::test;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // shadow memory and quarantines are not the program's memory
#else
constexpr bool kSanitized = false;
#endif

using CliMemoryBudget = CliTest;

std::string gridObj(int n) {
    std::string text;
    text.reserve(size_t(n + 1) * (n + 1) * 16 + size_t(n) * n * 32);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) text += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i + 1;
            text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + n + 2) + " " +
                    std::to_string(a + n + 1) + "\n";
        }
    return text;
}

struct Measured {
    int status = -1;
    long peakKiB = 0;
    std::string err;
};

#ifndef _WIN32
// Runs the tool in a child of its own and returns that child's peak resident size.
Measured runMeasured(const std::vector<std::string>& argv, const std::string& errPath) {
    Measured m;
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::FILE* err = std::freopen(errPath.c_str(), "w", stderr);
        std::FILE* out = std::freopen("/dev/null", "w", stdout);
        if (!err || !out) ::_exit(127);
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    int status = 0;
    struct rusage usage {};
    if (pid > 0 && ::wait4(pid, &status, 0, &usage) == pid) {
        m.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        m.peakKiB = usage.ru_maxrss;
    }
    m.err = readFile(errPath);
    return m;
}
#endif

TEST_F(CliMemoryBudget, AnAcceptedRefinePeaksBelowItsBudget) {
#ifdef _WIN32
    GTEST_SKIP() << "uses fork and wait4";
#else
    if (kSanitized) GTEST_SKIP() << "resident size under a sanitizer is not the program's memory";
    writeFile(tmp("grid.obj"), gridObj(400));
    double refused = 0.01, accepted = 2.0;  // GiB
    int acceptedRuns = 0;
    for (int step = 0; step < 9; ++step) {  // to within 0.004 GiB of where refusals end
        const double budget = (refused + accepted) / 2;
        char arg[32];
        std::snprintf(arg, sizeof arg, "%.4f", budget);
        const Measured m = runMeasured({kCli, "refine", tmp("grid.obj"), "--level", "1", "-o", "/dev/null",
                                        "--memory-budget", arg},
                                       tmp("stderr.txt"));
        SCOPED_TRACE(std::string("--memory-budget ") + arg);
        if (m.status == 0) {
            const double peakGiB = double(m.peakKiB) / (1 << 20);
            EXPECT_LE(peakGiB, budget) << "peak " << m.peakKiB << " KiB";
            accepted = budget;
            ++acceptedRuns;
        } else {
            EXPECT_EQ(m.status, 1) << m.err;
            EXPECT_TRUE(contains(m.err, "above the memory budget")) << m.err;
            EXPECT_EQ(m.err.find('\n'), m.err.size() - 1) << m.err;
            refused = budget;
        }
    }
    EXPECT_GT(acceptedRuns, 0);
    EXPECT_GT(refused, 0.01) << "nothing was refused: the budget was never the limit";
    // The estimate is meant to be close, not just safe: the run peaks at about 0.28 GiB, so the
    // tightest budget it is accepted under should be well below twice that.
    EXPECT_LT(accepted, 0.6) << "the estimate is far above what a 400 x 400 grid at level 1 needs";
#endif
}

}  // namespace
