// The limit factory's domain and regular patches: the evaluation domain of each location, the
// descent of a location to the level where its face is a regular patch (or an EP scheme's
// corner face), and the local refinement that confines splitting to the faces around EPs.
#include "limit_factory_impl.h"

#include "../limit_holes.h"
#include "corner_rule.h"
#include "hybrid_step.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>

#include "../error.h"
#include "split_classes.h"
#include "local_submesh.h"
#include "nurss_step.h"
#include "patch_basis.h"
#include "smooth_corner.h"

namespace hnuss::far {

using namespace limit;

LimitStencilFactory::Impl::Impl(const Mesh& control, RefineOptions options, bool localRefinement) : refiner(control, options) {
    base = needsNurssStep(control) ? 1 : 0;
    // The hybrid step validates the input for the first level. Without local refinement the
    // first split is made (and validated) here too; with it, splits are made where a
    // location needs them, and the submesh factory validates the neighbourhoods of EPs
    // (regular faces are their B-spline patches: nothing to refuse there).
    if (localRefinement) refiner.refineHybrid();
    else refiner.refineTo(base + 1);
    const Mesh& m0 = refiner.mesh(0);
    quadOfControl.assign(m0.numFaces(), -1);
    if (base == 0) {
        for (int f = 0; f < m0.numFaces(); ++f) {
            quadOfControl[f] = f;
            locationControlFace.push_back(f);
            locationBaseFace.push_back(f);
            locationCornerOffset.push_back(-1);
        }
    } else {
        const auto& off = refiner.childFaceOffsets(1);
        for (int f = 0; f < m0.numFaces(); ++f)
            if (m0.faceSize(f) == 4) {
                quadOfControl[f] = static_cast<int>(locationBaseFace.size());
                locationControlFace.push_back(f);
                locationBaseFace.push_back(-1);
                locationCornerOffset.push_back(off[f]);
            }
        for (int f = 0; f < m0.numFaces(); ++f)
            if (m0.faceSize(f) != 4)
                for (int k = off[f]; k < off[f + 1]; ++k) {
                    locationControlFace.push_back(f);
                    locationBaseFace.push_back(k);
                    locationCornerOffset.push_back(-1);
                }
    }
    controlHoles = limitHoles(m0, options.boundaryInterpolation);
    for (int v = 0; v < m0.numVertices(); ++v) hasInfiniteCorners |= isInfiniteCorner(m0, v, refiner.vertexSharpness(0));
    // Smooth corners: edge-only's, and the one-face sides of turning creases (crease_slit.h).
    hasSmoothCorners = !refiner.smoothCorners(0).empty() || !refiner.hybridSmoothCorners().empty();
    // The corners of infinitely sharp creases have their sharpness from the slit (crease_slit.h).
    const Mesh& h0 = refiner.hybridMesh();
    for (int v = 0; v < h0.numVertices() && !hasInfiniteCorners; ++v)
        hasInfiniteCorners = isInfiniteCorner(h0, v, refiner.hybridVertexSharpness());
    // A reloaded refined level (it holds zero polygons, nurss_step.h): its zero polygons, zero-width
    // strips and zero quads have no area, and a strip's end at a zero polygon is no corner the EP's
    // scheme knows: no location lies on them (the quads beside them cover the surface).
    if (base == 0 && isRefinedLevel(m0)) {
        zeroArea.assign(m0.numFaces(), 0);
        for (int f = 0; f < m0.numFaces(); ++f)
            zeroArea[f] = m0.faceSize(f) != 4 || m0.edgeInterval(m0.faceEdge(f, 0)) == 0.0 ||
                          m0.edgeInterval(m0.faceEdge(f, 1)) == 0.0;
    }
    if (localRefinement && base == 0) setUpLocalRefinement(options);
}

// Children of face f of the mesh one step above `level` (the hybrid mesh for level base+1).
void LimitStencilFactory::Impl::children(int level, int f, int& first, int& count, int& kind) {
    const auto& off = refiner.childFaceOffsets(level);
    first = off[f];
    count = off[f + 1] - off[f];
    const Mesh& parent = level == base + 1 ? refiner.hybridMesh() : refiner.mesh(level - 1);
    kind = (count == 2 && parent.edgeInterval(parent.faceEdge(f, 0)) == 0.0) ? 1 : 0;
}

// Expands weights over vertices of `level` (or of the hybrid mesh when hybrid) down to
// `target` through the per-level tables.
Sparse LimitStencilFactory::Impl::expand(Sparse w, int level, bool hybrid, int target) {
    if (hybrid) {
        w = applyRows(refiner.hybridTable(), w);
        level = base;
    }
    for (int l = level; l > target; --l) w = applyRows(refiner.levelTable(l), w);
    return w;
}

Sparse LimitStencilFactory::Impl::applyRows(const StencilTable<double>& t, const Sparse& w) {
    if (scatterSlot.size() < static_cast<size_t>(t.numSources)) scatterSlot.resize(t.numSources, -1);
    Sparse r;
    for (const auto& [row, c] : w)
        for (int k = 0; k < t.sizes[row]; ++k) {
            const int v = t.indices[t.offsets[row] + k];
            const double x = c * t.weights[t.offsets[row] + k];
            if (scatterSlot[v] < 0) {
                scatterSlot[v] = static_cast<int>(r.size());
                r.push_back({v, x});
            } else {
                r[scatterSlot[v]].second += x;
            }
        }
    size_t out = 0;
    for (const auto& e : r) {
        scatterSlot[e.first] = -1;
        if (e.second != 0.0) r[out++] = e;
    }
    r.resize(out);
    return r;
}

namespace {

bool isFlagged(const std::vector<char>& flags, int v) { return !flags.empty() && flags[v]; }

// Corner or crease tags not yet run out at vertex v: its point is not knot insertion at this split.
// A corner of one face that the tag leaves the interpolated corner of the mirrored phantoms (every
// mode but edge-only, and there sharpness 10) is knot insertion in that sense.
bool touchesSharpness(const Mesh& m, int v, const std::vector<double>& vertices, const std::vector<double>& edges,
                      BoundaryInterpolation mode) {
    if (!vertices.empty() && vertices[v] > 0.0) {
        const bool interpolatedCorner = m.isBoundaryVertex(v) && m.vertexFaceCount(v) == 1 &&
                                        (mode != BoundaryInterpolation::EdgeOnly || vertices[v] >= kInfiniteSharpness);
        if (!interpolatedCorner) return true;
    }
    if (!edges.empty())
        for (int k = 0; k < m.valence(v); ++k)
            if (edges[m.vertexEdge(v, k)] > 0.0) return true;
    return false;
}

}  // namespace

const LimitStencilFactory::Impl::DirectPatch& LimitStencilFactory::Impl::directPatch(int face) {
    if (directPatches.empty()) directPatches.resize(refiner.mesh(base).numFaces());
    DirectPatch& d = directPatches[face];
    if (d.state != 0) return d;
    PatchGrid grid;
    bool direct = gatherGrid(refiner.mesh(base), face, true, grid);
    const std::vector<double>& sharp = refiner.vertexSharpness(base);  // corner and crease tags: see cachedPatch
    const std::vector<double>& creases = refiner.edgeSharpness(base);
    for (int i = 0; i < 16 && direct; ++i) {
        direct = grid.vertex[i] >= 0 &&
                 !touchesSharpness(refiner.mesh(base), grid.vertex[i], sharp, creases, refiner.options().boundaryInterpolation) &&
                 !isFlagged(refiner.smoothCorners(base), grid.vertex[i]);
        for (int j = 0; j < i && direct; ++j) direct = grid.vertex[j] != grid.vertex[i];
    }
    d.state = direct ? 1 : -1;
    if (direct) {
        std::copy(grid.vertex, grid.vertex + 16, d.vertex);
        std::copy(grid.intervalsU, grid.intervalsU + 5, d.intervalsU);
        std::copy(grid.intervalsV, grid.intervalsV + 5, d.intervalsV);
    }
    return d;
}

namespace {

bool touchesBoundaryNgon(const Mesh& m, int v) {
    for (int q = 0; q < m.vertexFaceCount(v); ++q)
        if (isBoundaryNgon(m, m.vertexFace(v, q))) return true;
    return false;
}

}  // namespace

const LimitStencilFactory::Impl::CachedPatch& LimitStencilFactory::Impl::cachedPatch(int sourceLevel, int level, bool hybrid, int face) {
    const uint64_t key = (static_cast<uint64_t>(sourceLevel) << 56) |
                         (static_cast<uint64_t>(level) << 40) | (static_cast<uint64_t>(hybrid) << 36) |
                         static_cast<uint32_t>(face);
    auto it = patchCache.find(key);
    if (it != patchCache.end()) return it->second;
    CachedPatch c;
    const Mesh& m = hybrid ? refiner.hybridMesh() : refiner.mesh(level);
    const bool deepEnough = hybrid ? base >= sourceLevel : level >= sourceLevel;
    c.regular = deepEnough && gatherPatch(m, face, !hybrid && level <= base, c.patch);
    if (c.regular) {
        // A sharp vertex in the grid (corner tags) keeps its point put at this level's split: not
        // a B-spline patch until the sharpness has run out (internal/corner_rule.h).
        const std::vector<double>& sharp = hybrid ? refiner.hybridVertexSharpness() : refiner.vertexSharpness(level);
        const std::vector<double>& creases = hybrid ? refiner.hybridEdgeSharpness() : refiner.edgeSharpness(level);
        if (!sharp.empty() || !creases.empty()) {
            PatchGrid grid;
            gatherGrid(m, face, false, grid);
            for (int x : grid.vertex)
                if (x >= 0 && touchesSharpness(m, x, sharp, creases, refiner.options().boundaryInterpolation))
                    c.regular = false;
        }
    }
    if (c.regular) {
        // Within a ring of a boundary EP's k-gon the knot structure is no tensor product (docs/math.md
        // §8): a grid that holds a k-gon corner is not a B-spline patch; its children are. Nor is
        // one that holds a smooth corner (§9): the boundary curve turns there.
        PatchGrid grid;
        gatherGrid(m, face, false, grid);
        const std::vector<char>& smooth = hybrid ? refiner.hybridSmoothCorners() : refiner.smoothCorners(level);
        for (int x : grid.vertex)
            if (x >= 0 && (touchesBoundaryNgon(m, x) || isFlagged(smooth, x))) c.regular = false;
    }
    if (c.regular)
        for (Sparse& pt : c.patch.points) pt = expand(std::move(pt), level, hybrid, sourceLevel);
    return patchCache.emplace(key, std::move(c)).first->second;
}

void LimitStencilFactory::Impl::setUpLocalRefinement(const RefineOptions& options) {
    // The submesh reaches this many vertex rings beyond the irregular faces, so that its cut
    // (with its own boundary rules) is far from them: the level-1 rules around an EP read
    // intervals two edges away, and each later level halves the distances. Two rings already
    // give bit-identical tables in tests/test_limit.cpp (LimitLocal; one ring does not, with
    // non-uniform intervals); the third is a margin.
    constexpr int kRings = 3;
    const Mesh& m = refiner.mesh(0);
    // Corner tags: the submesh would need the sharpness too; refine the whole mesh (simpler,
    // and such meshes are refined where sharp vertices are anyway).
    if (m.hasSharpVertices() || m.hasSharpEdges()) return;
    // Smooth corners: the submesh is refined with edge-and-corner's rules (below).
    if (hasSmoothCorners) return;
    // Without an irregular vertex only tiny meshes (not a grid around some face) have faces to
    // delegate, and refining them whole costs nothing.
    bool irregular = false;
    for (int v = 0; v < m.numVertices() && !irregular; ++v) irregular = !isRegularVertex(m, v);
    if (!irregular) return;
    std::vector<char> seed(m.numFaces(), 0);
    bool any = false;
    for (int f = 0; f < m.numFaces(); ++f) {
        PatchGrid grid;
        bool regular = gatherGrid(m, f, true, grid);
        if (regular)
            for (int x : grid.vertex)
                if (x < 0) {  // at an open boundary: regular if the phantoms can be made
                    Patch p;
                    regular = gatherPatch(m, f, true, p);
                    break;
                }
        seed[f] = !regular;
        any |= !regular;
    }
    if (!any) return;
    std::optional<LocalSubmesh> sub = makeLocalSubmesh(m, seed, kRings, 0.5);
    if (!sub) return;  // irregular faces everywhere: refine the whole mesh
    // Per-EP blends name control vertices: give the submesh factory its own numbering (every EP
    // is inside the submesh).
    RefineOptions localOptions = options;
    // The rules are EdgeAndCorner's in every mode (refine_options.h); the submesh's cut is no
    // boundary of the surface, and the holes are this factory's to mask.
    localOptions.boundaryInterpolation = BoundaryInterpolation::EdgeAndCorner;
    if (!options.firstLevelBlends.empty()) {
        std::vector<int> localVertex(m.numVertices(), -1);
        for (size_t v = 0; v < sub->controlVertex.size(); ++v) localVertex[sub->controlVertex[v]] = static_cast<int>(v);
        std::vector<FirstLevelBlend> mapped;
        for (const FirstLevelBlend& b : options.firstLevelBlends)
            if (b.vertex >= 0 && b.vertex < m.numVertices() && localVertex[b.vertex] >= 0) {
                mapped.push_back(b);
                mapped.back().vertex = localVertex[b.vertex];
            }
        localOptions.firstLevelBlends = std::move(mapped);
    }
    try {
        local = std::make_unique<LimitStencilFactory>(sub->mesh, localOptions, false);
    } catch (const Error&) {
        // The rules refuse the submesh: if the whole mesh is refused as well this throws the
        // error for it here; otherwise the cut made the problem and the whole mesh is refined.
        refiner.refineTo(base + 1);
        return;
    }
    delegated = std::move(seed);
    localFace = std::move(sub->localFace);
    localControlVertex = std::move(sub->controlVertex);
}

void LimitStencilFactory::Impl::evaluate(int locFace, double u, double v, int sourceLevel,
                                         RowAccumulator& row) {
    Frame fr;
    int level = base, face = locationBaseFace[locFace];
    bool hybrid = false;
    if (face < 0) {  // control quad of a mesh that had a NURSS step: its 4 children at level 1
        const int k = childContaining(4, 0, u, v);
        intoChild(4, 0, k, u, v, fr);
        face = locationCornerOffset[locFace] + k;
    }
    for (int guard = 0; guard < 64; ++guard) {
        const CachedPatch& cp = cachedPatch(sourceLevel, level, hybrid, face);
        if (cp.regular) {
            // Leaf-frame weights per patch point, mapped to the control frame (g = T g_leaf,
            // H = T H_leaf T^T), then scattered onto the point's sources.
            const auto w = patchWeights(cp.patch, u, v, row.quantities > 3);
            const double* t = fr.t;
            for (int i = 0; i < 16; ++i) {
                const double du = w[kDu][i], dv = w[kDv][i];
                const double duu = w[kDuu][i], duv = w[kDuv][i], dvv = w[kDvv][i];
                const double c6[kQuantities] = {
                    w[kPos][i], t[0] * du + t[1] * dv, t[2] * du + t[3] * dv,
                    t[0] * t[0] * duu + 2 * t[0] * t[1] * duv + t[1] * t[1] * dvv,
                    t[0] * t[2] * duu + (t[0] * t[3] + t[1] * t[2]) * duv + t[1] * t[3] * dvv,
                    t[2] * t[2] * duu + 2 * t[2] * t[3] * duv + t[3] * t[3] * dvv};
                for (const auto& [vv, c] : cp.patch.points[i]) {
                    double* a = row.at(vv);
                    for (int k = 0; k < row.quantities; ++k) a[k] += c * c6[k];
                }
            }
            return;
        }
        if (!hybrid && level == base) {
            hybrid = true;  // same face index: control faces come first in the hybrid mesh
            continue;
        }
        const int childLevel = hybrid ? base + 1 : level + 1;
        if (k0 >= 0 && !hybrid && level == k0 && schemeOfCornerFace.count(face)) {
            evaluateAtScheme(face, u, v, fr, sourceLevel, row);
            return;
        }
        // Faces next to a boundary EP's scheme descend one level more (see cachedPatch).
        if (!hybrid && level >= k0 + 2 && k0 >= 0 && !refiner.mesh(0).hasSharpVertices() &&
            !refiner.mesh(0).hasSharpEdges())
            throw Error("internal: face " + std::to_string(face) + " of level " + std::to_string(level) +
                        " is neither regular nor next to an extraordinary zero face");
        refiner.refineTo(childLevel);
        int first, count, kind;
        children(childLevel, face, first, count, kind);
        const int k = childContaining(count, kind, u, v);
        intoChild(count, kind, k, u, v, fr);
        face = first + k;
        level = childLevel;
        hybrid = false;
    }
    throw Error("internal: limit evaluation did not reach a regular patch");
}

}  // namespace hnuss::far
