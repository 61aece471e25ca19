#pragma once
// Control meshes built in the tests (independent of the bundled OBJ files).
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/mesh.h"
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

// An open fan of k sectors over the half plane y >= 0: boundary EP V at the origin with spokes 0
// and k along the x axis, each sector a g x g grid of quads over the parallelogram of its two
// spokes; height z = h (x^2 - y^2). Random intervals per strip (log-uniform up to `ratio`:1). Positions: 3 per vertex.
// (turn = 2π with 2k - 1 sectors gives a full fan, an interior EP: the check of the limit tests.)
inline Fan makeHalfFan(int k, double h, double ratio, unsigned seed, int g = 2, double turn = std::acos(-1.0)) {
    Fan fan;
    std::vector<std::array<double, 2>> xy;
    const auto id = [&](double x, double y) {
        for (size_t i = 0; i < xy.size(); ++i)
            if (std::abs(xy[i][0] - x) < 1e-9 && std::abs(xy[i][1] - y) < 1e-9) return static_cast<int>(i);
        xy.push_back({x, y});
        return static_cast<int>(xy.size() - 1);
    };
    for (int j = 0; j < k; ++j) {
        const double ax = std::cos(turn * j / k), ay = std::sin(turn * j / k);
        const double bx = std::cos(turn * (j + 1) / k), by = std::sin(turn * (j + 1) / k);
        const auto at = [&](int s, int t) {
            const double u = double(s) / g, v = double(t) / g;
            return id(u * ax + v * bx, u * ay + v * by);
        };
        for (int s = 0; s < g; ++s)
            for (int t = 0; t < g; ++t) {
                fan.topology.faceVertexCounts.push_back(4);
                for (int c : {at(s, t), at(s + 1, t), at(s + 1, t + 1), at(s, t + 1)})
                    fan.topology.faceVertexIndices.push_back(c);
            }
    }
    fan.topology.numVertices = static_cast<int>(xy.size());
    for (const auto& p : xy) fan.positions.insert(fan.positions.end(), {p[0], p[1], h * (p[0] * p[0] - p[1] * p[1])});
    if (ratio > 1) {
        // One tag per edge: Mesh refuses two different values on a strip, so tag each edge of the
        // untagged strips only, found by trying (a strip's first edge decides).
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> ex(0.0, std::log(ratio));
        const far::Mesh plain = far::Mesh::fromDescriptor(fan.topology);
        std::vector<far::IntervalTag> tags;
        for (int e = 0; e < plain.numEdges(); ++e) {
            const auto ev = plain.edgeVertices(e);
            std::vector<far::IntervalTag> trial = tags;
            trial.push_back({ev[0], ev[1], std::exp(ex(rng)), 0});
            far::TopologyDescriptor d = fan.topology;
            d.intervals = trial;
            try {
                (void)far::Mesh::fromDescriptor(d);
                tags = trial;
            } catch (const far::Error&) {
                // this strip already has its interval
            }
        }
        fan.topology.intervals = tags;
    }
    return fan;
}

// An open n x n grid of unit quads over a paraboloid; vertex (i, j) is j (n + 1) + i.
struct Grid {
    far::TopologyDescriptor topology;
    std::vector<double> positions;
    int at(int i, int j) const { return j * (n + 1) + i; }
    int n = 0;
};

inline Grid makeGrid(int n) {
    Grid g;
    g.n = n;
    g.topology.numVertices = (n + 1) * (n + 1);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = i - 0.5 * n, y = j - 0.5 * n;
            g.positions.insert(g.positions.end(), {x, y, 0.05 * (x * x - 0.5 * y * y)});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            g.topology.faceVertexCounts.push_back(4);
            g.topology.faceVertexIndices.insert(g.topology.faceVertexIndices.end(),
                                                {g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1), g.at(i, j + 1)});
        }
    return g;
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
