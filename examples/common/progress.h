#pragma once
// A progress line on stderr for long operations, e.g.
//   hnuss refine: level 7 of 8, 43% (about 3 s left)
// On a terminal it is rewritten in place at most 5 times a second, first shown after half a second
// (short runs print nothing) and erased when done. Forced (--progress) where stderr is not a
// terminal, the first stage and then at most one update a second are printed as lines. Otherwise
// it is silent: pipes, files and tests see nothing.
#include <chrono>
#include <string>

namespace hnuss::tools {

class Progress {
public:
    // prefix: "hnuss refine"; forced: --progress.
    Progress(std::string prefix, bool forced);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // The current stage ("level 7 of 8") and how much of the whole operation is done, in [0, 1]
    // (negative: unknown, no percentage or time left).
    void update(const std::string& stage, double fractionDone);
    // Erases the line (before other output on stderr, e.g. a warning).
    void clear();

private:
    using Clock = std::chrono::steady_clock;
    std::string prefix_;
    bool terminal_ = false, enabled_ = false;
    Clock::time_point start_, lastPrint_;
    std::string lastStage_;
    size_t shownWidth_ = 0;  // characters of the line on the terminal
};

// Whether stderr is a terminal.
bool stderrIsTerminal();

}  // namespace hnuss::tools
