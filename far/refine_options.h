#pragma once
// Scheme options shared by the API and every CLI command.

namespace hnuss::far {

// Rule for the EP points P^{0,0} of the first level. Section42 (default): the points are placed in
// the tangent plane of the eigen-polyhedron scheme so that the limit at the EP is its limit point
// (section42_rule.h); where that rule cannot be applied an EP falls back to Section3, and the
// Refiner lists it (Refiner::firstLevelFallbacks). Section3: p_i, q_i of Section 3.
enum class FirstLevelRule { Section42, Section3 };

// alpha_j of the zero-face rule (Section 3, after Eq 4). Corrected: d_j d_{j+1} in the numerator,
// which reproduces bicubic NURBS at n = 4 (math.md §3); Printed: d_{j-1} d_{j+2} as printed.
enum class AlphaVariant { Corrected, Printed };

struct RefineOptions {
    FirstLevelRule firstLevelRule = FirstLevelRule::Section42;
    AlphaVariant alpha = AlphaVariant::Corrected;
    // A level with more vertices than this is refused before it is allocated (about 230 bytes
    // per vertex of tables and topology were measured on a 256x256 grid at level 3).
    long long maxVertices = 50'000'000;
};

}  // namespace hnuss::far
