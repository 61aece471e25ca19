#include "frame_timing.h"

#include <algorithm>
#include <cstdio>

namespace hnuss::viewer {

namespace {

double medianOf(std::vector<double> v) {
    if (v.empty()) return 0;
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    if (v.size() % 2) return v[mid];
    const double upper = v[mid];
    return (*std::max_element(v.begin(), v.begin() + mid) + upper) / 2;
}

std::string milliseconds(double ms) {
    char buf[32];
    std::snprintf(buf, sizeof buf, ms < 10 ? "%.3g" : "%.1f", ms);
    return buf;
}

}  // namespace

FrameTimes FrameTimeLog::median() const {
    std::vector<double> eval, upload, draw;
    for (const auto& f : frames_) {
        eval.push_back(f.eval);
        upload.push_back(f.upload);
        draw.push_back(f.draw);
    }
    return {medianOf(eval), medianOf(upload), medianOf(draw)};
}

FrameTimes FrameTimeLog::recentMean(int frames) const {
    FrameTimes sum;
    const int n = std::min(frames, size());
    for (int i = size() - n; i < size(); ++i) {
        sum.eval += frames_[i].eval;
        sum.upload += frames_[i].upload;
        sum.draw += frames_[i].draw;
    }
    if (n > 0) sum = {sum.eval / n, sum.upload / n, sum.draw / n};
    return sum;
}

std::string timingSummary(const FrameTimeLog& log, const std::string& backend) {
    const FrameTimes m = log.median();
    return "frames " + std::to_string(log.size()) + ", eval " + milliseconds(m.eval) + " ms, upload " +
           milliseconds(m.upload) + " ms, draw " + milliseconds(m.draw) +
           " ms (median per frame), backend " + backend;
}

}  // namespace hnuss::viewer
