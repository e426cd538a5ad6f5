#!/usr/bin/env python3
"""Benchmark (not a test): a sweep of 42 configurations, serially and on two local Dask workers.

The sweep of python -m hsart.eval --sweep over every recording of the shared
datasets folder (HSART_DATASETS, else ../shared/datasets), on the grid
vigilance 0.97, 0.98, 0.99 x sequence length 6, 8, 10, 12, 16, 20, 24 x cell
mean window 0, 256: 42 configurations, each one job per recording.

Two measures:
- the jobs: hsart.eval.sweep() on descriptors computed beforehand, serially
  (hsart.jobs.Runner()) and on a local cluster of two worker processes
  started and warmed beforehand (Runner(workers=2)), what a CI with a running
  cluster pays per sweep. --rounds rounds, interleaved; each figure is the
  best round (this VM's speed drifts by up to 1.6x); the reports must be
  equal. Prints both times and their ratio, serial / two workers.
- the whole command, once each: python -m hsart.eval DATASETS --sweep ...
  without and with --workers 2, from process start to exit, cluster start
  and stop included.

Both use every core of the machine: run it on an otherwise idle machine.

    .venv/bin/python tools/bench/bench_sweep.py [--rounds N]
"""
import argparse
import contextlib
import io
import os
import pathlib
import subprocess
import sys
import time

from hsart import eval as hsart_eval
from hsart.dataset import Dataset
from hsart.jobs import Runner

VIGILANCE = ("0.97", "0.98", "0.99")
LENGTH = ("6", "8", "10", "12", "16", "20", "24")
WINDOW = ("0", "256")
GRID_ARGS = ["--sweep", "--sweep-vigilance", *VIGILANCE, "--sweep-length", *LENGTH, "--sweep-cell-mean-window",
             *WINDOW, "--quiet"]


def recordings_folder():
    env = os.environ.get("HSART_DATASETS")
    return pathlib.Path(env) if env else pathlib.Path(__file__).resolve().parents[3] / "shared" / "datasets"


def prepare(folders):
    """What main() hands sweep(): the recordings' descriptors, the base configuration and the grid."""
    args = hsart_eval.build_parser().parse_args([str(f) for f in folders] + ["--out", "unused"] + GRID_ARGS)
    recordings, exclusion = [], {}
    for folder in folders:
        ds = Dataset(folder)
        joint = hsart_eval.describe_dataset(ds, args)[0]
        recordings.append((ds.name, joint, ds.gt))
        exclusion[ds.name] = hsart_eval.exclusion_of(ds, args)
    base = {"vigilance": args.vigilance, "choice": args.choice, "learning_rate": args.learning_rate,
            "consistency": args.consistency, "tolerance": args.chain_tolerance, "max_gap": args.max_gap,
            "length": args.length, "min_score": args.min_score, "cell_mean_window": args.cell_mean_window,
            "min_candidates": args.min_candidates, "peak_drop": args.peak_drop, "slopes": tuple(args.slopes),
            "capacity": max(len(j) for _, j, _ in recordings), "exclusion": exclusion}
    grid = hsart_eval.sweep_grid([float(v) for v in VIGILANCE], [int(k) for k in LENGTH], [int(w) for w in WINDOW])
    return recordings, base, grid


def timed_sweep(recordings, base, grid, runner):
    start = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        report = hsart_eval.sweep(recordings, base, grid, runner)
    return time.perf_counter() - start, report


def whole_command(folders, extra, out):
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "hsart.eval", *map(str, folders), "--out", str(out), *GRID_ARGS, *extra],
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds of each (default 7)")
    ap.add_argument("--out", default="out/bench_sweep", help="output folder of the whole commands")
    args = ap.parse_args()
    root = recordings_folder()
    folders = sorted(d for d in root.iterdir() if (d / "images").is_dir()) if root.is_dir() else []
    if not folders:
        sys.exit(f"bench_sweep: no recording in {root} (set HSART_DATASETS)")
    recordings, base, grid = prepare(folders)
    jobs = len(grid) * len(recordings)
    print(f"{len(grid)} configurations x {len(recordings)} recordings ({', '.join(n for n, _, _ in recordings)}) = "
          f"{jobs} jobs, {os.cpu_count()} cores")
    serial, parallel = [], []
    with Runner(workers=2, quiet=True) as cluster:
        reference = timed_sweep(recordings, base, grid, cluster)[1]  # warm: the workers import hsart.eval
        for _ in range(args.rounds):
            t, report = timed_sweep(recordings, base, grid, Runner(quiet=True))
            assert report == reference, "the serial sweep differs from the two-worker one"
            serial.append(t)
            t, report = timed_sweep(recordings, base, grid, cluster)
            assert report == reference, "two sweeps on the cluster differ"
            parallel.append(t)
    print(f"jobs: serial {min(serial):.3f} s, two local workers {min(parallel):.3f} s (best of {args.rounds}); "
          f"ratio serial / two workers {min(serial) / min(parallel):.2f}")
    out = pathlib.Path(args.out)
    command_serial = whole_command(folders, [], out / "serial")
    command_dask = whole_command(folders, ["--workers", "2"], out / "workers2")
    same = (out / "serial" / "sweep.json").read_bytes() == (out / "workers2" / "sweep.json").read_bytes()
    print(f"whole command: serial {command_serial:.2f} s, --workers 2 {command_dask:.2f} s (cluster start and stop "
          f"included); ratio {command_serial / command_dask:.2f}; sweep.json {'identical' if same else 'DIFFERS'}")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
