#pragma once
// Control meshes built in the tests (independent of the bundled OBJ files).
#include <array>
#include <cmath>
#include <map>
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


// Quad sphere: a cube with n x n quads per side, on the unit sphere (8 valence-3 EPs, 6 n^2
// faces). With `ratio` > 1, the belts that cross the +z side get random intervals (log-uniform in
// [1, ratio]), one tag per belt on that side; the belts around the z axis keep 1.
inline Fan makeQuadSphere(int n, double ratio, unsigned seed) {
    Fan out;
    far::TopologyDescriptor& d = out.topology;
    std::map<std::array<int, 3>, int> index;  // lattice point (cube coordinates times n)
    auto vertex = [&](const std::array<int, 3>& p) {
        auto it = index.find(p);
        if (it != index.end()) return it->second;
        const double x = p[0], y = p[1], z = p[2], l = std::sqrt(x * x + y * y + z * z);
        out.positions.insert(out.positions.end(), {x / l, y / l, z / l});
        return index.emplace(p, static_cast<int>(index.size())).first->second;
    };
    static const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int axis = 0; axis < 3; ++axis)
        for (int side : {-1, 1})
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    int quad[4];
                    for (int k = 0; k < 4; ++k) {
                        std::array<int, 3> p;
                        p[axis] = -n + 2 * (i + corner[k][0]);
                        p[(axis + 1) % 3] = -n + 2 * (j + corner[k][1]);
                        p[(axis + 2) % 3] = side * n;
                        quad[k] = vertex(p);
                    }
                    if (side < 0) std::swap(quad[1], quad[3]);  // outward orientation
                    d.faceVertexCounts.push_back(4);
                    d.faceVertexIndices.insert(d.faceVertexIndices.end(), quad, quad + 4);
                }
    d.numVertices = static_cast<int>(index.size());
    if (ratio > 1) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> logValue(0.0, std::log(ratio));
        // On the +z side (z = n), lattice lines x = const and y = const.
        for (int i = 0; i < n; ++i) {
            d.intervals.push_back({vertex({-n + 2 * i, -n, n}), vertex({-n + 2 * i + 2, -n, n}),
                                   std::exp(logValue(rng))});
            d.intervals.push_back({vertex({-n, -n + 2 * i, n}), vertex({-n, -n + 2 * i + 2, n}),
                                   std::exp(logValue(rng))});
        }
    }
    return out;
}

}  // namespace hnuss::test
