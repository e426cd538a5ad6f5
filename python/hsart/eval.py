"""Evaluate loop-closure detection on a dataset (docs/contract.md sections 8 and 9).

    python -m hsart.eval DATASET --out DIR [options]

Runs the C pipeline (descriptor, Fuzzy ART memory, loop layers) over the
frames, and on the same frames the baselines:
  paper              the published method: single-frame view-cell re-activation
  temporal           ours: the same memory with the temporal filter, sequence
                     matching over the view cells (include/hsart/seq.h)
  temporal_by_sequence_score
                     the same decisions ranked by the mean normalized match along
                     the best trajectory instead of the candidates' deviation: what
                     the scale-free ranking costs or gains on the curve
  temporal_uncentred the same without centring each cell on its mean match
                     (--cell-mean-window 0): what that step adds
  temporal_ungated   the matcher alone: the same frames without the trajectory
                     test, recognised frames and following (its loops: those
                     at --min-score): what the tests cost the curve and save
                     the operating point
  chain              the same memory with the simpler consistency-chain filter
                     (k consecutive candidates whose matched frames advance together)
  nearest_neighbour  brute force over all stored descriptors (best Fuzzy-ART
                     match |min(I_t, I_r)| with r < t - exclusion), single frame
  separate_hs        the authors' earlier descriptor, separate H and S
                     histograms per patch, with our memory and temporal filter
                     (no trajectory test: its threshold is the joint descriptor's)
  seqslam            the classic sequence matcher on downsampled, patch-normalised
                     grey images (hsart.seqslam), on the same frames
Each method's detections are ranked by its score (the temporal filters': both
tests together, docs/contract.md section 9.4); the precision-recall curve
sweeps the threshold. The operating point is what the method decides at the
thresholds in use: the temporal filters' min_score and min_trajectory_match,
the chain's own rule; the paper's method, nearest neighbour and SeqSLAM call
every detection a loop.
Writes DIR/metrics.json (method `temporal` at the top level, every method
under "methods"), DIR/frames.csv (the temporal method), and plots
(precision-recall, detections against the ground truth, the trajectory where
positions exist). With several recordings each gets DIR/<name>/;
DIR/summary.json holds them all, DIR/summary.md and DIR/summary.csv are the
table across them. --compare OLD/summary.json [--tolerance 0.01] is a
regression gate (exit 1, each regression named; hsart.compare).

--sweep tries a grid of vigilance (--sweep-vigilance), sequence length
(--sweep-length) and cell centring (--sweep-cell-mean-window) on
every recording given and chooses by leaving one recording out: for each
recording, the configuration and thresholds are chosen on the others (the
trajectory test's min_trajectory_match and min_recognised on their grids;
min_score: the lowest that makes no false loop on any of them, with either
weight format; the choice: the best mean recall at that threshold, among
those where the other weight format loses at most 0.02 of AP), then
measured on the one left out. It prints the per-recording grid and the transfer table and
writes DIR/sweep.json and DIR/sweep.md.

Recordings, and the configurations of a sweep, are independent jobs: by
default they run one after the other; --workers N runs them on a local Dask
cluster of N processes, --scheduler ADDRESS on an existing one (both need
dask.distributed: pip install 'hsart[dask]'). Each job gets the descriptors
it needs, never images; the results equal the serial run's (hsart.jobs).
"""
import argparse
import csv
import json
import math
import os
import pathlib
import sys
import time

import numpy as np

from .compare import compare
from .dataset import DEFAULT_EXCLUSION, Dataset, DatasetError, first_existing
from .jobs import JobsError, Progress, Runner
from ._lib import SEQ_MAX_LENGTH, HsartError
from .memory import MAX_CAPACITY
from .loop import FOLLOW_TOLERANCE, SEQUENCE_OPTIONS, Tracker, sequence_defaults, take_back, tracker_defaults
from .metrics import evaluate, operating_point, ranked_curve
from .report import write_summary_tables, write_sweep_table
from .vision import Describer, hs_quantize
from . import _args, seqslam

METHODS = ("paper", "temporal", "temporal_by_sequence_score", "temporal_uncentred", "temporal_ungated", "chain",
           "nearest_neighbour", "separate_hs", "seqslam")


def separate_hs(bins, nh, ns, grid, horizon):
    """Per patch: an NH hue histogram then an NS saturation histogram, each sum-normalized (docs/contract.md section 3 rounding)."""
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
    """Joint descriptors (C), separate-HS descriptors and SeqSLAM's images of every frame, and the describe time."""
    joint, separate, grey, seconds = [], [], [], 0.0
    describers = {}  # one per frame size: a recording's frames may differ in size, as hsart run takes them
    progress = Progress("describing", len(ds), args.quiet)
    for t, img in enumerate(ds.frames()):
        # The options are checked (check_config); a frame can still be too small for them: fewer rows than
        # --horizon, or a patch of the grid with no pixel at --step.
        try:
            if img.shape not in describers:
                describers[img.shape] = Describer(img.shape, args.hue_bins, args.sat_bins, tuple(args.grid), None,
                                                  args.horizon, args.step)
            start = time.perf_counter()
            joint.append(describers[img.shape](img))
            seconds += time.perf_counter() - start
        except (ValueError, HsartError) as e:
            raise DatasetError(f"{ds.files[t]}: {e}") from None
        if "separate_hs" in args.methods:
            bins = hs_quantize(img, args.hue_bins, args.sat_bins).astype(np.int64)
            separate.append(separate_hs(bins, args.hue_bins, args.sat_bins, args.grid, args.horizon))
        if "seqslam" in args.methods:
            grey.append(seqslam.preprocess(img))
        progress(t + 1)
    return (np.stack(joint), (np.stack(separate) if separate else None), (np.stack(grey) if grey else None),
            seconds, next(iter(describers.values())).shape)  # the first frame's: metrics.json's frame_shape


def make_tracker(dim, frames, cfg, filter="sequence"):
    """The C memory and loop layers for descriptors of dim elements over a recording of frames frames."""
    sequence = {k: cfg[k] for k in SEQUENCE_OPTIONS} if filter == "sequence" else {}
    return Tracker(dim, capacity=cfg["capacity"], vigilance=cfg["vigilance"],
                   choice=cfg["choice"], learning_rate=cfg["learning_rate"],
                   exclusion_frames=cfg["exclusion_frames"], consistency=cfg["consistency"],
                   tolerance=cfg["tolerance"], max_gap=cfg["max_gap"], filter=filter,
                   history=max(1, frames), weight_bits=cfg.get("weight_bits", 16),
                   min_trajectory_match=cfg.get("min_trajectory_match"),
                   min_recognised=cfg.get("min_recognised"), min_follow_score=cfg.get("min_follow_score"),
                   min_follow_match=cfg.get("min_follow_match"), hold=cfg.get("hold"), backfill=cfg.get("backfill"),
                   keep_path=cfg.get("keep_path"), **sequence)


def run_memory(descriptors, cfg, filter="sequence"):
    """The C memory and loop layers over precomputed descriptors; per-frame decisions, seconds, cells."""
    tracker = make_tracker(descriptors.shape[1], len(descriptors), cfg, filter)
    start = time.perf_counter()
    decisions = take_back([tracker.process_descriptor(d) for d in descriptors])
    return decisions, time.perf_counter() - start, tracker.cells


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


