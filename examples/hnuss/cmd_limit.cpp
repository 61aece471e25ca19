// hnuss limit MESH.obj --tess K -o OUT.obj: the limit surface tessellated, K x K quads per face of
// the evaluation domain (far/limit_stencil_table.h), with normals.
//
// Faces that are not part of the limit (holes, boundary interpolation none: far/limit_holes.h)
// and faces without area of a reloaded refined level (LimitStencilFactory::isHole) are left out; the n-th face drawn gets (K+1)^2 vertices row-major (v outer, u inner) at u = i/K,
// v = j/K, so vertex (i, j) of it is OBJ vertex n (K+1)^2 + j (K+1) + i + 1 (n = the face itself
// without holes); the same index for its "vn". Quads
// (i,j) (i+1,j) (i+1,j+1) (i,j+1): the orientation of the control face ((0,0) at its first
// corner, (1,0) at its second). Faces are not welded: a boundary shared by two faces appears
// once in each, at coinciding positions (the limit surface is continuous).
//
// Normals: du x dv normalized. Where that is degenerate (du or dv zero, e.g. on a face with a zero
// knot interval, or du and dv parallel), the fallback is, in order: the average of the normals of
// samples of other faces at the same position (within 1e-9 of the mesh size); the average of the
// nearest non-degenerate samples of the same face (growing square rings); (0, 0, 1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "commands.h"
#include "examples/common/progress.h"
#include "far/error.h"
#include "far/face_varying.h"
#include "far/limit_stencil_factory.h"
#include "examples/common/json.h"
#include "limit_eval.h"

