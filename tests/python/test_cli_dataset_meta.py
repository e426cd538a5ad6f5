"""`hsart run` over a dataset folder takes its dataset.json's exclusion_frames (tools/cli/dataset_meta.c), and
reads that file as hsart.dataset.read_meta does: the same files are refused, the same value is taken."""
import os
import subprocess

import pytest

from conftest import dataset_path
from data_paths import CLI, CLI_MISSING
from hsart.dataset import MAX_EXCLUSION, DatasetError, read_meta

needs_cli = pytest.mark.skipif(not CLI.exists(), reason=CLI_MISSING)

# (dataset.json's bytes, the exclusion it gives; None: refused)
CASES = [
    (b'{"exclusion_frames": 20}', 20),
    (b' \r\n\t{"name": "x", "exclusion_frames": 0}\n', 0),
    (b'{"exclusion_frames": -0}', 0),
    (b'{"exclusion_frames": 5, "exclusion_frames": 25}', 25),  # the last of a repeated key
    (b'{"exclusion\\u005fframes": 15}', 15),
    (b'{"fps": NaN, "scale": -Infinity, "exclusion_frames": 12, "list": [1, {"a": [true, false, null]}]}', 12),
    (b'{"eval": {"exclusion_frames": 3}}', "default"),  # nested: not the dataset's
    (b'{"name": "\\u00e9t\\u00e9 \xc3\xa9"}', "default"),
    (b'{}', "default"),
    (('{"exclusion_frames": %d}' % MAX_EXCLUSION).encode(), MAX_EXCLUSION),
    (('{"exclusion_frames": %d}' % (MAX_EXCLUSION + 1)).encode(), None),
    (b'{"exclusion_frames": 99999999999999999999999}', None),
    (b'{"exclusion_frames": -1}', None),
    (b'{"exclusion_frames": 20.0}', None),
    (b'{"exclusion_frames": 2e1}', None),
    (b'{"exclusion_frames": "20"}', None),
    (b'{"exclusion_frames": true}', None),
    (b'{"exclusion_frames": null}', None),
    (b'{"exclusion_frames": [20]}', None),
    (b'{"exclusion_frames": 020}', None),
    (b'{"exclusion_frames": 20', None),
    (b'{"exclusion_frames": 20} x', None),
    (b'{"exclusion_frames": 20,}', None),
    (b'{"name": "a\x01b"}', None),
    (b'{"name": "\xff"}', None),
    (b'{"name": "\\q"}', None),
    (b'\xef\xbb\xbf{"exclusion_frames": 20}', None),
    (b'[20]', None),
    (b'', None),
    (b'{"deep": ' + b'[' * 5000 + b']' * 5000 + b'}', None),
    (b'{"deep": ' + b'[' * 63 + b']' * 63 + b', "exclusion_frames": 7}', 7),  # 64 deep, the top object counted
    (b'{"deep": ' + b'[' * 64 + b']' * 64 + b', "exclusion_frames": 7}', None),  # 65
    (b'{"fps": 1' + b'0' * 4299 + b', "exclusion_frames": 8}', 8),  # an integer of 4300 digits
    (b'{"fps": -1' + b'0' * 4300 + b', "exclusion_frames": 8}', None),  # of 4301, anywhere
    (b'{"fps": 1' + b'0' * 4300 + b'.5, "exclusion_frames": 8}', 8),  # a float may have as many
    (b'{"exclusion_frames": 9, "gt_radius_m": 4}', 9),
    (b'{"exclusion_frames": 9, "gt_radius_m": -0.0}', 9),
    (b'{"exclusion_frames": 9, "gt_radius_m": 1e308}', 9),
    (b'{"exclusion_frames": 9, "gt_radius_m": 1e309}', None),  # infinite
    (b'{"exclusion_frames": 9, "gt_radius_m": 1' + b'0' * 400 + b'}', None),  # too large for a float
    (b'{"exclusion_frames": 9, "gt_radius_m": -1}', None),
    (b'{"exclusion_frames": 9, "gt_radius_m": NaN}', None),
    (b'{"exclusion_frames": 9, "gt_radius_m": Infinity}', None),
    (b'{"exclusion_frames": 9, "gt_radius_m": "4"}', None),
    (b'{"exclusion_frames": 9, "gt_radius_m": true}', None),
    (b'{"gt_radius_m": -1}', None),
    (b'{"name": "x"' + b' ' * (1 << 20) + b'}', None),  # larger than 1 MiB
    (b'{"name": "x"' + b' ' * ((1 << 20) - 13) + b'}', "default"),  # exactly 1 MiB
]