def passes_gate(trajectory_match, gate):
    """Whether a decided frame's trajectory_match (in [0, 1], a unorm16 value already) reaches gate, the
    unorm16 min_trajectory_match C compares it with (_args.fraction)."""
    return round(trajectory_match * 65535) >= gate


def recognised_enough(recognised, min_recognised):
    """Whether a decided frame's recognised frames pass its loop without the trajectory test (tracker.h)."""
    return bool(min_recognised) and recognised >= min_recognised


def two_test_score(score, trajectory_match, min_score, min_trajectory_match, recognised=0, min_recognised=0):
    """The temporal curve's score of a decided frame when loops need both tests: min(score, min_score *
    (1 - min_trajectory_match) / (1 - trajectory_match)), in deviations. A threshold x on it is the pair of
    tests score >= x and 1 - trajectory_match <= (1 - min_trajectory_match) * min_score / x, so the curve
    passes through the operating point at x = min_score and moves both tests together about it. A frame
    with at least min_recognised recognised frames needs no trajectory test: its score alone."""
    gate = _args.fraction("min_trajectory_match", min_trajectory_match)  # the values C compares: unorm16, Q8
    if gate <= 0 or recognised_enough(recognised, min_recognised):
        return score
    room = 65535 - round(trajectory_match * 65535)
    bound = _args.q8("min_score", min_score) / 256 * (65535 - gate) / room if room > 0 else math.inf
    return min(score, bound)


def followed_score(score, followed, min_score):
    """The curve's score of a decided frame that follows an earlier loop's path: at least min_score, where
    its loop is decided (contract section 9.4); others keep score."""
    return max(score, min_score) if followed and min_score is not None else score


def detected_frame(d):
    """The frame a decision's detection names: a loop's matched frame (a loop its path kept matches another than
    its best frame; a frame taken back, the one its loop names), else its best frame."""
    return d.matched_frame if d.loop else d.best_frame


def detections_of(decisions, kind, min_trajectory_match=0.0, min_score=None, min_recognised=0):
    """paper: single-frame candidates; temporal: the sequence filter's best frame, scored (the
    threshold is the curve's) by two_test_score when min_trajectory_match > 0, else by its deviation, and a
    followed frame at least at min_score (followed_score);
    sequence_score: ranked by its sequence score, among the frames whose trajectory_match passes
    min_trajectory_match, whose recognised frames reach min_recognised, or that are followed; chain: the loops
    the chain filter accepts."""
    if kind == "paper":
        return [(d.frame, d.candidate_frame, d.candidate_score) for d in decisions if d.candidate]
    if kind == "temporal":
        # A frame taken back is scored as a followed one.
        return [(d.frame, detected_frame(d),
                 followed_score(two_test_score(d.score, d.trajectory_match, min_score, min_trajectory_match,
                                               d.recognised, min_recognised), d.followed or d.taken_back, min_score))
                for d in decisions if d.best_frame >= 0 or d.taken_back]
    if kind == "sequence_score":
        gate = _args.fraction("min_trajectory_match", min_trajectory_match)
        return [(d.frame, detected_frame(d), d.sequence_score) for d in decisions
                if d.best_frame >= 0 and (passes_gate(d.trajectory_match, gate) or d.followed
                                          or recognised_enough(d.recognised, min_recognised))]
    return [(d.frame, d.matched_frame, d.score) for d in decisions if d.loop]


def loops_of(decisions):
    """The loops a filter reported at its threshold, as (t, matched, score)."""
    return [(d.frame, d.matched_frame, d.score) for d in decisions if d.loop]


def localisation(detections, gt):
    """Of the detections on queries that have a true pair, the fraction whose matched frame is one, whatever
    their score: how often the method points at the right frame when there is one."""
    on_positive = [bool(gt[t, m]) for t, m, _ in detections if gt[t].any()]
    return {"positive_queries_detected": len(on_positive),
            "matched_within_ground_truth": round(float(np.mean(on_positive)), 6) if on_positive else 0.0}


def summarize(curve, detections, loops, gt):
    return {"recall_at_100_precision": round(curve.recall_at_100_precision, 6),
            "average_precision": round(curve.average_precision, 6), "detections": len(detections),
            "operating_point": operating_point(loops, gt), "localisation": localisation(detections, gt)}


def run_all(gt, joint, separate, grey, cfg, methods):
    """Every method on the same frames (gt: the ground-truth matrix; the descriptors of describe_dataset):
    {name: summary}, {name: (curve, detections)}, the temporal run's decisions, seconds and cells. One
    recording's job."""
    results, curves = {}, {}
    gate, enough = cfg["min_trajectory_match"], cfg["min_recognised"]
    decisions, seconds, cells = run_memory(joint, cfg)
    runs = {}  # name: (detections, loops at the threshold in use)
    if "paper" in methods:
        det = detections_of(decisions, "paper")
        runs["paper"] = (det, det)
    if "temporal" in methods:
        runs["temporal"] = (detections_of(decisions, "temporal", gate, cfg["min_score"], enough), loops_of(decisions))
    if "temporal_by_sequence_score" in methods:
        runs["temporal_by_sequence_score"] = (detections_of(decisions, "sequence_score", gate, min_recognised=enough),
                                              loops_of(decisions))
    if "temporal_uncentred" in methods:
        plain, _, _ = run_memory(joint, dict(cfg, cell_mean_window=0))
        runs["temporal_uncentred"] = (detections_of(plain, "temporal", gate, cfg["min_score"], enough),
                                      loops_of(plain))
    if "temporal_ungated" in methods:
        # The matcher's own loops, its decided frames at min_score: without the tests, which take loops back,
        # and without following and the backfill, which add loops (tracker.h).
        det = [(d.frame, d.best_frame, d.score) for d in decisions if d.best_frame >= 0]
        threshold = _args.q8("min_score", cfg["min_score"])
        runs["temporal_ungated"] = (det, [x for x in det if round(x[2] * 256) >= threshold])
    if "chain" in methods:
        chain, _, _ = run_memory(joint, cfg, filter="chain")
        det = detections_of(chain, "chain")
        runs["chain"] = (det, det)
    if "nearest_neighbour" in methods:
        det = nearest_neighbour(joint, cfg["exclusion_frames"])
        runs["nearest_neighbour"] = (det, det)
    if "separate_hs" in methods and separate is not None:
        # No trajectory test: its threshold is in the joint descriptor's units, not those of this one.
        sep, _, _ = run_memory(separate, dict(cfg, min_trajectory_match=0.0, min_follow_score=0.0))
        runs["separate_hs"] = (detections_of(sep, "temporal"), loops_of(sep))
    if "seqslam" in methods and grey is not None:
        det = seqslam.detect_preprocessed(grey, cfg["exclusion_frames"])
        runs["seqslam"] = (det, det)
    for name, (det, loops) in runs.items():
        curve = evaluate(det, gt)
        curves[name] = (curve, det)
        results[name] = summarize(curve, det, loops, gt)
    return results, curves, decisions, seconds, cells


