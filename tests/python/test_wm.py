"""The working memory through the shim (include/hsart/wm.h, hsart.wm): the plain tracker while every cell
fits, a small one on a route three times its size, its store, and bad arguments."""
import numpy as np
import pytest

import hsart
from hsart import HsartError
from hsart.wm import CellStore, WorkingMemoryTracker

OPTIONS = dict(vigilance=60000 / 65535, length=4, min_candidates=4, exclusion_frames=4, history=600)


def route(seed=5, places=120, frames=480, dim=16):
    """Places of 3 frames each with noise, then back past the first 40 (frames 360.. revisit 0..119)."""
    rng = np.random.default_rng(seed)
    look = rng.integers(0, 65536, (places, dim))
    index = np.where(np.arange(frames) < 360, np.arange(frames) // 3, (np.arange(frames) - 360) // 3)
    noisy = look[index % places] + rng.integers(-400, 401, (frames, dim))
    return np.clip(noisy, 0, 65535).astype(np.uint16)


def loops_of(tracker, stream):
    """(loops, wrong ones): a right loop is in the revisit, matched within 12 frames of its first pass."""
    loops = wrong = 0
    for t, d in enumerate(stream):
        decision = tracker.process_descriptor(d)
        if decision.loop:
            loops += 1
            wrong += not (t >= 360 and abs(decision.matched_frame + 360 - t) <= 12)
    return loops, wrong


def test_room_for_every_cell_is_the_tracker(dataset_descriptors_of):
    descriptors = dataset_descriptors_of("corridor")
    plain = hsart.Tracker(128, capacity=len(descriptors), history=len(descriptors))
    wm = WorkingMemoryTracker(128, len(descriptors) + 1, CellStore(), history=len(descriptors))
    assert [plain.process_descriptor(d) for d in descriptors] == [wm.process_descriptor(d) for d in descriptors]
    assert wm.reads == wm.writes == 0 and wm.cells == wm.resident == plain.cells


def test_a_small_memory_finds_the_revisit():
    stream = route()
    plain_loops, plain_wrong = loops_of(hsart.Tracker(16, capacity=512, **OPTIONS), stream)
    store = CellStore()
    wm = WorkingMemoryTracker(16, 40, store, retrieve=8, **OPTIONS)
    loops, wrong = loops_of(wm, stream)
    assert plain_wrong == wrong == 0 and loops >= 0.8 * plain_loops > 0
    assert wm.cells >= 3 * wm.slots and wm.resident < wm.slots
    assert 0 < wm.reads < len(stream) and wm.writes >= len(store.records) > 0  # each id written at least once
    assert {len(r) for r in store.records.values()} == {wm.record_bytes} and wm.record_bytes == 40 + 4 * 16 + 4


def test_a_failing_store_is_named():
    class Failing(CellStore):
        def write(self, cell_id, record):
            raise OSError("the card is full")

    wm = WorkingMemoryTracker(16, 40, Failing(), retrieve=8, **OPTIONS)
    with pytest.raises(HsartError, match="HSART_ERR_FLASH") as caught:
        for d in route():
            wm.process_descriptor(d)
    assert isinstance(caught.value.__cause__, OSError)
    assert caught.value.decision.frame == wm.frame - 1  # the frame was decided and counted


def test_bad_arguments_are_named():
    with pytest.raises(TypeError, match="store must have"):
        WorkingMemoryTracker(16, 40, {}, **OPTIONS)
    with pytest.raises(ValueError, match="retrieve"):
        WorkingMemoryTracker(16, 40, CellStore(), retrieve=0, **OPTIONS)
    with pytest.raises(ValueError, match="anchors"):
        WorkingMemoryTracker(16, 40, CellStore(), anchors=41, **OPTIONS)
    with pytest.raises(ValueError, match="capacity"):
        CellStore(2**31)
    with pytest.raises(ValueError, match="no taught_map"):
        WorkingMemoryTracker(16, 40, CellStore(), learn=False, **OPTIONS)
    with pytest.raises(HsartError, match="HSART_ERR_CAPACITY"):
        WorkingMemoryTracker(16, 20, CellStore(), **OPTIONS)  # 10 anchors and 16 neighbours do not fit 20 slots
    with pytest.raises(HsartError, match="HSART_ERR_CAPACITY"):
        WorkingMemoryTracker(16, 34, CellStore(), **OPTIONS)  # 17 anchors leave 17 slots: 16 neighbours + 2 need 18
    WorkingMemoryTracker(16, 35, CellStore(), **OPTIONS)  # the fewest with the defaults (wm.h): 17 anchors, 18 left
    wm = WorkingMemoryTracker(16, 40, CellStore(), retrieve=8, **OPTIONS)
    for call in (wm.save, wm.reset, wm.memory_blob):
        with pytest.raises(NotImplementedError):
            call()
