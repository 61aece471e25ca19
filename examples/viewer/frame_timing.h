#pragma once
// Per-frame time of the three stages the viewer reports: evaluation (animate the control points,
// write them to the backend, apply the limit stencils, read back, normals), upload (GL buffer
// updates) and draw (GL commands until glFinish returns, so the GPU's work is counted).
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace hnuss::viewer {

struct FrameTimes {
    double eval = 0, upload = 0, draw = 0;  // milliseconds
};

class FrameTimeLog {
public:
    // keep: frames remembered at least (older ones are dropped in blocks; interactive use).
    explicit FrameTimeLog(size_t keep = size_t(-1) / 2) : keep_(keep) {}
    void add(const FrameTimes& t) {
        if (frames_.size() >= 2 * keep_) frames_.erase(frames_.begin(), frames_.end() - keep_);
        frames_.push_back(t);
    }
    int size() const { return int(frames_.size()); }
    FrameTimes median() const;                 // each stage's own median
    FrameTimes recentMean(int frames) const;   // of the last `frames` frames (the panel)
    void clear() { frames_.clear(); }

private:
    size_t keep_;
    std::vector<FrameTimes> frames_;
};

// Milliseconds since `start`.
inline double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// "frames 10, eval 1.23 ms, upload 0.4 ms, draw 2.1 ms (median per frame), backend openmp"
std::string timingSummary(const FrameTimeLog& log, const std::string& backend);

}  // namespace hnuss::viewer
