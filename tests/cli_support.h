#pragma once
// What the tests that run the `hnuss` tool share (test_cli.cpp, test_bad_inputs.cpp): where the
// binary is, shell quoting, files, and the CliTest fixture that runs `hnuss ARGS` in a temporary
// directory and checks the CLI contract (exit status, nothing on stdout, exactly one stderr line
// "hnuss: ..." naming the problem).
//
// The binary: HNUSS_CLI_PATH if defined, else HNUSS_CLI (tests/CMakeLists.txt defines it when
// the tool is built), else "${HNUSS_SOURCE_DIR}/build/hnuss" (skipped if that does not exist).
#include <gtest/gtest.h>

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

namespace hnuss::test {

namespace fs = std::filesystem;

#ifdef HNUSS_SOURCE_DIR
inline const std::string kSourceDir = HNUSS_SOURCE_DIR;
#else
inline const std::string kSourceDir = ".";
#endif

#if defined(HNUSS_CLI_PATH)
inline const std::string kCli = HNUSS_CLI_PATH;
inline const bool kCliConfigured = true;
#elif defined(HNUSS_CLI)
inline const std::string kCli = HNUSS_CLI;
inline const bool kCliConfigured = true;
#else
inline const std::string kCli = kSourceDir + "/build/hnuss";
inline const bool kCliConfigured = false;
#endif

inline std::string dataMesh(const std::string& name) { return kSourceDir + "/examples/data/" + name; }

// Single-quoted for /bin/sh.
inline std::string sh(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

inline std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

inline bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

struct Result {
    int status = -1;      // exit status; -1 if the process did not exit normally (signal)
    std::string out, err;
};

class CliTest : public ::testing::Test {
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

    // Success with one warning line on stderr that names all of `words` (nothing else there).
    Result expectSuccessWithWarning(const std::string& args, const std::vector<std::string>& words) {
        SCOPED_TRACE("hnuss " + args);
        Result r = run(args);
        EXPECT_EQ(r.status, 0) << "stderr: " << r.err;
        EXPECT_EQ(r.err.rfind("hnuss: warning: ", 0), 0u) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
        for (const auto& w : words) EXPECT_TRUE(contains(r.err, w)) << "'" << w << "' not in: " << r.err;
        return r;
    }

    Result expectSuccess(const std::string& args) {
        SCOPED_TRACE("hnuss " + args);
        Result r = run(args);
        EXPECT_EQ(r.status, 0) << "stderr: " << r.err;
        EXPECT_EQ(r.err, "");
        return r;
    }
};

}  // namespace hnuss::test