SWEEP_LENGTH = (8, 12, 16, 24)
SWEEP_CELL_MEAN_WINDOW = (0, 256)
THRESHOLD_STEP = 0.25  # min_score is chosen on a grid of quarter deviations
# min_trajectory_match is chosen on this grid (0: no gate), strictest first so that ties keep the strictest
MATCH_GRID = tuple(round(0.99 - 0.002 * i, 3) for i in range(26)) + (0.0,)
# min_recognised is chosen on this grid (0: loops always need the trajectory test), strictest first too
RECOGNISED_GRID = (0, 6, 4, 3)


def sweep_grid(vigilances, lengths=SWEEP_LENGTH, windows=SWEEP_CELL_MEAN_WINDOW):
    """The sweep's configurations, (vigilance, length, cell_mean_window), in the order they are reported."""
    return [(v, k, w) for v in vigilances for k in lengths for w in windows]


def other_weight_bits(bits):
    """The weight format the sweep also runs, beside the one asked for: the defaults serve both (contract 4.6)."""
    return 8 if bits == 16 else 16


def sweep_job(recording, cfg, key):
    """One recording at one configuration of the grid: the (score, trajectory_match, is_true, recognised,
    frame, best_frame, follow_match) of every decided frame of the temporal method (run with no gate, no
    following and no backfill), its R@100P and AP with no gate, and the same frames' tuples with the other weight format
    (other_weight_bits), whose loops the choice keeps clean too. recording: (joint descriptors, gt)."""
    joint, gt = recording
    v, k, w = key
    asked = cfg.get("weight_bits", 16)
    runs = []
    for bits in (asked, other_weight_bits(asked)):
        decisions, _, _ = run_memory(joint, dict(cfg, vigilance=v, length=k, cell_mean_window=w,
                                                 min_trajectory_match=0.0, min_follow_score=0.0, backfill=0,
                                                 weight_bits=bits))
        runs.append((decisions, [(d.score, d.trajectory_match, bool(gt[d.frame, d.best_frame]), d.recognised,
                                  d.frame, d.best_frame, d.follow_match)
                                 for d in decisions if d.best_frame >= 0]))
    curve = evaluate(detections_of(runs[0][0], "temporal"), gt)
    return runs[0][1], curve.recall_at_100_precision, curve.average_precision, runs[1][1]


def gated(scored, match, min_recognised=0):
    """The (score, is_true) of the decided frames, (score, trajectory_match, is_true[, recognised]), whose
    trajectory_match passes match or, when there are, whose recognised frames reach min_recognised."""
    gate = _args.fraction("min_trajectory_match", match)
    return [(s, ok) for s, m, ok, *rest in scored
            if passes_gate(m, gate) or recognised_enough(rest[0] if rest else 0, min_recognised)]


def lowest_clean_threshold(scored_lists):
    """The lowest min_score on the THRESHOLD_STEP grid that makes no false loop on any of the lists."""
    worst = max((s for scored in scored_lists for s, ok in scored if not ok), default=0.0)
    return (np.floor(worst / THRESHOLD_STEP) + 1) * THRESHOLD_STEP


def evaluate_scored(scored, positives):
    """(R@100P, AP) of (score, is_true) pairs in frame order, over `positives` positive queries (each
    pair's frame is one query; the positives it does not reach count as missed)."""
    order = sorted(range(len(scored)), key=lambda i: (-float(scored[i][0]), i))  # evaluate()'s ranking
    curve = ranked_curve(np.array([float(scored[i][0]) for i in order]),
                         np.array([bool(scored[i][1]) for i in order], dtype=bool),
                         max(positives, sum(1 for _, ok in scored if ok)))
    return curve.recall_at_100_precision, curve.average_precision


def recall_at(scored, threshold, positives):
    return sum(1 for s, ok in scored if ok and s >= threshold) / positives if positives else 0.0


def curve_at(every, threshold, match, enough, positives):
    """(R@100P, AP) of the temporal curve (two_test_score) over a recording's decided frames, (score,
    trajectory_match, is_true[, recognised])."""
    return evaluate_scored([(two_test_score(s, m, threshold, match, r[0] if r else 0, enough), ok)
                            for s, m, ok, *r in every], positives)


# The AP the other weight format may lose against the one asked for, at the chosen tests (contract 4.6)
OTHER_FORMAT_AP_LOSS = 0.02


def formats_agree(results, names, positives, choice):
    """Whether, at choice = (key, recall, ap, min_score, match, min_recognised), the other weight format's
    curve (a result's fourth item) loses at most OTHER_FORMAT_AP_LOSS of AP on every recording of names
    with revisits."""
    key, _, _, threshold, match, enough = choice
    for n in names:
        result = results[n][key]
        if positives[n] and len(result) > 3:
            asked = curve_at(result[0], threshold, match, enough, positives[n])[1]
            other = curve_at(result[3], threshold, match, enough, positives[n])[1]
            if other < asked - OTHER_FORMAT_AP_LOSS:
                return False
    return True


def format_runs(result):
    """A sweep result's decided frames with the weight format asked for, then with the other one when the
    result has them (sweep_job's first and fourth items)."""
    return [result[0]] + ([result[3]] if len(result) > 3 else [])


def choose(results, names, positives):
    """The configuration, min_trajectory_match, min_recognised and min_score chosen on the recordings
    `names`: for each configuration, match on MATCH_GRID and min_recognised on RECOGNISED_GRID, min_score is
    the lowest with no false loop on any of them among the frames the two let through, with either weight
    format (a result's fourth item, when there is one: the other format's frames); the choice is the best
    mean recall there, with the format asked for (ties: the mean AP of the ungated curves, then the strictest
    match, then the strictest min_recognised), among those where the other format's curve loses at most
    OTHER_FORMAT_AP_LOSS of AP on every recording (formats_agree; the best of all when none does). Returns
    (key, recall, ap, min_score, match, min_recognised)."""
    found = []
    with_positives = [n for n in names if positives[n]]
    for key in results[names[0]]:
        ap = float(np.mean([results[n][key][2] for n in with_positives])) if with_positives else 0.0
        for match in MATCH_GRID:
            for enough in RECOGNISED_GRID if match > 0 else (0,):  # no test to pass without
                lists = {n: gated(results[n][key][0], match, enough) for n in names}
                guards = [gated(other, match, enough) for n in names for other in format_runs(results[n][key])[1:]]
                threshold = lowest_clean_threshold(list(lists.values()) + guards)
                recall = float(np.mean([recall_at(lists[n], threshold, positives[n]) for n in with_positives])) \
                    if with_positives else 0.0
                found.append((key, recall, ap, threshold, match, enough))
    found.sort(key=lambda c: (round(c[1], 3), c[2]), reverse=True)  # stable: ties keep the strictest
    return next((c for c in found if formats_agree(results, names, positives, c)), found[0])


# Following is chosen on these grids once the rest is chosen, strictest first (0: no following): min_follow_score
# in deviations, min_follow_match in [0, 1].
FOLLOW_SCORE_GRID = (0.0, 3.0, 2.75, 2.5, 2.25, 2.0, 1.75, 1.5)
FOLLOW_MATCH_GRID = tuple(round(0.97 - 0.0025 * i, 4) for i in range(13))


