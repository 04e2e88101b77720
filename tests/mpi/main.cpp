// The MPI tests' entry point: every rank runs the same Catch2 session, so each test case is
// collective (rank 0 renders across the ranks and checks, the others serve it). Only rank 0
// reports; every rank's exit code counts (mpirun fails if any is non-zero).

#define CATCH_CONFIG_RUNNER
#include <cstdio>

#include "tests/mpi/mpi_test_job.h"

#include "catch2/catch.hpp"

namespace pips::test {

mpi::Job& mpi_job() {
    static mpi::Job job;
    return job;
}

} // namespace pips::test

int main(int argc, char** argv) {
    pips::mpi::Job& job = pips::test::mpi_job();
    if (job.rank() != 0 && !std::freopen("/dev/null", "w", stdout)) return 1;
    return Catch::Session().run(argc, argv);
}
