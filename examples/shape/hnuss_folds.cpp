// hnuss_folds: fold counts of the limit surface on a generated corpus (docs/shape.md), for the
// first-level rules and the fold guard, beside Catmull–Clark (OpenSubdiv) on the meshes whose
// knot intervals are uniform.
//
//   hnuss_folds [--family NAME|all] [--seeds S] [--samples K] [--list] [--json] [--write DIR]
//
// Families (examples/shape/shape_corpus.h): cubes (per-axis intervals up to 1:4:16), caps (open
// fans of valence 3-30 on spherical caps, random intervals up to 10:1 and uniform), closed (closed
// fans of valence 3-30 on ellipsoids), adjacent (closed fans whose EPs are neighbours), triangles
// (closed triangle meshes through the NURSS step: lenses, icospheres, UV spheres, cones, capped
// cylinders), uneven (open fans whose spokes sit at random angles). Per mesh and variant
// (section42 without the fold guard, section42 with it (the default), section3, Catmull–Clark):
// flips (neighbouring samples whose normals point apart) and inverted samples (normals against the
// outside of the surface), examples/shape/fold_measure.h.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/shape/catmark_samples.h"
#include "examples/shape/fold_measure.h"
#include "examples/shape/shape_corpus.h"
#include "far/error.h"
#include "far/fold_guard.h"
#include "far/mesh.h"
#include "far/obj_io.h"

using namespace hnuss;

