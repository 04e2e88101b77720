#pragma once
// RayLog: the rays a render traces, kept stream by stream as the renderer traced them, so a
// benchmark can replay a scene's true camera, shadow and bounce rays through any kernel
// (bench/scene_bench.cpp). Recording is off unless a log is passed (WaveSettings::log).

#include <cstddef>
#include <mutex>
#include <vector>

#include "core/geometry/ray_stream.h"

namespace pips {

class RayLog {
public:
    enum class Kind { camera, shadow, secondary };
    static constexpr int kKinds = 3;

    /// Keeps at most about `limit` rays of each kind: whole streams, until one takes the count
    /// past the limit (that one is kept, later ones are not).
    explicit RayLog(std::size_t limit = std::size_t(1) << 22) : limit_(limit) {}

    /// Appends a copy of the stream (thread-safe; with several threads the order of streams is
    /// the order they were traced in, so record with one for a repeatable log).
    void record(Kind kind, const RayStream& rays) {
        if (rays.size() == 0) return;
        const std::lock_guard lock(mutex_);
        const int k = int(kind);
        if (count_[k] >= limit_) return;
        streams_[k].push_back(rays);
        count_[k] += rays.size();
    }

    /// The streams of one kind, each as traced (packets of W consecutive rays).
    const std::vector<RayStream>& streams(Kind kind) const { return streams_[int(kind)]; }
    /// The rays of one kind kept.
    std::size_t rays(Kind kind) const { return count_[int(kind)]; }

private:
    std::size_t limit_;
    std::mutex mutex_;
    std::vector<RayStream> streams_[kKinds];
    std::size_t count_[kKinds] = {};
};

} // namespace pips
