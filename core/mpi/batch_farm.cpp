#include "core/mpi/batch_farm.h"

#include <chrono>
#include <cstring>

#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/mpi/message.h"

namespace pips::mpi {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

static_assert(sizeof(Shaded) == 6 * sizeof(float), "samples travel as six floats each");

/// How much a rank is given to do ahead: batches while it has fewer than one more than its
/// threads, or, once its speed is known, while the work queued there would take it less than
/// this. Enough that it never waits for its next batch across the round trip of messages (a few
/// polling intervals), little enough that the end of a level does not wait long for the last
/// batches.
constexpr double kQueueSeconds = 0.004;

/// The communication threads' polling interval while a farm runs: messages wait at most this
/// long to be seen; each poll wakes a thread that shares its core with the shading threads.
constexpr int kPollMicroseconds = 250;

struct BatchHeader {
    std::uint64_t id;
    std::uint32_t n;
    float cell;
};
struct ResultHeader {
    std::uint64_t id;
    std::uint64_t n;
    std::uint64_t shadow, reflection, refraction;
    double busy_seconds;
};

} // namespace

BatchFarm::BatchFarm(Job& job, int threads)
    : job_(job), channel_(std::make_unique<Channel>(job.comm())) {
    const std::vector<std::int64_t> threads_of = job.gather(std::int64_t(threads));
    const std::vector<std::string> hosts = job.gather(job.name());
    load_.assign(std::size_t(job.size()), {});
    stats_.ranks.resize(std::size_t(job.size()));
    for (int r = 0; r < job.size(); ++r) {
        RankStats& s = stats_.ranks[std::size_t(r)];
        s.rank = r;
        s.threads = int(threads_of[std::size_t(r)]);
        const std::string& name = hosts[std::size_t(r)];
        const std::size_t open = name.find('('), close = name.rfind(')');
        s.host = open != std::string::npos && close > open ? name.substr(open + 1, close - open - 1)
                                                           : name;
        load_[std::size_t(r)].threads = std::max(s.threads, 1);
    }
    offload_.remote.offer = [this](const float* x, const float* y, std::size_t n, float cell,
                                   Shaded* out, std::function<void(bool)> done) {
        return offer(x, y, n, cell, out, std::move(done));
    };
    offload_.remote.drain = [this] { drain(); };
    offload_.counters = [this] {
        const std::lock_guard lock(mutex_);
        return counters_;
    };
    comm_ = std::thread([this] { communicate(); });
}

BatchFarm::~BatchFarm() {
    try {
        stop();
    } catch (...) {
        // Stopping failed in MPI itself; the job's end (MPI_Finalize or the launcher) follows.
    }
}

int BatchFarm::take_slot(std::size_t n) {
    // Caller holds mutex_.
    int best = 0;
    double best_wait = 0.0;
    for (int r = 1; r < job_.size(); ++r) {
        const Load& l = load_[std::size_t(r)];
        const double capacity = l.rate * double(l.threads); // samples per second
        const double wait = capacity > 0 ? double(l.samples + n) / capacity : 0.0;
        const bool room = l.batches < l.threads + 1 || (capacity > 0 && wait < kQueueSeconds);
        if (room && (best == 0 || wait < best_wait)) best = r, best_wait = wait;
    }
    if (best) {
        Load& l = load_[std::size_t(best)];
        ++l.batches, l.samples += n;
    }
    return best;
}

void BatchFarm::give_back_slot(int rank, std::size_t n, double busy_seconds) {
    // Caller holds mutex_.
    Load& l = load_[std::size_t(rank)];
    --l.batches, l.samples -= n;
    if (busy_seconds > 0) {
        const double rate = double(n) / busy_seconds;
        l.rate = l.rate > 0 ? 0.8 * l.rate + 0.2 * rate : rate;
    }
}

bool BatchFarm::offer(const float* x, const float* y, std::size_t n, float cell, Shaded* out,
                      std::function<void(bool)> done) {
    const std::lock_guard lock(mutex_);
    if (failed_ || stopping_) return false; // drain reports the failure
    const int to = take_slot(n);
    if (to == 0) return false;
    submitted_.push_back(Pending{x, y, n, cell, out, std::move(done), to});
    ++taken_;
    return true;
}

