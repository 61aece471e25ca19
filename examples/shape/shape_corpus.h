#pragma once
// Generated control meshes for the fold study (issue 13): cubes with per-axis intervals, open and
// closed fans around one EP on curved caps with random intervals per strip, and triangle meshes
// (which go through the NURSS step). Every mesh comes with a reference direction per control face
// (the outward side of the surface it samples), so that a limit normal pointing the other way is
// a fold. Independent of hnuss's own topology code: strips are found here by union-find.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "far/topology_descriptor.h"

namespace hnuss::test {

struct CorpusMesh {
    std::string name;
    far::TopologyDescriptor topology;
    std::vector<double> positions;  // 3 per vertex
    // Where the surface's outside is: +z for caps (graphs over the xy-plane), away from the
    // origin for closed meshes (star-shaped about it).
    bool radialReference = false;
};

// Edges of quads grouped into strips (opposite edges of a quad are one strip); one id per
// undirected edge (min, max).
inline std::map<std::pair<int, int>, int> quadStrips(const far::TopologyDescriptor& t) {
    std::map<std::pair<int, int>, int> edgeId;
    std::vector<int> parent;
    auto id = [&](int a, int b) {
        const auto key = std::make_pair(std::min(a, b), std::max(a, b));
        auto it = edgeId.find(key);
        if (it != edgeId.end()) return it->second;
        parent.push_back(static_cast<int>(parent.size()));
        return edgeId.emplace(key, static_cast<int>(parent.size()) - 1).first->second;
    };
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    size_t off = 0;
    for (int count : t.faceVertexCounts) {
        const int* f = &t.faceVertexIndices[off];
        std::vector<int> e(count);
        for (int k = 0; k < count; ++k) e[k] = id(f[k], f[(k + 1) % count]);
        if (count == 4)
            for (int k = 0; k < 2; ++k) parent[find(e[k])] = find(e[k + 2]);
        off += count;
    }
    std::map<std::pair<int, int>, int> strip;
    for (const auto& [key, e] : edgeId) strip[key] = find(e);
    return strip;
}

// One tag per strip with a log-uniform random interval in [1, ratio].
inline void randomStripIntervals(far::TopologyDescriptor& t, double ratio, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, std::log(ratio));
    std::map<int, bool> tagged;
    for (const auto& [edge, s] : quadStrips(t)) {
        if (tagged[s]) continue;
        tagged[s] = true;
        t.intervals.push_back({edge.first, edge.second, std::exp(u(rng)), 0});
    }
}

// The cube [-1, 1]^3 (8 valence-3 EPs, every edge joins two EPs) with intervals dx, dy, dz on the
// strips of edges parallel to x, y, z. Vertex i has x = bit 0, y = bit 1, z = bit 2.
inline CorpusMesh makeCube(double dx, double dy, double dz) {
    CorpusMesh m;
    char buf[96];
    std::snprintf(buf, sizeof buf, "cube %g:%g:%g", dx, dy, dz);
    m.name = buf;
    m.radialReference = true;
    far::TopologyDescriptor& t = m.topology;
    t.numVertices = 8;
    for (int i = 0; i < 8; ++i)
        for (int b = 0; b < 3; ++b) m.positions.push_back((i >> b) & 1 ? 1.0 : -1.0);
    t.faceVertexCounts.assign(6, 4);
    t.faceVertexIndices = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    t.intervals = {{0, 1, dx, 0}, {0, 2, dy, 0}, {0, 4, dz, 0}};
    return m;
}

// Height of the curved caps: a spherical cap of radius R over the disc of radius `extent`,
// `height` at the centre and 0 at the rim.
inline double capHeight(double x, double y, double extent, double height) {
    const double R = (extent * extent + height * height) / (2 * height);
    const double r2 = std::min(x * x + y * y, extent * extent);
    return std::sqrt(R * R - r2) - (R - height);
}