@pytest.fixture(scope="module")
def frames():
    return dataset_path("rtabmap-samples") / "images"


def folder(tmp_path, frames, meta, name="ds"):
    d = tmp_path / name
    d.mkdir()
    (d / "images").symlink_to(frames)
    if meta is not None:
        (d / "dataset.json").write_bytes(meta)
    return d


def run(*args):
    return subprocess.run([str(CLI), "run", *map(str, args)], capture_output=True, text=True, timeout=300)


@needs_cli
@pytest.mark.parametrize("meta, exclusion", CASES, ids=range(len(CASES)))
def test_run_reads_dataset_json_as_python_does(tmp_path, frames, meta, exclusion):
    d = folder(tmp_path, frames, meta)
    try:
        got = read_meta(d).get("exclusion_frames", "default")
    except DatasetError:
        got = None
    assert got == exclusion  # the case's verdict is Python's
    p = run(d)
    if exclusion is None:
        assert p.returncode == 3 and p.stdout == ""
        assert str(d / "dataset.json") in p.stderr, p.stderr
        return
    assert p.returncode == 0, p.stderr
    given = run(d, "--exclusion", 10 if exclusion == "default" else exclusion)
    assert given.returncode == 0 and p.stdout == given.stdout


@needs_cli
def test_the_dataset_exclusion_changes_the_run_and_the_option_wins(tmp_path, frames):
    d = folder(tmp_path, frames, b'{"exclusion_frames": 20}')
    taken, default = run(d).stdout, run(d, "--exclusion", "10").stdout
    assert taken != default                       # exclusion 20 is not the library's 10
    assert run(d, "--exclusion", "20").stdout == taken
    assert run(folder(tmp_path, frames, None, "plain")).stdout == default  # no dataset.json: the library's 10


@needs_cli
def test_a_bad_exclusion_names_the_file_and_the_value(tmp_path, frames):
    d = folder(tmp_path, frames, b'{"exclusion_frames": 20.5}')
    p = run(d)
    assert p.returncode == 3
    assert "dataset.json: exclusion_frames must be an integer in [0, 2147483648], got 20.5" in p.stderr
    assert run(d, "--exclusion", "20").returncode == 3  # a bad dataset is refused, as hsart.eval refuses it


@pytest.mark.parametrize("radius", ['"4"', "-1", "true", "NaN", "Infinity", "[4]"])
def test_a_bad_gt_radius_is_refused_by_name(tmp_path, radius):
    (tmp_path / "dataset.json").write_text('{"gt_radius_m": %s}' % radius)
    with pytest.raises(DatasetError, match=r"dataset.json: gt_radius_m must be a finite number"):
        read_meta(tmp_path)
    (tmp_path / "dataset.json").write_text('{"gt_radius_m": 4}')
    assert read_meta(tmp_path)["gt_radius_m"] == 4


@needs_cli
@pytest.mark.parametrize("make", ["directory", "loop", "fifo", "dangling"])
def test_a_dataset_json_that_is_no_file(tmp_path, frames, make):
    """A dataset.json that is a folder, a symbolic link to itself or a FIFO is refused by both readers (the
    FIFO without waiting for a writer); a link to nothing is no file, as without one."""
    d = folder(tmp_path, frames, None)
    path = d / "dataset.json"
    {"directory": lambda: path.mkdir(), "loop": lambda: path.symlink_to(path), "fifo": lambda: os.mkfifo(path),
     "dangling": lambda: path.symlink_to(tmp_path / "nothing")}[make]()
    p = run(d)
    if make == "dangling":
        assert read_meta(d) == {} and p.returncode == 0
        return
    with pytest.raises(DatasetError, match="dataset.json: "):
        read_meta(d)
    assert p.returncode == 3 and str(path) in p.stderr, p.stderr


@needs_cli
def test_only_a_dataset_folder_is_read(tmp_path, frames):
    """A folder of images that is not a dataset folder (no images/) is run whatever dataset.json it holds:
    hsart.dataset would not read it as a dataset either."""
    plain = tmp_path / "plain"
    plain.mkdir()
    for f in sorted(frames.iterdir())[:30]:
        (plain / f.name).symlink_to(f)
    (plain / "dataset.json").write_bytes(b'{"exclusion_frames": 20.5}')
    assert run(plain).returncode == 0


@needs_cli
def test_the_fault_is_placed_and_the_path_is_clean(tmp_path, frames):
    d = folder(tmp_path, frames, b'{\n  "name": "x",\n  "fps": 10,\n}')
    p = run(str(d) + "/")
    assert p.returncode == 3
    assert f"{d}/dataset.json: not valid JSON: a string expected at line 4 column 1" in p.stderr, p.stderr
