#include "cli/progress.h"

#include <algorithm>

namespace pips::cli {

std::string progress_text(const SamplingProgress& p, double elapsed) {
    char buf[160];
    const double rate = elapsed > 0.0 ? double(p.rays) / elapsed : 0.0;
    int n = std::snprintf(buf, sizeof buf, "level %d/%d", p.level + 1, p.levels);
    const std::uint64_t expected = std::max(p.expected, p.samples);
    if (expected > 0)
        n += std::snprintf(buf + n, sizeof buf - std::size_t(n), ", %3.0f%%",
                           100.0 * double(p.samples) / double(expected));
    n +=
        std::snprintf(buf + n, sizeof buf - std::size_t(n), ", %.2fM samples, %.2f Mrays/s, %.1f s",
                      double(p.samples) * 1e-6, rate * 1e-6, elapsed);
    if (p.samples > 0 && expected > p.samples)
        std::snprintf(buf + n, sizeof buf - std::size_t(n), ", %.1f s left",
                      elapsed * double(expected - p.samples) / double(p.samples));
    return buf;
}

ProgressLine::ProgressLine(bool enabled, std::FILE* out, std::chrono::milliseconds interval)
    : enabled_(enabled), out_(out), interval_(interval) {}

void ProgressLine::update(const SamplingProgress& p) {
    if (!enabled_) return;
    const std::lock_guard lock(mutex_);
    // Batches finish on several threads: a report counted before the last one drawn can arrive
    // after it, and would take the line back.
    if (shown_ && p.samples < shown_samples_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool done = p.samples >= p.expected && p.level + 1 == p.levels;
    if (shown_ && !done && now - last_ < interval_) return;
    last_ = now, shown_ = true, shown_samples_ = p.samples;
    // The renderer's clock when it stamps the report (the summary's), else the line's own.
    const double elapsed =
        p.seconds > 0.0 ? p.seconds : std::chrono::duration<double>(now - start_).count();
    last_text_ = progress_text(p, elapsed);
    std::fprintf(out_, "\rpips render: %s\x1b[K", last_text_.c_str());
    std::fflush(out_);
}

void ProgressLine::finish() {
    const std::lock_guard lock(mutex_);
    if (enabled_ && shown_) std::fprintf(out_, "\r\x1b[K"), std::fflush(out_);
    shown_ = false;
}

std::string ProgressLine::last() const {
    const std::lock_guard lock(mutex_);
    return last_text_;
}

} // namespace pips::cli
