#!/usr/bin/env python3
"""The 1 M-node CSV build at the limit, side by side in each round: one or more
trackprep binaries (e.g. before and after a change), a plain copy of the same
nodes.csv (`cp` + `sync` of the copy) and, with --peer-python, the numpy +
polars peer (bench/numpy_baseline.py --writer polars-csv); each round's ratios
and their medians, with the load average before each round.

    cargo run --release --features synthetic --example main_line -- 100 42 > /tmp/main_line.csv
    bench/csv_side_by_side.py /tmp/main_line.csv target/release/trackprep [OTHER_BINARY…] \\
        --rounds 3 --peer-python target/bench-venv/bin/python
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path


def timed(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("table")
    p.add_argument("binaries", nargs="+")
    p.add_argument("--spacing", default="0.1")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--peer-python")
    p.add_argument("--dir", help="folder for the outputs (default: a temporary one)")
    a = p.parse_args()
    work = Path(a.dir or tempfile.mkdtemp(prefix="csv_side_by_side."))
    script = Path(__file__).resolve().parent / "numpy_baseline.py"
    stem = Path(a.table).stem
    times = {b: [] for b in a.binaries}
    copies, peers = [], []
    nodes = None
    for r in range(1, a.rounds + 1):
        load = " ".join(open("/proc/loadavg").read().split()[:3])
        row = []
        for k, b in enumerate(a.binaries):
            out = work / f"out{k}"
            t = timed([b, "build", a.table, "--spacing", a.spacing, "--out", str(out), "-q"])
            times[b].append(t)
            row.append(f"{b}: {t:.3f} s")
            nodes = out / f"{stem}.nodes.csv"
        copy = work / "copy.csv"
        copy.unlink(missing_ok=True)
        c = timed(["sh", "-c", f'cp "{nodes}" "{copy}" && sync "{copy}"'])
        copies.append(c)
        row.append(f"cp + sync: {c:.3f} s")
        if a.peer_python:
            peer = work / "peer.csv"
            t = timed([a.peer_python, str(script), a.table, "--spacing", a.spacing, "--writer", "polars-csv", "--out", str(peer)])
            peers.append(t)
            peer.unlink(missing_ok=True)
            row.append(f"peer: {t:.3f} s")
        print(f"round {r} (load average {load}): " + "; ".join(row), flush=True)
    size = os.path.getsize(nodes)
    print(f"medians of {a.rounds} rounds, nodes.csv {size} bytes; cp + sync {statistics.median(copies):.3f} s"
          + (f", peer {statistics.median(peers):.3f} s" if peers else ""))
    for b in a.binaries:
        t = times[b]
        line = f"  {b}: build {statistics.median(t):.3f} s, build/copy {statistics.median([x / c for x, c in zip(t, copies)]):.2f}×"
        if peers:
            line += f", peer/build {statistics.median([p / x for p, x in zip(peers, t)]):.1f}×"
        print(line)


if __name__ == "__main__":
    main()
