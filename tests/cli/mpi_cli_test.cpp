// `mpirun pips render` and `mpirun pips animate` as a user runs them: the same files as one
// process writes, byte for byte; a scene that one rank cannot read, a rank that dies and ranks
// started with different settings end the job with one pips error and no image.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

#ifdef PIPS_MPIRUN

namespace fs = std::filesystem;

namespace {

using Result = pips::test::PipsResult;

const fs::path& dir() {
    static const fs::path d = pips::test::scratch_dir("mpi_cli");
    return d;
}

std::string pips_exe() {
    return "'" + std::string(PIPS_EXE) + "'";
}

/// mpirun's options for this machine: root allowed (CI), more ranks than cores, no binding (so
/// each rank's TBB pool sees every core).
/// The launcher with those options, for a command line of its own (MPMD: "-np 1 A : -np 1 B").
std::string launcher() {
    return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
           std::string(PIPS_MPIRUN) + "' --oversubscribe --bind-to none ";
}

std::string mpirun(int ranks) {
    return launcher() + "-np " + std::to_string(ranks) + " ";
}

Result run(const std::string& command) {
    return pips::test::run_command(dir(), command);
}

std::string bytes_of(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
}

/// The lines of s that start with "pips: " (pips' own errors, not the launcher's banners).
std::vector<std::string> pips_errors(const std::string& s) {
    std::vector<std::string> lines;
    std::size_t at = 0;
    while (at < s.size()) {
        std::size_t end = s.find('\n', at);
        if (end == std::string::npos) end = s.size();
        const std::string line = s.substr(at, end - at);
        if (line.rfind("pips: ", 0) == 0) lines.push_back(line);
        at = end + 1;
    }
    return lines;
}

} // namespace

TEST_CASE("mpirun pips render writes the single process's files, byte for byte", "[cli][mpi]") {
    // Adaptive sampling to 64 spp on a small image with small tiles: many batches, and
    // refinement decisions at tile borders that read other ranks' samples. EXR holds half floats
    // of the image, PNG 8 bits; --aov spp also checks the sample counts per pixel.
    const std::string args =
        " render jack-die -W 80 -H 60 --spp-min 1 --spp-max 64 --seed 3 -j 1 --aov spp ";
    const Result alone = run(pips_exe() + args + "-o alone.exr -o alone.png");
    REQUIRE(alone.code == 0);
    for (int ranks : {2, 3}) {
        INFO(ranks << " ranks");
        const std::string stem = "ranks" + std::to_string(ranks);
        const Result r =
            run(mpirun(ranks) + pips_exe() + args + "-o " + stem + ".exr -o " + stem + ".png");
        INFO(r.err);
        REQUIRE(r.code == 0);
        // Rank 0 alone prints the files (and their spp heat map).
        CHECK(r.out == stem + ".exr\n" + stem + ".png\n" + stem + ".spp.png\n");
        CHECK(bytes_of(dir() / (stem + ".exr")) == bytes_of(dir() / "alone.exr"));
        CHECK(bytes_of(dir() / (stem + ".png")) == bytes_of(dir() / "alone.png"));
        // Statistics for every rank.
        for (int k = 0; k < ranks; ++k)
            CHECK(r.err.find("pips render: rank " + std::to_string(k) + " (") != std::string::npos);
        CHECK(r.err.find(std::to_string(ranks) + " ranks: ") != std::string::npos);
    }
}

TEST_CASE("mpirun pips animate writes the single process's frames", "[cli][mpi]") {
    fs::remove_all(dir() / "frames1");
    const std::string args = " animate --frames 3 -W 64 -H 48 --no-video -j 1 -q -o ";
    REQUIRE(run(pips_exe() + args + "frames1").code == 0);
    for (int ranks : {2, 3}) {
        INFO(ranks << " ranks");
        const std::string out = "frames" + std::to_string(ranks) + "r";
        fs::remove_all(dir() / out);
        const Result r = run(mpirun(ranks) + pips_exe() + args + out);
        INFO(r.err);
        REQUIRE(r.code == 0);
        for (int f = 0; f < 3; ++f) {
            const std::string name = "bendcard_000" + std::to_string(f) + ".png";
            CHECK(r.out.find(out + "/" + name + "\n") != std::string::npos);
            CHECK(bytes_of(dir() / out / name) == bytes_of(dir() / "frames1" / name));
        }
    }
}