// One sector of a fan: its (k + 1)^2 grid points between the spokes at angles a0 and a1, in rings
// at radius max(a, b) spread evenly in angle, on a spherical cap of `height` (0: flat), and its
// k x k quads. vertexAt(a, b) numbers the grid (a along the first spoke, b along the second).
template <class VertexAt>
inline void addFanSector(CorpusMesh& m, int k, double a0, double a1, double height, VertexAt vertexAt) {
    for (int a = 0; a <= k; ++a)
        for (int b = 0; b <= k; ++b) {
            const int ring = std::max(a, b);
            const double s = ring == 0 ? 0 : (a == ring ? 0.5 * b / ring : 1 - 0.5 * a / ring);
            const double ang = a0 + s * (a1 - a0), r = static_cast<double>(ring) / k;
            const int v = vertexAt(a, b);
            m.positions[3 * v + 0] = r * std::cos(ang);
            m.positions[3 * v + 1] = r * std::sin(ang);
            m.positions[3 * v + 2] = height > 0 ? capHeight(r * std::cos(ang), r * std::sin(ang), 1.0, height) : 0.0;
        }
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
            m.topology.faceVertexCounts.push_back(4);
            m.topology.faceVertexIndices.insert(m.topology.faceVertexIndices.end(),
                                                {vertexAt(a, b), vertexAt(a + 1, b), vertexAt(a + 1, b + 1), vertexAt(a, b + 1)});
        }
}

// Open fan of n sectors (k x k quads each) around one EP on a spherical cap; spoke i at angle
// 2 pi i / n, or, with unevenAngles, at sorted random angles (sectors of any width up to 180
// degrees); random intervals per strip up to ratio:1 (1 = uniform).
inline CorpusMesh makeCapFan(int n, int k, double ratio, double height, unsigned seed,
                             bool unevenAngles = false) {
    CorpusMesh m;
    char heightText[16];
    std::snprintf(heightText, sizeof heightText, "%g", height);
    m.name = "cap fan n=" + std::to_string(n) + " ratio " + std::to_string(static_cast<int>(ratio)) +
             " height " + heightText + " seed " + std::to_string(seed);
    far::TopologyDescriptor& t = m.topology;
    auto spoke = [&](int i, int a) { return 1 + ((i % n + n) % n) * k + (a - 1); };
    const int interiorBase = 1 + n * k;
    auto vertexAt = [&](int i, int a, int b) {
        if (a == 0 && b == 0) return 0;
        if (b == 0) return spoke(i, a);
        if (a == 0) return spoke(i + 1, b);
        return interiorBase + i * k * k + (a - 1) * k + (b - 1);
    };
    t.numVertices = interiorBase + n * k * k;
    m.positions.assign(static_cast<size_t>(t.numVertices) * 3, 0.0);
    const double pi = std::acos(-1.0);
    std::vector<double> angle(n + 1);
    for (int i = 0; i <= n; ++i) angle[i] = 2 * pi * i / n;
    if (unevenAngles) {
        std::mt19937 rng(seed * 7919 + 13);
        std::uniform_real_distribution<double> u(0.0, 2 * pi);
        do {
            for (int i = 1; i < n; ++i) angle[i] = u(rng);
            std::sort(angle.begin() + 1, angle.end() - 1);
        } while ([&] {
            for (int i = 0; i < n; ++i)
                if (angle[i + 1] - angle[i] > 0.95 * pi) return true;
            return false;
        }());
        m.name += " uneven";
    }
    for (int i = 0; i < n; ++i) addFanSector(m, k, angle[i], angle[i + 1], height, [&](int a, int b) { return vertexAt(i, a, b); });
    if (ratio > 1) {
        std::mt19937 rng(seed);
        randomStripIntervals(t, ratio, rng);
    }
    return m;
}