def decide_following(every, threshold, match, enough, follow_score, follow_match):
    """What the tracker decides over a recording's decided frames (sweep_job's tuples, in frame order) at
    min_score threshold, min_trajectory_match match, min_recognised enough, min_follow_score follow_score and
    min_follow_match follow_match (tracker.h; follow_score 0: no following): per frame (its curve score,
    is_true, loop). The path a loop predicts goes on while each frame's best frame stays on it, loop or not; a
    frame missing from the list (no best frame) ends it, as in C."""
    gate, q = _args.fraction("min_trajectory_match", match), _args.q8("min_score", threshold)
    fq, fgate = _args.q8("min_follow_score", follow_score), _args.fraction("min_follow_match", follow_match)
    out, predicted, last = [], 0, None
    for s, m, ok, recognised, frame, best, follow in every:
        if last is None or frame != last + 1:
            predicted = 0
        score = round(s * 256)
        loop = score >= q and (passes_gate(m, gate) or recognised_enough(recognised, enough))
        on_path = predicted > 0 and abs(best - predicted) <= FOLLOW_TOLERANCE
        followed = not loop and on_path and fq > 0 and score >= fq and follow > 0 and passes_gate(follow, fgate)
        loop = loop or followed
        predicted, last = (best + 1 if fq > 0 and (loop or on_path) else 0), frame
        out.append((followed_score(two_test_score(s, m, threshold, match, recognised, enough), followed, threshold),
                    ok, loop))
    return out


def choose_following(results, names, positives, choice, cache):
    """min_follow_score and min_follow_match chosen on the recordings `names` once the rest is chosen (choice, as
    choose() returns it): among the pairs of FOLLOW_SCORE_GRID x FOLLOW_MATCH_GRID that make no false loop on
    any of them with either weight format, the best mean recall (three decimals; ties: the strictest).
    cache: a dict kept between calls. Returns (min_follow_score, min_follow_match, mean recall)."""
    key, _, _, threshold, match, enough = choice
    with_positives = [n for n in names if positives[n]]
    found = []
    for follow_score in FOLLOW_SCORE_GRID:
        for follow_match in FOLLOW_MATCH_GRID if follow_score > 0 else (0.0,):
            decided = {}
            for n in names:
                for fmt, every in enumerate(format_runs(results[n][key])):
                    at = (n, key, fmt, threshold, match, enough, follow_score, follow_match)
                    if at not in cache:
                        cache[at] = decide_following(every, threshold, match, enough, follow_score, follow_match)
                    decided[n, fmt] = cache[at]
            if any(loop and not ok for frames in decided.values() for _, ok, loop in frames):
                continue
            recall = float(np.mean([sum(ok and loop for _, ok, loop in decided[n, 0]) / positives[n]
                                    for n in with_positives])) if with_positives else 0.0
            found.append((follow_score, follow_match, recall))
    found.sort(key=lambda c: round(c[2], 3), reverse=True)  # stable: ties keep the strictest
    return found[0]


# The backfill and keep_path are chosen last, by running the tracker: what a loop takes back depends on each
# frame's pairs along its trajectory, and what a path keeps on the scores of its own frames, which the sweep's
# decided frames do not keep. The grid: (keep_path, backfill), least first (False, 0: neither).
BACKFILL_GRID = (0, 1, 2, 3, 4, 6, 8, 11)
TRACKER_GRID = tuple((keep, backfill) for keep in (False, True) for backfill in BACKFILL_GRID)


def config_key(config):
    """A configuration as a key: its parameters in one string."""
    return json.dumps(config, sort_keys=True, default=list)


def chosen_config(cfg, choice, following):
    """cfg with a choice (choose()) and its following (choose_following()) in place."""
    (v, k, w), _, _, threshold, match, enough = choice
    follow_score, follow_match, _ = following
    return dict(cfg, vigilance=v, length=k, cell_mean_window=w, min_score=threshold, min_trajectory_match=match,
                min_recognised=enough, min_follow_score=follow_score, min_follow_match=follow_match)


def tracker_job(recording, cfg):
    """One recording at a chosen configuration, for each (keep_path, backfill) of TRACKER_GRID: (true loops,
    false loops, R@100P, AP) with the weight format asked for, then the false loops with the other one
    (other_weight_bits). recording: (joint descriptors, gt)."""
    joint, gt = recording
    asked = cfg.get("weight_bits", 16)
    out = []
    for keep, backfill in TRACKER_GRID:
        row = []
        for bits in (asked, other_weight_bits(asked)):
            run = dict(cfg, keep_path=keep, backfill=backfill, weight_bits=bits)
            decisions, _, _ = run_memory(joint, run)
            loops = [bool(gt[t, m]) for t, m, _ in loops_of(decisions)]
            if not row:
                curve = evaluate(detections_of(decisions, "temporal", run["min_trajectory_match"], run["min_score"],
                                               run["min_recognised"]), gt)
                row += [loops.count(True), loops.count(False), curve.recall_at_100_precision, curve.average_precision]
            else:
                row.append(loops.count(False))
        out.append(tuple(row))
    return out


def choose_tracker_rules(counts, names, positives):
    """The (keep_path, backfill) of TRACKER_GRID chosen on the recordings `names` (counts: {name: tracker_job's
    list}): among those that make no false loop on any of them with either weight format, the best mean recall
    (three decimals; ties: the least); (False, 0) when none does (the false loops are the rest's). Returns
    (keep_path, backfill, mean recall)."""
    with_positives = [n for n in names if positives[n]]

    def recall(i):
        return float(np.mean([counts[n][i][0] / positives[n] for n in with_positives])) if with_positives else 0.0

    found = [(keep, backfill, recall(i)) for i, (keep, backfill) in enumerate(TRACKER_GRID)
             if not any(counts[n][i][1] or counts[n][i][4] for n in names)]
    found.sort(key=lambda c: round(c[2], 3), reverse=True)  # stable: ties keep the least
    return found[0] if found else (False, 0, recall(TRACKER_GRID.index((False, 0))))


