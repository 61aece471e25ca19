#include "memory_estimate.h"

#include <algorithm>
#include <cinttypes>
#include <climits>
#include <cstdio>

#include "../mesh.h"
#include "split_classes.h"

namespace hnuss::far {

namespace {

// Saturating arithmetic: an estimate of an absurd request must compare above any budget, not wrap.
constexpr int64_t kSaturated = INT64_MAX / 4;
int64_t add(int64_t a, int64_t b) {
    int64_t r;
    if (__builtin_add_overflow(a, b, &r) || r > kSaturated) return kSaturated;
    return r;
}
int64_t mul(int64_t a, int64_t b) {
    int64_t r;
    if (__builtin_mul_overflow(a, b, &r) || r > kSaturated) return kSaturated;
    return r;
}

}  // namespace

LevelCounts countsOf(const Mesh& mesh) {
    LevelCounts c;
    c.vertices = mesh.numVertices();
    c.edges = mesh.numEdges();
    c.faces = mesh.numFaces();
    c.corners = mesh.numHalfEdges();
    for (int e = 0; e < mesh.numEdges(); ++e) c.zeroEdges += mesh.edgeInterval(e) == 0.0;
    for (int f = 0; f < mesh.numFaces(); ++f) {
        const int n = mesh.faceSize(f);
        if (n != 4) c.nonQuadSquares = add(c.nonQuadSquares, int64_t(n) * n);
        // The split step's own classification (split_classes.h); faces it refuses count as 4-splits.
        switch (classifyFace(mesh, f)) {
            case FaceClass::Zero:
                ++c.zeroFaces;
                c.zeroFaceCorners += n;
                break;
            case FaceClass::SplitIn2Even:
            case FaceClass::SplitIn2Odd: ++c.facesSplitIn2; break;
            default: break;
        }
    }
    return c;
}

LevelCounts splitCounts(const LevelCounts& p) {
    // Vertex points, edge points (nonzero edges), face points (4-splits). A nonzero edge becomes
    // two, a 4-split adds four nonzero edges inside, a 2-split one zero edge.
    const int64_t in4 = std::max<int64_t>(0, p.faces - p.facesSplitIn2 - p.zeroFaces);
    const int64_t nonzero = p.edges - p.zeroEdges;
    LevelCounts c;
    c.vertices = add(add(p.vertices, nonzero), in4);
    c.edges = add(add(mul(2, nonzero), p.zeroEdges), add(mul(4, in4), p.facesSplitIn2));
    c.faces = add(add(mul(4, in4), mul(2, p.facesSplitIn2)), p.zeroFaces);
    c.corners = add(add(mul(16, in4), mul(8, p.facesSplitIn2)), p.zeroFaceCorners);
    c.zeroEdges = add(p.zeroEdges, p.facesSplitIn2);
    c.facesSplitIn2 = mul(2, p.facesSplitIn2);
    c.zeroFaces = p.zeroFaces;
    c.zeroFaceCorners = p.zeroFaceCorners;
    c.nonQuadSquares = p.nonQuadSquares;
    return c;
}

LevelCounts nurssCounts(const LevelCounts& p) {
    // Every face with n corners becomes n quads around its face point, every edge two edges plus
    // one per face corner (face point to edge point). No zero intervals (the step refuses them).
    LevelCounts c;
    c.vertices = add(add(p.vertices, p.edges), p.faces);
    c.faces = p.corners;
    c.edges = add(mul(2, p.edges), p.corners);
    c.corners = mul(4, p.corners);
    return c;
}

int64_t meshBytes(const LevelCounts& c) {
    // Per corner: heVertex, heFace, heEdge, heTwin, heNext (5 ints), three vertex-slot arrays
    // (reserved at 9/8 of the corners), the build's bucket. Per edge: edgeHalfEdge, interval.
    // Per vertex: offsets, boundary flag, build temporaries (5 ints). Per face: offsets.
    const int64_t perCorner = mul(c.corners, 5 * 4 + 4) + mul(c.corners + c.corners / 8, 3 * 4);
    return add(add(perCorner, mul(c.edges, 4 + 8)), add(mul(c.vertices, 4 + 1 + 5 * 4), mul(c.faces, 4)));
}

int64_t faceListBytes(const LevelCounts& c) {
    // counts, indices, one interval per corner.
    return add(mul(c.faces, 4), mul(c.corners, 4 + 8));
}

int64_t splitTableEntries(const LevelCounts& p) {
    const int64_t in4 = std::max<int64_t>(0, p.faces - p.facesSplitIn2 - p.zeroFaces);
    return add(add(mul(p.vertices, 9), mul(p.edges - p.zeroEdges, 6)),
               add(mul(in4, 4), mul(p.nonQuadSquares, 4)));
}

int64_t nurssTableEntries(const LevelCounts& p) {
    // Eq 7 vertex points read the 2n + 1 ring; edge points 6; a face point its n corners.
    return add(add(mul(p.vertices, 9), mul(p.edges, 6)), add(p.corners, mul(p.nonQuadSquares, 2)));
}

int64_t tableBytes(int64_t rows, int64_t entries, int realSize, int weightArrays) {
    return add(mul(rows, 4 + 8), mul(entries, add(4, mul(realSize, weightArrays))));
}

namespace {

// The step's table in double, the children's origins (kind + index), the parent's child offsets,
// and the step's per-edge / per-face scratch arrays.
int64_t stepBytes(const LevelCounts& p, const LevelCounts& c, int64_t entries) {
    return add(add(tableBytes(c.vertices, entries, 8), mul(c.vertices, 8)),
               add(mul(p.faces, 4 + 4 + 1), mul(p.edges, 4)));
}

}  // namespace

RefinementEstimate estimateRefinement(const LevelCounts& counts, int fromLevel, int toLevel,
                                      bool nurssFirst) {
    RefinementEstimate e;
    e.fromLevel = fromLevel;
    e.toLevel = toLevel;
    LevelCounts c = counts;
    int64_t bytes = 0;
    for (int level = fromLevel + 1; level <= toLevel; ++level) {
        const bool nurss = nurssFirst && level == fromLevel + 1;
        const LevelCounts next = nurss ? nurssCounts(c) : splitCounts(c);
        const int64_t entries = nurss ? nurssTableEntries(c) : splitTableEntries(c);
        // The parent's mesh (built for the split), the new table and face list; the finest
        // level's mesh is built from its face list (both alive then).
        if (level > fromLevel + 1) bytes = add(bytes, meshBytes(c));
        bytes = add(bytes, add(stepBytes(c, next, entries), faceListBytes(next)));
        if (level == toLevel) bytes = add(bytes, meshBytes(next));
        if (e.overflow.empty()) {
            // Vertex, face and corner indices are int; so are edge indices, and the vertex-slot
            // arrays hold a slot per corner plus one per boundary vertex.
            const int64_t slots = add(next.corners, next.vertices);
            const char* what = nullptr;
            int64_t count = 0;
            if (next.vertices > INT32_MAX) what = "vertices", count = next.vertices;
            else if (next.faces > INT32_MAX) what = "faces", count = next.faces;
            else if (next.edges > INT32_MAX) what = "edges", count = next.edges;
            else if (slots > INT32_MAX) what = "face corners and vertex slots", count = slots;
            if (what) {
                e.overflow = what;
                e.overflowLevel = level;
                e.overflowCount = count;
            }
        }
        c = next;
    }
    e.finest = c;
    e.bytes = bytes;
    return e;
}

std::string formatBytes(int64_t bytes) {
    char buf[64];
    const double b = static_cast<double>(bytes);
    if (bytes >= (int64_t(1) << 30))
        std::snprintf(buf, sizeof buf, "%.1f GiB", b / double(int64_t(1) << 30));
    else if (bytes >= (int64_t(1) << 20))
        std::snprintf(buf, sizeof buf, "%.1f MiB", b / double(int64_t(1) << 20));
    else if (bytes >= 1024)
        std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024.0);
    else
        std::snprintf(buf, sizeof buf, "%" PRId64 " bytes", bytes);
    return buf;
}

}  // namespace hnuss::far
