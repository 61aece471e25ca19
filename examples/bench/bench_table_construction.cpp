// Table construction speed: hnuss's Refiner against OpenSubdiv's StencilTableFactory (Catmull-Clark)
// on the same control mesh and level. See examples/bench/README.md for the commands.
//
// Timed, per library (topology refinement included in both):
//   hnuss : Mesh::fromDescriptor + Refiner::refineTo(L)           (per-level tables)
//           ... + Refiner::factorizedTable(L)                     (factorized: level L from control)
//   osd   : TopologyRefinerFactory<TopologyDescriptor>::Create + RefineUniform(L) +
//           StencilTableFactory::Create (float, the default)
//           per-level : generateIntermediateLevels = true, factorizeIntermediateLevels = false
//           factorized: generateIntermediateLevels = false, factorizeIntermediateLevels = true
//                       (finest level only, from the control vertices)
//   osd64 : the same with StencilTableFactoryReal<double> (hnuss's tables are double)
// Not timed: reading the OBJ / generating the grid, and freeing the results.
//
// Modes (besides the usual --benchmark_* flags):
//   (none)                        run the benchmarks, then print one ratio line per case
//   --memory-case=CASE --memory-lib=hnuss|osd|osd64
//                                 build CASE once with one library and print ru_maxrss (run each
//                                 library in its own process: peak RSS is per process)
//   --phases=INPUT                hnuss and OSD split into their stages, timed by hand, once
//                                 (INPUT = a case name without _perlevel / _factorized)
//   --list-cases                  the case names
//   --iters=N                     fixed iterations per benchmark (default: google-benchmark picks,
//                                 which is 1 for every run longer than --benchmark_min_time)
//   --grid=N  --ep-level=L  --cube-level=L  --grid-level=L
//                                 sizes of the inputs (defaults 256, 6, 6, 3)
//   --data-dir=DIR                where closed_ep56.obj and cube.obj are (default examples/data)
#include "osd_descriptor.h"
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "far/error.h"
#include "far/internal/hybrid_step.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/internal/split_step.h"
#include "far/stencil_table.h"

#ifndef HNUSS_SOURCE_DIR
#define HNUSS_SOURCE_DIR "."
#endif

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
namespace hf = hnuss::far;

// ---------------------------------------------------------------------------------------------
// Inputs and cases

struct Settings {
    int grid = 256;
    int gridLevel = 3;
    int epLevel = 6;
    int cubeLevel = 6;
    int iters = 0;  // 0: google-benchmark's own count (one iteration once a run passes min_time)
    std::string dataDir = std::string(HNUSS_SOURCE_DIR) + "/examples/data";
} g_settings;

struct Input {
    std::string name;  // e.g. grid256_L3_uniform
    hf::TopologyDescriptor desc;
    int level = 0;
};

enum class Mode { PerLevel, Factorized };
const char* modeName(Mode m) { return m == Mode::PerLevel ? "perlevel" : "factorized"; }

struct Case {
    std::string name;  // <input>_<mode>
    const Input* input;
    Mode mode;
};

