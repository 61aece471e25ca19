// Elements of the limit basis (far/limit_elements.h): on every square without an EP corner the
// level-k basis functions (limit stencils over level k) and their u, v derivatives are bicubic
// polynomials, with non-uniform intervals too (the knot lines of a face are at u, v = j 2^-k:
// its parameterization is affine in the knots), at level 0 next to EPs too; on squares at an EP
// corner they are not. Next to an extraordinary boundary vertex the squares that continue a corner
// square along the first and last interior spokes are bicubic only on their children: listed as
// such and named by `fineChildren` at every depth (open fans with random intervals); at corners
// that edge-only smooths, the same along both boundary edges.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_elements.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "mesh_generators.h"

namespace far = hnuss::far;

namespace {

std::string dataPath(const std::string& name) { return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name; }

far::Mesh load(const std::string& name) { return far::Mesh::fromDescriptor(far::readObj(dataPath(name)).topology); }

constexpr int kSamples = 6;  // per direction, at the centres of a 6 x 6 grid of the square

// Largest residual of a least-squares bicubic fit, over all basis functions present on the
// square and over value, du and dv, relative to the largest magnitude of each.
double bicubicResidual(far::LimitStencilFactory& factory, const far::LimitElement& e, int level) {
    std::vector<far::LimitLocation> locations;
    Eigen::MatrixXd monomials(kSamples * kSamples, 16);
    for (int j = 0; j < kSamples; ++j)
        for (int i = 0; i < kSamples; ++i) {
            const double s = (i + 0.5) / kSamples, t = (j + 0.5) / kSamples;
            locations.push_back({e.face, e.u0 + s * e.size, e.v0 + t * e.size});
            for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a) monomials(j * kSamples + i, b * 4 + a) = std::pow(s, a) * std::pow(t, b);
        }
    far::LimitOptions options;
    options.sourceLevel = level;
    const far::LimitStencilTable<double> t = factory.create(locations, options);
    // Per source vertex: samples of N, dN/du, dN/dv (absent entries are zero).
    std::map<int, Eigen::MatrixXd> samples;
    for (int p = 0; p < t.numStencils(); ++p)
        for (int k = 0; k < t.sizes[p]; ++k) {
            const int64_t x = t.offsets[p] + k;
            auto it = samples.find(t.indices[x]);
            if (it == samples.end()) it = samples.emplace(t.indices[x], Eigen::MatrixXd::Zero(kSamples * kSamples, 3)).first;
            it->second(p, 0) = t.weights[x];
            it->second(p, 1) = t.duWeights[x];
            it->second(p, 2) = t.dvWeights[x];
        }
    const auto qr = monomials.colPivHouseholderQr();
    double worst = 0;
    for (const auto& [vertex, y] : samples)
        for (int q = 0; q < 3; ++q) {
            const Eigen::VectorXd c = qr.solve(y.col(q));
            const double scale = std::max(1.0, y.col(q).cwiseAbs().maxCoeff());
            worst = std::max(worst, (monomials * c - y.col(q)).cwiseAbs().maxCoeff() / scale);
        }
    return worst;
}

}  // namespace

TEST(LimitElements, CountsAndEpFlags) {
    const far::Mesh m = load("square_val5.obj");  // 20 quads, one EP of valence 5
    for (int level : {0, 1, 2, 3}) {
        const auto elements = far::limitElements(m, level);
        const int perFace = 1 << (2 * level);
        ASSERT_EQ(static_cast<int>(elements.size()), m.numFaces() * perFace) << "level " << level;
        int flagged = 0;
        for (const auto& e : elements) {
            if (e.epCorners == 0) continue;
            ++flagged;
            // The flagged corner is the EP, vertex 0 of the mesh, at the face's own corner.
            for (int j = 0; j < 4; ++j)
                if (e.epCorners & (1 << j)) {
                    EXPECT_EQ(m.faceVertex(e.face, j), 0);
                }
            EXPECT_DOUBLE_EQ(e.size, 1.0 / (1 << level));
        }
        EXPECT_EQ(flagged, 5) << "level " << level;  // one square per face around the EP
    }
    EXPECT_THROW(far::limitElements(load("nonquad.obj"), 1), far::Error);
    EXPECT_THROW(far::limitElements(m, -1), far::Error);
}

