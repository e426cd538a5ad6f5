#!/usr/bin/env python3
"""Benchmark (not a test): VisualMemory.present against cell count.

For 100; 1,000; 10,000; 100,000 cells of length 128, in one process:
- hsart: present(learn=False), one pass over every cell;
- numpy: np.minimum(I, W).sum(axis=1) over the same weights (the min-sum alone);
- plain sum: numpy's sum over the same weight bytes (a memory-bandwidth peer);
- artlib: FuzzyART.partial_fit of one sample on a model holding the same cells
  (skipped past --artlib-max cells, it is slow; needs the artlib extra).
Prints ns per cell, the ratios, and bytes of weights read per second.

Timing: each peer is measured in --rounds rounds, interleaved (hsart, numpy,
plain sum, artlib, then again), each round the mean of calls over a time
budget; every figure is the best round of its peer. This VM's speed drifts by
up to 1.6x over seconds, and the best round of each peer is the least
disturbed one: the same rule for all peers keeps the ratios fair.

    .venv/bin/python tools/bench_memory.py [--artlib-max N] [--rounds N]
"""
import argparse
import time

import numpy as np

import hsart

DIM = 128


def filled_memory(cells, rng):
    """A memory holding `cells` random committed cells, written directly (benchmark only)."""
    mem = hsart.VisualMemory(DIM, cells, 0.98)
    a = rng.integers(0, 65536, (cells, DIM), dtype=np.uint16)
    mem._weights[:] = np.hstack([a, 65535 - a])
    mem._cells["weight_sum"] = mem._weights.sum(axis=1, dtype=np.uint64)
    mem._cells["activations"] = 1
    mem._art.count = cells
    return mem


def per_call(fn, budget_s=0.1, min_calls=2):
    """Mean seconds per call of fn over one round of at least budget_s."""
    calls, start = 0, time.perf_counter()
    while calls < min_calls or time.perf_counter() - start < budget_s:
        fn()
        calls += 1
    return (time.perf_counter() - start) / calls


def best_rounds(peers, rounds):
    """{name: best per-call seconds} over interleaved rounds of every (name, fn, budget_s) peer."""
    best = {}
    for _ in range(rounds):
        for name, fn, budget_s in peers:
            t = per_call(fn, budget_s)
            best[name] = min(best.get(name, t), t)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--artlib-max", type=int, default=10000)
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds per peer; the best counts (default 5)")
    args = ap.parse_args()
    try:
        import artlib
    except ImportError:
        artlib = None
    rng = np.random.default_rng(0)
    probe = rng.integers(0, 65536, DIM, dtype=np.uint16)
    coded = np.concatenate([probe, 65535 - probe]).astype(np.int64)
    print(f"{'cells':>8} {'hsart ns/cell':>14} {'GB/s':>6} {'numpy x':>8} {'plain-sum x':>12} {'artlib x':>9}")
    for cells in (100, 1000, 10000, 100000):
        mem = filled_memory(cells, rng)
        weights = mem._weights
        peers = [("hsart", lambda: mem.present(probe, learn=False), 0.1),
                 ("numpy", lambda: np.minimum(coded, weights).sum(axis=1), 0.1),
                 ("sum", lambda: weights.sum(dtype=np.uint64), 0.1)]
        if artlib is not None and cells <= args.artlib_max:
            model = artlib.FuzzyART(rho=0.98, alpha=0.001, beta=1.0)
            x = weights[:, :DIM].astype(np.float64) / 65535
            model.partial_fit(np.hstack([x, 1 - x])[: min(cells, 2)])  # sets up state
            model.W = [w.astype(np.float64) / 65535 for w in weights]
            model.weight_sample_counter_ = [1] * cells
            sample = (coded / 65535.0)[None, :]
            peers.append(("artlib", lambda: model.partial_fit(sample), 0.3))
        best = best_rounds(peers, args.rounds)
        t_hsart, t_numpy, t_sum = best["hsart"], best["numpy"], best["sum"]
        ratio_art = best["artlib"] / t_hsart if "artlib" in best else float("nan")
        gbps = weights.nbytes / t_hsart / 1e9
        print(f"{cells:>8} {t_hsart / cells * 1e9:>14.2f} {gbps:>6.2f} {t_numpy / t_hsart:>8.1f} "
              f"{t_sum / t_hsart:>12.2f} {ratio_art:>9.1f}")
    print("numpy x, artlib x: how many times hsart is faster; plain-sum x: sum time / hsart time "
          "(>= 0.5 meets 'within 2x')")


if __name__ == "__main__":
    main()
