#include "core/mpi/job.h"

#include <algorithm>
#include <climits>
#include <cstdlib>

#include "core/error.h"
#include "core/mpi/message.h"

namespace pips::mpi {

namespace {

const char* env(const char* name) {
    const char* v = std::getenv(name);
    return v && *v ? v : nullptr;
}

} // namespace

bool launched() {
    return env("OMPI_COMM_WORLD_SIZE") || env("PMIX_RANK") || env("PMI_RANK");
}

Job::Job() {
    int provided = MPI_THREAD_SINGLE;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
    // Errors come back as codes (check turns them into pips::Error) instead of aborting inside
    // the library with its own message.
    MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    char host[MPI_MAX_PROCESSOR_NAME];
    int len = 0;
    MPI_Get_processor_name(host, &len);
    host_.assign(host, std::size_t(len));
    if (provided < MPI_THREAD_SERIALIZED)
        throw Error("MPI: the library offers thread level " + std::to_string(provided) +
                    ", pips needs MPI_THREAD_SERIALIZED");
}

Job::~Job() {
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
    MPI_Finalize();
}

std::string Job::name() const {
    return "rank " + std::to_string(rank_) + " (" + host_ + ")";
}

std::string Job::agree(const std::string& error) {
    const int mine = error.empty() ? INT_MAX : rank_;
    int first = INT_MAX;
    check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
    if (first == INT_MAX) return {};
    // The failing rank's message, to rank 0.
    std::string text = rank_ == first ? (rank_ == 0 ? error : name() + ": " + error) : "";
    if (first != 0) {
        if (rank_ == first) {
            check(MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, 0, comm_), "MPI_Send");
        } else if (rank_ == 0) {
            MPI_Status st;
            check(MPI_Probe(first, 0, comm_, &st), "MPI_Probe");
            int n = 0;
            MPI_Get_count(&st, MPI_CHAR, &n);
            text.resize(std::size_t(n));
            check(MPI_Recv(text.data(), n, MPI_CHAR, first, 0, comm_, MPI_STATUS_IGNORE),
                  "MPI_Recv");
        }
    }
    return rank_ == 0 ? text : std::string("rank " + std::to_string(first) + " failed");
}

void Job::broadcast(std::string& bytes) {
    std::uint64_t size = bytes.size();
    check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, comm_), "MPI_Bcast");
    bytes.resize(std::size_t(size));
    constexpr std::uint64_t kChunk = 1u << 30; // MPI counts are ints
    for (std::uint64_t at = 0; at < size; at += kChunk)
        check(MPI_Bcast(bytes.data() + at, int(std::min(kChunk, size - at)), MPI_CHAR, 0, comm_),
              "MPI_Bcast");
}

std::vector<std::int64_t> Job::gather(std::int64_t value) {
    std::vector<std::int64_t> all(rank_ == 0 ? std::size_t(size_) : 0);
    check(MPI_Gather(&value, 1, MPI_INT64_T, all.data(), 1, MPI_INT64_T, 0, comm_), "MPI_Gather");
    return all;
}

std::vector<std::string> Job::gather(const std::string& text) {
    const std::vector<std::int64_t> sizes = gather(std::int64_t(text.size()));
    std::vector<int> counts, offsets;
    std::string all;
    if (rank_ == 0) {
        for (std::int64_t s : sizes) {
            offsets.push_back(int(all.size()));
            counts.push_back(int(s));
            all.resize(all.size() + std::size_t(s));
        }
    }
    check(MPI_Gatherv(text.data(), int(text.size()), MPI_CHAR, all.data(), counts.data(),
                      offsets.data(), MPI_CHAR, 0, comm_),
          "MPI_Gatherv");
    std::vector<std::string> out;
    for (std::size_t r = 0; r < counts.size(); ++r)
        out.push_back(all.substr(std::size_t(offsets[r]), std::size_t(counts[r])));
    return out;
}

} // namespace pips::mpi
