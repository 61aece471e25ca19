#include "limit_elements.h"

#include <optional>
#include <string>

#include "error.h"
#include "internal/corner_rule.h"
#include "internal/crease_slit.h"
#include "internal/smooth_corner.h"
#include "limit_holes.h"
#include "refiner.h"

namespace hnuss::far {

namespace {

// Corner j of a face's parameter square.
constexpr int kCornerU[4] = {0, 1, 1, 0}, kCornerV[4] = {0, 0, 1, 1};

bool isBoundaryEp(const Mesh& m, int v) { return m.isBoundaryVertex(v) && m.vertexFaceCount(v) >= 3; }

// The mesh the elements read their corners from: the control mesh, or where it has infinitely
// sharp creases the mesh slit along them (internal/crease_slit.h: the same faces and corner
// order, each side of a crease an open boundary), with its smooth corners (edge-only's, and the
// one-face sides of turning creases).
struct Corners {
    const Mesh* mesh = nullptr;
    BoundaryInterpolation mode = BoundaryInterpolation::EdgeAndCorner;
    std::vector<char> smooth;  // per vertex of *mesh, or empty
    bool isSmooth(int v) const {
        return (!smooth.empty() && smooth[v]) ||
               (isSmoothCorner(*mesh, v, mode, {}) && mesh->vertexSharpness(v) < kInfiniteSharpness);
    }
    bool isExtraordinary(int v) const {
        const Mesh& m = *mesh;
        if (isSmooth(v) || isInfiniteCorner(m, v, m.vertexSharpness(v))) return true;
        return m.isBoundaryVertex(v) ? isBoundaryEp(m, v) : m.valence(v) != 4;
    }
};

// Whether edge e at boundary EP v is its first or last interior spoke (slots 1 and valence - 2:
// slots 0 and valence - 1 are the boundary edges, far/mesh.h).
bool isSpokeNextToBoundary(const Mesh& m, int v, int e) {
    const int slot = m.vertexEdgeSlot(v, e);
    return slot == 1 || slot == m.valence(v) - 2;
}

// The children of face f's corner square at corner c that continue it along a boundary EP's first
// or last interior spoke, or along both boundary edges of a smooth corner (docs/math.md §9; bits
// by child = face corner). A cone point needs none (§10).
int fineChildrenAt(const Corners& k, int f, int c) {
    const Mesh& m = *k.mesh;
    const int v = m.faceVertex(f, c);
    if (k.isSmooth(v)) return 1 << ((c + 1) % 4) | 1 << ((c + 3) % 4);
    if (!isBoundaryEp(m, v) || isInfiniteCorner(m, v, m.vertexSharpness(v))) return 0;
    int bits = 0;
    if (isSpokeNextToBoundary(m, v, m.faceEdge(f, c))) bits |= 1 << ((c + 1) % 4);
    if (isSpokeNextToBoundary(m, v, m.faceEdge(f, (c + 3) % 4))) bits |= 1 << ((c + 3) % 4);
    return bits;
}

// Level 0: the faces that continue a boundary EP's corner face along those spokes (across the
// corner face's side at the spoke's far end).
std::vector<char> facesToSplitAtLevelZero(const Corners& k) {
    const Mesh& m = *k.mesh;
    std::vector<char> split(m.numFaces(), 0);
    for (int f = 0; f < m.numFaces(); ++f)
        for (int c = 0; c < 4; ++c) {
            const int bits = fineChildrenAt(k, f, c);
            for (int j = 0; j < 4; ++j) {
                if (!(bits & (1 << j))) continue;
                // Child j = c + 1: the far side is f's side j -> j + 1; child j = c - 1: side j - 1 -> j.
                const int side = j == (c + 1) % 4 ? j : (j + 3) % 4;
                const int twin = m.heTwin(m.faceOffset(f) + side);
                if (twin >= 0) split[m.heFace(twin)] = 1;
            }
        }
    return split;
}

}  // namespace

bool isExtraordinaryPoint(const Mesh& control, int v, BoundaryInterpolation mode) {
    Corners k;
    k.mesh = &control;
    k.mode = mode;
    return k.isExtraordinary(v);
}

std::vector<LimitElement> limitElements(const Mesh& control, int level, BoundaryInterpolation mode) {
    if (level < 0 || level > Refiner::kMaxLevel)
        throw Error("limit elements: level " + std::to_string(level) + " out of range 0.." +
                    std::to_string(Refiner::kMaxLevel));
    for (int f = 0; f < control.numFaces(); ++f)
        if (control.faceSize(f) != 4)
            throw Error("limit elements: face " + std::to_string(f) + " has " +
                        std::to_string(control.faceSize(f)) + " corners (only all-quad control meshes)");
    // Each side of an infinitely sharp crease is an open boundary (internal/crease_slit.h): the
    // corners are read from the slit mesh. A boundary EP held by an infinite corner (a pinned one,
    // docs/math.md §10) gets a boundary EP's elements: measured, every square they call bicubic is
    // (tests/test_limit_elements.cpp), some of its corner squares are bicubic too (conservative).
    std::optional<CreaseSlit> slit;
    if (hasInfiniteCreases(control)) slit = slitInfiniteCreases(control);
    Corners corners;
    corners.mesh = slit ? &slit->mesh : &control;
    corners.mode = mode;
    if (slit) corners.smooth = slit->smoothCorner;
    const int perSide = 1 << level;
    const double size = 1.0 / perSide;
    const std::vector<char> splitFace = level == 0 ? facesToSplitAtLevelZero(corners) : std::vector<char>();
    const std::vector<char> holes = limitHoles(control, mode);
    std::vector<LimitElement> out;
    for (int f = 0; f < control.numFaces(); ++f) {
        if (holes[f]) continue;
        if (control.edgeInterval(control.faceEdge(f, 0)) == 0.0 ||
            control.edgeInterval(control.faceEdge(f, 1)) == 0.0)
            continue;
        int faceEps = 0, fine[4] = {0, 0, 0, 0};
        for (int j = 0; j < 4; ++j)
            if (corners.isExtraordinary(corners.mesh->faceVertex(f, j))) {
                faceEps |= 1 << j;
                fine[j] = fineChildrenAt(corners, f, j);
            }
        // Level >= 1: the squares next to a corner square that must be split, within the face.
        std::vector<char> split(static_cast<size_t>(perSide) * perSide, level == 0 ? splitFace[f] : 0);
        if (level >= 1)
            for (int c = 0; c < 4; ++c)
                for (int j = 0; j < 4; ++j)
                    if (fine[c] & (1 << j)) {
                        const int a = kCornerU[c] * (perSide - 1) + (kCornerU[j] - kCornerU[c]);
                        const int b = kCornerV[c] * (perSide - 1) + (kCornerV[j] - kCornerV[c]);
                        split[static_cast<size_t>(b) * perSide + a] = 1;
                    }
        for (int b = 0; b < perSide; ++b)
            for (int a = 0; a < perSide; ++a) {
                LimitElement e;
                e.face = f;
                e.u0 = a * size;
                e.v0 = b * size;
                e.size = size;
                // The face's corner j lies in the square at its own corner j.
                for (int j = 0; j < 4; ++j)
                    if ((faceEps & (1 << j)) && a == kCornerU[j] * (perSide - 1) && b == kCornerV[j] * (perSide - 1)) {
                        e.epCorners |= 1 << j;
                        e.fineChildren |= fine[j];
                    }
                if (!split[static_cast<size_t>(b) * perSide + a]) {
                    out.push_back(e);
                    continue;
                }
                // Only in small meshes does a split square also hold an EP corner: its child there
                // keeps the flag and the bits.
                for (int j = 0; j < 4; ++j) {
                    LimitElement child = e;
                    child.size = size / 2;
                    child.u0 = e.u0 + kCornerU[j] * child.size;
                    child.v0 = e.v0 + kCornerV[j] * child.size;
                    child.epCorners = e.epCorners & (1 << j);
                    child.fineChildren = child.epCorners ? e.fineChildren : 0;
                    out.push_back(child);
                }
            }
    }
    return out;
}

}  // namespace hnuss::far
