#include "fold_guard.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "error.h"
#include "internal/local_submesh.h"
#include "refiner.h"
#include "internal/vertex_limit.h"

namespace hnuss::far {

namespace {

bool isExtraordinary(const Mesh& m, int v) { return !m.isBoundaryVertex(v) && m.valence(v) != 4; }

using Vec3 = std::array<double, 3>;

Vec3 point(const std::vector<double>& p, int stride, int v) {
    const double* x = &p[static_cast<size_t>(v) * stride];
    const double w = stride == 4 ? x[3] : 1.0;
    return {x[0] / w, x[1] / w, x[2] / w};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// Newell normal of face f (its area vector).
Vec3 newellNormal(const Mesh& m, const std::vector<double>& p, int stride, int f) {
    Vec3 n{0, 0, 0};
    const int size = m.faceSize(f);
    for (int k = 0; k < size; ++k) {
        const Vec3 a = point(p, stride, m.faceVertex(f, k)), b = point(p, stride, m.faceVertex(f, (k + 1) % size));
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    return n;
}

// The mesh the guard refines (a submesh around the EPs, or the whole base mesh), its points and
// the EPs in its numbering.
struct Region {
    Mesh mesh;
    std::vector<double> points;
    std::vector<int> baseVertex;  // region vertex -> base vertex
    std::vector<int> eps;         // region vertices
};

// Whether the limit of level-2 vertex c and its tangents are the tensor products of
// vertex_limit.h: c and its eight grid neighbours are interior valence-4 vertices of quads only
// (no corner of a zero n-gon, whose rule is not a tensor product), c's four edges nonzero.
std::vector<char> tensorVertices(const Mesh& m) {
    const int nv = m.numVertices();
    std::vector<char> plain(nv, 0), tensor(nv, 0);
    for (int v = 0; v < nv; ++v) {
        if (m.isBoundaryVertex(v) || m.valence(v) != 4) continue;
        bool quads = true;
        for (int k = 0; k < 4; ++k) quads = quads && m.faceSize(m.vertexFace(v, k)) == 4;
        plain[v] = quads;
    }
    for (int v = 0; v < nv; ++v) {
        if (!plain[v]) continue;
        bool ok = true;
        for (int k = 0; k < 4 && ok; ++k) {
            ok = plain[m.vertexNeighbor(v, k)] && plain[m.heTip(m.heNext(m.vertexCorner(v, k)))] &&
                 m.edgeInterval(m.vertexEdge(v, k)) > 0;
        }
        tensor[v] = ok;
    }
    return tensor;
}

// Limit tangent at a tensor vertex c towards its neighbour in slot s (vertex_limit.h in the
// direction of slot s, the limit-point weights across it).
Vec3 limitTangent(const Mesh& m, const std::vector<double>& p, int stride, int c, int s) {
    auto slot = [&](int k) { return (s + k) % 4; };
    auto nb = [&](int k) { return m.vertexNeighbor(c, slot(k)); };
    auto diag = [&](int k) { return m.heTip(m.heNext(m.vertexCorner(c, slot(k)))); };
    auto d = [&](int k) { return m.edgeInterval(m.vertexEdge(c, slot(k))); };
    auto beyond = [&](int k) { return m.intervalBeyond(nb(k), m.vertexEdge(c, slot(k))); };
    const auto along = limitTangentWeights(beyond(2), d(2), d(0), beyond(0));
    const auto across = limitPointWeights(beyond(3), d(3), d(1), beyond(1));
    // Rows across slot s: through nb(3), through c, through nb(1); each from the nb(2) side.
    const int rows[3][3] = {{diag(2), nb(3), diag(3)}, {nb(2), c, nb(0)}, {diag(1), nb(1), diag(0)}};
    Vec3 t{0, 0, 0};
    for (int r = 0; r < 3; ++r)
        for (int j = 0; j < 3; ++j) {
            const Vec3 x = point(p, stride, rows[r][j]);
            for (int i = 0; i < 3; ++i) t[i] += across[r] * along[j] * x[i];
        }
    return t;
}

// Control faces within two rings of each EP of the region (faces touching the EP's faces).
std::vector<std::vector<int>> ringFaces(const Region& region) {
    const Mesh& m = region.mesh;
    std::vector<std::vector<int>> rings;
    std::vector<int> mark(m.numFaces(), -1);
    for (size_t k = 0; k < region.eps.size(); ++k) {
        std::vector<int> faces;
        const int v = region.eps[k];
        for (int j = 0; j < m.vertexFaceCount(v); ++j) {
            const int f0 = m.vertexFace(v, j);
            for (int c = 0; c < m.faceSize(f0); ++c) {
                const int w = m.faceVertex(f0, c);
                for (int i = 0; i < m.vertexFaceCount(w); ++i) {
                    const int f = m.vertexFace(w, i);
                    if (mark[f] == static_cast<int>(k)) continue;
                    mark[f] = static_cast<int>(k);
                    faces.push_back(f);
                }
            }
        }
        rings.push_back(std::move(faces));
    }
    return rings;
}

// Folds of the level-2 net around each EP of the region (indexed like eps): level-2 faces, and
// limit normals at their tensor corners, that point against the Newell normal of the control face
// they lie in. The net alone misses folds smaller than its faces (measured: a limit fold at a thin
// sector's diagonal vertex); the corners' exact limit normals see those.
std::vector<int> countFolds(const Region& region, const std::vector<std::vector<int>>& rings, int stride,
                            RefineOptions options, const std::vector<double>& weight) {
    options.firstLevelBlends.clear();
    for (size_t k = 0; k < region.eps.size(); ++k)
        if (weight[k] < 1.0) options.firstLevelBlends.push_back({region.eps[k], weight[k], ""});
    constexpr int kLevel = 2;
    Refiner refiner(region.mesh, options);
    refiner.refineTo(kLevel);
    const std::vector<double> p = refinePoints(refiner, kLevel, region.points, stride);
    const Mesh& fine = refiner.mesh(kLevel);
    const std::vector<char> tensor = tensorVertices(fine);
    const Mesh& m = region.mesh;
    std::vector<int> folds(region.eps.size(), 0);
    for (size_t k = 0; k < region.eps.size(); ++k)
        for (int f : rings[k]) {
            const Vec3 reference = newellNormal(m, region.points, stride, f);
            // Control faces keep their index in the hybrid mesh (hybrid_step.h numbering).
            std::vector<int> faces{f}, next;
            for (int level = 1; level <= kLevel; ++level) {
                const std::vector<int>& offsets = refiner.childFaceOffsets(level);
                next.clear();
                for (int x : faces)
                    for (int c = offsets[x]; c < offsets[x + 1]; ++c) next.push_back(c);
                faces.swap(next);
            }
            for (int g : faces) {
                if (fine.faceSize(g) != 4) continue;
                Vec3 x[4];
                for (int c = 0; c < 4; ++c) x[c] = point(p, stride, fine.faceVertex(g, c));
                if (dot(cross(minus(x[2], x[0]), minus(x[3], x[1])), reference) < 0) ++folds[k];
                for (int c = 0; c < 4; ++c) {
                    const int v = fine.faceVertex(g, c);
                    if (!tensor[v]) continue;
                    const int s = fine.vertexEdgeSlot(v, fine.faceEdge(g, c));  // towards corner c+1
                    const Vec3 normal = cross(limitTangent(fine, p, stride, v, s),
                                              limitTangent(fine, p, stride, v, (s + 1) % 4));
                    if (dot(normal, reference) < 0) ++folds[k];
                }
            }
        }
    return folds;
}

std::string weightText(double w) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", w);
    return buf;
}

// The weights of the region's EPs (fold_guard.h: the largest of 1, 3/4, 1/2, 1/4, 0 without a
// fold around it, where Section 3 folds less than the selected rule), into result.
void searchWeights(const Region& region, int stride, const RefineOptions& options, FoldGuardResult& result) {
    const size_t n = region.eps.size();
    const std::vector<std::vector<int>> rings = ringFaces(region);
    std::vector<double> weight(n, 1.0);
    const std::vector<int> before = countFolds(region, rings, stride, options, weight);
    for (int x : before) result.foldedBefore += x;
    result.foldedAfter = result.foldedBefore;
    if (result.foldedBefore == 0) return;

    // Section 3 at every EP that folds: where that does not fold less, the control points fold.
    std::vector<char> candidate(n, 0);
    for (size_t k = 0; k < n; ++k)
        if (before[k] > 0) weight[k] = 0.0;
    const std::vector<int> section3 = countFolds(region, rings, stride, options, weight);
    for (size_t k = 0; k < n; ++k) {
        if (before[k] == 0) continue;
        if (section3[k] < before[k]) candidate[k] = 1;
        else result.foldsWithEitherRule.push_back(region.baseVertex[region.eps[k]]);
        weight[k] = 1.0;
    }
    // Lower the weight of the candidates step by step; each keeps the first that unfolds it.
    std::vector<char> settled(n, 0);
    for (double w : {0.75, 0.5, 0.25}) {
        bool open = false;
        for (size_t k = 0; k < n; ++k)
            if (candidate[k] && !settled[k]) weight[k] = w, open = true;
        if (!open) break;
        const std::vector<int> folds = countFolds(region, rings, stride, options, weight);
        for (size_t k = 0; k < n; ++k)
            if (candidate[k] && !settled[k] && folds[k] == 0) settled[k] = 1;
    }
    for (size_t k = 0; k < n; ++k)
        if (candidate[k] && !settled[k]) weight[k] = 0.0;
    const std::vector<int> after = countFolds(region, rings, stride, options, weight);
    result.foldedAfter = 0;
    for (int x : after) result.foldedAfter += x;
    for (size_t k = 0; k < n; ++k) {
        if (!candidate[k]) continue;
        result.blends.push_back(
            {region.baseVertex[region.eps[k]], weight[k],
             "the Section 4.2 rule folds the level-2 net at " + std::to_string(before[k]) +
                 " places around it (" + std::to_string(after[k]) + " with weight " + weightText(weight[k]) +
                 " of it and " + weightText(1 - weight[k]) + " of the Section 3 rule)"});
    }
}

}  // namespace

FoldGuardResult guardFirstLevel(const Mesh& control, const std::vector<double>& points, int stride,
                                const RefineOptions& options) {
    FoldGuardResult result;
    if (options.firstLevelRule != FirstLevelRule::Section42) return result;
    if (stride != 3 && stride != 4) throw Error("fold guard: stride " + std::to_string(stride) + " (3 or 4)");
    if (points.size() != static_cast<size_t>(control.numVertices()) * stride)
        throw Error("fold guard: " + std::to_string(points.size()) + " values for " +
                    std::to_string(control.numVertices()) + " vertices of stride " + std::to_string(stride));

    // The level the hybrid step is applied to, validated as refinement validates it (the same
    // errors, and the EPs where the selected rule does not apply at all).
    RefineOptions plain = options;
    plain.firstLevelBlends.clear();
    Refiner whole(control, plain);
    whole.refineHybrid();
    const Mesh& base = whole.mesh(whole.hybridBaseLevel());
    result.hybridBaseLevel = whole.hybridBaseLevel();
    std::vector<double> basePoints;
    if (whole.hybridBaseLevel() == 1) basePoints = applyTable(whole.levelTable(1), points, stride);
    const std::vector<double>& bp = whole.hybridBaseLevel() == 1 ? basePoints : points;
    std::vector<char> notApplicable(base.numVertices(), 0);
    for (const FirstLevelFallback& f : whole.firstLevelFallbacks()) notApplicable[f.vertex] = 1;

    std::vector<char> seed(base.numFaces(), 0);
    bool any = false;
    // An EP of infinite corner sharpness has no first-level rule to blend: its wedges stay at it.
    for (int v = 0; v < base.numVertices(); ++v)
        if (base.vertexSharpness(v) >= kInfiniteSharpness) notApplicable[v] = 1;
    for (int v = 0; v < base.numVertices(); ++v)
        if (isExtraordinary(base, v) && !notApplicable[v]) {
            any = true;
            for (int j = 0; j < base.vertexFaceCount(v); ++j) seed[base.vertexFace(v, j)] = 1;
        }
    if (!any) return result;

    // The check reads the level-2 net over the EPs' 2-rings, which depends on the control points
    // two rings further out; two more rings keep the submesh's cut (with its boundary rules) away.
    // Where the submesh cannot be refined (its cut), the whole mesh is; where that cannot be
    // refined to level 2 either, there is nothing to check (refinement reports why).
    for (bool submesh : {true, false}) {
        Region region;
        std::optional<LocalSubmesh> sub;
        if (submesh) sub = makeLocalSubmesh(base, seed, 5, 1.0);
        if (sub) {
            region.mesh = std::move(sub->mesh);
            region.baseVertex = std::move(sub->controlVertex);
        } else {
            region.mesh = base;
            for (int v = 0; v < base.numVertices(); ++v) region.baseVertex.push_back(v);
        }
        region.points.resize(region.baseVertex.size() * stride);
        for (size_t v = 0; v < region.baseVertex.size(); ++v)
            for (int c = 0; c < stride; ++c)
                region.points[v * stride + c] = bp[static_cast<size_t>(region.baseVertex[v]) * stride + c];
        for (int v = 0; v < region.mesh.numVertices(); ++v)
            if (isExtraordinary(region.mesh, v) && !notApplicable[region.baseVertex[v]]) region.eps.push_back(v);
        try {
            searchWeights(region, stride, plain, result);
            return result;
        } catch (const Error& e) {
            result = FoldGuardResult();
            result.hybridBaseLevel = whole.hybridBaseLevel();
            result.skipped = e.what();
        }
    }
    return result;
}

}  // namespace hnuss::far
