#include "eigen_polyhedron_scheme.h"

#include <cmath>
#include <limits>
#include <optional>

namespace hnuss::far {

namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

double cross(const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return x.x() * y.y() - x.y() * y.x();
}

// ω_i of Eq 5: the weight of E_i in the NURSS midpoint of spoke i. It is the 1D edge-point rule
// of knot insertion with (d_{i-2} + d_{i+2}) / 2 standing in for the interval beyond V.
std::vector<double> nurssOmega(const std::vector<double>& d, const std::vector<double>& a) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    std::vector<double> w(n);
    for (int i = 0; i < n; ++i)
        w[i] = (D(i - 2) + D(i + 2) + D(i)) / (D(i - 2) + D(i + 2) + 2 * D(i) + 2 * a[i]);
    return w;
}

// Eq 7's vertex row over [V, E, F], given the rows of the midpoints M_i and the face points F̄_i.
Eigen::RowVectorXd vertexRow(const std::vector<double>& d, const Eigen::MatrixXd& midpoints,
                             const Eigen::MatrixXd& facePoints) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    std::vector<double> f(n), m(n);
    for (int i = 0; i < n; ++i) f[i] = D(i - 1) * D(i + 2);
    double total = 0;
    for (int i = 0; i < n; ++i) {
        m[i] = f[i] + f[wrap(i - 1, n)];
        total += m[i] + f[i];
    }
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(2 * n + 1);
    row[0] = double(n - 3) / n;
    for (int i = 0; i < n; ++i)
        row += (3.0 / (n * total)) * (m[i] * midpoints.row(i) + f[i] * facePoints.row(i));
    return row;
}

// The face point of Eq 5 / Eq 8 with parameters s along spoke i, t along spoke i+1.
Eigen::RowVectorXd bilinearFaceRow(int n, int i, double s, double t) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(2 * n + 1);
    row[0] += (1 - s) * (1 - t);
    row[1 + i] += s * (1 - t);
    row[1 + wrap(i + 1, n)] += (1 - s) * t;
    row[1 + n + i] += s * t;
    return row;
}

// (s, t) with T = (1-s)(1-t) A + s(1-t) B + s t C + (1-s) t D, the root nearest (1/2, 1/2).
// Writing h = T - A, e = B - A, f = D - A, g = A - B + C - D: h = s e + t f + s t g; crossing with
// f + s g eliminates t: (e x g) s^2 + (e x f - h x g) s - h x f = 0.
std::optional<Eigen::Vector2d> invertBilinear(const Eigen::Vector2d& A, const Eigen::Vector2d& B,
                                              const Eigen::Vector2d& C, const Eigen::Vector2d& D,
                                              const Eigen::Vector2d& T) {
    const Eigen::Vector2d h = T - A, e = B - A, f = D - A, g = A - B + C - D;
    const double qa = cross(e, g), qb = cross(e, f) - cross(h, g), qc = -cross(h, f);
    const double scale = std::max({std::abs(qa), std::abs(qb), std::abs(qc)});
    double disc = qb * qb - 4 * qa * qc;
    // A double root computed with rounding can come out slightly negative.
    if (disc < 0 && disc > -1e-14 * scale * scale) disc = 0;
    if (!(disc >= 0)) return std::nullopt;
    // Stable roots: q / qa and qc / q (the second is the finite one when qa -> 0, i.e. a
    // parallelogram, where the system is linear).
    const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    std::optional<Eigen::Vector2d> best;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (double s : {q != 0 ? qc / q : std::nan(""), qa != 0 ? q / qa : std::nan("")}) {
        if (!std::isfinite(s)) continue;
        const Eigen::Vector2d dir = f + s * g;
        if (!(dir.squaredNorm() > 0)) continue;
        const double t = (h - s * e).dot(dir) / dir.squaredNorm();
        const double distance = std::max(std::abs(s - 0.5), std::abs(t - 0.5));
        if (distance < bestDistance) {
            bestDistance = distance;
            best = Eigen::Vector2d(s, t);
        }
    }
    return best;
}

}  // namespace

double eigenPolyhedronGamma(int n) {
    const double c = std::cos(2 * std::acos(-1.0) / n);
    return 4 / (c + 1 + std::sqrt((c + 9) * (c + 1)));
}

double eigenPolyhedronLambda(int n) {
    const double g = eigenPolyhedronGamma(n);
    return (1 + g) / (4 * g);
}

Eigen::MatrixXd nurssMatrix(const std::vector<double>& d, const std::vector<double>& a) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    const std::vector<double> w = nurssOmega(d, a);
    Eigen::MatrixXd midpoints = Eigen::MatrixXd::Zero(n, 2 * n + 1), faces(n, 2 * n + 1);
    for (int i = 0; i < n; ++i) {
        midpoints(i, 0) = 1 - w[i];  // M_i = ω_i E_i + (1 - ω_i) V (printed "(1 ω_i)")
        midpoints(i, 1 + i) = w[i];
        faces.row(i) = bilinearFaceRow(n, i, w[i], w[wrap(i + 1, n)]);  // Eq 5
    }
    Eigen::MatrixXd M(2 * n + 1, 2 * n + 1);
    M.row(0) = vertexRow(d, midpoints, faces);  // Eq 7
    for (int i = 0; i < n; ++i) {
        // Eq 6: each face point weighted by the transverse interval on the other side.
        const double s = 1 / (2 * (D(i - 1) + D(i + 1)));
        M.row(1 + i) = D(i - 1) * s * faces.row(i) + D(i + 1) * s * faces.row(wrap(i - 1, n)) +
                       0.5 * midpoints.row(i);
        M.row(1 + n + i) = faces.row(i);
    }
    return M;
}

