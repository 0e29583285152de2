"""Python against the command line on the same 1M-node build.

    cargo run --release --example main_line -- 100 42 > /tmp/main_line.csv
    PROFILE=release python/run-tests.sh          # installs the release package
    target/python-package-venv/bin/python bench/python_package.py /tmp/main_line.csv --spacing 0.1

Prints the best of --repeat runs of: the CLI's build to CSV, the Python
build to arrays, the same plus the pandas and polars DataFrames, and the
Python build writing the CLI's files; with the peak RSS of this process.
"""

import argparse
import os
import resource
import subprocess
import tempfile
import time

import trackprep


def best(repeat, job):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = job()
        times.append(time.perf_counter() - start)
        del result
    return min(times)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("table")
    p.add_argument("--spacing", type=float, default=0.1)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--bin", default="target/release/trackprep")
    a = p.parse_args()
    out = tempfile.mkdtemp()
    nodes = trackprep.build(a.table, spacing=a.spacing).node_count
    rows = []

    def cli():
        subprocess.run([a.bin, "build", a.table, "--spacing", str(a.spacing), "--out", out, "-q"], check=True)

    rows.append(("CLI: trackprep build → nodes.csv + joints.csv", best(a.repeat, cli)))
    rows.append(("Python: trackprep.build (NumPy arrays)", best(a.repeat, lambda: trackprep.build(a.table, spacing=a.spacing))))
    rows.append(("Python: trackprep.build(...).nodes (pandas)", best(a.repeat, lambda: trackprep.build(a.table, spacing=a.spacing).nodes)))
    rows.append(("Python: trackprep.build(...).to_polars()", best(a.repeat, lambda: trackprep.build(a.table, spacing=a.spacing).to_polars())))
    rows.append(("Python: trackprep.build(...).write(dir) (the CLI's files)", best(a.repeat, lambda: trackprep.build(a.table, spacing=a.spacing).write(out))))
    print(f"{nodes:,} nodes, best of {a.repeat}, {os.cpu_count()} cores")
    for name, t in rows:
        print(f"{name:60s} {t:6.3f} s  {nodes / t / 1e6:5.2f} M nodes/s")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak RSS of the Python process: {peak:.0f} MiB")


if __name__ == "__main__":
    main()