def sweep(recordings, cfg, grid, runner):
    """Leave-one-out choice of (vigilance, length, cell_mean_window, min_score) over the recordings
    [(name, joint descriptors, gt)] and the grid of sweep_grid(); every recording at every configuration is a
    job of runner (hsart.jobs.Runner). Prints the grid and the transfer table; returns the report."""
    jobs, positives, shared_of = [], {}, {}
    for name, joint, gt in recordings:
        shared = shared_of[name] = runner.share((joint, gt))
        jobs += [(name, key, (shared, dict(cfg, exclusion_frames=cfg["exclusion"][name]), key)) for key in grid]
        positives[name] = int(gt.any(axis=1).sum())
    done = runner.map(sweep_job, [args for _, _, args in jobs], "sweeping")
    results = {name: {} for name, _, _ in recordings}
    for (name, key, _), result in zip(jobs, done):
        results[name][key] = result
    names = [r[0] for r in recordings]
    print(f"{'recording':<28} {'vigilance':>9} {'length':>6} {'window':>6} {'R@100P':>7} {'AP':>6}")
    for name in names:
        for (v, k, w), (_, r100, ap, *_) in results[name].items():
            print(f"{name:<28} {v:>9.3f} {k:>6d} {w:>6d} {r100:>7.3f} {ap:>6.3f}")
    report = {"grid": {n: [{"vigilance": v, "length": k, "cell_mean_window": w,
                             "recall_at_100_precision": round(r100, 6), "average_precision": round(ap, 6)}
                            for (v, k, w), (_, r100, ap, *_) in results[n].items()] for n in names}, "transfer": []}
    print("\nleave one out: chosen on the others, measured on the one left out")
    other = other_weight_bits(cfg.get("weight_bits", 16))
    print(f"{'left out':<28} {'vigilance':>9} {'length':>6} {'window':>6} {'match':>6} {'recog':>5} {'min_score':>9} "
          f"{'follow':>6} {'f.match':>7} {'back':>4} {'keep':>4} {'loops':>6} "
          f"{'false':>6} {'recall':>7} {'R@100P':>7} {'AP':>6} {f'false {other}-bit':>12}")
    cache, configs = {}, {}
    if len(names) < 2:
        print("(one recording: none to leave out; the choice below is made on it and measured on nothing else)")
    folds = {}  # left out (None: chosen on all): (choice, following)
    for held in names + [None]:
        others = [n for n in names if n != held]
        if not others:
            continue
        choice = choose(results, others, positives)
        folds[held] = (choice, choose_following(results, others, positives, choice, cache))
    # Each recording at each configuration a fold chose, for the backfill and keep_path.
    for choice, following in folds.values():
        chosen = chosen_config(cfg, choice, following)
        for name in names:
            configs.setdefault((name, config_key(chosen)), (name, chosen))
    keys = list(configs)
    done = runner.map(tracker_job, [(shared_of[name], dict(chosen, exclusion_frames=cfg["exclusion"][name]))
                                    for name, chosen in configs.values()], "backfill, keep_path")
    counts_at = dict(zip(keys, done))

    def counts_of(held):
        chosen = chosen_config(cfg, *folds[held])
        return {n: counts_at[(n, config_key(chosen))] for n in names}

    for held in names:
        if held not in folds:
            break
        choice, following = folds[held]
        (v, k, w), _, _, threshold, match, enough = choice
        follow_score, follow_match, _ = following
        counts = counts_of(held)
        keep, backfill, _ = choose_tracker_rules(counts, [n for n in names if n != held], positives)
        true_loops, false_loops, r100, ap_held, other_false = counts[held][TRACKER_GRID.index((keep, backfill))]
        loops = true_loops + false_loops
        row = {"left_out": held, "vigilance": v, "length": k, "cell_mean_window": w, "min_score": threshold,
               "min_trajectory_match": match, "min_recognised": enough, "min_follow_score": follow_score,
               "min_follow_match": follow_match, "backfill": backfill, "keep_path": keep, "loops": loops,
               "false_loops": false_loops,
               "false_loops_other_weight_bits": other_false,
               "recall": round(true_loops / positives[held] if positives[held] else 0.0, 6),
               "recall_at_100_precision": round(r100, 6), "average_precision": round(ap_held, 6)}
        report["transfer"].append(row)
        print(f"{held:<28} {v:>9.3f} {k:>6d} {w:>6d} {match:>6.3f} {enough:>5d} {threshold:>9.2f} "
              f"{follow_score:>6.2f} {follow_match:>7.4f} {backfill:>4d} {int(keep):>4d} {row['loops']:>6d} "
              f"{row['false_loops']:>6d} {row['recall']:>7.3f} {row['recall_at_100_precision']:>7.3f} "
              f"{row['average_precision']:>6.3f} {row['false_loops_other_weight_bits']:>12d}")
    choice, following = folds[None]
    (v, k, w), recall, ap, threshold, match, enough = choice
    follow_score, follow_match, follow_recall = following
    keep, backfill, backfill_recall = choose_tracker_rules(counts_of(None), names, positives)
    report["chosen_on_all"] = {"vigilance": v, "length": k, "cell_mean_window": w, "min_score": threshold,
                               "min_trajectory_match": match, "min_recognised": enough,
                               "min_follow_score": follow_score, "min_follow_match": follow_match,
                               "backfill": backfill, "keep_path": keep, "mean_recall": round(recall, 6),
                               "mean_recall_following": round(follow_recall, 6),
                               "mean_recall_backfill": round(backfill_recall, 6),
                               "mean_average_precision": round(ap, 6)}
    print(f"chosen on all {len(names)}: vigilance {v:.4g}, length {k}, cell_mean_window {w}, "
          f"min_trajectory_match {match}, min_recognised {enough}, min_score {threshold}, "
          f"min_follow_score {follow_score}, min_follow_match {follow_match}, backfill {backfill}, "
          f"keep_path {int(keep)} (mean recall {recall:.3f}, {follow_recall:.3f} following, "
          f"{backfill_recall:.3f} with the backfill and keep_path; "
          f"mean AP {ap:.3f})")
    return report


# frames.csv's columns, those `hsart run` prints (tools/cli/cli_options.h CLI_RUN_COLUMNS): the decision, then why
# the sequence filter decided it (its best candidate, the trajectory test's match, the recognised frames, the
# newest pair's match, whether the frame is a loop only because it lies on an earlier loop's path, and whether it
# was held: the camera stood still, and the frame repeats the last kept frame's decision).
FRAMES_COLUMNS = ["frame", "cell", "new", "loop", "matched_frame", "score", "candidate_frame", "candidate_score",
                  "best_frame", "trajectory_match", "recognised", "follow_match", "followed", "held", "taken_back"]


def write_frames_csv(path, decisions):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")  # LF, as hsart run prints its rows
        w.writerow(FRAMES_COLUMNS)
        for d in decisions:
            w.writerow([d.frame, d.cell, int(d.is_new), int(d.loop), d.matched_frame, f"{d.score:.6f}",
                        d.candidate_frame, f"{d.candidate_score:.6f}", d.best_frame, f"{d.trajectory_match:.6f}",
                        d.recognised, f"{d.follow_match:.6f}", int(d.followed), int(d.held),
                        int(d.taken_back)])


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
        # One collection of segments and one of points: an artist per loop took minutes on long recordings.
        from matplotlib.collections import LineCollection
        colours = ["green" if ds.gt[d.frame, d.matched_frame] else "red" for d in det]
        ax.add_collection(LineCollection([(p[d.frame], p[d.matched_frame]) for d in det], colors=colours, lw=0.8))
        ax.scatter([p[d.frame, 0] for d in det], [p[d.frame, 1] for d in det], s=5, c=colours)
        ax.set(xlabel="x (m)", ylabel="y (m)", title="loop closures: correct green, false red", aspect="equal")
        fig.tight_layout()
        fig.savefig(out / "trajectory.png", dpi=120)
        written.append("trajectory.png")
        plt.close(fig)
    return written


def exclusion_of(ds, args):
    """--exclusion, else the dataset's exclusion_frames, else DEFAULT_EXCLUSION (10) frames."""
    if args.exclusion is not None or "exclusion_frames" in ds.meta:
        return ds.exclusion_frames
    return DEFAULT_EXCLUSION


COMPARE_TOLERANCE = 0.01


