#pragma once
// Stills across MPI ranks. Rank 0 runs the adaptive sampler, every decision in the order a
// single process makes them, and offers each batch of sample positions (a tile of cells above
// pixel size, a run of pixels below) to the other ranks (RemoteShade): while one of them has room
// the batch goes there and rank 0's thread goes on with other batches, the colours being applied
// when they come back (before the level ends); otherwise rank 0 shades it itself. Each rank
// shades with its own TBB pool and shade_batch, so a batch's colours are the same wherever it is
// shaded, and rank 0 adds them to the image in the order a single process does: the image is the
// same, bit for bit, for any number of ranks (built from the same source for the same ISA).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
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
    /// `threads`: rank 0's TBB threads (for the statistics).
    BatchFarm(Job& job, int threads);
    ~BatchFarm(); ///< stop() if not stopped yet
    BatchFarm(const BatchFarm&) = delete;
    BatchFarm& operator=(const BatchFarm&) = delete;

    /// For RenderSettings::offload: takes a batch while some rank has room for it. drain
    /// throws pips::Error with the failing rank's error once any rank has failed.
    const Offload& offload() const { return offload_; }

    /// Ends the farm: the other ranks return from serve_batches. Stats are final after it.
    void stop();
    /// Every rank's share; rank 0's is what `report` (the render's) has beyond the others'.
    FarmStats stats(const RenderReport& report) const;

private:
    struct Pending {
        const float* x;
        const float* y;
        std::size_t n;
        float cell;
        Shaded* out;
        std::function<void(bool)> done;
        int to; ///< the rank shading it
    };
    bool offer(const float* x, const float* y, std::size_t n, float cell, Shaded* out,
               std::function<void(bool)> done);
    void drain();
    /// The rank to send a batch of n samples to, 0 for none (shade it here); counted as queued.
    int take_slot(std::size_t n);
    void give_back_slot(int rank, std::size_t n, double busy_seconds);
    void communicate();
    /// Ends every batch not yet back with done(false), records the error.
    void fail(const std::string& error, std::deque<Pending>& queued,
              std::map<std::uint64_t, Pending>& outstanding);

    Job& job_;
    std::unique_ptr<Channel> channel_;
    Offload offload_;
    /// What each rank (0 unused) has queued, and how fast it shades (samples per second and
    /// thread, a running average of its batches; 0 until its first result).
    struct Load {
        int threads = 1;
        int batches = 0;
        std::uint64_t samples = 0;
        double rate = 0.0;
    };
    std::vector<Load> load_;

    mutable std::mutex mutex_;
    std::condition_variable drained_;
    std::deque<Pending> submitted_;
    std::size_t taken_ = 0; ///< batches offered and taken whose done has not returned
    bool stopping_ = false;
    bool failed_ = false;
    std::string failure_;
    WaveCounters counters_; ///< the other ranks' secondary rays
    FarmStats stats_;
    std::thread comm_;
};

/// How a rank shades a batch: shade_batch with its world and settings (render_batches_with), or
/// anything else that fills out[0 .. n) and counts its secondary rays.
using BatchShader = std::function<void(const float* x, const float* y, std::size_t n, float cell,
                                       Shaded* out, WaveCounters& counters)>;

/// shade_batch(world, settings, ...): what rank 0's render would do with the batch.
BatchShader render_batches_with(const World& world, const RenderSettings& settings);

/// Every rank but 0: shades the batches rank 0 sends with `threads` lanes of this rank's TBB
/// pool, until rank 0 stops the farm. A batch that fails to shade (shade throws) sends its error
/// to rank 0, which ends the render with it; the function then returns false.
bool serve_batches(Job& job, const BatchShader& shade, int threads);

} // namespace pips::mpi