namespace hnuss::cli {

namespace {

constexpr int kMaxTess = 256;
// Vertices written at most (positions and normals are held in memory: 48 bytes each).
constexpr int64_t kMaxVertices = int64_t(1) << 24;

int parseTess(const ParsedArgs& args) {
    const std::string& text = args.required("--tess", "K");
    bool digits = !text.empty() && text.size() <= 9;
    for (char c : text) digits = digits && c >= '0' && c <= '9';
    const int k = digits ? std::stoi(text) : -1;
    if (k < 1 || k > kMaxTess)
        throw UsageError(args.command + ": --tess must be an integer from 1 to " +
                         std::to_string(kMaxTess) + ", got " + quoted(text));
    return k;
}

struct Vec3 {
    double x = 0, y = 0, z = 0;
};
Vec3 load(const std::vector<double>& a, int64_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Without overflow or underflow in the squares (coordinates of 1e200 or 1e-200 are finite).
double norm(const Vec3& a) { return std::hypot(a.x, a.y, a.z); }
Vec3 scaled(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }

struct Tessellation {
    int tess = 0;
    int faces = 0;                // drawn
    std::vector<int> faceIds;     // location face of each drawn face
    int holes = 0;                // left out
    int64_t perFace = 0;
    std::vector<double> position, normal;  // 3 per vertex
    std::vector<char> valid;               // du x dv was not degenerate
    std::vector<double> uv;                // 2 per vertex: the file's texture coordinates, or empty
    int64_t fallbacks = 0;                 // normals from the fallback
    int64_t defaultNormals = 0;            // of those, (0, 0, 1)
    int64_t size() const { return static_cast<int64_t>(valid.size()); }
};

// Size of the mesh for the tolerances: bounding-box diagonal plus the largest coordinate (so
// that the tolerance is never below the rounding of the coordinates themselves).
double meshScale(const std::vector<double>& positions) {
    if (positions.empty()) return 0.0;
    double lo[3] = {positions[0], positions[1], positions[2]}, hi[3] = {lo[0], lo[1], lo[2]};
    double maxAbs = 0;
    for (size_t i = 0; i < positions.size(); ++i) {
        const double x = positions[i];
        if (!std::isfinite(x)) continue;
        lo[i % 3] = std::min(lo[i % 3], x);
        hi[i % 3] = std::max(hi[i % 3], x);
        maxAbs = std::max(maxAbs, std::fabs(x));
    }
    const double d = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                               (hi[2] - lo[2]) * (hi[2] - lo[2]));
    return std::isfinite(d) ? d + maxAbs : maxAbs;
}

// Normals of the degenerate samples: see the file comment.
void fallbackNormals(Tessellation& t, double scale) {
    std::vector<int64_t> bad;
    for (int64_t i = 0; i < t.size(); ++i)
        if (!t.valid[i]) bad.push_back(i);
    t.fallbacks = static_cast<int64_t>(bad.size());
    if (bad.empty()) return;

    std::vector<Vec3> sum(bad.size());
    // 1. Samples of other faces at the same position. Each degenerate sample is entered in the 27
    // cells around its own, so that one look-up per sample finds every one within h.
    const double h = 1e-9 * scale;
    if (h > 0 && std::isfinite(h)) {
        struct Key {
            int64_t x, y, z;
            bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
        };
        struct KeyHash {
            size_t operator()(const Key& k) const {
                uint64_t a = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
                a ^= static_cast<uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (a << 6) + (a >> 2);
                a ^= static_cast<uint64_t>(k.z) * 0x165667B19E3779F9ull + (a << 6) + (a >> 2);
                return static_cast<size_t>(a);
            }
        };
        auto cell = [&](const Vec3& p, Key& k) {
            const double c[3] = {std::floor(p.x / h), std::floor(p.y / h), std::floor(p.z / h)};
            for (double v : c)
                if (!(std::fabs(v) < 4e18)) return false;  // also NaN
            k = {static_cast<int64_t>(c[0]), static_cast<int64_t>(c[1]), static_cast<int64_t>(c[2])};
            return true;
        };
        std::unordered_map<Key, std::vector<int>, KeyHash> cells;
        for (size_t b = 0; b < bad.size(); ++b) {
            Key k;
            if (!cell(load(t.position, bad[b]), k)) continue;
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz)
                        cells[Key{k.x + dx, k.y + dy, k.z + dz}].push_back(static_cast<int>(b));
        }
        for (int64_t i = 0; i < t.size(); ++i) {
            if (!t.valid[i]) continue;
            const Vec3 q = load(t.position, i);
            Key k;
            if (!cell(q, k)) continue;
            auto it = cells.find(k);
            if (it == cells.end()) continue;
            const Vec3 n = load(t.normal, i);
            for (int b : it->second) {
                if (bad[b] / t.perFace == i / t.perFace) continue;  // other faces only
                const Vec3 p = load(t.position, bad[b]);
                const Vec3 d{p.x - q.x, p.y - q.y, p.z - q.z};
                if (norm(d) > h) continue;
                sum[b].x += n.x;
                sum[b].y += n.y;
                sum[b].z += n.z;
            }
        }
    }

