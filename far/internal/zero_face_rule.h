#pragma once
// Rule for the corners P^{0,0}_j of an extraordinary zero n-gon at every level after the first
// (Section 3, the P̄^{0,0} equation with Eq 4; the Appendix's Q_n, Eq 17):
//   P̄_j = (C + P_j)/2 + α_j (-n P_j + Σ_i (1 + 2 cos(2π(j-i)/n)) P_i),  C = Σ_i β_i P_i (Eq 4).
// d_j is the interval of spoke j; P_j lies between spokes j and j+1 (docs/math.md §2).
#include <vector>

#include "../refine_options.h"

namespace hnuss::far {

// β_i of Eq (4): C = Σ_i (d_{i-1}+d_{i+3})(d_i P_{i+1} + d_{i+2} P_i) / Σ_j (d_j+d_{j+2})(d_{j-1}+d_{j+3}).
std::vector<double> zeroFaceBeta(const std::vector<double>& d);

// α_j. Corrected (default): d_j d_{j+1} / (n (d_{j-1}+d_{j+1})(d_j+d_{j+2})), which reproduces
// bicubic NURBS at n = 4; Printed: d_{j-1} d_{j+2} in the numerator as in the paper (docs/math.md §3).
std::vector<double> zeroFaceAlpha(const std::vector<double>& d, AlphaVariant variant);

// Row-major n x n weights of P̄^{0,0}_j over P^{0,0}_0..n-1 (Q_n of Eq 17). Requires d_j > 0.
std::vector<double> zeroFaceCornerWeights(const std::vector<double>& d, AlphaVariant variant);

// The zero k-gon of a boundary EP with k faces (docs/math.md §8): corners Z_0 .. Z_{k-1} in order,
// Z_0 and Z_{k-1} on the boundary, joined by the k-gon's boundary edge; d0 and dk are the
// intervals of the boundary edges leaving Z_0 and Z_{k-1} outwards. Row-major k x k weights of
// the new corners over the old: Z_0 and Z_{k-1} by the 1D rule of a double knot (§1), so the
// boundary curve is knot insertion; the others keep C_b (the boundary limit point) and scale the
// tangent plane {a, b} by 1/2 and what is left by 1/4, with a along the boundary and b fitted to
// designed positions at angles π i / (k-1). Eigenvalues 1, 1/2, 1/2, 1/4 (k-3 times).
// Requires k >= 3 and d0, dk > 0.
std::vector<double> boundaryZeroFaceCornerWeights(int k, double d0, double dk);

// l with l · P^{0,0} the limit point of the n-gon: the left eigenvector of eigenvalue 1 of Q_n,
// summing to 1 (the P^{0,0} block of the dominant left eigenvector of the Appendix's S_n, which is
// block triangular; docs/math.md §5). It is not Eq 4's β for n >= 5 and non-uniform intervals. Returns
// false (l untouched) if eigenvalue 1 is not simple. Requires d_j > 0.
bool zeroFaceLimitWeights(const std::vector<double>& d, AlphaVariant variant, std::vector<double>& l);

}  // namespace hnuss::far
