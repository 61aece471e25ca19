#pragma once
// First-level (hybrid) rule for the n points P^{0,0}_i that replace a valence-n EP V (Section 3).
// Index convention (math.md §2): spoke V-E_i carries d_i, a_i lies beyond E_i on the same line,
// face i is (V, E_i, F_i, E_{i+1}); P^{0,0}_i sits in face i. Indices mod n.
#include <vector>

#include "refine_options.h"

namespace hnuss::far {

// Row-major n x (2n+1) weights of P^{0,0}_0..n-1 over [V, E_0..E_{n-1}, F_0..F_{n-1}].
using EpCornerWeights = std::vector<double>;

// Section 3: P^{0,0}_i = p q F_i + (1-p) q E_i + p (1-q) E_{i+1} + (1-p)(1-q) V with
// p_i = d_{i-1} / (d_{i-1} + d_{i+1} + a_{i+1}), q_i = d_{i+2} / (d_{i+2} + d_i + a_i); at n = 4 this
// is double-knot insertion (math.md §2). Requires every d_i > 0.
EpCornerWeights section3EpCornerWeights(const std::vector<double>& d, const std::vector<double>& a);

// The rule selected by `rule`.
EpCornerWeights epCornerWeights(FirstLevelRule rule, const std::vector<double>& d,
                                const std::vector<double>& a);

}  // namespace hnuss::far
