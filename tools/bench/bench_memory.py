#!/usr/bin/env python3
"""Benchmark (not a test): VisualMemory.present against cell count.

For 100; 1,000; 10,000; 100,000 cells of length 128, in one process:
- hsart recognise: present(learn=False), one pass over every cell;
- 8-bit: the same pass over a memory with 8-bit weights (weight_bits=8, docs/contract.md section 4.6)
  holding the same cells narrowed, the probe given as its 8-bit descriptor: half the bytes a cell;
- hsart new cell: present(learn=True) of a sample that resonates with no
  cell, so it commits one, as partial_fit below does; the benchmark then drops
  the new cell again (count back to `cells`), so every call sees the same
  cells. Its frame count advances, so its passes alternate direction as in a
  learning stream (art.h), and start on cells still in the cache;
- hsart resonant: present(learn=True) of a stored cell's own descriptor: it
  resonates with that cell, which learning (rate 1) leaves as it is;
- numpy: np.minimum(I, W).sum(axis=1) over the same weights (the min-sum alone);
- plain sum: numpy's sum over the same weight bytes (a memory-bandwidth peer);
- fastest read: numpy's max over the same bytes seen as uint64, the quickest
  way numpy has here to read every byte once (the memory bandwidth's floor);
- artlib: FuzzyART.partial_fit of the same two samples on a model holding the
  same cells, the cell the first commits dropped again after each call
  (skipped past --artlib-max cells, it is slow; needs the artlib extra).
  artlib computes the choice of every cell, sorts, then tests vigilance in
  that order until one passes: the first sample tests all of them, the second
  only its own cell, so it takes about half the time.
Prints ns per cell, the ratios, and bytes of weights read per second ("8-bit x": the 16-bit pass's time
over the 8-bit pass's; issue 19 asks for 1.6 at 10,000 cells). numpy,
the plain sum and the fastest read are compared with the recognise-only pass,
the pass alone; artlib, which learns, with the learning present of the same
sample.

Timing: each peer is measured in --rounds rounds, interleaved (hsart, numpy,
plain sum, artlib, then again), each round the mean of calls over a time
budget; every figure is the best round of its peer. This VM's speed drifts by
up to 1.6x over seconds, and the best round of each peer is the least
disturbed one: the same rule for all peers keeps the ratios fair.

    .venv/bin/python tools/bench/bench_memory.py [--artlib-max N] [--rounds N]
"""
import argparse
import time

import numpy as np

import hsart
from hsart.memory import narrow

DIM = 128


def filled_memory(a, weight_bits=16):
    """A memory holding the committed cells of descriptors a (len(a) of them) and room for one more, written
    directly (benchmark only); with weight_bits=8 the cells of the narrowed descriptors."""
    cells = len(a)
    mem = hsart.VisualMemory(DIM, cells + 1, 0.98, weight_bits=weight_bits)
    if weight_bits == 8:
        a8 = narrow(a)
        mem._weights[:cells] = np.hstack([a8, 255 - a8])
        scale = 257  # weight sums in unorm16 units (art.h)
    else:
        mem._weights[:cells] = np.hstack([a, 65535 - a])
        scale = 1
    mem._cells["weight_sum"][:cells] = mem._weights[:cells].sum(axis=1, dtype=np.uint64) * scale
    mem._cells["activations"][:cells] = 1
    mem._art.count = cells
    return mem


def learn_and_forget(mem, probe, cells):
    """present(learn=True) of a probe no cell resonates with, then drop the cell it committed."""
    result = mem.present(probe, learn=True)
    assert result.is_new, "the benchmark's probe must commit a cell"
    mem._art.count = cells


def partial_fit_and_forget(model, sample, cells):
    """artlib's partial_fit of one sample, then drop the cell it committed (the same cells every call)."""
    model.partial_fit(sample)
    del model.W[cells:]
    del model.weight_sample_counter_[cells:]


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


def artlib_model(artlib, weights):
    """An artlib FuzzyART holding the same cells as `weights` (the memory's, unorm16 -> [0, 1])."""
    model = artlib.FuzzyART(rho=0.98, alpha=0.001, beta=1.0)
    x = weights[:, :DIM].astype(np.float64) / 65535
    model.partial_fit(np.hstack([x, 1 - x])[: min(len(weights), 2)])  # sets up state
    model.W = [w.astype(np.float64) / 65535 for w in weights]
    model.weight_sample_counter_ = [1] * len(weights)
    return model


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
    print(f"{'':>8} {'hsart ns/cell':>32} {'':>6} {'':>8} {'vs recognise':>28} {'artlib x':>17}")
    print(f"{'cells':>8} {'recognise':>10} {'new cell':>10} {'resonant':>10} {'GB/s':>6} {'8-bit x':>8} "
          f"{'numpy x':>8} {'plain-sum x':>12} {'read x':>6} {'new cell':>8} {'resonant':>8}")
    probe8 = narrow(probe)
    for cells in (100, 1000, 10000, 100000):
        a = rng.integers(0, 65536, (cells, DIM), dtype=np.uint16)
        mem, mem8 = filled_memory(a), filled_memory(a, weight_bits=8)
        weights = mem._weights[:cells]
        words = weights.view(np.uint64)
        stored = weights[cells // 2, :DIM].copy()  # resonates with its own cell, which learning leaves as it is
        peers = [("recognise", lambda: mem.present(probe, learn=False), 0.1),
                 ("8-bit", lambda: mem8.present(probe8, learn=False), 0.1),
                 ("new", lambda: learn_and_forget(mem, probe, cells), 0.1),
                 ("resonant", lambda: mem.present(stored, learn=True), 0.1),
                 ("numpy", lambda: np.minimum(coded, weights).sum(axis=1), 0.1),
                 ("sum", lambda: weights.sum(dtype=np.uint64), 0.1),
                 ("read", lambda: words.max(), 0.1)]
        if artlib is not None and cells <= args.artlib_max:
            model = artlib_model(artlib, weights)
            sample = (coded / 65535.0)[None, :]
            sample_stored = np.concatenate([stored, 65535 - stored])[None, :] / 65535.0
            peers += [("artlib new", lambda: partial_fit_and_forget(model, sample, cells), 0.3),
                      ("artlib resonant", lambda: model.partial_fit(sample_stored), 0.3)]
        best = best_rounds(peers, args.rounds)
        assert len(mem) == cells and (artlib is None or cells > args.artlib_max or len(model.W) == cells)
        t_rec = best["recognise"]
        nan = float("nan")
        art_new = best["artlib new"] / best["new"] if "artlib new" in best else nan
        art_res = best["artlib resonant"] / best["resonant"] if "artlib resonant" in best else nan
        gbps = weights.nbytes / t_rec / 1e9
        print(f"{cells:>8} {t_rec / cells * 1e9:>10.2f} {best['new'] / cells * 1e9:>10.2f} "
              f"{best['resonant'] / cells * 1e9:>10.2f} {gbps:>6.2f} {t_rec / best['8-bit']:>8.2f} "
              f"{best['numpy'] / t_rec:>8.1f} "
              f"{best['sum'] / t_rec:>12.2f} {best['read'] / t_rec:>6.2f} {art_new:>8.1f} {art_res:>8.1f}")
    print("numpy x, artlib x: how many times hsart is faster; plain-sum x: sum time / hsart time "
          "(>= 0.5 meets 'within 2x'); read x: fastest-read time / hsart time (1 = at the bandwidth floor). "
          "artlib x compares partial_fit with the learning present of the same sample: new cell (no cell "
          "resonates, both commit one) and resonant (a stored cell's own descriptor)")


if __name__ == "__main__":
    main()
