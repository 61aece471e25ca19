// hnuss stencils MESH.obj --level N [--factorize] [--json]: sizes of the stencil tables.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "far/error.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "examples/common/json.h"

namespace hnuss::cli {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct TableStats {
    int level = 0;
    int sources = 0;
    int stencils = 0;
    int64_t weights = 0;
    double averageSize = 0;
    int maxSize = 0;
    int64_t bytesDouble = 0;
    int64_t bytesFloat = 0;
    double buildMs = 0;
};

TableStats stats(int level, const far::StencilTable<double>& t, double buildMs) {
    TableStats s;
    s.level = level;
    s.sources = t.numSources;
    s.stencils = t.numStencils();
    s.weights = t.numWeights();
    s.averageSize = s.stencils ? static_cast<double>(s.weights) / s.stencils : 0.0;
    s.maxSize = t.sizes.empty() ? 0 : *std::max_element(t.sizes.begin(), t.sizes.end());
    s.bytesDouble = t.byteSize();
    // convertTable<float> keeps every entry: the same arrays with 4-byte weights. Counted, not
    // built (building it took a second table's memory beside the budgeted one).
    s.bytesFloat = s.bytesDouble - static_cast<int64_t>(t.weights.size() * (sizeof(double) - sizeof(float)));
    s.buildMs = buildMs;
    return s;
}

void printText(const std::string& path, bool factorized, int level, const far::RefineOptions& o,
               const std::vector<TableStats>& rows) {
    if (rows.empty()) {
        std::cout << path << ": level 0 is the control mesh: no stencil tables\n";
        return;
    }
    std::cout << path << ": "
              << (factorized ? "level " + std::to_string(level) + " from the control vertices"
                             : "levels 1.." + std::to_string(level) + ", each from the previous")
              << " (alpha " << toString(o.alpha) << ", first-level "
              << toString(o.firstLevelRule) << ")\n";
    char line[256];
    std::snprintf(line, sizeof line, "%5s %10s %10s %12s %8s %6s %14s %14s %10s\n", "level",
                  "sources", "stencils", "weights", "avg", "max", "bytes(double)", "bytes(float)",
                  "build ms");
    std::cout << line;
    for (const auto& r : rows) {
        std::snprintf(line, sizeof line, "%5d %10d %10d %12lld %8.3f %6d %14lld %14lld %10.3f\n",
                      r.level, r.sources, r.stencils, static_cast<long long>(r.weights),
                      r.averageSize, r.maxSize, static_cast<long long>(r.bytesDouble),
                      static_cast<long long>(r.bytesFloat), r.buildMs);
        std::cout << line;
    }
    if (rows.size() > 1) {
        TableStats t;
        for (const auto& r : rows) {
            t.stencils += r.stencils;
            t.weights += r.weights;
            t.maxSize = std::max(t.maxSize, r.maxSize);
            t.bytesDouble += r.bytesDouble;
            t.bytesFloat += r.bytesFloat;
            t.buildMs += r.buildMs;
        }
        std::snprintf(line, sizeof line, "%5s %10s %10d %12lld %8.3f %6d %14lld %14lld %10.3f\n",
                      "total", "", t.stencils, static_cast<long long>(t.weights),
                      t.stencils ? static_cast<double>(t.weights) / t.stencils : 0.0, t.maxSize,
                      static_cast<long long>(t.bytesDouble), static_cast<long long>(t.bytesFloat),
                      t.buildMs);
        std::cout << line;
    }
}

void printJson(const std::string& path, bool factorized, int level, const far::RefineOptions& o,
               const std::vector<TableStats>& rows) {
    std::string s = "{\n";
    s += "  \"mesh\": " + jsonString(path) + ",\n";
    s += "  \"level\": " + std::to_string(level) + ",\n";
    s += std::string("  \"mode\": ") + (factorized ? "\"factorized\"" : "\"per-level\"") + ",\n";
    s += std::string("  \"options\": {\"alpha\": \"") + toString(o.alpha) +
         "\", \"firstLevel\": \"" + toString(o.firstLevelRule) + "\"},\n";
    s += "  \"tables\": [";
    for (size_t k = 0; k < rows.size(); ++k) {
        const auto& r = rows[k];
        s += (k ? ",\n    " : "\n    ");
        s += "{\"level\": " + std::to_string(r.level) + ", \"sources\": " +
             std::to_string(r.sources) + ", \"stencils\": " + std::to_string(r.stencils) +
             ", \"weights\": " + std::to_string(r.weights) +
             ", \"averageSize\": " + jsonShortNumber(r.averageSize) +
             ", \"maxSize\": " + std::to_string(r.maxSize) +
             ", \"bytesDouble\": " + std::to_string(r.bytesDouble) +
             ", \"bytesFloat\": " + std::to_string(r.bytesFloat) +
             ", \"buildMs\": " + jsonShortNumber(r.buildMs) + "}";
    }
    s += rows.empty() ? "]\n}\n" : "\n  ]\n}\n";
    std::cout << s;
}

int runStencils(const ParsedArgs& args) {
    const std::string& path = args.meshPath();
    const int level = args.level("--level");
    const bool factorize = args.has("--factorize");

    LoadedMesh m = loadMesh(path);
    const far::RefineOptions options = meshOptions(args, path, m);
    far::Refiner refiner(std::move(m.mesh), options);  // not copied: --memory-budget counts one
    std::vector<TableStats> rows;
    try {
        if (factorize) {
            // Build time: every level up to N and their composition into one table.
            const auto t0 = Clock::now();
            refiner.refineTo(level);
            far::StencilTable<double> t = refiner.factorizedTable(level);
            rows.push_back(stats(level, t, msSince(t0)));
        } else {
            // The whole request is checked before the first level; the check makes the hybrid
            // step, whose time is level 1's.
            const auto tCheck = Clock::now();
            refiner.checkRefinementTo(level);
            const double checkMs = msSince(tCheck);
            for (int k = 1; k <= level; ++k) {
                const auto t0 = Clock::now();
                refiner.refineTo(k);
                const double ms = msSince(t0) + (k == 1 ? checkMs : 0.0);
                rows.push_back(stats(k, refiner.levelTable(k), ms));
            }
        }
    } catch (const far::Error& e) {
        rethrowWithMesh(path, e);
    }
    warnFirstLevelFallbacks(path, refiner);
    if (args.has("--json"))
        printJson(path, factorize, level, options, rows);
    else
        printText(path, factorize, level, options, rows);
    return kExitOk;
}

}  // namespace

const Command& stencilsCommand() {
    static const Command c{
        "stencils",
        "MESH.obj --level N [--factorize] [--json]",
        "stencil table statistics: stencils, weights, sizes, bytes (double, float), build time",
        "Without --factorize: the tables of levels 1..N, each from the previous level's vertices\n"
        "(level 1 from the control vertices). With --factorize: one table, level N from the\n"
        "control vertices (the product of the per-level tables; its build time includes them).\n"
        "Bytes count sizes, offsets (64-bit), indices and weights.",
        {{"--level", "N", "deepest level, 0 to " + std::to_string(far::Refiner::kMaxLevel)},
         {"--factorize", "", "one table of level N from the control vertices"},
         {"--json", "", "print one JSON object instead of text"}},
        &runStencils,
    };
    return c;
}

}  // namespace hnuss::cli