// Open fan of n sectors (k x k quads each) over half a spherical cap: the EP lies on the boundary
// with n faces (boundary valence n + 1), spokes 0 and n along the boundary at angles 0 and pi,
// spoke i at pi i / n; random intervals per strip up to ratio:1 (docs/math.md §8).
inline CorpusMesh makeBoundaryFan(int n, int k, double ratio, double height, unsigned seed) {
    CorpusMesh m;
    char heightText[16];
    std::snprintf(heightText, sizeof heightText, "%g", height);
    m.name = "boundary fan n=" + std::to_string(n) + " ratio " + std::to_string(static_cast<int>(ratio)) +
             " height " + heightText + " seed " + std::to_string(seed);
    far::TopologyDescriptor& t = m.topology;
    auto spoke = [&](int i, int a) { return 1 + i * k + (a - 1); };  // spokes 0..n
    const int interiorBase = 1 + (n + 1) * k;
    auto vertexAt = [&](int i, int a, int b) {
        if (a == 0 && b == 0) return 0;
        if (b == 0) return spoke(i, a);
        if (a == 0) return spoke(i + 1, b);
        return interiorBase + i * k * k + (a - 1) * k + (b - 1);
    };
    t.numVertices = interiorBase + n * k * k;
    m.positions.assign(static_cast<size_t>(t.numVertices) * 3, 0.0);
    const double pi = std::acos(-1.0);
    for (int i = 0; i < n; ++i)
        addFanSector(m, k, pi * i / n, pi * (i + 1) / n, height, [&](int a, int b) { return vertexAt(i, a, b); });
    if (ratio > 1) {
        std::mt19937 rng(seed);
        randomStripIntervals(t, ratio, rng);
    }
    return m;
}

// Closed fan: two fans of n sectors (k x k quads each), the lower one turned by half a sector so
// that the rims match (2n valence-3 EPs on the equator), on an ellipsoid with semi-axes (1, 1, c).
// Valence-n EPs at both poles; random intervals per strip up to ratio:1.
inline CorpusMesh makeClosedFan(int n, int k, double ratio, double c, unsigned seed) {
    CorpusMesh m;
    m.name = "closed fan n=" + std::to_string(n) + " ratio " + std::to_string(static_cast<int>(ratio)) +
             " seed " + std::to_string(seed);
    m.radialReference = true;
    far::TopologyDescriptor& t = m.topology;
    const int rim = 2 * n * k;
    std::map<std::array<int, 3>, int> index;  // (half, ring, position along the ring)
    const double pi = std::acos(-1.0);
    auto vertex = [&](int half, int ring, int pos) {
        if (ring == k) half = 0, pos = ((pos % rim) + rim) % rim;  // the shared rim
        if (ring == 0) pos = 0;
        else pos = ((pos % (2 * n * ring)) + 2 * n * ring) % (2 * n * ring);
        const std::array<int, 3> key{half, ring, pos};
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        const double theta = 0.5 * pi * ring / k;
        const double phi = ring == 0 ? 0 : 2 * pi * pos / (2.0 * n * ring) + (half ? pi / n : 0.0);
        const double z = (half ? -1 : 1) * c * std::cos(theta);
        m.positions.insert(m.positions.end(), {std::sin(theta) * std::cos(phi),
                                               std::sin(theta) * std::sin(phi), z});
        return index.emplace(key, static_cast<int>(index.size())).first->second;
    };
    for (int half = 0; half < 2; ++half)
        for (int i = 0; i < n; ++i)
            for (int a = 0; a < k; ++a)
                for (int b = 0; b < k; ++b) {
                    // Sector coordinates (a, b) -> (ring, position): ring = max(a, b); position
                    // runs from spoke i (b = 0) through the corner (a = b) to spoke i + 1.
                    auto at = [&](int aa, int bb) {
                        const int ring = std::max(aa, bb);
                        const int along = aa == ring ? bb : 2 * ring - aa;
                        // The lower half is turned by half a sector: its rim position k is the
                        // upper half's 0.
                        const int pos = 2 * i * ring + along + (half && ring == k ? k : 0);
                        return vertex(half, ring, pos);
                    };
                    int q[4] = {at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)};
                    if (half) std::swap(q[1], q[3]);  // outward on the lower half
                    t.faceVertexCounts.push_back(4);
                    t.faceVertexIndices.insert(t.faceVertexIndices.end(), q, q + 4);
                }
    t.numVertices = static_cast<int>(index.size());
    if (ratio > 1) {
        std::mt19937 rng(seed);
        randomStripIntervals(t, ratio, rng);
    }
    return m;
}

