#pragma once
// How much memory this process may still take, and reporting a need that exceeds it: so that a
// render too large for the machine fails before any work with one line that says how much it
// needs, rather than with std::bad_alloc (under a limit) or the kernel's OOM killer (without).

#include <cstdint>
#include <new>
#include <string>

#include "core/error.h"

namespace pips {

/// Bytes this process can still allocate: the least of the memory the system says is available
/// (MemAvailable in /proc/meminfo), the headroom under the address-space limit (ulimit -v,
/// RLIMIT_AS, less what is mapped now) and under the cgroup's memory.max. UINT64_MAX when none
/// of them can be read.
std::uint64_t available_memory();

/// "12.3 GiB" (or MiB below 1 GiB).
std::string format_bytes(std::uint64_t bytes);

/// Throws pips::Error "WHAT needs about N GiB; M GiB are available" when `bytes` exceeds
/// available_memory(). `what` reads as the subject: "a 16384x16384 render up to 64 spp".
void require_memory(const std::string& what, std::uint64_t bytes);

/// Runs f() and returns what it returns; a std::bad_alloc from it becomes pips::Error "out of
/// memory while DOING (N available)", so that an allocation that still fails says what it was for.
template <class F>
decltype(auto) naming_allocation_failure(const std::string& doing, F&& f) {
    try {
        return f();
    } catch (const std::bad_alloc&) {
        throw Error("out of memory while " + doing + " (" + format_bytes(available_memory()) +
                    " available)");
    }
}

} // namespace pips
