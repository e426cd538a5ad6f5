"""The 8-bit weight format through the shim (docs/contract.md section 4.6): narrowing, the memory
against the integer reference on every shared recording, storage, a taught map and the tracker."""
import numpy as np
import pytest

import hsart
from hsart import HsartError, VisualMemory
from hsart.memory import narrow
from reference import FuzzyArt, parse_blob_v1
from reference import narrow as reference_narrow

RECORDINGS = ("rtabmap-samples", "corridor")


def test_narrow_rounds_every_value():
    every = np.arange(65536, dtype=np.uint16)
    np.testing.assert_array_equal(narrow(every), reference_narrow(every))
    assert narrow(every).dtype == np.uint8


@pytest.mark.parametrize("name", RECORDINGS)
@pytest.mark.parametrize("rate", [1.0, 0.5])
def test_memory_and_scores_match_reference_on_the_recording(dataset_descriptors_of, name, rate):
    descriptors = dataset_descriptors_of(name)
    memory = VisualMemory(128, len(descriptors), 0.98, 0.001, rate, weight_bits=8)
    model = FuzzyArt(128, len(descriptors), 64224, 66, int(rate * 65535 + 0.5), weight_bits=8)
    for d in descriptors:
        inp = np.concatenate([reference_narrow(d), 255 - reference_narrow(d)])
        if len(model.weights):
            np.testing.assert_array_equal(memory.scores(d), 257 * np.minimum(inp, model.weights).sum(axis=1) // 128)
        r = memory.present(d)
        assert (r.cell, r.is_new, round(r.match * 128 * 65535)) == model.present(d)
    assert memory.weight_bits == 8 and memory.weights.dtype == np.uint8
    np.testing.assert_array_equal(memory.weights, model.weights)
    assert 1 < len(memory) < len(descriptors)


def test_uint8_descriptors_are_taken_as_they_are(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("rtabmap-samples")
    wide, small = (VisualMemory(128, len(descriptors), 0.98, weight_bits=8) for _ in range(2))
    for d in descriptors:
        assert wide.present(d) == small.present(narrow(d))
    np.testing.assert_array_equal(wide.weights, small.weights)
    sixteen = VisualMemory(128, 4, 0.98)
    with pytest.raises(TypeError, match="uint16"):
        sixteen.present(narrow(descriptors[0]))
    with pytest.raises(TypeError, match="uint8"):
        small.present(descriptors[0].astype(np.int32))


def test_bad_weight_bits_are_named():
    with pytest.raises(ValueError, match="weight_bits must be 16 or 8, got 12"):
        VisualMemory(8, 4, 0.9, weight_bits=12)
    with pytest.raises(TypeError, match="weight_bits must be an int"):
        VisualMemory(8, 4, 0.9, weight_bits=True)
    with pytest.raises(ValueError, match="weight_bits"):
        hsart.Tracker(128, weight_bits=4)


def test_storage_keeps_the_format(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("corridor")
    memory = VisualMemory(128, len(descriptors), 0.98, weight_bits=8)
    for d in descriptors:
        memory.present(d)
    blob = memory.to_bytes()
    parsed = parse_blob_v1(blob)
    assert parsed["weight_bits"] == 8 and len(blob) == 40 + len(memory) * (12 + 2 * 128) + 4
    np.testing.assert_array_equal(parsed["weights"], memory.weights)
    again = VisualMemory.from_bytes(blob)
    assert again.weight_bits == 8 and again.to_bytes() == blob
    np.testing.assert_array_equal(again.cells, memory.cells)
    half = VisualMemory(128, len(descriptors), 0.98)
    for d in descriptors:
        half.present(d)
    assert len(blob) < len(half.to_bytes())


def test_a_map_of_8_bit_weights(dataset_descriptors_of):
    """Over an 8-bit map, every result is the reference's with the taught cells frozen; a tracker takes the
    map's format by itself, and a 16-bit tracker refuses it."""
    descriptors = dataset_descriptors_of("rtabmap-samples")
    teach = VisualMemory(128, len(descriptors), 0.98, weight_bits=8)
    for d in descriptors[: len(descriptors) // 2]:
        teach.present(d)
    blob = teach.to_bytes()
    memory = VisualMemory.from_map(blob, len(descriptors))
    parsed = parse_blob_v1(blob)
    model = FuzzyArt(128, len(descriptors), 64224, 66, 65535, frozen=parsed["count"], weight_bits=8)
    model.weights = parsed["weights"].astype(np.int64)
    for d in descriptors[len(descriptors) // 2:]:
        r = memory.present(d)
        assert (r.cell, r.is_new, round(r.match * 128 * 65535)) == model.present(d)
    np.testing.assert_array_equal(memory.weights, model.weights)
    over = hsart.Tracker(128, capacity=len(descriptors), taught_map=blob)
    assert over.map_cells == parsed["count"] and over.config.memory.weight_bits == 8
    with pytest.raises(HsartError, match="HSART_ERR_WEIGHT_BITS"):
        hsart.Tracker(128, capacity=len(descriptors), taught_map=blob, weight_bits=16)


def test_tracker_with_8_bit_weights(dataset_descriptors_of):
    """The tracker narrows each descriptor as the memory does; its snapshot reloads into an 8-bit tracker
    only, and its RAM is the 16-bit tracker's less half the weights."""
    descriptors = dataset_descriptors_of("corridor")
    options = dict(capacity=len(descriptors), history=len(descriptors))
    tracker = hsart.Tracker(128, weight_bits=8, **options)
    memory = VisualMemory(128, len(descriptors), 0.98, weight_bits=8)
    for d in descriptors:
        decision = tracker.process_descriptor(d)
        assert decision.cell == memory.present(d).cell
    assert tracker.memory_blob() == memory.to_bytes()
    snapshot = tracker.save()
    again = hsart.Tracker(128, weight_bits=8, **options)
    again.load(snapshot)
    assert again.save() == snapshot
    with pytest.raises(HsartError, match="HSART_ERR_WEIGHT_BITS"):
        hsart.Tracker(128, **options).load(snapshot)
    assert hsart.Tracker(128, **options)._arena.size - tracker._arena.size == 128 * len(descriptors) // 2


def test_8_bits_hold_the_targets_on_the_shared_recordings(tmp_path):
    """tools/weight_bits.py on every shared recording at the defaults, one row a recording: 8 bits make no
    false loop 16 bits do not make on either, and their AP is at least the 16-bit AP less 0.02 on
    rtabmap-samples. On corridor that target is missed, as docs/performance.md says: keep_path lifts the
    16-bit AP from 0.712 to 0.851 and the 8-bit one from 0.709 to 0.805 only (its kept path ends at frame
    207, 2.47 deviations out, under min_follow_score's 2.5), which still holds issue 14's 0.80; the tool
    prints MISSED there and exits 1."""
    import subprocess
    import sys
    from conftest import dataset_path
    from data_paths import REPO
    pytest.importorskip("cv2")
    recordings = [dataset_path(name) for name in RECORDINGS]
    p = subprocess.run([sys.executable, str(REPO / "tools" / "weight_bits.py"), *map(str, recordings),
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    status = {line.split()[0]: line.split()[-1] for line in p.stdout.splitlines()[1:]}
    assert status == {"rtabmap-samples": "hold", "corridor": "MISSED"}, p.stdout + p.stderr
    assert p.returncode == 1
    corridor = next(line.split() for line in p.stdout.splitlines() if line.startswith("corridor"))
    # corridor 222 | 68 / 69 | 0.851 / 0.805 | 0.721 / 0.568 | 77 (0) / 63 (0) | MISSED
    ap16, ap8, false16, false8 = float(corridor[5]), float(corridor[7]), corridor[12], corridor[15]
    assert ap8 >= 0.80 and ap16 - ap8 < 0.05
    assert false16 == false8 == "(0)"