def build_parser():
    seq, trk = sequence_defaults(), tracker_defaults()
    ap = argparse.ArgumentParser(prog="python -m hsart.eval", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+", metavar="DATASET", help="dataset folders (docs/contract.md section 8)")
    ap.add_argument("--out", required=True, help="output folder for metrics.json, frames.csv and plots")
    g = ap.add_argument_group("descriptor")
    g.add_argument("--hue-bins", type=int, default=8, help="hue bins NH (default 8)")
    g.add_argument("--sat-bins", type=int, default=4, help="saturation bins NS (default 4)")
    g.add_argument("--grid", type=int, nargs=2, default=[2, 2], metavar=("COLS", "ROWS"), help="grid (default 2 2)")
    g.add_argument("--step", type=int, default=1, help="pixel step (default 1)")
    g.add_argument("--horizon", type=int, default=None, help="rows above the horizon (default H/2)")
    g = ap.add_argument_group("memory")
    g.add_argument("--vigilance", type=float, default=trk["vigilance"],
                   help=f"vigilance rho in [0, 1] (default {trk['vigilance']:.4g})")
    g.add_argument("--choice", type=float, default=trk["choice"],
                   help=f"choice alpha in (0, 1] (default {trk['choice']:.4g})")
    g.add_argument("--learning-rate", type=float, default=trk["learning_rate"],
                   help=f"learning rate beta in (0, 1] (default {trk['learning_rate']:.4g})")
    g.add_argument("--capacity", type=int, default=None, help="most cells (default: the number of frames)")
    g.add_argument("--weight-bits", type=int, default=16, choices=(16, 8),
                   help="weight format of the memory: 16 (default) or 8 bits (docs/contract.md section 4.6)")
    g = ap.add_argument_group("loop detection (temporal: sequence matching; chain: the consistency chain); "
                              "the sequence defaults are the C library's")
    g.add_argument("--exclusion", type=int, default=None,
                   help="exclusion window in frames (default: dataset.json exclusion_frames, else 10)")
    g.add_argument("--length", type=int, default=seq["length"],
                   help=f"temporal: frames per sequence (default {seq['length']})")
    g.add_argument("--min-score", type=float, default=seq["min_score"],
                   help="temporal: how far the best candidate must stand above the frame's other candidates, in "
                        f"their mean absolute deviations, for a loop (default {seq['min_score']}); the curves "
                        "sweep it")
    g.add_argument("--min-trajectory-match", type=float, default=tracker_defaults()["min_trajectory_match"],
                   metavar="X", help="temporal: how well, in [0, 1], the cells of the last length frames must "
                   "match those of the best candidate's stretch for a loop (0: no such test; default "
                   f"{tracker_defaults()['min_trajectory_match']:.4f}); the curves rank the frames that pass it")
    g.add_argument("--min-recognised", type=int, default=tracker_defaults()["min_recognised"], metavar="N",
                   help="temporal: a loop that fails the trajectory test passes it when at least N of its last "
                   "length frames are filed under cells already seen at least exclusion frames before them (0: "
                   f"never; default {tracker_defaults()['min_recognised']})")
    g.add_argument("--min-follow-score", type=float, default=tracker_defaults()["min_follow_score"], metavar="X",
                   help="temporal: a frame that is no loop (below --min-score, or failing both tests) is one all the "
                   "same when it lies on the path of an earlier loop (its best candidate within 2 frames of where the "
                   "path predicts) and stands X deviations out (0: no following; "
                   f"default {tracker_defaults()['min_follow_score']})")
    g.add_argument("--min-follow-match", type=float, default=tracker_defaults()["min_follow_match"], metavar="X",
                   help="temporal: how well, in [0, 1], a followed frame's cell must match its best candidate's "
                   f"(default {tracker_defaults()['min_follow_match']:.4f})")
    g.add_argument("--hold", type=float, default=tracker_defaults()["hold"], metavar="X",
                   help="temporal: hold a frame whose descriptor lies closer to the last kept frame's than X times "
                   "the mean distance between kept frames (a camera that stands still): it repeats that frame's "
                   f"decision, X in [0, 1], rounded to 1/256 (0: hold none; default {tracker_defaults()['hold']:.4g})")
    g.add_argument("--backfill", type=int, default=tracker_defaults()["backfill"], metavar="N",
                   help="temporal: a loop that starts a path takes back as loops up to N of the frames before it along "
                   "its trajectory, each one's cell matching its reference's at least --min-follow-match (0: none; "
                   f"default {tracker_defaults()['backfill']})")
    g.add_argument("--keep-path", type=int, choices=(0, 1), default=int(tracker_defaults()["keep_path"]), metavar="0|1",
                   help="temporal: 1 keeps the path of an earlier loop when a frame's best candidate leaves it: the "
                   "frame is followed at the path's own frame when that one stands --min-follow-score out and its "
                   "cell matches --min-follow-match; 0 ends the path there "
                   f"(default {int(tracker_defaults()['keep_path'])})")
    g.add_argument("--cell-mean-window", type=int, default=seq["cell_mean_window"],
                   help="temporal: frames in each cell's mean match, subtracted from its match against perceptual "
                        f"aliasing; 0 turns it off (default {seq['cell_mean_window']})")
    g.add_argument("--min-candidates", type=int, default=seq["min_candidates"],
                   help=f"temporal: candidates a decision needs (default {seq['min_candidates']})")
    g.add_argument("--peak-drop", type=float, default=seq["peak_drop"],
                   help="temporal: fraction of the best score's height that bounds its peak, whose centre is the "
                        f"matched frame (default {seq['peak_drop']:.3g})")
    g.add_argument("--slopes", type=float, nargs="+", default=list(seq["slopes"]),
                   help="temporal: reference frames per query frame searched (default "
                        + " ".join(f"{v:.4g}" for v in seq["slopes"]) + ")")
    g.add_argument("--consistency", type=int, default=trk["consistency"],
                   help=f"chain: consecutive consistent candidates (default {trk['consistency']})")
    g.add_argument("--chain-tolerance", type=int, default=trk["tolerance"], metavar="FRAMES",
                   help=f"chain: frames of slack between matched frames (default {trk['tolerance']}; the CLI's "
                        "--tolerance)")
    g.add_argument("--max-gap", type=int, default=trk["max_gap"],
                   help=f"chain: frames a chain may skip between candidates (default {trk['max_gap']})")
    g.add_argument("--gt-radius", type=float, default=None, help="ground-truth radius in metres (positions only)")
    g = ap.add_argument_group("run")
    g.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS, help="methods to run (default all)")
    g.add_argument("--sweep", action="store_true",
                   help="sweep vigilance x sequence length x cell centring over the recordings, choose by leaving "
                        "one out (see above)")
    g.add_argument("--sweep-vigilance", type=float, nargs="+", default=None, metavar="RHO",
                   help="vigilances the sweep tries (default: --vigilance alone, the memory's own)")
    g.add_argument("--sweep-length", type=int, nargs="+", default=list(SWEEP_LENGTH), metavar="FRAMES",
                   help="sequence lengths the sweep tries (default " + " ".join(map(str, SWEEP_LENGTH)) + ")")
    g.add_argument("--sweep-cell-mean-window", type=int, nargs="+", default=list(SWEEP_CELL_MEAN_WINDOW),
                   metavar="FRAMES", help="cell mean windows the sweep tries, 0 for no centring (default "
                                          + " ".join(map(str, SWEEP_CELL_MEAN_WINDOW)) + ")")
    g.add_argument("--compare", metavar="OLD_SUMMARY", default=None,
                   help="regression gate: exit 1, naming each one, when R@100P, AP or the operating point's precision "
                        "or recall of a recording and method got worse than in OLD_SUMMARY (a summary.json) by more "
                        "than --tolerance")
    g.add_argument("--tolerance", type=float, default=None, metavar="DELTA",
                   help="for --compare: how much a metric (in [0, 1]) may fall before it is a regression (default "
                        f"{COMPARE_TOLERANCE}; the chain filter's frames of slack are --chain-tolerance)")
    g.add_argument("--no-plots", action="store_true", help="skip the plots")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    g = ap.add_argument_group("jobs (recordings, and the configurations of a sweep): serial unless one of these "
                              "is given; both need dask.distributed (pip install 'hsart[dask]')")
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help="run the jobs on a local Dask cluster of N worker processes")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the jobs on the existing Dask cluster whose scheduler is at ADDRESS (tcp://host:8786); "
                        "its workers need the same hsart")
    return ap


