// hnuss_pictures OUTDIR [MESH.obj]: sample data for the shape pictures of docs/shape.md
// (examples/pictures/render.py turns it into PNGs; see examples/pictures/README.md).
//
// Written to OUTDIR, for each first-level rule R in {section3, section42}:
//   blend_n<N>_<R>.csv   the blending function B of the EP (control vertex 0) of an open planar
//                        fan, valence N = 5 and 6 with knot interval 10 on the strip through the
//                        EP that contains the first edge of spoke 0 (1 elsewhere), N = 7 with 7:
//                        the configurations of the paper's Figs 9-11 and of tests/test_shape.cpp.
//                        Columns: sector, p, q (sample indices: s = p / cells along spoke i,
//                        t = q / cells along spoke i + 1), x, y (the limit surface of the planar
//                        fan), b (B there). 3 rings of faces around the EP, `cells` per face side.
//   blend_n<N>_<R>_maxima.csv   x, y, b of the strict local maxima of B on that sampling.
//   reflect_<R>.csv      limit positions and unit normals of MESH (default
//                        examples/data/closed_ep56.obj) on a 24 x 24 grid per face:
//                        columns face, i, j (u = i/24, v = j/24), x, y, z, nx, ny, nz.
// Everything comes from far::LimitStencilFactory: a control vertex's weight in the position
// stencils is its blending function; normals are du x dv.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/topology_descriptor.h"

#ifndef HNUSS_SOURCE_DIR
#define HNUSS_SOURCE_DIR "."
#endif

using namespace hnuss;
using far::FirstLevelRule;

