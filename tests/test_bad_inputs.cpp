// The bad-input catalogue (tests/bad_inputs/, written by make_bad_inputs.py): every file is run
// through the tool as `hnuss info FILE` and `hnuss refine FILE --level 2 -o OUT`, and must give
// the exit status and message words that tests/bad_inputs/expected.txt lists for it: on failure
// nothing on stdout and exactly one stderr line "hnuss: ..." (the CLI contract), on success no
// stderr at all. Every file of the directory must be listed for both commands, so a new bad
// input cannot be added without saying what hnuss does with it.
//
// The inputs kept from fuzzing (tests/fuzz_regressions/) go through the same two commands: they
// must never crash, and fail, if at all, with status 1 and one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace {

using namespace hnuss::test;

struct Expectation {
    int line = 0;  // in expected.txt
    std::string file, command;
    int status = 0;
    std::vector<std::string> words;
};

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(s);
    while (std::getline(in, part, sep)) parts.push_back(trim(part));
    if (!s.empty() && s.back() == sep) parts.push_back("");
    return parts;
}

// expected.txt: "FILE | COMMAND | STATUS | WORD; WORD; ..." with COMMAND info, refine or *.
std::vector<Expectation> readManifest(const fs::path& path) {
    std::vector<Expectation> out;
    std::istringstream in(readFile(path));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        line = trim(line);
        if (line.empty() || line[0] == '#') continue;
        const auto fields = split(line, '|');
        if (fields.size() != 4) {
            ADD_FAILURE() << path << ":" << n << ": expected 4 fields separated by '|': " << line;
            continue;
        }
        std::vector<std::string> commands;
        if (fields[1] == "*")
            commands = {"info", "refine"};
        else if (fields[1] == "info" || fields[1] == "refine")
            commands = {fields[1]};
        else
            ADD_FAILURE() << path << ":" << n << ": unknown command '" << fields[1] << "'";
        for (const auto& c : commands) {
            Expectation e;
            e.line = n;
            e.file = fields[0];
            e.command = c;
            e.status = std::atoi(fields[2].c_str());
            for (const auto& w : split(fields[3], ';'))
                if (!w.empty()) e.words.push_back(w);
            out.push_back(e);
        }
    }
    return out;
}

class BadInputs : public CliTest {
protected:
    Result runCommand(const std::string& command, const fs::path& file) {
        if (command == "info") return run("info " + sh(file.string()));
        return run("refine " + sh(file.string()) + " --level 2 -o " + sh(tmp("out.obj")));
    }
};

TEST_F(BadInputs, EveryFileGivesItsExpectedStatusAndMessage) {
    const fs::path dir = fs::path(kSourceDir) / "tests" / "bad_inputs";
    const auto expectations = readManifest(dir / "expected.txt");
    ASSERT_FALSE(expectations.empty());
    std::map<std::string, std::set<std::string>> listed;
    for (const Expectation& e : expectations) {
        SCOPED_TRACE("expected.txt:" + std::to_string(e.line) + ": hnuss " + e.command + " " + e.file);
        if (!listed[e.file].insert(e.command).second) ADD_FAILURE() << "listed twice";
        const fs::path file = dir / e.file;
        if (!fs::exists(file)) {
            ADD_FAILURE() << file << " does not exist (python3 tests/bad_inputs/make_bad_inputs.py)";
            continue;
        }
        const Result r = runCommand(e.command, file);
        if (e.status == 0) {
            EXPECT_EQ(r.status, 0) << "stderr: " << r.err;
            EXPECT_EQ(r.err, "");
            for (const auto& w : e.words) EXPECT_TRUE(contains(r.out, w)) << "'" << w << "' not in: " << r.out;
        } else {
            checkFailure(r, e.status, e.words);
        }
        fs::remove(tmp("out.obj"));
    }
    // Completeness: each file of the catalogue has an expectation for both commands.
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name == "expected.txt" || name == "make_bad_inputs.py") continue;
        for (const char* c : {"info", "refine"})
            EXPECT_TRUE(listed[name].count(c)) << name << ": no expectation for '" << c << "' in expected.txt";
    }
}

TEST_F(BadInputs, FuzzRegressionsNeverCrashTheTool) {
    const fs::path dir = fs::path(kSourceDir) / "tests" / "fuzz_regressions";
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().filename() == "README.md") continue;
        ++files;
        for (const char* c : {"info", "refine"}) {
            SCOPED_TRACE(std::string("hnuss ") + c + " " + entry.path().string());
            const Result r = runCommand(c, entry.path());
            EXPECT_TRUE(r.status == 0 || r.status == 1) << "status " << r.status << ", stderr: " << r.err;
            if (r.status == 1) checkFailure(r, 1, {});
            else EXPECT_EQ(r.err, "");
            fs::remove(tmp("out.obj"));
        }
    }
    EXPECT_GT(files, 0);
}

}  // namespace
