#!/usr/bin/env python3
"""mesh_bench_test PIPS_BENCH SCRATCH_DIR: the trace suite on a mesh of the user's
(pips_bench --mesh FILE.obj), run as a user runs it on a generated mesh: the card pile cards7
written as OBJ by pips_bench --write-obj. Every benchmark must run (each checks its kernel
against the scalar reference before timing it), pips' kernels must agree with it exactly, and
scripts/bench_report must write the mesh table. Bad --mesh arguments must fail with one line.
Registered with CTest (bench/CMakeLists.txt)."""

import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAILED: {what}")


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def main():
    bench, scratch = sys.argv[1], sys.argv[2]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    obj = os.path.join(scratch, "cards7.obj")
    r = run([bench, "--write-obj", "cards7", obj])
    check(r.returncode == 0, f"--write-obj: exit {r.returncode}: {r.stderr}")
    check("wrote 10500 triangles of cards7" in r.stdout, f"--write-obj said {r.stdout!r}")

    out = os.path.join(scratch, "mesh.json")
    r = run([bench, "--mesh", obj, "--benchmark_min_time=0.01",
             f"--benchmark_out={out}", "--benchmark_out_format=json"])
    check(r.returncode == 0, f"--mesh: exit {r.returncode}: {r.stderr[-2000:]}")
    with open(out, encoding="utf-8") as f:
        runs = json.load(f)["benchmarks"]
    names = {b["run_name"] for b in runs}
    # 3 ray sets x 4 kernels (2 without Embree) x 1 and 2 threads; only mesh/ without a filter.
    kernels = {n.split("/")[3] for n in names}
    check(all(n.startswith("mesh/cards7/") for n in names), f"other benchmarks ran: {names}")
    check({"pips1", "pipsK"} <= kernels, f"kernels {kernels}")
    check(len(runs) == 3 * len(kernels) * 2, f"{len(runs)} runs for kernels {kernels}")
    hits = {}
    for b in runs:
        name = b["run_name"]
        check("error_occurred" not in b, f"{name}: {b.get('error_message')}")
        rays = name.split("/")[2]
        check(b.get("rays", 0) > 0 and b.get("hits", 0) > 0, f"{name}: rays or hits 0")
        if rays == "primary":
            check(b["rays"] == 1024 * 768, f"{name}: {b['rays']} camera rays")
        if name.split("/")[3].startswith("pips"):
            check(b["hit_mismatches"] == 0 and b["prim_mismatches"] == 0,
                  f"{name}: differs from the scalar reference")
            hits.setdefault(rays, set()).add(b["hits"])
    for rays, counts in hits.items():
        check(len(counts) == 1, f"{rays}: pips kernels found {counts} hits")

    doc = os.path.join(scratch, "benchmarks.md")
    shutil.copy(os.path.join(ROOT, "docs", "benchmarks.md"), doc)
    r = run([sys.executable, os.path.join(ROOT, "scripts", "bench_report"), out, "--doc", doc,
             "--command", "pips_bench --mesh cards7.obj"])
    check(r.returncode == 0, f"bench_report: exit {r.returncode}: {r.stderr}")
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    block = text[text.find("<!-- mesh:begin -->"):text.find("<!-- mesh:end -->")]
    rows = [l for l in block.splitlines() if l.startswith("| cards7 | ")]
    check(len(rows) == 6, f"mesh table has {len(rows)} rows: {block[:2000]}")
    check("pips_bench --mesh cards7.obj" in block, "the table names its command")

    # Bad arguments: one line naming the file or the option, exit 1 (unreadable) or 2 (usage).
    iv = os.path.join(ROOT, "tests", "install", "scene.iv")
    missing = os.path.join(scratch, "missing.obj")
    for args, code, word in [(["--mesh", missing], 1, missing), (["--mesh"], 2, "--mesh"),
                             (["--mesh", iv], 1, "primitives other than triangles"),
                             (["--mesh", obj, "--mesh", obj], 1, "two meshes named 'cards7'"),
                             (["--write-obj", "cards8", obj], 1, "cards8")]:
        r = run([bench] + args)
        check(r.returncode == code and r.stderr.count("\n") == 1 and word in r.stderr,
              f"pips_bench {' '.join(args)}: exit {r.returncode}, {r.stderr!r}")

    print(f"mesh_bench_test: {len(runs)} mesh benchmarks; "
          f"{'all checks passed' if not failures else f'{len(failures)} failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
