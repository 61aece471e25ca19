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
#include "patch_basis.h"

namespace hnuss::far {

using namespace limit;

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
// stationary in structure and intervals). Returns false if the neighbourhoods are not yet clean.
bool LimitStencilFactory::Impl::buildSchemes(int K0) {
    refiner.refineTo(K0 + 2);
    schemes.clear();
    schemeOfCornerFace.clear();
    sectorOfCornerFace.clear();
    const Mesh& m = refiner.mesh(K0);
    for (int f = 0; f < m.numFaces(); ++f) {
        if (m.faceSize(f) == 4) continue;
        // An extraordinary zero n-gon: its corners' sector faces, each with the corner at index 0.
        const int n = m.faceSize(f);
        std::vector<int> corner(n);
        for (int i = 0; i < n; ++i) {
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
        s.level = K0 + 1;
        s.m = std::make_shared<LocalMatrix>();
        // Gather picks at level K (children of corner faces) and at K+1 (children of their corner
        // children); both must have the same structure.
        auto gatherLevel = [&](int level, const std::vector<int>& cornerFaces, std::vector<int>& points,
                               std::vector<std::array<int, 16>>& picks,
                               std::vector<std::array<double, 5>>& pu,
                               std::vector<std::array<double, 5>>& pv, std::vector<int>& nextCorners) {
            const Mesh& ml = refiner.mesh(level);
            std::unordered_map<int, int> index;
            for (int cf : cornerFaces) {
                int first, count, kind;
                children(level, cf, first, count, kind);
                if (count != 4) return false;
                nextCorners.push_back(first);
                for (int k = 1; k <= 3; ++k) {
                    PatchGrid p;
                    if (!gatherGrid(ml, first + k, false, p)) return false;
                    std::array<int, 16> pick;
                    for (int i = 0; i < 16; ++i) {
                        const int v = p.vertex[i];
                        if (v < 0) return false;  // a phantom: the boundary is too close
                        auto it = index.find(v);
                        if (it == index.end()) {
                            it = index.emplace(v, static_cast<int>(points.size())).first;
                            points.push_back(v);
                        }
                        pick[i] = it->second;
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
        std::vector<std::array<int, 16>> picks2;
        std::vector<std::array<double, 5>> pu2, pv2;
        if (!gatherLevel(K0 + 1, corner, s.points, s.m->picks, s.m->pickU, s.m->pickV, next1)) return false;
        if (!gatherLevel(K0 + 2, next1, points2, picks2, pu2, pv2, next2)) return false;
        if (points2.size() != s.points.size() || picks2 != s.m->picks) return false;
        for (size_t i = 0; i < pu2.size(); ++i)
            for (int k = 0; k < 5; ++k)
                if (std::abs(2 * pu2[i][k] - s.m->pickU[i][k]) > 1e-14 * (1 + s.m->pickU[i][k]) ||
                    std::abs(2 * pv2[i][k] - s.m->pickV[i][k]) > 1e-14 * (1 + s.m->pickV[i][k]))
                    return false;
        const StencilTable<double>& t = refiner.levelTable(K0 + 2);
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
                throw Error("zero face " + std::to_string(f) + " at level " + std::to_string(K0) +
                            ": eigenvalue 1 of the local subdivision matrix is not simple (Lemma 1)");
            // l is supported near the EP; both methods leave rounding noise (~1e-18) elsewhere,
            // which would give every derivative stencil entries on all of G's sources.
            Eigen::VectorXd clean = l;
            for (Eigen::Index j = 0; j < G; ++j)
                if (std::abs(clean(j)) < 1e-14) clean(j) = 0.0;
            s.m->leftOne = (clean / clean.sum()).transpose();
        }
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
    for (int f = 0; f < h.numFaces() && !anyNgon; ++f) anyNgon = h.faceSize(f) != 4;
    if (!anyNgon) {
        k0 = -1;
        return;
    }
    for (int K0 = first; K0 <= first + 4; ++K0)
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
    auto addPatch = [&](int child, double cu, double cv, int only, double scale,
                        Eigen::RowVectorXd* target) {
        const int pickIndex = sector * 3 + (child - 1);
        Patch p;
        std::copy(s.m->pickU[pickIndex].begin(), s.m->pickU[pickIndex].end(), p.intervalsU);
        std::copy(s.m->pickV[pickIndex].begin(), s.m->pickV[pickIndex].end(), p.intervalsV);
        const auto w = patchWeights(p, cu, cv);
        for (int i = 0; i < 16; ++i) target[0](s.m->picks[pickIndex][i]) += scale * w[only][i];
    };
    if (std::max(u, v) >= 0.5) {
        const int child = childContaining(4, 0, u, v);
        double cu = u, cv = v;
        intoChild(4, 0, child, cu, cv, fr);
        const int pickIndex = sector * 3 + (child - 1);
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
        for (int i = 0; i < 16; ++i) {
            const Eigen::Index g = s.m->picks[pickIndex][i];
            for (int k = 0; k < row.quantities; ++k) {
                const double ck = c[k][i];
                if (ck == 0.0) continue;
                const auto& m = k == kPos ? src.pos[depth] : src.der[depth];
                Eigen::Map<Eigen::RowVectorXd>(&sumScratch[k * S], static_cast<Eigen::Index>(S)) += ck * m.row(g);
            }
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
        addPatch(1, 0.0, 1.0, kPos, 1.0, &a);
        addPatch(1, 0.0, 1.0, kDv, -2.0, &b);
        addPatch(3, 1.0, 0.0, kDu, -2.0, &c);
        r[kPos] = a;  // times A^depth below: converges to the dominant eigenvector like 2^-depth
        for (int d = 0; d < depth; ++d) r[kPos] = r[kPos] * s.m->sparseA;
        // Derivatives in the corner face's frame at depth 0 scale as 2^depth * A^depth -> P_half.
        if (s.m->projectorHalf.size() == 0) {
            const Eigen::MatrixXd shifted = s.m->A - 0.5 * Eigen::MatrixXd::Identity(G, G);
            Eigen::FullPivLU<Eigen::MatrixXd> right(shifted), left(shifted.transpose());
            right.setThreshold(1e-10);
            left.setThreshold(1e-10);
            if (right.dimensionOfKernel() != 2 || left.dimensionOfKernel() != 2)
                throw Error("the local subdivision matrix of an EP has no two-dimensional "
                            "1/2-eigenspace (Lemma 1)");
            const Eigen::MatrixXd R = right.kernel(), L = left.kernel().transpose();
            s.m->projectorHalf = R * (L * R).inverse() * L;
        }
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
        addPatch(2, 0.0, 0.0, kDuu, 1.0, &h[0]);
        addPatch(2, 0.0, 0.0, kDuv, 1.0, &h[1]);
        addPatch(2, 0.0, 0.0, kDvv, 1.0, &h[2]);
        for (int d = 0; d < depth; ++d)
            for (auto& x : h) {
                x = x * s.m->sparseA;
                x -= x.sum() * s.m->leftOne;
            }
        r[kDuu] = h[0], r[kDuv] = h[1], r[kDvv] = h[2];
        // Frames: first derivatives use fr (control <- corner face at depth), second use f2.
        rowsToControlFrame(fr, f2, r);
        scatterRows(r, sourceLevel, s, row);
        return;
    }
}

}  // namespace hnuss::far
