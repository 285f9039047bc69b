#!/usr/bin/env python3
"""Benchmark of exports: exporting a project of simulated demonstrations as
LeRobot and as a bundle, throughput and peak RSS, beside the same LeRobot
export done by a short pyarrow script (scripts/lerobot_peer.py) over the same
data.

    python scripts/bench_export.py --bin target/release/taskstudio --sizes 100,1000 [--json OUT.json] [--repeat 3]

The python running it needs pyarrow (the peer and the data check use it). For
each size N it simulates N cloth demonstrations (seed 2016) into a temporary
bundle, imports them into a temporary data directory, and runs each export as
its own child process, timed with time.perf_counter and its peak RSS taken
from os.wait4 (ru_maxrss). Wall time is the best of --repeat runs, peak RSS
the largest. It prints one Markdown table of every run, one of peak RSS at the
smallest size against the largest (memory that grows with the project shows
there), and whether our LeRobot data file and the peer's hold the same data.

ru_maxrss of a child starts at its parent's resident size (Linux carries the
parent's high-water mark across fork and exec), so this process imports
nothing heavy: pyarrow is only used in the child that compares the outputs
(`--compare`). The floor that leaves is printed as the RSS of `true`.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PEER = os.path.join(HERE, "lerobot_peer.py")
SEED = 2016
TOOLS = [
    ("lerobot", "taskstudio export --format lerobot"),
    ("bundle", "taskstudio export --format bundle"),
    ("peer", "pyarrow script (lerobot_peer.py)"),
]


def measure(cmd, log):
    """(wall seconds, peak RSS in MiB) of `cmd` run as a child process."""
    with open(log, "wb") as out:
        start = time.perf_counter()
        child = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        with open(log, errors="replace") as f:
            tail = f.read()[-2000:]
        sys.exit(f"bench_export: {' '.join(cmd)} failed ({child.returncode}):\n{tail}")
    return wall, usage.ru_maxrss / 1024.0  # KiB on Linux


def folder_mib(path):
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, files in os.walk(path) for f in files) / 2**20


def total_frames(lerobot_dir):
    with open(os.path.join(lerobot_dir, "meta/info.json")) as f:
        return json.load(f)["total_frames"]


def compare(ours, peer):
    """Runs in a child: whether two LeRobot outputs hold the same frames
    (the data file), and the same episodes and tasks in the columns both
    write. Prints a JSON report."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    def floats(t):
        return pa.types.is_floating(t) or (pa.types.is_fixed_size_list(t) and pa.types.is_floating(t.value_type))

    def column_problem(name, a, b):
        if not a.type.equals(b.type):
            return f"{name}: type {a.type} vs {b.type}"
        a, b = a.combine_chunks(), b.combine_chunks()
        if pa.types.is_list(a.type):  # the episodes' task lists: a few short rows
            same = a.to_pylist() == b.to_pylist()
            return None if same else f"{name}: {a.to_pylist()[:3]} ... vs {b.to_pylist()[:3]} ..."
        if pa.types.is_fixed_size_list(a.type):
            a, b = a.flatten(), b.flatten()
        if floats(a.type):
            a, b = pc.cast(a, pa.float64()), pc.cast(b, pa.float64())
            close = pc.less_equal(pc.abs(pc.subtract(a, b)), pc.multiply(pc.max_element_wise(pc.abs(a), 1.0), 1e-6))
            ok = pc.or_kleene(close, pc.and_(pc.is_nan(a), pc.is_nan(b)))
        else:
            ok = pc.equal(a, b)
        ok = pc.fill_null(ok, False)
        if not pc.all(ok).as_py():
            first = pc.index(ok, False).as_py()
            return f"{name}: first difference at value {first}: {a[first]} vs {b[first]}"
        return None

    def table_report(path):
        a, b = pq.read_table(os.path.join(ours, path)), pq.read_table(os.path.join(peer, path))
        common = [c for c in a.column_names if c in b.column_names]
        problems = []
        if a.num_rows != b.num_rows:
            problems.append(f"{a.num_rows} rows vs {b.num_rows}")
        else:
            problems += [p for c in common if (p := column_problem(c, a[c], b[c]))]
        return {
            "equal": not problems and a.column_names == b.column_names,
            "equal_in_common_columns": not problems,
            "rows": [a.num_rows, b.num_rows],
            "only_ours": [c for c in a.column_names if c not in b.column_names],
            "only_peer": [c for c in b.column_names if c not in a.column_names],
            "problems": problems,
        }

    report = {p: table_report(p) for p in
              ("data/chunk-000/file-000.parquet", "meta/episodes/chunk-000/file-000.parquet", "meta/tasks.parquet")}
    data = pq.ParquetFile(os.path.join(ours, "data/chunk-000/file-000.parquet")).metadata
    peer_data = pq.ParquetFile(os.path.join(peer, "data/chunk-000/file-000.parquet")).metadata
    report["row_groups"] = [data.num_row_groups, peer_data.num_row_groups]
    print(json.dumps(report))


