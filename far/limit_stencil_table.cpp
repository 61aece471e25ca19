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

void remapSources(LimitStencilTable<double>& t, const std::vector<int>& sourceMap, int numSources) {
    if (sourceMap.size() != static_cast<size_t>(t.numSources))
        throw Error("remapSources: a map of " + std::to_string(sourceMap.size()) + " entries for " +
                    std::to_string(t.numSources) + " sources");
    for (int x : sourceMap)
        if (x < 0 || x >= numSources)
            throw Error("remapSources: entry " + std::to_string(x) + " out of range (" + std::to_string(numSources) + ")");
    std::vector<std::vector<double>*> parallel = {&t.weights};
    for (std::vector<double>* w : {&t.duWeights, &t.dvWeights, &t.duuWeights, &t.duvWeights, &t.dvvWeights})
        if (!w->empty()) parallel.push_back(w);
    // In place, row by row: `slot` is where a target source sits in the row being written.
    std::vector<int> slot(static_cast<size_t>(numSources), -1);
    int64_t out = 0;
    for (int r = 0; r < t.numStencils(); ++r) {
        const int64_t begin = t.offsets[r], end = begin + t.sizes[r], first = out;
        for (int64_t k = begin; k < end; ++k) {
            const int to = sourceMap[t.indices[k]];
            if (slot[to] < 0) {
                slot[to] = static_cast<int>(out - first);
                t.indices[out] = to;
                for (std::vector<double>* w : parallel) (*w)[out] = (*w)[k];
                ++out;
            } else {
                for (std::vector<double>* w : parallel) (*w)[first + slot[to]] += (*w)[k];
            }
        }
        for (int64_t k = first; k < out; ++k) slot[t.indices[k]] = -1;
        t.offsets[r] = first;
        t.sizes[r] = static_cast<int>(out - first);
    }
    t.indices.resize(out);
    for (std::vector<double>* w : parallel) w->resize(out);
    t.numSources = numSources;
}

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
