#include "knot_multiplicity.h"

#include <algorithm>
#include <vector>

#include "../error.h"

namespace hnuss::far {

namespace {

// The edges of the line through e, in order, and its end vertices (-1 for a closed line).
struct Line {
    std::vector<int> edges;
    int startVertex = -1, endVertex = -1;
    bool closed = false;
};

Line traceLine(const Mesh& m, int e, std::vector<char>& visited) {
    // Walk backwards to the line's start (or once around a closed line), then forwards.
    int v = m.edgeVertices(e)[0], edge = e;
    for (int steps = 0; steps <= m.numEdges(); ++steps) {
        const int prev = m.continuationEdge(v, edge);
        if (prev < 0 || prev == e) break;
        v = m.otherVertex(prev, v);
        edge = prev;
    }
    Line line;
    line.startVertex = v;
    for (int steps = 0; steps <= m.numEdges(); ++steps) {
        line.edges.push_back(edge);
        visited[edge] = 1;
        const int w = m.otherVertex(edge, v);
        const int next = m.continuationEdge(w, edge);
        if (next < 0) {
            line.endVertex = w;
            break;
        }
        if (next == line.edges.front()) {
            line.closed = true;
            line.startVertex = -1;
            break;
        }
        v = w;
        edge = next;
    }
    return line;
}

std::string edgeName(const Mesh& m, int e) {
    const auto ends = m.edgeVertices(e);
    return std::to_string(ends[0]) + "-" + std::to_string(ends[1]);
}

}  // namespace

void checkKnotMultiplicity(const Mesh& m, const std::string& source) {
    const std::string prefix = source.empty() ? "" : source + ": ";
    std::vector<char> visited(m.numEdges(), 0);
    for (int e0 = 0; e0 < m.numEdges(); ++e0) {
        if (visited[e0] || m.edgeInterval(e0) != 0.0) continue;
        const Line line = traceLine(m, e0, visited);
        const int n = static_cast<int>(line.edges.size());
        auto zero = [&](int k) { return m.edgeInterval(line.edges[((k % n) + n) % n]) == 0.0; };
        if (line.closed && std::all_of(line.edges.begin(), line.edges.end(),
                                       [&](int e) { return m.edgeInterval(e) == 0.0; }))
            throw Error(prefix + "edge " + edgeName(m, e0) + ": every interval of its closed line of " +
                        std::to_string(n) + " edges is 0 (a knot vector without a span)");
        // Runs of zeros; on a closed line start after a nonzero interval.
        int first = 0;
        if (line.closed)
            while (zero(first)) ++first;
        for (int k = first; k < first + n;) {
            if (!zero(k)) {
                ++k;
                continue;
            }
            int run = 0;
            while (run < n && (line.closed || k + run < n) && zero(k + run)) ++run;
            int knots = run;  // zero intervals in the knot vector, the mirrored phantom's included
            std::string mirror;
            if (!line.closed) {
                const bool atStart = k == 0, atEnd = k + run == n;
                auto mirrored = [&](int vertex) {
                    if (vertex < 0 || !m.isBoundaryVertex(vertex)) return;
                    knots += std::min(run, 2);
                    mirror += ", and " + std::to_string(std::min(run, 2)) +
                              " more from the mirrored phantom beyond boundary vertex " + std::to_string(vertex);
                };
                if (atStart) mirrored(line.startVertex);
                if (atEnd) mirrored(line.endVertex);
            }
            if (knots + 1 > 4)
                throw Error(prefix + "edge " + edgeName(m, line.edges[((k % n) + n) % n]) + ": " +
                            std::to_string(run) + " zero intervals in a row along its line" + mirror +
                            " make a knot of multiplicity " + std::to_string(knots + 1) +
                            "; a cubic B-spline takes at most 4 (three zero strips in a row, or one at "
                            "an open boundary)");
            k += run;
        }
    }
}

}  // namespace hnuss::far
