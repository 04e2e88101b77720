#pragma once
// Stills across MPI ranks. Rank 0 runs the adaptive sampler, every decision in the order a
// single process makes them, and offers each batch of sample positions (a tile of cells above
// pixel size, a run of pixels below) to the other ranks: while one of them has a free slot the
// batch goes there and rank 0's task is suspended (tbb::task::suspend, so its thread goes on
// with other batches) until the colours come back; otherwise rank 0 shades it itself. Each rank
// shades with its own TBB pool and shade_batch, so a batch's colours are the same wherever it is
// shaded, and rank 0 adds them to the image in the order a single process does: the image is the
// same, bit for bit, for any number of ranks (built from the same source for the same ISA).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/mpi/job.h"
#include "core/mpi/message.h"
#include "core/render/render.h"

namespace pips::mpi {

/// What one rank did for a render.
struct RankStats {
    int rank = 0;
    std::string host;
    int threads = 0;
    std::uint64_t batches = 0;
    std::uint64_t samples = 0; ///< camera rays
    std::uint64_t shadow = 0, reflection = 0, refraction = 0;
    double busy_seconds = 0.0; ///< time shading, as the rank measured it
    std::uint64_t rays() const { return samples + shadow + reflection + refraction; }
};

struct FarmStats {
    std::vector<RankStats> ranks;                     ///< by rank, rank 0 first
    std::uint64_t bytes_sent = 0, bytes_received = 0; ///< rank 0's, payload
    /// Rank 0's communication thread at work (MPI calls, packing, copying the colours in).
    double comm_seconds = 0.0;
};

/// Rank 0's side. Construction and stop() are collective with serve_batches on the other ranks.
class BatchFarm {
public:
    /// `threads`: rank 0's TBB threads; world and settings as rank 0 renders with them.
    BatchFarm(Job& job, const World& world, const RenderSettings& settings, int threads);
    ~BatchFarm(); ///< stop() if not stopped yet
    BatchFarm(const BatchFarm&) = delete;
    BatchFarm& operator=(const BatchFarm&) = delete;

    /// For RenderSettings::offload: shades every batch, here or on another rank. Throws
    /// pips::Error with the failing rank's error once any rank has failed. Call render from
    /// inside a tbb::task_arena (task_arena::execute), which suspension needs.
    OffloadBatch offloader();

    /// Ends the farm: the other ranks return from serve_batches. Stats are final after it.
    void stop();
    FarmStats stats() const;

private:
    struct Pending;
    bool shade(const float* x, const float* y, std::size_t n, float cell, Vec3* out,
               WaveCounters& counters);
    void communicate();
    void fail_all(const std::string& error);

    Job& job_;
    std::unique_ptr<Channel> channel_;
    const World& world_;
    const RenderSettings& settings_;
    std::vector<int> free_slots_; ///< per rank (0 unused)
    int total_slots_ = 0;
    std::atomic<int> in_flight_{0};
    std::atomic<bool> failed_{false};

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Pending*> submitted_;
    bool stopping_ = false;
    std::string failure_;
    FarmStats stats_;
    std::thread comm_;
};

/// Every rank but 0: shades the batches rank 0 sends with `threads` lanes of this rank's TBB
/// pool, until rank 0 stops the farm. A batch that fails to shade sends its error to rank 0,
/// which ends the render with it; the function then returns false.
bool serve_batches(Job& job, const World& world, const RenderSettings& settings, int threads);

} // namespace pips::mpi
