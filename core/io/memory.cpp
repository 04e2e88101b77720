#include "core/io/memory.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "core/error.h"

namespace pips {

namespace {

constexpr std::uint64_t kUnknown = std::numeric_limits<std::uint64_t>::max();

/// MemAvailable from /proc/meminfo, in bytes.
std::uint64_t meminfo_available() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    std::string unit;
    while (in >> key >> kib) {
        std::getline(in, unit);
        if (key == "MemAvailable:") return kib * 1024;
    }
    return kUnknown;
}

/// The address-space limit less what this process has mapped now.
std::uint64_t address_space_headroom() {
    rlimit limit{};
    if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return kUnknown;
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    if (!(statm >> pages)) return kUnknown;
    const std::uint64_t mapped = pages * std::uint64_t(::sysconf(_SC_PAGESIZE));
    return limit.rlim_cur > mapped ? limit.rlim_cur - mapped : 0;
}

/// cgroup v2: memory.max less memory.current of this process's group.
std::uint64_t cgroup_headroom() {
    std::ifstream self("/proc/self/cgroup");
    std::string line, group;
    while (std::getline(self, line))
        if (line.rfind("0::", 0) == 0) group = line.substr(3);
    if (group.empty()) return kUnknown;
    const std::string dir = "/sys/fs/cgroup" + group;
    std::ifstream max_file(dir + "/memory.max"), current_file(dir + "/memory.current");
    std::string max_text;
    std::uint64_t current = 0;
    if (!(max_file >> max_text) || max_text == "max" || !(current_file >> current)) return kUnknown;
    std::uint64_t max = 0;
    const auto [end, ec] = std::from_chars(max_text.data(), max_text.data() + max_text.size(), max);
    if (ec != std::errc()) return kUnknown;
    return max > current ? max - current : 0;
}

} // namespace

std::uint64_t available_memory() {
    return std::min({meminfo_available(), address_space_headroom(), cgroup_headroom()});
}

std::string format_bytes(std::uint64_t bytes) {
    char buf[48];
    const double gib = double(bytes) / double(1ull << 30);
    if (gib >= 1.0)
        std::snprintf(buf, sizeof buf, "%.1f GiB", gib);
    else
        std::snprintf(buf, sizeof buf, "%.0f MiB", double(bytes) / double(1ull << 20));
    return buf;
}

void require_memory(const std::string& what, std::uint64_t bytes) {
    const std::uint64_t available = available_memory();
    if (bytes <= available) return;
    throw Error(what + " needs about " + format_bytes(bytes) + "; " + format_bytes(available) +
                " " + (available >= (1ull << 30) ? "are" : "is") + " available");
}

} // namespace pips
