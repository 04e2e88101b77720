// The pips executable as a user runs it: exit codes, one-line errors, files written or not.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

/// The subcommands `pips --help` lists: the first word of each line of its "Subcommands:" section
/// indented by two spaces (a description wrapped onto the next line is indented further).
std::vector<std::string> listed_subcommands(const std::string& help) {
    std::vector<std::string> names;
    std::istringstream in(help);
    std::string line;
    bool inside = false;
    while (std::getline(in, line)) {
        if (!inside) {
            inside = line.rfind("Subcommands:", 0) == 0;
            continue;
        }
        if (line.empty()) break;
        if (line.size() < 3 || line.compare(0, 2, "  ") != 0 || line[2] == ' ') continue;
        names.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
    return names;
}

} // namespace

TEST_CASE("every subcommand has --help", "[cli]") {
    const Result top = run_pips("--help");
    REQUIRE(top.code == 0);
    // Taken from the top-level help, so that a new subcommand is checked without editing this
    // test; the eight README.md documents are there at least.
    const std::vector<std::string> subs = listed_subcommands(top.out);
    {
        INFO("pips --help:\n" << top.out);
        REQUIRE(subs.size() >= 8);
        for (const char* documented :
             {"render", "scenes", "export", "animate", "cardgen", "card-art", "info", "compare"})
            CHECK(std::find(subs.begin(), subs.end(), documented) != subs.end());
    }
    for (const std::string& sub : subs) {
        const Result r = run_pips(sub + " --help");
        INFO("pips " << sub << " --help -> " << r.code << "\n" << r.out << r.err);
        CHECK(r.code == 0);
        CHECK(r.out.find("Usage: pips " + sub + " ") != std::string::npos);
        CHECK(r.err.empty());
    }
}

