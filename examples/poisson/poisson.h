#pragma once
// Galerkin solution of -Δu = f on a planar domain given by a subdivision control mesh, with the
// limit basis of one refinement level (discretization.h), as in Section 5 of the paper:
//  - quadrature: Gauss 4x4 on every element (a square of a face's parameters on which the basis
//    is polynomial); an element touching an EP is subdivided `epSubdivisions` times towards it
//    (3 s + 1 sub-elements, each Gauss 4x4), because there the basis is not polynomial;
//  - Dirichlet data imposed strongly: the coefficients of the basis functions that are nonzero on
//    the boundary are the least-squares fit of g on the boundary (L2(∂Ω) projection onto their
//    traces, same Gauss rule per boundary segment), the others solve the reduced system;
//  - errors: L2 and H1 (seminorm, and the full norm sqrt(L2² + |.|²_H1), the paper's "H1-norm")
//    with the same quadrature as the assembly.
#include <string>
#include <vector>

#include "discretization.h"

namespace hnuss::poisson {

// A manufactured solution u with its gradient and f = -Δu.
struct Solution {
    std::string name;   // "sin", "exp", "linear"
    std::string label;  // formula for people
    double (*u)(double x, double y);
    void (*grad)(double x, double y, double g[2]);
    double (*f)(double x, double y);
};
// Eq (14) u = sin(πx) sin(πy), Eq (15) u = exp((x + y)/2), and the patch test u = x + y.
const std::vector<Solution>& manufacturedSolutions();
// Throws far::Error naming the unknown name.
const Solution& manufacturedSolution(const std::string& name);

enum class Solver { Ldlt, Cg };

struct SolveOptions {
    int gaussPoints = 4;     // per direction, on every (sub-)element and boundary segment
    int epSubdivisions = 16;  // s: elements at an EP become 3 s + 1 sub-elements
    Solver solver = Solver::Ldlt;
    double cgTolerance = 1e-13;  // relative residual, --solver cg
};

struct SolutionErrors {
    double l2 = 0, h1Semi = 0, h1 = 0;
};

struct LevelResult {
    int level = 0;
    double h = 1;  // element size in the control faces' parameters, 2^-level
    int dofs = 0, boundaryDofs = 0, elements = 0, epElements = 0, quadPoints = 0;
    std::vector<SolutionErrors> errors;  // per solution, in the order given
    // Largest |N_i| of a non-boundary DOF at the boundary quadrature points (should be rounding).
    double maxInteriorTrace = 0;
    // Seconds: assembly = basis evaluation at all quadrature points + geometry + stiffness and
    // loads of all solutions; boundary = the least-squares fit; factor = one factorization (LDLT)
    // or 0 (CG); solve = all right-hand sides; errors = the second pass that integrates them.
    double assemblySeconds = 0, boundarySeconds = 0, factorSeconds = 0, solveSeconds = 0,
           errorSeconds = 0;
    int cgIterations = 0;  // largest over the solutions, --solver cg
};

LevelResult solvePoisson(Discretization& d, const std::vector<const Solution*>& solutions,
                         const SolveOptions& options = {});

// Gauss–Legendre points and weights on [0, 1] (n = 1..8).
void gaussLegendre01(int n, std::vector<double>& points, std::vector<double>& weights);

// Quadrature of one element: Gauss n x n on the element, or, at EP corners, on its 3 s + 1
// sub-elements (the sub-squares not touching an EP after each of s halvings, and the s-times
// halved ones at the EPs). Appends (face, u, v) and parametric weights (summing to size²).
void elementQuadrature(const far::LimitElement& e, int gaussPoints, int epSubdivisions,
                       std::vector<far::LimitLocation>& locations, std::vector<double>& weights);

}  // namespace hnuss::poisson
