#pragma once
// Independent reference for the NURBS-reproduction tests: cubic B-spline midpoint knot insertion
// written from the B-spline definitions only (it includes nothing from far/).
//
// Method: blossoming (polar forms), evaluated with de Boor's algorithm -- not Boehm's algorithm.
// A cubic B-spline curve is stored in "knot-interval" form: N control points X_0..X_{N-1} and N+2
// knots K_0..K_{N+1} with
//     X_j = b(K_j, K_{j+1}, K_{j+2})           (b = blossom of the spline),
// so the polygon edge X_{j-1} X_j carries the knot interval K_{j+1} - K_j, K_1 - K_0 is the
// interval "beyond" X_0 and K_{N+1} - K_N the one beyond X_{N-1}. (This is the convention
// t_{i+2} - t_{i+1} = d_i with P_i = b(t_{i+1}, t_{i+2}, t_{i+3}), shifted by one index.) The curve is
// defined on [K_2, K_{N-1}]; its polynomial piece on [K_l, K_{l+1}] (2 <= l <= N-2) is controlled by
// X_{l-2}..X_{l+1}.
//
// Refinement by k rounds of midpoint insertion = splitting every nonzero knot interval into 2^k
// equal parts (zero intervals, i.e. multiple knots, stay). By the dual-functional property of the
// B-spline basis, the refined control point X'_J is the blossom b(K'_J, K'_{J+1}, K'_{J+2}) of the
// polynomial piece on any nonzero-length knot interval inside the support [K'_{J-1}, K'_{J+3}] of
// its basis function. Zero intervals (double and triple knots) need no special case.
//
// Closed (periodic) polygons are unwrapped with extra wrapped points on both sides; open ones get
// the phantom end points P_{-1} = 2 P_0 - P_1, P_m = 2 P_{m-1} - P_{m-2} with mirrored intervals
// (the phantom edge carries the first edge's interval, the interval beyond the phantom the second
// edge's; same at the other end). Tensor grids are refined in u, then in v.
//
// Interval indexing used by the polygon / grid routines below: intervals[e] is the interval of the
// edge from point e to point e+1 (for a closed polygon, intervals[m-1] is the edge P_{m-1} P_0).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace bspline_ref {

struct Curve {
    int dim = 3;
    std::vector<double> knots;   // N + 2 knots (non-decreasing)
    std::vector<double> points;  // N * dim
    std::vector<char> valid;     // one per point; 0 where a refined point could not be determined
    int numPoints() const { return static_cast<int>(points.size()) / dim; }
};

// Blossom b(u1, u2, u3) of the polynomial piece of `c` on [K_l, K_{l+1}] (2 <= l <= N-2), by the
// de Boor algorithm with three different arguments. out: dim doubles.
inline void blossom(const Curve& c, int l, double u1, double u2, double u3, double* out) {
    const int N = c.numPoints();
    if (l < 2 || l > N - 2) throw std::logic_error("blossom: interval outside the curve's domain");
    const int i = l - 2;  // piece controlled by X_i..X_{i+3}, knots K_i..K_{i+5}
    const std::vector<double>& K = c.knots;
    const int D = c.dim;
    if (!(K[l + 1] > K[l])) throw std::logic_error("blossom: zero-length piece");
    for (int r = 0; r < 4; ++r)
        if (!c.valid.empty() && !c.valid[i + r]) throw std::logic_error("blossom: invalid point");
    // Level 1: b(K_{i+r}, K_{i+r+1}, u1) from X_{i+r-1} = b(K_{i+r-1}, K_{i+r}, K_{i+r+1}) and
    // X_{i+r} = b(K_{i+r}, K_{i+r+1}, K_{i+r+2}), affine in the free argument. r = 1..3.
    std::vector<double> a1(3 * static_cast<size_t>(D)), a2(2 * static_cast<size_t>(D));
    for (int r = 1; r <= 3; ++r) {
        const double lo = K[i + r - 1], hi = K[i + r + 2];
        const double wl = (hi - u1) / (hi - lo), wr = (u1 - lo) / (hi - lo);
        for (int d = 0; d < D; ++d)
            a1[(r - 1) * D + d] = wl * c.points[(i + r - 1) * D + d] + wr * c.points[(i + r) * D + d];
    }
    // Level 2: b(K_{i+r}, u1, u2) from b(K_{i+r-1}, K_{i+r}, u1) and b(K_{i+r}, K_{i+r+1}, u1).
    for (int r = 2; r <= 3; ++r) {
        const double lo = K[i + r - 1], hi = K[i + r + 1];
        const double wl = (hi - u2) / (hi - lo), wr = (u2 - lo) / (hi - lo);
        for (int d = 0; d < D; ++d)
            a2[(r - 2) * D + d] = wl * a1[(r - 2) * D + d] + wr * a1[(r - 1) * D + d];
    }
    // Level 3: b(u1, u2, u3) from b(K_{i+2}, u1, u2) and b(K_{i+3}, u1, u2).
    {
        const double lo = K[i + 2], hi = K[i + 3];
        const double wl = (hi - u3) / (hi - lo), wr = (u3 - lo) / (hi - lo);
        for (int d = 0; d < D; ++d) out[d] = wl * a2[d] + wr * a2[D + d];
    }
}

