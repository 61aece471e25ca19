#include "mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>

#include "error.h"
#include "internal/knot_multiplicity.h"

namespace hnuss::far {

namespace {

std::string facePlace(int f, const std::vector<int>* faceLines, const std::string& sourceName) {
    std::ostringstream s;
    if (faceLines && f < static_cast<int>(faceLines->size()) && (*faceLines)[f] > 0)
        s << (sourceName.empty() ? std::string("input") : sourceName) << ":" << (*faceLines)[f]
          << ": ";
    s << "face " << f;
    return s.str();
}

// "mesh.obj:12: " where vertex v's OBJ line is known, else "mesh.obj: " or "" (no source).
std::string vertexPrefix(int v, const std::vector<int>* vertexLines, const std::string& sourceName) {
    if (vertexLines && v < static_cast<int>(vertexLines->size()) && (*vertexLines)[v] > 0)
        return (sourceName.empty() ? std::string("input") : sourceName) + ":" +
               std::to_string((*vertexLines)[v]) + ": ";
    return sourceName.empty() ? std::string() : sourceName + ": ";
}

struct UnionFind {
    std::vector<int> parent;
    explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(int a, int b) { parent[find(a)] = find(b); }
};

void checkInterval(double d, const std::string& where) {
    if (!std::isfinite(d)) throw Error(where + ": knot interval is not finite");
    if (d < 0) throw Error(where + ": negative knot interval " + std::to_string(d));
}

// Intervals given by the user: zero, or within [kMinInterval, kMaxInterval]. Only ratios of
// intervals matter to the scheme, but its rules multiply up to about eight of them (and refinement
// halves them, up to 18 times with limit evaluation's extra levels): within this range every such
// product stays a normal double; 1e300 or 4e-320 gave infinite and NaN weights (fuzz_pipeline).
constexpr double kMinInterval = 1e-30, kMaxInterval = 1e30;
void checkInputInterval(double d, const std::string& where) {
    checkInterval(d, where);
    if (d != 0.0 && !(d >= kMinInterval && d <= kMaxInterval)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", d);
        throw Error(where + ": knot interval " + buf +
                    " is outside [1e-30, 1e30] (a nonzero interval must be within that range)");
    }
}

}  // namespace


int Mesh::hePrev(int h) const {
    const int f = heFace_[h];
    const int off = faceOffsets_[f];
    const int n = faceOffsets_[f + 1] - off;
    return off + (h - off + n - 1) % n;
}

std::array<int, 2> Mesh::edgeVertices(int e) const {
    const int h = edgeHalfEdge_[e];
    return {heVertex_[h], heTip(h)};
}

int Mesh::otherVertex(int e, int v) const {
    const auto ends = edgeVertices(e);
    return ends[0] == v ? ends[1] : ends[0];
}

int64_t Mesh::memoryBytes() const {
    auto bytes = [](const auto& v) { return static_cast<int64_t>(v.capacity() * sizeof(v[0])); };
    return bytes(faceOffsets_) + bytes(heVertex_) + bytes(heFace_) + bytes(heEdge_) + bytes(heTwin_) +
           bytes(heNext_) + bytes(edgeHalfEdge_) + bytes(edgeInterval_) + bytes(vertexOffsets_) +
           bytes(vertexCorner_) + bytes(vertexNeighbor_) + bytes(vertexEdge_) + bytes(vertexIsBoundary_) +
           bytes(faceIsHole_) + bytes(vertexSharpness_) +
           bytes(edgeSharpness_);
}

int Mesh::vertexEdgeSlot(int v, int e) const {
    for (int k = 0; k < valence(v); ++k)
        if (vertexEdge(v, k) == e) return k;
    return -1;
}

int Mesh::continuationEdge(int v, int e) const {
    const int slot = vertexEdgeSlot(v, e);
    if (slot < 0) return -1;
    if (!isBoundaryVertex(v)) return valence(v) == 4 ? vertexEdge(v, (slot + 2) % 4) : -1;
    // Boundary vertices with two faces or more: the first and last slots are the boundary edges,
    // and the line along the boundary passes through (the boundary curve is one B-spline, also
    // through a boundary EP); interior edges end here. A corner (one face) ends both lines.
    const int last = valence(v) - 1;
    if (last < 2 || (slot != 0 && slot != last)) return -1;
    return vertexEdge(v, last - slot);
}

double Mesh::intervalBeyond(int w, int e) const {
    const int next = continuationEdge(w, e);
    if (next >= 0) return edgeInterval_[next];
    if (isBoundaryVertex(w)) return edgeInterval_[e];  // the mirrored phantom
    // An EP: the line of spoke i ends here. Eq 5 puts (d_{i-2} + d_{i+2}) / 2 in this place of its
    // ω_i; taking it for every rule keeps the two ends of an edge between EPs on compatible knot
    // vectors (docs/shape.md measures the choices: the edge's own interval folds the cube with
    // intervals 1, 2, 4).
    const int n = valence(w), i = vertexEdgeSlot(w, e);
    return 0.5 * (edgeInterval_[vertexEdge(w, (i + n - 2) % n)] + edgeInterval_[vertexEdge(w, (i + 2) % n)]);
}

void Mesh::build(int numVertices, const std::vector<int>& counts, const std::vector<int>& indices,
                 const std::vector<int>* faceLines, const std::vector<int>* vertexLines,
                 const std::string& sourceName) {
    if (numVertices < 0) throw Error("negative vertex count");
    numVertices_ = numVertices;
    const int64_t total = std::accumulate(counts.begin(), counts.end(), int64_t{0});
    if (total != static_cast<int64_t>(indices.size()))
        throw Error("face-vertex index count " + std::to_string(indices.size()) +
                    " does not match the sum of face sizes " + std::to_string(total));
    // Vertex slots (one per corner, plus one per boundary vertex) are indexed by int too.
    if (total >= INT32_MAX || total + numVertices >= INT32_MAX)
        throw Error(std::to_string(total) + " face corners and " + std::to_string(numVertices) +
                    " vertices: too many for 32-bit indices");
    if (counts.empty()) throw Error((sourceName.empty() ? std::string("input") : sourceName) +
                                    ": the mesh has no faces");

    faceOffsets_.assign(1, 0);
    faceOffsets_.reserve(counts.size() + 1);
    heFace_.resize(indices.size());
    // seenIn[v] == f: v already is a corner of face f. Linear in the face size (a pairwise check
    // took seconds on one face of 200000 corners, which the OBJ reader accepts).
    std::vector<int> seenIn(static_cast<size_t>(numVertices), -1);
    for (int f = 0; f < static_cast<int>(counts.size()); ++f) {
        const int n = counts[f];
        if (n < 3)
            throw Error(facePlace(f, faceLines, sourceName) + " has " + std::to_string(n) +
                        " vertices (at least 3 needed)");
        const int off = faceOffsets_.back();
        for (int k = 0; k < n; ++k) {
            const int v = indices[off + k];
            if (v < 0 || v >= numVertices)
                throw Error(facePlace(f, faceLines, sourceName) + " uses vertex " + std::to_string(v) +
                            " out of range (" + std::to_string(numVertices) + " vertices)");
            if (seenIn[v] == f)
                throw Error(facePlace(f, faceLines, sourceName) + " is degenerate: vertex " +
                            std::to_string(v) + " appears twice");
            seenIn[v] = f;
            heFace_[off + k] = f;
        }
        faceOffsets_.push_back(off + n);
    }
    heVertex_ = indices;

    // Outgoing half-edges bucketed by origin (CSR), each bucket sorted by tip vertex: a repeated
    // directed edge (inconsistent orientation or a non-manifold edge) is two neighbours, and the
    // twin of a->b is a binary search in b's bucket. O(H log valence): pairwise scans of a bucket
    // took minutes on one vertex of valence 200000.
    const int numHe = static_cast<int>(indices.size());
    heNext_.resize(numHe);
    for (int f = 0; f < static_cast<int>(counts.size()); ++f) {
        const int off = faceOffsets_[f], n = counts[f];
        for (int k = 0; k < n; ++k) heNext_[off + k] = off + (k + 1 == n ? 0 : k + 1);
    }
    std::vector<int> bucketStart(static_cast<size_t>(numVertices) + 1, 0), bucket(numHe);
    for (int h = 0; h < numHe; ++h) ++bucketStart[heVertex_[h] + 1];
    for (int v = 0; v < numVertices; ++v) bucketStart[v + 1] += bucketStart[v];
    {
        std::vector<int> fill(bucketStart.begin(), bucketStart.end() - 1);
        for (int h = 0; h < numHe; ++h) bucket[fill[heVertex_[h]]++] = h;
    }
    // Each vertex's first outgoing half-edge in file order starts its fan (numbering depends on it).
    std::vector<int> firstOutgoing(static_cast<size_t>(numVertices), -1);
    for (int v = 0; v < numVertices; ++v)
        if (bucketStart[v + 1] > bucketStart[v]) firstOutgoing[v] = bucket[bucketStart[v]];
    // (tip, half-edge) order: ties keep file order, so messages name the earlier face first.
    auto byTip = [&](int x, int y) {
        const int tx = heTip(x), ty = heTip(y);
        return tx != ty ? tx < ty : x < y;
    };
    for (int v = 0; v < numVertices; ++v) {
        const auto first = bucket.begin() + bucketStart[v], last = bucket.begin() + bucketStart[v + 1];
        std::sort(first, last, byTip);
        for (auto it = first; it + 1 < last; ++it)
            if (heTip(it[0]) == heTip(it[1]))
                throw Error("edge " + std::to_string(v) + "-" + std::to_string(heTip(it[1])) +
                            " is used in the same direction by " +
                            facePlace(heFace_[it[0]], faceLines, sourceName) + " and " +
                            facePlace(heFace_[it[1]], faceLines, sourceName) +
                            ": inconsistent orientation or non-manifold edge");
    }
    heTwin_.assign(numHe, -1);
    heEdge_.assign(numHe, -1);
    edgeHalfEdge_.clear();
    for (int h = 0; h < numHe; ++h) {
        const int a = heVertex_[h], b = heTip(h);
        const auto first = bucket.begin() + bucketStart[b], last = bucket.begin() + bucketStart[b + 1];
        const auto it = std::partition_point(first, last, [&](int x) { return heTip(x) < a; });
        if (it != last && heTip(*it) == a) heTwin_[h] = *it;
    }
    for (int h = 0; h < numHe; ++h) {
        if (heEdge_[h] >= 0) continue;
        const int e = static_cast<int>(edgeHalfEdge_.size());
        edgeHalfEdge_.push_back(h);
        heEdge_[h] = e;
        if (heTwin_[h] >= 0) heEdge_[heTwin_[h]] = e;
    }

    // Vertex fans in rotation order: h -> twin(prev(h)).
    std::vector<int> boundaryStart(numVertices, -1);
    auto outgoingCount = [&](int v) { return bucketStart[v + 1] - bucketStart[v]; };
    for (int h = 0; h < numHe; ++h) {
        if (heTwin_[h] < 0) {
            if (boundaryStart[heVertex_[h]] >= 0)
                throw Error(vertexPrefix(heVertex_[h], vertexLines, sourceName) + "non-manifold vertex " +
                            std::to_string(heVertex_[h]) + ": it lies on more than one boundary loop");
            boundaryStart[heVertex_[h]] = h;
        }
    }
    auto anyOutgoing = [&](int v) { return firstOutgoing[v]; };

    vertexOffsets_.assign(1, 0);
    vertexOffsets_.reserve(static_cast<size_t>(numVertices) + 1);
    vertexCorner_.clear();
    vertexNeighbor_.clear();
    vertexEdge_.clear();
    const size_t slots = static_cast<size_t>(numHe) + numHe / 8 + 16;  // boundary fans add one
    vertexCorner_.reserve(slots);
    vertexNeighbor_.reserve(slots);
    vertexEdge_.reserve(slots);
    vertexIsBoundary_.assign(numVertices, 0);
    for (int v = 0; v < numVertices; ++v) {
        if (anyOutgoing(v) < 0)
            throw Error(vertexPrefix(v, vertexLines, sourceName) + "vertex " + std::to_string(v) +
                        " is used by no face");
        const bool boundary = boundaryStart[v] >= 0;
        vertexIsBoundary_[v] = boundary;
        int h = boundary ? boundaryStart[v] : anyOutgoing(v);
        const int first = h;
        int visited = 0;
        while (true) {
            vertexCorner_.push_back(h);
            vertexEdge_.push_back(heEdge_[h]);
            vertexNeighbor_.push_back(heTip(h));
            ++visited;
            const int in = hePrev(h);
            const int next = heTwin_[in];
            if (next < 0) {  // reached the other boundary edge
                vertexCorner_.push_back(-1);
                vertexEdge_.push_back(heEdge_[in]);
                vertexNeighbor_.push_back(heVertex_[in]);
                break;
            }
            if (next == first) break;
            h = next;
            if (visited > outgoingCount(v)) break;
        }
        if (visited != outgoingCount(v))
            throw Error(vertexPrefix(v, vertexLines, sourceName) + "non-manifold vertex " +
                        std::to_string(v) + ": its faces form more than one fan");
        vertexOffsets_.push_back(static_cast<int>(vertexEdge_.size()));
    }
}

Mesh Mesh::fromDescriptor(const TopologyDescriptor& desc, double defaultInterval) {
    Mesh mesh;
    mesh.build(desc.numVertices, desc.faceVertexCounts, desc.faceVertexIndices, &desc.faceSourceLines,
               &desc.vertexSourceLines, desc.sourceName);
    const std::string src = desc.sourceName.empty() ? "input" : desc.sourceName;

    // Quad strips: opposite edges of every quad are one class (the paper assumes equal intervals
    // on opposite edges, Section 3); a tag sets its whole strip.
    const int numEdges = mesh.numEdges();
    UnionFind strips(numEdges);
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (mesh.faceSize(f) == 4) {
            strips.unite(mesh.faceEdge(f, 0), mesh.faceEdge(f, 2));
            strips.unite(mesh.faceEdge(f, 1), mesh.faceEdge(f, 3));
        }
    // Edges keyed by their vertex pair, sorted, for the tags: a scan of a vertex's neighbours per
    // tag would be quadratic in its valence.
    std::vector<std::pair<uint64_t, int>> edgeKeys;
    auto key = [](int a, int b) {
        return (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
    };
    if (!desc.intervals.empty() || !desc.creases.empty()) {
        edgeKeys.reserve(static_cast<size_t>(numEdges));
        for (int e = 0; e < numEdges; ++e) {
            const auto ends = mesh.edgeVertices(e);
            edgeKeys.emplace_back(key(ends[0], ends[1]), e);
        }
        std::sort(edgeKeys.begin(), edgeKeys.end());
    }
    auto edgeBetween = [&](int a, int b) {
        if (a < 0 || a >= mesh.numVertices() || b < 0 || b >= mesh.numVertices()) return -1;
        const uint64_t k = key(a, b);
        const auto it = std::lower_bound(edgeKeys.begin(), edgeKeys.end(), std::make_pair(k, -1));
        return it != edgeKeys.end() && it->first == k ? it->second : -1;
    };
    std::vector<double> stripValue(numEdges, -1.0);
    std::vector<int> stripTag(numEdges, -1);
    auto tagPlace = [&](const IntervalTag& t) {
        std::string s = t.sourceLine > 0 ? src + ":" + std::to_string(t.sourceLine) + ": " : src + ": ";
        return s + "interval on edge " + std::to_string(t.vertex0) + "-" + std::to_string(t.vertex1);
    };
    for (int i = 0; i < static_cast<int>(desc.intervals.size()); ++i) {
        const IntervalTag& t = desc.intervals[i];
        checkInputInterval(t.value, tagPlace(t));
        const int edge = edgeBetween(t.vertex0, t.vertex1);
        if (edge < 0) throw Error(tagPlace(t) + ": these vertices share no edge");
        const int root = strips.find(edge);
        if (stripTag[root] >= 0 && stripValue[root] != t.value) {
            const IntervalTag& o = desc.intervals[stripTag[root]];
            throw Error(tagPlace(t) + " = " + std::to_string(t.value) + " conflicts with " +
                        tagPlace(o) + " = " + std::to_string(o.value) +
                        " on the same strip (opposite edges of quads must be equal)");
        }
        stripValue[root] = t.value;
        stripTag[root] = i;
    }
    checkInputInterval(defaultInterval, "default interval");
    mesh.edgeInterval_.assign(numEdges, defaultInterval);
    for (int e = 0; e < numEdges; ++e) {
        const int root = strips.find(e);
        if (stripTag[root] >= 0) mesh.edgeInterval_[e] = stripValue[root];
    }
    for (size_t i = 0; i < desc.holeFaces.size(); ++i) {
        const int f = desc.holeFaces[i];
        if (f < 0 || f >= mesh.numFaces()) {
            const int line = i < desc.holeSourceLines.size() ? desc.holeSourceLines[i] : 0;
            throw Error((line > 0 ? src + ":" + std::to_string(line) : src) + ": hole tag names face " +
                        std::to_string(f) + ", but the mesh has " + std::to_string(mesh.numFaces()) +
                        " faces (tag indices are 0-based)");
        }
        if (mesh.faceIsHole_.empty()) mesh.faceIsHole_.assign(mesh.numFaces(), 0);
        mesh.faceIsHole_[f] = 1;
    }
    for (const CornerTag& c : desc.corners) {
        const std::string at = (c.sourceLine > 0 ? src + ":" + std::to_string(c.sourceLine) : src) + ": corner tag";
        if (c.vertex < 0 || c.vertex >= mesh.numVertices())
            throw Error(at + " names vertex " + std::to_string(c.vertex) + ", but the mesh has " +
                        std::to_string(mesh.numVertices()) + " vertices (tag indices are 0-based)");
        if (!(c.sharpness >= 0.0) || !std::isfinite(c.sharpness))
            throw Error(at + " on vertex " + std::to_string(c.vertex) + ": sharpness " + std::to_string(c.sharpness) +
                        " (must be finite and >= 0)");
        if (mesh.vertexSharpness_.empty()) mesh.vertexSharpness_.assign(mesh.numVertices(), 0.0);
        mesh.vertexSharpness_[c.vertex] = std::min(c.sharpness, kInfiniteSharpness);
    }
    bool anySharp = false;
    for (double s : mesh.vertexSharpness_) anySharp |= s > 0.0;
    if (!anySharp) mesh.vertexSharpness_.clear();
    for (const CreaseTag& c : desc.creases) {
        const std::string at = (c.sourceLine > 0 ? src + ":" + std::to_string(c.sourceLine) : src) +
                               ": crease tag on edge " + std::to_string(c.vertex0) + "-" + std::to_string(c.vertex1);
        const int e = edgeBetween(c.vertex0, c.vertex1);
        if (e < 0) throw Error(at + ": these vertices share no edge");
        if (!(c.sharpness >= 0.0) || !std::isfinite(c.sharpness))
            throw Error(at + ": sharpness " + std::to_string(c.sharpness) + " (must be finite and >= 0)");
        if (mesh.edgeSharpness_.empty()) mesh.edgeSharpness_.assign(numEdges, 0.0);
        mesh.edgeSharpness_[e] = std::min(c.sharpness, kInfiniteSharpness);
    }
    anySharp = false;
    for (double s : mesh.edgeSharpness_) anySharp |= s > 0.0;
    if (!anySharp) mesh.edgeSharpness_.clear();
    checkKnotMultiplicity(mesh, desc.sourceName);
    return mesh;
}

Mesh Mesh::withSharpness(std::vector<double> vertices, std::vector<double> edges) && {
    if (!vertices.empty() && vertices.size() != static_cast<size_t>(numVertices()))
        throw Error("withSharpness: " + std::to_string(vertices.size()) + " vertex sharpness values for " +
                    std::to_string(numVertices()) + " vertices");
    if (!edges.empty() && edges.size() != static_cast<size_t>(numEdges()))
        throw Error("withSharpness: " + std::to_string(edges.size()) + " edge sharpness values for " +
                    std::to_string(numEdges()) + " edges");
    // Empty means none, as fromDescriptor leaves it (hasSharpVertices / hasSharpEdges).
    auto anyPositive = [](const std::vector<double>& s) {
        for (double x : s)
            if (x > 0.0) return true;
        return false;
    };
    vertexSharpness_ = anyPositive(vertices) ? std::move(vertices) : std::vector<double>();
    edgeSharpness_ = anyPositive(edges) ? std::move(edges) : std::vector<double>();
    return std::move(*this);
}

Mesh Mesh::fromFaceList(const FaceList& faces) {
    if (!faces.cornerIntervals.empty())
        return fromFacesAndIntervals(faces.numVertices, faces.counts, faces.indices,
                                     faces.cornerIntervals);
    if (faces.faceIntervals.size() != 2 * faces.counts.size())
        throw Error("face interval count does not match face count");
    Mesh mesh;
    mesh.build(faces.numVertices, faces.counts, faces.indices, nullptr, nullptr, "");
    mesh.edgeInterval_.assign(mesh.numEdges(), -1.0);
    for (int f = 0; f < mesh.numFaces(); ++f) {
        const bool quad = mesh.faceSize(f) == 4;
        for (int k = 0; k < mesh.faceSize(f); ++k) {
            const double d = quad ? faces.faceIntervals[2 * f + (k & 1)] : 0.0;
            if (!quad && faces.faceIntervals[2 * f + (k & 1)] != 0.0)
                throw Error("face " + std::to_string(f) + ": a non-quad face must have zero intervals");
            const int e = mesh.heEdge_[mesh.faceOffsets_[f] + k];
            if (!(d >= 0.0) || !std::isfinite(d)) checkInterval(d, "edge " + std::to_string(e));
            if (mesh.edgeInterval_[e] >= 0 && mesh.edgeInterval_[e] != d)
                throw Error("edge " + std::to_string(e) + " has two different intervals");
            mesh.edgeInterval_[e] = d;
        }
    }
    return mesh;
}

Mesh Mesh::fromFacesAndIntervals(int numVertices, const std::vector<int>& faceVertexCounts,
                                 const std::vector<int>& faceVertexIndices,
                                 const std::vector<double>& cornerIntervals) {
    Mesh mesh;
    mesh.build(numVertices, faceVertexCounts, faceVertexIndices, nullptr, nullptr, "");
    if (cornerIntervals.size() != faceVertexIndices.size())
        throw Error("corner interval count does not match face-vertex count");
    mesh.edgeInterval_.assign(mesh.numEdges(), -1.0);
    for (int h = 0; h < mesh.numHalfEdges(); ++h) {
        const double d = cornerIntervals[h];
        const int e = mesh.heEdge_[h];
        if (!(d >= 0.0) || !std::isfinite(d)) checkInterval(d, "edge " + std::to_string(e));
        if (mesh.edgeInterval_[e] >= 0 && mesh.edgeInterval_[e] != d)
            throw Error("edge " + std::to_string(e) + " has two different intervals");
        mesh.edgeInterval_[e] = d;
    }
    return mesh;
}

}  // namespace hnuss::far