    const int k1 = t.tess + 1;
    for (size_t b = 0; b < bad.size(); ++b) {
        const int64_t i = bad[b];
        Vec3 s = sum[b];
        // 2. The nearest non-degenerate samples of the same face.
        const int64_t base = (i / t.perFace) * t.perFace;
        const int iu = static_cast<int>((i - base) % k1), iv = static_cast<int>((i - base) / k1);
        for (int r = 1; norm(s) <= 1e-12 && r <= t.tess; ++r) {
            s = Vec3{};
            for (int jv = std::max(0, iv - r); jv <= std::min(t.tess, iv + r); ++jv)
                for (int ju = std::max(0, iu - r); ju <= std::min(t.tess, iu + r); ++ju) {
                    if (std::max(std::abs(ju - iu), std::abs(jv - iv)) != r) continue;
                    const int64_t j = base + int64_t(jv) * k1 + ju;
                    if (!t.valid[j]) continue;
                    const Vec3 n = load(t.normal, j);
                    s.x += n.x;
                    s.y += n.y;
                    s.z += n.z;
                }
        }
        // 3. (0, 0, 1).
        const double len = norm(s);
        if (!(len > 1e-12) || !std::isfinite(len)) {
            s = Vec3{0, 0, 1};
            ++t.defaultNormals;
        } else {
            s = Vec3{s.x / len, s.y / len, s.z / len};
        }
        t.normal[3 * i] = s.x;
        t.normal[3 * i + 1] = s.y;
        t.normal[3 * i + 2] = s.z;
    }
}

Tessellation tessellate(far::LimitStencilFactory& factory, const ControlPoints& points,
                        double scale, int tess, const std::string& meshPath, tools::Progress& progress) {
    Tessellation t;
    t.tess = tess;
    for (int f = 0; f < factory.numFaces(); ++f)
        if (!factory.isHole(f)) t.faceIds.push_back(f);
    t.faces = static_cast<int>(t.faceIds.size());
    t.holes = factory.numFaces() - t.faces;
    const int k1 = tess + 1;
    t.perFace = int64_t(k1) * k1;
    const int64_t total = int64_t(t.faces) * t.perFace;  // faces < 2^31, perFace <= 257^2
    if (total > kMaxVertices)
        throw far::Error(std::filesystem::path(meshPath).filename().string() + ": " +
                         std::to_string(t.faces) + " faces at --tess " + std::to_string(tess) +
                         " would be " + std::to_string(total) + " vertices, more than the limit of " +
                         std::to_string(kMaxVertices) + " (use a smaller --tess)");
    t.position.resize(3 * total);
    t.normal.resize(3 * total);
    t.valid.assign(total, 0);

    const double tiny = 1e-12 * scale;
    const int facesPerBatch =
        static_cast<int>(std::max<int64_t>(1, static_cast<int64_t>(kLimitBatch) / t.perFace));
    std::vector<far::LimitLocation> batch;
    for (int f0 = 0; f0 < t.faces; f0 += facesPerBatch) {
        const int f1 = std::min(t.faces, f0 + facesPerBatch);
        progress.update("faces " + std::to_string(f0) + " to " + std::to_string(f1 - 1) + " of " +
                            std::to_string(t.faces),
                        double(f0) / t.faces);
        batch.clear();
        for (int f = f0; f < f1; ++f)
            for (int j = 0; j < k1; ++j)
                for (int i = 0; i < k1; ++i)
                    batch.push_back({t.faceIds[f], static_cast<double>(i) / tess, static_cast<double>(j) / tess});
        const LimitSamples s = evaluateLimit(factory, points, batch, meshPath, [&](size_t n) {
            const int64_t g = int64_t(f0) * t.perFace + static_cast<int64_t>(n);
            const int64_t r = g % t.perFace;
            return std::filesystem::path(meshPath).filename().string() + ": face " +
                   std::to_string(t.faceIds[g / t.perFace]) + " at (u, v) = (" + std::to_string(r % k1) + "/" +
                   std::to_string(tess) + ", " + std::to_string(r / k1) + "/" + std::to_string(tess) +
                   ")";
        });
        const int64_t offset = int64_t(f0) * t.perFace;
        for (size_t n = 0; n < s.size(); ++n) {
            const int64_t g = offset + static_cast<int64_t>(n);
            for (int c = 0; c < 3; ++c) t.position[3 * g + c] = s.position[3 * n + c];
            const Vec3 du{s.du[3 * n], s.du[3 * n + 1], s.du[3 * n + 2]};
            const Vec3 dv{s.dv[3 * n], s.dv[3 * n + 1], s.dv[3 * n + 2]};
            // The cross product of the unit tangents: du x dv itself overflows or underflows for
            // coordinates beyond about 1e77 or below 1e-100.
            const double lu = norm(du), lv = norm(dv);
            const bool tangents = std::isfinite(lu) && std::isfinite(lv) && lu > tiny && lv > tiny;
            const Vec3 nn = tangents ? cross(scaled(du, 1 / lu), scaled(dv, 1 / lv)) : Vec3{};
            const double ln = norm(nn);
            const bool ok = tangents && ln > 1e-12;
            if (!ok) continue;
            t.valid[g] = 1;
            t.normal[3 * g] = nn.x / ln;
            t.normal[3 * g + 1] = nn.y / ln;
            t.normal[3 * g + 2] = nn.z / ln;
        }
    }
    fallbackNormals(t, scale);
    return t;
}

// The texture coordinates' limit (far/face_varying.h) at every vertex of the tessellation, in
// batches of faces as the positions.
void tessellateChannel(far::FaceVaryingRefiner& channel, const std::vector<double>& values, Tessellation& t) {
    const int k1 = t.tess + 1;
    const int facesPerBatch = static_cast<int>(std::max<int64_t>(1, static_cast<int64_t>(kLimitBatch) / t.perFace));
    t.uv.resize(2 * static_cast<size_t>(t.size()));
    std::vector<far::LimitLocation> batch;
    for (int f0 = 0; f0 < t.faces; f0 += facesPerBatch) {
        const int f1 = std::min(t.faces, f0 + facesPerBatch);
        batch.clear();
        for (int f = f0; f < f1; ++f)
            for (int j = 0; j < k1; ++j)
                for (int i = 0; i < k1; ++i)
                    batch.push_back({t.faceIds[f], static_cast<double>(i) / t.tess, static_cast<double>(j) / t.tess});
        const std::vector<double> uv = far::applyTable(channel.limitStencils(batch), values, 2);
        std::copy(uv.begin(), uv.end(), t.uv.begin() + 2 * int64_t(f0) * t.perFace);
    }
}

void writeTessellation(OutputFile& out, const Tessellation& t, const std::string& meshPath,
                       const far::RefineOptions& options) {
    const int k = t.tess, k1 = k + 1;
    const int64_t quads = int64_t(t.faces) * k * k;
    std::string& b = out.buffer();
    b += "# hnuss limit: limit surface of " + std::filesystem::path(meshPath).filename().string() +
         " (--alpha " + toString(options.alpha) + ", --first-level " +
         toString(options.firstLevelRule) + ")\n";
    b += "# tess " + std::to_string(k) + ": " + std::to_string(t.faces) + " faces, " +
         std::to_string(t.size()) + " vertices, " + std::to_string(quads) + " quads\n";
    if (t.holes)
        b += "# " + std::to_string(t.holes) + " faces left out: holes, or no area (zero polygons and strips of a refined level)\n";
    b += "# per face (K+1)^2 vertices, row-major (v outer, u inner) at u = i/K, v = j/K, then K*K\n"
         "# quads oriented like the face; vn = normalized du x dv, " +
         std::to_string(t.fallbacks) + " from the fallback (degenerate du x dv)\n";
    for (int64_t i = 0; i < t.size(); ++i) {
        b += "v ";
        appendNumber(b, t.position[3 * i]);
        b += ' ';
        appendNumber(b, t.position[3 * i + 1]);
        b += ' ';
        appendNumber(b, t.position[3 * i + 2]);
        b += '\n';
        out.flushIfFull();
    }
    for (int64_t i = 0; i < t.size(); ++i) {
        b += "vn ";
        appendNumber(b, t.normal[3 * i]);
        b += ' ';
        appendNumber(b, t.normal[3 * i + 1]);
        b += ' ';
        appendNumber(b, t.normal[3 * i + 2]);
        b += '\n';
        out.flushIfFull();
    }
    for (size_t i = 0; i < t.uv.size(); i += 2) {
        b += "vt ";
        appendNumber(b, t.uv[i]);
        b += ' ';
        appendNumber(b, t.uv[i + 1]);
        b += '\n';
        out.flushIfFull();
    }
    for (int f = 0; f < t.faces; ++f) {
        const int64_t base = int64_t(f) * t.perFace + 1;
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) {
                const int64_t a = base + int64_t(j) * k1 + i;
                const int64_t c[4] = {a, a + 1, a + k1 + 1, a + k1};
                b += 'f';
                for (int64_t x : c) {
                    const std::string s = std::to_string(x);
                    b += ' ';
                    b += s;
                    b += t.uv.empty() ? "//" : "/" + s + "/";
                    b += s;
                }
                b += '\n';
            }
        out.flushIfFull();
    }
}