// Point of the curve at parameter t in [K_2, K_{N-1}) by the Cox-de Boor recursion (independent of
// blossom(); used to check the refinement). Points whose basis function vanishes at t are skipped,
// so invalid (undetermined) points far from t do no harm.
inline std::vector<double> evaluate(const Curve& c, double t) {
    const int N = c.numPoints();
    const int D = c.dim;
    // Standard knot vector u_0..u_{N+3}: u_{q+1} = K_q, plus one arbitrary knot at each end.
    std::vector<double> u(static_cast<size_t>(N) + 4);
    u[0] = c.knots.front() - 1.0;
    for (int q = 0; q < N + 2; ++q) u[q + 1] = c.knots[q];
    u[N + 3] = c.knots.back() + 1.0;
    const int nb = N + 3;  // degree-0 basis functions
    std::vector<double> B(static_cast<size_t>(nb), 0.0);
    for (int q = 0; q < nb; ++q) B[q] = (u[q] <= t && t < u[q + 1]) ? 1.0 : 0.0;
    for (int p = 1; p <= 3; ++p)
        for (int q = 0; q + p < nb; ++q) {
            double v = 0.0;
            if (u[q + p] > u[q]) v += (t - u[q]) / (u[q + p] - u[q]) * B[q];
            if (u[q + p + 1] > u[q + 1]) v += (u[q + p + 1] - t) / (u[q + p + 1] - u[q + 1]) * B[q + 1];
            B[q] = v;
        }
    std::vector<double> out(static_cast<size_t>(D), 0.0);
    for (int j = 0; j < N; ++j) {
        if (B[j] == 0.0) continue;
        if (!c.valid.empty() && !c.valid[j]) throw std::logic_error("evaluate: invalid point used");
        for (int d = 0; d < D; ++d) out[d] += B[j] * c.points[j * D + d];
    }
    return out;
}

