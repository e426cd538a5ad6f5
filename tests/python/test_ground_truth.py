"""The ground truth from positions (hsart.dataset.ground_truth_from_positions): the pairs of
docs/contract.md section 8, and no [frames, frames] array of distances on the way."""
import re
import tracemalloc

import numpy as np
import pytest

from hsart.dataset import ground_truth_from_positions


def by_definition(pos, exclusion, radius):
    dist = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    t, r = np.meshgrid(np.arange(len(pos)), np.arange(len(pos)), indexing="ij")
    return (r < t - exclusion) & (dist <= radius)


@pytest.mark.parametrize("frames,exclusion,radius", [
    (1, 0, 1.0), (2, 0, 5.0), (60, 3, 2.0), (900, 10, 3.0), (1500, 0, 1.5),
    (40, 39, 100.0),   # one pair at most: (39, 0)
    (40, 40, 100.0),   # an exclusion as long as the recording: none
])
def test_the_pairs_are_the_definitions(frames, exclusion, radius):
    rng = np.random.default_rng(frames)
    pos = np.round(rng.uniform(0, 30, (frames, 2)) * 2) / 2   # a half-metre grid: pairs exactly at the radius
    got = ground_truth_from_positions(pos, exclusion, radius)
    assert got.dtype == bool and got.shape == (frames, frames)
    np.testing.assert_array_equal(got, by_definition(pos, exclusion, radius))


def test_the_rows_are_computed_in_blocks(monkeypatch):
    import hsart.dataset as dataset
    pos = np.random.default_rng(2).uniform(0, 10, (300, 2))
    whole = ground_truth_from_positions(pos, 5, 1.0)
    monkeypatch.setattr(dataset, "_GT_BLOCK_ELEMENTS", 7 * 300)   # 7 rows a block: the last block is short
    np.testing.assert_array_equal(ground_truth_from_positions(pos, 5, 1.0), whole)


def test_a_long_recording_needs_about_a_byte_a_pair():
    frames = 4000
    pos = np.cumsum(np.random.default_rng(3).normal(size=(frames, 2)), axis=0)
    tracemalloc.start()
    try:
        ground_truth_from_positions(pos, 50, 4.0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # The result is 16 MB; a [frames, frames] float64 array of distances alone would be 128 MB.
    assert peak < frames * frames + (64 << 20), peak


def ground_truth_folder(tmp_path, loops=None, positions=None, frames=3):
    """A recording of `frames` tiny images with the ground-truth file given (bytes, or "folder")."""
    import cv2
    (tmp_path / "images").mkdir()
    for t in range(frames):
        cv2.imwrite(str(tmp_path / "images" / f"{t}.png"), np.full((8, 8, 3), 40 * t, np.uint8))
    for name, content in (("loops.csv", loops), ("positions.csv", positions)):
        if content == "folder":
            (tmp_path / name).mkdir()
        elif content is not None:
            (tmp_path / name).write_bytes(content)
    if positions is not None:
        (tmp_path / "dataset.json").write_text('{"gt_radius_m": 2}')
    return tmp_path


@pytest.mark.parametrize("files, message", [
    (dict(loops=b"\xff\xfe"), "loops.csv: not UTF-8 text"),
    (dict(loops="folder"), "loops.csv: not a regular file"),
    (dict(positions=b"frame,x,y\n0,\xff,0\n"), "positions.csv: not UTF-8 text"),
    (dict(positions="folder"), "positions.csv: not a regular file"),
    (dict(positions=b"frame,x,y\n0,0,0\n1,inf,0\n2,0,0\n"), "positions.csv:3: coordinates must be finite numbers, got inf,0"),
    (dict(positions=b"frame,x,y\n0,0,0\n1,nan,0\n2,0,0\n"), "positions.csv:3: coordinates must be finite numbers"),
    (dict(positions=b"frame,lat,lon\n0,0,0\n1,91,0\n2,0,0\n"), "positions.csv:3: lat must lie in [-90, 90]"),
    (dict(positions=b"frame,lat,lon\n0,0,0\n1,0,-181\n2,0,0\n"), "and lon in [-180, 180], got 0,-181"),
    (dict(loops=b"query,reference\n2," + b"1" * 200_000 + b"\n"), "loops.csv: not CSV (field larger than field limit"),
    (dict(positions=b"x" * 200_000 + b",x,y\n"), "positions.csv: not CSV (field larger than field limit"),
])
def test_a_ground_truth_file_that_cannot_be_read_names_itself(tmp_path, files, message):
    from hsart.dataset import Dataset, DatasetError
    with pytest.raises(DatasetError, match=re.escape(message)):
        Dataset(ground_truth_folder(tmp_path, **files))
