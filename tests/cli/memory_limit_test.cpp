// Memory checked before work (core/io/memory.h, core/render/render_memory.h): under a real
// address-space limit (ulimit -v), a render too large for it fails at once with one line that
// says what it needs and what there is, and writes nothing; one that fits still renders.

#include <filesystem>
#include <regex>

#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

using namespace pips::test;

namespace {

/// pips with these arguments in `dir`, under `ulimit -v kib` (address space, KiB).
PipsResult run_pips_limited(const std::filesystem::path& dir, int kib, const std::string& args) {
    return run_command(dir, "ulimit -v " + std::to_string(kib) + " && '" + std::string(PIPS_EXE) +
                                "' " + args);
}

} // namespace

TEST_CASE("a render too large for the memory limit fails before work, saying how much",
          "[cli][memory]") {
    const auto dir = scratch_dir("memory_limit");
    std::filesystem::remove(dir / "big.png");
    // 6 GB of address space: the 16384x16384 film and sampler need about 27 GiB.
    const PipsResult r = run_pips_limited(dir, 6000000, "render test -W 16384 -H 16384 -o big.png");
    INFO(r.err);
    CHECK(r.code == 1);
    CHECK(line_count(r.err) == 1);
    std::smatch m;
    REQUIRE(std::regex_search(r.err, m,
                              std::regex("^pips: a 16384x16384 render up to 64 spp needs about "
                                         "([0-9.]+) GiB; ([0-9.]+) GiB are available\n$")));
    const double need = std::stod(m[1]), available = std::stod(m[2]);
    CHECK(need > 20.0); // 268M pixels at over 80 bytes each
    CHECK(need < 40.0);
    CHECK(available < 6.0); // the limit, less what the process has mapped
    CHECK_FALSE(std::filesystem::exists(dir / "big.png"));
}

TEST_CASE("a render that fits under the memory limit renders", "[cli][memory]") {
    const auto dir = scratch_dir("memory_limit");
    std::filesystem::remove(dir / "small.png");
    const PipsResult r = run_pips_limited(dir, 6000000, "render test -W 64 -H 48 -q -o small.png");
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(std::filesystem::exists(dir / "small.png"));
}

TEST_CASE("a scene file too large for the memory limit is one line, not bad_alloc",
          "[cli][memory]") {
    const auto dir = scratch_dir("memory_limit");
    // A 1,000,002-triangle card (about 137 MB of .iv text) read under 400 MB of address space.
    const PipsResult made =
        run_pips(dir, "cardgen -o big_card.iv --strips-x 500 --strips-y 500 -q");
    REQUIRE(made.code == 0);
    std::filesystem::remove(dir / "card.png");
    const PipsResult r = run_pips_limited(dir, 400000, "render big_card.iv -W 8 -H 8 -o card.png");
    INFO(r.err);
    CHECK(r.code == 1);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find("big_card.iv") != std::string::npos);
    CHECK(r.err.find("bad_alloc") == std::string::npos);
    CHECK(r.err.find("internal error") == std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "card.png"));
    // pips info reads the same file: the same kind of line.
    const PipsResult info = run_pips_limited(dir, 400000, "info big_card.iv");
    INFO(info.err);
    CHECK(info.code == 1);
    CHECK(line_count(info.err) == 1);
    CHECK(info.err.find("out of memory while reading the scene 'big_card.iv'") !=
          std::string::npos);
    std::filesystem::remove(dir / "big_card.iv");
    std::filesystem::remove(dir / "big_card.csg");
}
