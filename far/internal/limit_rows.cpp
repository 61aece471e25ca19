#include "limit_rows.h"

#include <algorithm>

namespace hnuss::far::limit {

void compress(Sparse& v) {
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t out = 0;
    for (size_t k = 0; k < v.size();) {
        const int src = v[k].first;
        double w = 0;
        for (; k < v.size() && v[k].first == src; ++k) w += v[k].second;
        if (w != 0.0) v[out++] = {src, w};
    }
    v.resize(out);
}

}  // namespace hnuss::far::limit
