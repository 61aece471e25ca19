// hnuss refine MESH.obj --level N -o OUT.obj: the refined mesh, with its knot intervals as tags.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "examples/common/progress.h"
#include "far/error.h"
#include "far/face_varying.h"
#include "far/limit_holes.h"
#include "far/refiner.h"
#include "examples/common/json.h"
#include "limit_eval.h"

namespace hnuss::cli {

namespace {

struct RefinedPoints {
    std::vector<double> positions;  // 3 per vertex
    std::vector<double> weights;    // 1 per vertex if rational, else empty
};

// Positions of `level`; rational control points are refined as homogeneous (w x, w y, w z, w)
// and projected back (docs/conventions.md §1, Remark 2 of the paper).
RefinedPoints refinedPoints(const far::Refiner& refiner, int level, const far::ObjData& obj) {
    RefinedPoints out;
    if (obj.weights.empty()) {
        out.positions = far::refinePoints(refiner, level, obj.positions, 3);
        return out;
    }
    const size_t n = obj.weights.size();
    std::vector<double> h(4 * n);
    for (size_t v = 0; v < n; ++v) {
        const double w = obj.weights[v];
        for (int c = 0; c < 3; ++c) h[4 * v + c] = w * obj.positions[3 * v + c];
        h[4 * v + 3] = w;
    }
    std::vector<double> r = far::refinePoints(refiner, level, h, 4);
    const size_t m = r.size() / 4;
    out.positions.resize(3 * m);
    out.weights.resize(m);
    for (size_t v = 0; v < m; ++v) {
        const double w = r[4 * v + 3];
        if (!(w > 0.0) || !std::isfinite(w))
            throw far::Error("refined vertex " + std::to_string(v) + " of level " +
                             std::to_string(level) + " has weight " + shortNumber(w) +
                             " (not > 0): cannot project the rational point");
        for (int c = 0; c < 3; ++c) out.positions[3 * v + c] = r[4 * v + c] / w;
        out.weights[v] = w;
    }
    return out;
}

void writeFile(const std::string& path, const far::Mesh& mesh, const RefinedPoints& p,
               far::BoundaryInterpolation boundary, const std::vector<char>& holes,
               const std::vector<double>& sharpness, const std::vector<double>& edgeSharpness,
               const far::ObjTexture* texture) {
    const std::vector<double>* w = p.weights.empty() ? nullptr : &p.weights;
    OutputFile out(path);  // a temporary file beside the target, renamed over it when complete
    try {
        // The mode, holes, corners and creases go with the mesh, so that it reloads with the same surface.
        far::writeObj(out.stream(), mesh, p.positions, w, boundary, &holes, &sharpness, &edgeSharpness, texture);
    } catch (const far::Error& e) {
        // writeObj's own messages do not name the file.
        const std::string what = e.what();
        throw far::Error(what.compare(0, path.size() + 1, path + ":") == 0 ? what : path + ": " + what);
    }
    out.commit();
}

int runRefine(const ParsedArgs& args) {
    const std::string& path = args.meshPath();
    const int level = args.level("--level");
    const std::string& outPath = args.required("-o", "OUT.obj");

    const auto t0 = std::chrono::steady_clock::now();
    LoadedMesh m = loadMesh(path);
    far::RefineOptions options = meshOptions(args, path, m);
    // --memory-budget bounds the whole command: the control points it keeps and the refined
    // points it makes count too; the file's topology is in the mesh now and is dropped, and the
    // mesh moves into the Refiner rather than being copied.
    // The texture coordinates (the file's vt), refined on their own topology (far/face_varying.h)
    // once the mesh is, so that the budget counts what the mesh's levels hold.
    std::vector<far::FaceVaryingChannel> channels = std::move(m.obj.topology.faceVarying);
    std::unique_ptr<far::FaceVaryingRefiner> uv;
    m.obj.topology = {};
    options.callerHeldBytes = int64_t(sizeof(double)) * int64_t(m.obj.positions.capacity() + m.obj.weights.capacity());
    options.callerBytesPerFinestVertex = int64_t(sizeof(double)) * (m.obj.weights.empty() ? 4 : 9);
    far::Refiner refiner(std::move(m.mesh), options);
    RefinedPoints p;
    far::ObjTexture texture;
    tools::Progress progress("hnuss refine", progressForced(args));
    try {
        // One level at a time for the progress line, the whole request checked first. Each level
        // has about 4 times the work of the one before: that is what the fraction counts.
        refiner.checkRefinementTo(level);
        const double total = (std::pow(4.0, level + 1) - 1) / 3;
        for (int k = 1; k <= level; ++k) {
            progress.update("level " + std::to_string(k) + " of " + std::to_string(level),
                            (std::pow(4.0, k) - 1) / 3 / total);
            refiner.refineTo(k);
        }
        progress.update("points of level " + std::to_string(level), -1);
        p = refinedPoints(refiner, level, m.obj);
        if (!channels.empty()) {
            progress.update("texture coordinates of level " + std::to_string(level), -1);
            far::RefineOptions channelOptions = options;
            channelOptions.callerHeldBytes += refiner.memoryBytes() +
                                              int64_t(sizeof(double)) * int64_t(p.positions.capacity() + p.weights.capacity());
            uv = std::make_unique<far::FaceVaryingRefiner>(refiner.mesh(0), channels[0], channelOptions);
            uv->refineTo(level);
            texture.uvs = far::refineChannel(*uv, level, m.obj.uvs, 2);
            texture.corners = far::channelCorners(refiner, *uv, level);
            texture.interpolation = options.faceVarying;
        }
    } catch (const far::Error& e) {
        rethrowWithMesh(path, e);
    }
    progress.clear();
    warnFirstLevelFallbacks(path, refiner);
    progress.update("writing " + outPath, -1);
    const far::Mesh& mesh = refiner.mesh(level);
    // Corner sharpness of the level (decremented per level, as OpenSubdiv's), the holes, the mode.
    writeFile(outPath, mesh, p, options.boundaryInterpolation, far::levelHoles(refiner, level),
              refiner.vertexSharpness(level), refiner.edgeSharpness(level), uv ? &texture : nullptr);
    progress.clear();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    if (outPath != "-")
        std::cout << outPath << ": level " << level << ", " << mesh.numVertices() << " vertices, "
                  << mesh.numFaces() << " faces, " << mesh.numEdges() << " edges"
                  << (p.weights.empty() ? "" : ", rational") << " (" << shortNumber(ms)
                  << " ms)\n";
    return kExitOk;
}

}  // namespace

const Command& refineCommand() {
    static const Command c{
        "refine",
        "MESH.obj --level N -o OUT.obj",
        "refine to level N and write the mesh as OBJ with its knot intervals as tags",
        "The output reloads: one \"t interval 2/1/0 i j d\" tag per edge. Rational meshes\n"
        "(\"v x y z w\") are refined in homogeneous coordinates and written with weights.\n"
        "OUT.obj may be '-' for standard output (then no summary line is printed).",
        {{"--level", "N", "refinement level, 0 (the control mesh) to " +
                              std::to_string(far::Refiner::kMaxLevel)},
         {"-o", "OUT.obj", "output file"}},
        &runRefine,
    };
    return c;
}

}  // namespace hnuss::cli
