#pragma once
// An MPI job: pips started by mpirun (or srun) as one of several ranks. Rank 0 reads the
// settings' outputs, hands out the work and writes the image; every rank renders with its own
// TBB pool. Messages between ranks go through one communication thread per rank (MPI at
// MPI_THREAD_SERIALIZED: never two calls at once).

#include <cstdint>
#include <string>
#include <vector>

#include <mpi.h>

namespace pips::mpi {

/// Whether this process was started by an MPI launcher: Open MPI's mpirun sets
/// OMPI_COMM_WORLD_SIZE, PMIx launchers (Slurm's srun) PMIX_RANK. Without one, pips does not
/// initialise MPI at all and runs as before.
bool launched();

class Job {
public:
    /// MPI_Init_thread at MPI_THREAD_SERIALIZED; throws pips::Error when the library offers less.
    Job();
    ~Job();
    Job(const Job&) = delete;
    Job& operator=(const Job&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    /// "rank R (HOST)", for messages about this rank.
    std::string name() const;
    /// The communicator of pips' messages (a duplicate of MPI_COMM_WORLD).
    MPI_Comm comm() const { return comm_; }

    /// Collective: every rank says how its step went (empty: fine). Returns empty when every
    /// rank succeeded, else the lowest failing rank's error, prefixed with that rank's name
    /// when it is not rank 0's own.
    std::string agree(const std::string& error);
    /// Collective: rank 0's bytes to every rank (any size).
    void broadcast(std::string& bytes);
    /// Collective: every rank's value, on rank 0 (elsewhere empty).
    std::vector<std::int64_t> gather(std::int64_t value);
    /// Collective: every rank's text, on rank 0 (elsewhere empty).
    std::vector<std::string> gather(const std::string& text);

private:
    int rank_ = 0, size_ = 1;
    std::string host_;
    MPI_Comm comm_ = MPI_COMM_NULL;
};

} // namespace pips::mpi
