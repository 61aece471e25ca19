#include "poisson.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

#include "far/error.h"

namespace hnuss::poisson {

namespace {

constexpr double kPi = 3.14159265358979323846;

double sinU(double x, double y) { return std::sin(kPi * x) * std::sin(kPi * y); }
void sinGrad(double x, double y, double g[2]) {
    g[0] = kPi * std::cos(kPi * x) * std::sin(kPi * y);
    g[1] = kPi * std::sin(kPi * x) * std::cos(kPi * y);
}
double sinF(double x, double y) { return 2 * kPi * kPi * sinU(x, y); }

double expU(double x, double y) { return std::exp((x + y) / 2); }
void expGrad(double x, double y, double g[2]) { g[0] = g[1] = expU(x, y) / 2; }
double expF(double x, double y) { return -expU(x, y) / 2; }  // Δu = (1/4 + 1/4) u

double linU(double x, double y) { return x + y; }
void linGrad(double, double, double g[2]) { g[0] = g[1] = 1; }
double linF(double, double) { return 0; }

// A bubble vanishing with its first and second derivatives on the square's boundary:
// u = (16 x(1-x) y(1-y))^3, so that no boundary treatment limits the rates (see README.md here).
double bubbleU(double x, double y) {
    const double g = 16 * x * (1 - x) * y * (1 - y);
    return g * g * g;
}
void bubbleGrad(double x, double y, double g[2]) {
    const double a = x * (1 - x), b = y * (1 - y), c = 4096.0;
    g[0] = c * 3 * a * a * (1 - 2 * x) * b * b * b;
    g[1] = c * 3 * b * b * (1 - 2 * y) * a * a * a;
}
double bubbleF(double x, double y) {
    const double a = x * (1 - x), b = y * (1 - y), c = 4096.0;
    const double uxx = c * b * b * b * (6 * a * (1 - 2 * x) * (1 - 2 * x) - 6 * a * a);
    const double uyy = c * a * a * a * (6 * b * (1 - 2 * y) * (1 - 2 * y) - 6 * b * b);
    return -(uxx + uyy);
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

// What the assembly and error passes see of one element: its DOFs, and per quadrature point
// the physical position, weight (Gauss weight times |det J|) and N_i, dN_i/dx, dN_i/dy.
struct ElementData {
    std::vector<int> dofs;  // local -> global
    Eigen::MatrixXd N, Nx, Ny;  // points x local DOFs
    Eigen::VectorXd x, y, w;
};

// Locations per batch of basis evaluations: large enough to amortize a factory call (whose cost
// has a part proportional to the number of DOFs), small enough to bound the table's memory.
constexpr size_t kBatchPoints = 1 << 16;

// Calls f(ElementData) for every element, with the basis evaluated in batches.
template <class F>
void forEachElement(Discretization& d, const SolveOptions& o, F&& f) {
    const auto& elements = d.elements();
    const std::vector<double>& P = d.controlPoints();
    std::vector<int> localOf(d.numDofs(), -1);
    std::vector<far::LimitLocation> locations;
    std::vector<double> weights;
    std::vector<size_t> firstPoint;  // per element of the batch, and one past the last
    ElementData e;
    int orientation = 0;  // sign of det J, fixed by the first point
    for (size_t begin = 0; begin < elements.size();) {
        locations.clear();
        weights.clear();
        firstPoint.clear();
        size_t end = begin;
        while (end < elements.size() && locations.size() < kBatchPoints) {
            firstPoint.push_back(locations.size());
            elementQuadrature(elements[end], o.gaussPoints, o.epSubdivisions, locations, weights);
            ++end;
        }
        firstPoint.push_back(locations.size());
        const far::LimitStencilTable<double> t = d.evaluate(locations);
        for (size_t k = 0; k + begin < end; ++k) {
            const size_t p0 = firstPoint[k], p1 = firstPoint[k + 1];
            e.dofs.clear();
            for (size_t p = p0; p < p1; ++p)
                for (int j = 0; j < t.sizes[p]; ++j) {
                    const int dof = t.indices[t.offsets[p] + j];
                    if (localOf[dof] < 0) {
                        localOf[dof] = static_cast<int>(e.dofs.size());
                        e.dofs.push_back(dof);
                    }
                }
            const Eigen::Index nq = static_cast<Eigen::Index>(p1 - p0), nl = static_cast<Eigen::Index>(e.dofs.size());
            Eigen::MatrixXd Nu = Eigen::MatrixXd::Zero(nq, nl), Nv = Eigen::MatrixXd::Zero(nq, nl);
            e.N.setZero(nq, nl);
            for (size_t p = p0; p < p1; ++p)
                for (int j = 0; j < t.sizes[p]; ++j) {
                    const int64_t s = t.offsets[p] + j;
                    const Eigen::Index q = static_cast<Eigen::Index>(p - p0), a = localOf[t.indices[s]];
                    e.N(q, a) += t.weights[s];
                    Nu(q, a) += t.duWeights[s];
                    Nv(q, a) += t.dvWeights[s];
                }
            Eigen::VectorXd px(nl), py(nl);
            for (Eigen::Index a = 0; a < nl; ++a) {
                px(a) = P[2 * static_cast<size_t>(e.dofs[a])];
                py(a) = P[2 * static_cast<size_t>(e.dofs[a]) + 1];
                localOf[e.dofs[a]] = -1;
            }
            // Isoparametric geometry x = sum N_i P_i and its Jacobian J = d(x, y)/d(u, v).
            e.x = e.N * px;
            e.y = e.N * py;
            const Eigen::VectorXd xu = Nu * px, xv = Nv * px, yu = Nu * py, yv = Nv * py;
            const Eigen::VectorXd det = xu.cwiseProduct(yv) - xv.cwiseProduct(yu);
            e.Nx.resize(nq, nl);
            e.Ny.resize(nq, nl);
            e.w.resize(nq);
            for (Eigen::Index q = 0; q < nq; ++q) {
                const int sign = det(q) > 0 ? 1 : det(q) < 0 ? -1 : 0;
                if (orientation == 0) orientation = sign;
                if (sign == 0 || sign != orientation || !std::isfinite(det(q))) {
                    const far::LimitLocation& l = locations[p0 + static_cast<size_t>(q)];
                    throw far::Error("the geometry folds: det J = " + std::to_string(det(q)) + " at face " +
                                     std::to_string(l.face) + " (u, v) = (" + std::to_string(l.u) + ", " +
                                     std::to_string(l.v) + ") of level " + std::to_string(d.level()));
                }
                // grad N = J^-T (dN/du, dN/dv).
                const double inv = 1.0 / det(q);
                e.Nx.row(q) = (yv(q) * Nu.row(q) - yu(q) * Nv.row(q)) * inv;
                e.Ny.row(q) = (xu(q) * Nv.row(q) - xv(q) * Nu.row(q)) * inv;
                e.w(q) = weights[p0 + static_cast<size_t>(q)] * std::abs(det(q));
            }
            f(static_cast<const ElementData&>(e));
        }
        begin = end;
    }
}

}  // namespace

const std::vector<Solution>& manufacturedSolutions() {
    static const std::vector<Solution> all = {
        {"sin", "sin(pi x) sin(pi y)", sinU, sinGrad, sinF},
        {"exp", "exp((x + y)/2)", expU, expGrad, expF},
        {"linear", "x + y", linU, linGrad, linF},
        {"bubble", "(16 x(1-x) y(1-y))^3", bubbleU, bubbleGrad, bubbleF},
    };
    return all;
}

const Solution& manufacturedSolution(const std::string& name) {
    for (const Solution& s : manufacturedSolutions())
        if (s.name == name) return s;
    throw far::Error("unknown solution '" + name + "' (sin, exp, linear or bubble)");
}

void gaussLegendre01(int n, std::vector<double>& points, std::vector<double>& weights) {
    if (n < 1 || n > 8) throw far::Error("Gauss rule with " + std::to_string(n) + " points (1..8)");
    points.assign(n, 0.0);
    weights.assign(n, 0.0);
    // Newton on the Legendre polynomial P_n from Chebyshev guesses; converges to rounding.
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        points[n - 1 - i] = (1 + x) / 2;
        weights[n - 1 - i] = 1.0 / ((1 - x * x) * dp * dp);  // 2 / ((1 - x²) P_n'²), halved for [0, 1]
    }
}

void elementQuadrature(const far::LimitElement& e, int gaussPoints, int epSubdivisions,
                       std::vector<far::LimitLocation>& locations, std::vector<double>& weights) {
    static thread_local std::vector<double> gp, gw;
    static thread_local int cached = -1;
    if (cached != gaussPoints) {
        gaussLegendre01(gaussPoints, gp, gw);
        cached = gaussPoints;
    }
    struct Cell {
        double u0, v0, size;
        int eps, fine, depth;
    };
    const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    std::vector<Cell> stack{{e.u0, e.v0, e.size, e.epCorners, e.fineChildren, 0}};
    while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        if (c.eps != 0 && c.depth < epSubdivisions) {
            // Child j holds the cell's corner j (and with it that corner's EP flag and the fine
            // children bits, far/limit_elements.h); a child named in `fine` is bicubic only on its
            // own four children.
            const double h = c.size / 2;
            for (int j = 0; j < 4; ++j) {
                const double u = c.u0 + cu[j] * h, v = c.v0 + cv[j] * h;
                const int eps = c.eps & (1 << j);
                if (eps == 0 && (c.fine & (1 << j)))
                    for (int q = 0; q < 4; ++q) stack.push_back({u + cu[q] * h / 2, v + cv[q] * h / 2, h / 2, 0, 0, c.depth + 1});
                else
                    stack.push_back({u, v, h, eps, eps ? c.fine : 0, c.depth + 1});
            }
            continue;
        }
        for (int b = 0; b < gaussPoints; ++b)
            for (int a = 0; a < gaussPoints; ++a) {
                locations.push_back({e.face, c.u0 + c.size * gp[a], c.v0 + c.size * gp[b]});
                weights.push_back(c.size * c.size * gw[a] * gw[b]);
            }
    }
}

