#pragma once
// The progress line of `pips render` on a terminal: the level, the share of the samples done,
// rays per second, elapsed time and the time left.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "core/render/adaptive.h"

namespace pips::cli {

/// What the line says for one report, `elapsed` seconds into the render: "level 12/13, 64%,
/// 1.52M samples, 12.31 Mrays/s, 0.8 s, 0.5 s left". The rate is every ray traced so far (camera,
/// shadow, reflection, refraction) over the elapsed time, as the summary line counts them; the
/// time left is the elapsed time scaled by the samples still expected over those done.
std::string progress_text(const SamplingProgress& p, double elapsed);

/// The line on `out` (stderr when it is a terminal), redrawn in place at most every `interval`
/// and on the last sample; finish() (or the destructor) clears it.
class ProgressLine {
public:
    ProgressLine(bool enabled, std::FILE* out = stderr,
                 std::chrono::milliseconds interval = std::chrono::milliseconds(100));
    ~ProgressLine() { finish(); }
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// From any thread. A report with fewer samples than the line shows is ignored (it was
    /// counted before, on another thread).
    void update(const SamplingProgress& p);
    void finish();
    /// The text of the last line drawn (empty before the first).
    std::string last() const;

private:
    bool enabled_;
    std::FILE* out_;
    std::chrono::milliseconds interval_;
    mutable std::mutex mutex_;
    bool shown_ = false;
    std::uint64_t shown_samples_ = 0; ///< the samples of the last line drawn
    std::string last_text_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

} // namespace pips::cli
