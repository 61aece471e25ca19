#pragma once
// Measurement tools of `hnuss bench`: median wall time of repeated calls, a STREAM-like triad
// (the machine's memory bandwidth, measured in the same run as the evaluations it is compared
// with), and the peak resident memory a piece of work adds (Linux /proc).
#include <cstdint>
#include <functional>

namespace hnuss::cli {

// One untimed warm-up call (kernels compiled, pages touched), then `repeat` timed calls; the
// median in milliseconds.
double medianMs(int repeat, const std::function<void()>& call);

struct TriadResult {
    double gbPerSecond = 0;  // 3 arrays x 8 bytes per element per pass (STREAM's count)
    int64_t arrayBytes = 0;
    int threads = 0;
};
// a[i] = b[i] + s c[i] over doubles with OpenMP on every thread, arrays of `arrayMiB` MiB each
// (default far beyond this machine's caches), median of `repeat` passes.
TriadResult measureTriad(int repeat, int arrayMiB);

// Peak resident bytes that `work` adds over the resident size before it (VmHWM after minus VmRSS
// before, the high-water mark reset through /proc/self/clear_refs). -1 where /proc does not
// allow it. Memory freed before `work` and still held by the allocator can hide part of it, so
// it is a lower bound; large arrays (mmap'ed by glibc) are counted exactly.
int64_t peakBytesAdded(const std::function<void()>& work);

}  // namespace hnuss::cli