Eigen::MatrixX2d eigenPolyhedron(const std::vector<double>& d) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    const double pi = std::acos(-1.0), gamma = eigenPolyhedronGamma(n);
    Eigen::MatrixX2d P = Eigen::MatrixX2d::Zero(2 * n + 1, 2);
    for (int i = 0; i < n; ++i) {
        const double dMinus = (D(i - 2) * D(i + 1) + D(i + 2) * D(i - 1)) / (D(i - 1) + D(i + 1));
        const double l = (2 * D(i) + dMinus) / 3;
        P.row(1 + i) << l * std::cos(2 * pi * i / n), l * std::sin(2 * pi * i / n);
    }
    for (int i = 0; i < n; ++i) P.row(1 + n + i) = gamma * (P.row(1 + i) + P.row(1 + wrap(i + 1, n)));
    return P;
}

bool eigenPolyhedronMatrix(const std::vector<double>& d, const std::vector<double>& a,
                           Eigen::MatrixXd& N, std::string* why) {
    const int n = static_cast<int>(d.size());
    const double lambda = eigenPolyhedronLambda(n);
    const Eigen::MatrixX2d hat = eigenPolyhedron(d);
    auto pt = [&](int row) -> Eigen::Vector2d { return hat.row(row).transpose(); };
    auto E = [&](int i) { return pt(1 + wrap(i, n)); };
    auto F = [&](int i) { return pt(1 + n + wrap(i, n)); };
    const Eigen::Vector2d V = pt(0);

    Eigen::MatrixXd result(2 * n + 1, 2 * n + 1);
    // Vertex row: Eq 7 with the NURSS midpoints and face points, i.e. M's vertex row.
    result.row(0) = nurssMatrix(d, a).row(0);
    const Eigen::Vector2d newV = (result.row(0) * hat).transpose();

    auto fail = [&](const std::string& what) {
        if (why) *why = what;
        return false;
    };
    // Face points, Eqs 8-9: F̄_i lands on V̄ + λ F̂_i.
    std::vector<double> s1(n), s2(n);
    for (int i = 0; i < n; ++i) {
        const auto st = invertBilinear(V, E(i), F(i), E(i + 1), newV + lambda * F(i));
        if (!st) return fail("Eq 9 (face " + std::to_string(i) + ") has no real root");
        s1[i] = (*st)[0];
        s2[i] = (*st)[1];
        result.row(1 + n + i) = bilinearFaceRow(n, i, s1[i], s2[i]);
    }
    // Edge points, Eqs 10-13: Ē_i lands on V̄ + λ Ê_i. With P_{i,1..4} of Eqs 11-12, Eq 10 is the
    // bilinear blend of (P_{i,1} + V)/2, (P_{i,2} + V)/2, (P_{i,4} + E_i)/2, (P_{i,3} + E_i)/2 in
    // (β_{i,1}, β_{i,2}).
    for (int i = 0; i < n; ++i) {
        const double x = s1[wrap(i - 1, n)], y = s2[i];  // α_{i-1,1}, α_{i,2}
        // Rows of P_{i,1..4} over the 1-ring (Eqs 11-12).
        Eigen::RowVectorXd p1 = Eigen::RowVectorXd::Zero(2 * n + 1), p2 = p1, p3 = p1, p4 = p1;
        p1[0] = 1 - x;
        p1[1 + wrap(i - 1, n)] = x;
        p2[0] = 1 - y;
        p2[1 + wrap(i + 1, n)] = y;
        p3[1 + i] = 1 - x;
        p3[1 + n + wrap(i - 1, n)] = x;
        p4[1 + i] = 1 - y;
        p4[1 + n + i] = y;
        Eigen::RowVectorXd v = Eigen::RowVectorXd::Zero(2 * n + 1), e = v;
        v[0] = 1;
        e[1 + i] = 1;
        const Eigen::RowVectorXd c00 = 0.5 * (p1 + v), c10 = 0.5 * (p2 + v);
        const Eigen::RowVectorXd c01 = 0.5 * (p3 + e), c11 = 0.5 * (p4 + e);
        auto at = [&](const Eigen::RowVectorXd& r) -> Eigen::Vector2d { return (r * hat).transpose(); };
        const auto st = invertBilinear(at(c00), at(c10), at(c11), at(c01), newV + lambda * E(i));
        if (!st) return fail("Eq 13 (edge " + std::to_string(i) + ") has no real root");
        const double b1 = (*st)[0], b2 = (*st)[1];
        result.row(1 + i) = (1 - b2) * ((1 - b1) * c00 + b1 * c10) + b2 * ((1 - b1) * c01 + b1 * c11);
    }
    N = std::move(result);
    return true;
}

}  // namespace hnuss::far
