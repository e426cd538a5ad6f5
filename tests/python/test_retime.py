"""python -m hsart.retime: a recording's revisit at another speed or light, its ground truth carried over."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from hsart import retime  # noqa: E402
from hsart.dataset import Dataset, DatasetError  # noqa: E402

FRAMES, REVISIT = 30, 15  # frames 15..29 revisit 0..14, +/-1 frame


def frame_image(t):
    """Frame t: a flat colour of its own (BGR), 12 x 16."""
    return np.full((12, 16, 3), (t * 7 % 256, 255 - t * 5, 40 + t), np.uint8)


@pytest.fixture
def recording(tmp_path):
    root = tmp_path / "walk"
    (root / "images").mkdir(parents=True)
    for t in range(FRAMES):
        cv2.imwrite(str(root / "images" / f"{t:04d}.png"), frame_image(t))
    with open(root / "loops.csv", "w") as f:
        f.write("query,reference\n")
        for q in range(REVISIT, FRAMES):
            for r in range(max(0, q - REVISIT - 1), min(REVISIT, q - REVISIT + 2)):
                f.write(f"{q},{r}\n")
    (root / "dataset.json").write_text(json.dumps({"name": "walk", "exclusion_frames": 5, "source": "a walk",
                                                   "licence": "CC0"}))
    (root / "NOTICE").write_text("the walk's licence\n")
    return root


def test_kept_frames_thin_the_revisit_or_the_first_pass():
    assert retime.kept_frames(10, 4, 1.0) == list(range(10))
    assert retime.kept_frames(10, 4, 2.0) == [0, 1, 2, 3, 4, 6, 8]
    assert retime.kept_frames(14, 4, 1.25) == [0, 1, 2, 3, 4, 5, 7, 8, 9, 10, 12, 13]  # floor(k x 1.25 + 1/2)
    assert retime.kept_frames(10, 5, 0.5) == [0, 2, 4, 5, 6, 7, 8, 9]
    assert retime.kept_frames(12, 10, 0.8) == [0, 1, 3, 4, 5, 6, 8, 9, 10, 11]  # the first pass, a frame in 1.25


def test_the_copy_keeps_the_places_and_their_ground_truth(recording, tmp_path):
    out = tmp_path / "fast"
    meta = retime.write_retimed(recording, out, revisit_speed=1.5)
    kept = retime.kept_frames(FRAMES, REVISIT, 1.5)
    copy, source = Dataset(out), Dataset(recording)
    assert len(copy) == meta["frames"] == len(kept) < FRAMES
    for i, t in enumerate(kept):  # the same frames, in order
        assert np.array_equal(cv2.imread(str(copy.files[i])), frame_image(t))
    # every true pair of the copy is a true pair of the source, and every source pair of kept frames is in it
    pairs = set(zip(*np.nonzero(copy.gt)))
    assert pairs == {(kept.index(q), kept.index(r)) for q, r in zip(*np.nonzero(source.gt)) if q in kept and r in kept}
    assert pairs and all(source.gt[kept[q], kept[r]] for q, r in pairs)
    assert meta == json.loads((out / "dataset.json").read_text())
    assert (meta["name"], meta["retimed_from"], meta["exclusion_frames"]) == ("walk-revisit1.5x", "walk", 5)
    assert (meta["source"], meta["licence"]) == ("a walk", "CC0")  # the source's own fields
    mask = os.umask(0)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o777 & ~mask  # as mkdir would make it, not mkdtemp's 0700
    assert (out / "NOTICE").read_text() == "the walk's licence\n"


def test_with_blends_puts_frame_rate_minus_one_blends_after_every_frame_but_the_last():
    assert retime.with_blends(3, 2) == [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0)]
    assert retime.with_blends(2, 3) == [(0, 0), (0, 1), (0, 2), (1, 0)]
    assert [retime.place_of(0, j, 2) for j in range(2)] == [0, 0]  # halfway: the earlier frame's place
    assert [retime.place_of(4, j, 3) for j in range(3)] == [4, 4, 5]
    assert [retime.place_of(4, j, 4) for j in range(4)] == [4, 4, 4, 5]


@pytest.mark.parametrize("rate,gain", [(2, 1.0), (3, 0.7)])
def test_a_higher_frame_rate_blends_between_frames(recording, tmp_path, rate, gain):
    """Both passes in rate x the frames: every frame of the source, then rate - 1 blends toward the next, each
    with the pairs of its nearer frame; the exclusion in frames grows with the rate."""
    out = tmp_path / "fast"
    meta = retime.write_retimed(recording, out, frame_rate=rate, revisit_gain=gain)
    copy, source = Dataset(out), Dataset(recording)
    positions = retime.with_blends(FRAMES, rate)
    assert len(copy) == meta["frames"] == rate * (FRAMES - 1) + 1
    places = [retime.place_of(t, j, rate) for t, j in positions]
    for i, (t, j) in enumerate(positions):
        raw = frame_image(t).astype(np.float64)
        if j:
            raw = np.clip(np.rint(((rate - j) * raw + j * frame_image(t + 1).astype(np.float64)) / rate), 0, 255)
        want = np.clip(np.rint(raw * (gain if places[i] >= REVISIT else 1.0)), 0, 255)  # the light of its place
        assert np.array_equal(cv2.imread(str(copy.files[i])), want.astype(np.uint8)), (i, t, j)
    assert set(zip(*np.nonzero(copy.gt))) == {
        (q, r) for q in range(len(places)) for r in range(q) if source.gt[places[q], places[r]]}
    assert meta["exclusion_frames"] == rate * 5 and meta["frame_rate"] == rate
    assert meta["name"] == "walk-" + ("gain0.7-" if gain != 1 else "") + f"rate{rate}x"


def test_blends_through_noise_and_from_the_command_line(recording, tmp_path):
    """Noise is drawn for every frame of the copy, blends too, the same each run; the command line writes the
    copy write_retimed writes."""
    noisy = retime.write_retimed(recording, tmp_path / "a", frame_rate=2, noise=3.0)
    plain = retime.write_retimed(recording, tmp_path / "b", frame_rate=2)
    assert noisy["name"] == "walk-noise3-rate2x" and noisy["frames"] == plain["frames"] == 2 * FRAMES - 1
    p = subprocess.run([sys.executable, "-m", "hsart.retime", str(recording), "--out", str(tmp_path / "c"),
                        "--frame-rate", "2", "--noise", "3"], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout == f"wrote {2 * FRAMES - 1} frames to {tmp_path / 'c'} (walk-noise3-rate2x)\n"
    a, b, c = (sorted((tmp_path / x / "images").iterdir()) for x in "abc")
    assert all(x.read_bytes() == z.read_bytes() for x, z in zip(a, c))  # the same noise each run
    assert sum(not np.array_equal(cv2.imread(str(x)), cv2.imread(str(y))) for x, y in zip(a, b)) == len(a)
    assert (tmp_path / "a" / "loops.csv").read_text() == (tmp_path / "b" / "loops.csv").read_text()


@pytest.mark.parametrize("kwargs,word", [(dict(frame_rate=5), "frame_rate"), (dict(frame_rate=0), "frame_rate"),
                                         (dict(frame_rate=2.0), "frame_rate"), (dict(frame_rate=True), "frame_rate"),
                                         (dict(frame_rate=2, revisit_speed=1.25), "frame_rate combines"),
                                         (dict(frame_rate=2, stop_first=3), "frame_rate combines"),
                                         (dict(frame_rate=2, stop_revisit=3), "frame_rate combines")])
def test_a_bad_frame_rate_is_refused_by_name(recording, tmp_path, kwargs, word):
    with pytest.raises(ValueError, match=word):
        retime.write_retimed(recording, tmp_path / "z", **kwargs)
    assert not (tmp_path / "z").exists()


def test_a_dimmer_revisit_changes_the_revisit_only(recording, tmp_path):
    out = tmp_path / "dim"
    meta = retime.write_retimed(recording, out, revisit_gain=0.7)
    copy = Dataset(out)
    assert meta["name"] == "walk-gain0.7" and len(copy) == FRAMES
    assert np.array_equal(Dataset(recording).gt, copy.gt)
    for t in (0, REVISIT - 1, REVISIT, FRAMES - 1):
        want = frame_image(t) if t < REVISIT else np.clip(np.rint(frame_image(t) * 0.7), 0, 255).astype(np.uint8)
        assert np.array_equal(cv2.imread(str(copy.files[t])), want)


def test_with_stops_holds_the_middle_frame_of_each_pass():
    kept = list(range(10))
    assert retime.with_stops(kept, 4, 0, 0) == kept
    assert retime.with_stops(kept, 4, 2, 0) == [0, 1, 2, 2, 2, 3, 4, 5, 6, 7, 8, 9]  # the middle of 0..3
    assert retime.with_stops(kept, 4, 0, 1) == [0, 1, 2, 3, 4, 5, 6, 7, 7, 8, 9]  # the middle of 4..9
    thinned = retime.kept_frames(12, 10, 0.8)  # [0, 1, 3, 4, 5, 6, 8, 9, 10, 11]
    assert retime.with_stops(thinned, 10, 1, 0) == [0, 1, 3, 4, 5, 5, 6, 8, 9, 10, 11]  # of the kept frames


def test_a_stop_holds_a_frame_and_gives_each_copy_its_pairs(recording, tmp_path):
    out = tmp_path / "stops"
    meta = retime.write_retimed(recording, out, stop_first=3, stop_revisit=2)
    kept = retime.with_stops(list(range(FRAMES)), REVISIT, 3, 2)
    copy, source = Dataset(out), Dataset(recording)
    assert (meta["name"], meta["frames"], len(copy)) == ("walk-stop3first-stop2revisit", FRAMES + 5, FRAMES + 5)
    assert (meta["stop_first"], meta["stop_revisit"]) == (3, 2)
    held_first, held_revisit = REVISIT // 2, REVISIT + (FRAMES - REVISIT) // 2
    assert kept.count(held_first) == 4 and kept.count(held_revisit) == 3
    for i, t in enumerate(kept):  # the held frame is written again as it is
        assert np.array_equal(cv2.imread(str(copy.files[i])), frame_image(t))
    pairs = set(zip(*np.nonzero(copy.gt)))
    assert pairs == {(q, r) for q in range(len(kept)) for r in range(q) if source.gt[kept[q], kept[r]]}
    copies = [i for i, t in enumerate(kept) if t == held_first]
    assert not any((q, r) in pairs for q in copies for r in copies)  # standing still is no revisit
    # each copy of the held revisit frame has the pairs of the frame it copies
    for q in (i for i, t in enumerate(kept) if t == held_revisit):
        assert {r for qq, r in pairs if qq == q} == {i for i, t in enumerate(kept) if source.gt[held_revisit, t]}
    p = subprocess.run([sys.executable, "-m", "hsart.retime", str(recording), "--out", str(tmp_path / "cli"),
                        "--stop-revisit", "2", "--stop-first", "3"], capture_output=True, text=True)
    assert p.returncode == 0 and (tmp_path / "cli" / "loops.csv").read_text() == (out / "loops.csv").read_text()


def test_a_stop_seen_through_noise(recording, tmp_path):
    """--noise: every frame with noise of its own, the same each run, so a stop's copies differ by their
    noise only; the ground truth that of the copy without noise."""
    meta = retime.write_retimed(recording, tmp_path / "a", stop_revisit=6, noise=3.0)
    again = retime.write_retimed(recording, tmp_path / "b", stop_revisit=6, noise=3.0)
    plain = retime.write_retimed(recording, tmp_path / "c", stop_revisit=6)
    assert (meta["name"], meta["noise"]) == ("walk-stop6revisit-noise3", 3.0) and again == meta
    assert "sensor noise of 3 levels on every frame" in meta["description"] and plain["noise"] == 0
    kept = retime.with_stops(list(range(FRAMES)), REVISIT, 0, 6)
    a, b = Dataset(tmp_path / "a"), Dataset(tmp_path / "b")
    assert (tmp_path / "a" / "loops.csv").read_text() == (tmp_path / "c" / "loops.csv").read_text()
    for i, t in enumerate(kept):
        got = cv2.imread(str(a.files[i])).astype(np.float64)
        assert np.array_equal(got, cv2.imread(str(b.files[i])))  # deterministic
        difference = (got - frame_image(t))[..., 2]  # red, 40 + t: far from 0 and 255, no clipping
        assert 2.4 < difference.std() < 3.6 and abs(difference.mean()) < 1.0  # 192 draws
        if i > 0 and t == kept[i - 1]:  # a held copy: a draw of its own
            assert not np.array_equal(got, cv2.imread(str(a.files[i - 1])))
    noisy = retime.write_retimed(recording, tmp_path / "d", noise=2.0)  # noise alone changes something
    assert noisy["name"] == "walk-noise2" and noisy["frames"] == FRAMES
    for bad in ("-1", "51", "nan"):
        p = subprocess.run([sys.executable, "-m", "hsart.retime", str(recording), "--out", str(tmp_path / "x"),
                            "--noise", bad], capture_output=True, text=True)
        assert p.returncode == 2 and "--noise must be a number in [0, 50]" in p.stderr


@pytest.mark.parametrize("bad", ["-1", "1001", "2.5"])
def test_a_bad_stop_is_refused_by_name(recording, tmp_path, bad):
    p = subprocess.run([sys.executable, "-m", "hsart.retime", str(recording), "--out", str(tmp_path / "x"),
                        "--stop-first", bad], capture_output=True, text=True)
    assert p.returncode == 2 and "--stop-first" in p.stderr and not (tmp_path / "x").exists()
    with pytest.raises(ValueError, match="stop_revisit must be a whole number of frames in"):
        retime.write_retimed(recording, tmp_path / "y", stop_revisit=float(bad))


def test_the_command_line_names_what_is_wrong(recording, tmp_path):
    def run(*args):
        return subprocess.run([sys.executable, "-m", "hsart.retime", *map(str, args)], capture_output=True, text=True)
    for bad in ("3", "0.4", "nan", "-1"):
        p = run(recording, "--out", tmp_path / "x", "--revisit-speed", bad)
        assert p.returncode == 2 and "--revisit-speed must be a number in [0.5, 2]" in p.stderr
    p = run(recording, "--out", tmp_path / "x", "--revisit-gain", "0")
    assert p.returncode == 2 and "--revisit-gain must be a number in [0.1, 2]" in p.stderr
    (tmp_path / "afile").write_text("")
    p = run(recording, "--out", tmp_path / "afile" / "x", "--revisit-gain", "0.7")
    assert p.returncode == 2 and "afile is not a folder" in p.stderr and "Traceback" not in p.stderr
    p = run(tmp_path / "none", "--out", tmp_path / "z", "--revisit-speed", "1.25")
    assert p.returncode == 2 and "does not exist" in p.stderr
    p = run(recording / "loops.csv", "--out", tmp_path / "z", "--revisit-speed", "1.25")
    assert p.returncode == 2 and "is not a folder" in p.stderr
    assert not (tmp_path / "x").exists() and not (tmp_path / "z").exists()
    p = run(recording, "--out", tmp_path / "x")  # no option: a copy of the same recording, under its name
    assert p.returncode == 2 and "nothing to change" in p.stderr
    p = run(recording, "--out", tmp_path / "x", "--revisit-gain", "1.001")  # no pixel value changes
    assert p.returncode == 2 and "nothing to change" in p.stderr
    p = run(recording, "--out", tmp_path / "x", "--revisit-speed", "1.02")  # 15 revisit frames: none dropped
    assert p.returncode == 2 and "drops no frame of walk" in p.stderr
    p = run(recording, "--out", tmp_path / "n", "--revisit-speed", "1.02", "--noise", "2")  # the noise changes it
    assert p.returncode == 0 and (tmp_path / "n" / "dataset.json").exists()
    (recording / "loops.csv").write_text("query,reference\n")  # no revisit left
    p = run(recording, "--out", tmp_path / "y", "--revisit-speed", "1.25")
    assert p.returncode == 2 and "no revisit" in p.stderr and not (tmp_path / "y").exists()


def test_the_copy_never_overwrites_its_source_or_another_folder(recording, tmp_path):
    for inside in (recording, recording / "copy", recording / "images" / "9999.png"):
        with pytest.raises(DatasetError, match="is in the source folder"):
            retime.write_retimed(recording, inside, revisit_speed=1.25)
    assert len(Dataset(recording)) == FRAMES and sorted(p.name for p in recording.iterdir()) == [
        "NOTICE", "dataset.json", "images", "loops.csv"]
    retime.write_retimed(recording, tmp_path / "once", revisit_speed=2.0)
    with pytest.raises(DatasetError, match="exists and is not an empty folder"):  # its frames would stay
        retime.write_retimed(recording, tmp_path / "once", revisit_speed=1.25)
    assert len(Dataset(tmp_path / "once")) == len(retime.kept_frames(FRAMES, REVISIT, 2.0))
    (tmp_path / "empty").mkdir()
    retime.write_retimed(recording, tmp_path / "empty", revisit_gain=1.5)  # an empty folder will do
    assert len(Dataset(tmp_path / "empty")) == FRAMES


def test_a_failed_copy_leaves_no_frame_behind(recording, tmp_path):
    (recording / "images" / "0020.png").write_bytes(b"not a png")  # a frame of the revisit OpenCV cannot read
    with pytest.raises(DatasetError, match="0020.png: OpenCV cannot read this image"):
        retime.write_retimed(recording, tmp_path / "copy", revisit_speed=1.25)
    with pytest.raises(DatasetError, match="0020.png"):  # nor the folders it would have made above it
        retime.write_retimed(recording, tmp_path / "a" / "b" / "copy", revisit_speed=1.25)
    (tmp_path / "empty").mkdir()
    with pytest.raises(DatasetError, match="0020.png"):  # an empty folder stays one
        retime.write_retimed(recording, tmp_path / "empty", revisit_speed=1.25)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty", "walk"] and not any((tmp_path / "empty").iterdir())


def test_the_current_folder_or_a_link_to_one_will_do(recording, tmp_path, monkeypatch):
    (tmp_path / "here").mkdir()
    monkeypatch.chdir(tmp_path / "here")
    retime.write_retimed(recording, ".", revisit_gain=0.5)
    assert len(Dataset(tmp_path / "here")) == FRAMES
    (tmp_path / "there").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "there")
    retime.write_retimed(recording, tmp_path / "link", revisit_speed=2.0)
    assert (tmp_path / "link").is_symlink() and len(Dataset(tmp_path / "there")) < FRAMES


@pytest.mark.parametrize("how", ["ctrl-c", "sigterm"])
def test_an_interrupted_copy_leaves_no_frame_behind(recording, tmp_path, monkeypatch, capsys, how):
    """Ctrl-C, or a kill (SIGTERM, which main turns into the same), at the fifth frame written."""
    import signal
    written = []
    imwrite = cv2.imwrite

    def interrupting_imwrite(path, img, params):
        written.append(path)
        if len(written) == 5:
            if how == "ctrl-c":
                raise KeyboardInterrupt
            os.kill(os.getpid(), signal.SIGTERM)
        return imwrite(path, img, params)

    previous = signal.getsignal(signal.SIGTERM)
    monkeypatch.setattr(cv2, "imwrite", interrupting_imwrite)
    assert retime.main([str(recording), "--out", str(tmp_path / "a" / "copy"), "--revisit-speed", "1.5"]) == 130
    assert signal.getsignal(signal.SIGTERM) is previous  # main puts the handler back
    assert "interrupted" in capsys.readouterr().err
    assert len(written) >= 5 and sorted(p.name for p in tmp_path.iterdir()) == ["walk"]