int runLimit(const ParsedArgs& args) {
    const std::string& path = args.meshPath();
    const int tess = parseTess(args);
    const std::string& outPath = args.required("-o", "OUT.obj");

    const auto t0 = std::chrono::steady_clock::now();
    LoadedMesh m = loadMesh(path);
    const ControlPoints points = controlPoints(m.obj);
    const far::RefineOptions options = meshOptions(args, path, m);
    std::unique_ptr<far::LimitStencilFactory> factory;
    try {
        factory = std::make_unique<far::LimitStencilFactory>(m.mesh, options);
    } catch (const far::Error& e) {
        rethrowWithMesh(path, e);
    }
    warnFirstLevelFallbacks(path, factory->refiner());
    tools::Progress progress("hnuss limit", progressForced(args));
    Tessellation t = tessellate(*factory, points, meshScale(m.obj.positions), tess, path, progress);
    if (!m.obj.topology.faceVarying.empty()) {
        progress.update("texture coordinates", -1);
        try {
            far::FaceVaryingRefiner uv(m.mesh, m.obj.topology.faceVarying[0], options);
            tessellateChannel(uv, m.obj.uvs, t);
        } catch (const far::Error& e) {
            rethrowWithMesh(path, e);
        }
    }

    progress.update("writing " + outPath, -1);
    OutputFile out(outPath);
    writeTessellation(out, t, path, options);
    out.commit();
    progress.clear();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!out.isStdout()) {
        std::cout << outPath << ": tess " << tess << ", " << t.faces << " faces, " << t.size()
                  << " vertices, " << int64_t(t.faces) * tess * tess << " quads";
        if (t.holes) std::cout << ", " << t.holes << " faces left out (holes or no area)";
        if (t.fallbacks)
            std::cout << ", " << t.fallbacks << " degenerate normals replaced"
                      << (t.defaultNormals ? " (" + std::to_string(t.defaultNormals) + " by (0,0,1))"
                                           : std::string());
        std::cout << " (" << shortNumber(ms) << " ms)\n";
    }
    return kExitOk;
}

}  // namespace

