#pragma once
// A guard against folds that the first-level rule makes at an EP (docs/shape.md, "The fold guard").
//
// The Section 4.2 rule places an EP's n new points in the tangent plane of the eigen-polyhedron
// scheme, as a linear function of the 1-ring that assumes the n sectors around the EP are spread
// like the eigen-polyhedron (at angles 2 pi i / n). Where the real sectors are very uneven (a fan
// of thin and wide faces, common in modelled and tessellated meshes) a point can land outside its
// sector and the surface folds around the EP, where the Section 3 rule (each point a convex
// combination of its own face's corners) and Catmull–Clark do not. No rule that is linear in the
// points can see sector angles, so the check is geometric: it needs the control points of the
// pose the tables are built for (the rest pose of an animation).
//
// Check (docs/shape.md): the level-2 control net around each EP, made with the selected rule, is
// compared face by face with its control face: a level-2 face whose normal (the cross product of
// its diagonals) points against the Newell normal of the control face it lies in is folded.
// Remedy, per EP: blend the EP's points towards Section 3's, weight w of the selected rule and
// 1 - w of Section 3 (FirstLevelBlend), with the largest w of 3/4, 1/2, 1/4, 0 whose 1-ring has no
// folded face. An EP whose 1-ring folds as much with Section 3 is left alone: the fold is in the
// control points, not in the rule. The limit point and the G1 continuity at the EP are those of
// HNUSS either way (the later levels do not depend on the first-level rule).
#include <string>
#include <vector>

#include "mesh.h"
#include "refine_options.h"

namespace hnuss::far {

struct FoldGuardResult {
    // EPs whose rule is blended towards Section 3, for RefineOptions::firstLevelBlends.
    std::vector<FirstLevelBlend> blends;
    // EPs whose 1-ring folds at level 2 with both rules (a fold of the control points).
    std::vector<int> foldsWithEitherRule;
    // Folds of the level-2 net around all EPs (faces, and limit normals at their regular
    // corners, against the control faces), before and after the blends.
    int foldedBefore = 0, foldedAfter = 0;
    // The level whose vertices the EPs above are (1 after a NURSS step, else 0).
    int hybridBaseLevel = 0;
    // Why nothing was checked (the EPs' neighbourhood cannot be refined to level 2), else empty.
    std::string skipped;
};

// `points`: stride values per control vertex, (x, y, z) or homogeneous (w x, w y, w z, w) with
// stride 4. Vertices of the result are those of the level the hybrid step is applied to (the NURSS
// level of a mesh with non-quad faces). Only the Section 4.2 rule is guarded: with
// options.firstLevelRule == Section3 the result is empty. Throws Error where the hybrid step would
// (the same message); where only the check's level 2 fails, returns no blends and says why in
// `skipped`.
FoldGuardResult guardFirstLevel(const Mesh& control, const std::vector<double>& points, int stride,
                                const RefineOptions& options);

}  // namespace hnuss::far
