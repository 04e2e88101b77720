"""Shared code of scripts/speed_vs_error and scripts/report: running pips render and pips compare,
the equal-RMSE ray ratio (log-log interpolation), provenance (commit, machine, compiler, date) and
atomic file writes. Runs under /usr/bin/python3 (Debian's python3-matplotlib)."""

import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PIPS = os.path.join(ROOT, "build", "cli", "pips")

PROG = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "pips-script"


def fail(message, code=1):
    """One line on stderr, then exit `code` (2: bad arguments, 1: a failed step)."""
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(code)


def make_parser_class():
    import argparse

    class Parser(argparse.ArgumentParser):
        def error(self, message):  # one line, exit 2, instead of argparse's usage block
            fail(message, 2)

    return Parser


def run(cmd):
    """Runs cmd; on failure prints its last stderr line and exits 1."""
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        fail(f"{cmd[0]}: {e.strerror}")
    if r.returncode != 0:
        lines = r.stderr.strip().splitlines() or [f"exit {r.returncode}"]
        fail(f"{os.path.basename(cmd[0])} {cmd[1] if len(cmd) > 1 else ''}: {lines[-1]}")
    return r.stdout


def render(pips, scene, exr, width, height, options, seed, repeat=1):
    """Renders `exr` (its --stats-json beside it, .json) `repeat` times; returns the last stats
    with "times" (every run's seconds), "seconds" (their median) and "exr"."""
    stats_file = os.path.splitext(exr)[0] + ".json"
    cmd = [pips, "render", scene, "-W", str(width), "-H", str(height), *options,
           "--seed", str(seed), "-o", exr, "-q", "--stats-json", stats_file]
    times = []
    for _ in range(repeat):
        run(cmd)
        with open(stats_file) as f:
            stats = json.load(f)
        times.append(stats["seconds"])
    stats["times"] = times
    stats["seconds"] = statistics.median(times)
    stats["exr"] = exr
    stats["command"] = cmd
    return stats


def compare(pips, a, b):
    """(rmse, psnr) of `pips compare a b`."""
    out = run([pips, "compare", a, b])
    rmse = re.search(r"^rmse\s+(\S+)", out, re.M)
    psnr = re.search(r"^psnr\s+(\S+)\s*dB", out, re.M)
    if not rmse or not psnr:
        fail(f"cannot read RMSE and PSNR from pips compare: {out.strip()!r}")
    return float(rmse.group(1)), float(psnr.group(1))


def loglog_interpolate(points, x):
    """y at x on the polyline through points (x, y), linear in log x and log y; None outside."""
    pts = sorted(points)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1:
            if x1 == x0:
                return y0
            t = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + t * (math.log(y1) - math.log(y0)))
    return None


def equal_error_ratios(rows, key, base="uniform", adaptive="adaptive"):
    """base's `key` / adaptive's `key` at each adaptive RMSE inside base's RMSE range, as
    (ratio, row) pairs: base's `key` interpolated in log-log at the adaptive point's RMSE."""
    ref = [(r["rmse"], r[key]) for r in rows if r["method"] == base]
    ratios = []
    for r in rows:
        if r["method"] == adaptive:
            u = loglog_interpolate(ref, r["rmse"])
            if u is not None:
                ratios.append((u / r[key], r))
    return ratios


def ratio_summary(rows, key, base="uniform", adaptive="adaptive"):
    """(best, best_row, median, n_inside, n_adaptive) or None when no adaptive point lies
    inside base's RMSE range."""
    ratios = equal_error_ratios(rows, key, base, adaptive)
    n_adaptive = sum(r["method"] == adaptive for r in rows)
    if not ratios:
        return None
    best, best_row = max(ratios, key=lambda p: p[0])
    return best, best_row, statistics.median(p[0] for p in ratios), len(ratios), n_adaptive


def need_matplotlib():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        fail(f"{sys.executable} has no matplotlib (scripts/setup installs python3-matplotlib "
             "for /usr/bin/python3)")
    import matplotlib
    matplotlib.use("Agg")


