#pragma once
// First-level (hybrid) rules for the n points P^{0,0}_i that replace a valence-n EP V: Section 3's
// here, Section 4.2's in section42_rule.h, selected by RefineOptions::firstLevelRule.
// Index convention (docs/math.md §2): spoke V-E_i carries d_i, a_i lies beyond E_i on the same line,
// face i is (V, E_i, F_i, E_{i+1}); P^{0,0}_i sits in face i. Indices mod n.
#include <string>
#include <vector>

#include "../first_level_fallback.h"
#include "../refine_options.h"

namespace hnuss::far {


// Row-major n x (2n+1) weights of P^{0,0}_0..n-1 over [V, E_0..E_{n-1}, F_0..F_{n-1}].
using EpCornerWeights = std::vector<double>;

// Section 3: P^{0,0}_i = p q F_i + (1-p) q E_i + p (1-q) E_{i+1} + (1-p)(1-q) V with
// p_i = d_{i-1} / (d_{i-1} + d_{i+1} + a_{i+1}), q_i = d_{i+2} / (d_{i+2} + d_i + a_i); at n = 4 this
// is double-knot insertion (docs/math.md §2). Requires every d_i > 0.
EpCornerWeights section3EpCornerWeights(const std::vector<double>& d, const std::vector<double>& a);

// The rule selected by `rule` (α matters to Section42, whose step 3 uses the zero-face limit).
// Section42 at n = 4 is the Section 3 rule (double-knot insertion) by design; where Section42
// does not apply at an EP (section42Applicable) the Section 3 weights are returned and *fallback,
// when given, says why; it is cleared otherwise.
EpCornerWeights epCornerWeights(FirstLevelRule rule, AlphaVariant alpha, const std::vector<double>& d,
                                const std::vector<double>& a, std::string* fallback = nullptr);

// weight * rule + (1 - weight) * other, entry by entry (both n x (2n+1)). Affine combinations of
// affine rules: the rows still sum to 1.
EpCornerWeights blendEpCornerWeights(const EpCornerWeights& rule, const EpCornerWeights& other,
                                     double weight);

}  // namespace hnuss::far
