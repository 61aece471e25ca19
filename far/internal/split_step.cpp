#include "split_step.h"

#include <string>
#include <utility>

#include "../error.h"
#include "memory_estimate.h"
#include "split_classes.h"
#include "split_rules.h"
#include "stencil_builder.h"

namespace hnuss::far {

namespace {

// The split must make exactly the elements the memory estimate projects (both count the classes
// of split_classes.h): a drift between the two is a bug, caught by every refinement.
void checkAgainstEstimate(const LevelCounts& expected, int64_t vertices, int64_t faces, int64_t corners) {
    if (expected.vertices != vertices || expected.faces != faces || expected.corners != corners)
        throw Error("internal: the split made " + std::to_string(vertices) + " vertices, " + std::to_string(faces) +
                    " faces, " + std::to_string(corners) + " corners; memory_estimate projects " +
                    std::to_string(expected.vertices) + ", " + std::to_string(expected.faces) + ", " +
                    std::to_string(expected.corners));
}

}  // namespace

SplitResult splitStep(const Mesh& m, const RefineOptions& options, const std::vector<double>& sharpness,
                      const std::vector<char>& smoothCorners) {
    const int nv = m.numVertices();
    // Every face, vertex and edge classified once; rules are looked up by class below.
    const SplitLevel level = classifyForSplit(m, options, sharpness, &smoothCorners);
    const std::vector<FaceClass>& split = level.faces;
    const LevelCounts expected = splitCounts(countsOf(m));

    // New vertex numbering: vertex points, edge points (nonzero edges), face points (4-splits).
    std::vector<ChildOrigin> origins;
    origins.reserve(static_cast<size_t>(expected.vertices));
    for (int v = 0; v < nv; ++v) origins.push_back({ChildKind::Vertex, v});
    std::vector<int> edgePoint(m.numEdges(), -1), facePoint(m.numFaces(), -1);
    for (int e = 0; e < m.numEdges(); ++e)
        if (level.edges[e] != EdgeClass::Unsplit) {
            edgePoint[e] = static_cast<int>(origins.size());
            origins.push_back({ChildKind::Edge, e});
        }
    for (int f = 0; f < m.numFaces(); ++f)
        if (split[f] == FaceClass::SplitIn4) {
            facePoint[f] = static_cast<int>(origins.size());
            origins.push_back({ChildKind::Face, f});
        }

    StencilBuilder rows(nv, static_cast<int>(origins.size()));
    for (int v = 0; v < nv; ++v) {
        vertexRule(level.vertices[v]).rule(level, v, rows);
        rows.finishRow();
    }
    for (int e = 0; e < m.numEdges(); ++e) {
        if (edgePoint[e] < 0) continue;
        edgePointRule(level, e, rows);
        rows.finishRow();
    }
    for (int f = 0; f < m.numFaces(); ++f) {
        if (facePoint[f] < 0) continue;
        facePointRule(level, f, rows);
        rows.finishRow();
    }

    // Topology of the refined mesh, children of each face in face order.
    std::vector<int> counts, indices;
    std::vector<double> intervals;  // two per child face (edges 0 and 1; opposite edges equal)
    counts.reserve(static_cast<size_t>(expected.faces));
    indices.reserve(static_cast<size_t>(expected.corners));
    intervals.reserve(2 * static_cast<size_t>(expected.faces));
    std::vector<int> childFaceOffsets;
    childFaceOffsets.reserve(static_cast<size_t>(m.numFaces()) + 1);
    auto addFace = [&](std::initializer_list<int> vs, double d0, double d1) {
        counts.push_back(static_cast<int>(vs.size()));
        indices.insert(indices.end(), vs);
        intervals.push_back(d0);
        intervals.push_back(d1);
    };
    for (int f = 0; f < m.numFaces(); ++f) {
        childFaceOffsets.push_back(static_cast<int>(counts.size()));
        const int n = m.faceSize(f);
        if (split[f] == FaceClass::Zero) {
            counts.push_back(n);  // a zero face (non-quads are all zero, checked above)
            for (int k = 0; k < n; ++k) indices.push_back(m.faceVertex(f, k));
            intervals.push_back(m.edgeInterval(m.faceEdge(f, 0)));
            intervals.push_back(m.edgeInterval(m.faceEdge(f, 1)));
            continue;
        }
        int c[4], mid[4];
        double d[4];
        for (int k = 0; k < 4; ++k) {
            c[k] = m.faceVertex(f, k);
            mid[k] = edgePoint[m.faceEdge(f, k)];
            d[k] = m.edgeInterval(m.faceEdge(f, k));
        }
        if (split[f] == FaceClass::SplitIn4) {
            const int F = facePoint[f];
            for (int k = 0; k < 4; ++k) {
                const int kp = (k + 1) % 4;
                addFace({c[k], mid[k], F, mid[(k + 3) % 4]}, d[k] / 2, d[kp] / 2);
            }
        } else {
            const int r = split[f] == FaceClass::SplitIn2Even ? 0 : 1;  // nonzero edges r and r+2
            const int a = c[r], b = c[(r + 1) % 4], cc = c[(r + 2) % 4], dd = c[(r + 3) % 4];
            const int ma = mid[r], mc = mid[(r + 2) % 4];
            const double h = d[r] / 2;
            addFace({a, ma, mc, dd}, h, 0.0);
            addFace({ma, b, cc, mc}, h, 0.0);
        }
    }
    childFaceOffsets.push_back(static_cast<int>(counts.size()));
    checkAgainstEstimate(expected, static_cast<int64_t>(origins.size()), static_cast<int64_t>(counts.size()),
                         static_cast<int64_t>(indices.size()));

    SplitResult result{FaceList{static_cast<int>(origins.size()), std::move(counts), std::move(indices), {},
                                std::move(intervals)},
                       rows.take(), std::move(origins), std::move(childFaceOffsets)};
    return result;
}

}  // namespace hnuss::far
