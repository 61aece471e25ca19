#pragma once
// Memory estimates for refinement and stencil tables, computed from element counts before anything
// is allocated, so that a request far beyond the machine (level 12 of a large mesh) is refused with
// a message instead of dying in the allocator or the OOM killer. Counts are 64-bit throughout:
// the projections of deep levels pass 2^31 long before the byte counts are of interest, and the
// 32-bit limits of the data structures (int vertex, face and corner indices) are checked here too.
//
// The counts of a split are those of split_step.h: both read the face classes of split_classes.h
// (and the split step checks that it made what splitCounts projects). An edge with a nonzero
// interval gets an edge point, a quad with four nonzero edges splits in 4, one with two (opposite) nonzero edges in 2,
// a zero face (zero quad, extraordinary n-gon) stays; those classes reproduce themselves at the
// next level, so deep levels are projected exactly from the current one. The NURSS step splits
// every face with n corners into n quads and halves every edge. The hybrid step, whose counts
// depend on the virtual lines, is not projected: Refiner estimates again once it exists (it is
// the size of the control mesh, a few times over). The byte model counts the arrays the Refiner
// keeps per level (face lists, the half-edge Mesh, the stencil table, origins) with their element
// sizes; stencil sizes per row are those of the tensor knot-insertion rules (vertex points 9
// sources, edge points 6, face points 4) plus, for each face with n != 4 corners, about 4 n^2
// entries for its n corners' rules. tests/test_resource_limits.cpp compares the estimate with
// what is then held (1.1-1.3x on the bundled meshes; the estimate also counts build temporaries).
#include <cstdint>
#include <string>

namespace hnuss::far {

class Mesh;

struct LevelCounts {
    int64_t vertices = 0;
    int64_t edges = 0;
    int64_t faces = 0;
    int64_t corners = 0;          // sum of face sizes (half-edges)
    int64_t zeroEdges = 0;        // edges with interval 0 (never split)
    int64_t facesSplitIn2 = 0;    // quads with exactly one pair of zero edges
    int64_t zeroFaces = 0;        // faces whose edges are all zero (kept whole)
    int64_t zeroFaceCorners = 0;  // their corners
    int64_t nonQuadSquares = 0;   // sum of n^2 over faces with n != 4 corners
};

LevelCounts countsOf(const Mesh& mesh);

// Counts of the next level: after a split (split_step.h) or after the NURSS step (nurss_step.h).
// Saturate at INT64_MAX / 4 instead of overflowing, so projections of absurd requests stay
// comparable with any limit.
LevelCounts splitCounts(const LevelCounts& parent);
LevelCounts nurssCounts(const LevelCounts& parent);

// Bytes of the half-edge Mesh of these counts (Mesh::fromFaceList, including its build
// temporaries), of the face list refinement produces, and the stencil entries of the split (or
// NURSS step) that makes the next level from a parent with these counts.
int64_t meshBytes(const LevelCounts& c);
int64_t faceListBytes(const LevelCounts& c);
int64_t splitTableEntries(const LevelCounts& parent);
int64_t nurssTableEntries(const LevelCounts& parent);
// Bytes of a StencilTable<Real> with this many rows and entries (sizes, 64-bit offsets, indices,
// weights), with `weightArrays` weight arrays parallel to the indices (1, or 3 / 6 for limit
// tables with first / second derivatives). Saturating.
int64_t tableBytes(int64_t rows, int64_t entries, int realSize, int weightArrays = 1);

struct RefinementEstimate {
    int fromLevel = 0;          // level of `counts` passed in
    int toLevel = 0;
    LevelCounts finest;         // counts of toLevel
    int64_t bytes = 0;          // everything the refinement allocates from fromLevel on
    // The first 32-bit limit a level up to toLevel would exceed ("vertices", "faces", "edges",
    // "face corners and vertex slots"), empty if none; the level at which it happens.
    std::string overflow;
    int overflowLevel = 0;
    int64_t overflowCount = 0;  // that count (an upper bound) at overflowLevel
};

// Refinement from a mesh with `counts` at level `fromLevel` to `toLevel`: `toLevel - fromLevel`
// steps (the first one the NURSS step if `nurssFirst`, the others splits), keeping every level's
// table and mesh as Refiner does; the finest level's mesh is counted as built (the CLI builds it).
RefinementEstimate estimateRefinement(const LevelCounts& counts, int fromLevel, int toLevel,
                                      bool nurssFirst = false);

// "12.3 GiB", "512 MiB", "1.5 KiB": for messages.
std::string formatBytes(int64_t bytes);

}  // namespace hnuss::far
