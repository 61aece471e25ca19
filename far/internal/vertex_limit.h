#pragma once
// The limit of a cubic B-spline at a control point, in knot-interval form (docs/scheme.md
// "Knot intervals": P_i is the blossom b(t_{i+1}, t_{i+2}, t_{i+3})). On the line
// ..P_L -dL- P -dR- P_R.. with dLL beyond P_L and dRR beyond P_R, P = b(t0, t1, t2) with
// t1 - t0 = dL, t2 - t1 = dR, and its limit is the curve at t1:
//   A = b(t0, t1, t1) = P_L + (dLL + dL) / (dLL + dL + dR) (P - P_L)
//   B = b(t1, t1, t2) = P + dL / (dL + dR + dRR) (P_R - P)
//   limit point  b(t1, t1, t1) = A + dL / (dL + dR) (B - A)
//   limit tangent (B - A) * 3 / (dL + dR)   (the derivative in the knot parameter)
// Weights on (P_L, P, P_R); dL and dR must be positive. At a regular vertex of a quad grid the
// limit and its tangents are tensor products of these (fold_guard.cpp).
#include <array>

namespace hnuss::far {

inline std::array<double, 3> limitPointWeights(double dLL, double dL, double dR, double dRR) {
    const double a = (dLL + dL) / (dLL + dL + dR), b = dL / (dL + dR + dRR), s = dL / (dL + dR);
    // A = (1 - a) P_L + a P, B = (1 - b) P + b P_R.
    return {(1 - s) * (1 - a), (1 - s) * a + s * (1 - b), s * b};
}

inline std::array<double, 3> limitTangentWeights(double dLL, double dL, double dR, double dRR) {
    const double a = (dLL + dL) / (dLL + dL + dR), b = dL / (dL + dR + dRR), k = 3 / (dL + dR);
    return {k * (a - 1), k * (1 - b - a), k * b};
}

}  // namespace hnuss::far
