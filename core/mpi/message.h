#pragma once
// The messages of pips' communication threads: tagged byte buffers, sent without blocking and
// polled for, so that a thread waiting for work sleeps instead of spinning in the MPI library.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <list>
#include <string>
#include <vector>

#include <mpi.h>

namespace pips::mpi {

enum Tag : int {
    kBatch = 1,     ///< rank 0 to a rank: samples to shade (BatchFarm)
    kResult = 2,    ///< a rank to rank 0: their colours and ray counts
    kFailed = 3,    ///< a rank to rank 0: the error that stopped it (text)
    kStop = 4,      ///< rank 0 to a rank: no more work
    kFrame = 5,     ///< rank 0 to a rank: a frame to render (FrameFarm)
    kFrameDone = 6, ///< a rank to rank 0: the frame's image and counts
    kWantFrame = 7, ///< a rank to rank 0: ready for a(nother) frame
};

/// A communicator of its own for one farm's messages (MPI_Comm_dup of the job's: collective),
/// so that a rank already sending for the next farm is never heard by the last one's thread.
class Channel {
public:
    explicit Channel(MPI_Comm of);
    ~Channel();
    Channel(const Channel&) = delete;
    Channel& operator=(const Channel&) = delete;
    MPI_Comm comm() const { return comm_; }

private:
    MPI_Comm comm_ = MPI_COMM_NULL;
};

/// Throws pips::Error("MPI: WHAT failed: REASON") unless code is MPI_SUCCESS.
void check(int code, const char* what);

/// Appends the bytes of a trivially copyable value (or n of them) to a buffer, and reads them
/// back in order.
template <class T>
void put(std::vector<char>& buf, const T* values, std::size_t n = 1) {
    const std::size_t at = buf.size();
    buf.resize(at + n * sizeof(T));
    if (n) std::memcpy(buf.data() + at, values, n * sizeof(T));
}
template <class T>
void put(std::vector<char>& buf, const T& value) {
    put(buf, &value, 1);
}
class Reader {
public:
    explicit Reader(const std::vector<char>& buf) : buf_(buf) {}
    /// Throws pips::Error when fewer than n values remain (a malformed message).
    template <class T>
    void get(T* values, std::size_t n = 1) {
        need(n * sizeof(T));
        if (n) std::memcpy(values, buf_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
    }
    template <class T>
    T get() {
        T v;
        get(&v, 1);
        return v;
    }
    std::string rest() const { return std::string(buf_.data() + at_, buf_.size() - at_); }

private:
    void need(std::size_t bytes) const;
    const std::vector<char>& buf_;
    std::size_t at_ = 0;
};

/// Sends in flight: each buffer lives until its send completes.
class Outbox {
public:
    void send(MPI_Comm comm, int to, Tag tag, std::vector<char> bytes);
    /// Drops the sends that have completed; true when none is left.
    bool progress();
    /// Waits for every send (polling, with short sleeps).
    void flush();
    std::uint64_t bytes() const { return bytes_; }

private:
    struct Send {
        MPI_Request request;
        std::vector<char> bytes;
    };
    std::list<Send> sends_;
    std::uint64_t bytes_ = 0;
};

/// A message, if one has arrived (MPI_Iprobe, then MPI_Recv of it into buf).
struct Incoming {
    int source = -1;
    int tag = 0;
};
bool poll(MPI_Comm comm, std::vector<char>& buf, Incoming& from);

/// Sleeps a little: how a communication thread waits when nothing is happening.
void nap();

/// How long a communication thread sleeps between polls for messages: `least` after something
/// happened, doubling while nothing does, up to `most`. It sleeps in a condition variable
/// instead of blocking in MPI, whose waits spin: a spinning thread would take a core from its
/// rank's shading threads, which it shares the core with when a rank has one.
class Backoff {
public:
    Backoff(int least_us, int most_us) : least_(least_us), most_(most_us), us_(least_us) {}
    std::chrono::microseconds next() const { return std::chrono::microseconds(us_); }
    void update(bool active) { us_ = active ? least_ : std::min(2 * us_, most_); }

private:
    int least_, most_, us_;
};

} // namespace pips::mpi
