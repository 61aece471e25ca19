#pragma once
// Fold measures of a limit surface, independent of the scheme's code beyond the limit stencils
// it samples (issue 13, docs/shape.md):
// - flips: pairs of neighbouring samples whose normals du x dv point apart (dot < 0): the two
//   samples of each grid edge inside a face, and the samples that two faces share (same point).
//   A fold is a curve where du x dv changes sign, so the normal flips across it; a smooth
//   surface sampled this finely never turns by 90 degrees between neighbours.
// - inverted: samples whose normal points against a reference direction (+z for caps, away from
//   the origin for closed meshes that are star-shaped about it).
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "far/limit_stencil_factory.h"
#include "far/mesh.h"

namespace hnuss::test {

struct LimitSamples {
    int faces = 0, perSide = 0;  // (perSide + 1)^2 samples per face, row-major, u inner
    far::LimitPoints points;
};

inline LimitSamples sampleLimit(const far::Mesh& mesh, const std::vector<double>& positions,
                                const far::RefineOptions& options, int perSide) {
    far::LimitStencilFactory factory(mesh, options);
    std::vector<far::LimitLocation> locations;
    for (int f = 0; f < factory.numFaces(); ++f)
        for (int j = 0; j <= perSide; ++j)
            for (int i = 0; i <= perSide; ++i)
                locations.push_back({f, static_cast<double>(i) / perSide, static_cast<double>(j) / perSide});
    LimitSamples s;
    s.faces = factory.numFaces();
    s.perSide = perSide;
    s.points = far::applyLimitTable(factory.create(locations), positions, 3);
    return s;
}

inline std::array<double, 3> sampleNormal(const LimitSamples& s, size_t q) {
    const double* u = &s.points.du[3 * q];
    const double* v = &s.points.dv[3 * q];
    return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

inline double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline long countFlips(const LimitSamples& s) {
    const int K = s.perSide, per = (K + 1) * (K + 1);
    long flips = 0;
    std::map<std::array<long, 3>, std::vector<size_t>> shared;
    double scale = 1e-300;
    for (double x : s.points.position) scale = std::max(scale, std::abs(x));
    for (int f = 0; f < s.faces; ++f)
        for (int j = 0; j <= K; ++j)
            for (int i = 0; i <= K; ++i) {
                const size_t q = static_cast<size_t>(f) * per + j * (K + 1) + i;
                const auto n = sampleNormal(s, q);
                if (i < K && dot3(n, sampleNormal(s, q + 1)) < 0) ++flips;
                if (j < K && dot3(n, sampleNormal(s, q + K + 1)) < 0) ++flips;
                if (i == 0 || j == 0 || i == K || j == K) {
                    const double* x = &s.points.position[3 * q];
                    shared[{std::lround(x[0] / scale * 1e7), std::lround(x[1] / scale * 1e7),
                            std::lround(x[2] / scale * 1e7)}]
                        .push_back(q);
                }
            }
    for (const auto& entry : shared)
        for (size_t k = 1; k < entry.second.size(); ++k)
            if (dot3(sampleNormal(s, entry.second[0]), sampleNormal(s, entry.second[k])) < 0) ++flips;
    return flips;
}

inline long countInverted(const LimitSamples& s, bool radialReference) {
    long inverted = 0;
    const size_t n = s.points.position.size() / 3;
    for (size_t q = 0; q < n; ++q) {
        const double* x = &s.points.position[3 * q];
        const std::array<double, 3> r = radialReference ? std::array<double, 3>{x[0], x[1], x[2]}
                                                        : std::array<double, 3>{0, 0, 1};
        if (dot3(sampleNormal(s, q), r) < 0) ++inverted;
    }
    return inverted;
}

}  // namespace hnuss::test
