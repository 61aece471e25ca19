// Limit-stencil construction speed: hnuss's LimitStencilFactory against OpenSubdiv 3.5's
// LimitStencilTableFactory (Catmull-Clark, VTX_BOUNDARY_EDGE_AND_CORNER) on the same control-mesh
// topology and the same locations. See examples/bench/README.md for the commands.
//
// Timed, per library:
//   hnuss       : Mesh::fromDescriptor + LimitStencilFactory(mesh) + create(locations)
//                 (the factory refines the mesh internally, partly lazily inside create())
//   hnuss_warm  : create(locations) alone, on a factory that already ran create(locations) once
//   osd_L<l>    : TopologyRefinerFactory<TopologyDescriptor>::Create + RefineAdaptive(l) +
//                 LimitStencilTableFactory::Create(refiner, locationArrays) (float, the default;
//                 it builds the control-vertex stencils, the patch table with Gregory end caps and
//                 the patch map itself)
//   osd_warm_L<l>: LimitStencilTableFactory::Create(refiner, locationArrays, cvStencils, patchTable)
//                 with the refiner, stencils (local points appended) and patch table built before
//   osd64_...   : the same with LimitStencilTableFactoryReal<double> (only with --osd64)
// Derivatives: first derivatives on both sides (hnuss always; OSD's default Options). Not timed:
// reading the OBJ / generating the grid and the locations, converting the locations to OSD's
// LocationArrays, and freeing what was built.
//
// Before the benchmarks every case is built once with every library (the check pass): table
// statistics, OSD's missing locations (FindPatch found no patch), and the largest difference of
// the limit position / du / dv between hnuss and each OSD variant, applied to the control points.
// If hnuss throws there, the failing locations are searched one by one and printed.
//
// Modes (besides the usual --benchmark_* flags):
//   (none)                run the check pass, the benchmarks, then the summary and ratio tables
//   --check-only          the check pass and its table only
//   --no-check            no check pass (for profiles: only the timed code runs; no statistics)
//   --phases=CASE         the stages of both libraries for one case, timed by hand, once
//   --list-cases          the case names
//   --grid=N              size of the open regular grid (default 64)
//   --sphere=N            quad sphere: a cube with N x N quads per side on the unit sphere, 8
//                         valence-3 EPs among 6 N^2 faces (a large mesh with few EPs; default 32)
//   --k=4,16              K x K uniform samples per face, one location set per K
//   --random=N            N random locations per face (sorted by face; 0: none; default 16)
//   --seed=S              seed of the random locations (default 1)
//   --osd-levels=4,6,10   isolation levels for OpenSubdiv (10 is PatchTableFactory::Options'
//                         default maxIsolationLevel)
//   --osd64               also OpenSubdiv with double precision
//   --osd-edge-only       OpenSubdiv with VTX_BOUNDARY_EDGE_ONLY (default EDGE_AND_CORNER: hnuss
//                         interpolates the corners of open boundaries, so on the grid only
//                         EDGE_AND_CORNER gives the same surface)
//   --uniform-knots       drop the OBJ interval tags (hnuss then evaluates uniform Catmull-Clark
//                         knots everywhere, the surface OpenSubdiv evaluates)
//   --meshes=a,b          only these meshes (closed_ep56, cube, gridN, torus_nonuniform, sphereN)
//   --iters=N             fixed iterations per benchmark (default: google-benchmark picks)
//   --data-dir=DIR        where the OBJ files are (default examples/data)
#include "osd_descriptor.h"
#include "tests/mesh_generators.h"
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"

#ifndef HNUSS_SOURCE_DIR
#define HNUSS_SOURCE_DIR "."
#endif

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
namespace hf = hnuss::far;

// ---------------------------------------------------------------------------------------------
// Settings, inputs and cases

std::vector<int> parseList(const std::string& s) {
    std::vector<int> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) out.push_back(std::stoi(item));
    return out;
}