TEST(LimitElements, BasisIsBicubicOnSquaresWithoutEp) {
    for (const char* name : {"square_val5_nonuniform.obj", "square_val6_nonuniform.obj", "square_val7_nonuniform.obj",
                             "square_val3.obj", "square_val8.obj", "grid_open_6x5.obj"}) {
        const far::Mesh m = load(name);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1, 2}) {
            double worst = 0;
            for (const auto& e : far::limitElements(m, level))
                if (e.epCorners == 0) worst = std::max(worst, bicubicResidual(factory, e, level));
            EXPECT_LT(worst, 1e-10) << name << " level " << level;
        }
    }
}

TEST(LimitElements, BasisIsNotPolynomialOnSquaresAtEps) {
    // The rings of the stationary scheme around the EP are not one polynomial: the flags matter.
    for (const char* name : {"square_val5_nonuniform.obj", "square_val3.obj"}) {
        const far::Mesh m = load(name);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1, 2}) {
            double least = 1;
            for (const auto& e : far::limitElements(m, level))
                if (e.epCorners != 0) least = std::min(least, bicubicResidual(factory, e, level));
            EXPECT_GT(least, 1e-6) << name << " level " << level;
        }
    }
}

namespace {

// A square of a face (not necessarily a listed element).
far::LimitElement square(int face, double u0, double v0, double size) {
    far::LimitElement e;
    e.face = face;
    e.u0 = u0;
    e.v0 = v0;
    e.size = size;
    return e;
}

const double kCu[4] = {0, 1, 1, 0}, kCv[4] = {0, 0, 1, 1};

}  // namespace

namespace {

struct SplitCounts {
    int flagged = 0, split = 0, fine = 0;  // corner squares, listed splits, named fine children
};

// The elements of `level` tile every face; unflagged ones are bicubic; the flagged corner squares,
// followed three rings down as their flags say to integrate them, are not, their children other
// than the corner one are (split in four where `fineChildren` says), and every listed or named
// split is needed (its parent square is not bicubic).
// `flagsNeeded`: every flagged corner square is not bicubic (false: some may be, the flags being
// conservative there; the least residual among them is returned in `leastFlagged`).
SplitCounts checkListedSplits(const far::Mesh& m, far::LimitStencilFactory& factory, int level,
                              far::BoundaryInterpolation mode = far::BoundaryInterpolation::EdgeAndCorner,
                              bool flagsNeeded = true, double* leastFlagged = nullptr) {
    const auto elements = far::limitElements(m, level, mode);
    std::vector<double> area(m.numFaces(), 0.0);
    SplitCounts n;
    double worstBicubic = 0, leastAtEp = 1, leastUnsplit = 1;
    for (const auto& e : elements) {
        area[e.face] += e.size * e.size;
        if (e.epCorners == 0) {
            worstBicubic = std::max(worstBicubic, bicubicResidual(factory, e, level));
            if (e.size < 1.0 / (1 << level) && e.u0 == std::floor(e.u0 * (1 << level)) / (1 << level) &&
                e.v0 == std::floor(e.v0 * (1 << level)) / (1 << level)) {
                // The first child of a listed split: its parent square is not bicubic.
                ++n.split;
                leastUnsplit = std::min(leastUnsplit, bicubicResidual(factory, square(e.face, e.u0, e.v0, 2 * e.size), level));
            }
            continue;
        }
        ++n.flagged;
        // Down three rings towards the EP corner, as the flags say to integrate.
        int c = 0;
        while (!(e.epCorners & (1 << c))) ++c;
        double u0 = e.u0, v0 = e.v0, size = e.size;
        for (int depth = 0; depth < 3; ++depth) {
            leastAtEp = std::min(leastAtEp, bicubicResidual(factory, square(e.face, u0, v0, size), level));
            const double h = size / 2;
            for (int j = 0; j < 4; ++j) {
                if (j == c) continue;
                const double u = u0 + kCu[j] * h, v = v0 + kCv[j] * h;
                if (e.fineChildren & (1 << j)) {
                    ++n.fine;
                    leastUnsplit = std::min(leastUnsplit, bicubicResidual(factory, square(e.face, u, v, h), level));
                    for (int q = 0; q < 4; ++q)
                        worstBicubic = std::max(worstBicubic, bicubicResidual(factory, square(e.face, u + kCu[q] * h / 2, v + kCv[q] * h / 2, h / 2), level));
                } else {
                    worstBicubic = std::max(worstBicubic, bicubicResidual(factory, square(e.face, u, v, h), level));
                }
            }
            u0 += kCu[c] * h;
            v0 += kCv[c] * h;
            size = h;
        }
    }
    for (int f = 0; f < m.numFaces(); ++f) EXPECT_NEAR(area[f], 1.0, 1e-15) << "face " << f;
    EXPECT_LT(worstBicubic, 1e-10);
    if (flagsNeeded) {
        EXPECT_GT(leastAtEp, 1e-6);
    }
    if (leastFlagged) *leastFlagged = leastAtEp;
    EXPECT_GT(leastUnsplit, 1e-6);  // the splits are needed
    return n;
}

}  // namespace

