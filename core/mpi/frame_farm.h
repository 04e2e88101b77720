#pragma once
// Animations across MPI ranks: frames on demand. Every rank, rank 0 included, takes the next
// frame number when it is free, renders the whole frame with its own TBB pool and, if it is not
// rank 0, sends the image back; rank 0 writes every frame. A fast rank takes more frames than a
// slow one, and each frame is the one a single process renders, bit for bit.

#include <functional>

#include "core/image/image.h"
#include "core/mpi/job.h"
#include "core/render/render.h"

namespace pips::mpi {

struct Frame {
    int number = 0;
    int rank = 0; ///< who rendered it
    Image image;  ///< RGB (other channels stay on the rank that rendered it)
    RenderReport report;
};

using RenderFrame = std::function<Frame(int number)>;

/// Rank 0: renders frames itself and receives the others' until all `frames` are done, calling
/// done(frame) on this thread for each, in the order they finish. Throws pips::Error with the
/// first failing rank's error (after every other rank has finished its frame and stopped).
/// Collective with serve_frames on the other ranks.
void farm_frames(Job& job, int frames, const RenderFrame& render_frame,
                 const std::function<void(Frame&&)>& done);

/// Every other rank: renders the frames rank 0 hands out until there are none left. An error
/// goes to rank 0 (which ends the job with it) and the function returns false.
bool serve_frames(Job& job, const RenderFrame& render_frame);

} // namespace pips::mpi
