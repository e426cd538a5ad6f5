"""A memory over a taught map (include/hsart/map.h), against the integer reference of one memory holding
every cell whose taught cells never learn, on every shared recording."""
import numpy as np
import pytest

import hsart
from hsart import HsartError, VisualMemory
from reference import FuzzyArt, parse_blob_v1

RECORDINGS = ("rtabmap-samples", "corridor")


def taught_map(descriptors, vigilance=0.98):
    """The blob of a memory taught on the first half of a recording."""
    teach = VisualMemory(128, len(descriptors), vigilance)
    for d in descriptors[: len(descriptors) // 2]:
        teach.present(d)
    return teach.to_bytes()


def reference_over(blob, capacity):
    """The integer reference holding the map's cells, which never learn."""
    parsed = parse_blob_v1(blob)
    ref = FuzzyArt(parsed["dim"], capacity, parsed["vigilance_q"], parsed["choice_q"], parsed["learning_rate_q"],
                   frozen=parsed["count"])
    ref.weights = parsed["weights"].astype(np.int64)
    return ref, parsed


@pytest.mark.parametrize("name", RECORDINGS)
def test_map_memory_equals_one_memory_on_the_recording(dataset_descriptors_of, name):
    descriptors = dataset_descriptors_of(name)
    blob = taught_map(descriptors)
    capacity = len(descriptors)
    memory = VisualMemory.from_map(blob, capacity)
    ref, parsed = reference_over(blob, capacity)
    assert memory.map_cells == parsed["count"] > 0 and len(memory) == parsed["count"]
    assert memory.frames == parsed["frames"]
    np.testing.assert_array_equal(memory.weights, parsed["weights"])
    map_wins = 0
    for d in descriptors[len(descriptors) // 2:]:
        inp = np.concatenate([d.astype(np.int64), 65535 - d.astype(np.int64)])
        np.testing.assert_array_equal(memory.scores(d), np.minimum(inp, ref.weights).sum(axis=1) // 128)
        r = memory.present(d)
        cell, is_new, match = ref.present(d)
        assert (r.cell, r.is_new, round(r.match * 128 * 65535)) == (cell, is_new, match)
        map_wins += 0 <= r.cell < memory.map_cells
        np.testing.assert_array_equal(memory.weights, ref.weights)
    assert map_wins > 0, "the second half never revisits the map: the test proves nothing"
    # The taught cells kept their weights; a save holds the map and the learned cells.
    np.testing.assert_array_equal(memory.weights[: memory.map_cells], parsed["weights"])
    saved = parse_blob_v1(memory.to_bytes())
    np.testing.assert_array_equal(saved["weights"], ref.weights)
    assert saved["frames"] == memory.frames


def test_reset_goes_back_to_the_map(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("rtabmap-samples")
    blob = taught_map(descriptors)
    memory = VisualMemory.from_map(blob, len(descriptors))
    fresh = memory.cells.copy()
    for d in descriptors[len(descriptors) // 2:]:
        memory.present(d)
    assert len(memory) > memory.map_cells
    memory.reset()
    assert len(memory) == memory.map_cells
    np.testing.assert_array_equal(memory.cells, fresh)
    assert memory.to_bytes() == blob


def test_a_bad_map_is_named(dataset_descriptors_of):
    good = taught_map(dataset_descriptors_of("rtabmap-samples"))
    blob = bytearray(good)
    with pytest.raises(TypeError, match="blob must be bytes"):
        VisualMemory.from_map("map.hsart")
    count = parse_blob_v1(bytes(blob))["count"]
    with pytest.raises(ValueError, match="capacity"):
        VisualMemory.from_map(bytes(blob), count - 1)
    blob[100] ^= 1
    with pytest.raises(HsartError, match="HSART_ERR_CRC_MISMATCH"):
        VisualMemory.from_map(bytes(blob))
    # A map exactly full learns nothing new: a descriptor nothing resonates with fills no cell.
    full = VisualMemory.from_map(good, count)
    assert full.capacity == full.map_cells
    with pytest.raises(HsartError, match="HSART_ERR_MEMORY_FULL"):
        full.present(np.full(128, 65535 // 128, np.uint16))
    assert hsart.VisualMemory.from_bytes(full.to_bytes()).weights.shape == full.weights.shape


@pytest.mark.parametrize("name", RECORDINGS)
def test_tracker_over_a_map_decides_as_a_tracker_holding_it(dataset_descriptors_of, name):
    """Recognising only, a tracker over the map decides every frame as a tracker that loaded the same blob
    into RAM (hsart_tracker_init_map against hsart_snapshot_load of a memory blob)."""
    descriptors = dataset_descriptors_of(name)
    blob = taught_map(descriptors)
    options = dict(capacity=len(descriptors), history=len(descriptors), learn=False)
    over = hsart.Tracker(128, taught_map=blob, **options)
    held = hsart.Tracker(128, **options)
    held.load(blob)
    assert over.map_cells == over.cells == held.cells > 0
    second = descriptors[len(descriptors) // 2:]
    decisions = [over.process_descriptor(d) for d in second]
    assert decisions == [held.process_descriptor(d) for d in second]
    assert any(d.best_frame >= 0 for d in decisions)


def test_tracker_over_a_map_learns_on_top(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("corridor")
    blob = taught_map(descriptors)
    parsed = parse_blob_v1(blob)
    tracker = hsart.Tracker(128, capacity=len(descriptors), history=len(descriptors), taught_map=blob)
    for d in descriptors[len(descriptors) // 2:]:
        tracker.process_descriptor(d)
    assert tracker.cells > tracker.map_cells == parsed["count"]
    saved = parse_blob_v1(tracker.memory_blob())
    np.testing.assert_array_equal(saved["weights"][: parsed["count"]], parsed["weights"])  # never learned
    snapshot = tracker.save()
    plain = hsart.Tracker(128, capacity=len(descriptors), history=len(descriptors))
    plain.load(snapshot)
    assert plain.cells == tracker.cells and plain.frame == tracker.frame
    with pytest.raises(HsartError, match="HSART_ERR_MAP"):
        tracker.load(snapshot)
    with pytest.raises(TypeError, match="taught_map must be bytes"):
        hsart.Tracker(128, taught_map="map.hsart")
    with pytest.raises(HsartError, match="HSART_ERR_CAPACITY"):
        hsart.Tracker(128, capacity=parsed["count"] - 1, taught_map=blob)


def test_a_snapshot_gives_its_memory_as_the_map(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("rtabmap-samples")
    tracker = hsart.Tracker(128, capacity=len(descriptors), history=len(descriptors))
    for d in descriptors[: len(descriptors) // 2]:
        tracker.process_descriptor(d)
    from_snapshot = VisualMemory.from_map(tracker.save())
    np.testing.assert_array_equal(from_snapshot.weights, VisualMemory.from_map(tracker.memory_blob()).weights)
    over = hsart.Tracker(128, capacity=len(descriptors), taught_map=tracker.save())
    assert over.map_cells == from_snapshot.map_cells == tracker.cells
