#pragma once
// The first-level rule of Section 4.2 for the points P^{0,0}_i that replace a valence-n EP V:
// P^{0,0}_i are placed in the tangent plane of the eigen-polyhedron scheme (M(d, a) once, then
// N(d, d); eigen_polyhedron_scheme.h) so that the HNUSS limit at the EP is that scheme's limit
// point. Weights are row-major n x (2n+1) over the 1-ring [V, E_0..E_{n-1}, F_0..F_{n-1}] in the
// index convention of docs/math.md §2 (the same interface as first_level_rule.h).
//
// Reading of the garbled parts of Section 4.2 (docs/math.md §6):
// 1. C = L0 · M(d, a) · P, L0 the left eigenvector of eigenvalue 1 of N(d, d) summing to 1. The
//    printed "L0 M^T P" does not sum to 1 (M acts first, as in P_level1 = M P).
// 2. N̂_{ij} = N_{i+1,j+1} - N_{0,j+1} (i, j < 2n) maps the differences P̂ = [E - V, F - V] of one
//    level to those of the next; λ is a double eigenvalue of it (its dominant one in most cases,
//    see section42Applicable). Q = U Λ̂ U^{-1} is the oblique spectral projector onto that
//    eigenspace (computed as R (L R)^{-1} L from its right and left eigenvectors; the right ones are the eigen-polyhedron itself, the left ones give the
//    limit tangents). Q is applied after the first NURSS step, to M̂ P̂ with
//    M̂_{ij} = M_{i+1,j+1} - M_{0,j+1}: the printed order "M̂ Q P̂" projects the level-0 points,
//    to which N's eigenvectors do not apply, and does not land in the tangent plane (9° off, median,
//    docs/math.md §6); Q M̂ P̂ does, for any row scaling. The row scale is
//    c_i = 2 d_i^- / (2 d_i^- + d_i) (the printed "2d_i^-/2d_i^-+d_i" with its lost parentheses;
//    2/3 for uniform intervals, which maps the NURSS face point (V + E_i + F_i + E_{i+1}) / 4 of a
//    planar regular grid onto the double-knot point (4V + 2E_i + 2E_{i+1} + F_i) / 9), and
//    c_{n+i} = (c_i + c_{i+1}) / 2 for the face rows, the only rows used:
//    V̄_i = c_{n+i} [Q M̂ P̂]_{n+i}, a vector in the tangent plane.
// 3. P^{0,0}_i = V̄_i + C - C' with C' = l · V̄, l the left eigenvector of eigenvalue 1 of the
//    zero-face matrix Q_n (Eq 17) for the same intervals and α, i.e. the P^{0,0} block of the
//    dominant left eigenvector of the stationary S_n (Appendix; docs/math.md §5). The P^{0,0} block of
//    every later level depends on that of the previous level only, through Q_n (intervals
//    halve, Q_n is scale invariant), so the HNUSS limit at the EP is l · P^{0,0} = C exactly.
//    (Eq 4's C is not that limit for n >= 5 with non-uniform intervals.)
// The rule is applied at EPs only: it drops the twist term, so it is not the tensor rule at
// n = 4, and valence-4 vertices keep double-knot insertion (section3EpCornerWeights), which keeps
// NURBS reproduction.
#include <string>
#include <vector>

#include "first_level_rule.h"
#include "../refine_options.h"

namespace hnuss::far {

// Whether the Section 4.2 rule applies at a valence-n EP with spoke intervals d and intervals a
// beyond the spokes; if not, *why (when given) says why. It does not apply when
// - n == 4 (not an EP: the tensor rule is used by design), n < 3, or the sizes differ;
// - some d_i is not positive or some a_i is negative (0/0 in the rules; Theorem 1 needs d_i > 0);
// - Eq 9 or Eq 13 has no real root for N(d, d);
// - the eigen-polyhedron scheme has no limit point (an eigenvalue of N̂ of modulus >= 1: some
//   interval patterns are unstable, e.g. n = 5, d = (10, 1, 10, 1, 1) has spectral radius 1.42), or
//   λ is not a semisimple eigenvalue of N̂ of multiplicity 2 (Q does not exist).
//   λ need not be dominant: where an eigenvalue λ < |μ| < 1 exists (e.g. n = 6,
//   d = (10, 1, 10, 1, 1, 1), |μ| = 0.71) that scheme has a limit point but no tangent plane of its
//   own at the EP, and the λ-plane (the plane of the eigen-polyhedron, the tangent plane it was
//   built to have) is used. HNUSS is G1 there either way: S_n does not depend on the first level.
// - the zero-face matrix Q_n has no unique limit (eigenvalue 1 not simple; Lemma 1 excludes it
//   for positive intervals).
bool section42Applicable(const std::vector<double>& d, const std::vector<double>& a, AlphaVariant alpha,
                         std::string* why = nullptr);

// The Section 4.2 weights; returns false (weights untouched, *why set) where not applicable.
bool section42EpCornerWeights(const std::vector<double>& d, const std::vector<double>& a,
                              AlphaVariant alpha, EpCornerWeights& weights, std::string* why = nullptr);

// Weights over the 1-ring of the limit point C of the eigen-polyhedron scheme (step 1), the HNUSS
// limit at the EP under the Section 4.2 rule. Returns false (*why set) where not applicable.
bool eigenPolyhedronLimitWeights(const std::vector<double>& d, const std::vector<double>& a,
                                 std::vector<double>& weights, std::string* why = nullptr);

}  // namespace hnuss::far
