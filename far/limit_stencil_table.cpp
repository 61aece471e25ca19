#include "limit_stencil_table.h"

#include <string>

#include "error.h"

namespace hnuss::far {

template <class Real>
LimitStencilTable<Real> convertLimitTable(const LimitStencilTable<double>& t) {
    LimitStencilTable<Real> r;
    static_cast<StencilTable<Real>&>(r) = convertTable<Real>(t);
    auto conv = [](const std::vector<double>& v) { return std::vector<Real>(v.begin(), v.end()); };
    r.duWeights = conv(t.duWeights);
    r.dvWeights = conv(t.dvWeights);
    r.duuWeights = conv(t.duuWeights);
    r.duvWeights = conv(t.duvWeights);
    r.dvvWeights = conv(t.dvvWeights);
    return r;
}
template LimitStencilTable<float> convertLimitTable<float>(const LimitStencilTable<double>&);
template LimitStencilTable<double> convertLimitTable<double>(const LimitStencilTable<double>&);

LimitPoints applyLimitTable(const LimitStencilTable<double>& t, const std::vector<double>& points,
                            int stride) {
    if (stride <= 0 || points.size() != static_cast<size_t>(t.numSources) * stride)
        throw Error("applyLimitTable: " + std::to_string(points.size()) + " values for " +
                    std::to_string(t.numSources) + " vertices of stride " + std::to_string(stride));
    LimitPoints out;
    const size_t n = static_cast<size_t>(t.numStencils()) * stride;
    out.position.assign(n, 0.0);
    out.du.assign(n, 0.0);
    out.dv.assign(n, 0.0);
    for (int s = 0; s < t.numStencils(); ++s)
        for (int k = 0; k < t.sizes[s]; ++k) {
            const int64_t e = t.offsets[s] + k;
            const double* p = &points[static_cast<size_t>(t.indices[e]) * stride];
            for (int c = 0; c < stride; ++c) {
                out.position[static_cast<size_t>(s) * stride + c] += t.weights[e] * p[c];
                out.du[static_cast<size_t>(s) * stride + c] += t.duWeights[e] * p[c];
                out.dv[static_cast<size_t>(s) * stride + c] += t.dvWeights[e] * p[c];
            }
        }
    return out;
}

}  // namespace hnuss::far
