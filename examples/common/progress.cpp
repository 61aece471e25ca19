#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace hnuss::tools {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string prefix, bool forced)
    : prefix_(std::move(prefix)), terminal_(stderrIsTerminal()), enabled_(terminal_ || forced),
      start_(Clock::now()), lastPrint_(start_) {}

Progress::~Progress() { clear(); }

namespace {

std::string timeLeft(double seconds) {
    char buf[48];
    if (seconds < 90) std::snprintf(buf, sizeof buf, "about %.0f s left", std::ceil(seconds));
    else if (seconds < 5400) std::snprintf(buf, sizeof buf, "about %.0f min left", std::ceil(seconds / 60));
    else std::snprintf(buf, sizeof buf, "about %.1f h left", seconds / 3600);
    return buf;
}

}  // namespace

void Progress::update(const std::string& stage, double fractionDone) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double sincePrint = std::chrono::duration<double>(now - lastPrint_).count();
    const bool newStage = stage != lastStage_;
    if (terminal_) {
        if (elapsed < 0.5 || (sincePrint < 0.2 && !newStage)) return;
    } else if (!lastStage_.empty() && sincePrint < 1.0) {
        return;  // as lines: the first stage, then at most one a second
    }
    std::string line = prefix_ + ": " + stage;
    if (fractionDone >= 0 && fractionDone <= 1) {
        char pct[16];
        std::snprintf(pct, sizeof pct, ", %.0f%%", 100 * fractionDone);
        line += pct;
        // The time left once enough is done for the rate to mean something.
        if (fractionDone > 0.02 && elapsed > 1.0) line += " (" + timeLeft(elapsed * (1 - fractionDone) / fractionDone) + ")";
    }
    if (terminal_) {
        const size_t width = line.size();
        if (width < shownWidth_) line.append(shownWidth_ - width, ' ');  // cover the longer old line
        std::fprintf(stderr, "\r%s", line.c_str());
        shownWidth_ = width;
    } else {
        std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
    lastPrint_ = now;
    lastStage_ = stage;
}

void Progress::clear() {
    if (!terminal_ || shownWidth_ == 0) return;
    std::fprintf(stderr, "\r%s\r", std::string(shownWidth_, ' ').c_str());
    std::fflush(stderr);
    shownWidth_ = 0;
}

}  // namespace hnuss::tools
