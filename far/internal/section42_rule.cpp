#include "section42_rule.h"

#include <cmath>
#include <complex>
#include <cstdio>

#include "eigen_polyhedron_scheme.h"
#include "zero_face_rule.h"

namespace hnuss::far {

namespace {

int wrap(int i, int n) { return ((i % n) + n) % n; }

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

bool fail(std::string* why, const std::string& what) {
    if (why) *why = what;
    return false;
}

// The 2n x 2n matrix of a local scheme acting on differences to the vertex point (N̂, M̂ of
// Section 4.2 without its row factors): X̂_{ij} = X_{i+1,j+1} - X_{0,j+1}. It is exact because the
// rows of X sum to 1.
Eigen::MatrixXd onDifferences(const Eigen::MatrixXd& X) {
    const int m = static_cast<int>(X.rows()) - 1;
    return X.bottomRightCorner(m, m) - Eigen::VectorXd::Ones(m) * X.row(0).tail(m);
}

// Everything steps 1-2 need from the eigen-polyhedron scheme at one EP.
struct EigenPolyhedronAnalysis {
    Eigen::MatrixXd M;          // M(d, a), the first level
    Eigen::RowVectorXd limit;   // C = limit · P (step 1)
    Eigen::MatrixXd projector;  // Q: 2n x 2n, onto N̂'s λ-eigenspace (step 2)
};

bool analyseEigenPolyhedronScheme(const std::vector<double>& d, const std::vector<double>& a,
                                  EigenPolyhedronAnalysis& out, std::string* why) {
    const int n = static_cast<int>(d.size());
    if (n < 3) return fail(why, "valence " + std::to_string(n) + " < 3");
    if (n == 4) return fail(why, "valence 4 is regular: the tensor rule is used");
    if (static_cast<int>(a.size()) != n) return fail(why, "d and a differ in size");
    for (int i = 0; i < n; ++i) {
        if (!(d[i] > 0) || !std::isfinite(d[i]))
            return fail(why, "spoke interval d_" + std::to_string(i) + " = " + number(d[i]) +
                                 " is not positive");
        if (!(a[i] >= 0) || !std::isfinite(a[i]))
            return fail(why, "interval a_" + std::to_string(i) + " = " + number(a[i]) + " is negative");
    }
    Eigen::MatrixXd N;
    std::string rootWhy;
    if (!eigenPolyhedronMatrix(d, d, N, &rootWhy))
        return fail(why, "eigen-polyhedron scheme: " + rootWhy);
    const Eigen::MatrixXd Nhat = onDifferences(N);

    // The limit point C exists iff every eigenvalue of N̂ lies inside the unit circle (then 1 is a
    // simple eigenvalue of N, which is block triangular over [V, differences]); Q needs λ to be a
    // semisimple eigenvalue of multiplicity exactly 2. λ need not be dominant: where another
    // eigenvalue is larger the eigen-polyhedron scheme has no tangent plane of its own at the EP,
    // and its λ-plane (the plane of the eigen-polyhedron, which it was built to have) still guides.
    const double lambda = eigenPolyhedronLambda(n);
    const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(Nhat, false).eigenvalues();
    int atLambda = 0;
    double radius = 0;
    for (int k = 0; k < mu.size(); ++k) {
        // A defective double eigenvalue splits by about sqrt(rounding): 1e-6 still counts it twice.
        if (std::abs(mu[k] - lambda) < 1e-6) ++atLambda;
        radius = std::max(radius, std::abs(mu[k]));
    }
    if (!(radius < 1))
        return fail(why, "eigen-polyhedron scheme is unstable (spectral radius " + number(radius) +
                             " >= 1)");
    if (atLambda != 2)
        return fail(why, "eigen-polyhedron scheme: lambda = " + number(lambda) + " has multiplicity " +
                             std::to_string(atLambda) + ", not 2");
    // Right eigenvectors: the eigen-polyhedron itself (Eqs 9 and 13 make N̂ scale it by λ).
    const Eigen::MatrixXd R = eigenPolyhedron(d).bottomRows(2 * n);
    const Eigen::MatrixXd shifted = Nhat - lambda * Eigen::MatrixXd::Identity(2 * n, 2 * n);
    Eigen::FullPivLU<Eigen::MatrixXd> left(shifted.transpose());
    left.setThreshold(1e-10);
    if (left.dimensionOfKernel() != 2 ||
        (shifted * R).cwiseAbs().maxCoeff() > 1e-9 * R.cwiseAbs().maxCoeff())
        return fail(why, "eigen-polyhedron scheme: no two-dimensional lambda-eigenspace");
    const Eigen::MatrixXd L = left.kernel().transpose();
    const Eigen::Matrix2d LR = L * R;
    const double scale = LR.cwiseAbs().maxCoeff();
    if (!(std::abs(LR.determinant()) > 1e-12 * scale * scale))
        return fail(why, "eigen-polyhedron scheme: lambda is not semisimple");

    // L0: left eigenvector of eigenvalue 1 of N, summing to 1.
    const int m = 2 * n + 1;
    Eigen::MatrixXd system(m + 1, m);
    system.topRows(m) = (N - Eigen::MatrixXd::Identity(m, m)).transpose();
    system.row(m).setOnes();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m + 1);
    rhs[m] = 1;
    const Eigen::RowVectorXd L0 = system.colPivHouseholderQr().solve(rhs).transpose();