std::vector<std::string> parseNames(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

struct Settings {
    int grid = 64;
    int sphere = 32;
    std::vector<int> ks = {4, 16};
    int randomPerFace = 16;
    uint64_t seed = 1;
    std::vector<int> osdLevels = {4, 6, 10};
    bool osd64 = false;
    bool osdEdgeOnly = false;  // VTX_BOUNDARY_EDGE_ONLY instead of EDGE_AND_CORNER
    bool uniformKnots = false;
    std::vector<std::string> meshes;  // empty: all
    int iters = 0;
    std::string dataDir = std::string(HNUSS_SOURCE_DIR) + "/examples/data";
} g_settings;

struct MeshInput {
    std::string name;
    hf::TopologyDescriptor desc;
    std::vector<double> positions;  // 3 per vertex (for the accuracy check only)
    bool uniformKnots = true;       // no interval tags: hnuss and OSD evaluate the same surface
};

// n x n open quad grid with a wavy height field (positions only matter for the accuracy check).
MeshInput makeGrid(int n) {
    MeshInput m;
    m.name = "grid" + std::to_string(n);
    hf::TopologyDescriptor& d = m.desc;
    const int row = n + 1;
    auto v = [row](int i, int j) { return j * row + i; };
    d.numVertices = row * row;
    d.faceVertexCounts.assign(static_cast<size_t>(n) * n, 4);
    d.faceVertexIndices.reserve(static_cast<size_t>(n) * n * 4);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            d.faceVertexIndices.insert(d.faceVertexIndices.end(),
                                       {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.positions.insert(m.positions.end(),
                               {static_cast<double>(i), static_cast<double>(j),
                                0.5 * std::sin(0.7 * i) * std::cos(0.45 * j) + 0.1 * ((i * 7 + j * 3) % 5)});
    return m;
}

// Cube with n x n quads per side, projected to the unit sphere: 8 valence-3 EPs, 6 n^2 faces
// (the tests' generator, uniform intervals).
MeshInput makeQuadSphere(int n) {
    hnuss::test::Fan sphere = hnuss::test::makeQuadSphere(n, 1.0, 0);
    MeshInput m;
    m.name = "sphere" + std::to_string(n);
    m.desc = std::move(sphere.topology);
    m.positions = std::move(sphere.positions);
    return m;
}

MeshInput readMesh(const std::string& stem) {
    hf::ObjData obj = hf::readObj(g_settings.dataDir + "/" + stem + ".obj");
    MeshInput m;
    m.name = stem;
    m.desc = std::move(obj.topology);
    m.positions = std::move(obj.positions);
    if (g_settings.uniformKnots) m.desc.intervals.clear();
    m.uniformKnots = m.desc.intervals.empty();
    for (int n : m.desc.faceVertexCounts)
        if (n != 4) throw hf::Error(stem + ": not an all-quad mesh (ptex index != face index)");
    return m;
}

struct Case {
    std::string name;  // <mesh>_<locations>
    const MeshInput* mesh = nullptr;
    std::vector<hf::LimitLocation> locations;
    // The same locations for OSD: one LocationArray per run of equal faces (ptex = face index on
    // an all-quad mesh), s/t in float and double.
    std::vector<float> sf, tf;
    std::vector<double> sd, td;
    std::vector<Far::LimitStencilTableFactoryReal<float>::LocationArray> arraysF;
    std::vector<Far::LimitStencilTableFactoryReal<double>::LocationArray> arraysD;

    template <class Real>
    const std::vector<typename Far::LimitStencilTableFactoryReal<Real>::LocationArray>& arrays() const;
};
template <>
const std::vector<Far::LimitStencilTableFactoryReal<float>::LocationArray>& Case::arrays<float>() const {
    return arraysF;
}
template <>
const std::vector<Far::LimitStencilTableFactoryReal<double>::LocationArray>& Case::arrays<double>()
    const {
    return arraysD;
}

void buildOsdLocations(Case& c) {
    const size_t n = c.locations.size();
    c.sf.resize(n), c.tf.resize(n), c.sd.resize(n), c.td.resize(n);
    for (size_t i = 0; i < n; ++i) {
        c.sd[i] = c.locations[i].u, c.td[i] = c.locations[i].v;
        c.sf[i] = static_cast<float>(c.sd[i]), c.tf[i] = static_cast<float>(c.td[i]);
    }
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && c.locations[j].face == c.locations[i].face) ++j;
        Far::LimitStencilTableFactoryReal<float>::LocationArray a;
        a.ptexIdx = c.locations[i].face;
        a.numLocations = static_cast<int>(j - i);
        a.s = &c.sf[i], a.t = &c.tf[i];
        c.arraysF.push_back(a);
        Far::LimitStencilTableFactoryReal<double>::LocationArray b;
        b.ptexIdx = a.ptexIdx, b.numLocations = a.numLocations;
        b.s = &c.sd[i], b.t = &c.td[i];
        c.arraysD.push_back(b);
        i = j;
    }
}

// K x K samples at the cell centres ((i + 0.5) / K, (j + 0.5) / K) of every face.
std::vector<hf::LimitLocation> uniformLocations(int faces, int k) {
    std::vector<hf::LimitLocation> out;
    out.reserve(static_cast<size_t>(faces) * k * k);
    for (int f = 0; f < faces; ++f)
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) out.push_back({f, (i + 0.5) / k, (j + 0.5) / k});
    return out;
}

// perFace * faces locations, face and (u, v) uniform (splitmix64, portable), sorted by face.
std::vector<hf::LimitLocation> randomLocations(int faces, int perFace, uint64_t seed) {
    uint64_t state = seed;
    auto next = [&state] {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    auto unit = [&next] { return static_cast<double>(next() >> 11) * 0x1.0p-53; };
    std::vector<hf::LimitLocation> out(static_cast<size_t>(faces) * perFace);
    for (auto& l : out) {
        l.face = static_cast<int>(next() % static_cast<uint64_t>(faces));
        l.u = unit();
        l.v = unit();
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const hf::LimitLocation& a, const hf::LimitLocation& b) { return a.face < b.face; });
    return out;
}

std::vector<std::unique_ptr<MeshInput>>& meshes() {
    static std::vector<std::unique_ptr<MeshInput>> list;
    return list;
}
std::vector<std::unique_ptr<Case>>& cases() {
    static std::vector<std::unique_ptr<Case>> list;
    return list;
}

bool meshWanted(const std::string& name) {
    const auto& w = g_settings.meshes;
    return w.empty() || std::find(w.begin(), w.end(), name) != w.end();
}

void buildInputs() {
    auto& ms = meshes();
    for (const char* stem : {"closed_ep56", "cube"})
        if (meshWanted(stem)) ms.push_back(std::make_unique<MeshInput>(readMesh(stem)));
    if (meshWanted("grid" + std::to_string(g_settings.grid)))
        ms.push_back(std::make_unique<MeshInput>(makeGrid(g_settings.grid)));
    if (meshWanted("torus_nonuniform"))
        ms.push_back(std::make_unique<MeshInput>(readMesh("torus_nonuniform")));
    if (meshWanted("sphere" + std::to_string(g_settings.sphere)))
        ms.push_back(std::make_unique<MeshInput>(makeQuadSphere(g_settings.sphere)));
    for (const auto& m : ms) {
        const int faces = static_cast<int>(m->desc.faceVertexCounts.size());
        auto add = [&](const std::string& suffix, std::vector<hf::LimitLocation> locs) {
            auto c = std::make_unique<Case>();
            c->name = m->name + "_" + suffix;
            c->mesh = m.get();
            c->locations = std::move(locs);
            buildOsdLocations(*c);
            cases().push_back(std::move(c));
        };
        for (int k : g_settings.ks) add("K" + std::to_string(k), uniformLocations(faces, k));
        if (g_settings.randomPerFace > 0)
            add("rand" + std::to_string(g_settings.randomPerFace),
                randomLocations(faces, g_settings.randomPerFace, g_settings.seed));
    }
}

