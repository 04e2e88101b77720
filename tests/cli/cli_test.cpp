// The pips executable as a user runs it: exit codes, one-line errors, files written or not.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;

namespace {

using Result = pips::test::PipsResult;

Result run_pips(const std::string& args) {
    return pips::test::run_pips(pips::test::scratch_dir("cli"), args);
}

int lines(const std::string& s) {
    return pips::test::line_count(s);
}

fs::path tmp(const std::string& name) {
    return fs::path(PIPS_TEST_TMP) / "cli" / name;
}

} // namespace

TEST_CASE("every subcommand has --help", "[cli]") {
    for (const char* sub : {"render", "info", "compare"}) {
        const Result r = run_pips(std::string(sub) + " --help");
        INFO(sub);
        CHECK(r.code == 0);
        CHECK(r.out.find("Usage") != std::string::npos);
    }
    const Result top = run_pips("--help");
    CHECK(top.code == 0);
    CHECK(top.out.find("render") != std::string::npos);
}

TEST_CASE("bad arguments: one line on stderr and exit 2", "[cli]") {
    for (const char* args : {"", "frobnicate", "render --width -3", "render --width abc",
                             "render --spp 3", "render -o x.bmp", "render -o no/such/dir/x.png",
                             "render --aov albedo", "compare onlyone", "render test extra"}) {
        const Result r = run_pips(args);
        INFO("pips " << args << " -> " << r.err);
        CHECK(r.code == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.rfind("pips: ", 0) == 0);
    }
}

TEST_CASE("render writes the files it names and prints their paths", "[cli]") {
    fs::remove(tmp("small.png"));
    fs::remove(tmp("small.exr"));
    const Result r =
        run_pips("render test -W 48 -H 32 --spp 1 -o small.png -o small.exr --aov depth");
    REQUIRE(r.code == 0);
    CHECK(r.out == "small.png\nsmall.exr\n");
    CHECK(fs::file_size(tmp("small.png")) > 100);
    CHECK(fs::file_size(tmp("small.exr")) > 100);
    CHECK(r.err.find("Mrays/s") != std::string::npos);
    // An image compared with itself: RMSE 0, PSNR infinite, exit 0.
    const Result same = run_pips("compare small.png small.png");
    CHECK(same.code == 0);
    CHECK(same.out == "rmse 0\npsnr inf dB\n");
    const Result cross = run_pips("compare small.png small.exr");
    CHECK(cross.code == 0);
    CHECK(cross.out.find("rmse 0.0") == 0);
}

TEST_CASE("render without -o writes out/SCENE.png and out/SCENE.exr", "[cli]") {
    fs::remove_all(tmp("out"));
    const Result r = run_pips("render -W 24 -H 16 --spp 1 -q");
    REQUIRE(r.code == 0);
    CHECK(r.out == "out/test.png\nout/test.exr\n");
    CHECK(r.err.empty());
    CHECK(fs::exists(tmp("out/test.png")));
    CHECK(fs::exists(tmp("out/test.exr")));
}

TEST_CASE("bad input files: one line on stderr, exit 1, nothing written", "[cli]") {
    { std::ofstream(tmp("not-an-image.png")) << "hello"; }
    for (const char* args :
         {"compare missing.png missing.png", "compare not-an-image.png not-an-image.png",
          "render nosuchscene -o never.png"}) {
        const Result r = run_pips(args);
        INFO("pips " << args << " -> " << r.err);
        CHECK(r.code == 1);
        CHECK(lines(r.err) == 1);
    }
    CHECK_FALSE(fs::exists(tmp("never.png")));
    // Images of different sizes.
    REQUIRE(run_pips("render -W 8 -H 8 --spp 1 -q -o a8.png").code == 0);
    REQUIRE(run_pips("render -W 9 -H 8 --spp 1 -q -o a9.png").code == 0);
    const Result r = run_pips("compare a8.png a9.png");
    CHECK(r.code == 1);
    CHECK(r.err.find("different sizes") != std::string::npos);
}

TEST_CASE("info prints the scene's statistics", "[cli]") {
    const Result r = run_pips("info test");
    REQUIRE(r.code == 0);
    CHECK(r.out.find("triangles  200") != std::string::npos);
    CHECK(r.out.find("spheres    4") != std::string::npos);
    CHECK(r.out.find("bvh        ") != std::string::npos);
    CHECK(r.out.find("SAH cost") != std::string::npos);
    CHECK(run_pips("info nosuchscene").code == 1);
}