// n x n open quad grid in the plane (positions are irrelevant to table construction). With
// nonUniform, every strip gets its own interval: strip i of "horizontal" edges 1, 1.5, 2, 2.5
// repeating, strip j of "vertical" edges 0.5, 1, 2 repeating (all > 0, so the topology is the
// uniform one and OpenSubdiv refines the same mesh).
hf::TopologyDescriptor makeGrid(int n, bool nonUniform) {
    hf::TopologyDescriptor d;
    const int row = n + 1;
    auto v = [row](int i, int j) { return j * row + i; };
    d.numVertices = row * row;
    d.faceVertexCounts.assign(static_cast<size_t>(n) * n, 4);
    d.faceVertexIndices.reserve(static_cast<size_t>(n) * n * 4);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            d.faceVertexIndices.insert(d.faceVertexIndices.end(),
                                       {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
    if (nonUniform) {
        static const double a[] = {1.0, 1.5, 2.0, 2.5};
        static const double b[] = {0.5, 1.0, 2.0};
        for (int i = 0; i < n; ++i) d.intervals.push_back({v(i, 0), v(i + 1, 0), a[i % 4], 0});
        for (int j = 0; j < n; ++j) d.intervals.push_back({v(0, j), v(0, j + 1), b[j % 3], 0});
    }
    return d;
}

std::vector<Input>& inputs() {
    static std::vector<Input> list;
    return list;
}
std::vector<Case>& cases() {
    static std::vector<Case> list;
    return list;
}

void buildInputs() {
    auto& in = inputs();
    in.clear();
    in.reserve(4);  // cases keep pointers
    const std::string g = "grid" + std::to_string(g_settings.grid) + "_L" +
                          std::to_string(g_settings.gridLevel);
    in.push_back({g + "_uniform", makeGrid(g_settings.grid, false), g_settings.gridLevel});
    in.push_back({g + "_nonuniform", makeGrid(g_settings.grid, true), g_settings.gridLevel});
    in.push_back({"closed_ep56_L" + std::to_string(g_settings.epLevel),
                  hf::readObj(g_settings.dataDir + "/closed_ep56.obj").topology, g_settings.epLevel});
    in.push_back({"cube_L" + std::to_string(g_settings.cubeLevel),
                  hf::readObj(g_settings.dataDir + "/cube.obj").topology, g_settings.cubeLevel});
    auto& cs = cases();
    cs.clear();
    for (const Input& i : in)
        for (Mode m : {Mode::PerLevel, Mode::Factorized})
            cs.push_back({i.name + "_" + modeName(m), &i, m});
}

const Case* findCase(const std::string& name) {
    for (const Case& c : cases())
        if (c.name == name) return &c;
    return nullptr;
}

// ---------------------------------------------------------------------------------------------
// The two builders. Each returns what it built, so that freeing it stays outside the timing.

struct Stats {
    int64_t stencils = 0;
    int64_t weights = 0;
    int64_t bytes = 0;
    int64_t finestVertices = 0;  // vertices of level L
};

struct HnussBuilt {
    std::unique_ptr<hf::Refiner> refiner;
    hf::StencilTable<double> factorized;  // factorized mode only
    Stats stats;
};

void addTable(Stats& s, const hf::StencilTable<double>& t) {
    s.stencils += t.numStencils();
    s.weights += t.numWeights();
    s.bytes += t.byteSize();
}

HnussBuilt buildHnuss(const Input& in, Mode mode) {
    HnussBuilt b;
    b.refiner = std::make_unique<hf::Refiner>(hf::Mesh::fromDescriptor(in.desc));
    b.refiner->refineTo(in.level);
    if (mode == Mode::Factorized) b.factorized = b.refiner->factorizedTable(in.level);
    // Statistics: O(levels), not O(size).
    if (mode == Mode::PerLevel)
        for (int k = 1; k <= in.level; ++k) addTable(b.stats, b.refiner->levelTable(k));
    else
        addTable(b.stats, b.factorized);
    // The finest level's vertex count is its table's stencil count: asking for mesh(L) would
    // build the half-edge mesh that the tables never need (Refiner builds it lazily).
    b.stats.finestVertices = b.refiner->levelTable(in.level).numStencils();
    return b;
}

Far::TopologyDescriptor osdDescriptor(const Input& in) { return hnuss::bench::osdDescriptor(in.desc); }

using RefinerFactory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;

RefinerFactory::Options osdRefinerOptions() {
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    return RefinerFactory::Options(Sdc::SCHEME_CATMARK, sdc);
}

template <class Real>
typename Far::StencilTableFactoryReal<Real>::Options osdStencilOptions(const Input& in, Mode mode) {
    typename Far::StencilTableFactoryReal<Real>::Options o;
    o.interpolationMode = Far::StencilTableFactoryReal<Real>::INTERPOLATE_VERTEX;
    o.generateOffsets = true;
    o.generateControlVerts = false;
    // Per-level: every level, each from the one before. Factorized: the finest level only, from
    // the control vertices. In OSD 3.5, generateIntermediateLevels = false keeps only the last
    // level's stencils, and they are from the control vertices only with factorize = true (with
    // factorize = false the source index never advances and the table holds every level again).
    o.generateIntermediateLevels = mode == Mode::PerLevel;
    o.factorizeIntermediateLevels = mode == Mode::Factorized;
    o.maxLevel = static_cast<unsigned>(in.level);
    return o;
}

template <class Real>
struct OsdBuilt {
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<const Far::StencilTableReal<Real>> table;
    Stats stats;
};

template <class Real>
OsdBuilt<Real> buildOsd(const Input& in, Mode mode) {
    OsdBuilt<Real> b;
    const Far::TopologyDescriptor desc = osdDescriptor(in);
    b.refiner.reset(RefinerFactory::Create(desc, osdRefinerOptions()));
    if (!b.refiner) throw hf::Error("OpenSubdiv rejected the topology of " + in.name);
    b.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(in.level));
    b.table.reset(
        Far::StencilTableFactoryReal<Real>::Create(*b.refiner, osdStencilOptions<Real>(in, mode)));
    const auto& t = *b.table;
    b.stats.stencils = t.GetNumStencils();
    b.stats.weights = static_cast<int64_t>(t.GetWeights().size());
    b.stats.bytes = static_cast<int64_t>(t.GetSizes().size() * sizeof(int) +
                                         t.GetOffsets().size() * sizeof(Far::Index) +
                                         t.GetControlIndices().size() * sizeof(Far::Index) +
                                         t.GetWeights().size() * sizeof(Real));
    b.stats.finestVertices = b.refiner->GetLevel(in.level).GetNumVertices();
    return b;
}

// ---------------------------------------------------------------------------------------------
// Benchmarks

enum class Lib { Hnuss, Osd, Osd64 };
const char* libName(Lib l) { return l == Lib::Hnuss ? "hnuss" : l == Lib::Osd ? "osd" : "osd64"; }

std::map<std::string, Stats> g_stats;  // benchmark name -> what it built (last iteration)

template <class Built, class Fn>
void timeBuilds(benchmark::State& state, const std::string& name, Fn build) {
    Stats stats;
    for (auto _ : state) {
        Built b = build();
        state.PauseTiming();  // freeing is not part of construction
        stats = b.stats;
        b = Built{};
        state.ResumeTiming();
    }
    state.counters["stencils"] = static_cast<double>(stats.stencils);
    state.counters["weights"] = static_cast<double>(stats.weights);
    state.counters["bytes"] = static_cast<double>(stats.bytes);
    state.counters["verts_L"] = static_cast<double>(stats.finestVertices);
    g_stats[name] = stats;
}

void runCase(benchmark::State& state, Lib lib, const Case* c, const std::string& name) {
    try {
        switch (lib) {
            case Lib::Hnuss:
                timeBuilds<HnussBuilt>(state, name, [c] { return buildHnuss(*c->input, c->mode); });
                break;
            case Lib::Osd:
                timeBuilds<OsdBuilt<float>>(state, name,
                                            [c] { return buildOsd<float>(*c->input, c->mode); });
                break;
            case Lib::Osd64:
                timeBuilds<OsdBuilt<double>>(state, name,
                                             [c] { return buildOsd<double>(*c->input, c->mode); });
                break;
        }
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
    }
}

void registerBenchmarks() {
    for (const Case& c : cases())
        for (Lib lib : {Lib::Hnuss, Lib::Osd, Lib::Osd64}) {
            const std::string name = std::string(libName(lib)) + "/" + c.name;
            auto* b = benchmark::RegisterBenchmark(name.c_str(), runCase, lib, &c, name)
                          ->Unit(benchmark::kMillisecond)
                          ->UseRealTime();
            if (g_settings.iters > 0) b->Iterations(g_settings.iters);
        }
}

// Console output as usual, and every iteration run's real time kept for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    explicit RatioReporter(OutputOptions options) : ConsoleReporter(options) {}
    std::map<std::string, std::vector<double>> ms;  // benchmark name -> ms per repetition

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs)
            if (r.run_type == Run::RT_Iteration && !r.error_occurred)
                ms[r.run_name.function_name].push_back(r.GetAdjustedRealTime());
    }
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printRatios(const RatioReporter& rep) {
    std::printf(
        "\nhnuss / OpenSubdiv (real time per build, median over repetitions; ratio < 1: hnuss "
        "faster)\n");
    std::printf("%-36s %10s %10s %10s %7s %7s %10s %10s %11s %11s %11s\n", "case", "hnuss_ms",
                "osd_ms", "osd64_ms", "ratio", "ratio64", "h_stencil", "o_stencil", "h_weights",
                "o_weights", "h/o_bytes");
    for (const Case& c : cases()) {
        auto get = [&](Lib l) -> double {
            auto it = rep.ms.find(std::string(libName(l)) + "/" + c.name);
            return it == rep.ms.end() || it->second.empty() ? -1.0 : median(it->second);
        };
        const double h = get(Lib::Hnuss), o = get(Lib::Osd), o64 = get(Lib::Osd64);
        if (h < 0 && o < 0 && o64 < 0) continue;
        const Stats hs = g_stats[std::string("hnuss/") + c.name];
        const Stats os = g_stats[std::string("osd/") + c.name];
        auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; };
        const double bytesRatio =
            os.bytes > 0 ? static_cast<double>(hs.bytes) / static_cast<double>(os.bytes) : -1.0;
        std::printf("%-36s %10.2f %10.2f %10.2f %7.3f %7.3f %10lld %10lld %11lld %11lld %11.3f\n",
                    c.name.c_str(), h, o, o64, ratio(h, o), ratio(h, o64),
                    static_cast<long long>(hs.stencils), static_cast<long long>(os.stencils),
                    static_cast<long long>(hs.weights), static_cast<long long>(os.weights),
                    bytesRatio);
    }
    std::printf("(-1: not run. osd = StencilTableFactory (float); osd64 = StencilTableFactoryReal"
                "<double>; h/o_bytes = hnuss table bytes / osd float table bytes)\n");
}

