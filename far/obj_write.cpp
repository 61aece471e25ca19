// Writing OBJ files that read back the same (far/obj_io.h, docs/conventions.md §1).
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "error.h"
#include "internal/obj_statement.h"
#include "mesh.h"
#include "obj_io.h"

namespace hnuss::far {

using obj::kEndLine;
using obj::kHeaderPrefix;

void writeObj(std::ostream& out, const Mesh& mesh, const std::vector<double>& positions,
              const std::vector<double>* weights, std::optional<BoundaryInterpolation> boundary,
              const std::vector<char>* holes, const std::vector<double>* sharpness,
              const std::vector<double>* edgeSharpness, const ObjTexture* texture) {
    if (texture) {
        if (texture->corners.size() != static_cast<size_t>(mesh.numHalfEdges()) || texture->uvs.size() % 2 != 0)
            throw Error("writeObj: " + std::to_string(texture->corners.size()) + " texture corners for " +
                        std::to_string(mesh.numHalfEdges()) + " face corners, " + std::to_string(texture->uvs.size()) +
                        " texture numbers (2 per value)");
        for (int x : texture->corners)
            if (x < 0 || static_cast<size_t>(x) >= texture->uvs.size() / 2)
                throw Error("writeObj: texture index " + std::to_string(x) + " out of range");
        for (double x : texture->uvs)
            if (!std::isfinite(x)) throw Error("writeObj: a texture coordinate is not finite");
    }
    if (edgeSharpness && !edgeSharpness->empty() && edgeSharpness->size() != static_cast<size_t>(mesh.numEdges()))
        throw Error("writeObj: " + std::to_string(edgeSharpness->size()) + " edge sharpness values for " +
                    std::to_string(mesh.numEdges()) + " edges");
    if (sharpness && !sharpness->empty() && sharpness->size() != static_cast<size_t>(mesh.numVertices()))
        throw Error("writeObj: " + std::to_string(sharpness->size()) + " sharpness values for " +
                    std::to_string(mesh.numVertices()) + " vertices");
    if (holes && holes->size() != static_cast<size_t>(mesh.numFaces()))
        throw Error("writeObj: " + std::to_string(holes->size()) + " hole flags for " +
                    std::to_string(mesh.numFaces()) + " faces");
    const int nv = mesh.numVertices();
    if (positions.size() != static_cast<size_t>(nv) * 3)
        throw Error("writeObj: " + std::to_string(positions.size()) + " position values for " +
                    std::to_string(nv) + " vertices (expected " + std::to_string(int64_t(nv) * 3) +
                    ")");
    if (weights && weights->size() != static_cast<size_t>(nv))
        throw Error("writeObj: " + std::to_string(weights->size()) + " weights for " +
                    std::to_string(nv) + " vertices");
    // Refuse what would not reload (parseObj requires finite coordinates and weights > 0).
    for (size_t i = 0; i < positions.size(); ++i)
        if (!std::isfinite(positions[i]))
            throw Error("writeObj: vertex " + std::to_string(i / 3) +
                        " has a non-finite coordinate");
    if (weights)
        for (size_t i = 0; i < weights->size(); ++i)
            if (!((*weights)[i] > 0) || !std::isfinite((*weights)[i]))
                throw Error("writeObj: vertex " + std::to_string(i) + " has weight " +
                            std::to_string((*weights)[i]) + " (must be finite and > 0)");
    // Format into a local buffer and write in blocks: ostream formatting per number is slow.
    std::string buf;
    buf.reserve(size_t(1) << 16);
    char tmp[160];
    auto flush = [&](bool force) {
        if (force || buf.size() > (size_t(1) << 16) - 200) {
            out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
        }
    };
    // First and last lines: the counts, and the end (docs/conventions.md §1), so that a reader can
    // tell a complete file from one cut short.
    {
        const int len = std::snprintf(tmp, sizeof tmp, "%s %d vertices, %d faces, %d interval tags\n",
                                      kHeaderPrefix, nv, mesh.numFaces(), mesh.numEdges());
        buf.append(tmp, static_cast<size_t>(len));
    }
    for (int v = 0; v < nv; ++v) {
        const double* p = &positions[static_cast<size_t>(v) * 3];
        int len = weights
                      ? std::snprintf(tmp, sizeof tmp, "v %.17g %.17g %.17g %.17g\n", p[0], p[1],
                                      p[2], (*weights)[v])
                      : std::snprintf(tmp, sizeof tmp, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (size_t i = 0; texture && i < texture->uvs.size(); i += 2) {
        const int len = std::snprintf(tmp, sizeof tmp, "vt %.17g %.17g\n", texture->uvs[i], texture->uvs[i + 1]);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int f = 0; f < mesh.numFaces(); ++f) {
        buf += 'f';
        for (int k = 0; k < mesh.faceSize(f); ++k) {
            int len = texture ? std::snprintf(tmp, sizeof tmp, " %d/%d", mesh.faceVertex(f, k) + 1,
                                              texture->corners[mesh.faceOffset(f) + k] + 1)
                              : std::snprintf(tmp, sizeof tmp, " %d", mesh.faceVertex(f, k) + 1);
            buf.append(tmp, static_cast<size_t>(len));
            flush(false);
        }
        buf += '\n';
    }
    for (int e = 0; e < mesh.numEdges(); ++e) {
        auto ev = mesh.edgeVertices(e);
        int len = std::snprintf(tmp, sizeof tmp, "t interval 2/1/0 %d %d %.17g\n", ev[0], ev[1],
                                mesh.edgeInterval(e));
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int v = 0; v < nv; ++v) {
        const double s = sharpness ? (sharpness->empty() ? 0.0 : (*sharpness)[v]) : mesh.vertexSharpness(v);
        if (s <= 0.0) continue;
        const int len = std::snprintf(tmp, sizeof tmp, "t corner 1/1/0 %d %.17g\n", v, s);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int e = 0; e < mesh.numEdges(); ++e) {
        const double s = edgeSharpness ? (edgeSharpness->empty() ? 0.0 : (*edgeSharpness)[e]) : mesh.edgeSharpness(e);
        if (s <= 0.0) continue;
        const auto ev = mesh.edgeVertices(e);
        const int len = std::snprintf(tmp, sizeof tmp, "t crease 2/1/0 %d %d %.17g\n", ev[0], ev[1], s);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (holes ? (*holes)[f] != 0 : mesh.isHole(f)) {
            const int len = std::snprintf(tmp, sizeof tmp, "t hole 1/0/0 %d\n", f);
            buf.append(tmp, static_cast<size_t>(len));
            flush(false);
        }
    if (boundary) {
        const int len = std::snprintf(tmp, sizeof tmp, "t interpolateboundary 1/0/0 %d\n",
                                      boundaryInterpolationTagValue(*boundary));
        buf.append(tmp, static_cast<size_t>(len));
    }
    if (texture && texture->interpolation) {
        // OpenSubdiv's shapes number the options in the enum's order (obj_tags.cpp).
        const int len = std::snprintf(tmp, sizeof tmp, "t facevaryinginterpolateboundary 1/0/0 %d\n",
                                      static_cast<int>(*texture->interpolation));
        buf.append(tmp, static_cast<size_t>(len));
    }
    buf += kEndLine;
    buf += '\n';
    flush(true);
    if (!out) throw Error("writeObj: write failed");
}

}  // namespace hnuss::far
