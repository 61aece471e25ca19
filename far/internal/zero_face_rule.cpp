#include "zero_face_rule.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>

namespace hnuss::far {

namespace {
int wrap(int i, int n) { return ((i % n) + n) % n; }
}  // namespace

std::vector<double> zeroFaceBeta(const std::vector<double>& d) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    std::vector<double> beta(n, 0.0);
    double den = 0.0;
    for (int j = 0; j < n; ++j) den += (D(j) + D(j + 2)) * (D(j - 1) + D(j + 3));
    for (int i = 0; i < n; ++i) {
        const double c = (D(i - 1) + D(i + 3)) / den;
        beta[wrap(i + 1, n)] += c * D(i);
        beta[i] += c * D(i + 2);
    }
    return beta;
}

std::vector<double> zeroFaceAlpha(const std::vector<double>& d, AlphaVariant variant) {
    const int n = static_cast<int>(d.size());
    auto D = [&](int i) { return d[wrap(i, n)]; };
    std::vector<double> alpha(n);
    for (int j = 0; j < n; ++j) {
        const double num = variant == AlphaVariant::Corrected ? D(j) * D(j + 1) : D(j - 1) * D(j + 2);
        alpha[j] = num / (n * (D(j - 1) + D(j + 1)) * (D(j) + D(j + 2)));
    }
    return alpha;
}

std::vector<double> zeroFaceCornerWeights(const std::vector<double>& d, AlphaVariant variant) {
    const int n = static_cast<int>(d.size());
    const std::vector<double> beta = zeroFaceBeta(d);
    const std::vector<double> alpha = zeroFaceAlpha(d, variant);
    const double pi = std::acos(-1.0);
    std::vector<double> w(static_cast<size_t>(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double v = 0.5 * beta[i] + alpha[j] * (1.0 + 2.0 * std::cos(2.0 * pi * (j - i) / n));
            if (i == j) v += 0.5 - n * alpha[j];
            w[static_cast<size_t>(j) * n + i] = v;
        }
    return w;
}

std::vector<double> boundaryZeroFaceCornerWeights(int k, double d0, double dk) {
    // Everything below is linear in Z: each quantity is a row of weights over Z_0 .. Z_{k-1}.
    using Row = std::vector<double>;
    const auto axpy = [](Row& y, double s, const Row& x) {
        for (size_t i = 0; i < y.size(); ++i) y[i] += s * x[i];
    };
    const double pi = std::acos(-1.0);
    Row cb(k, 0.0), a(k, 0.0), b(k, 0.0);
    cb[0] = dk / (d0 + dk);
    cb[k - 1] = d0 / (d0 + dk);
    a[0] = 0.5;  // (Z_0 - Z_{k-1}) / (x_0 - x_{k-1}), x_0 - x_{k-1} = 2
    a[k - 1] = -0.5;
    std::vector<double> x(k), y(k);
    double yy = 0;
    for (int i = 1; i + 1 < k; ++i) {
        x[i] = std::cos(pi * i / (k - 1));
        y[i] = std::sin(pi * i / (k - 1));
        yy += y[i] * y[i];
    }
    for (int m = 1; m + 1 < k; ++m) {  // b = Σ w_m (Z_m - C_b - x_m a), w_m = y_m / Σ y^2
        Row r(k, 0.0);
        r[m] = 1;
        axpy(r, -1, cb);
        axpy(r, -x[m], a);
        axpy(b, y[m] / yy, r);
    }
    constexpr double kMu = 0.25;  // what is left of an inner corner after the tangent plane
    std::vector<double> w(static_cast<size_t>(k) * k, 0.0);
    for (int i = 0; i < k; ++i) {
        Row z(k, 0.0);
        if (i == 0) {
            z[0] = (d0 + 2 * dk) / (2 * (d0 + dk));
            z[k - 1] = d0 / (2 * (d0 + dk));
        } else if (i == k - 1) {
            z[0] = dk / (2 * (d0 + dk));
            z[k - 1] = (2 * d0 + dk) / (2 * (d0 + dk));
        } else {
            // C_b + (x_i a + y_i b) / 2 + μ (Z_i - C_b - x_i a - y_i b)
            z[i] = kMu;
            axpy(z, 1 - kMu, cb);
            axpy(z, (0.5 - kMu) * x[i], a);
            axpy(z, (0.5 - kMu) * y[i], b);
        }
        for (int j = 0; j < k; ++j) w[static_cast<size_t>(i) * k + j] = z[j];
    }
    return w;
}

bool zeroFaceLimitWeights(const std::vector<double>& d, AlphaVariant variant, std::vector<double>& l) {
    const int n = static_cast<int>(d.size());
    const std::vector<double> w = zeroFaceCornerWeights(d, variant);
    const Eigen::MatrixXd Q = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                                            Eigen::RowMajor>>(w.data(), n, n);
    // Eigenvalue 1 simple and every other one inside the unit circle, else l · P is no limit.
    const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(Q, false).eigenvalues();
    int atOne = 0;
    for (int k = 0; k < n; ++k) {
        if (std::abs(mu[k] - 1.0) < 1e-9) ++atOne;
        else if (!(std::abs(mu[k]) < 1)) return false;
    }
    if (atOne != 1) return false;
    Eigen::MatrixXd system(n + 1, n);
    system.topRows(n) = (Q - Eigen::MatrixXd::Identity(n, n)).transpose();
    system.row(n).setOnes();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
    rhs[n] = 1;
    const Eigen::VectorXd x = system.colPivHouseholderQr().solve(rhs);
    l.assign(x.data(), x.data() + n);
    return true;
}

}  // namespace hnuss::far
