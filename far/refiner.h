#pragma once
// HNUSS refinement driver. Level 0 is the control mesh. Level 1 is the paper's first (hybrid) level
// -- every EP becomes a zero-interval n-gon, every virtual edge a zero-width strip -- followed by
// the first split; level k >= 2 is one more split of level k-1 (Section 3, Fig. 4). A mesh without
// EPs is unchanged by the hybrid step, so its level k is k rounds of midpoint knot insertion.
// A control mesh with non-quad faces first gets one NURSS step (nurss_step.h) as level 1; the
// hybrid step then applies to level 1 and is followed by the split that makes level 2. Corner
// and crease tags act in the NURSS step as in a split; level 1 carries what is left.
//
// Every rule produces weights only; refined points are those weights applied to the previous
// level, so the per-level stencil tables are the refinement (one place for every rule).
#include <memory>
#include <string>
#include <vector>

#include "child_origin.h"
#include "first_level_fallback.h"
#include "mesh.h"
#include "refine_options.h"
#include "stencil_table.h"

namespace hnuss::far {

struct SplitResult;  // internal/split_step.h

// Not thread-safe, not even its const calls (levels' meshes and composed tables are built on
// first use): refine and build tables on one thread; the tables can then be shared read-only.
class Refiner {
public:
    // Each level has about 4x the vertices of the previous one; 12 levels of even one quad is
    // 16 million faces, so deeper requests are almost surely mistakes.
    static constexpr int kMaxLevel = 12;

    explicit Refiner(Mesh control, RefineOptions options = {});

    // Refines until `level` exists (throws Error on a configuration the rules cannot handle).
    // Before each step the memory of the whole remaining request is estimated from the current
    // level's counts (memory_estimate.h): above RefineOptions::memoryBudgetBytes, or with a level
    // beyond 32-bit indices, it throws Error naming the estimate, the budget and the level before
    // allocating. A vertex of valence, or a face with more corners, above
    // RefineOptions::maxValence is refused (naming it) before the first step.
    void refineTo(int level);
    // The checks refineTo(level) makes before its first step (levels, valence, the memory and
    // index estimate of the whole request), without refining beyond the hybrid step: for callers
    // that then refine one level at a time, so that a request that cannot finish is refused at once.
    void checkRefinementTo(int level);
    // The hybrid step alone (after the NURSS step if the mesh needs one), without the first
    // split: validates what the first level needs and gives hybridMesh().
    void refineHybrid();
    int maxLevel() const { return static_cast<int>(levels_.size()) - 1; }

    // Built on first use (the finest level's half-edge structure is not needed for its tables).
    const Mesh& mesh(int level) const;
    // Children of face f of level-1's mesh (the hybrid mesh for level hybridBaseLevel()+1) in
    // level's faces: [childFaceOffsets(level)[f], childFaceOffsets(level)[f+1]), in the order of
    // split_step.h / nurss_step.h.
    const std::vector<int>& childFaceOffsets(int level) const;
    // Stencils of level `level` (>= 1) from level-1.
    const StencilTable<double>& levelTable(int level) const;
    // Vertices of level `level` from the control vertices (product of the per-level tables).
    // Each product is estimated first (estimateComposedEntries) and refused above the memory
    // budget, counting what the Refiner holds.
    StencilTable<double> factorizedTable(int level) const;
    // Origins of level `level`'s vertices in level-1's mesh; for level hybridBaseLevel()+1 the
    // parent is the hybrid mesh (hybridMesh()), whose vertices are wedges of hybridParents().
    const std::vector<ChildOrigin>& origins(int level) const;

    // The paper's first level alone (the hybrid dual mesh) and its stencils from the control mesh.
    const Mesh& hybridMesh() const;
    const StencilTable<double>& hybridTable() const;
    // For each hybrid-mesh vertex: the vertex of level hybridBaseLevel() it is a wedge of.
    const std::vector<int>& hybridParents() const;
    // Vertex sharpness of corner tags (internal/corner_rule.h) at `level` and in the hybrid mesh:
    // one value per vertex, or empty when no vertex is sharp there.
    const std::vector<double>& vertexSharpness(int level) const;
    const std::vector<double>& hybridVertexSharpness() const;
    // Edge sharpness of crease tags (internal/crease_rule.h), per edge of that level's mesh, or empty.
    const std::vector<double>& edgeSharpness(int level) const;
    const std::vector<double>& hybridEdgeSharpness() const;
    // Corners of one face whose boundary curve runs on through them (internal/smooth_corner.h):
    // those edge-only smooths, and the one-face sides of infinitely sharp creases that turn
    // (internal/crease_slit.h). Per vertex, or empty when there is none.
    const std::vector<char>& smoothCorners(int level) const;
    const std::vector<char>& hybridSmoothCorners() const;
    // The level the hybrid step is applied to: 0, or 1 after a NURSS pre-step (known before it is).
    int hybridBaseLevel() const { return hybridBaseLevel_; }
    // EPs at which the selected first-level rule could not be applied (RefineOptions::
    // firstLevelRule = Section42 only) and the Section 3 rule was used, with the reason; vertices
    // of level hybridBaseLevel(). Empty before level 1 exists.
    const std::vector<FirstLevelFallback>& firstLevelFallbacks() const { return firstLevelFallbacks_; }

    const RefineOptions& options() const { return options_; }

    // Bytes held now: every level's mesh or face list, tables and origins, and the hybrid level.
    int64_t memoryBytes() const;

private:
    struct Level {
        mutable std::unique_ptr<Mesh> mesh;  // built from `faces` on first use
        mutable FaceList faces;
        // For the first split: made on first use from the split's own table and the hybrid
        // table (a limit factory that refines only submeshes never needs it).
        mutable StencilTable<double> fromPrevious;
        mutable bool composeWithHybrid = false;
        std::vector<ChildOrigin> origins;
        std::vector<int> childFaceOffsets;  // in the parent mesh's faces (hybrid for the first split)
        std::vector<double> sharpness;      // per vertex, empty without sharp vertices
        std::vector<double> edgeSharpness;  // per edge, empty without sharp edges
        std::vector<char> smoothCorners;    // per vertex, empty without smooth corners
        // Per edge, with RefineOptions::linearBoundaryCurves: on the control mesh's boundary (the
        // boundaries that slitting infinite creases adds are not; internal/linear_boundary.h).
        std::vector<char> linearEdges;
    };
    static Level makeLevel(SplitResult&& s);
    Level nurssLevel();             // level 1 of a mesh with non-quad faces, tags applied
    std::string nurssNumbering() const;  // how level 1's vertices are numbered, for messages
    void makeHybrid();              // the hybrid level from level hybridBaseLevel_
    void checkRefinable();
    void checkEstimate(const Mesh& parent, int parentLevel, int level, bool nurss) const;
    bool refinableChecked_ = false;
    RefineOptions options_;
    std::vector<Level> levels_;
    std::unique_ptr<Level> hybrid_;
    std::vector<int> hybridParents_;
    std::vector<FirstLevelFallback> firstLevelFallbacks_;
    int hybridBaseLevel_ = 0;
};


// Convenience: refined positions (stride doubles per vertex) at `level`. Rational control points
// (Remark 2): pass homogeneous (w x, w y, w z, w) with stride 4 and project afterwards.
std::vector<double> refinePoints(const Refiner& refiner, int level, const std::vector<double>& points,
                                 int stride);

}  // namespace hnuss::far