namespace {

constexpr int kSectorSize = 6;  // quads per side of a fan sector (as tests/test_shape.cpp)
constexpr int kRings = 3;       // rings of faces around the EP that are sampled
constexpr int kCells = 12;      // samples per face side (blending functions)
constexpr int kTess = 24;       // samples per face side (reflection lines)

const char* ruleName(FirstLevelRule rule) { return rule == FirstLevelRule::Section3 ? "section3" : "section42"; }

// Open planar fan of n sectors of k x k quads around the EP (vertex 0), the layout of
// tests/mesh_generators.h's makeFan: sector i is spanned by the directions of spokes i and i + 1,
// its face (a, b) is face i k^2 + a k + b with corners (a, b), (a+1, b), (a+1, b+1), (a, b+1).
struct Fan {
    far::TopologyDescriptor topology;
    std::vector<double> positions;
};

Fan makeFan(int n, int k, double bigInterval) {
    auto spoke = [&](int i, int a) { return 1 + ((i % n + n) % n) * k + (a - 1); };
    const int interiorBase = 1 + n * k;
    auto vertex = [&](int i, int a, int b) {
        if (a == 0 && b == 0) return 0;
        if (b == 0) return spoke(i, a);
        if (a == 0) return spoke(i + 1, b);
        return interiorBase + i * k * k + (a - 1) * k + (b - 1);
    };
    Fan fan;
    fan.topology.numVertices = interiorBase + n * k * k;
    fan.positions.assign(size_t(fan.topology.numVertices) * 3, 0.0);
    const double pi = std::acos(-1.0);
    for (int i = 0; i < n; ++i) {
        const double a0 = 2 * pi * i / n, a1 = 2 * pi * (i + 1) / n;
        for (int a = 0; a <= k; ++a)
            for (int b = 0; b <= k; ++b) {
                const int v = vertex(i, a, b);
                fan.positions[3 * v] = a * std::cos(a0) + b * std::cos(a1);
                fan.positions[3 * v + 1] = a * std::sin(a0) + b * std::sin(a1);
            }
        for (int a = 0; a < k; ++a)
            for (int b = 0; b < k; ++b) {
                fan.topology.faceVertexCounts.push_back(4);
                for (int c : {vertex(i, a, b), vertex(i, a + 1, b), vertex(i, a + 1, b + 1), vertex(i, a, b + 1)})
                    fan.topology.faceVertexIndices.push_back(c);
            }
    }
    // One tag: the strip of the EP's edge along spoke 0; untagged strips get 1.
    fan.topology.intervals.push_back({0, spoke(0, 1), bigInterval, 0});
    return fan;
}

std::ofstream openOut(const std::filesystem::path& path) {
    std::ofstream out(path);
    if (!out) throw far::Error("cannot write " + path.string());
    return out;
}

void writeBlendingFunction(const std::filesystem::path& dir, int n, double big, FirstLevelRule rule) {
    const Fan fan = makeFan(n, kSectorSize, big);
    far::RefineOptions options;
    options.firstLevelRule = rule;
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(fan.topology), options);
    const int side = kRings * kCells + 1, k = kSectorSize;
    std::vector<far::LimitLocation> locations;
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p) {
                const int a = std::min(p / kCells, kRings - 1), b = std::min(q / kCells, kRings - 1);
                locations.push_back({i * k * k + a * k + b, double(p) / kCells - a, double(q) / kCells - b});
            }
    const far::LimitStencilTable<double> table = factory.create(locations);
    const far::LimitPoints limit = far::applyLimitTable(table, fan.positions, 3);
    std::vector<double> b(locations.size(), 0.0);
    for (size_t r = 0; r < locations.size(); ++r)
        for (int64_t w = table.offsets[r]; w < table.offsets[r] + table.sizes[r]; ++w)
            if (table.indices[w] == 0) b[r] += table.weights[w];

    const std::string stem = "blend_n" + std::to_string(n) + "_" + ruleName(rule);
    std::ofstream out = openOut(dir / (stem + ".csv"));
    out << "sector,p,q,x,y,b\n";
    char line[160];
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p) {
                const size_t r = (size_t(i) * side + q) * side + p;
                std::snprintf(line, sizeof line, "%d,%d,%d,%.9g,%.9g,%.9g\n", i, p, q, limit.position[3 * r],
                              limit.position[3 * r + 1], b[r]);
                out << line;
            }

    // Strict local maxima on the sampling graph: 8-neighbourhoods in each sector's (p, q) grid,
    // samples on a spoke shared by its two sectors, the EP by all.
    auto sampleOf = [&](int i, int p, int q) {  // canonical (sector, p, q) of a shared sample
        if (p == 0 && q == 0) return std::array<int, 3>{0, 0, 0};
        if (p == 0) return std::array<int, 3>{(i + 1) % n, q, 0};
        return std::array<int, 3>{i, p, q};
    };
    auto value = [&](const std::array<int, 3>& s) { return b[(size_t(s[0]) * side + s[2]) * side + s[1]]; };
    std::vector<std::array<int, 3>> maxima;
    const double top = *std::max_element(b.begin(), b.end());
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < side; ++q)
            for (int p = 0; p < side; ++p) {
                const auto s = sampleOf(i, p, q);
                if (s != std::array<int, 3>{i, p, q} || value(s) <= 1e-6 * top) continue;
                bool strict = true;
                // Every sector that holds this sample: i, and i-1 for a sample on spoke i (q = 0).
                for (int j : {i, (i + n - 1) % n}) {
                    int pj = p, qj = q;
                    if (j != i) {
                        if (q != 0) continue;
                        pj = 0;
                        qj = p;  // spoke i is the edge p = 0 of sector i-1
                    }
                    for (int dq = -1; dq <= 1; ++dq)
                        for (int dp = -1; dp <= 1; ++dp) {
                            const int pp = pj + dp, qq = qj + dq;
                            if (pp < 0 || qq < 0 || pp >= side || qq >= side || (dp == 0 && dq == 0)) continue;
                            const auto t = sampleOf(j, pp, qq);
                            if (t != s && value(t) >= value(s)) strict = false;
                        }
                }
                if (s[1] == 0 && s[2] == 0)  // the EP: its neighbours in every sector
                    for (int j = 0; j < n; ++j)
                        for (auto [pp, qq] : {std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}})
                            if (value(sampleOf(j, pp, qq)) >= value(s)) strict = false;
                if (strict) maxima.push_back(s);
            }
    std::ofstream mx = openOut(dir / (stem + "_maxima.csv"));
    mx << "x,y,b\n";
    for (const auto& s : maxima) {
        const size_t r = (size_t(s[0]) * side + s[2]) * side + s[1];
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g\n", limit.position[3 * r], limit.position[3 * r + 1], b[r]);
        mx << line;
    }
    std::printf("%s: valence %d, interval %g on one strip: %zu local maxima of B, B(EP) = %.4f, "
                "Section 4.2 fallbacks: %zu\n",
                stem.c_str(), n, big, maxima.size(), b[0], factory.refiner().firstLevelFallbacks().size());
}