// k rounds of midpoint insertion. knotMap (optional) receives, for each old knot index, its index
// in the refined knot vector. Refined points whose basis support meets no piece of the old domain
// are marked invalid (they lie beyond the ends; never needed for the domain).
inline Curve refineMidpoints(const Curve& c, int levels, std::vector<int>* knotMap = nullptr) {
    const int N = c.numPoints();
    const int parts = 1 << levels;
    const std::vector<double>& K = c.knots;
    Curve r;
    r.dim = c.dim;
    std::vector<int> map(K.size());
    std::vector<int> oldInterval;  // for each new knot q: old interval l with K_l <= K'_q < K_{l+1}
    for (size_t l = 0; l < K.size(); ++l) {
        map[l] = static_cast<int>(r.knots.size());
        r.knots.push_back(K[l]);
        oldInterval.push_back(static_cast<int>(l));
        if (l + 1 < K.size() && K[l + 1] > K[l]) {
            const double h = K[l + 1] - K[l];
            for (int s = 1; s < parts; ++s) {
                r.knots.push_back(K[l] + h * s / parts);
                oldInterval.push_back(static_cast<int>(l));
            }
        }
    }
    const int NN = static_cast<int>(r.knots.size()) - 2;
    r.points.assign(static_cast<size_t>(NN) * c.dim, 0.0);
    r.valid.assign(static_cast<size_t>(NN), 0);
    for (int J = 0; J < NN; ++J) {
        // Nonzero new intervals [K'_q, K'_{q+1}] in the support, q = J-1..J+2, middle ones first.
        const int order[4] = {J, J + 1, J - 1, J + 2};
        for (int q : order) {
            if (q < 0 || q + 1 >= static_cast<int>(r.knots.size())) continue;
            if (!(r.knots[q + 1] > r.knots[q])) continue;
            const int l = oldInterval[q];
            if (l < 2 || l > N - 2) continue;
            bool ok = true;
            for (int s = 0; s < 4; ++s)
                if (!c.valid.empty() && !c.valid[l - 2 + s]) ok = false;
            if (!ok) continue;
            blossom(c, l, r.knots[J], r.knots[J + 1], r.knots[J + 2], &r.points[J * c.dim]);
            r.valid[J] = 1;
            break;
        }
    }
    if (knotMap) *knotMap = map;
    return r;
}

// Open polygon P_0..P_{m-1} (m >= 3) extended by the phantom end points. X_1..X_m are P_0..P_{m-1}.
inline Curve extendOpen(const std::vector<double>& pts, int m, int dim,
                        const std::vector<double>& intervals) {
    if (m < 3 || static_cast<int>(intervals.size()) != m - 1)
        throw std::invalid_argument("extendOpen: need m >= 3 points and m-1 intervals");
    Curve c;
    c.dim = dim;
    const int N = m + 2;
    c.points.resize(static_cast<size_t>(N) * dim);
    for (int d = 0; d < dim; ++d) {
        c.points[d] = 2.0 * pts[d] - pts[dim + d];
        c.points[(N - 1) * dim + d] = 2.0 * pts[(m - 1) * dim + d] - pts[(m - 2) * dim + d];
    }
    for (int j = 0; j < m * dim; ++j) c.points[dim + j] = pts[j];
    // Intervals between consecutive knots: beyond X_0, X_0X_1, ..., X_{N-2}X_{N-1}, beyond X_{N-1}.
    std::vector<double> gaps;
    gaps.push_back(intervals[1]);  // beyond the phantom: the second edge's interval
    gaps.push_back(intervals[0]);  // phantom edge: the first edge's interval
    for (double d : intervals) gaps.push_back(d);
    gaps.push_back(intervals[m - 2]);  // phantom edge at the far end
    gaps.push_back(intervals[m - 3]);  // beyond that phantom
    c.knots.push_back(0.0);
    for (double g : gaps) c.knots.push_back(c.knots.back() + g);
    return c;
}

// Closed polygon P_0..P_{m-1} unwrapped: X_j = P_{(j - W) mod m}, j = 0..m + 2W - 1.
inline Curve unwrapClosed(const std::vector<double>& pts, int m, int dim,
                          const std::vector<double>& intervals, int W) {
    if (m < 3 || static_cast<int>(intervals.size()) != m)
        throw std::invalid_argument("unwrapClosed: need m >= 3 points and m intervals");
    auto mod = [m](int a) { return ((a % m) + m) % m; };
    Curve c;
    c.dim = dim;
    const int N = m + 2 * W;
    for (int j = 0; j < N; ++j)
        for (int d = 0; d < dim; ++d) c.points.push_back(pts[mod(j - W) * dim + d]);
    // Interval of the edge X_{j-1} X_j is intervals[(j - 1 - W) mod m], j = 0..N.
    c.knots.push_back(0.0);
    for (int j = 0; j <= N; ++j) c.knots.push_back(c.knots.back() + intervals[mod(j - 1 - W)]);
    return c;
}

