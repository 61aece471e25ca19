#pragma once
// The 1D cubic knot-insertion rules in knot-interval form (docs/math.md §1; Section 2, Eqs 1-3 are their
// tensor products). Every HNUSS rule outside an extraordinary n-gon is a tensor product of these.
// Zero intervals are multiple knots: the formulas below stay valid with zeros and only divide by
// zero for a knot of multiplicity 4 (a C^-1 curve), which callers reject.
#include <array>

namespace hnuss::far {

// Midpoint insertion in interval d of the edge P_L-P_R; dL lies beyond P_L, dR beyond P_R.
// E = ((d + 2 dR) P_L + (d + 2 dL) P_R) / (2 (dL + d + dR)).
inline std::array<double, 2> edgePointWeights(double dL, double d, double dR) {
    const double den = 2.0 * (dL + d + dR);
    return {(d + 2.0 * dR) / den, (d + 2.0 * dL) / den};
}
inline bool edgePointDefined(double dL, double d, double dR) { return dL + d + dR > 0.0; }

// New vertex point of P on the line ..P_L -dL- P -dR- P_R.. (dLL beyond P_L, dRR beyond P_R):
// V = (dR E_L + dL E_R) / (2 (dL + dR)) + P / 2 with E_L, E_R the edge points of P_L-P and P-P_R.
// dL = dR = 0 (a triple knot at P): P lies on the curve and stays (blossom b(s,s,s) is unchanged).
// Returns weights on (P_L, P, P_R).
inline std::array<double, 3> vertexPointWeights(double dLL, double dL, double dR, double dRR) {
    if (dL + dR == 0.0) return {0.0, 1.0, 0.0};
    const auto eL = edgePointWeights(dLL, dL, dR);  // on (P_L, P)
    const auto eR = edgePointWeights(dL, dR, dRR);  // on (P, P_R)
    const double s = 1.0 / (2.0 * (dL + dR));
    return {dR * s * eL[0], dR * s * eL[1] + dL * s * eR[0] + 0.5, dL * s * eR[1]};
}
inline bool vertexPointDefined(double dLL, double dL, double dR, double dRR) {
    return dL + dR == 0.0 || (edgePointDefined(dLL, dL, dR) && edgePointDefined(dL, dR, dRR));
}

// Inserting a zero interval at X (the first, topological level of Section 3): the copy X+ on the
// side of neighbour Y+ moves towards it. bPlus = |X Y+|, cPlus lies beyond Y+, bMinus = |X Y-|:
// X+ = (bMinus Y+ + (bPlus + cPlus) X) / (bMinus + bPlus + cPlus). Returns the weight of Y+.
// With bMinus -> d_{i-1}, bPlus -> d_{i+1}, cPlus -> a_{i+1} this is the p_i of Section 3.
inline double zeroInsertionWeight(double bMinus, double bPlus, double cPlus) {
    return bMinus / (bMinus + bPlus + cPlus);
}
inline bool zeroInsertionDefined(double bMinus, double bPlus, double cPlus) {
    return bMinus + bPlus + cPlus > 0.0;
}

}  // namespace hnuss::far
