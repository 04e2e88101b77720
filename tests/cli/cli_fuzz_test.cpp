// The command line fuzzed: every option of every subcommand, listed from the parser itself
// (cli/app.h, so a new option is covered without anyone listing it), given bad values, and every
// positional given bad files, each run as a user runs pips. Each case must end within 10 s with
// exit 0 (the value was a valid one), or 1 or 2 with exactly one line on stderr that names the
// option or the file, and no file left behind.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/app.h"
#include "cli/numbers.h"
#include "core/image/image_io.h"
#include "tests/support/obj_text.h"
#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;

namespace {

/// A case still running after this long is taken as hung and killed (the bound; cases
/// take milliseconds): a guard against a hang, not a measure of speed.
constexpr double kCaseSeconds = 10.0;

struct Outcome {
    int code = -1;  ///< exit code; -1 when killed by a signal or timed out
    int signal = 0; ///< the signal that ended it, if any
    bool timed_out = false;
    std::string err;
};

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Runs pips with exactly these arguments (no shell: empty strings and any bytes pass as they
/// are) in `dir`, stdin from /dev/null, killed after kCaseSeconds.
Outcome run_exact(const fs::path& dir, const std::vector<std::string>& args) {
    const fs::path out = dir.parent_path() / (dir.filename().string() + ".stdout");
    const fs::path err = dir.parent_path() / (dir.filename().string() + ".stderr");
    std::vector<std::string> all = {PIPS_EXE};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) { // only async-signal-safe calls until exec
        ::setpgid(0, 0);
        if (::chdir(dir.c_str()) != 0) ::_exit(120);
        const int in = ::open("/dev/null", O_RDONLY);
        const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || o < 0 || e < 0) ::_exit(121);
        ::dup2(in, 0), ::dup2(o, 1), ::dup2(e, 2);
        ::execv(argv[0], argv.data());
        ::_exit(122);
    }
    Outcome r;
    REQUIRE(pid > 0);
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    for (;;) {
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            kCaseSeconds) {
            ::kill(-pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!r.timed_out && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.err = slurp(err);
    fs::remove(out), fs::remove(err);
    return r;
}

/// Every regular file under dir, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
    std::set<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
         it.increment(ec))
        if (it->is_regular_file(ec)) files.insert(fs::relative(it->path(), dir).string());
    return files;
}

/// The arguments that make a subcommand run quickly when the fuzzed value is a valid one:
/// options by name (replaced when fuzzed) and positionals in order. "OUT" is the case's folder.
struct Base {
    std::vector<std::pair<std::string, std::string>> options;
    std::vector<std::string> positionals;
};

const fs::path& fixtures() {
    static const fs::path dir = [] {
        const fs::path d = test::scratch_dir("cli_fuzz_fixtures");
        Image a(2, 2), b(2, 2);
        for (std::size_t i = 0; i < b.rgb.size(); ++i) b.rgb[i] = 0.5f;
        write_image(a, (d / "a.ppm").string());
        write_image(b, (d / "b.ppm").string());
        return d;
    }();
    return dir;
}

/// Writes a fixture all at once: the fuzz tests of several subcommands run in parallel, each
/// writing the same fixtures, and none may read another's half-written file.
void write_fixture(const fs::path& path, const std::string& text) {
    const fs::path temp = path.string() + ".tmp." + std::to_string(::getpid());
    std::ofstream(temp, std::ios::binary) << text;
    fs::rename(temp, path);
}