def bench_size(binary, n, repeat, work):
    bundle, data_dir = os.path.join(work, "bundle"), os.path.join(work, "data")
    log = os.path.join(work, "log.txt")
    measure([binary, "simulate", "cloth", "--demonstrations", str(n), "--seed", str(SEED), "--out", bundle], log)
    measure([binary, "import", bundle, "--data-dir", data_dir], log)
    with open(log) as f:
        found = re.search(r"imported project (\S+)", f.read())
    if not found:
        sys.exit(f"bench_export: no project id in the output of import:\n{open(log).read()}")
    project = found.group(1)

    commands = {
        "lerobot": lambda out: [binary, "export", "--data-dir", data_dir, "--project", project,
                                "--format", "lerobot", "--out", out],
        "bundle": lambda out: [binary, "export", "--data-dir", data_dir, "--project", project,
                               "--format", "bundle", "--out", out],
        "peer": lambda out: [sys.executable, PEER, bundle, out],
    }
    rows = []
    for tool, title in TOOLS:
        out = os.path.join(work, f"out-{tool}")
        walls, rss = [], 0.0
        for _ in range(repeat):
            shutil.rmtree(out, ignore_errors=True)
            wall, peak = measure(commands[tool](out), log)
            walls.append(wall)
            rss = max(rss, peak)
        wall = min(walls)
        frames = total_frames(out) if tool != "bundle" else None
        rows.append({
            "demonstrations": n, "tool": tool, "title": title, "frames": frames,
            "wall_s": wall, "walls_s": walls,
            "frames_per_s": frames / wall if frames is not None else None,
            "demos_per_s": n / wall, "peak_rss_mib": rss, "output_mib": folder_mib(out),
        })

    frames = {r["tool"]: r["frames"] for r in rows}
    check = subprocess.run([sys.executable, __file__, "--compare", os.path.join(work, "out-lerobot"),
                            os.path.join(work, "out-peer")], capture_output=True, text=True)
    if check.returncode != 0:
        sys.exit(f"bench_export: the data check failed:\n{check.stderr}")
    return rows, {"frames_agree": frames["lerobot"] == frames["peer"],
                  "compare": json.loads(check.stdout)}


def fmt(v, digits=2):
    if v is None:
        return "—"
    if isinstance(v, int):
        return f"{v:,}"
    return f"{v:,.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", help="the taskstudio binary (the release build for numbers to report)")
    ap.add_argument("--sizes", default="100,1000", help="project sizes, comma-separated (default 100,1000)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per export; the best wall time counts (default 3)")
    ap.add_argument("--json", help="also write every number to this file")
    ap.add_argument("--compare", nargs=2, metavar=("OURS", "PEER"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.compare:
        return compare(*args.compare)
    if not args.bin:
        ap.error("--bin is required")
    binary = os.path.abspath(args.bin)
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]

    floor_dir = tempfile.mkdtemp(prefix="bench-export-")
    try:
        _, floor = measure(["true"], os.path.join(floor_dir, "log.txt"))
    finally:
        shutil.rmtree(floor_dir, ignore_errors=True)

    rows, checks = [], {}
    for n in sizes:
        work = tempfile.mkdtemp(prefix=f"bench-export-{n}-")
        try:
            print(f"exporting {n} demonstrations ...", file=sys.stderr, flush=True)
            got, checks[n] = bench_size(binary, n, args.repeat, work)
            rows += got
        finally:
            shutil.rmtree(work, ignore_errors=True)

    print(f"\n### Export of a project of simulated cloth demonstrations (seed {SEED})\n")
    print(f"binary: {binary}; wall time best of {args.repeat}, peak RSS the largest (ru_maxrss via os.wait4; "
          f"floor {floor:.1f} MiB, the driver's own)\n")
    print("| demonstrations | tool | frames | wall s | frames/s | demos/s | peak RSS MiB | output MiB |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['demonstrations']:,} | {r['title']} | {fmt(r['frames'])} | {fmt(r['wall_s'], 3)} | "
              f"{fmt(r['frames_per_s'], 0)} | {fmt(r['demos_per_s'], 0)} | {fmt(r['peak_rss_mib'], 1)} | "
              f"{fmt(r['output_mib'], 1)} |")

    lo, hi = min(sizes), max(sizes)
    print(f"\n### Peak RSS at {hi:,} demonstrations vs at {lo:,}\n")
    print(f"| tool | at {lo:,} MiB | at {hi:,} MiB | ratio |")
    print("|---|---:|---:|---:|")
    for tool, title in TOOLS:
        rss = {r["demonstrations"]: r["peak_rss_mib"] for r in rows if r["tool"] == tool}
        print(f"| {title} | {rss[lo]:.1f} | {rss[hi]:.1f} | {rss[hi] / rss[lo]:.2f} |")

    print()
    for n in sizes:
        c = checks[n]
        data = c["compare"]["data/chunk-000/file-000.parquet"]
        if not c["frames_agree"]:
            mine = next(r["frames"] for r in rows if r["demonstrations"] == n and r["tool"] == "lerobot")
            peer = next(r["frames"] for r in rows if r["demonstrations"] == n and r["tool"] == "peer")
            print(f"WARNING: {n} demonstrations: total_frames {mine} (taskstudio) vs {peer} (peer)")
        extra = f" (taskstudio's own columns left out: {', '.join(data['only_ours'])})" if data["only_ours"] else ""
        print(f"{n:,} demonstrations: data equal: {'yes' if data['equal_in_common_columns'] else 'no'}{extra}")
        for path, t in c["compare"].items():
            if path != "row_groups" and t["problems"]:
                print(f"  {path}: " + "; ".join(t["problems"][:5]))
        meta = [p for p in ("meta/episodes/chunk-000/file-000.parquet", "meta/tasks.parquet")
                if not c["compare"][p]["equal_in_common_columns"]]
        print(f"  episodes and tasks equal: {'yes' if not meta else 'no (' + ', '.join(meta) + ')'}; "
              f"row groups {c['compare']['row_groups'][0]} (taskstudio) vs {c['compare']['row_groups'][1]} (peer)")

    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump({"binary": binary, "seed": SEED, "repeat": args.repeat, "rss_floor_mib": floor,
                       "results": rows, "checks": {str(n): c for n, c in checks.items()}}, f, indent=2)


if __name__ == "__main__":
    main()
