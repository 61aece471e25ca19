// hnuss bench: evaluation speed of one mesh's stencil tables on every backend this build has, in
// float and double, against OpenSubdiv's Catmull–Clark tables of the same topology and level
// (its CpuEvaluator and OmpEvaluator), a triad measured in the same run, and optionally real-time
// limit evaluation (positions and derivatives at many surface locations). Text or --json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_measure.h"
#include "commands.h"
#include "far/limit_stencil_factory.h"
#include "far/stencil_table.h"
#include "far/topology_descriptor.h"
#include "examples/common/json.h"
#include "osd_kernels/backends/backends.h"
#include "tests/mesh_generators.h"
#ifdef HNUSS_HAVE_OPENSUBDIV
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/ompEvaluator.h>
#include <opensubdiv/version.h>

#include "examples/bench/osd_descriptor.h"
#endif

namespace hnuss::cli {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// ---------------------------------------------------------------------------------------------
// Meshes

struct BenchMesh {
    std::string name;
    far::TopologyDescriptor topology;
};

far::TopologyDescriptor gridMesh(int n) {
    far::TopologyDescriptor d;
    const int row = n + 1;
    d.numVertices = row * row;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            d.faceVertexCounts.push_back(4);
            d.faceVertexIndices.insert(d.faceVertexIndices.end(),
                                       {j * row + i, j * row + i + 1, (j + 1) * row + i + 1, (j + 1) * row + i});
        }
    return d;
}

