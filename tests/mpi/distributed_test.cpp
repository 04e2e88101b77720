// core/mpi/: stills and animations across ranks give the single process's images, bit for bit.
// Run under mpirun with 2 and 3 ranks (tests/CMakeLists.txt); with 1 rank they check the farms
// with nobody to farm out to.

#include <cstring>
#include <mutex>

#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/mpi/batch_farm.h"
#include "core/mpi/frame_farm.h"
#include "scene/builtin.h"
#include "tests/mpi/mpi_test_job.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

bool same_bits(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size() &&
           std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

/// Renders across the job (rank 0) or serves it (the others); rank 0 gets the image and stats.
Image render_across(const World& world, const RenderSettings& settings, int threads,
                    mpi::FarmStats* stats, RenderReport* report) {
    mpi::Job& job = test::mpi_job();
    if (job.rank() != 0) {
        REQUIRE(mpi::serve_batches(job, mpi::render_batches_with(world, settings), threads));
        return {};
    }
    RenderSettings shared = settings;
    mpi::BatchFarm farm(job, threads);
    shared.offload = &farm.offload();
    // Rank 0's threads: an arena of that many.
    tbb::task_arena arena(threads);
    Image image = arena.execute([&] { return render(world, shared, report); });
    farm.stop();
    *stats = farm.stats(*report);
    return image;
}

/// Rank 0: every other rank's verdict on its own part (gathered; 1 when its checks held), so
/// that a rank whose part went wrong fails the test where it is reported. Collective.
void check_every_rank(mpi::Job& job, bool mine, const std::string& what) {
    const std::vector<std::int64_t> verdicts = job.gather(std::int64_t(mine ? 1 : 0));
    if (job.rank() != 0) return;
    REQUIRE(verdicts.size() == std::size_t(job.size()));
    for (int r = 1; r < job.size(); ++r) {
        INFO("rank " << r << ": " << what);
        CHECK(verdicts[std::size_t(r)] == 1);
    }
}

} // namespace

TEST_CASE("a still across ranks is the single process's image, bit for bit", "[mpi]") {
    mpi::Job& job = test::mpi_job();
    // Adaptive sampling down to 64 spp with small tiles: many batches, and refinement decisions
    // at every tile border read samples other ranks shaded.
    const char* scene = GENERATE("houseofcards", "jack-die", "test");
    const int threads = GENERATE(1, 2);
    const World world = scene::builtin_scene(scene);
    RenderSettings settings;
    settings.sampling.width = 96, settings.sampling.height = 72;
    settings.sampling.spp_min = 1, settings.sampling.spp_max = 64;
    settings.sampling.tile = 4;
    settings.sampling.seed = 7;
    mpi::FarmStats stats;
    RenderReport across_report;
    const Image across = render_across(world, settings, threads, &stats, &across_report);
    if (job.rank() != 0) return;
    INFO(scene << ", " << job.size() << " ranks, " << threads << " threads on rank 0");
    pips::test::require_finite(across);
    RenderReport alone_report;
    const Image alone = render(world, settings, &alone_report);
    CHECK(same_bits(across, alone));
    CHECK(across_report.samples == alone_report.samples);
    CHECK(across_report.shadow_rays == alone_report.shadow_rays);
    CHECK(across_report.reflection_rays == alone_report.reflection_rays);
    CHECK(across_report.refraction_rays == alone_report.refraction_rays);
    // Every rank did some of it, and the ranks' shares add up to the whole.
    REQUIRE(stats.ranks.size() == std::size_t(job.size()));
    std::uint64_t samples = 0, shadow = 0;
    for (const mpi::RankStats& r : stats.ranks) {
        INFO("rank " << r.rank);
        CHECK(r.batches > 0);
        samples += r.samples, shadow += r.shadow;
    }
    CHECK(samples == alone_report.samples);
    CHECK(shadow == alone_report.shadow_rays);
}

TEST_CASE("frames across ranks are the single process's frames", "[mpi]") {
    mpi::Job& job = test::mpi_job();
    const World worlds[3] = {scene::builtin_scene("test"), scene::builtin_scene("jack-die"),
                             scene::builtin_scene("spread")};
    RenderSettings settings;
    settings.sampling.width = 64, settings.sampling.height = 48;
    settings.sampling.spp_max = 16;
    const mpi::RenderFrame frame = [&](int f) {
        mpi::Frame out;
        out.number = f;
        out.rank = job.rank();
        out.image = render(worlds[f], settings, &out.report);
        return out;
    };
    if (job.rank() != 0) {
        REQUIRE(mpi::serve_frames(job, frame));
        return;
    }
    std::vector<mpi::Frame> got;
    mpi::farm_frames(job, 3, frame, [&](mpi::Frame&& f) { got.push_back(std::move(f)); });
    REQUIRE(got.size() == 3);
    bool seen[3] = {false, false, false};
    for (const mpi::Frame& f : got) {
        REQUIRE(f.number >= 0);
        REQUIRE(f.number < 3);
        CHECK(!seen[f.number]);
        seen[f.number] = true;
        pips::test::require_finite(f.image);
        RenderReport report;
        CHECK(same_bits(f.image, render(worlds[f.number], settings, &report)));
        CHECK(f.report.samples == report.samples);
        CHECK(f.report.shadow_rays == report.shadow_rays);
        CHECK(f.report.spp_histogram == report.spp_histogram);
    }
}