/// OBJ meshes each positional is given too (written into the fixtures' folder): malformed ones
/// that must fail with one line naming the file, and well-formed ones that must not crash.
std::vector<std::pair<std::string, std::string>> obj_files() {
    const fs::path d = fixtures();
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string polygon = test::obj_polygon(300, 0.021);
    const std::vector<std::pair<std::string, std::string>> files = {
        {"an .obj with a face index 0", triangle + "f 0 1 2\n"},
        {"an .obj naming a vertex past its last", triangle + "f 1 2 4\n"},
        {"an .obj with a relative index before its first vertex", triangle + "f -1 -2 -9\n"},
        {"an .obj with a huge face index", triangle + "f 1 2 99999999999999999999\n"},
        {"an .obj whose face index atoi wraps to a vertex", triangle + "f 1 2 4294967298\n"},
        {"an .obj with a huge negative face index", triangle + "f 1 2 -99999999999999999999\n"},
        {"an .obj naming a normal one before its first",
         triangle + "vn 0 0 1\nf 1//-2 2//1 3//1\n"},
        {"an .obj with a normal index 0", triangle + "vn 0 0 1\nf 1//0 2//1 3//1\n"},
        {"an .obj naming vertices written after its face", "f 1 2 3\n" + triangle},
        {"an .obj of a quad and a pentagon",
         triangle + "v 1 1 0\nv 0.5 1.5 0\nf 1 2 4 3\nf 1 2 4 5 3\n"},
        {"an .obj with a non-numeric face", triangle + "f a b c\n"},
        {"an .obj naming a normal past its last", triangle + "vn 0 0 1\nf 1//1 2//1 3//2\n"},
        {"an .obj with a vertex of 1e999", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
        {"an .obj with vertices only", triangle},
        {"an empty .obj", ""},
        {"an .obj of binary bytes", std::string("\xff\xfe\0f 1 2\x80\nf\n\0\0", 14)},
        {"an .obj with a missing .mtl", "mtllib none.mtl\nusemtl red\n" + triangle + "f 1 2 3\n"},
        {"an .obj whose map_Kd is missing",
         "mtllib maps.mtl\nusemtl m\n" + triangle + "vt 0 0\nf 1/1 2/1 3/1\n"},
        {"an .obj of one 300-corner face", polygon + "\n"},
        {"an .obj without a final newline", triangle + "f 1 2 3"},
    };
    write_fixture(d / "maps.mtl", "newmtl m\nKd 1 0 0\nmap_Kd no-such-texture.png\n");
    std::vector<std::pair<std::string, std::string>> cases;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const fs::path p = d / ("mesh" + std::to_string(i) + ".obj");
        write_fixture(p, files[i].second);
        cases.push_back({files[i].first, p.string()});
    }
    cases.push_back({"a missing .obj", "OUT/missing.obj"});
    return cases;
}

/// .iv scenes that place OBJ meshes with File nodes (written into the fixtures' folder, beside
/// the OBJ files of obj_files): bad names, bad meshes, bad transforms, and two good placements.
std::vector<std::pair<std::string, std::string>> file_node_scenes() {
    const fs::path d = fixtures();
    const std::string header = "#Inventor V2.1 ascii\n";
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    write_fixture(d / "file-good.obj", triangle + "f 1 2 3\n");
    write_fixture(d / "file-huge.obj", triangle + "f 1 2 99999999999999999999\n");
    write_fixture(d / "file-empty.obj", "");
    fs::create_directories(d / "file-folder.obj");
    const std::vector<std::pair<std::string, std::string>> files = {
        {"an .iv whose File has no name", "File {}\n"},
        {"an .iv whose File names a missing .obj", "File { name \"none.obj\" }\n"},
        {"an .iv whose File names an .obj with a huge index",
         "Separator { File { name \"file-huge.obj\" } }\n"},
        {"an .iv whose File names an empty .obj", "File { name \"file-empty.obj\" }\n"},
        {"an .iv whose File names a folder", "File { name \"file-folder.obj\" }\n"},
        {"an .iv whose File names an image", "File { name \"a.ppm\" }\n"},
        {"an .iv whose File names /dev/zero", "File { name \"/dev/zero\" }\n"},
        {"an .iv whose File is under a zero scale",
         "Scale { scaleFactor 0 0 0 }\nFile { name \"file-good.obj\" }\n"},
        {"an .iv whose File is an area light",
         "DEF lamp_arealight File { name \"file-good.obj\" }\n"},
        {"an .iv placing an .obj twice",
         "PerspectiveCamera { position 0 0 5 }\nDEF m File { name \"file-good.obj\" }\n"
         "Translation { translation 2 0 0 }\nUSE m\n"},
    };
    std::vector<std::pair<std::string, std::string>> cases;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const fs::path p = d / ("file-node" + std::to_string(i) + ".iv");
        write_fixture(p, header + files[i].second);
        cases.push_back({files[i].first, p.string()});
    }
    return cases;
}

std::map<std::string, Base> bases() {
    const std::string a = (fixtures() / "a.ppm").string(), b = (fixtures() / "b.ppm").string();
    return {
        {"render",
         {{{"-W", "8"}, {"-H", "6"}, {"--spp-max", "4"}, {"-o", "OUT/r.png"}, {"-q", ""}},
          {"test"}}},
        {"info", {{}, {"test"}}},
        {"compare", {{}, {a, b}}},
        {"card-art",
         {{{"-W", "63"}, {"-H", "88"}, {"--table-size", "16"}, {"-q", ""}}, {"OUT/art"}}},
        {"cardgen",
         {{{"-o", "OUT/card.iv"}, {"--strips-x", "2"}, {"--strips-y", "2"}, {"-q", ""}}, {}}},
        {"scenes", {{}, {}}},
        {"export", {{{"-q", ""}}, {"diegood", "OUT/export"}}},
        {"animate",
         {{{"-o", "OUT/anim"},
           {"--frames", "1"},
           {"-W", "8"},
           {"-H", "6"},
           {"--spp-max", "1"},
           {"--no-video", ""},
           {"-q", ""}},
          {}}},
    };
}