void BatchFarm::drain() {
    std::unique_lock lock(mutex_);
    drained_.wait(lock, [&] { return taken_ == 0; });
    if (failed_) throw Error(failure_);
}

void BatchFarm::fail(const std::string& error, std::deque<Pending>& queued,
                     std::map<std::uint64_t, Pending>& outstanding) {
    std::deque<Pending> waiting;
    {
        const std::lock_guard lock(mutex_);
        if (failure_.empty()) failure_ = error;
        failed_ = true;
        waiting.swap(submitted_);
    }
    std::size_t ended = 0;
    for (Pending& p : queued) p.done(false), ++ended;
    for (Pending& p : waiting) p.done(false), ++ended;
    for (auto& [id, p] : outstanding) p.done(false), ++ended;
    queued.clear(), outstanding.clear();
    const std::lock_guard lock(mutex_);
    taken_ -= ended;
    drained_.notify_all();
}

void BatchFarm::communicate() {
    const MPI_Comm comm = channel_->comm();
    std::map<std::uint64_t, Pending> outstanding; // by id
    std::deque<Pending> queued;
    std::uint64_t next_id = 0;
    Outbox outbox;
    std::vector<char> buf;
    double busy = 0.0;
    std::uint64_t received = 0;
    try {
        for (;;) {
            bool stopping;
            {
                std::unique_lock lock(mutex_);
                if (submitted_.empty() && !stopping_)
                    drained_.wait_for(lock, std::chrono::microseconds(kPollMicroseconds));
                queued.swap(submitted_);
                stopping = stopping_;
            }
            const Clock::time_point start = Clock::now();
            while (!queued.empty()) {
                Pending p = std::move(queued.front());
                queued.pop_front();
                const std::uint64_t id = next_id++;
                std::vector<char> msg;
                msg.reserve(sizeof(BatchHeader) + 2 * p.n * sizeof(float));
                put(msg, BatchHeader{id, std::uint32_t(p.n), p.cell});
                put(msg, p.x, p.n);
                put(msg, p.y, p.n);
                const int to = p.to;
                outstanding.emplace(id, std::move(p));
                outbox.send(comm, to, kBatch, std::move(msg));
            }
            Incoming from;
            while (poll(comm, buf, from)) {
                received += buf.size();
                Reader in(buf);
                if (from.tag == kFailed) {
                    fail("rank " + std::to_string(from.source) + " (" +
                             stats_.ranks[std::size_t(from.source)].host + "): " + in.rest(),
                         queued, outstanding);
                    continue;
                }
                if (from.tag != kResult) continue;
                const auto h = in.get<ResultHeader>();
                const auto it = outstanding.find(h.id);
                {
                    const std::lock_guard lock(mutex_);
                    give_back_slot(from.source, std::size_t(h.n), h.busy_seconds);
                    RankStats& s = stats_.ranks[std::size_t(from.source)];
                    ++s.batches, s.samples += h.n, s.shadow += h.shadow,
                        s.reflection += h.reflection, s.refraction += h.refraction,
                        s.busy_seconds += h.busy_seconds;
                    if (it != outstanding.end())
                        counters_.shadow += h.shadow, counters_.reflection += h.reflection,
                            counters_.refraction += h.refraction;
                }
                if (it == outstanding.end()) continue; // a batch ended after a failure
                Pending p = std::move(it->second);
                outstanding.erase(it);
                if (h.n != p.n) throw Error("MPI: a result's size differs from its batch's");
                in.get(p.out, p.n);
                p.done(true);
                const std::lock_guard lock(mutex_);
                if (--taken_ == 0) drained_.notify_all();
            }
            outbox.progress();
            busy += seconds_since(start);
            if (stopping && outstanding.empty()) break;
        }
        for (int r = 1; r < job_.size(); ++r) outbox.send(comm, r, kStop, {});
        outbox.flush();
    } catch (const std::exception& e) {
        fail(e.what(), queued, outstanding);
    }
    const std::lock_guard lock(mutex_);
    stats_.comm_seconds = busy;
    stats_.bytes_sent = outbox.bytes();
    stats_.bytes_received = received;
}

void BatchFarm::stop() {
    if (!comm_.joinable()) return;
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    drained_.notify_all();
    comm_.join();
}

