"""Evaluate loop-closure detection on a dataset (SPEC sections 4 and 5).

    python -m hsart.eval DATASET --out DIR [options]

Runs the C pipeline (descriptor, Fuzzy ART memory, loop layers) over the
frames, and on the same frames the baselines:
  paper              the published method: single-frame view-cell re-activation
  temporal           ours: the same memory with the temporal filter, sequence
                     matching over the view cells (include/hsart/seq.h)
  temporal_uncentred the same without centring each cell on its mean match
                     (--cell-mean-window 0): what that step adds
  chain              the same memory with the simpler consistency-chain filter
                     (k consecutive candidates whose matched frames advance together)
  nearest_neighbour  brute force over all stored descriptors (best Fuzzy-ART
                     match |min(I_t, I_r)| with r < t - exclusion), single frame
  separate_hs        the authors' earlier descriptor, separate H and S
                     histograms per patch, with our memory and temporal filter
Each method's detections are ranked by its score; the precision-recall curve
sweeps the threshold. Writes DIR/metrics.json (method `temporal` at the top
level, every method under "methods"), DIR/frames.csv (the temporal method),
and plots (precision-recall, detections against the ground truth, the
trajectory where positions exist). --sweep tries a grid of vigilance and
sequence length and picks the best by recall at 100% precision.
"""
import argparse
import csv
import json
import pathlib
import sys
import time

import numpy as np

from .dataset import Dataset, DatasetError
from .loop import Tracker
from .metrics import evaluate
from .vision import Describer, hs_quantize

METHODS = ("paper", "temporal", "temporal_uncentred", "chain", "nearest_neighbour", "separate_hs")