TEST_CASE("a rank that fails to shade ends the still with its message on rank 0", "[mpi]") {
    mpi::Job& job = test::mpi_job();
    const World world = scene::builtin_scene("test");
    RenderSettings settings;
    settings.sampling.width = 64, settings.sampling.height = 48;
    settings.sampling.tile = 4;
    if (job.size() == 1) {
        // Nobody to fail: the farm with no one to hand batches to renders the single process's
        // image, and the job goes on.
        mpi::BatchFarm farm(job, 1);
        RenderSettings shared = settings;
        shared.offload = &farm.offload();
        Image image;
        CHECK_NOTHROW(image = render(world, shared));
        farm.stop();
        pips::test::require_finite(image);
        CHECK(same_bits(image, render(world, settings)));
        CHECK(job.agree("").empty());
        return;
    }
    const bool breaks = job.rank() == job.size() - 1;
    if (job.rank() != 0) {
        // The last rank fails on its third batch; the others shade.
        int batches = 0;
        std::mutex m;
        const mpi::BatchShader shade = [&](const float* x, const float* y, std::size_t n,
                                           float cell, Shaded* out, WaveCounters& counters) {
            {
                const std::lock_guard lock(m);
                if (++batches == 3 && breaks) throw Error("out of paint");
            }
            shade_batch(world, settings, x, y, n, cell, out, counters);
        };
        const bool served = mpi::serve_batches(job, shade, 1);
        CHECK(served == !breaks);
        // The failing rank got as far as the batch that threw (it may shade more that were
        // already queued before rank 0 closes the farm).
        if (breaks) CHECK(batches >= 3);
        const bool agreed = job.agree("").empty();
        CHECK(agreed);
        check_every_rank(job, served == !breaks && (!breaks || batches >= 3) && agreed,
                         "served to the end, or failed on its third batch");
        return;
    }
    RenderSettings shared = settings;
    mpi::BatchFarm farm(job, 1);
    shared.offload = &farm.offload();
    CHECK_THROWS_WITH(render(world, shared),
                      Catch::Contains("rank " + std::to_string(job.size() - 1)) &&
                          Catch::Contains("out of paint"));
    // Rank 0 shades on alone after the failure until the level ends; then the farm stops and
    // the job goes on.
    farm.stop();
    CHECK(job.agree("").empty());
    check_every_rank(job, true, "served to the end, or failed on its third batch");
}

TEST_CASE("a rank's error ends the render with that rank's message on rank 0", "[mpi]") {
    mpi::Job& job = test::mpi_job();
    RenderSettings settings;
    settings.sampling.width = 32, settings.sampling.height = 24;
    // The last rank renders a frame that throws; rank 0 must get its message, not hang. With one
    // rank that is rank 0 itself, whose own error ends the farm.
    const int last = job.size() - 1;
    std::vector<std::string> non_finite; // rank 0's frames with a NaN or inf, and where
    const mpi::RenderFrame frame = [&](int f) -> mpi::Frame {
        if (job.rank() == last) throw Error("cannot render frame " + std::to_string(f));
        mpi::Frame out;
        out.number = f;
        out.image = render(scene::builtin_scene("test"), settings, &out.report);
        const std::string bad = pips::test::first_non_finite(out.image);
        if (!bad.empty()) non_finite.push_back("frame " + std::to_string(f) + ": " + bad);
        return out;
    };
    if (job.rank() != 0) {
        const bool served = mpi::serve_frames(job, frame);
        CHECK(served == (job.rank() != last));
        const bool agreed = job.agree("").empty();
        CHECK(agreed);
        CHECK(non_finite.empty());
        check_every_rank(job, served == (job.rank() != last) && agreed && non_finite.empty(),
                         "served to the end (the last rank: failed on a frame)");
        return;
    }
    // Enough frames that the failing rank surely asks for one.
    CHECK_THROWS_WITH(mpi::farm_frames(job, 200, frame, [](mpi::Frame&&) {}),
                      (job.size() == 1 ? Catch::Contains("cannot render frame 0")
                                       : Catch::Contains("rank " + std::to_string(last))) &&
                          Catch::Contains("cannot render frame"));
    for (const std::string& bad : non_finite) FAIL_CHECK(bad);
    // And the job goes on: the next collective step works.
    CHECK(job.agree("").empty());
    check_every_rank(job, true, "served to the end (the last rank: failed on a frame)");
}

TEST_CASE("agree names the first failing rank", "[mpi]") {
    mpi::Job& job = test::mpi_job();
    const std::string mine = job.rank() >= 1 ? "broken on " + std::to_string(job.rank()) : "";
    const std::string agreed = job.agree(mine);
    if (job.size() == 1) {
        CHECK(agreed.empty());
    } else if (job.rank() == 0) {
        CHECK(agreed.find("rank 1 (") == 0);
        CHECK(agreed.find("broken on 1") != std::string::npos);
    } else {
        CHECK(agreed == "rank 1 failed");
    }
    std::string bytes = job.rank() == 0 ? std::string(3000000, 'x') + "end" : "";
    job.broadcast(bytes);
    CHECK(bytes.size() == 3000003);
    CHECK(bytes.substr(bytes.size() - 3) == "end");
}
