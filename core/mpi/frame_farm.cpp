#include "core/mpi/frame_farm.h"

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "core/mpi/message.h"

namespace pips::mpi {

namespace {

struct FrameHeader {
    std::int32_t number, width, height;
    std::int32_t levels;
    std::uint64_t camera, shadow, reflection, refraction, samples;
    std::uint32_t max_spp;
    double mean_spp, seconds;
};

std::vector<char> pack(const Frame& f) {
    const RenderReport& r = f.report;
    std::vector<char> msg;
    put(msg, FrameHeader{f.number, f.image.width, f.image.height, r.levels, r.camera_rays,
                         r.shadow_rays, r.reflection_rays, r.refraction_rays, r.samples, r.max_spp,
                         r.mean_spp, r.seconds});
    put(msg, f.image.rgb.data(), f.image.rgb.size());
    put(msg, r.spp_histogram.data(), r.spp_histogram.size());
    return msg;
}

Frame unpack(const std::vector<char>& msg, int rank) {
    Reader in(msg);
    const auto h = in.get<FrameHeader>();
    if (h.width < 1 || h.height < 1) throw Error("MPI: a frame of no size");
    Frame f;
    f.number = h.number;
    f.rank = rank;
    f.image = Image(h.width, h.height);
    in.get(f.image.rgb.data(), f.image.rgb.size());
    RenderReport& r = f.report;
    r.levels = h.levels, r.camera_rays = h.camera, r.shadow_rays = h.shadow;
    r.reflection_rays = h.reflection, r.refraction_rays = h.refraction, r.samples = h.samples;
    r.max_spp = h.max_spp, r.mean_spp = h.mean_spp, r.seconds = h.seconds;
    r.spp_histogram.assign(kSppBins, 0);
    in.get(r.spp_histogram.data(), r.spp_histogram.size());
    return f;
}

std::string rank_name(int rank, const std::vector<std::string>& names) {
    return std::size_t(rank) < names.size() ? names[std::size_t(rank)]
                                            : "rank " + std::to_string(rank);
}

} // namespace

void farm_frames(Job& job, int frames, const RenderFrame& render_frame,
                 const std::function<void(Frame&&)>& done) {
    const Channel channel(job.comm());
    const std::vector<std::string> names = job.gather(job.name());
    std::atomic<int> next{0};
    std::mutex mutex;
    std::condition_variable arrived;
    std::deque<Frame> received;
    std::string failure;
    bool finishing = false; // rank 0 is done: hand out nothing more, stop who asks
    std::atomic<bool> failed{false};

    std::thread comm([&] {
        const MPI_Comm c = channel.comm();
        Outbox outbox;
        std::vector<char> buf;
        Backoff backoff(250, 4000);
        int stopped = 0; // ranks told to stop, or gone after a failure
        auto fail = [&](const std::string& error) {
            const std::lock_guard lock(mutex);
            if (failure.empty()) failure = error;
            failed = true;
            arrived.notify_all();
        };
        try {
            while (stopped < job.size() - 1) {
                {
                    std::unique_lock lock(mutex);
                    arrived.wait_for(lock, backoff.next());
                }
                bool active = false;
                Incoming from;
                while (poll(c, buf, from)) {
                    active = true;
                    if (from.tag == kFailed) {
                        fail(rank_name(from.source, names) + ": " + Reader(buf).rest());
                        ++stopped; // it has left
                    } else if (from.tag == kFrameDone) {
                        Frame f = unpack(buf, from.source);
                        const std::lock_guard lock(mutex);
                        received.push_back(std::move(f));
                        arrived.notify_all();
                    } else if (from.tag == kWantFrame) {
                        bool stop;
                        {
                            const std::lock_guard lock(mutex);
                            stop = finishing || failed;
                        }
                        const int f = stop ? frames : next++;
                        if (f < frames) {
                            std::vector<char> msg;
                            put(msg, std::int32_t(f));
                            outbox.send(c, from.source, kFrame, std::move(msg));
                        } else {
                            outbox.send(c, from.source, kStop, {});
                            ++stopped;
                        }
                    }
                }
                outbox.progress();
                backoff.update(active);
            }
            outbox.flush();
        } catch (const std::exception& e) {
            fail(e.what());
        }
        const std::lock_guard lock(mutex);
        finishing = true;
        arrived.notify_all();
    });

    std::string error;
    int written = 0;
    auto deliver = [&] {
        for (;;) {
            Frame f;
            {
                const std::lock_guard lock(mutex);
                if (received.empty()) return;
                f = std::move(received.front());
                received.pop_front();
            }
            done(std::move(f));
            ++written;
        }
    };
    try {
        for (int f; !failed && (f = next++) < frames;) {
            done(render_frame(f));
            ++written;
            deliver();
        }
        // The others' last frames.
        for (;;) {
            deliver();
            std::unique_lock lock(mutex);
            if (failed || written >= frames) break;
            arrived.wait(lock, [&] { return failed || !received.empty(); });
        }
    } catch (const std::exception& e) {
        error = e.what();
    }
    {
        const std::lock_guard lock(mutex);
        finishing = true;
        if (error.empty()) error = failure;
    }
    comm.join();
    if (error.empty()) error = failure;
    if (!error.empty()) throw Error(error);
}

bool serve_frames(Job& job, const RenderFrame& render_frame) {
    const Channel channel(job.comm());
    job.gather(job.name());
    const MPI_Comm c = channel.comm();
    Outbox outbox;
    std::vector<char> buf;
    outbox.send(c, 0, kWantFrame, {});
    for (;;) {
        // Waiting for the answer: polled, so that the wait takes no core.
        Incoming from;
        Backoff backoff(250, 4000);
        while (!poll(c, buf, from)) {
            outbox.progress();
            std::this_thread::sleep_for(backoff.next());
            backoff.update(false);
        }
        if (from.tag == kStop) break;
        if (from.tag != kFrame) continue;
        const int number = Reader(buf).get<std::int32_t>();
        try {
            Frame f = render_frame(number);
            outbox.send(c, 0, kFrameDone, pack(f));
            outbox.send(c, 0, kWantFrame, {});
        } catch (const std::exception& e) {
            const std::string what = e.what();
            outbox.send(c, 0, kFailed, std::vector<char>(what.begin(), what.end()));
            outbox.flush();
            return false;
        }
    }
    outbox.flush();
    return true;
}

} // namespace pips::mpi
