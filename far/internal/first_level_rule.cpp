#include "first_level_rule.h"

#include <cstddef>

#include "knot_insertion.h"
#include "section42_rule.h"

namespace hnuss::far {

EpCornerWeights section3EpCornerWeights(const std::vector<double>& d, const std::vector<double>& a) {
    const int n = static_cast<int>(d.size());
    const int cols = 2 * n + 1;
    EpCornerWeights w(static_cast<size_t>(n) * cols, 0.0);
    auto at = [n](int i) { return ((i % n) + n) % n; };
    for (int i = 0; i < n; ++i) {
        // p: towards E_{i+1} (the line of spoke i+1, d_{i-1} standing in for the opposite spoke);
        // q: towards E_i (spoke i, d_{i+2} opposite).
        const double p = zeroInsertionWeight(d[at(i - 1)], d[at(i + 1)], a[at(i + 1)]);
        const double q = zeroInsertionWeight(d[at(i + 2)], d[i], a[i]);
        double* row = &w[static_cast<size_t>(i) * cols];
        row[0] += (1 - p) * (1 - q);
        row[1 + i] += (1 - p) * q;
        row[1 + at(i + 1)] += p * (1 - q);
        row[1 + n + i] += p * q;
    }
    return w;
}

EpCornerWeights epCornerWeights(FirstLevelRule rule, AlphaVariant alpha, const std::vector<double>& d,
                                const std::vector<double>& a, std::string* fallback) {
    if (fallback) fallback->clear();
    switch (rule) {
        case FirstLevelRule::Section42: {
            if (d.size() == 4) break;  // not an EP: the tensor rule keeps NURBS reproduction
            EpCornerWeights w;
            if (section42EpCornerWeights(d, a, alpha, w, fallback)) return w;
            break;
        }
        case FirstLevelRule::Section3:
            break;
    }
    return section3EpCornerWeights(d, a);
}

EpCornerWeights blendEpCornerWeights(const EpCornerWeights& rule, const EpCornerWeights& other,
                                     double weight) {
    EpCornerWeights w(rule.size());
    for (size_t k = 0; k < rule.size(); ++k) w[k] = weight * rule[k] + (1 - weight) * other[k];
    return w;
}

}  // namespace hnuss::far
