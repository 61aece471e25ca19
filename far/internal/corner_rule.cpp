#include "corner_rule.h"

#include <string>

#include "../error.h"
#include "nurss_step.h"
#include "stencil_builder.h"

namespace hnuss::far {

namespace {

bool isOneFaceCorner(const Mesh& m, int v) { return m.isBoundaryVertex(v) && m.vertexFaceCount(v) == 1; }

}  // namespace

std::string sharpnessText(double s) {
    std::string t = std::to_string(s);
    while (t.size() > 1 && t.back() == '0') t.pop_back();
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t;
}

void checkCornerTags(const Mesh& m) {
    if (!m.hasSharpVertices()) return;
    // A mesh with non-quad faces: the NURSS step applies the tag once (Refiner), and HNUSS starts
    // from level 1 with what is left at the vertex point, which has the vertex's valence.
    const bool nurss = needsNurssStep(m);
    for (int v = 0; v < m.numVertices(); ++v) {
        const double s = m.vertexSharpness(v);
        const double left = nurss ? childSharpness(s) : s;
        if (left <= 0.0) continue;
        const std::string at = "corner tag on vertex " + std::to_string(v) + " (sharpness " + sharpnessText(s) + ")";
        // Interpolated at every level (edge-and-corner, none); in edge-only held for its levels,
        // or interpolated by sharpness 10 (smooth_corner.h).
        if (isOneFaceCorner(m, v)) continue;
        const bool regular = m.isBoundaryVertex(v) ? m.vertexFaceCount(v) == 2 : m.valence(v) == 4;
        // An EP of infinite sharpness is a cone point, left as it is by the first level.
        if (!regular && left < kInfiniteSharpness)
            throw Error(at + ": sharpness at an extraordinary vertex (" + std::to_string(m.vertexFaceCount(v)) +
                        " faces" + (m.isBoundaryVertex(v) ? ", on the boundary" : "") + ") is not supported yet" +
                        (nurss ? " (the NURSS step of this mesh with non-quad faces leaves " + sharpnessText(left) +
                                     " for the first HNUSS level)"
                               : std::string()));
    }
}

std::vector<double> hybridSharpness(const std::vector<double>& base, const std::vector<int>& parents,
                                    StencilTable<double>& hybridTable) {
    if (base.empty()) return {};
    std::vector<int> wedges(base.size(), 0);
    for (int p : parents) ++wedges[p];
    std::vector<double> out(parents.size(), 0.0);
    std::vector<int> pinned;  // wedges whose rows become their vertex's
    for (size_t h = 0; h < parents.size(); ++h) {
        const int p = parents[h];
        if (base[p] <= 0.0) continue;
        const int64_t o = hybridTable.offsets[h];
        const bool identity = hybridTable.sizes[h] == 1 && hybridTable.indices[o] == p && hybridTable.weights[o] == 1.0;
        // An EP of infinite sharpness: every wedge (zero polygon corner) is the vertex itself, and
        // the zero-face rule, affine in the corners, keeps them there: no tag needed below.
        if (identity && wedges[p] > 1 && base[p] >= kInfiniteSharpness) continue;
        if (base[p] >= kInfiniteSharpness && !identity) {
            // On an EP's parametric line the first level makes two copies of the vertex across the
            // zero strip it inserts there: a held vertex stays where it is, so both copies are the
            // vertex itself and held at every level after (docs/math.md §10).
            pinned.push_back(static_cast<int>(h));
            out[h] = base[p];
            continue;
        }
        if (wedges[p] != 1 || !identity)
            throw Error("corner tag on vertex " + std::to_string(p) +
                        ": the vertex lies on a parametric line from an extraordinary vertex, which the first "
                        "level splits; finite sharpness there is not supported yet");
        out[h] = base[p];
    }
    if (!pinned.empty()) {
        StencilBuilder rows(hybridTable.numSources, hybridTable.numStencils());
        size_t next = 0;
        for (int r = 0; r < hybridTable.numStencils(); ++r) {
            if (next < pinned.size() && pinned[next] == r) {
                rows.add(parents[r], 1.0);
                ++next;
            } else {
                for (int k = 0; k < hybridTable.sizes[r]; ++k)
                    rows.add(hybridTable.indices[hybridTable.offsets[r] + k], hybridTable.weights[hybridTable.offsets[r] + k]);
            }
            rows.finishRow();
        }
        hybridTable = rows.take();
    }
    return out;
}

std::vector<double> applyCornerRule(SplitResult& split, const std::vector<double>& sharpness,
                                    const std::vector<char>& keep) {
    if (sharpness.empty()) return {};
    const StencilTable<double>& in = split.table;
    StencilTable<double> out;
    out.numSources = in.numSources;
    out.sizes.reserve(in.sizes.size());
    out.offsets.reserve(in.offsets.size());
    out.indices.reserve(in.indices.size());
    out.weights.reserve(in.weights.size());
    std::vector<double> next(split.origins.size(), 0.0);
    bool any = false;
    for (int r = 0; r < in.numStencils(); ++r) {
        const int64_t o = in.offsets[r];
        const int n = in.sizes[r];
        out.offsets.push_back(static_cast<int64_t>(out.indices.size()));
        const ChildOrigin origin = split.origins[r];
        const double s = origin.kind == ChildKind::Vertex ? sharpness[origin.index] : 0.0;
        if (origin.kind == ChildKind::Vertex) {
            next[r] = childSharpness(s);
            any |= next[r] > 0.0;
        }
        const bool kept = origin.kind == ChildKind::Vertex && !keep.empty() && keep[origin.index];
        // A corner of one face: its split row is already P' = P except where edge-only smooths
        // it, and there the tag holds it as at any vertex.
        if (s <= 0.0 || kept) {  // smooth or crease-ruled
            out.indices.insert(out.indices.end(), in.indices.begin() + o, in.indices.begin() + o + n);
            out.weights.insert(out.weights.end(), in.weights.begin() + o, in.weights.begin() + o + n);
            out.sizes.push_back(n);
            continue;
        }
        // Sharp: P' = P; fractional: P' = s P + (1 - s) P'_smooth (OpenSubdiv's blend).
        const double t = s >= 1.0 ? 1.0 : s;
        bool placed = false;
        int size = 0;
        if (t < 1.0)
            for (int k = 0; k < n; ++k) {
                const int src = in.indices[o + k];
                double w = (1.0 - t) * in.weights[o + k];
                if (src == origin.index) {
                    w += t;
                    placed = true;
                }
                out.indices.push_back(src);
                out.weights.push_back(w);
                ++size;
            }
        if (!placed) {
            out.indices.push_back(origin.index);
            out.weights.push_back(t);
            ++size;
        }
        out.sizes.push_back(size);
    }
    split.table = std::move(out);
    if (!any) next.clear();
    return next;
}

}  // namespace hnuss::far
