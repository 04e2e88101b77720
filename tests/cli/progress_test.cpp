// cli/progress.h: the progress line says how far a render is and how fast it goes, in the
// summary line's units.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <regex>
#include <string>

#include "cli/progress.h"
#include "core/render/render.h"
#include "scene/builtin.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("the progress text gives the level, share done, rate and time left", "[cli][progress]") {
    SamplingProgress p;
    p.level = 11, p.levels = 13, p.samples = 500000, p.expected = 1000000, p.rays = 4000000;
    CHECK(cli::progress_text(p, 2.0) ==
          "level 12/13,  50%, 0.50M samples, 2.00 Mrays/s, 2.0 s, 2.0 s left");
    // Done: no time left shown; an estimate below the samples done reads as done.
    p.samples = 1200000;
    CHECK(cli::progress_text(p, 3.0) == "level 12/13, 100%, 1.20M samples, 1.33 Mrays/s, 3.0 s");
    // Nothing done yet: no rate, no estimate of the time left.
    p.samples = 0, p.rays = 0;
    CHECK(cli::progress_text(p, 0.0) == "level 12/13,   0%, 0.00M samples, 0.00 Mrays/s, 0.0 s");
}

TEST_CASE("a render's last progress line reaches 100% at the summary's rays per second",
          "[cli][progress]") {
    const World world = scene::builtin_scene("test");
    RenderSettings s;
    // Large enough (about 0.13 s on two cores) that a thread descheduled on a loaded machine
    // between the last batch and the summary's clock costs a few per cent, not the 10 % allowed.
    s.sampling.width = 320, s.sampling.height = 240;
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* out = open_memstream(&text, &size);
    REQUIRE(out);
    RenderReport report;
    std::string last;
    std::uint64_t most_rays = 0; // the most rays any progress report counted
    {
        cli::ProgressLine line(true, out, std::chrono::milliseconds(0));
        std::uint64_t calls = 0, last_expected = 0, last_samples = 0;
        render(world, s, &report, {}, [&](const SamplingProgress& p) {
            line.update(p);
            static std::mutex m;
            const std::lock_guard lock(m);
            ++calls;
            if (p.samples >= last_samples) last_samples = p.samples, last_expected = p.expected;
            most_rays = std::max(most_rays, p.rays);
        });
        last = line.last();
        CHECK(calls == report.batches);
        // The estimate is exact once the last level is decided.
        CHECK(last_samples == report.samples);
        CHECK(last_expected == report.samples);
    }
    std::fclose(out);
    const std::string all(text, size);
    std::free(text);
    INFO(last);
    CHECK(all.find("\rpips render: level 1/") != std::string::npos);
    CHECK(last.find("100%") != std::string::npos);
    std::smatch m;
    REQUIRE(std::regex_search(last, m, std::regex(R"(([0-9.]+) Mrays/s)")));
    const double shown = std::stod(m[1]);
    const std::uint64_t rays =
        report.camera_rays + report.shadow_rays + report.reflection_rays + report.refraction_rays;
    // The rate's rays are the summary's, exactly: every batch counts its rays before it reports.
    CHECK(most_rays == rays);
    // Same rays over the same clock, read before the summary's: never slower, and only by the
    // work after the last batch faster.
    const double summary = double(rays) / report.seconds * 1e-6;
    CHECK(shown >= summary - 0.005);
    CHECK(shown == Approx(summary).epsilon(0.10));
}

TEST_CASE("a progress report counted before the line's last one leaves the line alone",
          "[cli][progress]") {
    // Two threads: the one that finished the last batch draws 100%, then the other's earlier
    // count arrives.
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* out = open_memstream(&text, &size);
    REQUIRE(out);
    {
        cli::ProgressLine line(true, out, std::chrono::milliseconds(0));
        SamplingProgress p;
        p.level = 3, p.levels = 4, p.expected = 100, p.rays = 1000;
        p.samples = 100;
        line.update(p);
        p.samples = 91;
        line.update(p);
        CHECK(line.last().find("100%") != std::string::npos);
        p.samples = 150, p.expected = 200; // a later count moves it on again
        line.update(p);
        CHECK(line.last().find(" 75%") != std::string::npos);
    }
    std::fclose(out);
    std::free(text);
}
