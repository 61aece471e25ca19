// Every input kept in tests/fuzz_regressions/ (crashes, timeouts and oracle failures that the
// fuzzers of fuzz/ found, after their fix) and every bundled mesh and bad input, run through the
// fuzz targets' own bodies (fuzz/fuzz_targets.h): in the normal build they check the oracles,
// in the sanitizer build also memory and UB. A refusal (far::Error) is fine; any other exception
// (an OracleFailure included) fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

#ifdef HNUSS_SOURCE_DIR
const fs::path kSourceDir = HNUSS_SOURCE_DIR;
#else
const fs::path kSourceDir = ".";
#endif

std::vector<fs::path> filesIn(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string bytesOf(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void runBoth(const fs::path& file) {
    SCOPED_TRACE(file.string());
    const std::string bytes = bytesOf(file);
    const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
    EXPECT_NO_THROW(hnuss::fuzz::runObjReader(data, bytes.size()));
    EXPECT_NO_THROW(hnuss::fuzz::runPipeline(data, bytes.size()));
}

}  // namespace

TEST(FuzzRegressions, KeptInputsPassTheFuzzTargets) {
    const auto files = filesIn(kSourceDir / "tests" / "fuzz_regressions");
    EXPECT_FALSE(files.empty());
    for (const auto& f : files) runBoth(f);
}

TEST(FuzzRegressions, SeedCorpusPassesTheFuzzTargets) {
    // The seeds .ci/run gives the fuzzers: accepted meshes must pass every oracle.
    for (const char* dir : {"examples/data", "tests/bad_inputs", "fuzz/seeds"})
        for (const auto& f : filesIn(kSourceDir / dir)) runBoth(f);
}

TEST(FuzzRegressions, BundledMeshesAreAcceptedByThePipeline) {
    // Guards the oracles against vacuity: meshes within the pipeline target's caps must go all
    // the way through (a cap or check that refused everything would make fuzzing pointless).
    for (const char* name : {"cube.obj", "closed_ep56.obj", "grid_open_6x5.obj", "nonquad.obj",
                             "square_val5_nonuniform.obj"}) {
        const std::string bytes = bytesOf(kSourceDir / "examples" / "data" / name);
        EXPECT_TRUE(hnuss::fuzz::runPipeline(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()))
            << name;
    }
    // The fold guard's path: its blends go through the whole pipeline. The input's size picks
    // the rule and alpha (fuzz_targets.cpp): a comment of 0-3 characters reaches all four.
    const std::string fan = bytesOf(kSourceDir / "fuzz" / "seeds" / "uneven_fan_11.obj");
    for (const std::string pad : {"", "#", "##", "###"}) {
        const std::string bytes = fan + pad;
        EXPECT_LE(bytes.size(), hnuss::fuzz::kMaxPipelineInputBytes);
        EXPECT_TRUE(hnuss::fuzz::runPipeline(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()))
            << "uneven_fan_11.obj + '" << pad << "'";
    }
}
