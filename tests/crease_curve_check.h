#pragma once
// An infinitely sharp crease down a grid column against an independent curve: the limit along
// column i = c of a test::Grid, seen from the faces left of it (their edge u = 1) and right of it
// (u = 0), against the open cubic B-spline of the column's polygon with its intervals, written
// from the knot vector (tests/bspline_reference.h; mirrored phantoms at both ends, as at a
// boundary). Location j * n + i must be grid face (i, j) (quads in grid order, anything else
// after them). Used by tests/test_infinite_creases.cpp and tests/test_nonquad_tags.cpp.
#include <algorithm>
#include <cmath>
#include <vector>

#include "bspline_reference.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "mesh_generators.h"

namespace hnuss::test {

struct CreaseAlongColumn {
    std::vector<double> intervals;  // of the column's edges, row 0 upwards
    double worst = 0;   // largest distance from the curve
    double gap = 0;     // largest distance between the two sides
    double least = 10;  // least angle between the two sides' normals (radians), past the first end
};

inline CreaseAlongColumn checkCreaseAlongColumn(const Grid& g, const far::Mesh& mesh, far::LimitStencilFactory& factory,
                                                int c) {
    CreaseAlongColumn out;
    const int n = g.n;
    std::vector<double> pts;
    for (int j = 0; j <= n; ++j) pts.insert(pts.end(), g.positions.begin() + 3 * g.at(c, j), g.positions.begin() + 3 * g.at(c, j) + 3);
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < mesh.valence(g.at(c, j)); ++k)
            if (mesh.vertexNeighbor(g.at(c, j), k) == g.at(c, j + 1)) out.intervals.push_back(mesh.edgeInterval(mesh.vertexEdge(g.at(c, j), k)));
    const bspline_ref::Curve curve = bspline_ref::extendOpen(pts, n + 1, 3, out.intervals);
    for (int j = 0; j < n; ++j)
        for (double t : {0.0, 0.3, 0.5, 0.9}) {
            const far::LimitPoints p =
                far::applyLimitTable(factory.create({{j * n + c - 1, 1.0, t}, {j * n + c, 0.0, t}}), g.positions, 3);
            // X_{j+1} is P_j (one phantom before it); the edge P_j P_{j+1} spans [K_{j+2}, K_{j+3}].
            const double k0 = curve.knots[j + 2], k1 = curve.knots[j + 3];
            const std::vector<double> x = bspline_ref::evaluate(curve, k0 + t * (k1 - k0));
            for (int d = 0; d < 3; ++d) {
                out.worst = std::max(out.worst, std::abs(p.position[d] - x[d]));
                out.gap = std::max(out.gap, std::abs(p.position[d] - p.position[3 + d]));
            }
            double nrm[2][3];  // du x dv on each side
            for (int s = 0; s < 2; ++s) {
                const double* a = &p.du[3 * s];
                const double* b = &p.dv[3 * s];
                nrm[s][0] = a[1] * b[2] - a[2] * b[1];
                nrm[s][1] = a[2] * b[0] - a[0] * b[2];
                nrm[s][2] = a[0] * b[1] - a[1] * b[0];
            }
            const double cosine = (nrm[0][0] * nrm[1][0] + nrm[0][1] * nrm[1][1] + nrm[0][2] * nrm[1][2]) /
                                  (std::hypot(nrm[0][0], nrm[0][1], nrm[0][2]) * std::hypot(nrm[1][0], nrm[1][1], nrm[1][2]));
            if (t > 0.0 || j > 0) out.least = std::min(out.least, std::acos(std::max(-1.0, std::min(1.0, cosine))));
        }
    return out;
}

}  // namespace hnuss::test