def write_atomic(path, data, mode="w"):
    """Writes path through a temporary file beside it and a rename: never half written."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = os.path.join(d, f".{os.path.basename(path)}.{os.getpid()}.tmp")
    try:
        with open(tmp, mode) as f:
            f.write(data)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def savefig_atomic(fig, path, dpi):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = os.path.join(d, f".{os.getpid()}.{os.path.basename(path)}")  # ends in .png
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _git(tree, *args):
    try:
        r = subprocess.run(["git", "-C", tree, *args], capture_output=True, text=True)
    except OSError:
        return None
    return r.stdout.strip() if r.returncode == 0 else None


def commit_of(tree):
    """`git rev-parse --short HEAD` of tree, plus " dirty" when its code has changes (changes to
    docs/ alone, such as the pages the reports write, do not count)."""
    commit = _git(tree, "rev-parse", "--short", "HEAD")
    if commit is None:
        return "unknown"
    return commit + (" dirty" if _git(tree, "status", "--porcelain", "--untracked-files=no",
                                                "--", ".", ":!docs")
                     else "")


def provenance(pips):
    """What the figures were measured with: the commit of the git tree holding the binary (plus
    "dirty" when that tree has changes), the binary, its compiler, the machine and the date."""
    p = {}
    bin_dir = os.path.dirname(os.path.realpath(pips))
    top = _git(bin_dir, "rev-parse", "--show-toplevel")
    p["tree"] = top
    if top:
        p["commit"] = commit_of(top)
        p["branch"] = _git(top, "rev-parse", "--abbrev-ref", "HEAD")
    else:
        p["commit"] = "unknown (the binary is not inside a git tree)"
    p["binary"] = os.path.realpath(pips)
    st = os.stat(pips)
    p["binary_mtime"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(st.st_mtime))
    # Sources of the binary's tree changed after it was linked: the figures may not be HEAD's.
    newer = 0
    if top:
        for sub in ("core", "scene", "cli", "simd"):
            for dirpath, _, files in os.walk(os.path.join(top, sub)):
                for fn in files:
                    if fn.endswith((".cpp", ".h")) and \
                            os.stat(os.path.join(dirpath, fn)).st_mtime > st.st_mtime:
                        newer += 1
    p["sources_newer_than_binary"] = newer
    version = subprocess.run([pips, "--version"], capture_output=True, text=True)
    p["version"] = version.stdout.strip() if version.returncode == 0 else None
    comment = None
    try:
        r = subprocess.run(["readelf", "-p", ".comment", pips], capture_output=True, text=True)
        m = re.search(r"(GCC: .*|clang version .*)", r.stdout)
        comment = m.group(1).strip() if m else None
    except OSError:
        pass
    p["compiler"] = comment
    cache = os.path.join(os.path.dirname(bin_dir), "CMakeCache.txt")
    build = {}
    if os.path.exists(cache):
        with open(cache) as f:
            for line in f:
                m = re.match(r"(CMAKE_BUILD_TYPE|PIPS_NATIVE|PIPS_MARCH):\w+=(.*)", line)
                if m:
                    build[m.group(1)] = m.group(2).strip()
    p["build"] = build
    cpu, flags, family, model = "unknown", "", "", ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name") and cpu == "unknown":
                    cpu = line.split(":", 1)[1].strip()
                if line.startswith("flags") and not flags:
                    flags = line.split(":", 1)[1]
                # Virtual machines often name the CPU only "AMD EPYC": family and model tell
                # its generation (AMD family 23: Zen 1 and 2, 25: Zen 3 and 4, 26: Zen 5).
                if line.startswith("cpu family") and not family:
                    family = line.split(":", 1)[1].strip()
                if line.startswith("model\t") and not model:
                    model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    if family:
        cpu += f" (family {family} model {model})"
    p["cpu"] = cpu
    p["cores"] = os.cpu_count()
    p["avx512f"] = "avx512f" in flags.split()
    p["avx2"] = "avx2" in flags.split()
    p["kernel"] = platform.release()
    p["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    return p


def loadavg():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")
