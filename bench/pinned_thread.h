#pragma once
// Single-thread benchmark series pinned to one core: on a shared machine the scheduler otherwise
// moves a series between cores (and their caches) from one repetition to the next, a spread of
// its own in the times.

#include <sched.h>

namespace pips::bench {

/// While it lives, the calling thread runs only on the last CPU it may use (the first one takes
/// most interrupts); its affinity is restored afterwards. `on` false, or an affinity that
/// cannot be read or set, leaves the thread as it is.
class PinnedThread {
public:
    explicit PinnedThread(bool on) {
        if (!on || sched_getaffinity(0, sizeof saved_, &saved_) != 0) return;
        int last = -1;
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &saved_)) last = c;
        if (last < 0) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(last, &one);
        pinned_ = sched_setaffinity(0, sizeof one, &one) == 0;
    }
    ~PinnedThread() {
        if (pinned_) sched_setaffinity(0, sizeof saved_, &saved_);
    }
    PinnedThread(const PinnedThread&) = delete;
    PinnedThread& operator=(const PinnedThread&) = delete;

private:
    cpu_set_t saved_{};
    bool pinned_ = false;
};

} // namespace pips::bench