// A boundary EP held by a corner tag of 10 (its zero polygon pinned, docs/math.md §10) gets a
// boundary EP's elements: the same splits are needed and make every other square bicubic; its
// corner squares are flagged, and at k = 6 some of them turn out bicubic at level 0 (the flags are
// conservative there: more quadrature, the same integral).
TEST(LimitElements, AtHeldBoundaryEpsTheListedSplitsMakeEverySquareBicubic) {
    for (int k : {3, 4, 6})
        for (double ratio : {1.0, 10.0})
            for (int level : {0, 1, 2}) {
                SCOPED_TRACE("k = " + std::to_string(k) + ", ratio " + std::to_string(ratio) + ", level " +
                             std::to_string(level));
                hnuss::test::Fan fan = hnuss::test::makeHalfFan(k, 0.3, ratio, 4, level == 2 ? 2 : 3);
                fan.topology.corners = {{0, 10, 0}};
                const far::Mesh m = far::Mesh::fromDescriptor(fan.topology);
                far::LimitStencilFactory factory(m);
                double leastFlagged = 0;
                const SplitCounts n = checkListedSplits(m, factory, level, far::BoundaryInterpolation::EdgeAndCorner,
                                                        false, &leastFlagged);
                EXPECT_EQ(n.flagged, k);
                EXPECT_EQ(n.split, 4);
                EXPECT_EQ(n.fine, 4 * 3);
                if (k < 6 || level > 0) {
                    EXPECT_GT(leastFlagged, 1e-6);
                }
            }
}

TEST(LimitElements, NextToBoundaryEpsTheListedSplitsMakeEverySquareBicubic) {
    for (int k : {3, 4, 6})
        for (double ratio : {1.0, 10.0})
            for (int level : {0, 1, 2}) {
                SCOPED_TRACE("k = " + std::to_string(k) + ", ratio " + std::to_string(ratio) + ", level " +
                             std::to_string(level));
                const hnuss::test::Fan fan = hnuss::test::makeHalfFan(k, 0.3, ratio, 4, level == 2 ? 2 : 3);
                const far::Mesh m = far::Mesh::fromDescriptor(fan.topology);
                far::LimitStencilFactory factory(m);
                const SplitCounts n = checkListedSplits(m, factory, level);
                EXPECT_EQ(n.flagged, k);  // one corner square per face at the EP
                // Spokes 1 and k - 1: one continuing square on each side of each, listed split,
                // and named by the corner squares at each of the three depths.
                EXPECT_EQ(n.split, 4);
                EXPECT_EQ(n.fine, 4 * 3);
            }
}

