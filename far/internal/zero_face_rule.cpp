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