LevelResult solvePoisson(Discretization& d, const std::vector<const Solution*>& solutions,
                         const SolveOptions& o) {
    if (o.epSubdivisions < 0 || o.epSubdivisions > 30)
        throw far::Error("EP subdivisions " + std::to_string(o.epSubdivisions) + " out of range 0..30");
    const int n = d.numDofs(), ns = static_cast<int>(solutions.size());
    LevelResult r;
    r.level = d.level();
    r.h = std::ldexp(1.0, -d.level());
    r.dofs = n;
    r.elements = static_cast<int>(d.elements().size());
    for (const auto& e : d.elements()) r.epElements += e.epCorners != 0;
    const std::vector<char>& fixed = d.boundaryDofs();
    for (char b : fixed) r.boundaryDofs += b != 0;

    // 1. Stiffness K_ij = ∫ ∇N_i·∇N_j and loads F_is = ∫ f_s N_i over all DOFs.
    auto t0 = Clock::now();
    SparseMatrix K(n, n);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, ns);
    Triplets triplets;
    auto flush = [&] {
        SparseMatrix part(n, n);
        part.setFromTriplets(triplets.begin(), triplets.end());
        K += part;
        triplets.clear();
    };
    forEachElement(d, o, [&](const ElementData& e) {
        r.quadPoints += static_cast<int>(e.w.size());
        const Eigen::MatrixXd Ke = e.Nx.transpose() * e.w.asDiagonal() * e.Nx +
                                   e.Ny.transpose() * e.w.asDiagonal() * e.Ny;
        const Eigen::Index nl = static_cast<Eigen::Index>(e.dofs.size());
        for (Eigen::Index b = 0; b < nl; ++b)
            for (Eigen::Index a = 0; a < nl; ++a) triplets.emplace_back(e.dofs[a], e.dofs[b], Ke(a, b));
        for (int s = 0; s < ns; ++s) {
            Eigen::VectorXd fw(e.w.size());
            for (Eigen::Index q = 0; q < e.w.size(); ++q) fw(q) = e.w(q) * solutions[s]->f(e.x(q), e.y(q));
            const Eigen::VectorXd Fe = e.N.transpose() * fw;
            for (Eigen::Index a = 0; a < nl; ++a) F(e.dofs[a], s) += Fe(a);
        }
        if (triplets.size() > (size_t{1} << 23)) flush();
    });
    flush();
    r.assemblySeconds = since(t0);

    // 2. Boundary coefficients: least squares fit of g = u on the boundary, over the traces of
    // the boundary DOFs' functions (the others vanish there).
    t0 = Clock::now();
    std::vector<int> boundaryIndex(n, -1), interiorIndex(n, -1);
    int nb = 0, ni = 0;
    for (int i = 0; i < n; ++i) {
        if (fixed[i]) boundaryIndex[i] = nb++;
        else interiorIndex[i] = ni++;
    }
    Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(n, ns);
    if (nb > 0) {
        std::vector<double> gp, gw;
        gaussLegendre01(o.gaussPoints, gp, gw);
        std::vector<far::LimitLocation> locations;
        std::vector<double> dt;  // parametric weight of each point, and the segment's direction
        std::vector<std::array<double, 2>> direction;
        for (const BoundarySegment& s : d.boundarySegments())
            for (int a = 0; a < o.gaussPoints; ++a) {
                locations.push_back({s.face, s.u0 + gp[a] * (s.u1 - s.u0), s.v0 + gp[a] * (s.v1 - s.v0)});
                dt.push_back(gw[a]);
                direction.push_back({s.u1 - s.u0, s.v1 - s.v0});
            }
        const far::LimitStencilTable<double> t = d.evaluate(locations);
        const std::vector<double>& P = d.controlPoints();
        Triplets mass;
        Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nb, ns);
        std::vector<std::pair<int, double>> trace;
        for (size_t p = 0; p < locations.size(); ++p) {
            double x = 0, y = 0, xt = 0, yt = 0;
            trace.clear();
            for (int j = 0; j < t.sizes[p]; ++j) {
                const int64_t s = t.offsets[p] + j;
                const int i = t.indices[s];
                const double* Pi = &P[2 * static_cast<size_t>(i)];
                const double dN = direction[p][0] * t.duWeights[s] + direction[p][1] * t.dvWeights[s];
                x += t.weights[s] * Pi[0];
                y += t.weights[s] * Pi[1];
                xt += dN * Pi[0];
                yt += dN * Pi[1];
                if (boundaryIndex[i] >= 0) trace.push_back({boundaryIndex[i], t.weights[s]});
                else r.maxInteriorTrace = std::max(r.maxInteriorTrace, std::abs(t.weights[s]));
            }
            const double ds = dt[p] * std::hypot(xt, yt);
            for (const auto& [a, Na] : trace) {
                for (const auto& [b, Nb] : trace) mass.emplace_back(a, b, ds * Na * Nb);
                for (int s = 0; s < ns; ++s) rhs(a, s) += ds * Na * solutions[s]->u(x, y);
            }
        }
        SparseMatrix M(nb, nb);
        M.setFromTriplets(mass.begin(), mass.end());
        Eigen::SimplicialLDLT<SparseMatrix> fit(M);
        if (fit.info() != Eigen::Success)
            throw far::Error("level " + std::to_string(d.level()) +
                             ": the boundary least-squares system is singular");
        const Eigen::MatrixXd cb = fit.solve(rhs);
        for (int i = 0; i < n; ++i)
            if (boundaryIndex[i] >= 0) coefficients.row(i) = cb.row(boundaryIndex[i]);
    }
    r.boundarySeconds = since(t0);

    // 3. Interior: K_II c_I = F_I - K_IB c_B.
    t0 = Clock::now();
    const Eigen::MatrixXd lifted = F - K * coefficients;
    Triplets interior;
    interior.reserve(static_cast<size_t>(K.nonZeros()));
    for (int col = 0; col < n; ++col)
        if (interiorIndex[col] >= 0)
            for (SparseMatrix::InnerIterator it(K, col); it; ++it)
                if (interiorIndex[it.row()] >= 0)
                    interior.emplace_back(interiorIndex[it.row()], interiorIndex[col], it.value());
    SparseMatrix Kii(ni, ni);
    Kii.setFromTriplets(interior.begin(), interior.end());
    Eigen::MatrixXd rhs(ni, ns);
    for (int i = 0; i < n; ++i)
        if (interiorIndex[i] >= 0) rhs.row(interiorIndex[i]) = lifted.row(i);
    Eigen::MatrixXd ci(ni, ns);
    if (ni > 0 && o.solver == Solver::Ldlt) {
        Eigen::SimplicialLDLT<SparseMatrix> ldlt(Kii);
        if (ldlt.info() != Eigen::Success)
            throw far::Error("level " + std::to_string(d.level()) + ": the stiffness matrix is singular");
        r.factorSeconds = since(t0);
        t0 = Clock::now();
        ci = ldlt.solve(rhs);
        r.solveSeconds = since(t0);
    } else if (ni > 0) {
        Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
        cg.setTolerance(o.cgTolerance);
        cg.setMaxIterations(20 * ni);
        cg.compute(Kii);
        r.factorSeconds = since(t0);
        t0 = Clock::now();
        for (int s = 0; s < ns; ++s) {
            ci.col(s) = cg.solve(rhs.col(s));
            r.cgIterations = std::max(r.cgIterations, static_cast<int>(cg.iterations()));
            if (cg.info() != Eigen::Success)
                throw far::Error("level " + std::to_string(d.level()) + ": CG did not converge (residual " +
                                 std::to_string(cg.error()) + ")");
        }
        r.solveSeconds = since(t0);
    }
    for (int i = 0; i < n; ++i)
        if (interiorIndex[i] >= 0) coefficients.row(i) = ci.row(interiorIndex[i]);

    // 4. Errors with the same quadrature.
    t0 = Clock::now();
    std::vector<double> l2(ns, 0.0), semi(ns, 0.0);
    forEachElement(d, o, [&](const ElementData& e) {
        const Eigen::Index nl = static_cast<Eigen::Index>(e.dofs.size());
        Eigen::MatrixXd c(nl, ns);
        for (Eigen::Index a = 0; a < nl; ++a) c.row(a) = coefficients.row(e.dofs[a]);
        const Eigen::MatrixXd uh = e.N * c, gx = e.Nx * c, gy = e.Ny * c;
        for (Eigen::Index q = 0; q < e.w.size(); ++q)
            for (int s = 0; s < ns; ++s) {
                double g[2];
                solutions[s]->grad(e.x(q), e.y(q), g);
                const double eu = uh(q, s) - solutions[s]->u(e.x(q), e.y(q));
                const double ex = gx(q, s) - g[0], ey = gy(q, s) - g[1];
                l2[s] += e.w(q) * eu * eu;
                semi[s] += e.w(q) * (ex * ex + ey * ey);
            }
    });
    r.errorSeconds = since(t0);
    for (int s = 0; s < ns; ++s)
        r.errors.push_back({std::sqrt(l2[s]), std::sqrt(semi[s]), std::sqrt(l2[s] + semi[s])});
    return r;
}

}  // namespace hnuss::poisson