// A corner of one face that edge-only smooths (docs/math.md §9): its corner square is flagged,
// and the squares that continue it along both boundary edges are bicubic only on their children
// (needed where the corner's two intervals differ, as at all four here: there the boundary curve
// sees the other edge's interval beyond the corner, not the mirrored one).
TEST(LimitElements, AtSmoothCornersTheListedSplitsMakeEverySquareBicubic) {
    hnuss::test::Grid g = hnuss::test::makeGrid(4);
    for (int k = 0; k < 4; ++k) {
        g.topology.intervals.push_back({g.at(k, 0), g.at(k + 1, 0), 1.0 + 0.7 * k});
        g.topology.intervals.push_back({g.at(0, k), g.at(0, k + 1), 2.5 - 0.4 * k});
    }
    const far::Mesh m = far::Mesh::fromDescriptor(g.topology);
    far::RefineOptions options;
    options.boundaryInterpolation = far::BoundaryInterpolation::EdgeOnly;
    far::LimitStencilFactory factory(m, options);
    for (int level : {0, 1, 2}) {
        SCOPED_TRACE("level " + std::to_string(level));
        const SplitCounts n = checkListedSplits(m, factory, level, options.boundaryInterpolation);
        EXPECT_EQ(n.flagged, 4);
        EXPECT_EQ(n.split, 4 * 2);
        EXPECT_EQ(n.fine, 4 * 2 * 3);
    }
    // Edge-and-corner interpolates the corners: nothing flagged, nothing split.
    EXPECT_EQ(far::limitElements(m, 1).size(), 16u * 4);
}

// A cone point (an infinitely sharp corner at a regular vertex, docs/math.md §10), inside and on
// the boundary: its corner squares are flagged, and every other square is bicubic without splits.
TEST(LimitElements, AtConePointsOnlyTheCornerSquaresAreFlagged) {
    for (bool boundary : {false, true}) {
        hnuss::test::Grid g = hnuss::test::makeGrid(6);
        g.topology.intervals = {{g.at(2, 0), g.at(3, 0), 2.5, 0}, {g.at(0, 3), g.at(0, 4), 0.4, 0}};
        g.topology.corners = {{boundary ? g.at(3, 0) : g.at(3, 3), 10, 0}};
        const far::Mesh m = far::Mesh::fromDescriptor(g.topology);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1}) {
            SCOPED_TRACE(std::string(boundary ? "boundary" : "inside") + ", level " + std::to_string(level));
            const SplitCounts n = checkListedSplits(m, factory, level);
            EXPECT_EQ(n.flagged, boundary ? 2 : 4);
            EXPECT_EQ(n.split, 0);
            EXPECT_EQ(n.fine, 0);
        }
    }
}

namespace {

// Crease tags of sharpness 10 along the line of spoke `slot` of vertex v, out to the boundary.
void creaseAlongSpoke(const far::Mesh& m, int v, int slot, far::TopologyDescriptor& t) {
    int e = m.vertexEdge(v, slot), cur = v;
    while (e >= 0) {
        const int w = m.otherVertex(e, cur);
        t.creases.push_back({cur, w, 10.0, 0});
        e = m.isBoundaryVertex(w) ? -1 : m.continuationEdge(w, e);
        cur = w;
    }
}

}  // namespace

