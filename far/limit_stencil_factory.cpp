#include "limit_stencil_factory.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <complex>
#include <map>
#include <unordered_map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>

#include "error.h"
#include "internal/local_submesh.h"
#include "internal/memory_estimate.h"
#include "internal/nurss_step.h"
#include "internal/patch_basis.h"

namespace hnuss::far {

namespace {

using Sparse = std::vector<std::pair<int, double>>;

void compress(Sparse& v) {
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t out = 0;
    for (size_t k = 0; k < v.size();) {
        const int src = v[k].first;
        double w = 0;
        for (; k < v.size() && v[k].first == src; ++k) w += v[k].second;
        if (w != 0.0) v[out++] = {src, w};
    }
    v.resize(out);
}

// Quantities a location needs: position, du, dv, duu, duv, dvv.
constexpr int kPos = 0, kDu = 1, kDv = 2, kDuu = 3, kDuv = 4, kDvv = 5, kQuantities = 6;

// 2x2 matrix T with gradient_control = T * gradient_leaf (row-major).
struct Frame {
    double t[4] = {1, 0, 0, 1};
    // Descending into a child with (u', v') = J (u, v) + c: g_parent = J^T g_child, T <- T J^T.
    void descend(double j00, double j01, double j10, double j11) {
        const double a = t[0] * j00 + t[1] * j01, b = t[0] * j10 + t[1] * j11;
        const double c = t[2] * j00 + t[3] * j01, d = t[2] * j10 + t[3] * j11;
        t[0] = a, t[1] = b, t[2] = c, t[3] = d;
    }
};

// Moves (u, v) of a face into its child `k` of `count` (split_step.h / nurss_step.h order) and
// updates the frame. splitKind: for two children, 0 if the face's edge 0 is nonzero, else 1.
void intoChild(int count, int splitKind, int k, double& u, double& v, Frame& fr) {
    const double u0 = u, v0 = v;
    if (count == 4) {
        switch (k) {
            case 0: u = 2 * u0, v = 2 * v0, fr.descend(2, 0, 0, 2); break;
            case 1: u = 2 * v0, v = 2 * (1 - u0), fr.descend(0, 2, -2, 0); break;
            case 2: u = 2 * (1 - u0), v = 2 * (1 - v0), fr.descend(-2, 0, 0, -2); break;
            default: u = 2 * (1 - v0), v = 2 * u0, fr.descend(0, -2, 2, 0); break;
        }
    } else if (count == 2) {
        if (splitKind == 0) {
            u = k == 0 ? 2 * u0 : 2 * u0 - 1, v = v0, fr.descend(2, 0, 0, 1);
        } else {
            u = k == 0 ? 2 * v0 : 2 * v0 - 1, v = 1 - u0, fr.descend(0, 2, -1, 0);
        }
    }
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
}

int childContaining(int count, int splitKind, double u, double v) {
    if (count == 4) {
        const bool hu = u >= 0.5, hv = v >= 0.5;
        return hu ? (hv ? 2 : 1) : (hv ? 3 : 0);
    }
    if (count == 2) return (splitKind == 0 ? u : v) >= 0.5 ? 1 : 0;
    return 0;
}

// Inverse of intoChild for the parameter only.
void outOfChild(int count, int splitKind, int k, double& u, double& v) {
    const double a = u, b = v;
    if (count == 4) {
        switch (k) {
            case 0: u = a / 2, v = b / 2; break;
            case 1: v = a / 2, u = 1 - b / 2; break;
            case 2: u = 1 - a / 2, v = 1 - b / 2; break;
            default: u = b / 2, v = 1 - a / 2; break;
        }
    } else if (count == 2) {
        if (splitKind == 0) u = (k == 0 ? a : a + 1) / 2, v = b;
        else v = (k == 0 ? a : a + 1) / 2, u = 1 - b;
    }
}

// The 4x4 control grid of a regular face in its own frame: grid (a, b), a, b in -1..2, (0,0) at
// corner 0, (1,0) at corner 1, (0,1) at corner 3; points beyond an open boundary are the mirrored
// phantoms 2 P_0 - P_1. intervalsU/V: (beyond, -1..0, face, 1..2, beyond) as in patch_basis.h.
struct Patch {
    std::array<Sparse, 16> points;  // index (b + 1) * 4 + (a + 1)
    double intervalsU[5], intervalsV[5];
};

bool isRegularVertex(const Mesh& m, int v) {
    return m.isBoundaryVertex(v) ? m.valence(v) <= 3 : m.valence(v) == 4;
}

// The vertices of the grid, vertex[(b + 1) * 4 + (a + 1)], -1 where an open boundary leaves a
// cell empty, and the knot intervals (as in Patch).
struct PatchGrid {
    int vertex[16];
    double intervalsU[5], intervalsV[5];
};

// Fills `out` if face f is regular: every corner regular with only quads around it, so that the
// 3x3 faces around f are quads (no extraordinary n-gon). Before the hybrid level (strictEps) all
// 16 points must also be regular: an EP in the block is replaced by a zero n-gon whose first-level
// points do not follow knot insertion.

bool gatherGrid(const Mesh& m, int f, bool strictEps, PatchGrid& out) {
    if (m.faceSize(f) != 4) return false;
    int* grid = out.vertex;
    for (int i = 0; i < 16; ++i) grid[i] = -1;
    auto put = [&](int a, int b, int vertex) {
        int& cell = grid[(b + 1) * 4 + (a + 1)];
        if (cell >= 0 && cell != vertex) return false;  // not a grid (e.g. a tiny closed mesh)
        cell = vertex;
        return true;
    };
    static const int cornerPos[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    // Directions at corner j: towards corner j+1 ("a") and towards corner j-1 ("b").
    static const int dirA[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    static const int dirB[4][2] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    for (int j = 0; j < 4; ++j) {
        const int c = m.faceVertex(f, j);
        if (!isRegularVertex(m, c)) return false;
        const int val = m.valence(c);
        for (int k = 0; k < m.vertexFaceCount(c); ++k)
            if (m.faceSize(m.vertexFace(c, k)) != 4) return false;
        int s = -1;
        for (int k = 0; k < val; ++k)
            if (m.vertexCorner(c, k) == m.faceOffset(f) + j) s = k;
        if (s < 0) return false;
        const int px = cornerPos[j][0], py = cornerPos[j][1];
        // Direction of slot s + m: a, b, -a, -b.
        auto dir = [&](int mm, int& dx, int& dy) {
            mm = ((mm % 4) + 4) % 4;
            const int* d = (mm % 2 == 0) ? dirA[j] : dirB[j];
            const int sign = mm < 2 ? 1 : -1;
            dx = sign * d[0], dy = sign * d[1];
        };
        const bool boundary = m.isBoundaryVertex(c);
        const int faces = m.vertexFaceCount(c);
        for (int mm = (boundary ? -s : 0); mm < (boundary ? val - s : 4); ++mm) {
            const int slot = boundary ? s + mm : (s + mm) % 4;
            int dx, dy;
            dir(mm, dx, dy);
            if (!put(px + dx, py + dy, m.vertexNeighbor(c, slot))) return false;
            if (slot < faces) {
                int ex, ey;
                dir(mm + 1, ex, ey);
                const int diag = m.heTip(m.heNext(m.vertexCorner(c, slot)));
                if (!put(px + dx + ex, py + dy + ey, diag)) return false;
            }
        }
        if (!put(px, py, c)) return false;
    }
    if (strictEps)
        for (int x : out.vertex)
            if (x >= 0 && !isRegularVertex(m, x)) return false;
    // Knot intervals along corner 0's two edges (opposite edges of quads are equal). Where the
    // line ends at the boundary the phantom carries the first edge's interval and beyond it the
    // second's (README, "Open boundaries").
    auto line = [&](int edge, int from, int to, double* e) {
        e[2] = m.edgeInterval(edge);
        const int before = m.continuationEdge(from, edge), after = m.continuationEdge(to, edge);
        e[1] = before >= 0 ? m.edgeInterval(before) : e[2];
        e[3] = after >= 0 ? m.edgeInterval(after) : e[2];
        e[0] = before >= 0 ? m.intervalBeyond(m.otherVertex(before, from), before) : e[3];
        e[4] = after >= 0 ? m.intervalBeyond(m.otherVertex(after, to), after) : e[1];
    };
    line(m.faceEdge(f, 0), m.faceVertex(f, 0), m.faceVertex(f, 1), out.intervalsU);
    line(m.faceEdge(f, 3), m.faceVertex(f, 0), m.faceVertex(f, 3), out.intervalsV);
    return true;
}

// gatherGrid, with the mirrored phantoms beyond open boundaries as combinations of grid points.
bool gatherPatch(const Mesh& m, int f, bool strictEps, Patch& out) {
    PatchGrid grid;
    if (!gatherGrid(m, f, strictEps, grid)) return false;
    std::copy(grid.intervalsU, grid.intervalsU + 5, out.intervalsU);
    std::copy(grid.intervalsV, grid.intervalsV + 5, out.intervalsV);
    // Phantoms beyond open boundaries (two passes: edges first, then the corners of the grid).
    std::array<Sparse, 16>& P = out.points;
    for (int a = -1; a <= 2; ++a)
        for (int b = -1; b <= 2; ++b) {
            Sparse& cell = P[(b + 1) * 4 + (a + 1)];
            cell.clear();
            const int vertex = grid.vertex[(b + 1) * 4 + (a + 1)];
            if (vertex >= 0) cell.push_back({vertex, 1.0});
        }
    auto at = [&](int a, int b) -> Sparse& { return P[(b + 1) * 4 + (a + 1)]; };
    auto reflect = [](const Sparse& p0, const Sparse& p1) {
        Sparse r;
        for (const auto& [v, w] : p0) r.push_back({v, 2 * w});
        for (const auto& [v, w] : p1) r.push_back({v, -w});
        compress(r);
        return r;
    };
    // A column (row) beyond the face is phantom when the line ends at the boundary there: both
    // its cells next to the face are missing. Columns first, then rows (whose corner cells then
    // reflect phantom column cells: bilinear extrapolation).
    auto missing = [&](int a, int b) { return at(a, b).empty(); };
    for (int a : {-1, 2}) {
        if (!missing(a, 0) || !missing(a, 1)) continue;
        const int in0 = a == -1 ? 0 : 1, in1 = a == -1 ? 1 : 0;
        for (int b = -1; b <= 2; ++b)
            if (missing(a, b) && !missing(in0, b) && !missing(in1, b)) at(a, b) = reflect(at(in0, b), at(in1, b));
    }
    for (int b : {-1, 2}) {
        if (!missing(0, b) || !missing(1, b)) continue;
        const int in0 = b == -1 ? 0 : 1, in1 = b == -1 ? 1 : 0;
        for (int a = -1; a <= 2; ++a)
            if (missing(a, b) && !missing(a, in0) && !missing(a, in1)) at(a, b) = reflect(at(a, in0), at(a, in1));
    }
    for (const Sparse& p : P)
        if (p.empty()) return false;
    return true;
}

// Weights of the 16 patch points for each quantity at (u, v) of the patch's face.
// Without `second`, the second-derivative weights are left 0.
std::array<std::array<double, 16>, kQuantities> patchWeights(const Patch& p, double u, double v,
                                                            bool second = true) {
    const CubicBasis bu = cubicBasis(p.intervalsU, u, second), bv = cubicBasis(p.intervalsV, v, second);
    std::array<std::array<double, 16>, kQuantities> w{};
    for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a) {
            const int i = b * 4 + a;
            w[kPos][i] = bu.value[a] * bv.value[b];
            w[kDu][i] = bu.d1[a] * bv.value[b];
            w[kDv][i] = bu.value[a] * bv.d1[b];
        }
    if (second)
        for (int b = 0; b < 4; ++b)
            for (int a = 0; a < 4; ++a) {
                const int i = b * 4 + a;
                w[kDuu][i] = bu.d2[a] * bv.value[b];
                w[kDuv][i] = bu.d1[a] * bv.d1[b];
                w[kDvv][i] = bu.value[a] * bv.d2[b];
            }
    return w;
}

// One limit stencil being assembled: the union of the sources of all quantities, scattered
// densely (no sorting; each source's weights side by side). Only the quantities asked for are
// accumulated: position, du, dv (3), or with the second derivatives (6).
struct RowAccumulator {
    std::vector<int> slot;     // per source: index into touched, or -1
    std::vector<int> touched;  // sources in first-touch order
    std::vector<double> acc;   // `quantities` per touched source
    int quantities = 3;
    RowAccumulator(int numSources, int quantities) : slot(numSources, -1), quantities(quantities) {}
    double* at(int v) {
        if (slot[v] < 0) {
            slot[v] = static_cast<int>(touched.size());
            touched.push_back(v);
            acc.insert(acc.end(), quantities, 0.0);
        }
        return &acc[static_cast<size_t>(slot[v]) * quantities];
    }
    void clear() {
        for (int v : touched) slot[v] = -1;
        touched.clear();
        acc.clear();
    }
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct LimitStencilFactory::Impl {
    Refiner refiner;
    int base = 0;  // level whose quads are the evaluation domain (1 after a NURSS step)
    std::vector<int> quadOfControl;        // control face -> location face, -1 for non-quads
    std::vector<int> locationBaseFace;     // location face -> face of level `base`
    std::vector<int> locationCornerOffset; // for NURSS: control quad's 4 children, else -1
    // Local stationary schemes around extraordinary n-gons, keyed by corner face at level K0.
    // The stationary local matrix of one EP neighbourhood and what follows from it alone; EPs
    // with identical matrices and patch structure (e.g. the 8 corners of a cube) share one.
    struct LocalMatrix {
        Eigen::MatrixXd A;              // G(K+1) = A G(K), stationary
        // A as a sparse matrix (each row is one subdivision stencil, about 8 of G entries): the
        // products that step a patch one depth down use it.
        Eigen::SparseMatrix<double, Eigen::RowMajor> sparseA;
        std::vector<std::array<int, 16>> picks;  // per (sector, child 1..3): indices into G
        std::vector<std::array<double, 5>> pickU, pickV;
        Eigen::MatrixXd projectorHalf;  // spectral projector of A on its 1/2-eigenspace
        Eigen::RowVectorXd leftOne;     // left eigenvector of 1, summing to 1 (the limit point)
        bool sameAs(const LocalMatrix& o) const {
            return picks == o.picks && pickU == o.pickU && pickV == o.pickV && A.rows() == o.A.rows() &&
                   A == o.A;
        }
    };
    struct EpScheme {
        int level = 0;                  // level K of the points G
        std::vector<int> points;        // G: vertices of level K
        std::shared_ptr<LocalMatrix> m;
        // Per source level: the distinct sources of G, and G's stencils as a dense G x S matrix.
        struct Sources {
            std::vector<int> vertices;
            Eigen::SparseMatrix<double, Eigen::RowMajor> fromG;  // G x S, row j = G point j's stencil
            // Per depth d (made from d - 1, one sparse product each): G(K + d) over the sources,
            // A^d fromG for positions, and (A - 1 l)^d fromG for derivatives, where the limit
            // point's part (which derivative weights, summing to 0, cancel) is removed at every
            // step: left in, its rounding would be amplified by the 2^d of the chain rule.
            using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
            std::vector<RowMajorMatrix> pos, der;
        };
        std::map<int, Sources> sources;
    };
    int k0 = -1;  // level of the corner faces handled by EpScheme
    std::map<int, int> schemeOfCornerFace;  // face at level k0 -> index into schemes
    std::map<int, int> sectorOfCornerFace;  // face at level k0 -> sector index
    std::vector<EpScheme> schemes;
    // Regular patches met so far, their 16 points already expanded to the source level: most
    // locations share a face with others. Key: source level, level, hybrid flag, face.
    struct CachedPatch {
        bool regular = false;
        Patch patch;  // points expanded to the source level
    };
    // Faces of level `base` whose 16 points are distinct vertices of that level (regular, away
    // from boundaries and EPs): over that level their stencils are the tensor basis itself, no
    // expansion or accumulation needed. Filled on first use; state 0 unknown, 1 direct, -1 not.
    struct DirectPatch {
        signed char state = 0;
        int vertex[16];
        double intervalsU[5], intervalsV[5];
    };
    std::vector<DirectPatch> directPatches;
    const DirectPatch& directPatch(int face) {
        if (directPatches.empty()) directPatches.resize(refiner.mesh(base).numFaces());
        DirectPatch& d = directPatches[face];
        if (d.state != 0) return d;
        PatchGrid grid;
        bool direct = gatherGrid(refiner.mesh(base), face, true, grid);
        for (int i = 0; i < 16 && direct; ++i) {
            direct = grid.vertex[i] >= 0;
            for (int j = 0; j < i && direct; ++j) direct = grid.vertex[j] != grid.vertex[i];
        }
        d.state = direct ? 1 : -1;
        if (direct) {
            std::copy(grid.vertex, grid.vertex + 16, d.vertex);
            std::copy(grid.intervalsU, grid.intervalsU + 5, d.intervalsU);
            std::copy(grid.intervalsV, grid.intervalsV + 5, d.intervalsV);
        }
        return d;
    }
    std::unordered_map<uint64_t, CachedPatch> patchCache;
    const CachedPatch& cachedPatch(int sourceLevel, int level, bool hybrid, int face) {
        const uint64_t key = (static_cast<uint64_t>(sourceLevel) << 56) |
                             (static_cast<uint64_t>(level) << 40) | (static_cast<uint64_t>(hybrid) << 36) |
                             static_cast<uint32_t>(face);
        auto it = patchCache.find(key);
        if (it != patchCache.end()) return it->second;
        CachedPatch c;
        const Mesh& m = hybrid ? refiner.hybridMesh() : refiner.mesh(level);
        const bool deepEnough = hybrid ? base >= sourceLevel : level >= sourceLevel;
        c.regular = deepEnough && gatherPatch(m, face, !hybrid && level <= base, c.patch);
        if (c.regular)
            for (Sparse& pt : c.patch.points) pt = expand(std::move(pt), level, hybrid, sourceLevel);
        return patchCache.emplace(key, std::move(c)).first->second;
    }

    // Local refinement: locations on the faces flagged in `delegated` (not regular at level 0)
    // are evaluated by `local`, a factory on the submesh around them, whose sources are mapped
    // back through `localControlVertex`.
    std::unique_ptr<LimitStencilFactory> local;
    std::vector<char> delegated;
    std::vector<int> localFace, localControlVertex;
    void setUpLocalRefinement(const RefineOptions& options);

    Impl(const Mesh& control, RefineOptions options, bool localRefinement) : refiner(control, options) {
        base = needsNurssStep(control) ? 1 : 0;
        // The hybrid step validates the input for the first level. Without local refinement the
        // first split is made (and validated) here too; with it, splits are made where a
        // location needs them, and the submesh factory validates the neighbourhoods of EPs
        // (regular faces are their B-spline patches: nothing to refuse there).
        if (localRefinement) refiner.refineHybrid();
        else refiner.refineTo(base + 1);
        const Mesh& m0 = refiner.mesh(0);
        quadOfControl.assign(m0.numFaces(), -1);
        if (base == 0) {
            for (int f = 0; f < m0.numFaces(); ++f) {
                quadOfControl[f] = f;
                locationBaseFace.push_back(f);
                locationCornerOffset.push_back(-1);
            }
        } else {
            const auto& off = refiner.childFaceOffsets(1);
            for (int f = 0; f < m0.numFaces(); ++f)
                if (m0.faceSize(f) == 4) {
                    quadOfControl[f] = static_cast<int>(locationBaseFace.size());
                    locationBaseFace.push_back(-1);
                    locationCornerOffset.push_back(off[f]);
                }
            for (int f = 0; f < m0.numFaces(); ++f)
                if (m0.faceSize(f) != 4)
                    for (int k = off[f]; k < off[f + 1]; ++k) {
                        locationBaseFace.push_back(k);
                        locationCornerOffset.push_back(-1);
                    }
        }
        if (localRefinement && base == 0) setUpLocalRefinement(options);
    }

    // Children of face f of the mesh one step above `level` (the hybrid mesh for level base+1).
    void children(int level, int f, int& first, int& count, int& kind) {
        const auto& off = refiner.childFaceOffsets(level);
        first = off[f];
        count = off[f + 1] - off[f];
        const Mesh& parent = level == base + 1 ? refiner.hybridMesh() : refiner.mesh(level - 1);
        kind = (count == 2 && parent.edgeInterval(parent.faceEdge(f, 0)) == 0.0) ? 1 : 0;
    }

    // Expands weights over vertices of `level` (or of the hybrid mesh when hybrid) down to
    // `target` through the per-level tables.
    Sparse expand(Sparse w, int level, bool hybrid, int target) {
        if (hybrid) {
            w = applyRows(refiner.hybridTable(), w);
            level = base;
        }
        for (int l = level; l > target; --l) w = applyRows(refiner.levelTable(l), w);
        return w;
    }

    // Dense scatter space for applyRows (no sorting): slot per source vertex, -1 if untouched.
    std::vector<int> scatterSlot;
    Sparse applyRows(const StencilTable<double>& t, const Sparse& w) {
        if (scatterSlot.size() < static_cast<size_t>(t.numSources)) scatterSlot.resize(t.numSources, -1);
        Sparse r;
        for (const auto& [row, c] : w)
            for (int k = 0; k < t.sizes[row]; ++k) {
                const int v = t.indices[t.offsets[row] + k];
                const double x = c * t.weights[t.offsets[row] + k];
                if (scatterSlot[v] < 0) {
                    scatterSlot[v] = static_cast<int>(r.size());
                    r.push_back({v, x});
                } else {
                    r[scatterSlot[v]].second += x;
                }
            }
        size_t out = 0;
        for (const auto& e : r) {
            scatterSlot[e.first] = -1;
            if (e.second != 0.0) r[out++] = e;
        }
        r.resize(out);
        return r;
    }

    bool buildSchemes(int K0);
    void evaluate(int locFace, double u, double v, int sourceLevel, RowAccumulator& row);
    void evaluateAtScheme(int face, double u, double v, Frame fr, int sourceLevel, RowAccumulator& row);
    EpScheme::Sources& sourcesOf(EpScheme& s, int sourceLevel);
    void scatterRows(const std::array<Eigen::RowVectorXd, kQuantities>& r, int sourceLevel, EpScheme& s,
                     RowAccumulator& row);
    const EpScheme::Sources& sourcesAtDepth(EpScheme& s, int sourceLevel, int depth);
    std::vector<double> sumScratch;  // evaluateAtScheme: one row per quantity over the sources
    void ensureSchemes(int sourceLevel);
};

namespace {
// Rows over G in the leaf frame -> the control frame (g = T g, H = T H T^T); first derivatives
// with frame f1, second with f2.
void rowsToControlFrame(const Frame& f1, const Frame& f2, std::array<Eigen::RowVectorXd, kQuantities>& r) {
    const Eigen::RowVectorXd du = r[kDu], dv = r[kDv];
    r[kDu] = f1.t[0] * du + f1.t[1] * dv;
    r[kDv] = f1.t[2] * du + f1.t[3] * dv;
    const double* t = f2.t;
    const Eigen::RowVectorXd duu = r[kDuu], duv = r[kDuv], dvv = r[kDvv];
    r[kDuu] = t[0] * t[0] * duu + 2 * t[0] * t[1] * duv + t[1] * t[1] * dvv;
    r[kDuv] = t[0] * t[2] * duu + (t[0] * t[3] + t[1] * t[2]) * duv + t[1] * t[3] * dvv;
    r[kDvv] = t[2] * t[2] * duu + 2 * t[2] * t[3] * duv + t[3] * t[3] * dvv;
}
}  // namespace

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

void LimitStencilFactory::Impl::setUpLocalRefinement(const RefineOptions& options) {
    // The submesh reaches this many vertex rings beyond the irregular faces, so that its cut
    // (with its own boundary rules) is far from them: the level-1 rules around an EP read
    // intervals two edges away, and each later level halves the distances. Two rings already
    // give bit-identical tables in tests/test_limit.cpp (LimitLocal; one ring does not, with
    // non-uniform intervals); the third is a margin.
    constexpr int kRings = 3;
    const Mesh& m = refiner.mesh(0);
    // Without an irregular vertex only tiny meshes (not a grid around some face) have faces to
    // delegate, and refining them whole costs nothing.
    bool irregular = false;
    for (int v = 0; v < m.numVertices() && !irregular; ++v) irregular = !isRegularVertex(m, v);
    if (!irregular) return;
    std::vector<char> seed(m.numFaces(), 0);
    bool any = false;
    for (int f = 0; f < m.numFaces(); ++f) {
        PatchGrid grid;
        bool regular = gatherGrid(m, f, true, grid);
        if (regular)
            for (int x : grid.vertex)
                if (x < 0) {  // at an open boundary: regular if the phantoms can be made
                    Patch p;
                    regular = gatherPatch(m, f, true, p);
                    break;
                }
        seed[f] = !regular;
        any |= !regular;
    }
    if (!any) return;
    std::optional<LocalSubmesh> sub = makeLocalSubmesh(m, seed, kRings, 0.5);
    if (!sub) return;  // irregular faces everywhere: refine the whole mesh
    // Per-EP blends name control vertices: give the submesh factory its own numbering (every EP
    // is inside the submesh).
    RefineOptions localOptions = options;
    if (!options.firstLevelBlends.empty()) {
        std::vector<int> localVertex(m.numVertices(), -1);
        for (size_t v = 0; v < sub->controlVertex.size(); ++v) localVertex[sub->controlVertex[v]] = static_cast<int>(v);
        std::vector<FirstLevelBlend> mapped;
        for (const FirstLevelBlend& b : options.firstLevelBlends)
            if (b.vertex >= 0 && b.vertex < m.numVertices() && localVertex[b.vertex] >= 0) {
                mapped.push_back(b);
                mapped.back().vertex = localVertex[b.vertex];
            }
        localOptions.firstLevelBlends = std::move(mapped);
    }
    try {
        local = std::make_unique<LimitStencilFactory>(sub->mesh, localOptions, false);
    } catch (const Error&) {
        // The rules refuse the submesh: if the whole mesh is refused as well this throws the
        // error for it here; otherwise the cut made the problem and the whole mesh is refined.
        refiner.refineTo(base + 1);
        return;
    }
    delegated = std::move(seed);
    localFace = std::move(sub->localFace);
    localControlVertex = std::move(sub->controlVertex);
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

void LimitStencilFactory::Impl::evaluate(int locFace, double u, double v, int sourceLevel,
                                         RowAccumulator& row) {
    Frame fr;
    int level = base, face = locationBaseFace[locFace];
    bool hybrid = false;
    if (face < 0) {  // control quad of a mesh that had a NURSS step: its 4 children at level 1
        const int k = childContaining(4, 0, u, v);
        intoChild(4, 0, k, u, v, fr);
        face = locationCornerOffset[locFace] + k;
    }
    for (int guard = 0; guard < 64; ++guard) {
        const CachedPatch& cp = cachedPatch(sourceLevel, level, hybrid, face);
        if (cp.regular) {
            // Leaf-frame weights per patch point, mapped to the control frame (g = T g_leaf,
            // H = T H_leaf T^T), then scattered onto the point's sources.
            const auto w = patchWeights(cp.patch, u, v, row.quantities > 3);
            const double* t = fr.t;
            for (int i = 0; i < 16; ++i) {
                const double du = w[kDu][i], dv = w[kDv][i];
                const double duu = w[kDuu][i], duv = w[kDuv][i], dvv = w[kDvv][i];
                const double c6[kQuantities] = {
                    w[kPos][i], t[0] * du + t[1] * dv, t[2] * du + t[3] * dv,
                    t[0] * t[0] * duu + 2 * t[0] * t[1] * duv + t[1] * t[1] * dvv,
                    t[0] * t[2] * duu + (t[0] * t[3] + t[1] * t[2]) * duv + t[1] * t[3] * dvv,
                    t[2] * t[2] * duu + 2 * t[2] * t[3] * duv + t[3] * t[3] * dvv};
                for (const auto& [vv, c] : cp.patch.points[i]) {
                    double* a = row.at(vv);
                    for (int k = 0; k < row.quantities; ++k) a[k] += c * c6[k];
                }
            }
            return;
        }
        if (!hybrid && level == base) {
            hybrid = true;  // same face index: control faces come first in the hybrid mesh
            continue;
        }
        const int childLevel = hybrid ? base + 1 : level + 1;
        if (k0 >= 0 && !hybrid && level == k0 && schemeOfCornerFace.count(face)) {
            evaluateAtScheme(face, u, v, fr, sourceLevel, row);
            return;
        }
        if (!hybrid && level >= k0 && k0 >= 0)
            throw Error("internal: face " + std::to_string(face) + " of level " + std::to_string(level) +
                        " is neither regular nor next to an extraordinary zero face");
        refiner.refineTo(childLevel);
        int first, count, kind;
        children(childLevel, face, first, count, kind);
        const int k = childContaining(count, kind, u, v);
        intoChild(count, kind, k, u, v, fr);
        face = first + k;
        level = childLevel;
        hybrid = false;
    }
    throw Error("internal: limit evaluation did not reach a regular patch");
}

LimitStencilFactory::LimitStencilFactory(const Mesh& control, RefineOptions options, bool localRefinement)
    : impl_(std::make_unique<Impl>(control, options, localRefinement)) {}

LimitStencilFactory::~LimitStencilFactory() = default;

int LimitStencilFactory::numFaces() const { return static_cast<int>(impl_->locationBaseFace.size()); }

const Refiner& LimitStencilFactory::refiner() const { return impl_->refiner; }

bool LimitStencilFactory::usesLocalRefinement() const { return impl_->local != nullptr; }

LimitStencilTable<double> LimitStencilFactory::create(const std::vector<LimitLocation>& locations,
                                                      const LimitOptions& options) {
    return createAs<double>(locations, options);
}

template <class Real>
LimitStencilTable<Real> LimitStencilFactory::createAs(const std::vector<LimitLocation>& locations,
                                                      const LimitOptions& options) {
    if (options.sourceLevel < 0 || options.sourceLevel > Refiner::kMaxLevel)
        throw Error("source level " + std::to_string(options.sourceLevel) + " out of range");
    for (size_t i = 0; i < locations.size(); ++i) {
        const LimitLocation& l = locations[i];
        if (l.face < 0 || l.face >= numFaces())
            throw Error("location " + std::to_string(i) + ": face " + std::to_string(l.face) +
                        " out of range (" + std::to_string(numFaces()) + " faces)");
        if (!(l.u >= 0.0 && l.u <= 1.0) || !(l.v >= 0.0 && l.v <= 1.0))
            throw Error("location " + std::to_string(i) + ": (u, v) = (" + std::to_string(l.u) + ", " +
                        std::to_string(l.v) + ") is not in [0, 1]^2");
    }
    // Before allocating: 16 sources per location (a regular patch; near EPs more), each with its
    // index and one weight per quantity. Row indices are int.
    if (locations.size() > static_cast<size_t>(INT32_MAX))
        throw Error(std::to_string(locations.size()) + " limit locations, more than 2^31-1 stencils");
    {
        const int64_t n = static_cast<int64_t>(locations.size());
        const int64_t bytes =
            tableBytes(n, 16 * n, static_cast<int>(sizeof(Real)), options.secondDerivatives ? 6 : 3);
        const int64_t budget = impl_->refiner.options().memoryBudgetBytes;
        if (bytes > budget)
            throw Error("limit stencils at " + std::to_string(n) + " locations need an estimated " +
                        formatBytes(bytes) + ", above the memory budget of " + formatBytes(budget) +
                        " (RefineOptions::memoryBudgetBytes, hnuss --memory-budget GIB)");
    }
    impl_->refiner.refineTo(options.sourceLevel);
    // Locations on irregular faces go to the submesh factory first (one call for all of them);
    // their rows are copied in order below with the sources mapped back.
    const bool useLocal = impl_->local && options.sourceLevel == 0;
    LimitStencilTable<double> delegatedRows;
    if (useLocal) {
        std::vector<LimitLocation> onSubmesh;
        for (const LimitLocation& l : locations)
            if (impl_->delegated[l.face]) onSubmesh.push_back({impl_->localFace[l.face], l.u, l.v});
        if (!onSubmesh.empty()) delegatedRows = impl_->local->create(onSubmesh, options);
    } else {
        impl_->ensureSchemes(options.sourceLevel);
    }
    size_t nextDelegated = 0;
    LimitStencilTable<Real> t;
    t.numSources = impl_->refiner.mesh(options.sourceLevel).numVertices();
    const bool second = options.secondDerivatives;
    RowAccumulator row(t.numSources, second ? kQuantities : 3);
    const int used = row.quantities;
    t.sizes.reserve(locations.size());
    t.offsets.reserve(locations.size());
    // At most 16 sources per location of a regular patch, and the delegated rows exactly:
    // reserving avoids growing ~0.5 GB of output by doubling for a million locations (perf:
    // copies and page faults were half the time).
    size_t delegatedCount = 0;
    if (useLocal)
        for (const LimitLocation& l : locations) delegatedCount += impl_->delegated[l.face];
    const size_t expected = (locations.size() - delegatedCount) * 16 + delegatedRows.indices.size();
    t.indices.reserve(expected);
    t.weights.reserve(expected);
    t.duWeights.reserve(expected);
    t.dvWeights.reserve(expected);
    if (second) {
        t.duuWeights.reserve(expected);
        t.duvWeights.reserve(expected);
        t.dvvWeights.reserve(expected);
    }
    const bool directPossible = options.sourceLevel == impl_->base;
    for (const LimitLocation& l : locations) {
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        int size = 0;
        if (useLocal && impl_->delegated[l.face]) {
            const LimitStencilTable<double>& d = delegatedRows;
            const size_t r = nextDelegated++;
            for (int64_t e = d.offsets[r]; e < d.offsets[r] + d.sizes[r]; ++e) {
                t.indices.push_back(impl_->localControlVertex[d.indices[e]]);
                t.weights.push_back(static_cast<Real>(d.weights[e]));
                t.duWeights.push_back(static_cast<Real>(d.duWeights[e]));
                t.dvWeights.push_back(static_cast<Real>(d.dvWeights[e]));
                if (second) {
                    t.duuWeights.push_back(static_cast<Real>(d.duuWeights[e]));
                    t.duvWeights.push_back(static_cast<Real>(d.duvWeights[e]));
                    t.dvvWeights.push_back(static_cast<Real>(d.dvvWeights[e]));
                }
            }
            t.sizes.push_back(d.sizes[r]);
            continue;
        }
        const int baseFace = impl_->locationBaseFace[l.face];
        if (directPossible && baseFace >= 0 && impl_->directPatch(baseFace).state > 0) {
            // The tensor-product basis of the 16 points is the stencil (basis functions that
            // vanish at knots are dropped, as below).
            const Impl::DirectPatch& p = impl_->directPatch(baseFace);
            const CubicBasis bu = cubicBasis(p.intervalsU, l.u, second),
                             bv = cubicBasis(p.intervalsV, l.v, second);
            for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a) {
                    const double w = bu.value[a] * bv.value[b], du = bu.d1[a] * bv.value[b],
                                 dv = bu.value[a] * bv.d1[b];
                    const double duu = second ? bu.d2[a] * bv.value[b] : 0.0,
                                 duv = second ? bu.d1[a] * bv.d1[b] : 0.0,
                                 dvv = second ? bu.value[a] * bv.d2[b] : 0.0;
                    if (w == 0.0 && du == 0.0 && dv == 0.0 && duu == 0.0 && duv == 0.0 && dvv == 0.0)
                        continue;
                    ++size;
                    t.indices.push_back(p.vertex[b * 4 + a]);
                    t.weights.push_back(static_cast<Real>(w));
                    t.duWeights.push_back(static_cast<Real>(du));
                    t.dvWeights.push_back(static_cast<Real>(dv));
                    if (second) {
                        t.duuWeights.push_back(static_cast<Real>(duu));
                        t.duvWeights.push_back(static_cast<Real>(duv));
                        t.dvvWeights.push_back(static_cast<Real>(dvv));
                    }
                }
            t.sizes.push_back(size);
            continue;
        }
        impl_->evaluate(l.face, l.u, l.v, options.sourceLevel, row);
        for (size_t i = 0; i < row.touched.size(); ++i) {
            const double* w = &row.acc[i * used];
            bool any = false;  // basis functions vanish at knots: drop sources with no weight
            for (int k = 0; k < used; ++k) any |= w[k] != 0.0;
            if (!any) continue;
            ++size;
            t.indices.push_back(row.touched[i]);
            t.weights.push_back(static_cast<Real>(w[kPos]));
            t.duWeights.push_back(static_cast<Real>(w[kDu]));
            t.dvWeights.push_back(static_cast<Real>(w[kDv]));
            if (second) {
                t.duuWeights.push_back(static_cast<Real>(w[kDuu]));
                t.duvWeights.push_back(static_cast<Real>(w[kDuv]));
                t.dvvWeights.push_back(static_cast<Real>(w[kDvv]));
            }
        }
        t.sizes.push_back(size);
        row.clear();
    }
    return t;
}
template LimitStencilTable<float> LimitStencilFactory::createAs<float>(const std::vector<LimitLocation>&,
                                                                      const LimitOptions&);
template LimitStencilTable<double> LimitStencilFactory::createAs<double>(const std::vector<LimitLocation>&,
                                                                        const LimitOptions&);

LimitStencilTable<double> LimitStencilFactory::createForVertices(int level, const LimitOptions& options) {
    impl_->refiner.refineTo(std::max(level, 1));
    const Refiner& r = impl_->refiner;
    const Mesh& m = r.mesh(level);
    const int base = impl_->base;
    std::vector<LimitLocation> locations(m.numVertices());
    static const double cornerUV[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    // Parent faces per level, for walking a face up to the evaluation domain.
    auto parentsOf = [&](int l) {
        const auto& off = r.childFaceOffsets(l);
        std::vector<int> parent(off.back());
        for (int f = 0; f + 1 < static_cast<int>(off.size()); ++f)
            for (int k = off[f]; k < off[f + 1]; ++k) parent[k] = f;
        return parent;
    };
    std::vector<std::vector<int>> parent(level + 1);
    for (int l = base + 1; l <= level; ++l) parent[l] = parentsOf(l);
    const Mesh& base0 = r.mesh(0);
    const std::vector<int> parentOfLevel1 = base == 1 ? parentsOf(1) : std::vector<int>();
    std::vector<int> locationOfBaseFace(base == 1 ? r.mesh(1).numFaces() : 0, -1);
    for (int i = 0; i < numFaces(); ++i)
        if (impl_->locationBaseFace[i] >= 0 && base == 1) locationOfBaseFace[impl_->locationBaseFace[i]] = i;
    for (int vtx = 0; vtx < m.numVertices(); ++vtx) {
        bool found = false;
        if (level < base) {  // control vertex of a mesh with non-quad faces
            for (int s = 0; s < m.vertexFaceCount(vtx) && !found; ++s) {
                const int f = m.vertexFace(vtx, s);
                int corner = 0;
                while (m.faceVertex(f, corner) != vtx) ++corner;
                if (m.faceSize(f) == 4) {
                    locations[vtx] = {impl_->quadOfControl[f], cornerUV[corner][0], cornerUV[corner][1]};
                } else {  // child `corner` of the NURSS split has this vertex at its (0, 0)
                    locations[vtx] = {locationOfBaseFace[r.childFaceOffsets(1)[f] + corner], 0.0, 0.0};
                }
                found = true;
            }
            continue;
        }
        for (int s = 0; s < m.vertexFaceCount(vtx) && !found; ++s) {
            int f = m.vertexFace(vtx, s);
            if (m.faceSize(f) != 4) continue;
            int corner = 0;
            while (m.faceVertex(f, corner) != vtx) ++corner;
            double u = cornerUV[corner][0], v = cornerUV[corner][1];
            int l = level;
            bool ok = true;
            while (l > base) {
                const int p = parent[l][f];
                const Mesh& pm = l == base + 1 ? r.hybridMesh() : r.mesh(l - 1);
                const auto& off = r.childFaceOffsets(l);
                const int count = off[p + 1] - off[p];
                const int kind = (count == 2 && pm.edgeInterval(pm.faceEdge(p, 0)) == 0.0) ? 1 : 0;
                outOfChild(count, kind, f - off[p], u, v);
                f = p;
                --l;
                if (l == base && f >= r.mesh(base).numFaces()) ok = false;  // strip or zero face
                if (!ok) break;
            }
            if (!ok) continue;
            // f is now a face of level `base`.
            int loc = -1;
            if (base == 0) {
                loc = f;
            } else {
                const int cp = parentOfLevel1[f];
                if (base0.faceSize(cp) == 4) {
                    outOfChild(4, 0, f - r.childFaceOffsets(1)[cp], u, v);
                    loc = impl_->quadOfControl[cp];
                } else {
                    loc = locationOfBaseFace[f];
                }
            }
            locations[vtx] = {loc, std::clamp(u, 0.0, 1.0), std::clamp(v, 0.0, 1.0)};
            found = true;
        }
        if (!found) throw Error("vertex " + std::to_string(vtx) + " of level " + std::to_string(level) +
                                " lies on no face of the evaluation domain");
    }
    return create(locations, options);
}

}  // namespace hnuss::far