// Closed triangle mesh around a vertex of valence n: a lens of two triangle fans with `rings`
// rings each (ring r has n r vertices, evenly spaced), glued along the outer ring, on an ellipsoid
// with semi-axes (1, 1, c). Uniform intervals (a triangle's NURSS step needs its three equal).
inline CorpusMesh makeTriangleLens(int n, int rings, double c) {
    CorpusMesh m;
    m.name = "triangle lens n=" + std::to_string(n);
    m.radialReference = true;
    far::TopologyDescriptor& t = m.topology;
    const double pi = std::acos(-1.0);
    // Vertex ids: top centre 0, top rings 1..rings-1, the shared outer ring, bottom rings, bottom
    // centre.
    std::map<std::array<int, 3>, int> index;
    auto vertex = [&](int half, int r, int j) {
        if (r == rings) half = 0;
        j = r == 0 ? 0 : ((j % (n * r)) + n * r) % (n * r);
        const std::array<int, 3> key{half, r, j};
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        const double theta = 0.5 * pi * r / rings, ang = r == 0 ? 0 : 2 * pi * j / (n * r);
        m.positions.insert(m.positions.end(), {std::sin(theta) * std::cos(ang), std::sin(theta) * std::sin(ang),
                                               (half ? -c : c) * std::cos(theta)});
        return index.emplace(key, static_cast<int>(index.size())).first->second;
    };
    auto triangle = [&](int half, int a, int b, int cc) {
        t.faceVertexCounts.push_back(3);
        if (half) std::swap(b, cc);  // outward on the lower half
        t.faceVertexIndices.insert(t.faceVertexIndices.end(), {a, b, cc});
    };
    for (int half = 0; half < 2; ++half)
        for (int r = 0; r < rings; ++r)
            for (int s = 0; s < n; ++s)  // sector s: r + 1 points of ring r, r + 2 of ring r + 1
                for (int j = 0; j <= r; ++j) {
                    const int in0 = vertex(half, r, s * r + j), out0 = vertex(half, r + 1, s * (r + 1) + j);
                    const int out1 = vertex(half, r + 1, s * (r + 1) + j + 1);
                    triangle(half, in0, out0, out1);
                    if (j < r) triangle(half, in0, out1, vertex(half, r, s * r + j + 1));
                }
    t.numVertices = static_cast<int>(index.size());
    return m;
}

// Icosphere: the icosahedron with each triangle cut into f x f, on the unit sphere (12 valence-5
// vertices, the rest valence 6); uniform intervals.
inline CorpusMesh makeIcosphere(int f) {
    CorpusMesh m;
    m.name = "icosphere " + std::to_string(f);
    m.radialReference = true;
    const double p = (1 + std::sqrt(5.0)) / 2;
    const double base[12][3] = {{-1, p, 0}, {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    const int tri[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    std::map<std::array<long, 3>, int> index;
    auto vertex = [&](const double* x) {
        const double l = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const std::array<long, 3> key{std::lround(x[0] / l * 1e9), std::lround(x[1] / l * 1e9),
                                      std::lround(x[2] / l * 1e9)};
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        m.positions.insert(m.positions.end(), {x[0] / l, x[1] / l, x[2] / l});
        return index.emplace(key, static_cast<int>(index.size())).first->second;
    };
    far::TopologyDescriptor& t = m.topology;
    for (const auto& T : tri) {
        auto point = [&](int i, int j) {  // barycentric (i, j, f - i - j) / f
            double x[3];
            for (int c = 0; c < 3; ++c)
                x[c] = (i * base[T[0]][c] + j * base[T[1]][c] + (f - i - j) * base[T[2]][c]) / f;
            return vertex(x);
        };
        for (int i = 0; i < f; ++i)
            for (int j = 0; i + j < f; ++j) {
                t.faceVertexCounts.push_back(3);
                t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                                           {point(i + 1, j), point(i, j + 1), point(i, j)});
                if (i + j + 2 <= f) {
                    t.faceVertexCounts.push_back(3);
                    t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                                               {point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)});
                }
            }
    }
    t.numVertices = static_cast<int>(index.size());
    return m;
}

