"""VisualMemory against the integer reference of docs/contract.md section 4 and artlib."""
import numpy as np
import pytest

import hsart
import reference as ref

TRIPLES = [(0.98, 0.001, 1.0), (0.99, 0.01, 0.5), (0.95, 0.5, 0.1), (0.985, 1.0, 0.75), (0.0, 0.001, 1.0),
           (1.0, 0.001, 1.0)]


def q(x):
    return int(np.floor(x * 65535 + 0.5))


def random_stream(rng, n, dim, prototypes=6, noise=1500):
    """Descriptors around a few prototypes, so that cells are shared and learn."""
    protos = rng.integers(0, 65536, (prototypes, dim))
    picks = rng.integers(0, prototypes, n)
    noisy = protos[picks] + rng.integers(-noise, noise + 1, (n, dim))
    return np.clip(noisy, 0, 65535).astype(np.uint16)


def run_both(stream, vigilance, choice, rate, capacity=None, weight_bits=16):
    dim = stream.shape[1]
    capacity = capacity or len(stream)
    mem = hsart.VisualMemory(dim, capacity, vigilance, choice, rate, weight_bits=weight_bits)
    model = ref.FuzzyArt(dim, capacity, q(vigilance), q(choice), q(rate), weight_bits=weight_bits)
    for a in stream:
        got = mem.present(a)
        want = model.present(a)
        assert (got.cell, got.is_new) == want[:2]
        assert got.match == want[2] / (dim * 65535)
    np.testing.assert_array_equal(mem.weights, model.weights)
    np.testing.assert_array_equal(mem.cells["weight_sum"], model.weights.sum(axis=1) * model.scale)
    return mem


@pytest.mark.parametrize("weight_bits", [16, 8])
@pytest.mark.parametrize("vigilance,choice,rate", TRIPLES)
def test_random_streams_match_reference(vigilance, choice, rate, weight_bits):
    rng = np.random.default_rng(int(vigilance * 1000 + rate * 10))
    for dim in (1, 7, 128):
        run_both(random_stream(rng, 120, dim, noise=3000 if dim > 1 else 20000), vigilance, choice, rate,
                 weight_bits=weight_bits)


@pytest.fixture(scope="module")
def dataset_descriptors(rtabmap_frames):
    return np.stack([hsart.describe(f) for f in rtabmap_frames])


@pytest.mark.parametrize("weight_bits", [16, 8])
@pytest.mark.parametrize("vigilance,choice,rate", [(0.98, 0.001, 1.0), (0.99, 0.001, 0.5), (0.975, 0.1, 0.25)])
def test_dataset_descriptors_match_reference(dataset_descriptors, vigilance, choice, rate, weight_bits):
    mem = run_both(dataset_descriptors, vigilance, choice, rate, weight_bits=weight_bits)
    assert 1 < len(mem) < len(dataset_descriptors)  # some frames share a cell, some commit


def test_metadata_counts_frames_and_activations():
    rng = np.random.default_rng(5)
    stream = random_stream(rng, 60, 16, prototypes=3, noise=500)
    mem = hsart.VisualMemory(16, 60, 0.9)
    last = {}
    for t, a in enumerate(stream):
        r = mem.present(a)
        assert r.frame == t
        assert r.previous_frame == (t if r.is_new else last[r.cell])
        last[r.cell] = t
    assert mem.frames == len(stream)
    assert mem.cells["activations"].sum() == len(stream)
    assert list(mem.cells["last_frame"]) == [last[j] for j in range(len(mem))]


def test_recognise_only_changes_nothing():
    rng = np.random.default_rng(1)
    stream = random_stream(rng, 40, 32, noise=2500)
    mem = hsart.VisualMemory(32, 100, 0.97, 0.01, 0.5)
    for a in stream[:20]:
        mem.present(a)
    before = (mem.weights.copy(), mem.cells.copy(), len(mem), mem.frames)
    for a in stream[20:]:
        r = mem.present(a, learn=False)
        assert not r.is_new
        assert r.cell == -1 or 0 <= r.cell < len(mem)
    after = (mem.weights, mem.cells, len(mem), mem.frames)
    np.testing.assert_array_equal(before[0], after[0])
    np.testing.assert_array_equal(before[1], after[1])
    assert before[2:] == after[2:]
    empty = hsart.VisualMemory(32, 4, 0.5)
    r = empty.present(stream[0], learn=False)
    assert (r.cell, r.is_new, r.match) == (-1, False, 0.0) and len(empty) == 0


def test_full_memory_fails_and_changes_nothing():
    mem = hsart.VisualMemory(4, 2, 1.0)
    a = np.array([1, 2, 3, 4], np.uint16)
    b = np.array([9000, 2, 3, 4], np.uint16)
    c = np.array([1, 9000, 3, 4], np.uint16)
    mem.present(a)
    mem.present(b)
    before = mem.weights.copy(), mem.frames
    with pytest.raises(hsart.HsartError) as info:
        mem.present(c)
    assert info.value.name == "HSART_ERR_MEMORY_FULL"
    np.testing.assert_array_equal(mem.weights, before[0])
    assert mem.frames == before[1] and len(mem) == 2
    assert mem.present(a).cell == 0  # still works for known places