FarmStats BatchFarm::stats(const RenderReport& report) const {
    const std::lock_guard lock(mutex_);
    FarmStats f = stats_;
    RankStats& zero = f.ranks[0];
    zero.samples = report.samples, zero.shadow = report.shadow_rays;
    zero.reflection = report.reflection_rays, zero.refraction = report.refraction_rays;
    zero.busy_seconds = report.shading_seconds;
    zero.batches = report.batches;
    for (std::size_t r = 1; r < f.ranks.size(); ++r) {
        const RankStats& o = f.ranks[r];
        zero.samples -= o.samples, zero.shadow -= o.shadow;
        zero.reflection -= o.reflection, zero.refraction -= o.refraction;
    }
    return f;
}

// ---- the other ranks ----

namespace {

struct Work {
    BatchHeader header;
    std::vector<float> x, y;
};

} // namespace

BatchShader render_batches_with(const World& world, const RenderSettings& settings) {
    return [&world, &settings](const float* x, const float* y, std::size_t n, float cell,
                               Shaded* out, WaveCounters& counters) {
        shade_batch(world, settings, x, y, n, cell, out, counters);
    };
}

bool serve_batches(Job& job, const BatchShader& shade, int threads) {
    const Channel channel(job.comm());
    job.gather(std::int64_t(threads));
    job.gather(job.name());
    std::mutex mutex;
    std::condition_variable work_ready, done_ready; // done_ready: the poll's sleep
    std::deque<Work> work;
    std::deque<std::pair<Tag, std::vector<char>>> done;
    bool closed = false;
    std::string comm_error;

    std::thread comm([&] {
        const MPI_Comm c = channel.comm();
        Outbox outbox;
        std::vector<char> buf;
        try {
            for (bool stop = false; !stop;) {
                std::deque<std::pair<Tag, std::vector<char>>> out;
                {
                    std::unique_lock lock(mutex);
                    if (done.empty())
                        done_ready.wait_for(lock, std::chrono::microseconds(kPollMicroseconds));
                    out.swap(done);
                }
                for (auto& [tag, bytes] : out) outbox.send(c, 0, tag, std::move(bytes));
                Incoming from;
                while (!stop && poll(c, buf, from)) {
                    if (from.tag == kStop) {
                        stop = true;
                    } else if (from.tag == kBatch) {
                        Reader in(buf);
                        Work w;
                        w.header = in.get<BatchHeader>();
                        w.x.resize(w.header.n), w.y.resize(w.header.n);
                        in.get(w.x.data(), w.x.size());
                        in.get(w.y.data(), w.y.size());
                        {
                            const std::lock_guard lock(mutex);
                            work.push_back(std::move(w));
                        }
                        work_ready.notify_one();
                    }
                }
                outbox.progress();
            }
            outbox.flush();
        } catch (const std::exception& e) {
            comm_error = e.what();
        }
        {
            const std::lock_guard lock(mutex);
            closed = true;
        }
        work_ready.notify_all();
    });

    std::atomic<bool> failed{false};
    tbb::parallel_for(
        0, std::max(threads, 1),
        [&](int) {
            std::vector<Shaded> colours;
            for (;;) {
                Work w;
                {
                    std::unique_lock lock(mutex);
                    work_ready.wait(lock, [&] { return closed || !work.empty(); });
                    // Closed: rank 0 has every result it waits for (batches still queued here
                    // were given up after another rank's failure).
                    if (closed) return;
                    w = std::move(work.front());
                    work.pop_front();
                }
                std::vector<char> msg;
                Tag tag = kResult;
                try {
                    const Clock::time_point start = Clock::now();
                    colours.resize(w.header.n);
                    WaveCounters counters;
                    shade(w.x.data(), w.y.data(), w.x.size(), w.header.cell, colours.data(),
                          counters);
                    put(msg,
                        ResultHeader{w.header.id, w.header.n, counters.shadow, counters.reflection,
                                     counters.refraction, seconds_since(start)});
                    put(msg, colours.data(), colours.size());
                } catch (const std::exception& e) {
                    failed = true;
                    tag = kFailed;
                    msg.assign(e.what(), e.what() + std::strlen(e.what()));
                }
                {
                    const std::lock_guard lock(mutex);
                    done.emplace_back(tag, std::move(msg));
                }
            }
        },
        tbb::simple_partitioner());
    comm.join();
    if (!comm_error.empty()) throw Error(comm_error);
    return !failed;
}

} // namespace pips::mpi