// An infinitely sharp crease is a boundary on each side (far/internal/crease_slit.h): across a
// grid, boundary to boundary, every square is bicubic and none is flagged. A T-junction makes a
// cone point of its two-face side (flagged, like a cone point: only its corner squares are not
// bicubic). A crease turning at a valence-3 EP (square_val3, along spokes 0 and 1) leaves a side
// of one face, a smooth corner (flagged, with the squares along its two crease edges split, as at
// a smooth corner), and one of two faces, regular. A turn at a valence-4 vertex makes a boundary EP
// of its three-face side, flagged with its splits as any boundary EP's, and so does a crease
// through an EP.
TEST(LimitElements, BesideInfiniteCreasesTheFlagsMakeEverySquareBicubic) {
    struct Case {
        const char* name;
        int flagged, split, fine;
    };
    for (const Case c : {Case{"straight", 0, 0, 0}, Case{"T-junction", 2, 0, 0}, Case{"turn at a valence-3 EP", 1, 2, 2 * 3}}) {
        const std::string name = c.name;
        far::TopologyDescriptor t;
        if (name == "turn at a valence-3 EP") {
            t = far::readObj(dataPath("square_val3.obj")).topology;
            const far::Mesh plain = far::Mesh::fromDescriptor(t);
            ASSERT_EQ(plain.valence(0), 3);
            // Different intervals on the two crease spokes' strips: the splits are needed.
            t.intervals = {{0, plain.vertexNeighbor(0, 0), 2.5, 0}, {0, plain.vertexNeighbor(0, 1), 0.7, 0}};
            creaseAlongSpoke(plain, 0, 0, t);
            creaseAlongSpoke(plain, 0, 1, t);
        } else {
            hnuss::test::Grid g = hnuss::test::makeGrid(6);
            g.topology.intervals = {{g.at(0, 0), g.at(1, 0), 2.0, 0}, {g.at(0, 1), g.at(0, 2), 0.6, 0},
                                    {g.at(0, 3), g.at(0, 4), 1.7, 0}};
            const far::Mesh plain = far::Mesh::fromDescriptor(g.topology);
            t = g.topology;
            const int mid = g.at(3, 3);
            for (int slot = 0; slot < 4; ++slot)
                if (plain.vertexNeighbor(mid, slot) == g.at(3, 4) || plain.vertexNeighbor(mid, slot) == g.at(3, 2))
                    creaseAlongSpoke(plain, mid, slot, t);
            if (name == "T-junction")
                for (int slot = 0; slot < 4; ++slot)
                    if (plain.vertexNeighbor(mid, slot) == g.at(2, 3)) creaseAlongSpoke(plain, mid, slot, t);
        }
        const far::Mesh m = far::Mesh::fromDescriptor(t);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1}) {
            SCOPED_TRACE(name + ", level " + std::to_string(level));
            const SplitCounts n = checkListedSplits(m, factory, level);
            EXPECT_EQ(n.flagged, c.flagged);
            EXPECT_EQ(n.split, c.split);
            EXPECT_EQ(n.fine, c.fine);
        }
    }
    // A turn at a valence-4 vertex: a smooth corner inside, a boundary EP of three faces outside.
    {
        hnuss::test::Grid g = hnuss::test::makeGrid(6);
        // The two crease edges at the turn on strips of different intervals (2.2 and 0.6).
        g.topology.intervals = {{g.at(3, 0), g.at(4, 0), 2.2, 0}, {g.at(0, 2), g.at(0, 3), 0.6, 0}};
        const far::Mesh plain = far::Mesh::fromDescriptor(g.topology);
        for (int slot = 0; slot < 4; ++slot)
            if (plain.vertexNeighbor(g.at(3, 3), slot) == g.at(3, 2) || plain.vertexNeighbor(g.at(3, 3), slot) == g.at(4, 3))
                creaseAlongSpoke(plain, g.at(3, 3), slot, g.topology);
        const far::Mesh m = far::Mesh::fromDescriptor(g.topology);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1}) {
            SCOPED_TRACE("turn at a valence-4 vertex, level " + std::to_string(level));
            // The smooth corner: 1 flagged, its 2 crease edges' squares split; the boundary EP of
            // 3 faces: 3 flagged, one square on each side of its spokes 1 and 2 split (4).
            const SplitCounts n = checkListedSplits(m, factory, level);
            EXPECT_EQ(n.flagged, 4);
            EXPECT_EQ(n.split, 6);
            EXPECT_EQ(n.fine, 6 * 3);
        }
    }
    // Through a valence-6 EP along two opposite spokes: two boundary EPs of 3 faces.
    {
        far::TopologyDescriptor t = far::readObj(dataPath("square_val6_nonuniform.obj")).topology;
        const far::Mesh plain = far::Mesh::fromDescriptor(t);
        ASSERT_EQ(plain.valence(0), 6);
        creaseAlongSpoke(plain, 0, 0, t);
        creaseAlongSpoke(plain, 0, 3, t);
        const far::Mesh m = far::Mesh::fromDescriptor(t);
        far::LimitStencilFactory factory(m);
        for (int level : {0, 1}) {
            SCOPED_TRACE("through a valence-6 EP, level " + std::to_string(level));
            const SplitCounts n = checkListedSplits(m, factory, level);
            EXPECT_EQ(n.flagged, 6);
            EXPECT_EQ(n.split, 8);
            EXPECT_EQ(n.fine, 8 * 3);
        }
    }
}