def evaluate_recording(ds, run, describe_s, shape, cfg, args, out):
    """One recording's metrics from its job's result (run_all); writes out/metrics.json, frames.csv and plots;
    returns the metrics."""
    out.mkdir(parents=True, exist_ok=True)
    results, curves, decisions, memory_s, cells = run
    ours = results.get("temporal", next(iter(results.values())))
    metrics = {
        "dataset": ds.name, "frames": len(ds), "gt_pairs": int(ds.gt.sum()),
        "positive_queries": int(ds.gt.any(axis=1).sum()), "detections": ours["detections"],
        "recall_at_100_precision": ours["recall_at_100_precision"], "average_precision": ours["average_precision"],
        "operating_point": ours["operating_point"],
        "cells": cells, "frames_per_second": round(len(ds) / max(1e-9, describe_s + memory_s), 1),
        "config": dict(cfg, slopes=list(cfg["slopes"]), hue_bins=args.hue_bins, sat_bins=args.sat_bins,
                       grid=list(args.grid), step=args.step, horizon=args.horizon, norm="sum",
                       gt_radius_m=ds.gt_radius_m, frame_shape=list(shape), method="temporal"),
        "methods": results,
    }
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    write_frames_csv(out / "frames.csv", decisions)
    plots = [] if args.no_plots else plot(out, ds, curves, decisions)
    print(f"{ds.name}: {len(ds)} frames, {metrics['positive_queries']} positive queries, {cells} cells, "
          f"{metrics['frames_per_second']} frames/s (describe + memory + loop, decoding excluded)")
    print(f"{'method':<26} {'R@100P':>7} {'AP':>7} {'detections':>10} {'loops':>6} {'true':>5} {'false':>5} "
          f"{'precision':>9} {'recall':>6}")
    for name, r in results.items():
        op = r["operating_point"]
        # No loop reported: no precision to show (metrics.json keeps 1.0, no false loop, for the gate).
        precision = f"{op['precision']:>9.3f}" if op["loops"] else f"{'-':>9}"
        print(f"{name:<26} {r['recall_at_100_precision']:>7.3f} {r['average_precision']:>7.3f} {r['detections']:>10} "
              f"{op['loops']:>6} {op['true_loops']:>5} {op['false_loops']:>5} {precision} {op['recall']:>6.3f}")
    print(f"wrote {out / 'metrics.json'}, {out / 'frames.csv'}" + "".join(f", {out / p}" for p in plots))
    return metrics


def check_args(args):
    """A message naming what is wrong with the command line, or None."""
    if args.tolerance is not None and args.compare is None:
        return "--tolerance is the regression gate's and needs --compare OLD/summary.json (the chain filter's " \
               "frames of slack are --chain-tolerance)"
    given = [o for o, v, default in (("--sweep-vigilance", args.sweep_vigilance, None),
                                     ("--sweep-length", args.sweep_length, list(SWEEP_LENGTH)),
                                     ("--sweep-cell-mean-window", args.sweep_cell_mean_window,
                                      list(SWEEP_CELL_MEAN_WINDOW))) if v != default]
    if given and not args.sweep:
        return f"{given[0]} is a grid of the sweep and needs --sweep"
    if args.tolerance is not None and not (0 <= args.tolerance < float("inf")):
        return f"--tolerance must be a finite number >= 0, got {args.tolerance}"
    if args.workers is not None and args.scheduler is not None:
        return "give --workers N (a local cluster) or --scheduler ADDRESS (an existing one), not both"
    if args.workers is not None and args.workers < 1:
        return f"--workers must be at least 1, got {args.workers}"
    if args.gt_radius is not None and not 0 < args.gt_radius < float("inf"):
        return f"--gt-radius must be a finite number of metres above 0, got {args.gt_radius}"
    if args.horizon is not None and args.horizon < 1:
        return f"--horizon must be at least 1 row, got {args.horizon}"
    if not 0 <= args.min_recognised <= SEQ_MAX_LENGTH:
        return f"--min-recognised must be in [0, {SEQ_MAX_LENGTH}], got {args.min_recognised}"
    if not 0.0 <= args.min_trajectory_match <= 1.0:
        return f"--min-trajectory-match must be in [0, 1], got {args.min_trajectory_match}"
    if not 0.0 <= args.min_follow_match <= 1.0:
        return f"--min-follow-match must be in [0, 1], got {args.min_follow_match}"
    if not 0.0 <= args.min_follow_score <= 2**22:
        return f"--min-follow-score must be in [0, 2^22] (0: no following), got {args.min_follow_score}"
    for name in ("sweep_length", "sweep_cell_mean_window"):
        values = getattr(args, name)
        if len(set(values)) != len(values):
            return f"--{name.replace('_', '-')} repeats a value: {values}"
    if args.sweep_vigilance and len(set(args.sweep_vigilance)) != len(args.sweep_vigilance):
        return f"--sweep-vigilance repeats a value: {args.sweep_vigilance}"
    return None


def base_config(args):
    """The memory's and the filters' parameters from the command line (a recording adds its capacity and
    exclusion)."""
    return {"vigilance": args.vigilance, "choice": args.choice, "learning_rate": args.learning_rate,
            "consistency": args.consistency, "tolerance": args.chain_tolerance, "max_gap": args.max_gap,
            "length": args.length, "min_score": args.min_score, "cell_mean_window": args.cell_mean_window,
            "min_trajectory_match": args.min_trajectory_match, "min_recognised": args.min_recognised,
            "min_follow_score": args.min_follow_score, "min_follow_match": args.min_follow_match,
            "min_candidates": args.min_candidates, "peak_drop": args.peak_drop, "slopes": tuple(args.slopes),
            "weight_bits": args.weight_bits, "hold": args.hold, "backfill": args.backfill,
            "keep_path": bool(args.keep_path)}


