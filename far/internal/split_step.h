#pragma once
// One subsequent level of HNUSS (Section 3, Fig. 4) on a mesh whose interior vertices all have
// valence 4 (the hybrid mesh and its refinements): a quad with four nonzero edges splits into 4,
// one with two opposite nonzero edges into 2, a zero face (zero quad or extraordinary n-gon) stays.
// New points: every old vertex gets a vertex point, every nonzero edge an edge point, every 4-split
// quad a face point. All of them are tensor products of the 1D knot-insertion rules (Eqs 1-3 with
// zero intervals; the paper's P̄^{1,1}, P̄^{1,0}, P̄^{0,1} are exactly these), except the corners of
// an extraordinary n-gon (n != 4), which follow the zero-face rule (zero_face_rule.h).
#include <vector>

#include "../child_origin.h"
#include "../mesh.h"
#include "../refine_options.h"
#include "../stencil_table.h"

namespace hnuss::far {


struct SplitResult {
    FaceList faces;                    // the refined mesh (Mesh::fromFaceList builds it)
    StencilTable<double> table;        // new vertices from the parent's vertices
    std::vector<ChildOrigin> origins;  // one per new vertex: vertex points, edge points, face points
    std::vector<int> childFaceOffsets; // children of parent face f: [offsets[f], offsets[f+1])
};

// `sharpness`: the parent's vertex sharpness (empty: none); only whether a one-face corner is
// infinitely sharp matters here (smooth_corner.h), the corner rule does the rest.
// `smoothCorners`: the parent's (Refiner::smoothCorners), or empty to take edge-only's from `options`.
SplitResult splitStep(const Mesh& parent, const RefineOptions& options, const std::vector<double>& sharpness = {},
                      const std::vector<char>& smoothCorners = {});

}  // namespace hnuss::far