TEST_CASE("bad arguments: one line on stderr and exit 2", "[cli]") {
    for (const char* args : {"",
                             "frobnicate",
                             "render --width -3",
                             "render --width abc",
                             "render --spp 3",
                             "render -o x.bmp",
                             "render -o no/such/dir/x.png",
                             "render --aov sparkle",
                             "compare onlyone",
                             "render test extra",
                             "render --spp-min 16 --spp-max 4",
                             "render --spp-min 2",
                             "render --spp-max 4096",
                             "render --contrast 0.4,0,0.6",
                             "render --contrast 0.4,1.5,0.6",
                             "render --contrast 0.4,0.3",
                             "render --refine contrast",
                             "render --tolerance 0",
                             "render --tolerance -1",
                             "render --tolerance nan",
                             "render --reference no-such.exr",
                             "render --preview x.gif"}) {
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

TEST_CASE("render's adaptive sampler from the command line", "[cli][render]") {
    // The same image for 1 and 2 threads, bit for bit.
    REQUIRE(run_pips("render test -W 40 -H 30 -j 1 -q -o one.exr").code == 0);
    const Result two =
        run_pips("render test -W 40 -H 30 -j 2 -q -o two.exr --reference one.exr --aov spp "
                 "--stats-json stats.json --preview preview.png");
    REQUIRE(two.code == 0);
    CHECK(two.out.find("two.exr\n") == 0);
    CHECK(two.out.find("two.spp.png\n") != std::string::npos);
    // Against the half-float EXR of the same image: only the half rounding is left.
    CHECK(two.out.find("reference one.exr: rmse 0.000") != std::string::npos);
    const Result same = run_pips("compare one.exr two.exr");
    CHECK(same.out == "rmse 0\npsnr inf dB\n");
    CHECK(fs::file_size(tmp("two.spp.png")) > 100);
    CHECK(fs::file_size(tmp("preview.png")) > 100); // the last level's image
    std::ifstream in(tmp("stats.json"));
    std::stringstream json;
    json << in.rdbuf();
    for (const char* key : {"\"seconds\"", "\"rays\"", "\"camera\"", "\"shadow\"", "\"reflection\"",
                            "\"refraction\"", "\"total\"", "\"samples_per_pixel\"", "\"mean\"",
                            "\"max\"", "\"threads\": 2", "\"width\": 40", "\"height\": 30"})
        CHECK(json.str().find(key) != std::string::npos);
    // Shading time, summed over the threads: above 0 and below the wall time times 2 threads.
    const auto number = [&](const std::string& key) {
        std::string quoted = "\"";
        quoted += key;
        quoted += "\": ";
        const std::size_t at = json.str().find(quoted);
        REQUIRE(at != std::string::npos);
        return std::stod(json.str().substr(at + key.size() + 4));
    };
    CHECK(number("shading_seconds") > 0.0);
    CHECK(number("shading_seconds") <= 2.0 * number("seconds"));
    // A different seed moves the samples: the image changes.
    const Result other =
        run_pips("render test -W 40 -H 30 -q -o three.exr --seed 5 --reference one.exr");
    REQUIRE(other.code == 0);
    const std::size_t at = other.out.find("rmse ");
    REQUIRE(at != std::string::npos);
    CHECK(std::stod(other.out.substr(at + 5)) > 1e-3); // far above the half rounding
    // A reference of another size is bad input.
    const Result small = run_pips("render test -W 20 -H 30 -q -o four.exr --reference one.exr");
    CHECK(small.code == 1);
    CHECK(lines(small.err) == 1);
    CHECK_FALSE(fs::exists(tmp("four.exr")));
}

namespace {

/// The shadow rays of a --stats-json file (its "shadow" count).
long long shadow_rays_of(const std::string& stats) {
    std::ifstream in(tmp(stats));
    std::stringstream json;
    json << in.rdbuf();
    const std::size_t at = json.str().find("\"shadow\": ");
    return at == std::string::npos ? -1 : std::stoll(json.str().substr(at + 10));
}

} // namespace

TEST_CASE("render's shadow rules from the command line", "[cli][render][area]") {
    // twocards has an area light. --shadow-rule seed alone is the seed's rule with its own
    // defaults, 9 and 2; the default is the corners rule with 64 and 4.
    const std::string base = "render twocards -W 32 -H 24 --spp 1 -q ";
    REQUIRE(run_pips(base + "-o corners.exr --stats-json corners.json").code == 0);
    REQUIRE(run_pips(base + "--shadow-rule corners --shadow-samples 64 --shadow-refine 4 "
                            "-o corners64.exr --stats-json corners64.json")
                .code == 0);
    REQUIRE(run_pips(base + "--shadow-rule seed -o seed.exr --stats-json seed.json").code == 0);
    REQUIRE(run_pips(base + "--shadow-rule seed --shadow-samples 9 --shadow-refine 2 "
                            "-o seed9.exr --stats-json seed9.json")
                .code == 0);
    CHECK(run_pips("compare corners.exr corners64.exr").out == "rmse 0\npsnr inf dB\n");
    CHECK(run_pips("compare seed.exr seed9.exr").out == "rmse 0\npsnr inf dB\n");
    CHECK(shadow_rays_of("corners.json") == shadow_rays_of("corners64.json"));
    CHECK(shadow_rays_of("seed.json") == shadow_rays_of("seed9.json"));
    CHECK(shadow_rays_of("corners.json") > 0);
    CHECK(shadow_rays_of("seed.json") != shadow_rays_of("corners.json"));
    CHECK(run_pips("compare corners.exr seed.exr").out != "rmse 0\npsnr inf dB\n");
}

TEST_CASE("render takes an .iv scene file", "[cli][render]") {
    {
        std::ofstream(tmp("room.iv")) << "#Inventor V2.1 ascii\n"
                                         "PointLight { location 0 4 4 }\n"
                                         "Sphere {}\n"
                                         "Material { transparency 0.5 }\n"
                                         "Texture2 { filename \"wood.png\" }\n"
                                         "DEF box_difftex Cube { width 0.5 }\n";
    }
    fs::remove_all(tmp("out"));
    // The texture file is missing: one line naming it and the object, exit 1, nothing written.
    const Result missing = run_pips("render room.iv -W 32 -H 24");
    CHECK(missing.code == 1);
    CHECK(lines(missing.err) == 1);
    CHECK(missing.err.find("wood.png") != std::string::npos);
    CHECK(missing.err.find("box_difftex") != std::string::npos);
    CHECK_FALSE(fs::exists(tmp("out/room.png")));
    const Result r = run_pips("render room.iv -W 32 -H 24 --missing-textures=warn");
    REQUIRE(r.code == 0);
    CHECK(r.out == "out/room.png\nout/room.exr\n");
    CHECK(fs::file_size(tmp("out/room.png")) > 100);
    // One warning (the map left out), in the compiler form, and the summary.
    CHECK(r.err.find("room.iv") != std::string::npos);
    CHECK(r.err.find("warning: texture map left out") != std::string::npos);
    CHECK(r.err.find("Mrays/s") != std::string::npos);
    // A malformed file: its one error with line and column, exit 1, nothing written.
    { std::ofstream(tmp("broken.iv")) << "#Inventor V2.1 ascii\nSphere { radius }\n"; }
    const Result bad = run_pips("render broken.iv -o broken.png");
    CHECK(bad.code == 1);
    CHECK(lines(bad.err) == 1);
    CHECK(bad.err.find("broken.iv:2:") != std::string::npos);
    CHECK_FALSE(fs::exists(tmp("broken.png")));
}
