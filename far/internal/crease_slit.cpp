#include "crease_slit.h"

#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include "../error.h"
#include "corner_rule.h"

namespace hnuss::far {

namespace {

bool isInfiniteCrease(const Mesh& m, int e) {
    return !m.isBoundaryEdge(e) && m.edgeSharpness(e) >= kInfiniteSharpness;
}

// "crease tag on edge a-b (sharpness s): its vertex v", as checkCreaseTags names a crease.
std::string at(const Mesh& m, int v, int e) {
    const auto ends = m.edgeVertices(e);
    return "crease tag on edge " + std::to_string(ends[0]) + "-" + std::to_string(ends[1]) + " (sharpness " +
           sharpnessText(m.edgeSharpness(e)) + "): its vertex " + std::to_string(v);
}

}  // namespace

bool hasInfiniteCreases(const Mesh& m) {
    if (!m.hasSharpEdges()) return false;
    for (int e = 0; e < m.numEdges(); ++e)
        if (isInfiniteCrease(m, e)) return true;
    return false;
}

CreaseSlit slitInfiniteCreases(const Mesh& m) {
    CreaseSlit out;
    std::vector<int> copyOfCorner(m.numHalfEdges(), -1);
    std::vector<double> sharpness;
    std::vector<char> smoothCorner;
    bool anySharp = false, anySmooth = false;
    for (int v = 0; v < m.numVertices(); ++v) {
        const int n = m.valence(v), faces = m.vertexFaceCount(v);
        const bool boundary = m.isBoundaryVertex(v);
        std::vector<int> slots;  // crease edges around v
        for (int k = 0; k < n; ++k)
            if (isInfiniteCrease(m, m.vertexEdge(v, k))) slots.push_back(k);
        const int first = static_cast<int>(out.parent.size());
        int copies = 1;
        double s = m.vertexSharpness(v);
        if (!slots.empty()) {
            const int e = m.vertexEdge(v, slots[0]);
            if (!boundary && slots.size() == 1)
                throw Error(at(m, v, e) + " ends the crease inside the surface (a dart); infinitely sharp darts "
                            "are not supported yet");
            copies = boundary ? 1 + static_cast<int>(slots.size()) : static_cast<int>(slots.size());
            // Three sharp edges or more (boundary edges count), or a corner tag of 10, make a
            // corner (OpenSubdiv's rule): its copies are held. Through any other crease vertex the
            // crease curve runs on: a side of one face there is a smooth corner.
            const int sharpEdges = static_cast<int>(slots.size()) + (boundary ? 2 : 0);
            if (sharpEdges >= 3) s = kInfiniteSharpness;
        }
        for (int j = 0; j < faces; ++j) {
            int sector = 0;
            if (boundary) {
                for (int x : slots) sector += (x >= 1 && x <= j);
            } else if (!slots.empty()) {
                sector = copies - 1;  // faces before the first crease slot belong to the last sector
                for (int i = 0; i < copies; ++i)
                    if (slots[i] <= j) sector = i;
            }
            copyOfCorner[m.vertexCorner(v, j)] = first + sector;
        }
        std::vector<int> sectorFaces(copies, 0);
        for (int j = 0; j < faces; ++j) ++sectorFaces[copyOfCorner[m.vertexCorner(v, j)] - first];
        for (int c = 0; c < copies; ++c) {
            out.parent.push_back(v);
            sharpness.push_back(s);
            anySharp |= s > 0.0;
            const bool smooth = !slots.empty() && s < kInfiniteSharpness && sectorFaces[c] == 1;
            smoothCorner.push_back(smooth);
            anySmooth |= smooth;
        }
    }

    TopologyDescriptor d;
    d.numVertices = static_cast<int>(out.parent.size());
    std::set<std::pair<int, int>> tagged, creased;
    for (int f = 0; f < m.numFaces(); ++f) {
        const int size = m.faceSize(f);
        d.faceVertexCounts.push_back(size);
        for (int k = 0; k < size; ++k) d.faceVertexIndices.push_back(copyOfCorner[m.faceOffset(f) + k]);
        for (int k = 0; k < size; ++k) {
            const int a = copyOfCorner[m.faceOffset(f) + k], b = copyOfCorner[m.faceOffset(f) + (k + 1) % size];
            const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
            const int e = m.faceEdge(f, k);
            if (tagged.insert(key).second) d.intervals.push_back({a, b, m.edgeInterval(e), 0});
            const double es = m.edgeSharpness(e);
            if (es > 0.0 && !isInfiniteCrease(m, e) && creased.insert(key).second) d.creases.push_back({a, b, es, 0});
        }
    }
    for (int c = 0; c < d.numVertices; ++c)
        if (sharpness[c] > 0.0) d.corners.push_back({c, sharpness[c], 0});
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.isHole(f)) d.holeFaces.push_back(f);
    out.mesh = Mesh::fromDescriptor(d);
    if (anySharp) out.sharpness = std::move(sharpness);
    if (anySmooth) out.smoothCorner = std::move(smoothCorner);
    if (out.mesh.hasSharpEdges())
        for (int e = 0; e < out.mesh.numEdges(); ++e) out.edgeSharpness.push_back(out.mesh.edgeSharpness(e));
    return out;
}

}  // namespace hnuss::far