// Intervals of a polygon after k rounds of midpoint insertion (same indexing as the input).
inline std::vector<double> refinedIntervals(const std::vector<double>& intervals, int levels) {
    std::vector<double> out;
    const int parts = 1 << levels;
    for (double d : intervals) {
        if (d > 0)
            for (int s = 0; s < parts; ++s) out.push_back(d / parts);
        else
            out.push_back(0.0);
    }
    return out;
}

// Refined polygon after k rounds: for an open polygon the non-phantom points (from the vertex point
// of P_0 to that of P_{m-1}); for a closed one one period starting at the vertex point of P_0.
inline std::vector<double> refinePolygon(const std::vector<double>& pts, int m, int dim,
                                         const std::vector<double>& intervals, bool closed,
                                         int levels) {
    if (levels == 0) return pts;
    const int W = 4;
    Curve c = closed ? unwrapClosed(pts, m, dim, intervals, W) : extendOpen(pts, m, dim, intervals);
    std::vector<int> map;
    Curve r = refineMidpoints(c, levels, &map);
    // Old point X_j's vertex point has middle knot K'_{map[j+1]}, i.e. it is X'_{map[j+1]-1}.
    const int first = closed ? W : 1;          // X index of P_0
    const int last = closed ? W + m : m;       // closed: P_0 of the next period (excluded)
    const int J0 = map[first + 1] - 1;
    const int J1 = closed ? map[last + 1] - 2 : map[last + 1] - 1;
    std::vector<double> out;
    for (int J = J0; J <= J1; ++J) {
        if (!r.valid[J]) throw std::logic_error("refinePolygon: undetermined refined point");
        for (int d = 0; d < dim; ++d) out.push_back(r.points[J * dim + d]);
    }
    const int expected = static_cast<int>(refinedIntervals(intervals, levels).size()) + (closed ? 0 : 1);
    if (static_cast<int>(out.size()) != expected * dim)
        throw std::logic_error("refinePolygon: unexpected refined size");
    return out;
}

// Tensor grid: point (i, j) at pts[(i + mu * j) * dim], ivU[e] between (e, j) and (e+1, j), ivV[e]
// between (i, e) and (i, e+1). Refined in u (each row), then in v (each column). Returns the refined
// grid with the same layout; its sizes are written to *MU, *MV.
inline std::vector<double> refineGrid(const std::vector<double>& pts, int mu, int mv, int dim,
                                      const std::vector<double>& ivU, bool closedU,
                                      const std::vector<double>& ivV, bool closedV, int levels,
                                      int* MU, int* MV) {
    const int nu = static_cast<int>(refinedIntervals(ivU, levels).size()) + (closedU ? 0 : 1);
    const int nv = static_cast<int>(refinedIntervals(ivV, levels).size()) + (closedV ? 0 : 1);
    std::vector<double> tmp(static_cast<size_t>(nu) * mv * dim);  // refined in u
    for (int j = 0; j < mv; ++j) {
        std::vector<double> row(pts.begin() + static_cast<std::ptrdiff_t>(mu) * j * dim,
                                pts.begin() + static_cast<std::ptrdiff_t>(mu) * (j + 1) * dim);
        std::vector<double> rr = refinePolygon(row, mu, dim, ivU, closedU, levels);
        std::copy(rr.begin(), rr.end(), tmp.begin() + static_cast<std::ptrdiff_t>(nu) * j * dim);
    }
    std::vector<double> out(static_cast<size_t>(nu) * nv * dim);
    for (int i = 0; i < nu; ++i) {
        std::vector<double> col;
        for (int j = 0; j < mv; ++j)
            for (int d = 0; d < dim; ++d) col.push_back(tmp[(i + static_cast<size_t>(nu) * j) * dim + d]);
        std::vector<double> rc = refinePolygon(col, mv, dim, ivV, closedV, levels);
        for (int j = 0; j < nv; ++j)
            for (int d = 0; d < dim; ++d) out[(i + static_cast<size_t>(nu) * j) * dim + d] = rc[j * dim + d];
    }
    *MU = nu;
    *MV = nv;
    return out;
}