    out.M = nurssMatrix(d, a);
    out.limit = L0 * out.M;
    out.projector = R * LR.inverse() * L;
    return true;
}

}  // namespace

bool section42Applicable(const std::vector<double>& d, const std::vector<double>& a, AlphaVariant alpha,
                         std::string* why) {
    EpCornerWeights w;
    return section42EpCornerWeights(d, a, alpha, w, why);
}

bool eigenPolyhedronLimitWeights(const std::vector<double>& d, const std::vector<double>& a,
                                 std::vector<double>& weights, std::string* why) {
    EigenPolyhedronAnalysis ep;
    if (!analyseEigenPolyhedronScheme(d, a, ep, why)) return false;
    weights.assign(ep.limit.data(), ep.limit.data() + ep.limit.size());
    return true;
}

bool section42EpCornerWeights(const std::vector<double>& d, const std::vector<double>& a,
                              AlphaVariant alpha, EpCornerWeights& weights, std::string* why) {
    EigenPolyhedronAnalysis ep;
    if (!analyseEigenPolyhedronScheme(d, a, ep, why)) return false;
    std::vector<double> l;
    if (!zeroFaceLimitWeights(d, alpha, l))
        return fail(why, "the zero-face rule has no unique limit point for these intervals");
    const int n = static_cast<int>(d.size()), cols = 2 * n + 1;

    // Step 2: V̄_i = c_{n+i} [Q M̂ P̂]_{n+i} as weights over the 1-ring (they sum to 0: vectors).
    auto D = [&](int i) { return d[wrap(i, n)]; };
    std::vector<double> c(n);
    for (int i = 0; i < n; ++i) {
        const double dMinus = (D(i - 2) * D(i + 1) + D(i + 2) * D(i - 1)) / (D(i - 1) + D(i + 1));
        c[i] = 2 * dMinus / (2 * dMinus + D(i));
    }
    const Eigen::MatrixXd projected = ep.projector * onDifferences(ep.M);  // Q M̂, acting on P̂
    Eigen::MatrixXd vbar = Eigen::MatrixXd::Zero(n, cols);
    for (int i = 0; i < n; ++i) {
        const double scale = 0.5 * (c[i] + c[wrap(i + 1, n)]);
        vbar.row(i).tail(2 * n) = scale * projected.row(n + i);
        vbar(i, 0) = -vbar.row(i).tail(2 * n).sum();  // P̂ holds differences to V
    }
    // Step 3: P^{0,0}_i = V̄_i + C - l · V̄.
    Eigen::RowVectorXd shift = ep.limit;
    for (int k = 0; k < n; ++k) shift -= l[k] * vbar.row(k);
    EpCornerWeights w(static_cast<size_t>(n) * cols);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < cols; ++j) {
            w[static_cast<size_t>(i) * cols + j] = vbar(i, j) + shift[j];
            if (!std::isfinite(w[static_cast<size_t>(i) * cols + j]))
                return fail(why, "non-finite weight");
        }
    weights = std::move(w);
    return true;
}

}  // namespace hnuss::far