class Progress:
    """A one-line progress bar on stderr (silent when quiet)."""

    def __init__(self, label, total, quiet=False):
        self.label, self.total, self.quiet = label, total, quiet
        self.start = time.perf_counter()
        self.shown = -1

    def __call__(self, done):
        if self.quiet:
            return
        pct = int(100 * done / max(1, self.total))
        if pct == self.shown and done != self.total:
            return
        self.shown = pct
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        rate = done / max(1e-9, time.perf_counter() - self.start)
        sys.stderr.write(f"\r{self.label:<22} [{bar}] {done}/{self.total} {rate:7.1f}/s")
        if done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def separate_hs(bins, nh, ns, grid, horizon):
    """Per patch: an NH hue histogram then an NS saturation histogram, each sum-normalized (SPEC 2 rounding)."""
    height, width = bins.shape
    window = bins[: (height // 2 if horizon is None else horizon)]
    gx, gy = grid
    h, w = window.shape
    out = []
    for j in range(gy):
        for i in range(gx):
            patch = window[j * h // gy:(j + 1) * h // gy, i * w // gx:(i + 1) * w // gx].ravel().astype(np.int64)
            n = patch.size
            for counts in (np.bincount(patch // ns, minlength=nh), np.bincount(patch % ns, minlength=ns)):
                out.append((counts * 65535 + n // 2) // n)
    return np.concatenate(out).astype(np.uint16)


def describe_dataset(ds, args):
    """Joint descriptors (C) and separate-HS descriptors of every frame, and the describe time."""
    joint, separate, seconds = [], [], 0.0
    describer = None
    progress = Progress("describing", len(ds), args.quiet)
    for t, img in enumerate(ds.frames()):
        if describer is None:
            describer = Describer(img.shape, args.hue_bins, args.sat_bins, tuple(args.grid), None, args.horizon,
                                  args.step)
        start = time.perf_counter()
        joint.append(describer(img))
        seconds += time.perf_counter() - start
        if "separate_hs" in args.methods:
            bins = hs_quantize(img, args.hue_bins, args.sat_bins).astype(np.int64)
            separate.append(separate_hs(bins, args.hue_bins, args.sat_bins, args.grid, args.horizon))
        progress(t + 1)
    return np.stack(joint), (np.stack(separate) if separate else None), seconds, describer.shape


def run_memory(descriptors, cfg, filter="sequence"):
    """The C memory and loop layers over precomputed descriptors; per-frame decisions, seconds, cells."""
    tracker = Tracker(descriptors.shape[1], capacity=cfg["capacity"], vigilance=cfg["vigilance"],
                      choice=cfg["choice"], learning_rate=cfg["learning_rate"],
                      exclusion_frames=cfg["exclusion_frames"], consistency=cfg["consistency"],
                      tolerance=cfg["tolerance"], max_gap=cfg["max_gap"], filter=filter, length=cfg["length"],
                      history=max(1, len(descriptors)), min_score=cfg["min_score"],
                      cell_mean_window=cfg["cell_mean_window"])
    start = time.perf_counter()
    decisions = [tracker.process_descriptor(d) for d in descriptors]
    return decisions, time.perf_counter() - start, len(tracker.memory)


def nearest_neighbour(descriptors, exclusion):
    """For each t, the r < t - exclusion with the largest |min(I_t, I_r)|; score = that match / |I|."""
    a = descriptors.astype(np.int64)
    dim = a.shape[1]
    out = []
    for t in range(len(a)):
        last = t - exclusion
        if last <= 0:
            continue
        ref = a[:last]
        match = np.minimum(ref, a[t]).sum(axis=1) + np.minimum(65535 - ref, 65535 - a[t]).sum(axis=1)
        r = int(np.argmax(match))
        out.append((t, r, match[r] / (dim * 65535)))  # |I| = dim * 65535
    return out


def detections_of(decisions, kind):
    """paper: single-frame candidates; temporal: the sequence filter's best frame, scored (the
    threshold is the curve's); chain: the loops the chain filter accepts."""
    if kind == "paper":
        return [(d.frame, d.candidate_frame, d.candidate_score) for d in decisions if d.candidate]
    if kind == "temporal":
        return [(d.frame, d.best_frame, d.score) for d in decisions if d.best_frame >= 0]
    return [(d.frame, d.matched_frame, d.score) for d in decisions if d.loop]


def summarize(curve, detections):
    return {"recall_at_100_precision": round(curve.recall_at_100_precision, 6),
            "average_precision": round(curve.average_precision, 6), "detections": len(detections)}


def run_all(ds, joint, separate, cfg, methods):
    results, curves = {}, {}
    decisions, seconds, cells = run_memory(joint, cfg)
    for name in ("paper", "temporal"):
        if name in methods:
            det = detections_of(decisions, name)
            curves[name] = (evaluate(det, ds.gt), det)
    if "temporal_uncentred" in methods:
        plain_decisions, _, _ = run_memory(joint, dict(cfg, cell_mean_window=0))
        det = detections_of(plain_decisions, "temporal")
        curves["temporal_uncentred"] = (evaluate(det, ds.gt), det)
    if "chain" in methods:
        chain_decisions, _, _ = run_memory(joint, cfg, filter="chain")
        det = detections_of(chain_decisions, "chain")
        curves["chain"] = (evaluate(det, ds.gt), det)
    if "nearest_neighbour" in methods:
        det = nearest_neighbour(joint, cfg["exclusion_frames"])
        curves["nearest_neighbour"] = (evaluate(det, ds.gt), det)
    if "separate_hs" in methods and separate is not None:
        sep_decisions, _, _ = run_memory(separate, cfg)
        det = detections_of(sep_decisions, "temporal")
        curves["separate_hs"] = (evaluate(det, ds.gt), det)
    for name, (curve, det) in curves.items():
        results[name] = summarize(curve, det)
    return results, curves, decisions, seconds, cells


def sweep(ds, joint, cfg, quiet):
    """Vigilance x sequence length for the temporal method; prints the table, returns the best config."""
    rows = []
    grid = [(v, k) for v in (0.97, 0.975, 0.98, 0.985, 0.99, 0.993, 0.995) for k in (1, 4, 8, 12, 16, 24)]
    progress = Progress("sweeping", len(grid), quiet)
    for i, (v, k) in enumerate(grid):
        c = dict(cfg, vigilance=v, length=k)
        decisions, _, cells = run_memory(joint, c)
        det = detections_of(decisions, "temporal")
        curve = evaluate(det, ds.gt)
        rows.append((curve.recall_at_100_precision, curve.average_precision, v, k, cells, len(det)))
        progress(i + 1)
    print(f"{'vigilance':>9} {'length':>6} {'cells':>6} {'detections':>10} {'R@100P':>7} {'AP':>6}")
    for r100, ap, v, k, cells, n in rows:
        print(f"{v:>9.3f} {k:>6d} {cells:>6d} {n:>10d} {r100:>7.3f} {ap:>6.3f}")
    best = max(rows, key=lambda r: (r[0], r[1]))
    print(f"best by recall at 100% precision: vigilance {best[2]}, length {best[3]} "
          f"(R@100P {best[0]:.3f}, AP {best[1]:.3f})")
    return dict(cfg, vigilance=best[2], length=best[3])


def write_frames_csv(path, decisions):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["frame", "cell", "new", "loop", "matched_frame", "score", "candidate_frame", "candidate_score"])
        for d in decisions:
            w.writerow([d.frame, d.cell, int(d.is_new), int(d.loop), d.matched_frame, f"{d.score:.6f}",
                        d.candidate_frame, f"{d.candidate_score:.6f}"])


def plot(out, ds, curves, decisions):
    """PR curves, detections on the ground-truth matrix, and the trajectory (with positions)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plots (pip install matplotlib)", file=sys.stderr)
        return []
    written = []
    fig, ax = plt.subplots(figsize=(5, 4))
    for name, (curve, _) in curves.items():
        if len(curve.recall):
            ax.plot(curve.recall, curve.precision, label=f"{name} (R@100P {curve.recall_at_100_precision:.2f})")
    ax.set(xlabel="recall", ylabel="precision", xlim=(0, 1), ylim=(0, 1.05), title=f"{ds.name}: precision-recall")
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(out / "precision_recall.png", dpi=120)
    written.append("precision_recall.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 5))
    q, r = np.nonzero(ds.gt)
    ax.scatter(r, q, s=2, c="0.8", label="ground truth")
    det = [d for d in decisions if d.loop]
    good = [d for d in det if ds.gt[d.frame, d.matched_frame]]
    bad = [d for d in det if not ds.gt[d.frame, d.matched_frame]]
    ax.scatter([d.matched_frame for d in good], [d.frame for d in good], s=6, c="green", label="correct")
    ax.scatter([d.matched_frame for d in bad], [d.frame for d in bad], s=6, c="red", label="false")
    ax.set(xlabel="matched frame", ylabel="query frame", title="temporal: detections")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "detections.png", dpi=120)
    written.append("detections.png")
    plt.close(fig)

    if ds.positions is not None:
        p = ds.positions
        fig, ax = plt.subplots(figsize=(6, 5))
        ax.plot(p[:, 0], p[:, 1], c="0.6", lw=1, label="route")
        for d in det:
            colour = "green" if ds.gt[d.frame, d.matched_frame] else "red"
            ax.plot([p[d.frame, 0], p[d.matched_frame, 0]], [p[d.frame, 1], p[d.matched_frame, 1]], c=colour, lw=0.8)
            ax.scatter(p[d.frame, 0], p[d.frame, 1], s=5, c=colour)
        ax.set(xlabel="x (m)", ylabel="y (m)", title="loop closures: correct green, false red", aspect="equal")
        fig.tight_layout()
        fig.savefig(out / "trajectory.png", dpi=120)
        written.append("trajectory.png")
        plt.close(fig)
    return written


def exclusion_of(ds, args):
    """--exclusion, else the dataset's exclusion_frames, else 10 frames."""
    if args.exclusion is not None or "exclusion_frames" in ds.meta:
        return ds.exclusion_frames
    return 10


def build_parser():
    ap = argparse.ArgumentParser(prog="python -m hsart.eval", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset", help="dataset folder (SPEC section 4)")
    ap.add_argument("--out", required=True, help="output folder for metrics.json, frames.csv and plots")
    g = ap.add_argument_group("descriptor")
    g.add_argument("--hue-bins", type=int, default=8, help="hue bins NH (default 8)")
    g.add_argument("--sat-bins", type=int, default=4, help="saturation bins NS (default 4)")
    g.add_argument("--grid", type=int, nargs=2, default=[2, 2], metavar=("COLS", "ROWS"), help="grid (default 2 2)")
    g.add_argument("--step", type=int, default=1, help="pixel step (default 1)")
    g.add_argument("--horizon", type=int, default=None, help="rows above the horizon (default H/2)")
    g = ap.add_argument_group("memory")
    g.add_argument("--vigilance", type=float, default=0.98, help="vigilance rho in [0, 1] (default 0.98)")
    g.add_argument("--choice", type=float, default=0.001, help="choice alpha in (0, 1] (default 0.001)")
    g.add_argument("--learning-rate", type=float, default=1.0, help="learning rate beta in (0, 1] (default 1)")
    g.add_argument("--capacity", type=int, default=None, help="most cells (default: the number of frames)")
    g = ap.add_argument_group("loop detection (temporal: sequence matching; chain: the consistency chain)")
    g.add_argument("--exclusion", type=int, default=None,
                   help="exclusion window in frames (default: dataset.json exclusion_frames, else 10)")
    g.add_argument("--length", type=int, default=12, help="temporal: frames per sequence (default 12)")
    g.add_argument("--min-score", type=float, default=2.0,
                   help="temporal: mean normalized match a loop needs, for frames.csv's loop column (default 2.0); "
                        "the curves sweep it")
    g.add_argument("--cell-mean-window", type=int, default=256,
                   help="temporal: frames in each cell's mean match, subtracted from its match against perceptual "
                        "aliasing; 0 turns it off (default 256)")
    g.add_argument("--consistency", type=int, default=2, help="chain: consecutive consistent candidates (default 2)")
    g.add_argument("--tolerance", type=int, default=2, help="chain: frames of slack between matched frames (default 2)")
    g.add_argument("--max-gap", type=int, default=1, help="chain: frames a chain may skip between candidates (default 1)")
    g.add_argument("--gt-radius", type=float, default=None, help="ground-truth radius in metres (positions only)")
    g = ap.add_argument_group("run")
    g.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS, help="methods to run (default all)")
    g.add_argument("--sweep", action="store_true", help="sweep vigilance x sequence length, then report the best")
    g.add_argument("--no-plots", action="store_true", help="skip the plots")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        ds = Dataset(args.dataset, exclusion_frames=args.exclusion, gt_radius_m=args.gt_radius)
    except DatasetError as exc:
        print(f"hsart.eval: {exc}", file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cfg = {"vigilance": args.vigilance, "choice": args.choice, "learning_rate": args.learning_rate,
           "capacity": args.capacity or len(ds), "exclusion_frames": exclusion_of(ds, args), "consistency": args.consistency,
           "tolerance": args.tolerance, "max_gap": args.max_gap, "length": args.length,
           "min_score": args.min_score, "cell_mean_window": args.cell_mean_window}
    joint, separate, describe_s, shape = describe_dataset(ds, args)
    if args.sweep:
        cfg = sweep(ds, joint, cfg, args.quiet)
    results, curves, decisions, memory_s, cells = run_all(ds, joint, separate, cfg, args.methods)
    ours = results.get("temporal", next(iter(results.values())))
    metrics = {
        "dataset": ds.name, "frames": len(ds), "gt_pairs": int(ds.gt.sum()),
        "positive_queries": int(ds.gt.any(axis=1).sum()), "detections": ours["detections"],
        "recall_at_100_precision": ours["recall_at_100_precision"], "average_precision": ours["average_precision"],
        "cells": cells, "frames_per_second": round(len(ds) / max(1e-9, describe_s + memory_s), 1),
        "config": dict(cfg, hue_bins=args.hue_bins, sat_bins=args.sat_bins, grid=list(args.grid), step=args.step,
                       horizon=args.horizon, norm="sum", gt_radius_m=ds.gt_radius_m, frame_shape=list(shape),
                       method="temporal"),
        "methods": results,
    }
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    write_frames_csv(out / "frames.csv", decisions)
    plots = [] if args.no_plots else plot(out, ds, curves, decisions)
    print(f"{ds.name}: {len(ds)} frames, {metrics['positive_queries']} positive queries, {cells} cells, "
          f"{metrics['frames_per_second']} frames/s (describe + memory + loop, decoding excluded)")
    print(f"{'method':<18} {'R@100P':>7} {'AP':>7} {'detections':>10}")
    for name, r in results.items():
        print(f"{name:<18} {r['recall_at_100_precision']:>7.3f} {r['average_precision']:>7.3f} {r['detections']:>10}")
    print(f"wrote {out / 'metrics.json'}, {out / 'frames.csv'}" + "".join(f", {out / p}" for p in plots))
    return 0


if __name__ == "__main__":
    sys.exit(main())
