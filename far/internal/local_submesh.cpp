#include "local_submesh.h"

namespace hnuss::far {

namespace {

// Whether vertex v may lie on the submesh's boundary with the faces flagged in `in` around it:
// a regular interior vertex keeping one face or two faces that share an edge at v (valence 2 or
// 3 on the cut), or a boundary vertex of the control mesh (the cut only shortens its fan).
bool cutIsRegularAt(const Mesh& m, int v, const std::vector<char>& in) {
    const int faces = m.vertexFaceCount(v);
    int kept = 0;
    for (int k = 0; k < faces; ++k) kept += in[m.vertexFace(v, k)];
    if (kept == 0 || kept == faces) return true;
    if (m.isBoundaryVertex(v)) {
        if (m.valence(v) > 3) return false;
        return true;
    }
    if (m.valence(v) != 4) return false;  // EPs stay inside
    if (kept == 1) return true;
    if (kept == 2)  // adjacent in the fan, not opposite (which would pinch the submesh)
        for (int k = 0; k < 4; ++k)
            if (in[m.vertexFace(v, k)] && in[m.vertexFace(v, (k + 1) % 4)]) return true;
    return false;
}

}  // namespace

std::optional<LocalSubmesh> makeLocalSubmesh(const Mesh& m, const std::vector<char>& seed, int rings,
                                             double maxFraction) {
    const int nf = m.numFaces();
    std::vector<char> in = seed;
    auto addFacesOf = [&](int v, std::vector<char>& target) {
        for (int k = 0; k < m.vertexFaceCount(v); ++k) target[m.vertexFace(v, k)] = 1;
    };
    for (int r = 0; r < rings; ++r) {
        std::vector<char> grown = in;
        for (int f = 0; f < nf; ++f)
            if (in[f])
                for (int k = 0; k < m.faceSize(f); ++k) addFacesOf(m.faceVertex(f, k), grown);
        in.swap(grown);
    }
    // Close the cut (each pass only adds faces, so this ends).
    for (bool changed = true; changed;) {
        changed = false;
        for (int f = 0; f < nf; ++f) {
            if (!in[f]) continue;
            for (int k = 0; k < m.faceSize(f); ++k) {
                const int v = m.faceVertex(f, k);
                if (cutIsRegularAt(m, v, in)) continue;
                addFacesOf(v, in);
                changed = true;
            }
        }
    }
    int count = 0;
    for (char c : in) count += c;
    if (count > maxFraction * nf) return std::nullopt;

    LocalSubmesh s;
    s.localFace.assign(nf, -1);
    std::vector<int> localVertex(m.numVertices(), -1);
    std::vector<int> counts, indices;
    std::vector<double> cornerIntervals;
    for (int f = 0; f < nf; ++f) {
        if (!in[f]) continue;
        s.localFace[f] = static_cast<int>(counts.size());
        counts.push_back(m.faceSize(f));
        for (int k = 0; k < m.faceSize(f); ++k) {
            const int v = m.faceVertex(f, k);
            if (localVertex[v] < 0) {
                localVertex[v] = static_cast<int>(s.controlVertex.size());
                s.controlVertex.push_back(v);
            }
            indices.push_back(localVertex[v]);
            cornerIntervals.push_back(m.edgeInterval(m.faceEdge(f, k)));
        }
    }
    s.mesh = Mesh::fromFacesAndIntervals(static_cast<int>(s.controlVertex.size()), counts, indices,
                                         cornerIntervals);
    return s;
}

}  // namespace hnuss::far
