#pragma once
// Non-uniform cubic B-spline basis of the four control points around one knot interval, in the
// knot-interval form used everywhere in hnuss: intervals[0..4] are (beyond P0, P0-P1, P1-P2 = the
// segment, P2-P3, beyond P3). Values and derivatives with respect to the segment-local parameter
// s in [0, 1] (so they carry the segment's interval: d/ds = d * d/dt).
#include <utility>

namespace hnuss::far {

struct CubicBasis {
    double value[4];
    double d1[4];
    double d2[4];
};

// Cox–de Boor (Piegl & Tiller, The NURBS Book, A2.2) on the local knots t1..t6 = 0, e0, e0+e1,
// .., with the segment [t3, t4]; derivatives from the lower-degree functions of the same table
// (their Eq 2.9: N'_{i,p} = p (N_{i,p-1} / (t_{i+p} - t_i) - N_{i+1,p-1} / (t_{i+p+1} - t_{i+1}))),
// whose denominators all contain the segment, so they are positive. Without `second` the
// second derivatives are left 0. A zero-length segment is the double knot t3 = t4: the curve
// there is the blossom b(t3, t3, t3) = (e3 P1 + e1 P2) / (e1 + e3), and its s-derivatives vanish
// (the segment has no extent).
inline CubicBasis cubicBasis(const double intervals[5], double s, bool second = true) {
    CubicBasis b{};
    const double d = intervals[2];
    if (!(d > 0.0)) {
        const double l = intervals[1], r = intervals[3];
        const double wl = l + r > 0 ? r / (l + r) : 0.5;
        b.value[1] = wl;
        b.value[2] = 1.0 - wl;
        return b;
    }
    const int p = 3;
    // left[j] = x - t_{4-j}, right[j] = t_{3+j} - x for x = t3 + s d, as sums of non-negative
    // intervals: differences of absolute knots lost an interval below the rounding of its
    // neighbours' knots (1 next to 1e16: a zero denominator, non-finite weights; found by
    // fuzz_pipeline).
    const double sl = s * d, sr = (1.0 - s) * d;
    double left[4] = {0.0, sl, sl + intervals[1], sl + intervals[1] + intervals[0]};
    double right[4] = {0.0, sr, sr + intervals[3], sr + intervals[3] + intervals[4]};
    // ndu[r][j] (r <= j): N_{3-j+r, j}(x); ndu[j][r] (r < j): t_{r+4} - t_{4-j+r}.
    double ndu[4][4];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= p; ++j) {
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];
            const double temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    // q[r] = N_{r+1,2} / (t_{r+4} - t_{r+1}): N'_{r,3} = 3 (q[r-1] - q[r]), q[-1] = q[3] = 0.
    double q[3];
    for (int r = 0; r < 3; ++r) q[r] = ndu[r][2] / ndu[3][r];
    for (int r = 0; r < 4; ++r) {
        b.value[r] = ndu[r][3];
        b.d1[r] = 3.0 * d * ((r > 0 ? q[r - 1] : 0.0) - (r < 3 ? q[r] : 0.0));
    }
    if (second) {
        // h[m] = N_{m+2,1} / (t_{m+4} - t_{m+2}): N'_{i,2} = 2 (h[i-2] - h[i-1]) for i = 1..3
        // (h[-1] = h[2] = 0); g[r] = N'_{r+1,2} / (t_{r+4} - t_{r+1}): N''_{r,3} = 3 (g[r-1] - g[r]).
        const double h[2] = {ndu[0][1] / ndu[2][0], ndu[1][1] / ndu[2][1]};
        const double dN2[3] = {-2.0 * h[0], 2.0 * (h[0] - h[1]), 2.0 * h[1]};
        double g[3];
        for (int r = 0; r < 3; ++r) g[r] = dN2[r] / ndu[3][r];
        for (int r = 0; r < 4; ++r)
            b.d2[r] = 3.0 * d * d * ((r > 0 ? g[r - 1] : 0.0) - (r < 3 ? g[r] : 0.0));
    }
    return b;
}

}  // namespace hnuss::far