// Closed cylinder of radius 1 and height 2 h whose two caps are fans of n triangles (the way CAD
// tessellators close a cylinder: the cap centres have valence n), the wall `bands` rings of n
// quads. Uniform intervals.
inline CorpusMesh makeCappedCylinder(int n, int bands, double h) {
    CorpusMesh m;
    m.name = "capped cylinder n=" + std::to_string(n) + " bands " + std::to_string(bands);
    m.radialReference = true;
    far::TopologyDescriptor& t = m.topology;
    const double pi = std::acos(-1.0);
    for (int b = 0; b <= bands; ++b)
        for (int j = 0; j < n; ++j)
            m.positions.insert(m.positions.end(), {std::cos(2 * pi * j / n), std::sin(2 * pi * j / n),
                                                   h * (2.0 * b / bands - 1)});
    const int bottom = (bands + 1) * n, top = bottom + 1;
    m.positions.insert(m.positions.end(), {0.0, 0.0, -h, 0.0, 0.0, h});
    t.numVertices = top + 1;
    auto ring = [&](int b, int j) { return b * n + (j % n); };
    for (int b = 0; b < bands; ++b)
        for (int j = 0; j < n; ++j) {
            t.faceVertexCounts.push_back(4);
            t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                                       {ring(b, j), ring(b, j + 1), ring(b + 1, j + 1), ring(b + 1, j)});
        }
    for (int j = 0; j < n; ++j) {
        t.faceVertexCounts.insert(t.faceVertexCounts.end(), {3, 3});
        t.faceVertexIndices.insert(t.faceVertexIndices.end(),
                                   {bottom, ring(0, j + 1), ring(0, j), top, ring(bands, j), ring(bands, j + 1)});
    }
    return m;
}

// Moves every vertex by a random vector of length up to `amount` times its shortest edge, to make
// a generated mesh as irregular as modelled or scanned ones (uneven sector angles and lengths).
inline void jitter(CorpusMesh& m, double amount, unsigned seed) {
    const int nv = m.topology.numVertices;
    std::vector<double> shortest(nv, 1e300);
    size_t off = 0;
    for (int count : m.topology.faceVertexCounts) {
        for (int k = 0; k < count; ++k) {
            const int a = m.topology.faceVertexIndices[off + k];
            const int b = m.topology.faceVertexIndices[off + (k + 1) % count];
            double l = 0;
            for (int c = 0; c < 3; ++c) l += std::pow(m.positions[3 * a + c] - m.positions[3 * b + c], 2);
            l = std::sqrt(l);
            shortest[a] = std::min(shortest[a], l);
            shortest[b] = std::min(shortest[b], l);
        }
        off += count;
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int v = 0; v < nv; ++v) {
        double d[3];
        do {
            for (double& x : d) x = u(rng);
        } while (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 1);
        for (int c = 0; c < 3; ++c) m.positions[3 * v + c] += amount * shortest[v] * d[c];
    }
    m.name += " jitter " + std::to_string(amount).substr(0, 4) + " seed " + std::to_string(seed);
}

// UV sphere with n meridians and m parallels on an ellipsoid with semi-axes (1, 1, c): the poles
// are fans of n triangles (valence n), the rest quads, or two triangles each with `triangulate`
// (the way modelling tools build it). Uniform intervals.
inline CorpusMesh makeUvSphere(int n, int m, double c, bool triangulate) {
    CorpusMesh out;
    out.name = "uv sphere " + std::to_string(n) + "x" + std::to_string(m) + (triangulate ? " triangles" : "");
    out.radialReference = true;
    far::TopologyDescriptor& t = out.topology;
    const double pi = std::acos(-1.0);
    for (int r = 1; r < m; ++r)
        for (int j = 0; j < n; ++j) {
            const double theta = pi * r / m, phi = 2 * pi * j / n;
            out.positions.insert(out.positions.end(),
                                 {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), c * std::cos(theta)});
        }
    const int north = (m - 1) * n, south = north + 1;
    out.positions.insert(out.positions.end(), {0.0, 0.0, c, 0.0, 0.0, -c});
    t.numVertices = south + 1;
    auto at = [&](int r, int j) { return (r - 1) * n + ((j % n) + n) % n; };
    auto face = [&](std::initializer_list<int> f) {
        t.faceVertexCounts.push_back(static_cast<int>(f.size()));
        t.faceVertexIndices.insert(t.faceVertexIndices.end(), f);
    };
    for (int j = 0; j < n; ++j) {
        face({north, at(1, j), at(1, j + 1)});
        face({south, at(m - 1, j + 1), at(m - 1, j)});
        for (int r = 1; r + 1 < m; ++r) {
            if (triangulate) {
                face({at(r, j), at(r + 1, j), at(r + 1, j + 1)});
                face({at(r, j), at(r + 1, j + 1), at(r, j + 1)});
            } else {
                face({at(r, j), at(r + 1, j), at(r + 1, j + 1), at(r, j + 1)});
            }
        }
    }
    return out;
}