const Case* findCase(const std::string& name) {
    for (const auto& c : cases())
        if (c->name == name) return c.get();
    return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Builders. Each returns what it built, so that freeing it stays outside the timing.

struct Stats {
    int64_t locations = 0;  // requested
    int64_t stencils = 0;   // built (OSD skips locations without a patch)
    int64_t weights = 0;    // entries (each has a position, du and dv weight)
    int64_t bytes = 0;      // sizes + offsets + indices + weights + du + dv
    int64_t zeroWeights = 0;  // entries whose position, du and dv weights are all exactly 0
};

template <class Real>
Stats hnussStats(const hf::LimitStencilTable<Real>& t, int64_t locations) {
    Stats s;
    s.locations = locations;
    s.stencils = t.numStencils();
    s.weights = t.numWeights();
    for (size_t e = 0; e < t.weights.size(); ++e)
        s.zeroWeights += t.weights[e] == 0.0 && t.duWeights[e] == 0.0 && t.dvWeights[e] == 0.0;
    s.bytes = t.byteSize() +
              static_cast<int64_t>((t.duWeights.size() + t.dvWeights.size() + t.duuWeights.size() +
                                    t.duvWeights.size() + t.dvvWeights.size()) *
                                   sizeof(Real));
    return s;
}

template <class Real>
Stats osdStats(const Far::LimitStencilTableReal<Real>* t, int64_t locations) {
    Stats s;
    s.locations = locations;
    if (!t) return s;  // OSD returns null when no location found a patch
    s.stencils = t->GetNumStencils();
    s.weights = static_cast<int64_t>(t->GetWeights().size());
    for (size_t e = 0; e < t->GetWeights().size(); ++e)
        s.zeroWeights += t->GetWeights()[e] == 0 && t->GetDuWeights()[e] == 0 && t->GetDvWeights()[e] == 0;
    s.bytes = static_cast<int64_t>(
        t->GetSizes().size() * sizeof(int) + t->GetOffsets().size() * sizeof(Far::Index) +
        t->GetControlIndices().size() * sizeof(Far::Index) +
        (t->GetWeights().size() + t->GetDuWeights().size() + t->GetDvWeights().size() +
         t->GetDuuWeights().size() + t->GetDuvWeights().size() + t->GetDvvWeights().size()) *
            sizeof(Real));
    return s;
}

// A factory and its table, double (create) or float (createAs<float>, OSD float's precision).
template <class Real>
struct HnussBuiltAs {
    std::unique_ptr<hf::Mesh> mesh;
    std::unique_ptr<hf::LimitStencilFactory> factory;
    hf::LimitStencilTable<Real> table;
};
using HnussBuilt = HnussBuiltAs<double>;

template <class Real>
HnussBuiltAs<Real> buildHnussAs(const Case& c) {
    HnussBuiltAs<Real> b;
    b.mesh = std::make_unique<hf::Mesh>(hf::Mesh::fromDescriptor(c.mesh->desc));
    b.factory = std::make_unique<hf::LimitStencilFactory>(*b.mesh);
    b.table = b.factory->template createAs<Real>(c.locations);
    return b;
}
HnussBuilt buildHnuss(const Case& c) { return buildHnussAs<double>(c); }

Far::TopologyDescriptor osdDescriptor(const MeshInput& m) { return hnuss::bench::osdDescriptor(m.desc); }

using RefinerFactory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;

std::unique_ptr<Far::TopologyRefiner> osdRefiner(const MeshInput& m, int level) {
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(g_settings.osdEdgeOnly ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                           : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    const Far::TopologyDescriptor desc = osdDescriptor(m);
    std::unique_ptr<Far::TopologyRefiner> r(
        RefinerFactory::Create(desc, RefinerFactory::Options(Sdc::SCHEME_CATMARK, sdc)));
    if (!r) throw hf::Error("OpenSubdiv rejected the topology of " + m.name);
    r->RefineAdaptive(Far::TopologyRefiner::AdaptiveOptions(level));
    return r;
}

template <class Real>
struct OsdBuilt {
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<const Far::LimitStencilTableReal<Real>> table;
};

template <class Real>
OsdBuilt<Real> buildOsd(const Case& c, int level) {
    OsdBuilt<Real> b;
    b.refiner = osdRefiner(*c.mesh, level);
    b.table.reset(Far::LimitStencilTableFactoryReal<Real>::Create(*b.refiner, c.arrays<Real>()));
    return b;
}

// What LimitStencilTableFactory::Create builds itself when given neither table (OSD 3.5,
// stencilTableFactory.cpp): control-vertex stencils of every level (factorized, control vertices
// included), a patch table with Gregory end caps whose local points are appended to the stencils.
template <class Real>
struct OsdPrepared {
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<const Far::StencilTableReal<Real>> cvStencils;
    std::unique_ptr<const Far::PatchTable> patches;
};

template <class Real>
OsdPrepared<Real> prepareOsd(const MeshInput& m, int level, double* msStages = nullptr) {
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    auto lap = [&](int i) {
        if (!msStages) return;
        const auto now = Clock::now();
        msStages[i] = std::chrono::duration<double, std::milli>(now - t0).count();
        t0 = now;
    };
    OsdPrepared<Real> p;
    p.refiner = osdRefiner(m, level);
    lap(0);
    typename Far::StencilTableFactoryReal<Real>::Options so;
    so.generateIntermediateLevels = true;
    so.generateControlVerts = true;
    so.generateOffsets = true;
    std::unique_ptr<const Far::StencilTableReal<Real>> cv(
        Far::StencilTableFactoryReal<Real>::Create(*p.refiner, so));
    lap(1);
    Far::PatchTableFactory::Options po;
    po.template SetPatchPrecision<Real>();
    po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    po.includeBaseLevelIndices = true;
    po.useInfSharpPatch = p.refiner->GetAdaptiveOptions().useInfSharpPatch;
    p.patches.reset(Far::PatchTableFactory::Create(*p.refiner, po));
    lap(2);
    if (const Far::StencilTableReal<Real>* local = p.patches->template GetLocalPointStencilTable<Real>())
        cv.reset(Far::StencilTableFactoryReal<Real>::AppendLocalPointStencilTable(*p.refiner, cv.get(),
                                                                                 local));
    lap(3);
    p.cvStencils = std::move(cv);
    return p;
}

template <class Real>
std::unique_ptr<const Far::LimitStencilTableReal<Real>> createOsdWarm(const Case& c,
                                                                     const OsdPrepared<Real>& p) {
    return std::unique_ptr<const Far::LimitStencilTableReal<Real>>(
        Far::LimitStencilTableFactoryReal<Real>::Create(*p.refiner, c.arrays<Real>(),
                                                        p.cvStencils.get(), p.patches.get()));
}

// ---------------------------------------------------------------------------------------------
// Libraries (benchmark variants)

enum class Kind { Hnuss, HnussWarm, HnussF32, HnussF32Warm, Osd, OsdWarm };
struct Lib {
    Kind kind;
    int level = 0;        // OSD isolation level
    bool real64 = false;  // OSD in double
    std::string name() const {
        switch (kind) {
            case Kind::Hnuss: return "hnuss";
            case Kind::HnussWarm: return "hnuss_warm";
            case Kind::HnussF32: return "hnuss_f32";
            case Kind::HnussF32Warm: return "hnuss_f32_warm";
            case Kind::Osd: return std::string(real64 ? "osd64" : "osd") + "_L" + std::to_string(level);
            case Kind::OsdWarm:
                return std::string(real64 ? "osd64" : "osd") + "_warm_L" + std::to_string(level);
        }
        return "?";
    }
};

std::vector<Lib> libs() {
    std::vector<Lib> out = {{Kind::Hnuss}, {Kind::HnussWarm}, {Kind::HnussF32}, {Kind::HnussF32Warm}};
    for (bool r64 : {false, true}) {
        if (r64 && !g_settings.osd64) continue;
        for (int l : g_settings.osdLevels) {
            out.push_back({Kind::Osd, l, r64});
            out.push_back({Kind::OsdWarm, l, r64});
        }
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Check pass: every case once with every library; statistics and differences.

struct Check {
    Stats stats;
    bool failed = false;
    std::string error;
    double posErr = -1, duErr = -1, dvErr = -1;  // vs hnuss: max |diff| / bbox diag (pos),
                                                 // / max |du|, |dv| (derivatives); -1: n/a
    bool warmSame = true;                         // OSD warm table == cold table
    size_t worst = 0;                             // location of the largest position difference
    double selfErr = -1;  // OSD: max |P - P_osd(highest level)| / bbox diag (end-cap convergence)
};
std::map<std::string, Check> g_checks;  // "<lib>/<case>"

struct Evaluated {  // limit position, du, dv per location (3 doubles each), NaN where missing
    std::vector<double> p, du, dv;
};

Evaluated evalHnuss(const hf::LimitStencilTable<double>& t, const std::vector<double>& points) {
    const hf::LimitPoints lp = hf::applyLimitTable(t, points, 3);
    return {lp.position, lp.du, lp.dv};
}

// OSD skips locations without a patch; those stay NaN. Returns false if the stencil count does
// not match (then only the first stencils are compared).
template <class Real>
Evaluated evalOsd(const Case& c, const Far::LimitStencilTableReal<Real>* t,
                  const std::vector<double>& points) {
    const size_t n = c.locations.size();
    Evaluated e;
    e.p.assign(3 * n, NAN), e.du.assign(3 * n, NAN), e.dv.assign(3 * n, NAN);
    if (!t) return e;
    const auto& sizes = t->GetSizes();
    const auto& offsets = t->GetOffsets();
    const auto& idx = t->GetControlIndices();
    const auto& w = t->GetWeights();
    const auto& wu = t->GetDuWeights();
    const auto& wv = t->GetDvWeights();
    const size_t m = std::min(n, static_cast<size_t>(t->GetNumStencils()));
    for (size_t s = 0; s < m; ++s) {
        double p[3] = {0, 0, 0}, du[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
        for (int k = 0; k < sizes[s]; ++k) {
            const size_t e0 = static_cast<size_t>(offsets[s]) + k;
            const double* x = &points[static_cast<size_t>(idx[e0]) * 3];
            for (int d = 0; d < 3; ++d) {
                p[d] += static_cast<double>(w[e0]) * x[d];
                du[d] += static_cast<double>(wu[e0]) * x[d];
                dv[d] += static_cast<double>(wv[e0]) * x[d];
            }
        }
        for (int d = 0; d < 3; ++d) e.p[3 * s + d] = p[d], e.du[3 * s + d] = du[d], e.dv[3 * s + d] = dv[d];
    }
    return e;
}

double bboxDiag(const std::vector<double>& pts) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (size_t i = 0; i + 2 < pts.size(); i += 3)
        for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], pts[i + d]), hi[d] = std::max(hi[d], pts[i + d]);
    double s = 0;
    for (int d = 0; d < 3; ++d) s += (hi[d] - lo[d]) * (hi[d] - lo[d]);
    return std::sqrt(s);
}

// max over locations of |a - b| / scale (NaN in b, i.e. a missing OSD stencil, counts as
// infinity); scale < 0: the largest |a| is the scale.
double maxDiff(const std::vector<double>& a, const std::vector<double>& b, double scale,
               size_t* where = nullptr) {
    if (scale < 0) {
        scale = 0;
        for (size_t i = 0; i + 2 < a.size(); i += 3)
            scale = std::max(scale, std::sqrt(a[i] * a[i] + a[i + 1] * a[i + 1] + a[i + 2] * a[i + 2]));
    }
    double m = 0;
    for (size_t i = 0; i + 2 < a.size(); i += 3) {
        double s = 0;
        for (int d = 0; d < 3; ++d) s += (a[i + d] - b[i + d]) * (a[i + d] - b[i + d]);
        if (std::isnan(s)) return INFINITY;
        if (std::sqrt(s) > m) {
            m = std::sqrt(s);
            if (where) *where = i / 3;
        }
    }
    return scale > 0 ? m / scale : m;
}

// hnuss threw on the whole list: find the failing locations one at a time (fresh factory).
void locateHnussFailures(const Case& c) {
    hf::Mesh mesh = hf::Mesh::fromDescriptor(c.mesh->desc);
    std::unique_ptr<hf::LimitStencilFactory> f;
    try {
        f = std::make_unique<hf::LimitStencilFactory>(mesh);
    } catch (const std::exception& e) {
        std::printf("  %s: LimitStencilFactory(mesh) throws: %s\n", c.mesh->name.c_str(), e.what());
        return;
    }
    int64_t failures = 0;
    for (size_t i = 0; i < c.locations.size(); ++i) {
        const hf::LimitLocation& l = c.locations[i];
        try {
            (void)f->create({l});
        } catch (const std::exception& e) {
            if (failures < 8)
                std::printf("  %s: location %zu (face %d, u %.17g, v %.17g) throws: %s\n",
                            c.name.c_str(), i, l.face, l.u, l.v, e.what());
            ++failures;
        }
    }
    std::printf("  %s: %lld of %zu locations throw when created alone\n", c.name.c_str(),
                static_cast<long long>(failures), c.locations.size());
}

template <class Real>
void checkOsd(const Case& c, const Lib& cold, const Lib& warm, const Evaluated* ref, double diag,
              Evaluated* out) {
    Check& cc = g_checks[cold.name() + "/" + c.name];
    Check& cw = g_checks[warm.name() + "/" + c.name];
    try {
        OsdBuilt<Real> b = buildOsd<Real>(c, cold.level);
        const int64_t n = static_cast<int64_t>(c.locations.size());
        cc.stats = osdStats(b.table.get(), n);
        *out = evalOsd(c, b.table.get(), c.mesh->positions);
        if (ref) {
            const Evaluated& e = *out;
            cc.posErr = maxDiff(ref->p, e.p, diag, &cc.worst);
            cc.duErr = maxDiff(ref->du, e.du, -1);
            cc.dvErr = maxDiff(ref->dv, e.dv, -1);
        }
        OsdPrepared<Real> p = prepareOsd<Real>(*c.mesh, warm.level);
        auto t = createOsdWarm(c, p);
        cw = cc;
        const Far::LimitStencilTableReal<Real>* a = b.table.get();
        const Far::LimitStencilTableReal<Real>* w = t.get();
        cw.warmSame = (a == nullptr) == (w == nullptr) &&
                      (!a || (a->GetSizes() == w->GetSizes() &&
                              a->GetControlIndices() == w->GetControlIndices() &&
                              a->GetWeights() == w->GetWeights() &&
                              a->GetDuWeights() == w->GetDuWeights() &&
                              a->GetDvWeights() == w->GetDvWeights()));
        cw.stats = osdStats(w, n);
    } catch (const std::exception& e) {
        cc.failed = cw.failed = true;
        cc.error = cw.error = e.what();
    }
}

// --benchmark_filter, applied to the check pass too (a case is checked if any of its benchmark
// names matches; a leading '-' negates, as in google-benchmark).
std::string g_filter;

bool caseSelected(const Case& c) {
    if (g_filter.empty() || g_filter == "all" || g_filter == ".") return true;
    const bool negate = g_filter[0] == '-';
    const std::regex re(negate ? g_filter.substr(1) : g_filter, std::regex::extended);
    for (const Lib& l : libs())
        if (std::regex_search(l.name() + "/" + c.name, re) != negate) return true;
    return false;
}

void checkPass() {
    for (const auto& cp : cases()) {
        const Case& c = *cp;
        if (!caseSelected(c)) continue;
        const int64_t n = static_cast<int64_t>(c.locations.size());
        Evaluated ref;
        bool haveRef = false;
        Check& h = g_checks["hnuss/" + c.name];
        try {
            HnussBuilt b = buildHnuss(c);
            h.stats = hnussStats(b.table, n);
            ref = evalHnuss(b.table, c.mesh->positions);
            haveRef = true;
            // Warm: the same factory again; must give the same table.
            const hf::LimitStencilTable<double> again = b.factory->create(c.locations);
            Check& w = g_checks["hnuss_warm/" + c.name];
            w.stats = hnussStats(again, n);
            w.warmSame = again.sizes == b.table.sizes && again.indices == b.table.indices &&
                         again.weights == b.table.weights && again.duWeights == b.table.duWeights &&
                         again.dvWeights == b.table.dvWeights;
            // Float: must be the double table rounded once.
            const hf::LimitStencilTable<float> f = b.factory->createAs<float>(c.locations);
            const hf::LimitStencilTable<float> rounded = hf::convertLimitTable<float>(b.table);
            Check& cf = g_checks["hnuss_f32/" + c.name];
            cf.stats = hnussStats(f, n);
            cf.warmSame = f.sizes == rounded.sizes && f.indices == rounded.indices &&
                          f.weights == rounded.weights && f.duWeights == rounded.duWeights &&
                          f.dvWeights == rounded.dvWeights;
            g_checks["hnuss_f32_warm/" + c.name] = cf;
        } catch (const std::exception& e) {
            h.failed = true;
            h.error = e.what();
            g_checks["hnuss_warm/" + c.name] = h;
            std::printf("check: hnuss fails on %s: %s\n", c.name.c_str(), e.what());
            locateHnussFailures(c);
        }
        const double diag = bboxDiag(c.mesh->positions);
        const std::vector<Lib> ls = libs();
        std::map<size_t, Evaluated> osdEval;
        size_t top = ls.size();  // the float OSD variant with the highest isolation level
        for (size_t i = 0; i < ls.size(); ++i) {
            if (ls[i].kind != Kind::Osd) continue;
            const Evaluated* r = haveRef ? &ref : nullptr;
            if (ls[i].real64) {
                checkOsd<double>(c, ls[i], ls[i + 1], r, diag, &osdEval[i]);
            } else {
                checkOsd<float>(c, ls[i], ls[i + 1], r, diag, &osdEval[i]);
                if (top == ls.size() || ls[i].level > ls[top].level) top = i;
            }
        }
        if (top < ls.size())
            for (auto& [i, e] : osdEval) {
                const double d = maxDiff(osdEval[top].p, e.p, diag);
                g_checks[ls[i].name() + "/" + c.name].selfErr = d;
                g_checks[ls[i + 1].name() + "/" + c.name].selfErr = d;
            }
    }
}

void printChecks() {
    std::printf("\nCheck pass (one build each). w/loc = weights per location (each with position, du, dv);"
                " B/loc = bytes per location\n(sizes + offsets + indices + position/du/dv weights); "
                "missing = locations without a stencil;\npos_err = max |P - P_hnuss| / bbox diagonal, "
                "du_err / dv_err = max |d - d_hnuss| / max |d_hnuss| (limit of the control points);\n"
                "vs_top = max |P - P_osd| / bbox diagonal against OSD at the highest isolation level listed;\n"
                "zero/loc = entries per location whose position, du and dv weights are all exactly 0\n");
    std::printf("%-28s %-14s %9s %8s %8s %8s %8s %10s %10s %10s %10s %s\n", "case", "lib", "locations",
                "missing", "w/loc", "zero/loc", "B/loc", "pos_err", "du_err", "dv_err", "vs_top", "notes");
    for (const auto& cp : cases()) {
        for (const Lib& l : libs()) {
            auto it = g_checks.find(l.name() + "/" + cp->name);
            if (it == g_checks.end()) continue;
            const Check& k = it->second;
            if (k.failed) {
                std::printf("%-28s %-14s FAILED: %s\n", cp->name.c_str(), l.name().c_str(), k.error.c_str());
                continue;
            }
            const Stats& s = k.stats;
            const double st = s.stencils > 0 ? static_cast<double>(s.stencils) : 1.0;
            auto err = [](double e) {
                char buf[32];
                if (e < 0) std::snprintf(buf, sizeof buf, "-");
                else std::snprintf(buf, sizeof buf, "%.2e", e);
                return std::string(buf);
            };
            std::string notes;
            if (!cp->mesh->uniformKnots && (l.kind == Kind::Osd || l.kind == Kind::OsdWarm))
                notes += "non-uniform knots in hnuss (errors expected) ";
            if (!k.warmSame) notes += "WARM TABLE DIFFERS ";
            if (k.posErr > 1e-5) {
                const hf::LimitLocation& w = cp->locations[k.worst];
                char buf[96];
                std::snprintf(buf, sizeof buf, "max pos diff at face %d (%.3f, %.3f) ", w.face, w.u, w.v);
                notes += buf;
            }
            const bool osd = l.kind == Kind::Osd || l.kind == Kind::OsdWarm;
            std::printf("%-28s %-14s %9lld %8lld %8.2f %8.2f %8.1f %10s %10s %10s %10s %s\n",
                        cp->name.c_str(), l.name().c_str(), static_cast<long long>(s.locations),
                        static_cast<long long>(s.locations - s.stencils),
                        static_cast<double>(s.weights) / st, static_cast<double>(s.zeroWeights) / st,
                        static_cast<double>(s.bytes) / st,
                        osd ? err(k.posErr).c_str() : "", osd ? err(k.duErr).c_str() : "",
                        osd ? err(k.dvErr).c_str() : "", osd ? err(k.selfErr).c_str() : "",
                        notes.c_str());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Benchmarks

template <class Built, class Fn>
void timeBuilds(benchmark::State& state, Fn build) {
    for (auto _ : state) {
        Built b = build();
        state.PauseTiming();  // freeing is not part of construction
        b = Built{};
        state.ResumeTiming();
    }
}

void setCounters(benchmark::State& state, const Case& c, const std::string& name) {
    const int64_t n = static_cast<int64_t>(c.locations.size());
    state.SetItemsProcessed(state.iterations() * n);
    auto it = g_checks.find(name);
    if (it != g_checks.end() && it->second.stats.stencils > 0) {
        const Stats& s = it->second.stats;
        state.counters["locs"] = static_cast<double>(n);
        state.counters["w/loc"] = static_cast<double>(s.weights) / static_cast<double>(s.stencils);
        state.counters["B/loc"] = static_cast<double>(s.bytes) / static_cast<double>(s.stencils);
    }
}

template <class Real>
void runOsd(benchmark::State& state, const Lib& lib, const Case& c) {
    if (lib.kind == Kind::Osd) {
        timeBuilds<OsdBuilt<Real>>(state, [&] { return buildOsd<Real>(c, lib.level); });
    } else {
        const OsdPrepared<Real> p = prepareOsd<Real>(*c.mesh, lib.level);
        for (auto _ : state) {
            auto t = createOsdWarm(c, p);
            state.PauseTiming();
            t.reset();
            state.ResumeTiming();
        }
    }
}

// Cold: from the topology; warm: create again on a factory already refined for these locations.
template <class Real>
void runHnuss(benchmark::State& state, bool warm, const Case& c) {
    if (!warm) {
        timeBuilds<HnussBuiltAs<Real>>(state, [&c] { return buildHnussAs<Real>(c); });
        return;
    }
    HnussBuiltAs<Real> b = buildHnussAs<Real>(c);
    for (auto _ : state) {
        hf::LimitStencilTable<Real> t = b.factory->template createAs<Real>(c.locations);
        state.PauseTiming();
        t = hf::LimitStencilTable<Real>{};
        state.ResumeTiming();
    }
}

void runCase(benchmark::State& state, Lib lib, const Case* c, std::string name) {
    auto it = g_checks.find(name);
    if (it != g_checks.end() && it->second.failed) {
        state.SkipWithError(("failed in the check pass: " + it->second.error).c_str());
        for (auto _ : state) {
        }
        return;
    }
    try {
        switch (lib.kind) {
            case Kind::Hnuss:
                runHnuss<double>(state, false, *c);
                break;
            case Kind::HnussWarm:
                runHnuss<double>(state, true, *c);
                break;
            case Kind::HnussF32:
                runHnuss<float>(state, false, *c);
                break;
            case Kind::HnussF32Warm:
                runHnuss<float>(state, true, *c);
                break;
            case Kind::Osd:
            case Kind::OsdWarm:
                if (lib.real64)
                    runOsd<double>(state, lib, *c);
                else
                    runOsd<float>(state, lib, *c);
                break;
        }
        setCounters(state, *c, name);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
    }
}

void registerBenchmarks() {
    for (const auto& c : cases())
        for (const Lib& lib : libs()) {
            const std::string name = lib.name() + "/" + c->name;
            auto* b = benchmark::RegisterBenchmark(name.c_str(), runCase, lib, c.get(), name)
                          ->Unit(benchmark::kMillisecond)
                          ->UseRealTime();
            if (g_settings.iters > 0) b->Iterations(g_settings.iters);
        }
}

class RatioReporter : public benchmark::ConsoleReporter {
public:
    explicit RatioReporter(OutputOptions options) : ConsoleReporter(options) {}
    std::map<std::string, std::vector<double>> ms;  // benchmark name -> ms per repetition
    std::map<std::string, double> medians;         // google-benchmark's median aggregate, if any

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.error_occurred) continue;
            if (r.run_type == Run::RT_Iteration)
                ms[r.run_name.function_name].push_back(r.GetAdjustedRealTime());
            else if (r.aggregate_name == "median")  // --benchmark_report_aggregates_only
                medians[r.run_name.function_name] = r.GetAdjustedRealTime();
        }
    }
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printSummary(const RatioReporter& rep) {
    auto get = [&](const Lib& l, const Case& c) -> double {
        const std::string name = l.name() + "/" + c.name;
        auto it = rep.ms.find(name);
        if (it != rep.ms.end() && !it->second.empty()) return median(it->second);
        auto m = rep.medians.find(name);
        return m == rep.medians.end() ? -1.0 : m->second;
    };
    std::printf("\nPer library (real time per build, median over repetitions; Mloc/s = million "
                "locations per second)\n");
    std::printf("%-28s %-14s %9s %8s %8s %11s %9s\n", "case", "lib", "locations", "w/loc", "B/loc",
                "ms", "Mloc/s");
    for (const auto& cp : cases())
        for (const Lib& l : libs()) {
            const double ms = get(l, *cp);
            if (ms < 0) continue;
            const Stats& s = g_checks[l.name() + "/" + cp->name].stats;
            const double st = s.stencils > 0 ? static_cast<double>(s.stencils) : 1.0;
            std::printf("%-28s %-14s %9lld %8.2f %8.1f %11.3f %9.3f\n", cp->name.c_str(),
                        l.name().c_str(), static_cast<long long>(s.locations),
                        static_cast<double>(s.weights) / st, static_cast<double>(s.bytes) / st, ms,
                        static_cast<double>(s.locations) / (ms * 1e3));
        }
    std::printf("\nRatios hnuss / OpenSubdiv from this run (< 1: hnuss faster). cold = hnuss / osd_L<l>, "
                "warm = hnuss_warm / osd_warm_L<l>; bytes = hnuss B/loc / osd B/loc\n");
    std::printf("%-28s %10s %10s", "case", "hnuss_ms", "warm_ms");
    for (const Lib& l : libs())
        if (l.kind == Kind::Osd)
            std::printf(" %12s %12s", (l.name() + "_cold").c_str(), (l.name() + "_warm").c_str());
    std::printf(" %8s", "bytes");
    for (const Lib& l : libs())
        if (l.kind == Kind::Osd && !l.real64)
            std::printf(" %14s %14s", ("f32/" + l.name() + "_cold").c_str(), ("f32/" + l.name() + "_warm").c_str());
    std::printf("\n");
    for (const auto& cp : cases()) {
        const double h = get(Lib{Kind::Hnuss}, *cp), hw = get(Lib{Kind::HnussWarm}, *cp);
        const double hf32 = get(Lib{Kind::HnussF32}, *cp), hf32w = get(Lib{Kind::HnussF32Warm}, *cp);
        if (h < 0 && hw < 0) continue;
        std::printf("%-28s %10.3f %10.3f", cp->name.c_str(), h, hw);
        const std::vector<Lib> ls = libs();
        double bytes = -1;
        for (size_t i = 0; i < ls.size(); ++i) {
            if (ls[i].kind != Kind::Osd) continue;
            const double o = get(ls[i], *cp), ow = get(ls[i + 1], *cp);
            auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; };
            std::printf(" %12.3f %12.3f", ratio(h, o), ratio(hw, ow));
            if (bytes < 0 && !ls[i].real64) {
                const Stats& hs = g_checks["hnuss/" + cp->name].stats;
                const Stats& os = g_checks[ls[i].name() + "/" + cp->name].stats;
                if (hs.stencils > 0 && os.stencils > 0)
                    bytes = (static_cast<double>(hs.bytes) / hs.stencils) /
                            (static_cast<double>(os.bytes) / os.stencils);
            }
        }
        std::printf(" %8.3f", bytes);
        for (size_t i = 0; i < ls.size(); ++i) {
            if (ls[i].kind != Kind::Osd || ls[i].real64) continue;
            const double o = get(ls[i], *cp), ow = get(ls[i + 1], *cp);
            std::printf(" %14.3f %14.3f", o > 0 && hf32 > 0 ? hf32 / o : -1.0,
                        ow > 0 && hf32w > 0 ? hf32w / ow : -1.0);
        }
        std::printf("\n");
    }
    std::printf("(-1: not run / failed. bytes: against the first float OSD level listed; f32: "
                "hnuss_f32 (createAs<float>) / osd float)\n");
}

// ---------------------------------------------------------------------------------------------
// --phases

double msSince(std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
}

int phasesMode(const std::string& caseName) {
    const Case* c = findCase(caseName);
    if (!c) {
        std::fprintf(stderr, "unknown case '%s' (see --list-cases)\n", caseName.c_str());
        return 2;
    }
    std::printf("phases of %s, %zu locations (one run each, wall clock, ms)\n", c->name.c_str(),
                c->locations.size());
    auto t = std::chrono::steady_clock::now();
    hf::Mesh mesh = hf::Mesh::fromDescriptor(c->mesh->desc);
    const double a = msSince(t);
    hf::LimitStencilFactory f(mesh);
    const double b = msSince(t);
    const auto t1 = f.create(c->locations);
    const double d = msSince(t);
    const auto t2 = f.create(c->locations);
    const double e = msSince(t);
    std::printf("  hnuss  Mesh::fromDescriptor %9.3f  LimitStencilFactory() %9.3f  create (first) %9.3f"
                "  create (warm) %9.3f  levels refined %d\n",
                a, b, d, e, f.refiner().maxLevel());
    for (int level : g_settings.osdLevels) {
        double st[4] = {0, 0, 0, 0};
        OsdPrepared<float> p = prepareOsd<float>(*c->mesh, level, st);
        t = std::chrono::steady_clock::now();
        auto table = createOsdWarm(*c, p);
        const double lim = msSince(t);
        std::printf("  osd_L%-2d Create+RefineAdaptive %9.3f  cvStencils %9.3f  PatchTable %9.3f"
                    "  AppendLocalPoints %9.3f  LimitStencilTableFactory::Create (warm) %9.3f  "
                    "levels %d, vertices %d\n",
                    level, st[0], st[1], st[2], st[3], lim, p.refiner->GetMaxLevel(),
                    p.refiner->GetNumVerticesTotal());
    }
    return 0;
}

bool takeFlag(const char* arg, const char* flag, std::string& value) {
    const size_t n = std::strlen(flag);
    if (std::strncmp(arg, flag, n) != 0 || arg[n] != '=') return false;
    value = arg + n + 1;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::string phases, value;
    bool listCases = false, checkOnly = false, noCheck = false;
    std::vector<char*> rest{argv[0]};
    try {
        for (int i = 1; i < argc; ++i) {
            const char* a = argv[i];
            if (takeFlag(a, "--phases", phases)) {
            } else if (takeFlag(a, "--sphere", value)) {
                g_settings.sphere = std::atoi(value.c_str());
            } else if (takeFlag(a, "--grid", value)) {
                g_settings.grid = std::max(1, std::stoi(value));
            } else if (takeFlag(a, "--k", value)) {
                g_settings.ks = parseList(value);
            } else if (takeFlag(a, "--random", value)) {
                g_settings.randomPerFace = std::max(0, std::stoi(value));
            } else if (takeFlag(a, "--seed", value)) {
                g_settings.seed = std::stoull(value);
            } else if (takeFlag(a, "--osd-levels", value)) {
                g_settings.osdLevels = parseList(value);
            } else if (takeFlag(a, "--meshes", value)) {
                g_settings.meshes = parseNames(value);
            } else if (takeFlag(a, "--iters", value)) {
                g_settings.iters = std::max(0, std::stoi(value));
            } else if (takeFlag(a, "--data-dir", value)) {
                g_settings.dataDir = value;
            } else if (std::strcmp(a, "--osd64") == 0) {
                g_settings.osd64 = true;
            } else if (std::strcmp(a, "--osd-edge-only") == 0) {
                g_settings.osdEdgeOnly = true;
            } else if (std::strcmp(a, "--uniform-knots") == 0) {
                g_settings.uniformKnots = true;
            } else if (std::strcmp(a, "--no-check") == 0) {
                noCheck = true;
            } else if (std::strcmp(a, "--check-only") == 0) {
                checkOnly = true;
            } else if (std::strcmp(a, "--list-cases") == 0) {
                listCases = true;
            } else {
                rest.push_back(argv[i]);
            }
        }
        for (int k : g_settings.ks)
            if (k < 1) throw hf::Error("--k: sample counts must be >= 1");
        for (int l : g_settings.osdLevels)
            if (l < 1 || l > 10) throw hf::Error("--osd-levels: isolation levels must be in 1..10");
        buildInputs();
        if (listCases) {
            for (const auto& c : cases()) std::printf("%s\n", c->name.c_str());
            return 0;
        }
        if (!phases.empty()) return phasesMode(phases);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_limit_stencils: %s\n", e.what());
        return 1;
    }

    int bargc = static_cast<int>(rest.size());
    rest.push_back(nullptr);
    bool color = isatty(STDOUT_FILENO) != 0;
    for (int i = 1; i < bargc; ++i) {
        std::string v;
        if (takeFlag(rest[i], "--benchmark_color", v)) color = v != "false" && v != "no" && v != "0";
        if (takeFlag(rest[i], "--benchmark_filter", v)) g_filter = v;
    }
    benchmark::Initialize(&bargc, rest.data());
    if (benchmark::ReportUnrecognizedArguments(bargc, rest.data())) return 1;

    if (!noCheck) checkPass();
    if (checkOnly) {
        printChecks();
        return 0;
    }
    registerBenchmarks();
    RatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular
                                 : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    printChecks();
    printSummary(reporter);
    benchmark::Shutdown();
    return 0;
}
