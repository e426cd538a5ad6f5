"""The tracker's hold (docs/contract.md section 7.4) against an independent integer reference written from the
contract: on random descriptor streams with stops (exact and noisy), slow stretches and jumps, the frames C
holds are the reference's, for holds across their range; and each held frame repeats the last kept frame's
decision."""
import numpy as np
import pytest

import hsart

DIM = 32
WARMUP, WINDOW, STAY, MAX_DISTANCE = 20, 64, 2, 1 << 30  # tracker.h's HSART_TRACKER_HOLD_* and tracker.c's clamp


def reference_held(descriptors, hold_q8):
    """Which frames the contract holds (section 7.4), in integers: the L1 distance to the last kept frame's
    descriptor, clamped to 2^30; held when 256 d < s x hold x mean (s = 2 while the frame before was held) once
    20 distances are in the mean; the mean exact over 64 distances, then exponential, truncating toward 0."""
    held, seen, mean, run, reference = [], 0, 0, 0, None  # seen: kept frames the hold has seen
    for d in descriptors.astype(np.int64):
        distance = 0
        if seen > 0:
            distance = min(int(np.abs(d - reference).sum()), MAX_DISTANCE)
            stay = STAY if run > 0 else 1
            if seen - 1 >= WARMUP and distance * 256 < stay * hold_q8 * mean:
                held.append(True)
                run += 1
                continue
            n = min(seen, WINDOW)
            difference = distance - mean
            mean += (abs(difference) // n) * (1 if difference >= 0 else -1)  # C's division truncates toward 0
        seen = min(seen + 1, WINDOW + 1)
        reference, run = d, 0
        held.append(False)
    return held


def stream(seed, frames=400):
    """A walk through descriptor space at a pace that changes, with stops: exact copies, and copies with noise
    of a tenth of the pace; now and then a jump to a new place, one frame."""
    rng = np.random.default_rng(seed)
    x = rng.integers(10000, 50000, DIM).astype(np.float64)
    out = []
    while len(out) < frames:
        kind = rng.choice(["move", "slow", "stop", "noisy stop", "jump"], p=[0.55, 0.15, 0.12, 0.13, 0.05])
        for _ in range(1 if kind == "jump" else int(rng.integers(3, 25))):
            if kind == "move":
                x += rng.normal(0, 600, DIM)
            elif kind == "slow":
                x += rng.normal(0, 120, DIM)
            elif kind == "jump":
                x = rng.integers(10000, 50000, DIM).astype(np.float64)
            seen = x + (rng.normal(0, 60, DIM) if kind == "noisy stop" else 0)
            out.append(np.clip(np.rint(seen), 0, 65535).astype(np.uint16))
    return np.stack(out[:frames])


@pytest.mark.parametrize("seed", range(6))
def test_c_holds_the_frames_the_reference_holds(seed):
    descriptors = stream(seed)
    for hold_q8 in (0, 13, 64, 100, 180, 256):
        tracker = hsart.Tracker(DIM, capacity=len(descriptors), vigilance=0.9, hold=hold_q8 / 256)
        decisions = [tracker.process_descriptor(d) for d in descriptors]
        want = reference_held(descriptors, hold_q8)
        assert [d.held for d in decisions] == want, f"hold {hold_q8}/256"
        assert any(want) == (hold_q8 > 0)  # the streams' stops are held, and nothing without a hold
        for i, d in enumerate(decisions):
            if d.held:  # the last kept frame's decision, with this frame's number
                last = max(j for j in range(i) if not decisions[j].held)
                assert (d.frame, d.is_new, d.learned) == (i, False, False)
                assert (d.cell, d.loop, d.matched_frame, d.best_frame, d.score) == \
                    (decisions[last].cell, decisions[last].loop, decisions[last].matched_frame,
                     decisions[last].best_frame, decisions[last].score)