// ---------------------------------------------------------------------------------------------
// --memory-case and --phases

double rssMiB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

int memoryMode(const std::string& caseName, const std::string& libArg) {
    const Case* c = findCase(caseName);
    if (!c) {
        std::fprintf(stderr, "unknown case '%s' (see --list-cases)\n", caseName.c_str());
        return 2;
    }
    const double before = rssMiB();
    Stats s;
    const auto t0 = std::chrono::steady_clock::now();
    if (libArg == "hnuss") {
        s = buildHnuss(*c->input, c->mode).stats;
    } else if (libArg == "osd") {
        s = buildOsd<float>(*c->input, c->mode).stats;
    } else if (libArg == "osd64") {
        s = buildOsd<double>(*c->input, c->mode).stats;
    } else {
        std::fprintf(stderr, "--memory-lib must be hnuss, osd or osd64\n");
        return 2;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double peak = rssMiB();
    std::printf("memory case=%s lib=%s peak_rss_mib=%.1f before_build_mib=%.1f delta_mib=%.1f "
                "stencils=%lld weights=%lld table_bytes=%lld build_ms=%.1f\n",
                caseName.c_str(), libArg.c_str(), peak, before, peak - before,
                static_cast<long long>(s.stencils), static_cast<long long>(s.weights),
                static_cast<long long>(s.bytes), ms);
    return 0;
}

class Stopwatch {
public:
    double lap() {
        const auto now = std::chrono::steady_clock::now();
        const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
        last_ = now;
        return ms;
    }

private:
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// hnuss's stages through its public functions, in the order Refiner::refineTo runs them
// (far/refiner.cpp): hybrid step, first split, split ∘ hybrid, further splits; then the
// factorization chain of Refiner::factorizedTable.
void phasesHnuss(const Input& in) {
    Stopwatch w;
    hf::Mesh control = hf::Mesh::fromDescriptor(in.desc);
    double total = 0, t;
    auto report = [&](const std::string& what, double ms) {
        total += ms;
        std::printf("  hnuss %-44s %10.2f ms\n", what.c_str(), ms);
    };
    report("Mesh::fromDescriptor", w.lap());
    hf::HybridResult h = hf::hybridStep(control, hf::RefineOptions{});
    report("hybridStep", w.lap());
    std::vector<hf::StencilTable<double>> tables;
    hf::Mesh parent = std::move(h.mesh);
    for (int k = 1; k <= in.level; ++k) {
        hf::SplitResult s = hf::splitStep(parent, hf::RefineOptions{});
        report("splitStep level " + std::to_string(k) + " (" +
                   std::to_string(s.faces.numVertices) + " verts)",
               w.lap());
        if (k == 1) {
            tables.push_back(hf::composeTables(s.table, h.table));
            report("composeTables(split1, hybrid)", w.lap());
        } else {
            tables.push_back(std::move(s.table));
        }
        if (k < in.level) {  // like Refiner: the finest level's mesh is not built
            parent = hf::Mesh::fromFaceList(s.faces);
            report("Mesh::fromFaceList level " + std::to_string(k), w.lap());
        }
    }
    std::printf("  hnuss %-44s %10.2f ms\n", "= refineTo", total);
    t = 0;
    hf::StencilTable<double> f = tables[0];
    t += w.lap();
    for (int k = 2; k <= in.level; ++k) {
        f = hf::composeTables(tables[static_cast<size_t>(k) - 1], f);
        const double ms = w.lap();
        t += ms;
        std::printf("  hnuss %-44s %10.2f ms\n",
                    ("factorize: compose level " + std::to_string(k) + " (" +
                     std::to_string(f.numWeights()) + " weights)")
                        .c_str(),
                    ms);
    }
    std::printf("  hnuss %-44s %10.2f ms\n", "= factorizedTable", t);
}

template <class Real>
void phasesOsd(const Input& in, const char* label) {
    for (Mode mode : {Mode::PerLevel, Mode::Factorized}) {
        Stopwatch w;
        const Far::TopologyDescriptor desc = osdDescriptor(in);
        std::unique_ptr<Far::TopologyRefiner> r(RefinerFactory::Create(desc, osdRefinerOptions()));
        const double create = w.lap();
        r->RefineUniform(Far::TopologyRefiner::UniformOptions(in.level));
        const double refine = w.lap();
        std::unique_ptr<const Far::StencilTableReal<Real>> table(
            Far::StencilTableFactoryReal<Real>::Create(*r, osdStencilOptions<Real>(in, mode)));
        const double stencils = w.lap();
        std::printf("  %-5s %-10s TopologyRefinerFactory::Create %8.2f ms, RefineUniform %8.2f ms, "
                    "StencilTableFactory::Create %8.2f ms, total %8.2f ms\n",
                    label, modeName(mode), create, refine, stencils, create + refine + stencils);
    }
}

int phasesMode(const std::string& inputName) {
    const Input* in = nullptr;
    for (const Input& i : inputs())
        if (i.name == inputName) in = &i;
    if (!in) {
        std::fprintf(stderr, "unknown input '%s'; inputs:", inputName.c_str());
        for (const Input& i : inputs()) std::fprintf(stderr, " %s", i.name.c_str());
        std::fprintf(stderr, "\n");
        return 2;
    }
    std::printf("phases of %s (one run each, wall clock)\n", in->name.c_str());
    phasesHnuss(*in);
    phasesOsd<float>(*in, "osd");
    phasesOsd<double>(*in, "osd64");
    return 0;
}

// ---------------------------------------------------------------------------------------------

bool takeFlag(const char* arg, const char* flag, std::string& value) {
    const size_t n = std::strlen(flag);
    if (std::strncmp(arg, flag, n) != 0 || arg[n] != '=') return false;
    value = arg + n + 1;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::string memoryCase, memoryLib = "hnuss", phases, value;
    bool listCases = false;
    // Our flags first; the rest goes to google-benchmark.
    std::vector<char*> rest{argv[0]};
    try {
        for (int i = 1; i < argc; ++i) {
            const char* a = argv[i];
            if (takeFlag(a, "--memory-case", memoryCase) || takeFlag(a, "--memory-lib", memoryLib) ||
                takeFlag(a, "--phases", phases)) {
            } else if (takeFlag(a, "--iters", value)) {
                g_settings.iters = std::max(0, std::stoi(value));
            } else if (takeFlag(a, "--grid", value)) {
                g_settings.grid = std::max(1, std::stoi(value));
            } else if (takeFlag(a, "--grid-level", value)) {
                g_settings.gridLevel = std::stoi(value);
            } else if (takeFlag(a, "--ep-level", value)) {
                g_settings.epLevel = std::stoi(value);
            } else if (takeFlag(a, "--cube-level", value)) {
                g_settings.cubeLevel = std::stoi(value);
            } else if (takeFlag(a, "--data-dir", value)) {
                g_settings.dataDir = value;
            } else if (std::strcmp(a, "--list-cases") == 0) {
                listCases = true;
            } else {
                rest.push_back(argv[i]);
            }
        }
        for (int l : {g_settings.gridLevel, g_settings.epLevel, g_settings.cubeLevel})
            if (l < 1 || l > 10) throw hf::Error("levels must be in 1..10 (OpenSubdiv's maxLevel)");
        buildInputs();
        if (listCases) {
            for (const Case& c : cases()) std::printf("%s\n", c.name.c_str());
            return 0;
        }
        if (!memoryCase.empty()) return memoryMode(memoryCase, memoryLib);
        if (!phases.empty()) return phasesMode(phases);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_table_construction: %s\n", e.what());
        return 1;
    }

    int bargc = static_cast<int>(rest.size());
    rest.push_back(nullptr);
    // A reporter of our own ignores --benchmark_color, so: colour only on a terminal, and never
    // with --benchmark_color=false (or no / 0).
    bool color = isatty(STDOUT_FILENO) != 0;
    for (int i = 1; i < bargc; ++i) {  // before Initialize, which removes the flags
        std::string v;
        if (takeFlag(rest[i], "--benchmark_color", v)) color = v != "false" && v != "no" && v != "0";
    }
    benchmark::Initialize(&bargc, rest.data());
    if (benchmark::ReportUnrecognizedArguments(bargc, rest.data())) return 1;
    registerBenchmarks();
    RatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular
                                 : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    printRatios(reporter);
    benchmark::Shutdown();
    return 0;
}
