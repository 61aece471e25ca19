#include "limit_tessellation.h"

#include <string>

#include "far/error.h"

namespace hnuss::viewer {

TessellationLayout makeTessellationLayout(int numDomainFaces, int tess, const std::vector<char>& holes) {
    if (tess < kMinTess || tess > kMaxTess)
        throw far::Error("tessellation " + std::to_string(tess) + " is outside [" +
                         std::to_string(kMinTess) + ", " + std::to_string(kMaxTess) + "]");
    TessellationLayout t;
    t.tess = tess;
    t.numFaces = numDomainFaces;
    const int k1 = tess + 1;
    t.samplesPerFace = k1 * k1;
    const size_t n = size_t(numDomainFaces) * t.samplesPerFace;
    t.locations.reserve(n);
    t.uv.reserve(2 * n);
    t.towardCentre.reserve(n);
    t.triangles.reserve(size_t(numDomainFaces) * tess * tess * 6);
    auto step = [tess](int i) { return 2 * i < tess ? i + 1 : (2 * i > tess ? i - 1 : i); };
    t.firstSample.assign(numDomainFaces, -1);
    uint32_t drawn = 0;
    for (int f = 0; f < numDomainFaces; ++f) {
        if (!holes.empty() && holes[f]) continue;
        const uint32_t base = drawn++ * uint32_t(t.samplesPerFace);
        t.firstSample[f] = static_cast<int>(base);
        for (int j = 0; j < k1; ++j)
            for (int i = 0; i < k1; ++i) {
                const double u = double(i) / tess, v = double(j) / tess;
                t.locations.push_back({f, u, v});
                t.uv.push_back(float(u));
                t.uv.push_back(float(v));
                t.towardCentre.push_back(base + uint32_t(step(j) * k1 + step(i)));
            }
        for (int j = 0; j < tess; ++j)
            for (int i = 0; i < tess; ++i) {
                const uint32_t a = base + uint32_t(j * k1 + i);
                const uint32_t b = a + 1, c = a + uint32_t(k1) + 1, d = a + uint32_t(k1);
                t.triangles.insert(t.triangles.end(), {a, b, c, a, c, d});
            }
    }
    return t;
}

std::vector<uint32_t> extraordinarySamples(const far::Mesh& control, const TessellationLayout& layout) {
    const int k = layout.tess, k1 = k + 1;
    // Sample index of corner (ci, cj) in {0, 1}^2 of domain face f; holes have none.
    std::vector<uint32_t> out;
    auto mark = [&](int f, int ci, int cj) {
        if (f >= static_cast<int>(layout.firstSample.size()) || layout.firstSample[f] < 0) return false;
        out.push_back(uint32_t(layout.firstSample[f]) + uint32_t(cj * k * k1 + ci * k));
        return true;
    };
    // Corner k of a quad sits at (0,0), (1,0), (1,1), (0,1).
    static const int kCornerUv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

    std::vector<char> marked(control.numVertices(), 0);
    int quad = 0;
    for (int f = 0; f < control.numFaces(); ++f) {
        if (control.faceSize(f) != 4) continue;
        for (int c = 0; c < 4; ++c) {
            const int v = control.faceVertex(f, c);
            if (marked[v] || control.isBoundaryVertex(v) || control.valence(v) == 4) continue;
            marked[v] = mark(quad, kCornerUv[c][0], kCornerUv[c][1]);
        }
        ++quad;
    }
    // NURSS quads: face f with n corners gives n quads, the one at corner c first, (0,0) at
    // corner c and (1,1) at the face point.
    int nurss = quad;
    for (int f = 0; f < control.numFaces(); ++f) {
        const int n = control.faceSize(f);
        if (n == 4) continue;
        for (int c = 0; c < n; ++c) {
            const int v = control.faceVertex(f, c);
            if (!marked[v] && !control.isBoundaryVertex(v) && control.valence(v) != 4)
                marked[v] = mark(nurss + c, 0, 0);
        }
        mark(nurss, 1, 1);
        nurss += n;
    }
    // A layout made for another mesh would index past its samples: mark nothing rather than that.
    if (nurss != layout.numFaces) out.clear();
    return out;
}

}  // namespace hnuss::viewer