far::TopologyDescriptor torusMesh(int n) {
    far::TopologyDescriptor d;
    d.numVertices = n * n;
    auto v = [n](int i, int j) { return (j % n) * n + (i % n); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            d.faceVertexCounts.push_back(4);
            d.faceVertexIndices.insert(d.faceVertexIndices.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
        }
    return d;
}

int positiveInt(const ParsedArgs& args, const std::string& flag, int fallback, int lo, int hi) {
    if (!args.values.count(flag)) return fallback;
    const std::string& s = args.values.at(flag);
    size_t used = 0;
    long long v = 0;
    try {
        v = std::stoll(s, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != s.size() || v < lo || v > hi)
        throw UsageError("bench: " + flag + " needs an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got " + quoted(s));
    return static_cast<int>(v);
}

BenchMesh chooseMesh(const ParsedArgs& args) {
    int given = !args.positional.empty();
    for (const char* f : {"--grid", "--torus", "--sphere"}) given += args.values.count(f) ? 1 : 0;
    if (given != 1) throw UsageError("bench: give one mesh: MESH.obj, --grid N, --torus N or --sphere N");
    BenchMesh m;
    if (!args.positional.empty()) {
        m.name = args.meshPath();
        m.topology = loadMesh(m.name).obj.topology;
    } else if (args.values.count("--grid")) {
        const int n = positiveInt(args, "--grid", 0, 1, 4096);
        m.name = "grid " + std::to_string(n) + "x" + std::to_string(n) + " (open)";
        m.topology = gridMesh(n);
    } else if (args.values.count("--torus")) {
        const int n = positiveInt(args, "--torus", 0, 3, 4096);
        m.name = "torus " + std::to_string(n) + "x" + std::to_string(n);
        m.topology = torusMesh(n);
    } else {
        const int n = positiveInt(args, "--sphere", 0, 1, 1024);
        m.name = "quad sphere " + std::to_string(n) + " (8 EPs of valence 3)";
        m.topology = test::makeQuadSphere(n, 1.0, 1).topology;
    }
    return m;
}

std::vector<int> parseLengths(const ParsedArgs& args) {
    std::vector<int> out;
    const std::string s = args.values.count("--lengths") ? args.values.at("--lengths") : "3,4";
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) {
        size_t used = 0;
        int v = 0;
        try {
            v = std::stoi(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != item.size() || v < 1 || v > 64)
            throw UsageError("bench: --lengths needs a comma-separated list of integers in [1, 64], got " + quoted(s));
        out.push_back(v);
    }
    if (out.empty()) throw UsageError("bench: --lengths is empty");
    return out;
}

// ---------------------------------------------------------------------------------------------
// Byte model: what an evaluation must move through memory at least. The table once (sizes,
// offsets, indices, weights), every source vertex once (re-reads of a source by neighbouring
// stencils hit the caches), every destination vertex once. Same model for OpenSubdiv's table
// (32-bit offsets). Dividing by the time gives the effective GB/s compared with the triad.

struct TableShape {
    int64_t stencils = 0, weights = 0, sources = 0;
    int offsetBytes = 8, weightBytes = 4;

    int64_t tableBytes() const { return stencils * (4 + offsetBytes) + weights * (4 + weightBytes); }
    int64_t evalBytes(int length, int realBytes) const {
        return tableBytes() + (sources + stencils) * int64_t(length) * realBytes;
    }
};

template <class Real>
TableShape shapeOf(const far::StencilTable<Real>& t) {
    return {t.numStencils(), t.numWeights(), t.numSources, 8, int(sizeof(Real))};
}

// One measured row.
struct Row {
    std::string library, backend, precision;
    int length = 0;
    double ms = 0;
    int64_t bytes = 0;
    std::string note;  // device, or why the row is missing
    bool ok = true;
};

// ---------------------------------------------------------------------------------------------
// hnuss backends

template <class Real>
struct HnussTables {
    far::StencilTable<Real> table;
    TableShape shape;
};

// Every backend through its traits (osd_kernels/backends/backends.h): tables and buffers are made
// once, outside the timing; a timed call is one blocking evaluation (the results where the backend
// keeps them, not read back).
template <class Backend, class Real>
void deviceRows(const far::StencilTable<Real>& t, const std::vector<int>& lengths, int repeat,
                std::vector<Row>& rows) {
    const char* precision = sizeof(Real) == 4 ? "float" : "double";
    try {
        const auto device = Backend::createDevice();
        if (sizeof(Real) == 8 && !device->supportsDouble())
            throw far::Error(device->description() + " has no double precision");
        const typename Backend::template Table<Real> table(device, t);
        for (int L : lengths) {
            typename Backend::template Buffer<Real> src(device, int64_t(t.numSources) * L),
                dst(device, int64_t(t.numStencils()) * L);
            const std::vector<Real> ones(size_t(src.count()), Real(1));
            src.write(ones.data(), src.count());
            const osd::BufferDescriptor d(0, L, L);
            const double ms = medianMs(repeat, [&] { Backend::Evaluator::evalStencils(src, d, dst, d, table); });
            rows.push_back({"hnuss", Backend::kName, precision, L, ms, shapeOf(t).evalBytes(L, sizeof(Real)),
                            device->description(), true});
        }
    } catch (const far::Error& e) {
        rows.push_back({"hnuss", Backend::kName, precision, 0, 0, 0, e.what(), false});
    }
}

template <class Backend>
void deviceLimitRow(const far::LimitStencilTable<float>& t, const std::vector<float>& src, int repeat,
                    int64_t bytes, std::vector<Row>& rows) {
    try {
        const auto device = Backend::createDevice();
        const typename Backend::template LimitTable<float> table(device, t);
        const int64_t n = int64_t(t.numStencils()) * 3;
        typename Backend::template Buffer<float> s(device, int64_t(src.size())), p(device, n), u(device, n),
            v(device, n);
        s.write(src.data(), s.count());
        const osd::BufferDescriptor d(0, 3, 3);
        const double ms =
            medianMs(repeat, [&] { Backend::Evaluator::evalLimitStencils(s, d, p, d, &u, d, &v, d, table); });
        rows.push_back({"hnuss", Backend::kName, "float", 3, ms, bytes, device->description(), true});
    } catch (const far::Error& e) {
        rows.push_back({"hnuss", Backend::kName, "float", 3, 0, 0, e.what(), false});
    }
}

// ---------------------------------------------------------------------------------------------
// OpenSubdiv: Catmull–Clark, uniform refinement to the same level, one factorized table.

struct OsdSide {
    bool available = false;
    std::string why;  // when not available
    std::string version;
    TableShape shape;
    double buildMs = 0;
    int64_t buildPeakBytes = -1;
#ifdef HNUSS_HAVE_OPENSUBDIV
    std::unique_ptr<const OpenSubdiv::Far::StencilTableReal<float>> table;
#endif
};

OsdSide buildOsd(const far::TopologyDescriptor& topology, int level) {
    OsdSide o;
#ifdef HNUSS_HAVE_OPENSUBDIV
    namespace OFar = OpenSubdiv::Far;
    o.version = std::to_string(OPENSUBDIV_VERSION_MAJOR) + "." + std::to_string(OPENSUBDIV_VERSION_MINOR) + "." +
                std::to_string(OPENSUBDIV_VERSION_PATCH);
    const auto t0 = Clock::now();
    o.buildPeakBytes = peakBytesAdded([&] {
        using Factory = OFar::TopologyRefinerFactory<OFar::TopologyDescriptor>;
        OpenSubdiv::Sdc::Options sdc;
        sdc.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
        std::unique_ptr<OFar::TopologyRefiner> refiner(Factory::Create(
            bench::osdDescriptor(topology), Factory::Options(OpenSubdiv::Sdc::SCHEME_CATMARK, sdc)));
        if (!refiner) return;
        refiner->RefineUniform(OFar::TopologyRefiner::UniformOptions(level));
        // The Real<float> factory: StencilTableFactory::Create downcasts its StencilTableReal<float>
        // to StencilTable, an object of another type (UB, reported by UBSan in the sanitizer build).
        OFar::StencilTableFactoryReal<float>::Options options;
        options.generateIntermediateLevels = false;
        options.factorizeIntermediateLevels = true;
        options.generateOffsets = true;
        options.maxLevel = static_cast<unsigned>(level);
        o.table.reset(OFar::StencilTableFactoryReal<float>::Create(*refiner, options));
    });
    o.buildMs = msSince(t0);
    if (!o.table) {
        o.why = "OpenSubdiv could not build this topology";
        return o;
    }
    o.available = true;
    o.shape = {o.table->GetNumStencils(), int64_t(o.table->GetWeights().size()), topology.numVertices, 4, 4};
#else
    (void)topology;
    (void)level;
    o.why = "built without OpenSubdiv (libosd-dev)";
#endif
    return o;
}

void osdRows(const OsdSide& o, const std::vector<int>& lengths, int repeat, std::vector<Row>& rows) {
    if (!o.available) {
        rows.push_back({"opensubdiv", "cpu", "float", 0, 0, 0, o.why, false});
        return;
    }
#ifdef HNUSS_HAVE_OPENSUBDIV
    namespace Osd = OpenSubdiv::Osd;
    const OpenSubdiv::Far::StencilTableReal<float>& s = *o.table;
    for (int L : lengths) {
        std::vector<float> src(size_t(o.shape.sources) * L, 1.0f), dst(size_t(o.shape.stencils) * L);
        const Osd::BufferDescriptor d(0, L, L);
        const double cpu = medianMs(repeat, [&] {
            Osd::CpuEvaluator::EvalStencils(src.data(), d, dst.data(), d, &s.GetSizes()[0], &s.GetOffsets()[0],
                                            &s.GetControlIndices()[0], &s.GetWeights()[0], 0, s.GetNumStencils());
        });
        rows.push_back({"opensubdiv", "cpu", "float", L, cpu, o.shape.evalBytes(L, 4), "Osd::CpuEvaluator", true});
        const double omp = medianMs(repeat, [&] {
            Osd::OmpEvaluator::EvalStencils(src.data(), d, dst.data(), d, &s.GetSizes()[0], &s.GetOffsets()[0],
                                            &s.GetControlIndices()[0], &s.GetWeights()[0], 0, s.GetNumStencils());
        });
        rows.push_back({"opensubdiv", "openmp", "float", L, omp, o.shape.evalBytes(L, 4), "Osd::OmpEvaluator", true});
    }
#else
    (void)lengths;
    (void)repeat;
#endif
}

// ---------------------------------------------------------------------------------------------
// Limit evaluation: positions, du and dv (normal = du x dv) at k x k cell centres of every face.

struct LimitSide {
    int locations = 0;
    int64_t weights = 0;
    double buildMs = 0;
    int64_t buildPeakBytes = -1;
    std::vector<Row> rows;
};

LimitSide limitRows(const far::TopologyDescriptor& topology, const far::RefineOptions& options, int wanted,
                    int repeat) {
    LimitSide out;
    const far::Mesh mesh = far::Mesh::fromDescriptor(topology);
    const int k = std::max(1, int(std::ceil(std::sqrt(double(wanted) / mesh.numFaces()))));
    std::vector<far::LimitLocation> locations;
    locations.reserve(size_t(mesh.numFaces()) * k * k);
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) locations.push_back({f, (i + 0.5) / k, (j + 0.5) / k});
    far::LimitStencilTable<float> t;
    const auto t0 = Clock::now();
    out.buildPeakBytes = peakBytesAdded([&] {
        far::LimitStencilFactory factory(mesh, options);
        t = factory.createAs<float>(locations);
    });
    out.buildMs = msSince(t0);
    out.locations = t.numStencils();
    out.weights = t.numWeights();
    std::vector<float> src(size_t(t.numSources) * 3, 1.0f);
    // Three weight arrays, one index array; sources once; three outputs.
    const int64_t bytes = int64_t(t.numStencils()) * 12 + t.numWeights() * (4 + 3 * 4) +
                          (int64_t(t.numSources) + 3 * int64_t(t.numStencils())) * 3 * 4;
    osd::forEachBackend([&](auto backend) { deviceLimitRow<decltype(backend)>(t, src, repeat, bytes, out.rows); });
    return out;
}

// ---------------------------------------------------------------------------------------------
// Report

struct Report {
    std::string mesh;
    int vertices = 0, faces = 0, level = 0;
    TableShape hnussFloat, hnussDouble;
    double buildMs = 0;
    int64_t buildPeakBytes = -1;
    OsdSide osd;
    TriadResult triad;
    int repeat = 0;
    std::vector<Row> rows;
    std::optional<LimitSide> limit;
};

double gbps(const Row& r) { return r.ms > 0 ? double(r.bytes) / (r.ms * 1e-3) / 1e9 : 0; }

const Row* find(const std::vector<Row>& rows, const std::string& library, const std::string& backend,
                const std::string& precision, int length) {
    for (const Row& r : rows)
        if (r.ok && r.library == library && r.backend == backend && r.precision == precision && r.length == length)
            return &r;
    return nullptr;
}

// Fastest OpenSubdiv evaluator at this length (float).
const Row* bestOsd(const std::vector<Row>& rows, int length) {
    const Row* best = nullptr;
    for (const Row& r : rows)
        if (r.ok && r.library == "opensubdiv" && r.length == length && (!best || r.ms < best->ms)) best = &r;
    return best;
}

std::string fixed(double x, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
    return buf;
}

std::string mib(int64_t bytes) { return bytes < 0 ? "n/a" : fixed(double(bytes) / 1048576.0, 1) + " MiB"; }

void printText(const Report& r) {
    std::cout << "hnuss bench: " << r.mesh << ", " << r.vertices << " vertices, " << r.faces << " faces, level "
              << r.level << " (factorized: level " << r.level << " from the control vertices)\n";
    const TableShape& h = r.hnussFloat;
    std::cout << "hnuss table:      " << h.stencils << " stencils, " << h.weights << " weights ("
              << fixed(double(h.weights) / std::max<int64_t>(1, h.stencils), 2) << " per stencil); float "
              << mib(h.tableBytes()) << " (" << fixed(double(h.tableBytes()) / std::max<int64_t>(1, h.weights), 2)
              << " B/weight), double " << mib(r.hnussDouble.tableBytes()) << "; built in " << fixed(r.buildMs, 1)
              << " ms, peak +" << mib(r.buildPeakBytes) << "\n";
    if (r.osd.available) {
        const TableShape& o = r.osd.shape;
        std::cout << "OpenSubdiv " << r.osd.version << ":  " << o.stencils << " stencils, " << o.weights
                  << " weights (" << fixed(double(o.weights) / std::max<int64_t>(1, o.stencils), 2)
                  << " per stencil; Catmull-Clark, same topology); float " << mib(o.tableBytes()) << " ("
                  << fixed(double(o.tableBytes()) / std::max<int64_t>(1, o.weights), 2) << " B/weight); built in "
                  << fixed(r.osd.buildMs, 1) << " ms, peak +" << mib(r.osd.buildPeakBytes) << "\n";
    } else {
        std::cout << "OpenSubdiv:       not measured (" << r.osd.why << ")\n";
    }
    std::cout << "triad:            " << fixed(r.triad.gbPerSecond, 1) << " GB/s (OpenMP, " << r.triad.threads
              << " threads, 3 arrays of " << mib(r.triad.arrayBytes) << ")\n";
    std::cout << "\nmedian of " << r.repeat
              << " evaluations; GB/s = (table + sources once + destinations) / time; x serial and "
                 "x best OSD: speed-ups (> 1 faster)\n";
    char line[320];
    std::snprintf(line, sizeof line, "%-11s %-8s %-6s %3s %10s %8s %7s %9s %11s  %s\n", "library", "backend",
                  "real", "len", "ms", "GB/s", "%triad", "x serial", "x best OSD", "note");
    std::cout << line;
    for (const Row& row : r.rows) {
        if (!row.ok) {
            std::snprintf(line, sizeof line, "%-11s %-8s %-6s %3s %10s  unavailable: %s\n", row.library.c_str(),
                          row.backend.c_str(), row.precision.c_str(), "", "", row.note.c_str());
            std::cout << line;
            continue;
        }
        const Row* serial = find(r.rows, row.library, "serial", row.precision, row.length);
        if (row.library == "opensubdiv") serial = find(r.rows, row.library, "cpu", row.precision, row.length);
        const Row* osd = row.precision == "float" ? bestOsd(r.rows, row.length) : nullptr;
        std::snprintf(line, sizeof line, "%-11s %-8s %-6s %3d %10.3f %8.2f %6.0f%% %9s %11s  %s\n",
                      row.library.c_str(), row.backend.c_str(), row.precision.c_str(), row.length, row.ms, gbps(row),
                      100.0 * gbps(row) / r.triad.gbPerSecond, serial ? fixed(serial->ms / row.ms, 2).c_str() : "",
                      osd ? fixed(osd->ms / row.ms, 2).c_str() : "", row.note.c_str());
        std::cout << line;
    }
    if (r.limit) {
        const LimitSide& l = *r.limit;
        std::cout << "\nlimit evaluation: " << l.locations << " locations, positions + du + dv (normal = du x dv), "
                  << l.weights << " weights per array, float table built in " << fixed(l.buildMs, 0)
                  << " ms, peak +" << mib(l.buildPeakBytes) << "\n";
        for (const Row& row : l.rows) {
            if (!row.ok) {
                std::cout << "  " << row.backend << ": unavailable: " << row.note << "\n";
                continue;
            }
            std::snprintf(line, sizeof line, "  %-8s %10.3f ms  %8.2f GB/s  %s  %s\n", row.backend.c_str(), row.ms,
                          gbps(row), row.ms <= 33.0 ? "<= 33 ms (30 fps)" : " > 33 ms", row.note.c_str());
            std::cout << line;
        }
    }
}

std::string jsonRow(const Report& r, const Row& row) {
    std::string s = "{\"library\": " + jsonString(row.library) + ", \"backend\": " + jsonString(row.backend) +
                    ", \"precision\": " + jsonString(row.precision) + ", \"available\": " + jsonBool(row.ok);
    if (row.ok) {
        s += ", \"length\": " + std::to_string(row.length) + ", \"medianMs\": " + jsonShortNumber(row.ms) +
             ", \"bytes\": " + std::to_string(row.bytes) + ", \"gbPerSecond\": " + jsonShortNumber(gbps(row)) +
             ", \"triadShare\": " + jsonShortNumber(gbps(row) / r.triad.gbPerSecond);
        const Row* serial = find(r.rows, row.library, row.library == "opensubdiv" ? "cpu" : "serial", row.precision,
                                 row.length);
        if (serial) s += ", \"speedupVsSerial\": " + jsonShortNumber(serial->ms / row.ms);
        const Row* osd = row.precision == "float" ? bestOsd(r.rows, row.length) : nullptr;
        if (osd) s += ", \"speedupVsBestOpenSubdiv\": " + jsonShortNumber(osd->ms / row.ms);
    }
    return s + ", \"note\": " + jsonString(row.note) + "}";
}

std::string jsonTable(const TableShape& t) {
    return "{\"stencils\": " + std::to_string(t.stencils) + ", \"weights\": " + std::to_string(t.weights) +
           ", \"sources\": " + std::to_string(t.sources) + ", \"bytes\": " + std::to_string(t.tableBytes()) +
           ", \"bytesPerWeight\": " + jsonShortNumber(double(t.tableBytes()) / std::max<int64_t>(1, t.weights)) + "}";
}

void printJson(const Report& r) {
    std::string s = "{\n";
    s += "  \"mesh\": " + jsonString(r.mesh) + ", \"vertices\": " + std::to_string(r.vertices) +
         ", \"faces\": " + std::to_string(r.faces) + ", \"level\": " + std::to_string(r.level) +
         ", \"table\": \"factorized\", \"repeat\": " + std::to_string(r.repeat) + ",\n";
    s += "  \"hnuss\": {\"float\": " + jsonTable(r.hnussFloat) + ", \"double\": " + jsonTable(r.hnussDouble) +
         ", \"buildMs\": " + jsonShortNumber(r.buildMs) + ", \"buildPeakBytes\": " + std::to_string(r.buildPeakBytes) +
         "},\n";
    s += "  \"opensubdiv\": ";
    if (r.osd.available)
        s += "{\"version\": " + jsonString(r.osd.version) + ", \"float\": " + jsonTable(r.osd.shape) +
             ", \"buildMs\": " + jsonShortNumber(r.osd.buildMs) +
             ", \"buildPeakBytes\": " + std::to_string(r.osd.buildPeakBytes) + "},\n";
    else
        s += "{\"available\": false, \"why\": " + jsonString(r.osd.why) + "},\n";
    s += "  \"triad\": {\"gbPerSecond\": " + jsonShortNumber(r.triad.gbPerSecond) +
         ", \"arrayBytes\": " + std::to_string(r.triad.arrayBytes) + ", \"threads\": " +
         std::to_string(r.triad.threads) + "},\n";
    s += "  \"evaluations\": [";
    for (size_t i = 0; i < r.rows.size(); ++i) s += (i ? ",\n    " : "\n    ") + jsonRow(r, r.rows[i]);
    s += "\n  ]";
    if (r.limit) {
        const LimitSide& l = *r.limit;
        s += ",\n  \"limit\": {\"locations\": " + std::to_string(l.locations) + ", \"weights\": " +
             std::to_string(l.weights) + ", \"buildMs\": " + jsonShortNumber(l.buildMs) +
             ", \"buildPeakBytes\": " + std::to_string(l.buildPeakBytes) + ", \"evaluations\": [";
        for (size_t i = 0; i < l.rows.size(); ++i) {
            const Row& row = l.rows[i];
            s += (i ? ",\n    " : "\n    ");
            s += "{\"backend\": " + jsonString(row.backend) + ", \"available\": " + jsonBool(row.ok);
            if (row.ok)
                s += ", \"medianMs\": " + jsonShortNumber(row.ms) + ", \"gbPerSecond\": " +
                     jsonShortNumber(gbps(row)) + ", \"realTime30fps\": " + jsonBool(row.ms <= 33.0);
            s += ", \"note\": " + jsonString(row.note) + "}";
        }
        s += "\n  ]}";
    }
    s += "\n}\n";
    std::cout << s;
}

int runBench(const ParsedArgs& args) {
    Report r;
    const BenchMesh mesh = chooseMesh(args);
    r.mesh = mesh.name;
    r.level = args.values.count("--level") ? args.level("--level") : 3;
    if (r.level < 1) throw UsageError("bench: --level must be at least 1");
    r.repeat = positiveInt(args, "--repeat", 15, 1, 100000);
    const std::vector<int> lengths = parseLengths(args);
    const int limitLocations = positiveInt(args, "--limit", 0, 0, 1 << 26);
    const int triadMiB = positiveInt(args, "--triad-mib", 256, 1, 8192);
    const far::RefineOptions options = schemeOptions(args);

    // Construction first (before any timing loop), each measured on its own.
    far::StencilTable<double> table64;
    const auto t0 = Clock::now();
    try {
        r.buildPeakBytes = peakBytesAdded([&] {
            far::Refiner refiner(far::Mesh::fromDescriptor(mesh.topology), options);
            refiner.refineTo(r.level);
            table64 = refiner.factorizedTable(r.level);
            r.vertices = mesh.topology.numVertices;
            r.faces = int(mesh.topology.faceVertexCounts.size());
        });
    } catch (const far::Error& e) {
        rethrowWithMesh(mesh.name, e);
    }
    r.buildMs = msSince(t0);
    const far::StencilTable<float> table32 = far::convertTable<float>(table64);
    r.hnussFloat = shapeOf(table32);
    r.hnussDouble = shapeOf(table64);
    r.osd = buildOsd(mesh.topology, r.level);

    r.triad = measureTriad(r.repeat, triadMiB);
    osd::forEachBackend([&](auto backend) {
        deviceRows<decltype(backend)>(table32, lengths, r.repeat, r.rows);
        deviceRows<decltype(backend)>(table64, lengths, r.repeat, r.rows);
    });
    // Backends this build lacks: a row that says why.
    for (const osd::BackendStatus& b : osd::probeBackends())
        if (!b.built) r.rows.push_back({"hnuss", b.name, "float", 0, 0, 0, b.why, false});
    osdRows(r.osd, lengths, r.repeat, r.rows);
    if (limitLocations > 0) r.limit = limitRows(mesh.topology, options, limitLocations, r.repeat);

    if (args.has("--json"))
        printJson(r);
    else
        printText(r);
    return kExitOk;
}

}  // namespace