bool names(const CLI::Option& opt, const std::string& name) {
    for (const std::string& l : opt.get_lnames())
        if ("--" + l == name) return true;
    for (const std::string& s : opt.get_snames())
        if ("-" + s == name) return true;
    return false;
}

/// The bad values every option and positional is given.
std::vector<std::pair<std::string, std::string>> bad_values() {
    return {{"empty", ""},
            {"not a number", "x"},
            {"minus one", "-1"},
            {"zero", "0"},
            {"huge", "99999999999999999999"},
            {"1e999", "1e999"},
            {"nan", "nan"},
            {"inf", "inf"},
            {"10,000 characters", std::string(10000, 'a')},
            {"not UTF-8", "\xff\xfe\xc3\x28"}};
}

struct Case {
    std::string what;                  ///< for the report
    std::vector<std::string> args;     ///< the case's own arguments
    std::vector<std::string> mentions; ///< the failure line must contain one of these
    /// The option whose base value the case replaces (null: none), or true when args are all
    /// the positionals, replacing the base's.
    const CLI::Option* option = nullptr;
    bool positionals = false;
};

std::string first_line(const std::string& s) {
    return s.substr(0, s.find('\n'));
}

/// The counts of one subcommand's run: cases by exit code.
struct Tally {
    int cases = 0;
    std::map<int, int> by_code;
};

Tally fuzz_subcommand(const std::string& sub) {
    const auto command_line = cli::make_command_line();
    CLI::App* app = command_line->app.get_subcommand(sub);
    const Base base = bases().at(sub);
    std::vector<Case> cases;
    int positional_index = 0;
    for (const CLI::Option* opt : app->get_options()) {
        if (names(*opt, "--help")) continue;
        std::vector<std::string> mentions = {opt->get_name(true)};
        for (const std::string& l : opt->get_lnames()) mentions.push_back("--" + l);
        for (const std::string& s : opt->get_snames()) mentions.push_back("-" + s);
        if (opt->get_positional()) {
            // Positionals in order: the fuzzed one replaces its base value.
            const int index = positional_index++;
            auto with = [&](const std::string& what, const std::string& v) {
                std::vector<std::string> args = base.positionals;
                if (args.size() <= std::size_t(index)) args.resize(std::size_t(index) + 1, "x");
                args[std::size_t(index)] = v;
                std::vector<std::string> m = mentions;
                m.push_back(v);
                m.push_back(cli::shown(v).substr(0, 30));
                cases.push_back({opt->get_name(true) + " " + what, args, m, nullptr, true});
            };
            for (const auto& [what, v] : bad_values()) with(what, v);
            with("a folder", "OUT");
            with("a missing file", "OUT/missing.iv");
            for (const auto& [what, path] : obj_files()) with(what, path);
            for (const auto& [what, path] : file_node_scenes()) with(what, path);
            with("/dev/null", "/dev/null");
            with("a folder nobody may write", "/proc/pips-fuzz");
            if (::geteuid() != 0) with("a read-only folder", "OUT/read-only/x");
            continue;
        }
        const std::string name = opt->get_lnames().empty() ? "-" + opt->get_snames().front()
                                                           : "--" + opt->get_lnames().front();
        const bool flag = opt->get_expected_max() == 0;
        auto with = [&](const std::string& what, std::vector<std::string> args) {
            cases.push_back({name + " " + what, std::move(args), mentions, opt});
        };
        if (flag) {
            with("twice", {name, name});
            with("given a value", {name + "=x"});
            continue;
        }
        for (const auto& [what, v] : bad_values()) with(what, {name, v});
        with("missing its value", {name});
        std::string valid = opt->get_default_str();
        for (const auto& [n, v] : base.options)
            if (names(*opt, n)) valid = v;
        if (valid.empty() || valid.front() == '[') valid = "1";
        with("twice", {name, valid, name, valid});
        if (names(*opt, "--output") || names(*opt, "--stats-json") || names(*opt, "--preview")) {
            const std::string ext = sub == "render" ? ".png" : sub == "cardgen" ? ".iv" : "";
            with("in a folder nobody may write", {name, "/proc/pips-fuzz" + ext});
            with("a folder", {name, "OUT"});
            with("in a missing folder", {name, "OUT/missing/x" + ext});
            if (::geteuid() != 0) with("in a read-only folder", {name, "OUT/read-only/x" + ext});
        }
    }
    // Every subcommand, whatever its options: one it does not have, and one argument too many.
    cases.push_back({"--no-such-option", {"--no-such-option"}, {"--no-such-option"}});
    cases.push_back({"an extra argument", {"extra-argument"}, {"extra-argument"}});

    Tally tally;
    const fs::path root = test::scratch_dir("cli_fuzz/" + sub);
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        const fs::path dir = root / std::to_string(k);
        fs::remove_all(dir);
        fs::create_directories(dir / "OUT" / "read-only");
        ::chmod((dir / "OUT" / "read-only").c_str(), 0555);
        std::vector<std::string> args = {sub};
        // The positionals first (the base's, or the case's when it fuzzes one: a vector option
        // such as --output would take them as its values), then the base options the case does
        // not fuzz, then the case's own arguments.
        for (const std::string& p : c.positionals ? c.args : base.positionals) args.push_back(p);
        for (const auto& [n, v] : base.options) {
            if (c.option && names(*c.option, n)) continue;
            args.push_back(n);
            if (!v.empty()) args.push_back(v);
        }
        if (!c.positionals)
            for (const std::string& a : c.args) args.push_back(a);
        const std::set<std::string> before = files_under(dir);
        const Outcome r = run_exact(dir, args);
        ::chmod((dir / "OUT" / "read-only").c_str(), 0755);
        INFO("case " << k << ": pips " << sub << " ... " << cli::shown(c.what));
        INFO("stderr: " << cli::shown(r.err));
        REQUIRE_FALSE(r.timed_out);
        REQUIRE(r.signal == 0);
        REQUIRE((r.code == 0 || r.code == 1 || r.code == 2));
        ++tally.cases, ++tally.by_code[r.code];
        if (std::getenv("PIPS_FUZZ_VERBOSE"))
            std::printf("  exit %d: %s | %s", r.code, cli::shown(c.what).c_str(),
                        r.err.empty() ? "\n" : first_line(r.err).append("\n").c_str());
        if (r.code != 0) {
            CHECK(test::line_count(r.err) == 1);
            CHECK((!r.err.empty() && r.err.back() == '\n'));
            bool named = false;
            for (const std::string& m : c.mentions)
                named |= !m.empty() && first_line(r.err).find(m) != std::string::npos;
            CHECK(named);
            CHECK(files_under(dir) == before);
        }
        fs::remove_all(dir);
    }
    std::printf("cli fuzz: pips %s: %d cases, exit 0: %d, exit 1: %d, exit 2: %d\n", sub.c_str(),
                tally.cases, tally.by_code[0], tally.by_code[1], tally.by_code[2]);
    return tally;
}

} // namespace

