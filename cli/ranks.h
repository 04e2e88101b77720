#pragma once
// pips render and pips animate under mpirun: the parts of the command line that talk to the other
// ranks (core/mpi/). Without MPI in the build (PIPS_MPI off), start_job returns null and pips
// runs alone, as it does when no launcher started it.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/render/render.h"
#include "scene/compile.h"

namespace pips::mpi {
class Job;
}

namespace pips::cli {

struct JobHandle;

/// This process's rank as an MPI launcher's environment says (Open MPI's mpirun, PMIx or PMI
/// launchers such as Slurm's srun); 0 without one. For choices made while parsing arguments:
/// only rank 0 checks that output folders exist.
int launcher_rank();

/// The MPI job when an MPI launcher started this process, else null.
std::shared_ptr<JobHandle> start_job();
int job_rank(const JobHandle& job);
int job_size(const JobHandle& job);
/// Collective: empty when every rank's error is empty, else the first failing rank's, named.
std::string job_agree(JobHandle& job, const std::string& error);
/// Collective: an error unless this rank's fingerprint of the settings is rank 0's.
std::string check_same_settings(JobHandle& job, const std::string& fingerprint);

/// One rank's share of an MPI render.
struct RankLine {
    int rank;
    std::string host;
    int threads;
    std::uint64_t batches, samples, rays;
    double busy_seconds;
};

/// Rank 0: renders with the other ranks shading batches (mpi::BatchFarm); their shares go to
/// ranks, the farm's traffic to farm_line.
Image render_on_ranks(JobHandle& job, const World& world, const RenderSettings& settings,
                      int threads, RenderReport* report, const LevelImage& preview,
                      const SampleProgress& progress, std::vector<RankLine>& ranks,
                      std::string& farm_line);
/// Every other rank: shades what rank 0 sends; false when a batch failed.
bool serve(JobHandle& job, const World& world, const RenderSettings& settings, int threads);

/// Rank 0 of a job: prints the error as main would ("pips: ERROR") and returns exit code 1, so
/// that the message is out before the job ends (MPI_Finalize waits for every rank, and a rank
/// that failed is only let go then).
int fail_job(JobHandle& job, const std::string& error);

/// A frame of an animation, rendered by some rank.
struct RenderedFrame {
    int number = 0;
    int rank = 0;
    Image image;
    RenderReport report;
};
/// Rank 0: frames on demand over the ranks (mpi::farm_frames); throws pips::Error with the first
/// failing rank's error.
void farm_frames(JobHandle& job, int frames, const std::function<RenderedFrame(int)>& render,
                 const std::function<void(RenderedFrame&&)>& done);
/// Every other rank: renders the frames rank 0 hands out; false when one failed.
bool serve_frames(JobHandle& job, const std::function<RenderedFrame(int)>& render);

/// Collective: rank 0 reads the scene file and all it names and broadcasts them; every rank
/// compiles the scene from those bytes. Rank 0's failure to read throws there and, as "rank 0
/// could not read the scene", on the others.
World broadcast_scene(JobHandle& job, const std::string& path, const scene::WarningSink& warn,
                      const scene::CompileOptions& options);

} // namespace pips::cli
