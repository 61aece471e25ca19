#include "regular_patch.h"

#include <algorithm>

#include "patch_basis.h"

namespace hnuss::far::limit {

bool isRegularVertex(const Mesh& m, int v) {
    return m.isBoundaryVertex(v) ? m.valence(v) <= 3 : m.valence(v) == 4;
}

bool gatherGrid(const Mesh& m, int f, bool strictEps, PatchGrid& out) {
    if (m.faceSize(f) != 4) return false;
    int* grid = out.vertex;
    for (int i = 0; i < 16; ++i) grid[i] = -1;
    auto put = [&](int a, int b, int vertex) {
        int& cell = grid[(b + 1) * 4 + (a + 1)];
        if (cell >= 0 && cell != vertex) return false;  // not a grid (e.g. a tiny closed mesh)
        cell = vertex;
        return true;
    };
    static const int cornerPos[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    // Directions at corner j: towards corner j+1 ("a") and towards corner j-1 ("b").
    static const int dirA[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    static const int dirB[4][2] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    for (int j = 0; j < 4; ++j) {
        const int c = m.faceVertex(f, j);
        if (!isRegularVertex(m, c)) return false;
        const int val = m.valence(c);
        for (int k = 0; k < m.vertexFaceCount(c); ++k)
            if (m.faceSize(m.vertexFace(c, k)) != 4) return false;
        int s = -1;
        for (int k = 0; k < val; ++k)
            if (m.vertexCorner(c, k) == m.faceOffset(f) + j) s = k;
        if (s < 0) return false;
        const int px = cornerPos[j][0], py = cornerPos[j][1];
        // Direction of slot s + m: a, b, -a, -b.
        auto dir = [&](int mm, int& dx, int& dy) {
            mm = ((mm % 4) + 4) % 4;
            const int* d = (mm % 2 == 0) ? dirA[j] : dirB[j];
            const int sign = mm < 2 ? 1 : -1;
            dx = sign * d[0], dy = sign * d[1];
        };
        const bool boundary = m.isBoundaryVertex(c);
        const int faces = m.vertexFaceCount(c);
        for (int mm = (boundary ? -s : 0); mm < (boundary ? val - s : 4); ++mm) {
            const int slot = boundary ? s + mm : (s + mm) % 4;
            int dx, dy;
            dir(mm, dx, dy);
            if (!put(px + dx, py + dy, m.vertexNeighbor(c, slot))) return false;
            if (slot < faces) {
                int ex, ey;
                dir(mm + 1, ex, ey);
                const int diag = m.heTip(m.heNext(m.vertexCorner(c, slot)));
                if (!put(px + dx + ex, py + dy + ey, diag)) return false;
            }
        }
        if (!put(px, py, c)) return false;
    }
    if (strictEps)
        for (int x : out.vertex)
            if (x >= 0 && !isRegularVertex(m, x)) return false;
    // Knot intervals along corner 0's two edges (opposite edges of quads are equal). Where the
    // line ends at the boundary the phantom carries the first edge's interval and beyond it the
    // second's (docs/scheme.md "Open boundaries").
    auto line = [&](int edge, int from, int to, double* e) {
        e[2] = m.edgeInterval(edge);
        const int before = m.continuationEdge(from, edge), after = m.continuationEdge(to, edge);
        e[1] = before >= 0 ? m.edgeInterval(before) : e[2];
        e[3] = after >= 0 ? m.edgeInterval(after) : e[2];
        e[0] = before >= 0 ? m.intervalBeyond(m.otherVertex(before, from), before) : e[3];
        e[4] = after >= 0 ? m.intervalBeyond(m.otherVertex(after, to), after) : e[1];
    };
    line(m.faceEdge(f, 0), m.faceVertex(f, 0), m.faceVertex(f, 1), out.intervalsU);
    line(m.faceEdge(f, 3), m.faceVertex(f, 0), m.faceVertex(f, 3), out.intervalsV);
    return true;
}

// gatherGrid, with the mirrored phantoms beyond open boundaries as combinations of grid points.
bool gatherPatch(const Mesh& m, int f, bool strictEps, Patch& out) {
    PatchGrid grid;
    if (!gatherGrid(m, f, strictEps, grid)) return false;
    std::copy(grid.intervalsU, grid.intervalsU + 5, out.intervalsU);
    std::copy(grid.intervalsV, grid.intervalsV + 5, out.intervalsV);
    // Phantoms beyond open boundaries (two passes: edges first, then the corners of the grid).
    std::array<Sparse, 16>& P = out.points;
    for (int a = -1; a <= 2; ++a)
        for (int b = -1; b <= 2; ++b) {
            Sparse& cell = P[(b + 1) * 4 + (a + 1)];
            cell.clear();
            const int vertex = grid.vertex[(b + 1) * 4 + (a + 1)];
            if (vertex >= 0) cell.push_back({vertex, 1.0});
        }
    auto at = [&](int a, int b) -> Sparse& { return P[(b + 1) * 4 + (a + 1)]; };
    auto reflect = [](const Sparse& p0, const Sparse& p1) {
        Sparse r;
        for (const auto& [v, w] : p0) r.push_back({v, 2 * w});
        for (const auto& [v, w] : p1) r.push_back({v, -w});
        compress(r);
        return r;
    };
    // A column (row) beyond the face is phantom when the line ends at the boundary there: both
    // its cells next to the face are missing. Columns first, then rows (whose corner cells then
    // reflect phantom column cells: bilinear extrapolation).
    auto missing = [&](int a, int b) { return at(a, b).empty(); };
    for (int a : {-1, 2}) {
        if (!missing(a, 0) || !missing(a, 1)) continue;
        const int in0 = a == -1 ? 0 : 1, in1 = a == -1 ? 1 : 0;
        for (int b = -1; b <= 2; ++b)
            if (missing(a, b) && !missing(in0, b) && !missing(in1, b)) at(a, b) = reflect(at(in0, b), at(in1, b));
    }
    for (int b : {-1, 2}) {
        if (!missing(0, b) || !missing(1, b)) continue;
        const int in0 = b == -1 ? 0 : 1, in1 = b == -1 ? 1 : 0;
        for (int a = -1; a <= 2; ++a)
            if (missing(a, b) && !missing(a, in0) && !missing(a, in1)) at(a, b) = reflect(at(a, in0), at(a, in1));
    }
    for (const Sparse& p : P)
        if (p.empty()) return false;
    return true;
}

// Weights of the 16 patch points for each quantity at (u, v) of the patch's face.
// Without `second`, the second-derivative weights are left 0.
std::array<std::array<double, 16>, kQuantities> patchWeights(const Patch& p, double u, double v,
                                                            bool second) {
    const CubicBasis bu = cubicBasis(p.intervalsU, u, second), bv = cubicBasis(p.intervalsV, v, second);
    std::array<std::array<double, 16>, kQuantities> w{};
    for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a) {
            const int i = b * 4 + a;
            w[kPos][i] = bu.value[a] * bv.value[b];
            w[kDu][i] = bu.d1[a] * bv.value[b];
            w[kDv][i] = bu.value[a] * bv.d1[b];
        }
    if (second)
        for (int b = 0; b < 4; ++b)
            for (int a = 0; a < 4; ++a) {
                const int i = b * 4 + a;
                w[kDuu][i] = bu.d2[a] * bv.value[b];
                w[kDuv][i] = bu.d1[a] * bv.d1[b];
                w[kDvv][i] = bu.value[a] * bv.d2[b];
            }
    return w;
}

}  // namespace hnuss::far::limit