const Command& limitCommand() {
    static const Command c{
        "limit",
        "MESH.obj --tess K -o OUT.obj",
        "tessellate the limit surface, K*K quads with normals per face",
        "Per face of the evaluation domain (the control quads, then the NURSS quads of non-quad\n"
        "faces; see 'hnuss eval --help'), (K+1)^2 vertices row-major (v outer, u inner) at\n"
        "u = i/K, v = j/K, each with a \"vn\" normal, and K*K quads \"f a//a b//b c//c d//d\"\n"
        "oriented like the face (\"f a/a/a ...\" with a \"vt\" per vertex when the mesh has texture\n"
        "coordinates: their limit, --face-varying). Faces are not welded; shared boundaries coincide. Normals are\n"
        "du x dv normalized; where that is degenerate (a zero knot interval, du parallel to dv)\n"
        "they are the average normal of other faces' samples at the same point, else of the\n"
        "nearest samples of the same face, else (0, 0, 1). At most " +
            std::to_string(kMaxVertices) +
            " vertices in all.\n"
            "OUT.obj may be '-' for standard output (then no summary line is printed).",
        {{"--tess", "K", "quads per face side, 1 to " + std::to_string(kMaxTess)},
         {"-o", "OUT.obj", "output file"}},
        &runLimit,
    };
    return c;
}

}  // namespace hnuss::cli
