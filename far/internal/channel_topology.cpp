#include "channel_topology.h"

#include <string>

#include "../error.h"

namespace hnuss::far {

ChannelTopology buildChannelTopology(const Mesh& m, const FaceVaryingChannel& channel, const ChannelSharpening& sharpening) {
    const std::string name = "face-varying channel '" + channel.name + "'";
    const std::vector<int>& value = channel.valueIndices;  // per face corner = per half-edge
    if (value.size() != static_cast<size_t>(m.numHalfEdges()))
        throw Error(name + ": " + std::to_string(value.size()) + " value indices for the mesh's " +
                    std::to_string(m.numHalfEdges()) + " face corners (one per corner)");
    if (channel.numValues < 0) throw Error(name + ": negative value count " + std::to_string(channel.numValues));
    for (int f = 0; f < m.numFaces(); ++f)
        for (int k = 0; k < m.faceSize(f); ++k) {
            const int x = value[m.faceOffset(f) + k];
            if (x < 0 || x >= channel.numValues)
                throw Error(name + ": face " + std::to_string(f) + " corner " + std::to_string(k) + " has value index " +
                            std::to_string(x) + ", but the channel has " + std::to_string(channel.numValues) +
                            " values (indices are 0-based)");
        }
    ChannelTopology out;
    // A seam: the two faces at an interior edge disagree at one of its ends. Half-edge h runs a -> b
    // in its face, its twin t b -> a; the twin's face has its corner at a on heNext(t).
    out.seamEdge.assign(m.numEdges(), 0);
    for (int e = 0; e < m.numEdges(); ++e) {
        const int h = m.edgeHalfEdge(e), t = m.heTwin(h);
        if (t < 0) continue;
        if (value[h] != value[m.heNext(t)] || value[m.heNext(h)] != value[t]) {
            out.seamEdge[e] = 1;
            ++out.numSeamEdges;
        }
    }
    // Channel vertices: each vertex's runs of faces between seam edges (all its faces if none);
    // every run is manifold, however many seams meet at the vertex.
    std::vector<int> cornerVertex(m.numHalfEdges(), -1);
    for (int v = 0; v < m.numVertices(); ++v) {
        const int faces = m.vertexFaceCount(v);
        // Face q lies between slots q and q+1; a seam at slot s separates faces s-1 and s.
        int firstBreak = -1;
        for (int s = m.isBoundaryVertex(v) ? 1 : 0; s < faces && firstBreak < 0; ++s)
            if (out.seamEdge[m.vertexEdge(v, s)]) firstBreak = s;
        const int start = m.isBoundaryVertex(v) || firstBreak < 0 ? 0 : firstBreak;
        for (int i = 0; i < faces; ++i) {
            const int q = (start + i) % faces;
            if (i == 0 || out.seamEdge[m.vertexEdge(v, q)]) {
                out.valueOf.push_back(value[m.vertexCorner(v, q)]);
                out.vertexOf.push_back(v);
            }
            cornerVertex[m.vertexCorner(v, q)] = static_cast<int>(out.valueOf.size()) - 1;
        }
    }
    std::vector<int> counts(m.numFaces()), indices(m.numHalfEdges());
    std::vector<double> intervals(m.numHalfEdges());
    for (int f = 0; f < m.numFaces(); ++f) {
        counts[f] = m.faceSize(f);
        for (int k = 0; k < m.faceSize(f); ++k) {
            const int h = m.faceOffset(f) + k;
            indices[h] = cornerVertex[h];
            intervals[h] = m.heInterval(h);
        }
    }
    Mesh mesh = Mesh::fromFacesAndIntervals(static_cast<int>(out.valueOf.size()), counts, indices, intervals);
    // The control mesh's tags on what lies on them; the channel mesh numbers its half-edges as the
    // control mesh does (one per face corner, in face order).
    std::vector<double> vertexSharpness(out.valueOf.size(), 0.0), edgeSharpness;
    bool anySharp = false;
    // Runs of each control vertex: channel vertices firstRun[v] .. firstRun[v + 1] - 1 (made in
    // vertex order above).
    std::vector<int> firstRun(m.numVertices() + 1, 0);
    for (int v : out.vertexOf) ++firstRun[v + 1];
    for (int v = 0; v < m.numVertices(); ++v) firstRun[v + 1] += firstRun[v];
    for (int v = 0; v < m.numVertices(); ++v) {
        const int first = firstRun[v], runs = firstRun[v + 1] - first;
        bool all = m.vertexSharpness(v) >= kInfiniteSharpness ||
                   (sharpening.meshCorners && m.isBoundaryVertex(v) && m.vertexFaceCount(v) == 1) ||
                   (sharpening.junctions && runs >= 3) ||
                   (sharpening.darts && runs == 1 && !m.isBoundaryVertex(v) && mesh.isBoundaryVertex(first));
        if (sharpening.cornerPairs && runs == 2)
            for (int c = first; c < first + 2; ++c) all |= mesh.vertexFaceCount(c) == 1;
        for (int c = first; c < first + runs; ++c) {
            bool disjoint = false;
            for (int d = first; d < first + runs; ++d) disjoint |= d != c && out.valueOf[d] == out.valueOf[c];
            const bool onBoundary = sharpening.boundary && mesh.isBoundaryVertex(c);
            vertexSharpness[c] = all || disjoint || onBoundary ? kInfiniteSharpness : m.vertexSharpness(v);
            anySharp |= vertexSharpness[c] > 0.0;
        }
    }
    if (!anySharp || !sharpening.tags) vertexSharpness.clear();
    if (m.hasSharpEdges() && sharpening.tags) {
        edgeSharpness.assign(mesh.numEdges(), 0.0);
        for (int h = 0; h < m.numHalfEdges(); ++h) edgeSharpness[mesh.heEdge(h)] = m.edgeSharpness(m.heEdge(h));
    }
    out.mesh = std::move(mesh).withSharpness(std::move(vertexSharpness), std::move(edgeSharpness));
    return out;
}

}  // namespace hnuss::far
