#pragma once
// The two local schemes of Section 4.1 around a valence-n vertex V, as (2n+1) x (2n+1) matrices
// acting on the 1-ring P = [V, E_0..E_{n-1}, F_0..F_{n-1}] (row/column 0 is V, 1+i is E_i, 1+n+i
// is F_i): new 1-ring = matrix * P. Index convention of docs/math.md §2: spoke V-E_i carries d_i, a_i
// lies beyond E_i on the same line, F_i is the face (V, E_i, F_i, E_{i+1}); indices mod n.
//
// - M(d, a), NURSS [25] (Eqs 5-7). The printed edge rule has a lost minus sign: M_i = ω_i E_i +
//   (1 - ω_i) V (docs/math.md §4). With it, M is tensor knot insertion at n = 4 and Catmull–Clark for
//   uniform intervals.
// - N(d, a), non-uniform subdivision via eigen-polyhedron [30] (Eqs 8-13). Its face and edge rows
//   are chosen so that the new eigen-polyhedron is the old one scaled by λ about the new vertex
//   point (Eqs 9 and 13). The eigen-polyhedron scheme is M(d, a) once, then N(d, d) at every
//   later level (after one split the interval beyond E_i is half of d_i, like the spoke's own).
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace hnuss::far {

// λ of Section 4.1: the subdominant eigenvalue of N (Catmull–Clark's for uniform intervals),
// λ = (1 + γ) / (4 γ), γ = 4 / (cos(2π/n) + 1 + sqrt((cos(2π/n) + 9)(cos(2π/n) + 1))).
double eigenPolyhedronGamma(int n);
double eigenPolyhedronLambda(int n);

// M(d, a) (Eqs 5-7). Requires d_i > 0, a_i >= 0.
Eigen::MatrixXd nurssMatrix(const std::vector<double>& d, const std::vector<double>& a);

// The eigen-polyhedron of Section 4.1 in R^2, rows in 1-ring order: V̂ = 0,
// Ê_i = l_i (cos 2πi/n, sin 2πi/n), F̂_i = γ (Ê_i + Ê_{i+1}), l_i = (2 d_i + d_i^-) / 3,
// d_i^- = (d_{i-2} d_{i+1} + d_{i+2} d_{i-1}) / (d_{i-1} + d_{i+1}).
Eigen::MatrixX2d eigenPolyhedron(const std::vector<double>& d);

// N(d, a) (Eqs 8-13). Vertex row: Eq 7 (M's vertex row). Face row i: Eq 8 with (α_{i,1}, α_{i,2})
// solving Eq 9; edge row i: Eq 10 with (β_{i,1}, β_{i,2}) solving Eq 13. Eqs 9 and 13 are
// bilinear in their two unknowns, i.e. a quadratic: "the unique solution" is read as the root
// nearest (1/2, 1/2) (Catmull–Clark's value; the other root is far away, docs/math.md §6). Returns false
// and says why in *why (if not null) when one of them has no real root; N is then unset.
// V̄ in Eqs 9 and 13 is Eq 7 applied to the eigen-polyhedron, so a enters N through its vertex
// row and through V̄; the eigen-polyhedron scheme only ever uses a = d.
bool eigenPolyhedronMatrix(const std::vector<double>& d, const std::vector<double>& a,
                           Eigen::MatrixXd& N, std::string* why = nullptr);

}  // namespace hnuss::far