// Cubic B-spline basis and its first two derivatives by the Cox-de Boor recursion on a full
// standard knot vector u_0..u_{nb} (nb degree-0 functions; basis N_j, j = 0..nb-4, has support
// [u_j, u_{j+4}] and control point b(u_{j+1}, u_{j+2}, u_{j+3})). The degree-0 functions are the
// indicator of the chosen span [u_span, u_{span+1}] (which must have positive length), not the
// half-open rule, so that t = u_{span+1} is evaluated from the left piece: one-sided values at
// multiple knots. Terms with a zero denominator are dropped (0/0 = 0). N, dN, ddN: nb-3 entries.
// Derivatives: N'_{j,p} = p (N_{j,p-1} / (u_{j+p} - u_j) - N_{j+1,p-1} / (u_{j+p+1} - u_{j+1})).
inline void cubicBasisOnSpan(const std::vector<double>& u, int span, double t, std::vector<double>* N,
                             std::vector<double>* dN, std::vector<double>* ddN) {
    const int nb = static_cast<int>(u.size()) - 1;
    if (span < 0 || span >= nb || !(u[span + 1] > u[span]))
        throw std::logic_error("cubicBasisOnSpan: span of zero length or out of range");
    // B[p][q]: degree-p basis function q (q + p < nb), p = 0..3.
    std::vector<std::vector<double>> B(4, std::vector<double>(static_cast<size_t>(nb), 0.0));
    B[0][span] = 1.0;
    for (int p = 1; p <= 3; ++p)
        for (int q = 0; q + p < nb; ++q) {
            double v = 0.0;
            if (u[q + p] > u[q]) v += (t - u[q]) / (u[q + p] - u[q]) * B[p - 1][q];
            if (u[q + p + 1] > u[q + 1])
                v += (u[q + p + 1] - t) / (u[q + p + 1] - u[q + 1]) * B[p - 1][q + 1];
            B[p][q] = v;
        }
    auto deriv = [&](const std::vector<double>& lower, int p, int q) {  // d/dt of N_{q,p} from degree p-1 values
        double v = 0.0;
        if (u[q + p] > u[q]) v += lower[q] / (u[q + p] - u[q]);
        if (u[q + p + 1] > u[q + 1]) v -= lower[q + 1] / (u[q + p + 1] - u[q + 1]);
        return p * v;
    };
    std::vector<double> d2(static_cast<size_t>(nb), 0.0);  // first derivatives of the quadratics
    for (int q = 0; q + 2 < nb; ++q) d2[q] = deriv(B[1], 2, q);
    const int n3 = nb - 3;
    N->assign(static_cast<size_t>(n3), 0.0);
    dN->assign(static_cast<size_t>(n3), 0.0);
    ddN->assign(static_cast<size_t>(n3), 0.0);
    for (int q = 0; q < n3; ++q) {
        (*N)[q] = B[3][q];
        (*dN)[q] = deriv(B[2], 3, q);
        (*ddN)[q] = deriv(d2, 3, q);
    }
}

// The standard knot vector of a Curve's knots K_0..K_{N+1} (X_j = b(K_j, K_{j+1}, K_{j+2})):
// u_{q+1} = K_q plus one arbitrary knot at each end, as in evaluate(). The piece between X_k and
// X_{k+1}, [K_{k+1}, K_{k+2}], is the span k + 2 of u.
inline std::vector<double> standardKnots(const std::vector<double>& K) {
    std::vector<double> u;
    u.push_back(K.front() - 1.0);
    u.insert(u.end(), K.begin(), K.end());
    u.push_back(K.back() + 1.0);
    return u;
}

}  // namespace bspline_ref