def test_capacity_zero_and_one():
    zero = hsart.VisualMemory(3, 0, 0.5)
    with pytest.raises(hsart.HsartError, match="HSART_ERR_MEMORY_FULL"):
        zero.present(np.zeros(3, np.uint16))
    assert zero.present(np.zeros(3, np.uint16), learn=False).cell == -1
    one = hsart.VisualMemory(3, 1, 1.0)
    assert one.present(np.zeros(3, np.uint16)).is_new
    assert one.present(np.zeros(3, np.uint16)).cell == 0
    with pytest.raises(hsart.HsartError, match="HSART_ERR_MEMORY_FULL"):
        one.present(np.full(3, 7, np.uint16))


def test_tie_goes_to_lowest_index():
    # Two cells equally far from the probe: same S and the same |w|, so the same T.
    mem = hsart.VisualMemory(2, 4, 1.0)
    mem.present(np.array([40000, 20000], np.uint16))
    mem.present(np.array([20000, 40000], np.uint16))
    assert len(mem) == 2
    relaxed = hsart.VisualMemory(2, 4, 0.0)
    relaxed._weights[:2] = mem.weights
    relaxed._cells[:2] = mem.cells
    relaxed._art.count = 2
    r = relaxed.present(np.array([30000, 30000], np.uint16), learn=False)
    s0 = np.minimum(np.array([30000, 30000, 35535, 35535]), mem.weights[0].astype(int)).sum()
    s1 = np.minimum(np.array([30000, 30000, 35535, 35535]), mem.weights[1].astype(int)).sum()
    assert s0 == s1 and mem.weights[0].sum() == mem.weights[1].sum()
    assert r.cell == 0


def test_length_limits():
    hsart.VisualMemory(hsart.memory.MAX_DIM, 1, 0.5).present(np.full(hsart.memory.MAX_DIM, 65535, np.uint16))
    with pytest.raises(ValueError, match="dim"):
        hsart.VisualMemory(hsart.memory.MAX_DIM + 1, 1, 0.5)
    with pytest.raises(ValueError, match="dim"):
        hsart.VisualMemory(0, 1, 0.5)
    mem = hsart.VisualMemory(8, 1, 0.5)
    with pytest.raises(ValueError, match="shape"):
        mem.present(np.zeros(7, np.uint16))
    with pytest.raises(TypeError, match="uint16"):
        mem.present(np.zeros(8, np.float64))


@pytest.mark.parametrize("kwargs,exc,word", [
    (dict(vigilance=1.5), ValueError, "vigilance"),
    (dict(vigilance=-0.1), ValueError, "vigilance"),
    (dict(vigilance=float("nan")), ValueError, "vigilance"),
    (dict(vigilance="0.9"), TypeError, "vigilance"),
    (dict(vigilance=0.9, choice=0.0), ValueError, "choice"),
    (dict(vigilance=0.9, choice=1e-9), ValueError, "choice"),
    (dict(vigilance=0.9, choice=float("inf")), ValueError, "choice"),
    (dict(vigilance=0.9, learning_rate=0.0), ValueError, "learning_rate"),
    (dict(vigilance=0.9, learning_rate=1.01), ValueError, "learning_rate"),
    (dict(vigilance=0.9, learning_rate=None), TypeError, "learning_rate"),
    (dict(vigilance=0.9, capacity=-1), ValueError, "capacity"),
    (dict(vigilance=0.9, capacity=2.0), TypeError, "capacity"),
])
def test_bad_parameters(kwargs, exc, word):
    args = dict(dim=8, capacity=4)
    args.update(kwargs)
    with pytest.raises(exc, match=word):
        hsart.VisualMemory(**args)


def test_weights_view_is_read_only():
    mem = hsart.VisualMemory(4, 2, 0.5)
    mem.present(np.arange(4, dtype=np.uint16))
    with pytest.raises(ValueError):
        mem.weights[0, 0] = 3


def test_reset_forgets_everything():
    mem = hsart.VisualMemory(4, 2, 1.0)
    mem.present(np.arange(4, dtype=np.uint16))
    mem.reset()
    assert len(mem) == 0 and mem.frames == 0
    assert mem.present(np.arange(4, dtype=np.uint16)).is_new


def test_labels_equal_artlib(dataset_descriptors):
    artlib = pytest.importorskip("artlib", reason="artlib is an optional test extra (pip install artlib==0.1.12)")
    rng = np.random.default_rng(3)
    streams = [dataset_descriptors, random_stream(rng, 150, 32, prototypes=8, noise=4000)]
    for stream in streams:
        for vigilance, choice in [(0.98, 0.001), (0.99, 0.01), (0.95, 0.3)]:
            rho_q, alpha_q = q(vigilance), q(choice)
            mem = hsart.VisualMemory(stream.shape[1], len(stream), vigilance, choice, 1.0)
            ours = [mem.present(a).cell for a in stream]
            model = artlib.FuzzyART(rho=rho_q / 65535, alpha=alpha_q / 65535, beta=1.0)
            x = stream.astype(np.float64) / 65535
            coded = np.hstack([x, 1 - x])
            theirs = []
            for row in coded:
                model.partial_fit(row[None, :], match_tracking="MT+")
                theirs.append(int(model.labels_[-1]))
            assert ours == theirs, f"vigilance {vigilance}, choice {choice}"
