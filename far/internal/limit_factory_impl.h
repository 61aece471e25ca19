// The limit factory's state (LimitStencilFactory::Impl): the refiner, the evaluation domain,
// the local stationary schemes around extraordinary points and the caches of regular patches.
// Its methods are in limit_factory_impl.cpp (domain, patches, local refinement, descent) and
// limit_ep_schemes.cpp (the eigen-analysis at EPs). Internal to far.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

#include "../limit_stencil_factory.h"
#include "face_descent.h"
#include "limit_rows.h"
#include "regular_patch.h"

namespace hnuss::far {

struct LimitStencilFactory::Impl {
    Refiner refiner;
    int base = 0;  // level whose quads are the evaluation domain (1 after a NURSS step)
    std::vector<int> quadOfControl;        // control face -> location face, -1 for non-quads
    std::vector<int> locationBaseFace;     // location face -> face of level `base`
    std::vector<int> locationCornerOffset; // for NURSS: control quad's 4 children, else -1
    std::vector<int> locationControlFace;  // location face -> control face
    std::vector<char> controlHoles;        // per control face: not part of the limit (limit_holes.h)
    bool maskHoles = true;                 // create() refuses locations on holes
    std::vector<char> zeroArea;            // per control face of a reloaded level (else empty): never a location
    // Local stationary schemes around extraordinary n-gons, keyed by corner face at level K0.
    // The stationary local matrix of one EP neighbourhood and what follows from it alone; EPs
    // with identical matrices and patch structure (e.g. the 8 corners of a cube) share one.
    struct LocalMatrix {
        Eigen::MatrixXd A;              // G(K+1) = A G(K), stationary
        // A as a sparse matrix (each row is one subdivision stencil, about 8 of G entries): the
        // products that step a patch one depth down use it.
        Eigen::SparseMatrix<double, Eigen::RowMajor> sparseA;
        // Per (sector, leaf): each of the 16 patch points as a combination of G's points (one
        // point, or a mirrored phantom 2 P_0 - P_1 next to the boundary). Leaves are the corner
        // face's children 1..3 (pickDepth 1), or their 4 children each at a boundary EP
        // (pickDepth 2): within two rings of a boundary k-gon the knot structure is no tensor
        // product, so the patches there are taken one level further out (docs/math.md §8).
        std::vector<std::array<limit::Sparse, 16>> picks;
        int pickDepth = 1;
        std::vector<std::array<double, 5>> pickU, pickV;
        int halfDimension = 2;          // of the 1/2-eigenspace: 2 at EPs (Lemma 1), 1 at smooth corners
        bool cone = false;              // an infinitely sharp corner: no derivatives at the point
        Eigen::MatrixXd projectorHalf;  // spectral projector of A on its 1/2-eigenspace
        // Makes projectorHalf; false if that eigenspace's dimension is not halfDimension.
        bool makeProjectorHalf();
        Eigen::RowVectorXd leftOne;     // left eigenvector of 1, summing to 1 (the limit point)
        bool sameAs(const LocalMatrix& o) const {
            return pickDepth == o.pickDepth && picks == o.picks && pickU == o.pickU && pickV == o.pickV && A.rows() == o.A.rows() &&
                   A == o.A;
        }
    };
    struct EpScheme {
        int level = 0;                  // level K of the points G
        std::vector<int> points;        // G: vertices of level K
        std::shared_ptr<LocalMatrix> m;
        // An EP held by a corner tag of 10: its zero polygon's corners stay at the vertex at every
        // level (docs/math.md §10), so the surface has a corner there and no second derivatives.
        bool pinned = false;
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
    bool hasSmoothCorners = false;    // edge-only corners of one face (smooth_corner.h), at any level
    bool hasInfiniteCorners = false;  // infinitely sharp corners at regular vertices (corner_rule.h)
    int k0 = -1;  // level of the corner faces handled by EpScheme
    std::map<int, int> schemeOfCornerFace;  // face at level k0 -> index into schemes
    std::map<int, int> sectorOfCornerFace;  // face at level k0 -> sector index
    std::vector<EpScheme> schemes;
    // Regular patches met so far, their 16 points already expanded to the source level: most
    // locations share a face with others. Key: source level, level, hybrid flag, face.
    struct CachedPatch {
        bool regular = false;
        limit::Patch patch;  // points expanded to the source level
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
    const DirectPatch& directPatch(int face);
    std::unordered_map<uint64_t, CachedPatch> patchCache;
    const CachedPatch& cachedPatch(int sourceLevel, int level, bool hybrid, int face);

    // Local refinement: locations on the faces flagged in `delegated` (not regular at level 0)
    // are evaluated by `local`, a factory on the submesh around them, whose sources are mapped
    // back through `localControlVertex`.
    std::unique_ptr<LimitStencilFactory> local;
    std::vector<char> delegated;
    std::vector<int> localFace, localControlVertex;
    void setUpLocalRefinement(const RefineOptions& options);

    Impl(const Mesh& control, RefineOptions options, bool localRefinement);

    // Children of face f of the mesh one step above `level` (the hybrid mesh for level base+1).
    void children(int level, int f, int& first, int& count, int& kind);

    // Expands weights over vertices of `level` (or of the hybrid mesh when hybrid) down to
    // `target` through the per-level tables.
    limit::Sparse expand(limit::Sparse w, int level, bool hybrid, int target);

    // Dense scatter space for applyRows (no sorting): slot per source vertex, -1 if untouched.
    std::vector<int> scatterSlot;
    limit::Sparse applyRows(const StencilTable<double>& t, const limit::Sparse& w);

    bool buildSchemes(int K0);
    void evaluate(int locFace, double u, double v, int sourceLevel, limit::RowAccumulator& row);
    void evaluateAtScheme(int face, double u, double v, limit::Frame fr, int sourceLevel, limit::RowAccumulator& row);
    EpScheme::Sources& sourcesOf(EpScheme& s, int sourceLevel);
    void scatterRows(const std::array<Eigen::RowVectorXd, limit::kQuantities>& r, int sourceLevel, EpScheme& s,
                     limit::RowAccumulator& row);
    const EpScheme::Sources& sourcesAtDepth(EpScheme& s, int sourceLevel, int depth);
    std::vector<double> sumScratch;  // evaluateAtScheme: one row per quantity over the sources
    void ensureSchemes(int sourceLevel);
};

}  // namespace hnuss::far