// Closed cone: apex (0, 0, h) and base centre (0, 0, 0), both of valence n, over a ring of n
// vertices on the unit circle, with `rings` rings of quads between the apex fan and the base ring
// (0: the cone is n triangles from the apex). Uniform intervals.
inline CorpusMesh makeCone(int n, int rings, double h) {
    CorpusMesh out;
    out.name = "cone n=" + std::to_string(n) + " rings " + std::to_string(rings) + " h " +
               std::to_string(h).substr(0, 3);
    far::TopologyDescriptor& t = out.topology;
    const double pi = std::acos(-1.0);
    // Ring r = 1..rings+1 at fraction r / (rings + 1) from the apex; the last one is the base.
    for (int r = 1; r <= rings + 1; ++r)
        for (int j = 0; j < n; ++j) {
            const double f = static_cast<double>(r) / (rings + 1), phi = 2 * pi * j / n;
            out.positions.insert(out.positions.end(), {f * std::cos(phi), f * std::sin(phi), h * (1 - f)});
        }
    const int apex = (rings + 1) * n, base = apex + 1;
    out.positions.insert(out.positions.end(), {0.0, 0.0, h, 0.0, 0.0, 0.0});
    t.numVertices = base + 1;
    auto at = [&](int r, int j) { return (r - 1) * n + ((j % n) + n) % n; };
    auto face = [&](std::initializer_list<int> f) {
        t.faceVertexCounts.push_back(static_cast<int>(f.size()));
        t.faceVertexIndices.insert(t.faceVertexIndices.end(), f);
    };
    for (int j = 0; j < n; ++j) {
        face({apex, at(1, j), at(1, j + 1)});
        face({base, at(rings + 1, j + 1), at(rings + 1, j)});
        for (int r = 1; r <= rings; ++r) face({at(r, j), at(r + 1, j), at(r + 1, j + 1), at(r, j + 1)});
    }
    // Star-shaped about a point inside: the reference is "away from the axis point at h / 3".
    for (size_t i = 2; i < out.positions.size(); i += 3) out.positions[i] -= h / 3;
    out.radialReference = true;
    return out;
}

// Squeezes the sectors around the z axis on one side and widens them on the other: azimuth
// phi -> phi + a sin(2 phi) (monotone for a < 1/2; sector angles then differ by up to
// (1 + 2a) / (1 - 2a)), the uneven fans of modelled meshes.
inline void squeezeSectors(CorpusMesh& m, double a) {
    for (size_t i = 0; i + 2 < m.positions.size(); i += 3) {
        const double x = m.positions[i], y = m.positions[i + 1], r = std::hypot(x, y);
        if (r == 0) continue;
        const double phi = std::atan2(y, x), warped = phi + a * std::sin(2 * phi);
        m.positions[i] = r * std::cos(warped);
        m.positions[i + 1] = r * std::sin(warped);
    }
    m.name += " squeezed " + std::to_string(a).substr(0, 4);
}

// Bends the mesh along the x axis: the half y < 0 tilts up by `degrees` ((y, z) -> (y cos b,
// z - y sin b), which keeps the control net unfolded), a crease-like fold of the surface through
// an EP on the z axis (a fan spanning two faces of a box, as CAD tessellations make them).
inline void bendAlongX(CorpusMesh& m, double degrees) {
    const double b = degrees * std::acos(-1.0) / 180;
    for (size_t i = 0; i + 2 < m.positions.size(); i += 3) {
        const double y = m.positions[i + 1], z = m.positions[i + 2];
        if (y >= 0) continue;
        m.positions[i + 1] = y * std::cos(b);
        m.positions[i + 2] = z - y * std::sin(b);
    }
    m.name += " bent " + std::to_string(static_cast<int>(degrees));
}

}  // namespace hnuss::test
