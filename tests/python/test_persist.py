"""VisualMemory.to_bytes / from_bytes / save / load (include/hsart/persist.h)."""
import hashlib
import json
import pathlib
import re

import numpy as np
import pytest

import hsart
import reference as ref
from test_memory import random_stream

DATA = pathlib.Path(__file__).resolve().parent.parent / "data"


@pytest.fixture
def trained():
    rng = np.random.default_rng(7)
    stream = random_stream(rng, 300, 32)
    mem = hsart.VisualMemory(32, 200, 0.97, 0.01, 0.5)
    for a in stream[:200]:
        mem.present(a)
    return mem, stream[200:]


def test_round_trip_then_identical_results(trained):
    mem, rest = trained
    blob = mem.to_bytes()
    other = hsart.VisualMemory.from_bytes(blob)
    assert (len(other), other.frames, other.capacity, other.dim) == (len(mem), mem.frames, mem.capacity, mem.dim)
    assert (other.vigilance_q, other.choice_q, other.learning_rate_q) == \
        (mem.vigilance_q, mem.choice_q, mem.learning_rate_q)
    np.testing.assert_array_equal(other.weights, mem.weights)
    np.testing.assert_array_equal(other.cells, mem.cells)
    for i, a in enumerate(rest):
        assert other.present(a, learn=i % 4 != 0) == mem.present(a, learn=i % 4 != 0)
    np.testing.assert_array_equal(other.weights, mem.weights)
    assert other.to_bytes() == mem.to_bytes()


def test_blob_matches_an_independent_parse(trained):
    mem, _ = trained
    parsed = ref.parse_blob_v1(mem.to_bytes())
    assert (parsed["dim"], parsed["capacity"], parsed["count"], parsed["frames"]) == \
        (mem.dim, mem.capacity, len(mem), mem.frames)
    for field in ("activations", "first_frame", "last_frame"):
        np.testing.assert_array_equal(parsed[field], mem.cells[field])
    np.testing.assert_array_equal(parsed["weights"], mem.weights)


def test_committed_v1_blob_still_loads():
    blob = (DATA / "memory_v1.bin").read_bytes()
    want = json.loads((DATA / "memory_v1.json").read_text())
    mem = hsart.VisualMemory.from_bytes(blob)
    assert (mem.dim, mem.capacity, len(mem), mem.frames) == (want["dim"], want["capacity"], want["count"],
                                                              want["frames"])
    assert (mem.vigilance_q, mem.choice_q, mem.learning_rate_q) == \
        (want["vigilance_q"], want["choice_q"], want["learning_rate_q"])
    for field in ("activations", "first_frame", "last_frame"):
        assert mem.cells[field].tolist() == want[field]
    assert hashlib.sha256(mem.weights.astype("<u2").tobytes()).hexdigest() == want["weights_sha256"]
    np.testing.assert_array_equal(mem.cells["weight_sum"], mem.weights.sum(axis=1, dtype=np.uint64))
    assert mem.to_bytes() == blob


def test_capacity_on_load(trained):
    mem, _ = trained
    blob = mem.to_bytes()
    assert hsart.VisualMemory.from_bytes(blob, capacity=len(mem) + 5).capacity == len(mem) + 5
    with pytest.raises(ValueError, match="capacity"):
        hsart.VisualMemory.from_bytes(blob, capacity=len(mem) - 1)


def test_save_and_load_replace_the_file_atomically(trained, tmp_path):
    mem, rest = trained
    path = tmp_path / "memory.hsart"
    path.write_bytes(b"an older file")
    mem.save(path)
    assert path.read_bytes() == mem.to_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["memory.hsart"]  # no temporary left
    loaded = hsart.VisualMemory.load(path)
    np.testing.assert_array_equal(loaded.weights, mem.weights)
    with pytest.raises(FileNotFoundError):
        mem.save(tmp_path / "missing" / "memory.hsart")
    assert path.read_bytes() == mem.to_bytes()


@pytest.mark.parametrize("edit,status", [
    (lambda b: b[:-1], "HSART_ERR_TRUNCATED"),
    (lambda b: b[:3], "HSART_ERR_TRUNCATED"),
    (lambda b: b"XSAM" + b[4:], "HSART_ERR_BAD_MAGIC"),
    (lambda b: b[:4] + b"\x02\x00" + b[6:], "HSART_ERR_UNSUPPORTED_VERSION"),
    (lambda b: b[:6] + b"\x29\x00" + b[8:], "HSART_ERR_HEADER_LENGTH"),
    (lambda b: b[:100] + bytes([b[100] ^ 1]) + b[101:], "HSART_ERR_CRC_MISMATCH"),
    (lambda b: b + b"\x00", "HSART_ERR_CORRUPT"),
    (lambda b: b"", "HSART_ERR_TRUNCATED"),
])
def test_a_bad_blob_raises_with_the_status_name(trained, edit, status):
    mem, _ = trained
    with pytest.raises(hsart.HsartError, match=status) as info:
        hsart.VisualMemory.from_bytes(edit(mem.to_bytes()))
    assert info.value.name == status


def test_every_bit_flip_and_truncation_raises():
    blob = (DATA / "memory_v1.bin").read_bytes()
    for n in range(len(blob)):
        with pytest.raises(hsart.HsartError):
            hsart.VisualMemory.from_bytes(blob[:n])
    data = bytearray(blob)
    for bit in range(0, 8 * len(blob), 7):
        data[bit // 8] ^= 1 << (bit % 8)
        with pytest.raises(hsart.HsartError):
            hsart.VisualMemory.from_bytes(data)
        data[bit // 8] ^= 1 << (bit % 8)


def test_wrong_types():
    with pytest.raises(TypeError, match="bytes"):
        hsart.VisualMemory.from_bytes("HSAM")
    with pytest.raises(TypeError):
        hsart.VisualMemory.from_bytes(None)


def test_save_names_the_path_asked_for_and_load_takes_a_memoryview(tmp_path):
    memory = hsart.VisualMemory(8, 4, 0.9)
    for path in ("", str(tmp_path), "."):
        with pytest.raises(ValueError, match="path must name a file"):
            memory.save(path)
    with pytest.raises(FileNotFoundError, match=re.escape(f"cannot write {tmp_path / 'no' / 'm.bin'}")):
        memory.save(tmp_path / "no" / "m.bin")
    assert list(tmp_path.iterdir()) == []
    tracker = hsart.Tracker(8, capacity=4)
    tracker.load(memoryview(tracker.save()))  # bytes-like, as every other blob argument