TEST_CASE("every subcommand of the parser is fuzzed", "[cli][fuzz]") {
    const auto command_line = cli::make_command_line();
    std::set<std::string> parsed, fuzzed;
    for (const CLI::App* sub : command_line->app.get_subcommands({}))
        parsed.insert(sub->get_name());
    for (const auto& [name, base] : bases()) fuzzed.insert(name);
    CHECK(parsed == fuzzed);
    CHECK(parsed.size() == 8);
}

TEST_CASE("fuzzed command line: pips render", "[cli][fuzz]") {
    const Tally t = fuzz_subcommand("render");
    CHECK(t.by_code.at(2) > 100); // most bad values are bad arguments
}
TEST_CASE("fuzzed command line: pips info", "[cli][fuzz]") {
    fuzz_subcommand("info");
}
TEST_CASE("fuzzed command line: pips compare", "[cli][fuzz]") {
    fuzz_subcommand("compare");
}
TEST_CASE("fuzzed command line: pips card-art", "[cli][fuzz]") {
    fuzz_subcommand("card-art");
}
TEST_CASE("fuzzed command line: pips cardgen", "[cli][fuzz]") {
    fuzz_subcommand("cardgen");
}
TEST_CASE("fuzzed command line: pips scenes", "[cli][fuzz]") {
    fuzz_subcommand("scenes");
}
TEST_CASE("fuzzed command line: pips export", "[cli][fuzz]") {
    fuzz_subcommand("export");
}
TEST_CASE("fuzzed command line: pips animate", "[cli][fuzz]") {
    fuzz_subcommand("animate");
}

TEST_CASE("fuzzed command line: pips itself", "[cli][fuzz]") {
    const fs::path dir = test::scratch_dir("cli_fuzz/top");
    std::vector<std::vector<std::string>> cases = {
        {}, {"--no-such-option"}, {"frobnicate", "--help"}};
    for (const auto& [what, v] : bad_values()) cases.push_back({v});
    for (const std::vector<std::string>& args : cases) {
        const Outcome r = run_exact(dir, args);
        const std::string word = args.empty() ? std::string() : args.front();
        INFO("pips " << cli::shown(word) << ": " << cli::shown(r.err));
        REQUIRE_FALSE(r.timed_out);
        CHECK(r.code == 2);
        CHECK(test::line_count(r.err) == 1);
        if (!word.empty())
            CHECK((r.err.find(word) != std::string::npos ||
                   r.err.find(cli::shown(word).substr(0, 30)) != std::string::npos));
    }
    CHECK(files_under(dir).empty());
}
