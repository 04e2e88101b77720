#pragma once
// The MPI job the tests in tests/mpi/ share (one MPI_Init per process).

#include "core/mpi/job.h"

namespace pips::test {

mpi::Job& mpi_job();

} // namespace pips::test
