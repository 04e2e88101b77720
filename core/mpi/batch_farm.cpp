#include "core/mpi/batch_farm.h"

#include <chrono>
#include <map>

#include <tbb/parallel_for.h>
#include <tbb/task.h>

#include "core/error.h"
#include "core/mpi/message.h"

namespace pips::mpi {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

static_assert(sizeof(Vec3) == 3 * sizeof(float), "colours travel as three floats each");

/// A batch in flight beyond the ranks' threads, so that a rank never waits for its next batch.
constexpr int kSpareSlots = 2;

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

struct BatchFarm::Pending {
    const float* x;
    const float* y;
    std::size_t n;
    float cell;
    Vec3* out;
    WaveCounters* counters;
    tbb::task::suspend_point tag;
    bool failed = false;
};

BatchFarm::BatchFarm(Job& job, const World& world, const RenderSettings& settings, int threads)
    : job_(job), channel_(std::make_unique<Channel>(job.comm())), world_(world),
      settings_(settings) {
    const std::vector<std::int64_t> threads_of = job.gather(std::int64_t(threads));
    const std::vector<std::string> hosts = job.gather(job.name());
    free_slots_.assign(std::size_t(job.size()), 0);
    stats_.ranks.resize(std::size_t(job.size()));
    for (int r = 0; r < job.size(); ++r) {
        RankStats& s = stats_.ranks[std::size_t(r)];
        s.rank = r;
        s.threads = int(threads_of[std::size_t(r)]);
        const std::string& name = hosts[std::size_t(r)];
        const std::size_t open = name.find('('), close = name.rfind(')');
        s.host = open != std::string::npos && close > open ? name.substr(open + 1, close - open - 1)
                                                           : name;
        if (r > 0) free_slots_[std::size_t(r)] = s.threads + kSpareSlots;
        if (r > 0) total_slots_ += s.threads + kSpareSlots;
    }
    comm_ = std::thread([this] { communicate(); });
}

BatchFarm::~BatchFarm() {
    try {
        stop();
    } catch (...) {
        // Stopping failed in MPI itself; the job's end (MPI_Finalize or the launcher) follows.
    }
}

OffloadBatch BatchFarm::offloader() {
    return [this](const float* x, const float* y, std::size_t n, float cell, Vec3* out,
                  WaveCounters& counters) { return shade(x, y, n, cell, out, counters); };
}

bool BatchFarm::shade(const float* x, const float* y, std::size_t n, float cell, Vec3* out,
                      WaveCounters& counters) {
    if (failed_) {
        const std::lock_guard lock(mutex_);
        throw Error(failure_);
    }
    if (in_flight_.fetch_add(1) >= total_slots_) {
        --in_flight_;
        const Clock::time_point start = Clock::now();
        WaveCounters here;
        shade_batch(world_, settings_, x, y, n, cell, out, here);
        const double busy = seconds_since(start);
        counters.shadow += here.shadow;
        counters.reflection += here.reflection;
        counters.refraction += here.refraction;
        const std::lock_guard lock(mutex_);
        RankStats& s = stats_.ranks[0];
        ++s.batches, s.samples += n, s.shadow += here.shadow, s.reflection += here.reflection,
            s.refraction += here.refraction, s.busy_seconds += busy;
        return true;
    }
    Pending p{x, y, n, cell, out, &counters, {}, false};
    tbb::task::suspend([&](tbb::task::suspend_point tag) {
        p.tag = tag;
        {
            const std::lock_guard lock(mutex_);
            // Checked under the lock fail_all takes: a batch is either queued before a failure
            // (and resumed by it) or not queued at all.
            if (!failed_) {
                submitted_.push_back(&p);
                wake_.notify_one();
                return;
            }
            p.failed = true;
        }
        --in_flight_;
        tbb::task::resume(tag);
    });
    if (p.failed) {
        const std::lock_guard lock(mutex_);
        throw Error(failure_);
    }
    return true;
}

void BatchFarm::fail_all(const std::string& error) {
    // Caller holds no lock. Every waiting task resumes and throws the error.
    std::deque<Pending*> waiting;
    {
        const std::lock_guard lock(mutex_);
        if (failure_.empty()) failure_ = error;
        failed_ = true;
        waiting.swap(submitted_);
    }
    for (Pending* p : waiting) {
        p->failed = true;
        --in_flight_;
        tbb::task::resume(p->tag);
    }
}

void BatchFarm::communicate() {
    const MPI_Comm comm = channel_->comm();
    std::map<std::uint64_t, std::pair<Pending*, int>> outstanding; // id: batch, rank
    std::uint64_t next_id = 0;
    Outbox outbox;
    std::vector<char> buf;
    double busy = 0.0;
    std::uint64_t received = 0;
    std::deque<Pending*> batches;
    auto fail = [&](const std::string& error) {
        for (Pending* p : batches) {
            p->failed = true;
            --in_flight_;
            tbb::task::resume(p->tag);
        }
        batches.clear();
        for (auto& [id, entry] : outstanding) {
            entry.first->failed = true;
            --in_flight_;
            tbb::task::resume(entry.first->tag);
        }
        outstanding.clear();
        fail_all(error);
    };
    Backoff backoff;
    try {
        for (;;) {
            bool stopping = false;
            {
                std::unique_lock lock(mutex_);
                if (submitted_.empty() && !stopping_) wake_.wait_for(lock, backoff.next());
                batches.swap(submitted_);
                stopping = stopping_;
            }
            const Clock::time_point start = Clock::now();
            bool active = !batches.empty();
            if (failed_) { // after a failure: resume them with the error
                for (Pending* p : batches) {
                    p->failed = true;
                    --in_flight_;
                    tbb::task::resume(p->tag);
                }
                batches.clear();
            }
            while (!batches.empty()) {
                Pending* p = batches.front();
                batches.pop_front();
                int to = 1;
                for (int r = 2; r < job_.size(); ++r)
                    if (free_slots_[std::size_t(r)] > free_slots_[std::size_t(to)]) to = r;
                --free_slots_[std::size_t(to)];
                const std::uint64_t id = next_id++;
                outstanding[id] = {p, to};
                std::vector<char> msg;
                msg.reserve(sizeof(BatchHeader) + 2 * p->n * sizeof(float));
                put(msg, BatchHeader{id, std::uint32_t(p->n), p->cell});
                put(msg, p->x, p->n);
                put(msg, p->y, p->n);
                outbox.send(comm, to, kBatch, std::move(msg));
            }
            Incoming from;
            while (poll(comm, buf, from)) {
                active = true;
                received += buf.size();
                Reader in(buf);
                if (from.tag == kFailed) {
                    fail(stats_.ranks[std::size_t(from.source)].host.empty()
                             ? in.rest()
                             : "rank " + std::to_string(from.source) + " (" +
                                   stats_.ranks[std::size_t(from.source)].host + "): " + in.rest());
                    continue;
                }
                if (from.tag != kResult) continue;
                const auto h = in.get<ResultHeader>();
                ++free_slots_[std::size_t(from.source)];
                {
                    const std::lock_guard lock(mutex_);
                    RankStats& s = stats_.ranks[std::size_t(from.source)];
                    ++s.batches, s.samples += h.n, s.shadow += h.shadow,
                        s.reflection += h.reflection, s.refraction += h.refraction,
                        s.busy_seconds += h.busy_seconds;
                }
                const auto it = outstanding.find(h.id);
                if (it == outstanding.end()) continue; // a batch given up after a failure
                Pending* p = it->second.first;
                outstanding.erase(it);
                if (h.n != p->n) throw Error("MPI: a result's size differs from its batch's");
                in.get(p->out, p->n);
                p->counters->shadow += h.shadow;
                p->counters->reflection += h.reflection;
                p->counters->refraction += h.refraction;
                --in_flight_;
                tbb::task::resume(p->tag);
            }
            outbox.progress();
            backoff.update(active);
            busy += seconds_since(start);
            if (stopping && outstanding.empty()) break;
        }
        for (int r = 1; r < job_.size(); ++r) outbox.send(comm, r, kStop, {});
        outbox.flush();
    } catch (const std::exception& e) {
        fail(e.what());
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
    wake_.notify_one();
    comm_.join();
}

FarmStats BatchFarm::stats() const {
    const std::lock_guard lock(mutex_);
    return stats_;
}

// ---- the other ranks ----

namespace {

struct Work {
    BatchHeader header;
    std::vector<float> x, y;
};

} // namespace

bool serve_batches(Job& job, const World& world, const RenderSettings& settings, int threads) {
    const Channel channel(job.comm());
    job.gather(std::int64_t(threads));
    job.gather(job.name());
    std::mutex mutex;
    std::condition_variable work_ready, done_ready;
    std::deque<Work> work;
    std::deque<std::pair<Tag, std::vector<char>>> done;
    bool closed = false;
    std::string comm_error;

    std::thread comm([&] {
        const MPI_Comm c = channel.comm();
        Outbox outbox;
        std::vector<char> buf;
        Backoff backoff;
        try {
            for (bool stop = false; !stop;) {
                std::deque<std::pair<Tag, std::vector<char>>> out;
                {
                    std::unique_lock lock(mutex);
                    if (done.empty()) done_ready.wait_for(lock, backoff.next());
                    out.swap(done);
                }
                bool active = !out.empty();
                for (auto& [tag, bytes] : out) outbox.send(c, 0, tag, std::move(bytes));
                Incoming from;
                while (!stop && poll(c, buf, from)) {
                    active = true;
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
                backoff.update(active);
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
            std::vector<Vec3> colours;
            for (;;) {
                Work w;
                {
                    std::unique_lock lock(mutex);
                    work_ready.wait(lock, [&] { return closed || !work.empty(); });
                    if (work.empty()) return;
                    w = std::move(work.front());
                    work.pop_front();
                }
                std::vector<char> msg;
                Tag tag = kResult;
                try {
                    const Clock::time_point start = Clock::now();
                    colours.resize(w.header.n);
                    WaveCounters counters;
                    shade_batch(world, settings, w.x.data(), w.y.data(), w.x.size(), w.header.cell,
                                colours.data(), counters);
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
                done_ready.notify_one();
            }
        },
        tbb::simple_partitioner());
    comm.join();
    if (!comm_error.empty()) throw Error(comm_error);
    return !failed;
}

} // namespace pips::mpi
