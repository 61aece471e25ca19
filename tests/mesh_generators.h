#pragma once
// Control meshes built in the tests (independent of the bundled OBJ files).
#include <cmath>
#include <random>
#include <vector>

#include "far/topology_descriptor.h"

namespace hnuss::test {

// Open fan of n sectors around one interior EP (vertex 0), each sector a k x k quad grid. Spoke i
// is the line of vertices shared by sectors i-1 and i. spokeIntervals[i][a] is the interval of the
// a-th edge along spoke i (a = 0 touches the EP), which fixes its whole strip (it runs across
// sectors i and i-1). positions: 3 per vertex, the fan laid out in the plane.
struct Fan {
    far::TopologyDescriptor topology;
    std::vector<double> positions;
};

inline Fan makeFan(int n, int k, const std::vector<std::vector<double>>& spokeIntervals) {
    // Vertex ids: EP 0; spoke i, step a (1..k): 1 + i*k + (a-1); sector interiors after that.
    auto spoke = [&](int i, int a) { return 1 + ((i % n + n) % n) * k + (a - 1); };
    const int interiorBase = 1 + n * k;
    auto sectorVertex = [&](int i, int a, int b) {  // a along spoke i, b along spoke i+1
        if (a == 0 && b == 0) return 0;
        if (b == 0) return spoke(i, a);
        if (a == 0) return spoke(i + 1, b);
        return interiorBase + i * k * k + (a - 1) * k + (b - 1);
    };
    Fan fan;
    far::TopologyDescriptor& t = fan.topology;
    t.numVertices = interiorBase + n * k * k;
    fan.positions.assign(static_cast<size_t>(t.numVertices) * 3, 0.0);
    const double pi = std::acos(-1.0);
    for (int i = 0; i < n; ++i) {
        const double a0 = 2 * pi * i / n, a1 = 2 * pi * (i + 1) / n;
        for (int a = 0; a <= k; ++a)
            for (int b = 0; b <= k; ++b) {
                const int v = sectorVertex(i, a, b);
                fan.positions[3 * v + 0] = a * std::cos(a0) + b * std::cos(a1);
                fan.positions[3 * v + 1] = a * std::sin(a0) + b * std::sin(a1);
                fan.positions[3 * v + 2] = 0.1 * std::sin(1.0 * v);
            }
        for (int a = 0; a < k; ++a)
            for (int b = 0; b < k; ++b) {
                t.faceVertexCounts.push_back(4);
                t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                                           {sectorVertex(i, a, b), sectorVertex(i, a + 1, b),
                                            sectorVertex(i, a + 1, b + 1), sectorVertex(i, a, b + 1)});
            }
    }
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < k; ++a) {
            const int from = a == 0 ? 0 : spoke(i, a);
            t.intervals.push_back({from, spoke(i, a + 1), spokeIntervals[i][a], 0});
        }
    return fan;
}

// Random spoke intervals with ratios up to `ratio`:1 (log-uniform in [1, ratio]).
inline std::vector<std::vector<double>> randomSpokeIntervals(int n, int k, double ratio,
                                                             std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, std::log(ratio));
    std::vector<std::vector<double>> d(n, std::vector<double>(k));
    for (auto& s : d)
        for (double& x : s) x = std::exp(u(rng));
    return d;
}

}  // namespace hnuss::test
