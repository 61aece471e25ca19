#pragma once
// The split step's view of one level (split_step.h), made once per level: how each face splits,
// which rule each vertex and edge follows, the zero-face rule's weights and the interval beyond
// each end of each edge. The rules (split_rules.h) are looked up by these classes, and the memory
// estimate (memory_estimate.h) counts the same face classes, so the two cannot drift apart.
#include <cstddef>
#include <vector>

#include "../mesh.h"
#include "../refine_options.h"

namespace hnuss::far {

// How a face splits (Section 3, Fig. 4), or why it cannot.
enum class FaceClass : unsigned char {
    SplitIn4,             // four nonzero edges: four children around a face point
    SplitIn2Even,         // edges 0 and 2 nonzero, 1 and 3 zero: two children
    SplitIn2Odd,          // edges 1 and 3 nonzero, 0 and 2 zero: two children
    Zero,                 // every edge zero (zero quad, extraordinary n-gon): kept whole
    NonQuadWithInterval,  // refused: only zero faces may be non-quads
    UnequalOpposite,      // refused: opposite edges of a quad have different intervals
};

// From the face's intervals alone (no error: the split step refuses the last two classes, the
// memory estimate counts them as 4-splits, an upper bound).
FaceClass classifyFace(const Mesh& m, int f);

// The rule a vertex point follows (split_rules.h has one function per class).
enum class VertexClass : unsigned char {
    ZeroFaceCorner,  // corner of an extraordinary zero n-gon: the zero-face rule (docs/math.md §3)
    BoundaryCorner,  // boundary valence 2: stays put (mirrored phantoms in both directions)
    BoundaryCurve,   // boundary valence 3: knot insertion along the boundary curve
    Interior,        // interior valence 4: tensor product of two knot insertions (Eq 3)
    SmoothCorner,    // boundary valence 2 in edge-only: knot insertion along the boundary curve
};
constexpr int kVertexClasses = 5;

// The rule an edge point follows; Unsplit edges (interval 0) get none.
enum class EdgeClass : unsigned char { Unsplit, Boundary, Interior };

struct SplitLevel {
    const Mesh& mesh;
    const RefineOptions& options;
    std::vector<FaceClass> faces;
    std::vector<VertexClass> vertices;
    std::vector<EdgeClass> edges;
    std::vector<int> ngonOf, cornerIndex;          // ZeroFaceCorner: its n-gon and corner index
    std::vector<std::vector<double>> ngonWeights;  // per n-gon: zeroFaceCornerWeights, n x n
    // Interval beyond each end of each edge (Mesh::intervalBeyond), looked up once per level:
    // the rules ask ~20 times per new vertex.
    std::vector<double> beyondEnd;
    std::vector<char> smoothCorner;  // per vertex: a corner edge-only smooths (smooth_corner.h)

    // The interval past vertex w along edge e's line (w an end of e).
    double beyond(int w, int e) const {
        return beyondEnd[2 * static_cast<size_t>(e) + (mesh.heVertex(mesh.edgeHalfEdge(e)) == w ? 0 : 1)];
    }
    // The same along the boundary curve (e a boundary edge): through a smooth corner the curve
    // goes on along the corner's other edge; the surface's lines across it end there (mirror).
    double curveBeyond(int w, int e) const {
        if (smoothCorner.empty() || !smoothCorner[w]) return beyond(w, e);
        const int first = mesh.vertexEdge(w, 0);
        return mesh.edgeInterval(first == e ? mesh.vertexEdge(w, 1) : first);
    }
};

// A zero face whose corners follow a zero-face rule: an extraordinary n-gon inside (n != 4), or
// the k-gon of a boundary EP (docs/math.md §8; a zero quad for k = 4, told from the zero quads of
// crossing lines and of zero intervals by its one boundary edge between corners of three faces).
bool isExtraordinaryZeroFace(const Mesh& m, int f);
// The k-gon of a boundary EP.
bool isBoundaryNgon(const Mesh& m, int f);

// Classifies every face, vertex and edge of `m` (whose vertices have `sharpness`, empty: none);
// throws Error naming the first face or vertex the split cannot handle.
// `smoothCorners` (Refiner::smoothCorners) replaces edge-only's corners taken from `options`
// where given.
SplitLevel classifyForSplit(const Mesh& m, const RefineOptions& options,
                            const std::vector<double>& sharpness = {},
                            const std::vector<char>* smoothCorners = nullptr);

}  // namespace hnuss::far