TEST_CASE("mpirun pips render --broadcast-scene renders a scene only rank 0 can read",
          "[cli][mpi]") {
    // An exported seed scene (.iv, .csg, textures) in rank 0's folder; rank 1 runs in another
    // folder, where the relative path leads nowhere.
    fs::create_directories(dir() / "shared");
    fs::create_directories(dir() / "elsewhere");
    REQUIRE(run(pips_exe() + " export jack-die shared/scene -q").code == 0);
    const std::string args = " render scene/jack-die.iv -W 64 -H 48 -j 1 -q ";
    REQUIRE(run("cd shared && " + pips_exe() + args + "-o ../alone-file.exr").code == 0);
    const std::string mpmd = launcher();
    // Rank 0 in shared/, rank 1 in elsewhere/; `extra` goes to both.
    auto two = [&](const std::string& out, const std::string& extra) {
        std::string command = mpmd;
        for (const char* folder : {"shared", "elsewhere"})
            command += std::string(command == mpmd ? "" : " : ") + "-np 1 -wdir '" +
                       (dir() / folder).string() + "' " + pips_exe() + args + extra + " -o ../" +
                       out;
        return command;
    };
    SECTION("broadcast: the same image") {
        fs::remove(dir() / "broadcast.exr");
        const Result r = run(two("broadcast.exr", "--broadcast-scene"));
        INFO(r.err);
        REQUIRE(r.code == 0);
        CHECK(bytes_of(dir() / "broadcast.exr") == bytes_of(dir() / "alone-file.exr"));
    }
    SECTION("without broadcasting, rank 1 cannot read it: one error, no image") {
        fs::remove(dir() / "unread.exr");
        const Result r = run(two("unread.exr", ""));
        CHECK(r.code != 0);
        CHECK(!fs::exists(dir() / "unread.exr"));
        const std::vector<std::string> errors = pips_errors(r.err);
        INFO(r.err);
        REQUIRE(errors.size() == 1);
        CHECK(errors[0].find("pips: rank 1 (") == 0);
        CHECK(errors[0].find("cannot read 'scene/jack-die.iv'") != std::string::npos);
    }
}

TEST_CASE("mpirun pips render: ranks with different settings stop before any work", "[cli][mpi]") {
    fs::remove(dir() / "mixed.png");
    const std::string mpmd = launcher();
    const Result r =
        run(mpmd + "-np 1 " + pips_exe() + " render test -W 32 -H 24 -o mixed.png : " + "-np 1 " +
            pips_exe() + " render test -W 48 -H 24 -o mixed.png");
    CHECK(r.code != 0);
    CHECK(!fs::exists(dir() / "mixed.png"));
    const std::vector<std::string> errors = pips_errors(r.err);
    INFO(r.err);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].find("pips: rank 1 (") == 0);
    CHECK(errors[0].find("differ from rank 0's") != std::string::npos);
}

TEST_CASE("mpirun pips animate: an output folder rank 0 cannot make stops every rank",
          "[cli][mpi]") {
    // /proc takes no new folders: rank 0 says so while reading its arguments (a bad argument,
    // exit 2, before it joins the job), and the launcher ends the ranks that wait for it, rather
    // than leaving them waiting for frames that never come.
    const Result r = run(mpirun(2) + pips_exe() +
                         " animate --frames 2 -W 32 -H 24 --no-video -o /proc/pips-frames");
    CHECK(r.code == 2);
    const std::vector<std::string> errors = pips_errors(r.err);
    INFO(r.err);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].find("pips: --output: cannot write into '/proc'") == 0);
}

TEST_CASE("mpirun pips render: a rank that dies ends the job, and no image is written",
          "[cli][mpi]") {
    // Rank 1 is killed (SIGKILL) on an event, not after a time: as soon as rank 0 has written
    // its first preview. That preview is the coarsest level's, shaded by rank 0 alone before it
    // hands any batch out, so rank 1 has passed every collective step and rank 0 still has
    // every finer level ahead, each of which waits for the batches it gives rank 1 (a dead
    // rank returns none). There is no time limit on the wait: should the preview never come,
    // the ctest timeout ends the test.
    fs::remove(dir() / "killed.png");
    fs::remove(dir() / "started.png");
    const std::string args = " render houseofcards -W 1280 -H 960 --spp 16 -j 1 -o killed.png "
                             "--preview started.png";
    const std::string mpmd = launcher();
    const std::string killer = "sh -c '" + std::string(PIPS_EXE) + args +
                               " & p=$!; while [ ! -e started.png ]; do sleep 0.01; done; "
                               "kill -9 $p; wait $p'";
    const Result r = run(mpmd + "-np 1 " + pips_exe() + args + " : -np 1 " + killer);
    INFO(r.err);
    CHECK(r.code != 0);
    CHECK(fs::exists(dir() / "started.png"));
    CHECK(!fs::exists(dir() / "killed.png"));
    // Rank 0 was still rendering when it was ended: it wrote its first preview of 14 levels
    // (1280 px is 2^11 wide, 16 spp two more) and not its last.
    CHECK(r.err.find("pips render: preview level 1 of 14\n") != std::string::npos);
    CHECK(r.err.find("pips render: preview level 14 of 14\n") == std::string::npos);
    // Rank 0 says why in one line of its own (the launcher adds its report).
    const std::vector<std::string> errors = pips_errors(r.err);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].find("ended by its launcher") != std::string::npos);
}

#endif