void writeReflectionData(const std::filesystem::path& dir, const std::string& meshPath, FirstLevelRule rule) {
    const far::ObjData obj = far::readObj(meshPath);
    far::RefineOptions options;
    options.firstLevelRule = rule;
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(obj.topology), options);
    std::vector<far::LimitLocation> locations;
    for (int f = 0; f < factory.numFaces(); ++f)
        for (int j = 0; j <= kTess; ++j)
            for (int i = 0; i <= kTess; ++i) locations.push_back({f, double(i) / kTess, double(j) / kTess});
    const far::LimitPoints limit = far::applyLimitTable(factory.create(locations), obj.positions, 3);
    std::ofstream out = openOut(dir / (std::string("reflect_") + ruleName(rule) + ".csv"));
    out << "face,i,j,x,y,z,nx,ny,nz\n";
    char line[256];
    size_t degenerate = 0;
    for (size_t r = 0; r < locations.size(); ++r) {
        const double* du = &limit.du[3 * r];
        const double* dv = &limit.dv[3 * r];
        double nrm[3] = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2], du[0] * dv[1] - du[1] * dv[0]};
        const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (!(len > 1e-12)) ++degenerate;  // written as 0 0 0; the renderer skips it
        for (double& c : nrm) c = len > 1e-12 ? c / len : 0.0;
        const int per = (kTess + 1) * (kTess + 1), rem = static_cast<int>(r % per);
        std::snprintf(line, sizeof line, "%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<int>(r / per),
                      rem % (kTess + 1), rem / (kTess + 1), limit.position[3 * r], limit.position[3 * r + 1],
                      limit.position[3 * r + 2], nrm[0], nrm[1], nrm[2]);
        out << line;
    }
    // The EPs (interior vertices of valence != 4): their limit positions, for the renderer to mark.
    const far::Mesh& mesh = factory.refiner().mesh(0);
    std::vector<far::LimitLocation> epLocations;
    std::vector<int> eps;
    for (int v = 0; v < mesh.numVertices(); ++v) {
        if (mesh.isBoundaryVertex(v) || mesh.valence(v) == 4 || mesh.vertexFaceCount(v) == 0) continue;
        // A quad of the control mesh at v; its index among the faces a location names is its
        // index among the control quads (limit_stencil_table.h).
        int f = -1;
        for (int k = 0; k < mesh.vertexFaceCount(v) && f < 0; ++k)
            if (mesh.faceSize(mesh.vertexFace(v, k)) == 4) f = mesh.vertexFace(v, k);
        if (f < 0) continue;
        int quad = 0;
        for (int g = 0; g < f; ++g) quad += mesh.faceSize(g) == 4;
        for (int c = 0; c < 4; ++c)
            if (mesh.faceVertex(f, c) == v) {
                static const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                epLocations.push_back({quad, corner[c][0], corner[c][1]});
                eps.push_back(v);
            }
    }
    std::ofstream ep = openOut(dir / (std::string("reflect_") + ruleName(rule) + "_eps.csv"));
    ep << "vertex,valence,x,y,z\n";
    if (!epLocations.empty()) {
        const far::LimitPoints at = far::applyLimitTable(factory.create(epLocations), obj.positions, 3);
        for (size_t e = 0; e < eps.size(); ++e) {
            std::snprintf(line, sizeof line, "%d,%d,%.9g,%.9g,%.9g\n", eps[e], mesh.valence(eps[e]),
                          at.position[3 * e], at.position[3 * e + 1], at.position[3 * e + 2]);
            ep << line;
        }
    }
    std::printf("reflect_%s: %s, %d faces x %d^2 cells, %zu degenerate normals, Section 4.2 fallbacks: %zu\n",
                ruleName(rule), std::filesystem::path(meshPath).filename().string().c_str(), factory.numFaces(),
                kTess, degenerate, factory.refiner().firstLevelFallbacks().size());
    for (const auto& fb : factory.refiner().firstLevelFallbacks())
        std::printf("  fallback at vertex %d: %s\n", fb.vertex, fb.reason.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
        std::fprintf(argc < 2 || argc > 3 ? stderr : stdout,
                     "usage: hnuss_pictures OUTDIR [MESH.obj]   (MESH default: %s/examples/data/closed_ep56.obj)\n",
                     HNUSS_SOURCE_DIR);
        return argc < 2 || argc > 3 ? 2 : 0;
    }
    try {
        const std::filesystem::path dir = argv[1];
        std::filesystem::create_directories(dir);
        const std::string mesh = argc == 3 ? argv[2] : std::string(HNUSS_SOURCE_DIR) + "/examples/data/closed_ep56.obj";
        struct Config {
            int n;
            double big;
        };
        for (const Config& c : {Config{5, 10.0}, Config{6, 10.0}, Config{7, 7.0}})
            for (FirstLevelRule rule : {FirstLevelRule::Section3, FirstLevelRule::Section42})
                writeBlendingFunction(dir, c.n, c.big, rule);
        for (FirstLevelRule rule : {FirstLevelRule::Section3, FirstLevelRule::Section42})
            writeReflectionData(dir, mesh, rule);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hnuss_pictures: %s\n", e.what());
        return 1;
    }
    return 0;
}