def check_config(args, parser):
    """The library's message for a parameter it refuses, or None: the descriptor, the memory (of one cell:
    --capacity is checked against its range, not allocated) and both filters are built once with the
    command line's parameters before any frame is read, as the run builds them, and the sequence filter
    again with each value of a sweep. What depends on a frame's size (--horizon, --grid at --step) is
    checked on each frame as it is read (describe_dataset)."""
    try:
        dim = Describer((256, 256, 3), args.hue_bins, args.sat_bins, tuple(args.grid), None, None, args.step).length
        if args.capacity is not None:
            _args.integer("capacity", args.capacity, 1, MAX_CAPACITY)  # no cell decides nothing; probes: one
        cfg = dict(base_config(args), capacity=1, exclusion_frames=args.exclusion if args.exclusion is not None else 0)
        for filter in ("sequence", "chain"):
            make_tracker(dim, 1, cfg, filter)
    except (ValueError, TypeError) as exc:
        return as_option(str(exc), parser)
    if args.sweep:
        for option, key, values in (("--sweep-vigilance", "vigilance", args.sweep_vigilance or []),
                                    ("--sweep-length", "length", args.sweep_length),
                                    ("--sweep-cell-mean-window", "cell_mean_window", args.sweep_cell_mean_window)):
            for value in values:
                try:
                    make_tracker(dim, 1, dict(cfg, **{key: value}))
                except (ValueError, TypeError) as exc:
                    return f"{option}: {exc}"
    return None


# The parameters whose option is not their name with dashes.
OPTION_OF = {"exclusion_frames": "--exclusion", "tolerance": "--chain-tolerance", "grid[0]": "--grid",
             "grid[1]": "--grid", "dim": "the descriptor's length (--hue-bins x --sat-bins x both --grid)"}


def as_option(message, parser):
    """The library's message about a parameter ("min_score must ...") as one about its option of parser
    ("--min-score must ...")."""
    name, _, rest = message.partition(" ")
    option = OPTION_OF.get(name, "--" + name.replace("_", "-"))
    options = {s for action in parser._actions for s in action.option_strings}
    return f"{option} {rest}" if option in options or name in OPTION_OF else message


def is_folder_name(name):
    """Whether name is one plain folder name: not empty, not . or .., with no separator and no NUL, of at most
    255 bytes as the file system takes it (a name that is not UTF-8 too)."""
    return name not in ("", ".", "..") and not any(c in name for c in "/\\\0") and len(os.fsencode(name)) <= 255


def output_problem(out, recordings):
    """What makes --out unusable for these recordings, before any work (None: nothing): out a file, or under
    a file or a folder that cannot be written; a folder of the output in a recording's images/, whose frames
    the plots would join; with several recordings, a name that is no folder name under out."""
    if out.exists() and not out.is_dir():
        return f"--out {out}: exists and is not a folder"
    existing = first_existing(out)
    if not existing.is_dir():
        return f"--out {out}: {existing} is not a folder"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"--out {out}: cannot write into {existing}"
    folders = [out]  # where files go: out, and with several recordings out/NAME each
    for ds in recordings if len(recordings) > 1 else ():
        if not is_folder_name(ds.name):
            return (f"{ds.root}: its name {json.dumps(ds.name)} (dataset.json's \"name\", else the folder's) must be "
                    "one folder name under --out: not empty, not . or .., without / or \\, at most 255 bytes")
        folders.append(out / ds.name)
    for folder in folders:
        if folder.exists() and not folder.is_dir():
            return f"--out {out}: {folder} exists and is not a folder"
        resolved = folder.resolve()
        for ds in recordings:
            images = (ds.root / "images").resolve()  # beside them (the default route's out/synthetic) is fine
            if resolved == images or images in resolved.parents:
                return f"--out {out}: writes into {ds.root / 'images'}, whose images are the recording's frames"
    return None


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    problem = check_args(args) or check_config(args, parser)
    if problem:
        print(f"hsart.eval: {problem}", file=sys.stderr)
        return 2
    try:
        recordings = [Dataset(d, exclusion_frames=args.exclusion, gt_radius_m=args.gt_radius) for d in args.datasets]
    except DatasetError as exc:
        print(f"hsart.eval: {exc}", file=sys.stderr)
        return 2
    names = [ds.name for ds in recordings]
    if len(set(names)) != len(names):
        print(f"hsart.eval: two recordings share a name ({', '.join(names)}): each needs its own output folder",
              file=sys.stderr)
        return 2
    problem = output_problem(pathlib.Path(args.out), recordings)
    if problem:
        print(f"hsart.eval: {problem}", file=sys.stderr)
        return 2
    try:
        with Runner(args.workers, args.scheduler, args.quiet) as runner:
            return evaluate_all(recordings, args, runner)
    except (JobsError, DatasetError) as exc:  # DatasetError: a frame that cannot be read or described
        print(f"hsart.eval: {exc}", file=sys.stderr)
        return 2
    except MemoryError:
        print("hsart.eval: not enough memory for the memory's cells or the recording (a smaller --capacity?)",
              file=sys.stderr)
        return 2


def evaluate_all(recordings, args, runner):
    """Describe every recording here, run the jobs on runner, write the files; the exit status."""
    out = pathlib.Path(args.out)
    base = base_config(args)
    if args.sweep:
        args.methods = ["temporal"]  # the sweep needs the joint descriptors only
    described = []
    for ds in recordings:
        cfg = dict(base, capacity=args.capacity or len(ds), exclusion_frames=exclusion_of(ds, args))
        described.append((ds, cfg) + describe_dataset(ds, args))
    try:
        out.mkdir(parents=True, exist_ok=True)  # once every frame is read: a recording refused writes nothing
    except OSError as exc:
        print(f"hsart.eval: cannot make --out {out}: {exc.strerror}", file=sys.stderr)
        return 2
    if args.sweep:
        exclusion = {ds.name: cfg["exclusion_frames"] for ds, cfg, *_ in described}
        grid = sweep_grid(args.sweep_vigilance or [args.vigilance], args.sweep_length, args.sweep_cell_mean_window)
        report = sweep([(ds.name, joint, ds.gt) for ds, _, joint, *_ in described],
                       dict(base, capacity=max(len(ds) for ds in recordings), exclusion=exclusion), grid, runner)
        (out / "sweep.json").write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {out / 'sweep.json'}, {write_sweep_table(out, report)}")
        return 0
    jobs = [(ds.gt, joint, separate, grey, cfg, args.methods)
            for ds, cfg, joint, separate, grey, _, _ in described]
    runs = runner.map(run_all, jobs, "evaluating")
    summary = {}
    for (ds, cfg, _, _, _, describe_s, shape), run in zip(described, runs):
        folder = out if len(recordings) == 1 else out / ds.name
        summary[ds.name] = evaluate_recording(ds, run, describe_s, shape, cfg, args, folder)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    tables = write_summary_tables(out, summary)
    print(f"wrote {out / 'summary.json'}, " + ", ".join(map(str, tables)))
    if args.compare is not None:
        return compare(summary, args.compare, COMPARE_TOLERANCE if args.tolerance is None else args.tolerance)
    return 0


if __name__ == "__main__":
    # Through the module's own name, so that the jobs a Dask worker receives refer to hsart.eval, not __main__.
    from hsart.eval import main as _main
    sys.exit(_main())
