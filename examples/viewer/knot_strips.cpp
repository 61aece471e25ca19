#include "knot_strips.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "far/error.h"

namespace hnuss::viewer {

namespace {

int findRoot(std::vector<int>& parent, int e) {
    while (parent[e] != e) {
        parent[e] = parent[parent[e]];  // path halving
        e = parent[e];
    }
    return e;
}

}  // namespace

KnotStrips findKnotStrips(const far::Mesh& mesh) {
    const int numEdges = mesh.numEdges();
    std::vector<int> parent(numEdges);
    std::iota(parent.begin(), parent.end(), 0);
    auto join = [&](int a, int b) {
        a = findRoot(parent, a);
        b = findRoot(parent, b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);  // root = smallest edge
    };
    for (int f = 0; f < mesh.numFaces(); ++f) {
        if (mesh.faceSize(f) != 4) continue;
        join(mesh.faceEdge(f, 0), mesh.faceEdge(f, 2));
        join(mesh.faceEdge(f, 1), mesh.faceEdge(f, 3));
    }

    KnotStrips strips;
    strips.stripOfEdge.assign(numEdges, -1);
    std::vector<int> stripOfRoot(numEdges, -1);
    for (int e = 0; e < numEdges; ++e) {
        const int root = findRoot(parent, e);
        if (stripOfRoot[root] < 0) {
            stripOfRoot[root] = strips.size();
            strips.edges.emplace_back();
            strips.intervals.push_back(mesh.edgeInterval(e));
        }
        strips.stripOfEdge[e] = stripOfRoot[root];
        strips.edges[stripOfRoot[root]].push_back(e);
    }
    return strips;
}

far::TopologyDescriptor withStripIntervals(const far::TopologyDescriptor& topology,
                                           const far::Mesh& mesh, const KnotStrips& strips,
                                           const std::vector<double>& intervals) {
    if (static_cast<int>(intervals.size()) != strips.size())
        throw far::Error("internal error: " + std::to_string(intervals.size()) +
                         " strip intervals for " + std::to_string(strips.size()) + " strips");
    far::TopologyDescriptor out = topology;
    out.intervals.clear();
    for (int s = 0; s < strips.size(); ++s) {
        const auto ends = mesh.edgeVertices(strips.edges[s].front());
        out.intervals.push_back(far::IntervalTag{ends[0], ends[1], intervals[s], 0});
    }
    return out;
}

}  // namespace hnuss::viewer
