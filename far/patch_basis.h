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

// Cox–de Boor with derivatives (Piegl & Tiller, The NURBS Book, A2.3) on the local knots
// t1..t6 = 0, e0, e0+e1, .., with the segment [t3, t4]. A zero-length segment is the double
// knot t3 = t4: the curve there is the blossom b(t3, t3, t3) = (e3 P1 + e1 P2) / (e1 + e3), and
// its s-derivatives vanish (the segment has no extent).
inline CubicBasis cubicBasis(const double intervals[5], double s) {
    CubicBasis b{};
    const double d = intervals[2];
    if (!(d > 0.0)) {
        const double l = intervals[1], r = intervals[3];
        const double wl = l + r > 0 ? r / (l + r) : 0.5;
        b.value[1] = wl;
        b.value[2] = 1.0 - wl;
        return b;
    }
    double U[8];
    U[0] = 0.0;  // unused: the recursion below reads U[1..6]
    U[1] = 0.0;
    for (int k = 0; k < 5; ++k) U[k + 2] = U[k + 1] + intervals[k];
    U[7] = U[6];
    const int p = 3, span = 3;
    const double x = U[3] + s * d;
    double ndu[4][4], left[4], right[4];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= p; ++j) {
        left[j] = x - U[span + 1 - j];
        right[j] = U[span + j] - x;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
            const double temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    double ders[3][4];
    for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
    for (int r = 0; r <= p; ++r) {
        double a[2][4] = {{1.0, 0, 0, 0}, {0, 0, 0, 0}};
        int s1 = 0, s2 = 1;
        for (int k = 1; k <= 2; ++k) {
            double dk = 0.0;
            const int rk = r - k, pk = p - k;
            if (r >= k) {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                dk = a[s2][0] * ndu[rk][pk];
            }
            const int j1 = rk >= -1 ? 1 : -rk;
            const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (int j = j1; j <= j2; ++j) {
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
                dk += a[s2][j] * ndu[rk + j][pk];
            }
            if (r <= pk) {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                dk += a[s2][k] * ndu[r][pk];
            }
            ders[k][r] = dk;
            std::swap(s1, s2);
        }
    }
    for (int j = 0; j < 4; ++j) {
        b.value[j] = ders[0][j];
        b.d1[j] = ders[1][j] * 3.0 * d;
        b.d2[j] = ders[2][j] * 6.0 * d * d;
    }
    return b;
}

}  // namespace hnuss::far