const Command& benchCommand() {
    static const Command c{
        "bench",
        "(MESH.obj | --grid N | --torus N | --sphere N) [--level L] [--repeat R] [--lengths 3,4] [--limit N] "
        "[--json]",
        "evaluation speed on every backend vs the serial reference, OpenSubdiv and the memory bandwidth",
        "Builds the factorized table of level L (default 3) from the control vertices and times its\n"
        "evaluation (median of R, default 15, after one warm-up) with the serial and OpenMP CPU\n"
        "evaluators and the GPU backends this build has (OpenCL, Vulkan), in float and double,\n"
        "for vertices of each length (interleaved, stride = length); OpenSubdiv's Catmull-Clark\n"
        "table of the same topology and level through its CpuEvaluator and OmpEvaluator (float);\n"
        "a triad a = b + s c in the same run. GB/s counts the bytes an evaluation must move at least: the table (sizes, offsets,\n"
        "indices, weights), each source vertex once and each destination vertex once.\n"
        "Peak memory of construction: resident bytes added while building (Linux /proc).\n"
        "--limit N: also positions + du + dv at about N surface locations (k x k per face).\n"
        "Generated meshes: --grid N (open N x N quads), --torus N (closed, all valence 4),\n"
        "--sphere N (quad sphere, 6 N^2 faces, 8 EPs), uniform intervals.",
        {{"--grid", "N", "generated open N x N grid"},
         {"--torus", "N", "generated N x N torus"},
         {"--sphere", "N", "generated quad sphere with N x N quads per cube side"},
         {"--level", "L", "refinement level of the table (default 3)"},
         {"--repeat", "R", "timed evaluations per row, median reported (default 15)"},
         {"--lengths", "3,4", "vertex lengths in floats/doubles (default 3,4)"},
         {"--limit", "N", "also time limit evaluation at about N locations (default 0: off)"},
         {"--triad-mib", "M", "MiB per triad array (default 256)"},
         {"--json", "", "print one JSON object instead of text"}},
        &runBench,
    };
    return c;
}

}  // namespace hnuss::cli