namespace {

struct Entry {
    test::CorpusMesh mesh;
    bool uniform = false;  // all knot intervals 1: Catmull–Clark is the reference
};

std::vector<Entry> family(const std::string& name, int seeds) {
    std::vector<Entry> out;
    auto add = [&](test::CorpusMesh m, bool uniform) { out.push_back({std::move(m), uniform}); };
    const int valences[] = {3, 5, 6, 7, 8, 10, 12, 16, 20, 24, 30};
    if (name == "cubes") {
        for (double r : {1.0, 1.5, 2.0, 3.0, 4.0}) add(test::makeCube(1, r, r * r), r == 1.0);
        for (double r : {2.0, 4.0, 8.0, 16.0}) {
            add(test::makeCube(1, 1, r), false);
            add(test::makeCube(1, r, r), false);
        }
    } else if (name == "caps") {
        for (int n : valences)
            for (double h : {0.3, 0.6}) {
                add(test::makeCapFan(n, 4, 1, h, 0), true);
                for (int s = 1; s <= seeds; ++s) add(test::makeCapFan(n, 4, 10, h, s), false);
            }
    } else if (name == "closed") {
        for (int n : valences)
            for (double c : {0.5, 1.0}) {
                add(test::makeClosedFan(n, 3, 1, c, 0), true);
                for (int s = 1; s <= seeds; ++s) add(test::makeClosedFan(n, 3, 10, c, s), false);
            }
    } else if (name == "adjacent") {
        for (int n : {3, 5, 6, 7, 8, 10, 12, 16})
            for (int k : {1, 2}) {
                add(test::makeClosedFan(n, k, 1, 1.0, 0), true);
                for (int s = 1; s <= seeds; ++s) add(test::makeClosedFan(n, k, 10, 1.0, s), false);
            }
    } else if (name == "triangles") {
        for (int n : {3, 5, 6, 8, 12, 20, 30}) {
            test::CorpusMesh lens = test::makeTriangleLens(n, 3, 0.6);
            add(lens, true);
            for (int s = 1; s <= seeds; ++s) {
                test::CorpusMesh j = lens;
                test::jitter(j, 0.3, s);
                add(j, true);
            }
        }
        for (int f : {1, 2, 3}) add(test::makeIcosphere(f), true);
        for (int n : {5, 8, 12, 20, 32}) {
            add(test::makeUvSphere(n, 8, 1.0, true), true);
            add(test::makeCone(n, 1, 1.0), true);
            add(test::makeCappedCylinder(n, 2, 1.0), true);
        }
    } else if (name == "boundary") {
        // EPs on the boundary: boundary valence 3 (regular) to 12, flat and curved half caps.
        for (int n = 2; n <= 11; ++n)
            for (double h : {0.0, 0.5}) {
                add(test::makeBoundaryFan(n, 4, 1, h, 0), true);
                for (int s = 1; s <= seeds; ++s) add(test::makeBoundaryFan(n, 4, 10, h, s), false);
            }
    } else if (name == "uneven") {
        for (int n : valences)
            for (int s = 1; s <= seeds; ++s) {
                add(test::makeCapFan(n, 4, 1, 0.5, s, true), true);
                add(test::makeCapFan(n, 4, 10, 0.5, s, true), false);
            }
    } else {
        throw std::invalid_argument("unknown family '" + name + "'");
    }
    return out;
}

const std::vector<std::string> kFamilies = {"cubes", "caps", "closed", "adjacent", "triangles", "uneven", "boundary"};
const char* const kVariants[] = {"section42 unguarded", "section42 (default)", "section3", "Catmull-Clark"};
constexpr int kNumVariants = 4;

struct Result {
    std::string name;
    long flips[kNumVariants] = {-1, -1, -1, -1};  // -1: not measured
    long inverted[kNumVariants] = {-1, -1, -1, -1};
    int blended = 0, foldsWithEither = 0;
    // Uniform all-quad meshes: the largest distance between the default rule's limit and
    // Catmull–Clark's at the same (face, u, v), over all samples and over the faces whose 1-ring
    // has no EP (where both are the same bicubic B-spline); -1 where not measured.
    double ccDistance = -1, ccDistanceAway = -1;
};

// Faces whose 4 x 4 control grid (every vertex of the faces around its corners) holds no EP,
// inside or on the boundary (a boundary vertex of more than two faces).
std::vector<char> awayFromEps(const far::Mesh& m) {
    std::vector<char> irregular(m.numVertices(), 0), away(m.numFaces(), 1);
    for (int v = 0; v < m.numVertices(); ++v)
        irregular[v] = m.isBoundaryVertex(v) ? m.valence(v) > 3 : m.valence(v) != 4;
    for (int f = 0; f < m.numFaces(); ++f)
        for (int c = 0; c < m.faceSize(f); ++c) {
            const int v = m.faceVertex(f, c);
            for (int k = 0; k < m.vertexFaceCount(v); ++k) {
                const int g = m.vertexFace(v, k);
                for (int j = 0; j < m.faceSize(g); ++j)
                    if (irregular[m.faceVertex(g, j)]) away[f] = 0;
            }
        }
    return away;
}

Result measure(const Entry& e, int samples) {
    Result r;
    r.name = e.mesh.name;
    const far::Mesh mesh = far::Mesh::fromDescriptor(e.mesh.topology);
    test::LimitSamples guardedSamples;
    auto run = [&](int variant, const far::RefineOptions& options) {
        const test::LimitSamples s = test::sampleLimit(mesh, e.mesh.positions, options, samples);
        r.flips[variant] = test::countFlips(s);
        r.inverted[variant] = test::countInverted(s, e.mesh.radialReference);
        if (variant == 1) guardedSamples = s;
    };
    run(0, {});
    const far::FoldGuardResult guard = far::guardFirstLevel(mesh, e.mesh.positions, 3, {});
    r.blended = static_cast<int>(guard.blends.size());
    r.foldsWithEither = static_cast<int>(guard.foldsWithEitherRule.size());
    far::RefineOptions guarded;
    guarded.firstLevelBlends = guard.blends;
    run(1, guarded);
    far::RefineOptions section3;
    section3.firstLevelRule = far::FirstLevelRule::Section3;
    run(2, section3);
    if (e.uniform && shape::haveCatmark()) {
        // Bfr samples level-1 quads, four per control quad: half the samples per side.
        const test::LimitSamples s = shape::sampleCatmark(e.mesh, samples / 2);
        r.flips[3] = test::countFlips(s);
        r.inverted[3] = test::countInverted(s, e.mesh.radialReference);
        bool quads = true;
        for (int n : e.mesh.topology.faceVertexCounts) quads = quads && n == 4;
        if (quads) {
            const test::LimitSamples cc = shape::sampleCatmarkOnControlFaces(e.mesh, samples);
            const std::vector<char> away = awayFromEps(mesh);
            const size_t perFace = static_cast<size_t>(samples + 1) * (samples + 1);
            r.ccDistance = r.ccDistanceAway = 0;
            for (size_t q = 0; q < cc.points.position.size() / 3; ++q) {
                double d = 0;
                for (int c = 0; c < 3; ++c)
                    d = std::max(d, std::abs(cc.points.position[3 * q + c] - guardedSamples.points.position[3 * q + c]));
                r.ccDistance = std::max(r.ccDistance, d);
                if (away[q / perFace]) r.ccDistanceAway = std::max(r.ccDistanceAway, d);
            }
        }
    }
    return r;
}

std::string cell(long total, int meshes, int measured, int all) {
    if (measured == 0) return "-";
    return std::to_string(total) + " (" + std::to_string(meshes) + ")" +
           (measured < all ? " of " + std::to_string(measured) : "");
}

void writeObj(const std::string& dir, const test::CorpusMesh& m) {
    std::string file;
    for (char c : m.name) file += (std::isalnum(static_cast<unsigned char>(c)) || c == '.') ? c : '_';
    const far::Mesh mesh = far::Mesh::fromDescriptor(m.topology);
    std::ofstream out(std::filesystem::path(dir) / (file + ".obj"));
    out << "# " << m.name << " (examples/shape/shape_corpus.h)\n";
    far::writeObj(out, mesh, m.positions);
}

int usage(const char* why) {
    if (why) std::cerr << "hnuss_folds: " << why << "\n";
    std::cerr << "usage: hnuss_folds [--family cubes|caps|closed|adjacent|triangles|uneven|boundary|all] [--seeds S]\n"
                 "                   [--samples K] [--list] [--json] [--write DIR]\n";
    return why ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::string which = "all", writeDir;
    int seeds = 3, samples = 8;
    bool list = false, json = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
            return argv[++i];
        };
        try {
            if (a == "--family") which = value();
            else if (a == "--seeds") seeds = std::stoi(value());
            else if (a == "--samples") samples = std::stoi(value());
            else if (a == "--list") list = true;
            else if (a == "--json") json = true;
            else if (a == "--write") writeDir = value();
            else if (a == "-h" || a == "--help") return usage(nullptr);
            else return usage(("unknown argument '" + a + "'").c_str());
        } catch (const std::exception& e) {
            return usage(e.what());
        }
    }
    if (seeds < 1 || seeds > 100 || samples < 2 || samples > 64 || samples % 2)
        return usage("--seeds must be 1..100, --samples an even number 2..64");
    const std::vector<std::string> names = which == "all" ? kFamilies : std::vector<std::string>{which};
    const bool progress = isatty(2);
    std::map<std::string, std::vector<Result>> results;
    try {
        for (const std::string& name : names) {
            const std::vector<Entry> entries = family(name, seeds);
            std::vector<Result>& rs = results[name];
            for (size_t k = 0; k < entries.size(); ++k) {
                if (progress) std::fprintf(stderr, "\r%s: %zu of %zu meshes ", name.c_str(), k + 1, entries.size());
                if (!writeDir.empty()) {
                    std::filesystem::create_directories(writeDir);
                    writeObj(writeDir, entries[k].mesh);
                }
                rs.push_back(measure(entries[k], samples));
            }
            if (progress) std::fprintf(stderr, "\r%60s\r", "");
        }
    } catch (const std::exception& e) {
        std::cerr << "hnuss_folds: " << e.what() << "\n";
        return 1;
    }

    if (json) {
        std::cout << "{\"samples_per_face_side\": " << samples << ", \"seeds\": " << seeds << ", \"families\": {";
        bool firstFamily = true;
        for (const auto& [name, rs] : results) {
            std::cout << (firstFamily ? "" : ",") << "\n  \"" << name << "\": [";
            firstFamily = false;
            for (size_t k = 0; k < rs.size(); ++k) {
                const Result& r = rs[k];
                std::cout << (k ? "," : "") << "\n    {\"mesh\": \"" << r.name << "\", \"blended_eps\": " << r.blended
                          << ", \"eps_folding_with_either_rule\": " << r.foldsWithEither;
                const char* keys[] = {"section42_unguarded", "section42", "section3", "catmull_clark"};
                for (int v = 0; v < kNumVariants; ++v)
                    if (r.flips[v] >= 0)
                        std::cout << ", \"" << keys[v] << "\": {\"flips\": " << r.flips[v]
                                  << ", \"inverted\": " << r.inverted[v] << "}";
                if (r.ccDistance >= 0)
                    std::cout << ", \"distance_to_catmull_clark\": {\"all\": " << r.ccDistance
                              << ", \"away_from_eps\": " << r.ccDistanceAway << "}";
                std::cout << "}";
            }
            std::cout << "\n  ]";
        }
        std::cout << "\n}}\n";
        return 0;
    }

    std::printf("flips of the limit surface (%d x %d samples per face; meshes with any in brackets; Catmull-Clark\n"
                "on the meshes with uniform intervals; blended: EPs the fold guard blended, either: EPs that\n"
                "fold with either rule)\n", samples, samples);
    std::printf("%-10s %6s", "family", "meshes");
    for (const char* v : kVariants) std::printf("  %20s", v);
    std::printf("  %8s %8s\n", "blended", "either");
    for (const std::string& name : names) {
        const std::vector<Result>& rs = results[name];
        long total[kNumVariants] = {0, 0, 0, 0};
        int meshes[kNumVariants] = {0, 0, 0, 0}, measured[kNumVariants] = {0, 0, 0, 0}, blended = 0, either = 0;
        for (const Result& r : rs) {
            for (int v = 0; v < kNumVariants; ++v)
                if (r.flips[v] >= 0) {
                    ++measured[v];
                    total[v] += r.flips[v];
                    meshes[v] += r.flips[v] > 0;
                }
            blended += r.blended;
            either += r.foldsWithEither;
        }
        std::printf("%-10s %6zu", name.c_str(), rs.size());
        for (int v = 0; v < kNumVariants; ++v)
            std::printf("  %20s", cell(total[v], meshes[v], measured[v], static_cast<int>(rs.size())).c_str());
        std::printf("  %8d %8d\n", blended, either);
        if (list)
            for (const Result& r : rs) {
                std::printf("  %-50s", r.name.c_str());
                for (int v = 0; v < kNumVariants; ++v)
                    if (r.flips[v] >= 0) std::printf(" %ld/%ld", r.flips[v], r.inverted[v]);
                    else std::printf("   -");
                std::printf("  blended %d either %d", r.blended, r.foldsWithEither);
                if (r.ccDistance >= 0) std::printf("  to CC %.2g (%.2g away from EPs)", r.ccDistance, r.ccDistanceAway);
                std::printf("\n");
            }
    }
    // The distance to Catmull–Clark where it was measured (uniform all-quad meshes).
    for (const std::string& name : names) {
        double all = -1, away = -1;
        int measured = 0;
        for (const Result& r : results[name])
            if (r.ccDistance >= 0) {
                ++measured;
                all = std::max(all, r.ccDistance);
                away = std::max(away, r.ccDistanceAway);
            }
        if (measured > 0)
            std::printf("%-10s largest distance to Catmull-Clark at the same (face, u, v), %d uniform meshes: %.3g, "
                        "%.3g on faces away from EPs\n", name.c_str(), measured, all, away);
    }
    return 0;
}
