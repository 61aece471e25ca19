// The limit factory at extraordinary points: each EP neighbourhood's stationary local matrix,
// its eigen-analysis (limit point, tangent projector), the stencils of its points per source
// level and depth, and the evaluation of a location on a corner face through them.
#include "limit_factory_impl.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>

#include "../error.h"
#include "nurss_step.h"
#include "split_classes.h"
#include "corner_rule.h"
#include "patch_basis.h"
#include "smooth_corner.h"

namespace hnuss::far {

using namespace limit;

namespace {

// The vertices within `radius` steps of the seeds (a step: to any other corner of a face at the
// vertex, so the distance is the grid's max-norm), in an order fixed by the topology: the seeds,
// then breadth first, each vertex's faces in rotation order from the one it was reached through
// (a seed's from `seedSlot`). Two levels with the same local structure list corresponding
// vertices at the same positions.
std::vector<int> ringFrom(const Mesh& m, const std::vector<int>& seeds, const std::vector<int>& seedSlot, int radius) {
    std::vector<int> order = seeds, from = seedSlot, dist(m.numVertices(), -1);
    const auto slotOfFace = [&](int v, int face) {
        for (int q = 0; q < m.vertexFaceCount(v); ++q)
            if (m.vertexFace(v, q) == face) return q;
        return 0;
    };
    for (int v : seeds) dist[v] = 0;
    for (size_t at = 0; at < order.size(); ++at) {
        const int u = order[at];
        if (dist[u] == radius) continue;
        const int faces = m.vertexFaceCount(u);
        for (int step = 0; step < faces; ++step) {
            const int q = (from[at] + step) % faces, face = m.vertexFace(u, q);
            const int size = m.faceSize(face);
            int start = 0;
            while (m.faceVertex(face, start) != u) ++start;
            for (int j = 1; j < size; ++j) {
                const int w = m.faceVertex(face, (start + j) % size);
                if (dist[w] >= 0) continue;
                dist[w] = dist[u] + 1;
                order.push_back(w);
                from.push_back(slotOfFace(w, face));
            }
        }
    }
    return order;
}

// The ring around zero face f: its corners from the one after its boundary edge, each seen from f.
std::vector<int> ringAround(const Mesh& m, int f, int radius) {
    const int n = m.faceSize(f);
    int b = 0;
    for (int k = 0; k < n; ++k)
        if (m.heTwin(m.faceOffset(f) + k) < 0) b = k;
    std::vector<int> seeds, slots;
    for (int i = 0; i < n; ++i) {
        const int v = m.faceVertex(f, (b + 1 + i) % n);
        seeds.push_back(v);
        int slot = 0;
        for (int q = 0; q < m.vertexFaceCount(v); ++q)
            if (m.vertexFace(v, q) == f) slot = q;
        slots.push_back(slot);
    }
    return ringFrom(m, seeds, slots, radius);
}

// The boundary k-gon at `level` that zero face f of level K0 became (zero faces are kept).
int ngonAtLevel(const Mesh& m, int corner) {
    for (int q = 0; q < m.vertexFaceCount(corner); ++q)
        if (isBoundaryNgon(m, m.vertexFace(corner, q))) return m.vertexFace(corner, q);
    return -1;
}

// The held vertices joined to held vertex v by zero-interval edges, v's included: the copies the
// first level makes of a held vertex on an EP's parametric line, all at the vertex (corner_rule.h
// hybridSharpness), lowest index first. One local scheme serves them all (docs/math.md §10).
std::vector<int> heldCluster(const Mesh& m, int v, const std::vector<double>& sharp) {
    std::vector<int> out = {v};
    for (size_t at = 0; at < out.size(); ++at)
        for (int q = 0; q < m.valence(out[at]); ++q) {
            const int e = m.vertexEdge(out[at], q);
            if (m.edgeInterval(e) != 0.0) continue;
            const std::array<int, 2> ends = m.edgeVertices(e);
            const int w = ends[0] == out[at] ? ends[1] : ends[0];
            if (sharp[w] >= kInfiniteSharpness && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
        }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

bool LimitStencilFactory::Impl::LocalMatrix::makeProjectorHalf() {
    const Eigen::Index G = A.rows();
    const Eigen::MatrixXd shifted = A - 0.5 * Eigen::MatrixXd::Identity(G, G);
    Eigen::FullPivLU<Eigen::MatrixXd> right(shifted), left(shifted.transpose());
    right.setThreshold(1e-10);
    left.setThreshold(1e-10);
    if (right.dimensionOfKernel() != halfDimension || left.dimensionOfKernel() != halfDimension) return false;
    const Eigen::MatrixXd R = right.kernel(), L = left.kernel().transpose();
    projectorHalf = R * (L * R).inverse() * L;
    return true;
}

// G's stencils over the source level as a dense G x S matrix (cached per source level).
LimitStencilFactory::Impl::EpScheme::Sources& LimitStencilFactory::Impl::sourcesOf(EpScheme& s,
                                                                                   int sourceLevel) {
    auto it = s.sources.find(sourceLevel);
    if (it != s.sources.end()) return it->second;
    const int G = static_cast<int>(s.points.size());
    EpScheme::Sources src;
    std::vector<Sparse> rows(s.points.size());
    std::unordered_map<int, int> column;
    for (int j = 0; j < G; ++j) {
        rows[j] = expand(Sparse{{s.points[j], 1.0}}, s.level, false, sourceLevel);
        for (const auto& [v, w] : rows[j])
            if (column.emplace(v, static_cast<int>(src.vertices.size())).second) src.vertices.push_back(v);
    }
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < G; ++j)
        for (const auto& [v, w] : rows[j]) entries.emplace_back(j, column.at(v), w);
    src.fromG.resize(G, static_cast<Eigen::Index>(src.vertices.size()));
    src.fromG.setFromTriplets(entries.begin(), entries.end());
    return s.sources.emplace(sourceLevel, std::move(src)).first->second;
}

// Weights over G -> the row, through G's stencils over the source level.
void LimitStencilFactory::Impl::scatterRows(const std::array<Eigen::RowVectorXd, kQuantities>& r,
                                            int sourceLevel, EpScheme& s, RowAccumulator& row) {
    const EpScheme::Sources& src = sourcesOf(s, sourceLevel);
    for (int k = 0; k < row.quantities; ++k) {
        const Eigen::RowVectorXd y = r[k] * src.fromG;
        for (size_t j = 0; j < src.vertices.size(); ++j) row.at(src.vertices[j])[k] += y(static_cast<Eigen::Index>(j));
    }
}

// sourcesOf with the matrices of depths 0..depth made.
const LimitStencilFactory::Impl::EpScheme::Sources& LimitStencilFactory::Impl::sourcesAtDepth(
    EpScheme& s, int sourceLevel, int depth) {
    EpScheme::Sources& src = sourcesOf(s, sourceLevel);
    if (src.pos.empty()) {
        src.pos.emplace_back(src.fromG);
        src.der.push_back(src.pos.back());
    }
    while (static_cast<int>(src.pos.size()) <= depth) {
        EpScheme::Sources::RowMajorMatrix pos = s.m->sparseA * src.pos.back();
        EpScheme::Sources::RowMajorMatrix der = s.m->sparseA * src.der.back();
        der -= Eigen::VectorXd::Ones(der.rows()) * (s.m->leftOne * der);
        src.pos.push_back(std::move(pos));
        src.der.push_back(std::move(der));
    }
    return src;
}

// Local schemes at corner faces of level K0: G = points of the three regular children of every
// sector's corner face at level K0+1; A from the table of level K0+2 (checked closed on G and
// stationary in structure and intervals). At a boundary EP's k-gon the leaves are those
// children's children at K0+2, G the ring of 5 steps around the k-gon there, and A comes from
// the table of K0+3 (docs/math.md §8). Returns false if the neighbourhoods are not yet clean.
bool LimitStencilFactory::Impl::buildSchemes(int K0) {
    refiner.refineTo(K0 + 2);
    bool anyBoundaryNgon = false;
    for (int f = 0; f < refiner.mesh(K0).numFaces() && !anyBoundaryNgon; ++f)
        anyBoundaryNgon = isBoundaryNgon(refiner.mesh(K0), f);
    if (anyBoundaryNgon || hasSmoothCorners || hasInfiniteCorners) refiner.refineTo(K0 + 3);
    schemes.clear();
    schemeOfCornerFace.clear();
    sectorOfCornerFace.clear();
    const Mesh& m = refiner.mesh(K0);
    const std::vector<double>& sharpK0 = refiner.vertexSharpness(K0);
    for (int centre = 0; centre < m.numFaces() + m.numVertices(); ++centre) {
        // A scheme around an extraordinary zero face, or around a corner that edge-only smooths
        // (docs/math.md §9), whose one face's corner square is never a B-spline patch either.
        const int f = centre < m.numFaces() ? centre : -1, vertex = f < 0 ? centre - m.numFaces() : -1;
        if (f >= 0 && !isExtraordinaryZeroFace(m, f)) continue;
        const std::vector<int> cluster =
            vertex >= 0 && !sharpK0.empty() && sharpK0[vertex] >= kInfiniteSharpness ? heldCluster(m, vertex, sharpK0)
                                                                                      : std::vector<int>{vertex};
        if (cluster.front() != vertex) continue;  // served by the scheme of its lowest vertex
        const bool cone = vertex >= 0 && (cluster.size() > 1 || isInfiniteCorner(m, vertex, sharpK0));
        const std::vector<char>& smoothK0 = refiner.smoothCorners(K0);
        if (vertex >= 0 && !cone && !(!smoothK0.empty() && smoothK0[vertex])) continue;
        if (vertex >= 0 && !cone && !sharpK0.empty() && sharpK0[vertex] > 0.0) return false;  // held by a corner tag still
        const int depthOfPicks = (f < 0 || isBoundaryNgon(m, f)) ? 2 : 1;
        // An extraordinary zero n-gon (or a boundary EP's k-gon): its corners' sector faces, each
        // with the corner at index 0. A smooth corner or a cone point: its faces in rotation
        // order, with the vertex at index 0.
        // A cluster's sectors are the faces with area at its vertices (one cluster vertex each);
        // the zero-width strips and quads between the copies are never descended into.
        std::vector<int> corner;
        for (int x : vertex >= 0 ? cluster : std::vector<int>{})
            for (int q = 0; q < m.vertexFaceCount(x); ++q) {
                const int g = m.vertexFace(x, q);
                int members = 0;
                for (int k = 0; k < m.faceSize(g); ++k)
                    members += std::binary_search(cluster.begin(), cluster.end(), m.faceVertex(g, k));
                if (members > 1) continue;
                if (m.faceSize(g) != 4 || m.faceVertex(g, 0) != x) return false;
                corner.push_back(g);
            }
        const int n = f >= 0 ? m.faceSize(f) : static_cast<int>(corner.size());
        if (f >= 0) corner.resize(n);
        for (int i = 0; i < n && f >= 0; ++i) {
            const int c = m.faceVertex(f, i);
            corner[i] = -1;
            for (int k = 0; k < m.vertexFaceCount(c); ++k) {
                const int g = m.vertexFace(c, k);
                if (g != f && m.faceVertex(g, 0) == c && m.faceSize(g) == 4) {
                    bool touches = false;
                    for (int e = 0; e < 4; ++e) {
                        const int t = m.heTwin(m.faceOffset(g) + e);
                        if (t >= 0 && m.heFace(t) == f) touches = true;
                    }
                    if (!touches) corner[i] = g;
                }
            }
            if (corner[i] < 0) return false;
        }
        EpScheme s;
        s.level = K0 + depthOfPicks;
        if (f >= 0) {
            // Held: every corner of the zero polygon is the same combination of the control points.
            auto control = [&](int corner) {
                Sparse w = expand(Sparse{{m.faceVertex(f, corner), 1.0}}, K0, false, 0);
                std::sort(w.begin(), w.end());
                return w;
            };
            const Sparse first = control(0);
            s.pinned = true;
            for (int i = 1; i < n && s.pinned; ++i) {
                const Sparse other = control(i);
                s.pinned = other.size() == first.size();
                for (size_t k = 0; k < first.size() && s.pinned; ++k)
                    s.pinned = other[k].first == first[k].first && std::abs(other[k].second - first[k].second) < 1e-14;
            }
        }
        s.m = std::make_shared<LocalMatrix>();
        s.m->pickDepth = depthOfPicks;
        s.m->halfDimension = f >= 0 ? 2 : 1;
        s.m->cone = cone;
        // Gather picks at level K (children of corner faces) and at K+1 (children of their corner
        // children); both must have the same structure.
        auto gatherLevel = [&](int level, const std::vector<int>& cornerFaces, std::vector<int>& points,
                               std::vector<std::array<limit::Sparse, 16>>& picks,
                               std::vector<std::array<double, 5>>& pu,
                               std::vector<std::array<double, 5>>& pv, std::vector<int>& nextCorners) {
            const int leafLevel = level + depthOfPicks - 1;
            const Mesh& ml = refiner.mesh(leafLevel);
            std::unordered_map<int, int> index;
            if (depthOfPicks == 2) {
                // G is the ring of 5 steps around the k-gon (it holds every leaf patch's points,
                // 5 steps out at most, and the points those read at the next level), in its
                // canonical order, so that G at two levels corresponds. Around a smooth corner: the
                // ring of 5 steps around the corner (vertex i keeps index i at every split).
                if (f >= 0) {
                    const int ngon = ngonAtLevel(ml, m.faceVertex(f, 0));
                    if (ngon < 0) return false;
                    points = ringAround(ml, ngon, 5);
                } else {
                    points = ringFrom(ml, cluster, std::vector<int>(cluster.size(), 0), 5);
                }
                for (size_t j = 0; j < points.size(); ++j) index.emplace(points[j], static_cast<int>(j));
            }
            for (int cf : cornerFaces) {
                int first, count, kind;
                children(level, cf, first, count, kind);
                if (count != 4) return false;
                nextCorners.push_back(first);
                std::vector<int> leaves;
                for (int k = 1; k <= 3; ++k) {
                    if (depthOfPicks == 1) {
                        leaves.push_back(first + k);
                        continue;
                    }
                    int first2, count2, kind2;
                    children(level + 1, first + k, first2, count2, kind2);
                    if (count2 != 4) return false;
                    for (int g = 0; g < 4; ++g) leaves.push_back(first2 + g);
                }
                for (int leaf : leaves) {
                    Patch p;
                    if (depthOfPicks == 1) {
                        // At an interior EP every point must be a vertex: a phantom means the
                        // boundary is too close, and the next level is tried.
                        PatchGrid grid;
                        if (!gatherGrid(ml, leaf, false, grid)) return false;
                        for (int v : grid.vertex)
                            if (v < 0) return false;
                    }
                    // At a boundary EP the phantoms beyond the boundary are part of the scheme.
                    if (!gatherPatch(ml, leaf, false, p)) return false;
                    std::array<limit::Sparse, 16> pick;
                    for (int i = 0; i < 16; ++i)
                        for (const auto& [v, w] : p.points[i]) {
                            auto it = index.find(v);
                            if (it == index.end()) {
                                if (depthOfPicks == 2) return false;  // outside the ring
                                it = index.emplace(v, static_cast<int>(points.size())).first;
                                points.push_back(v);
                            }
                            pick[i].push_back({it->second, w});
                        }
                    picks.push_back(pick);
                    std::array<double, 5> a, b;
                    std::copy(p.intervalsU, p.intervalsU + 5, a.begin());
                    std::copy(p.intervalsV, p.intervalsV + 5, b.begin());
                    pu.push_back(a);
                    pv.push_back(b);
                }
            }
            return true;
        };
        std::vector<int> next1, next2, points2;
        std::vector<std::array<limit::Sparse, 16>> picks2;
        std::vector<std::array<double, 5>> pu2, pv2;
        if (!gatherLevel(K0 + 1, corner, s.points, s.m->picks, s.m->pickU, s.m->pickV, next1)) return false;
        if (!gatherLevel(K0 + 2, next1, points2, picks2, pu2, pv2, next2)) return false;
        if (points2.size() != s.points.size() || picks2 != s.m->picks) return false;
        // A held vertex in G that is not this scheme's own adds an eigenvalue 1 to A (its row is
        // its own): the limit point and the 1/2-eigenspace would mix it in. Such neighbourhoods
        // are not clean yet; a level further down they are apart.
        const std::vector<double>& sharpG = refiner.vertexSharpness(s.level);
        if (!sharpG.empty())
            for (int x : s.points) {
                if (sharpG[x] < kInfiniteSharpness) continue;
                bool own = vertex >= 0 && std::binary_search(cluster.begin(), cluster.end(), x);
                for (int i = 0; f >= 0 && i < n; ++i) own |= m.faceVertex(f, i) == x;
                if (!own) return false;
            }
        for (size_t i = 0; i < pu2.size(); ++i)
            for (int k = 0; k < 5; ++k)
                if (std::abs(2 * pu2[i][k] - s.m->pickU[i][k]) > 1e-14 * (1 + s.m->pickU[i][k]) ||
                    std::abs(2 * pv2[i][k] - s.m->pickV[i][k]) > 1e-14 * (1 + s.m->pickV[i][k]))
                    return false;
        const StencilTable<double>& t = refiner.levelTable(K0 + 1 + depthOfPicks);
        std::map<int, int> col;
        for (size_t j = 0; j < s.points.size(); ++j) col[s.points[j]] = static_cast<int>(j);
        const int G = static_cast<int>(s.points.size());
        s.m->A = Eigen::MatrixXd::Zero(G, G);
        for (int i = 0; i < G; ++i) {
            const int row = points2[i];
            for (int k = 0; k < t.sizes[row]; ++k) {
                auto it = col.find(t.indices[t.offsets[row] + k]);
                if (it == col.end()) return false;  // not closed: neighbourhood not clean yet
                s.m->A(i, it->second) += t.weights[t.offsets[row] + k];
            }
        }
        // EPs with the same local matrix (same valence and intervals) share what follows from it.
        for (const EpScheme& other : schemes)
            if (other.m->sameAs(*s.m)) {
                s.m = other.m;
                break;
            }
        if (s.m->leftOne.size() == 0) {
            s.m->sparseA = s.m->A.sparseView(0.0, 0.0);
            // The limit point's left eigenvector l: l A = l, l 1 = 1. Power iteration converges
            // like |lambda_2|^k = 2^-k (Lemma 1) at a sparse product per step, and preserves
            // l 1 = 1 (A 1 = 1). If it has not converged (Lemma 1 failing), solve: the rows of
            // (A - I)^T sum to zero, so replacing one by the normalization gives a regular
            // system exactly when eigenvalue 1 is simple. The projector on the 1/2-eigenspace is
            // built on first use (only the EP itself needs it); Lemma 1's full spectrum is
            // checked by the tests on the same matrices.
            Eigen::RowVectorXd power = Eigen::RowVectorXd::Constant(G, 1.0 / G);
            for (int k = 0; k < 64; ++k) power = power * s.m->sparseA;
            Eigen::VectorXd l = power.transpose();
            if (!((power * s.m->sparseA - power).cwiseAbs().maxCoeff() < 1e-14)) {
                Eigen::MatrixXd system = (s.m->A - Eigen::MatrixXd::Identity(G, G)).transpose();
                system.row(G - 1).setOnes();
                Eigen::VectorXd rhs = Eigen::VectorXd::Zero(G);
                rhs(G - 1) = 1.0;
                l = system.partialPivLu().solve(rhs);
            }
            const double residual = (l.transpose() * s.m->A - l.transpose()).cwiseAbs().maxCoeff();
            // A (near-)singular system shows as huge weights (limit-point weights are O(1)).
            if (!l.allFinite() || !(l.cwiseAbs().maxCoeff() < 1e6) || !(residual < 1e-9) ||
                !(std::abs(l.sum() - 1.0) < 1e-9))
                throw Error((f >= 0 ? "zero face " + std::to_string(f) : "smooth corner " + std::to_string(vertex)) +
                            " at level " + std::to_string(K0) +
                            ": eigenvalue 1 of the local subdivision matrix is not simple (Lemma 1)");
            // l is supported near the EP; both methods leave rounding noise (~1e-18) elsewhere,
            // which would give every derivative stencil entries on all of G's sources.
            Eigen::VectorXd clean = l;
            for (Eigen::Index j = 0; j < G; ++j)
                if (std::abs(clean(j)) < 1e-14) clean(j) = 0.0;
            s.m->leftOne = (clean / clean.sum()).transpose();
        }
        // An EP's derivatives need the projector on A's 1/2-eigenspace (Lemma 1: two-dimensional).
        // A held feature within G (a kink of a linear boundary, a held EP's k-gon) adds modes
        // of 1/2 of its own: not clean yet, as for a held vertex above.
        if (f >= 0 && !s.pinned && s.m->projectorHalf.size() == 0 && !s.m->makeProjectorHalf()) return false;
        const int id = static_cast<int>(schemes.size());
        for (int i = 0; i < n; ++i) {
            schemeOfCornerFace[corner[i]] = id;
            sectorOfCornerFace[corner[i]] = i;
        }
        schemes.push_back(std::move(s));
    }
    k0 = K0;
    return true;
}

void LimitStencilFactory::Impl::ensureSchemes(int sourceLevel) {
    const int first = std::max(base + 1, sourceLevel);
    if (k0 >= first) return;
    // No extraordinary n-gon: every face becomes regular without local schemes, and refining the
    // whole mesh to build them would be wasted.
    const Mesh& h = refiner.hybridMesh();
    bool anyNgon = false;
    for (int f = 0; f < h.numFaces() && !anyNgon; ++f) anyNgon = isExtraordinaryZeroFace(h, f);
    if (!anyNgon && !hasSmoothCorners && !hasInfiniteCorners) {
        k0 = -1;
        return;
    }
    // A smooth corner's matrix is stationary once its corner tag has run out (sharpness < 10
    // drops by 1 per split from level base + 1's on).
    int held = 0;
    const Mesh& m0 = refiner.mesh(0);
    if (hasSmoothCorners && m0.hasSharpVertices())
        for (int v = 0; v < m0.numVertices(); ++v)
            if (isSmoothCorner(m0, v, refiner.options().boundaryInterpolation, {}) && m0.vertexSharpness(v) < kInfiniteSharpness)
                held = std::max(held, static_cast<int>(std::ceil(m0.vertexSharpness(v))));
    const int start = std::max(first, base + 1 + held);
    for (int K0 = start; K0 <= start + 4; ++K0)
        if (buildSchemes(K0)) return;
    throw Error("extraordinary points are too close to each other or to the boundary for exact "
                "limit evaluation within 4 extra levels");
}

// Evaluation inside a corner face of level k0 (corner 0 = the n-gon corner).
void LimitStencilFactory::Impl::evaluateAtScheme(int face, double u, double v, Frame fr,
                                                 int sourceLevel, RowAccumulator& row) {
    EpScheme& s = schemes[schemeOfCornerFace.at(face)];
    const int sector = sectorOfCornerFace.at(face);
    const int G = static_cast<int>(s.points.size());
    int depth = 0;
    const int kMaxDepth = 60;  // 2^-60: closer than that, the EP's own limit (below rounding)
    while (std::max(u, v) < 0.5 && depth < kMaxDepth) {
        u *= 2, v *= 2;
        fr.descend(2, 0, 0, 2);
        ++depth;
    }
    // The leaf patch holding (cu, cv) of corner-face child `child` (1..3): the child itself, or
    // at pickDepth 2 its child, with (cu, cv) and the frame moved into it.
    const int leavesPerSector = s.m->pickDepth == 1 ? 3 : 12;
    auto leafOf = [&](int child, double& cu, double& cv, Frame& f) {
        if (s.m->pickDepth == 1) return sector * 3 + (child - 1);
        const int g = childContaining(4, 0, cu, cv);
        intoChild(4, 0, g, cu, cv, f);
        return sector * leavesPerSector + (child - 1) * 4 + g;
    };
    auto addPatch = [&](int child, double cu, double cv, int only, double scale,
                        Eigen::RowVectorXd* target) {
        Frame f;
        const int pickIndex = leafOf(child, cu, cv, f);
        Patch p;
        std::copy(s.m->pickU[pickIndex].begin(), s.m->pickU[pickIndex].end(), p.intervalsU);
        std::copy(s.m->pickV[pickIndex].begin(), s.m->pickV[pickIndex].end(), p.intervalsV);
        const auto w = patchWeights(p, cu, cv);
        // Into the child's frame (the identity at pickDepth 1, where x is w[only][i] unchanged).
        const double* t = f.t;
        for (int i = 0; i < 16; ++i) {
            double x = w[only][i];
            if (s.m->pickDepth != 1) {
                if (only == kDu) x = t[0] * w[kDu][i] + t[1] * w[kDv][i];
                if (only == kDv) x = t[2] * w[kDu][i] + t[3] * w[kDv][i];
                if (only == kDuu) x = t[0] * t[0] * w[kDuu][i] + 2 * t[0] * t[1] * w[kDuv][i] + t[1] * t[1] * w[kDvv][i];
                if (only == kDuv)
                    x = t[0] * t[2] * w[kDuu][i] + (t[0] * t[3] + t[1] * t[2]) * w[kDuv][i] + t[1] * t[3] * w[kDvv][i];
                if (only == kDvv) x = t[2] * t[2] * w[kDuu][i] + 2 * t[2] * t[3] * w[kDuv][i] + t[3] * t[3] * w[kDvv][i];
            }
            for (const auto& [g, c] : s.m->picks[pickIndex][i]) target[0](g) += scale * x * c;
        }
    };
    if (std::max(u, v) >= 0.5) {
        const int child = childContaining(4, 0, u, v);
        double cu = u, cv = v;
        intoChild(4, 0, child, cu, cv, fr);
        const int pickIndex = leafOf(child, cu, cv, fr);
        const EpScheme::Sources& src = sourcesAtDepth(s, sourceLevel, depth);
        Patch p;
        std::copy(s.m->pickU[pickIndex].begin(), s.m->pickU[pickIndex].end(), p.intervalsU);
        std::copy(s.m->pickV[pickIndex].begin(), s.m->pickV[pickIndex].end(), p.intervalsV);
        const auto w = patchWeights(p, cu, cv, row.quantities > 3);
        // Leaf-frame weights of the 16 points -> control frame (as in evaluate), then through
        // the points' rows of G(K + depth) over the sources.
        double c[kQuantities][16];
        const double* t = fr.t;
        for (int i = 0; i < 16; ++i) {
            const double du = w[kDu][i], dv = w[kDv][i], duu = w[kDuu][i], duv = w[kDuv][i],
                         dvv = w[kDvv][i];
            c[kPos][i] = w[kPos][i];
            c[kDu][i] = t[0] * du + t[1] * dv;
            c[kDv][i] = t[2] * du + t[3] * dv;
            c[kDuu][i] = t[0] * t[0] * duu + 2 * t[0] * t[1] * duv + t[1] * t[1] * dvv;
            c[kDuv][i] = t[0] * t[2] * duu + (t[0] * t[3] + t[1] * t[2]) * duv + t[1] * t[3] * dvv;
            c[kDvv][i] = t[2] * t[2] * duu + 2 * t[2] * t[3] * duv + t[3] * t[3] * dvv;
        }
        const size_t S = src.vertices.size();
        sumScratch.assign(static_cast<size_t>(row.quantities) * S, 0.0);
        for (int i = 0; i < 16; ++i)
            for (const auto& [g, weight] : s.m->picks[pickIndex][i])
                for (int k = 0; k < row.quantities; ++k) {
                    // weight is 1 except for mirrored phantoms (2, -1): multiplying by it is exact.
                    const double ck = c[k][i] * weight;
                    if (ck == 0.0) continue;
                    const auto& m = k == kPos ? src.pos[depth] : src.der[depth];
                    Eigen::Map<Eigen::RowVectorXd>(&sumScratch[k * S], static_cast<Eigen::Index>(S)) += ck * m.row(g);
                }
        if (row.touched.empty()) {
            // The only contribution to this location (the usual case): S distinct sources, no
            // scatter needed. (slot stays -1: clear() only resets the touched entries.)
            row.touched = src.vertices;
            row.acc.resize(static_cast<size_t>(row.quantities) * S);
            for (size_t j = 0; j < S; ++j)
                for (int k = 0; k < row.quantities; ++k) row.acc[j * row.quantities + k] = sumScratch[k * S + j];
            return;
        }
        for (size_t j = 0; j < S; ++j) {
            double* a = row.at(src.vertices[j]);
            for (int k = 0; k < row.quantities; ++k) a[k] += sumScratch[k * S + j];
        }
        return;
    } else {
        // The EP itself: position as the limit of A^depth (depth 60: within 2^-60 of the dominant
        // eigenvector's limit); du along the edge v = 0 (child 1
        // at its local (0, 1), d/du = -2 d/dv1) and dv along u = 0 (child 3 at (1, 0),
        // d/dv = -2 d/du3), both projected on the 1/2-eigenspace; second derivatives are not
        // defined there and are taken at depth 60 on the diagonal.
        std::array<Eigen::RowVectorXd, kQuantities> r;
        Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(G), b = Eigen::RowVectorXd::Zero(G),
                           c = Eigen::RowVectorXd::Zero(G);
        if (s.m->cone || s.pinned) {
            // A cone point is the vertex itself, and has no derivatives: A's spectrum makes them
            // grow without bound towards it (docs/math.md §10). They are 0 here, so that du x dv
            // = 0 marks the point, as at a smooth corner. So are a held EP's: the data have no
            // part on its 1/2-eigenvectors (§10), and held vertices near it (face-varying
            // `boundaries`) add eigenvalues 1 that leave that eigenspace no projector.
            r[kPos] = s.m->leftOne;
            for (int k = kDu; k < kQuantities; ++k) r[k] = Eigen::RowVectorXd::Zero(G);
            scatterRows(r, sourceLevel, s, row);
            return;
        }
        addPatch(1, 0.0, 1.0, kPos, 1.0, &a);
        addPatch(1, 0.0, 1.0, kDv, -2.0, &b);
        addPatch(3, 1.0, 0.0, kDu, -2.0, &c);
        r[kPos] = a;  // times A^depth below: converges to the dominant eigenvector like 2^-depth
        for (int d = 0; d < depth; ++d) r[kPos] = r[kPos] * s.m->sparseA;
        // Derivatives in the corner face's frame at depth 0 scale as 2^depth * A^depth -> P_half.
        if (s.m->projectorHalf.size() == 0 && !s.m->makeProjectorHalf())
            throw Error(s.m->halfDimension == 2 ? "the local subdivision matrix of an EP has no two-dimensional "
                                                  "1/2-eigenspace (Lemma 1)"
                                                : "the local subdivision matrix of a smooth corner has no simple "
                                                  "eigenvalue 1/2 (docs/math.md §9)");
        r[kDu] = b * s.m->projectorHalf;
        r[kDv] = c * s.m->projectorHalf;
        // fr already includes the 2^depth factors; undo them for the projected first derivatives.
        const double undo = std::ldexp(1.0, -depth);
        r[kDu] *= undo;
        r[kDv] *= undo;
        Frame f2 = fr;
        double cu = 1.0, cv = 1.0;
        intoChild(4, 0, 2, cu, cv, f2);  // child 2 local (0, 0) is the corner face's centre
        Eigen::RowVectorXd h[3];
        for (auto& x : h) x = Eigen::RowVectorXd::Zero(G);
        // A held EP is a corner of the surface: its stand-in would be rounding amplified by the
        // frames' 4^depth (its weights summed to 256, not 0): 0, as at a cone point.
        if (!s.pinned) {
            addPatch(2, 0.0, 0.0, kDuu, 1.0, &h[0]);
            addPatch(2, 0.0, 0.0, kDuv, 1.0, &h[1]);
            addPatch(2, 0.0, 0.0, kDvv, 1.0, &h[2]);
            for (int d = 0; d < depth; ++d)
                for (auto& x : h) {
                    x = x * s.m->sparseA;
                    x -= x.sum() * s.m->leftOne;
                }
        }
        r[kDuu] = h[0], r[kDuv] = h[1], r[kDvv] = h[2];
        // Frames: first derivatives use fr (control <- corner face at depth), second use f2.
        rowsToControlFrame(fr, f2, r);
        scatterRows(r, sourceLevel, s, row);
        return;
    }
}

}  // namespace hnuss::far
