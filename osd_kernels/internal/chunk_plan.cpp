#include "chunk_plan.h"

namespace hnuss::osd::chunks {

bool plan(const std::vector<int>& sizes, const Limits& limits, std::vector<Chunk>& out, int* tooBigRow) {
    out.clear();
    const int n = static_cast<int>(sizes.size());
    Chunk c;
    for (int r = 0; r < n; ++r) {
        if (sizes[r] > limits.maxEntries) {
            if (tooBigRow) *tooBigRow = r;
            out.clear();
            return false;
        }
        if (r - c.first + 1 > limits.maxRows || c.entries + sizes[r] > limits.maxEntries) {
            c.end = r;
            out.push_back(c);
            c = Chunk{r, r, 0};
        }
        c.entries += sizes[r];
    }
    if (n > c.first) {
        c.end = n;
        out.push_back(c);
    }
    return true;
}

}  // namespace hnuss::osd::chunks
