"""Datasets in the layout of docs/contract.md section 8: reading frames and ground truth.

    images/        frames in natural file-name order (2 before 10)
    loops.csv      optional, header query,reference (0-based, query > reference)
    positions.csv  optional, header frame,x,y (metres) or frame,lat,lon
    dataset.json   optional: name, source, licence, fps, exclusion_frames, gt_radius_m
"""
import csv
import io
import json
import math
import pathlib
import re
import stat

import numpy as np

IMAGE_SUFFIXES = {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff", ".webp"}
EARTH_RADIUS_M = 6371008.8


class DatasetError(ValueError):
    pass


def natural_key(name):
    """Sort key that orders digit runs by value: frame2 before frame10."""
    return [(0, int(part), "") if part.isdigit() else (1, 0, part.lower())
            for part in re.split(r"(\d+)", name) if part]


def image_files(root):
    folder = pathlib.Path(root) / "images"
    if not folder.is_dir():
        raise DatasetError(f"{folder} is not a folder: a dataset keeps its frames in images/")
    files = sorted((p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES),
                   key=lambda p: natural_key(p.name))
    if not files:
        raise DatasetError(f"{folder} holds no image ({', '.join(sorted(IMAGE_SUFFIXES))})")
    return files


MAX_EXCLUSION = 2**31  # the tracker's bound on exclusion_frames (tools/cli/dataset_meta.h CLI_MAX_EXCLUSION)
DEFAULT_EXCLUSION = 10  # frames: hsart.eval's exclusion for a recording whose dataset.json gives none
# How dataset.json is read, here and by hsart run (tools/cli/dataset_meta.h): a file of metadata, not data.
MAX_META_BYTES = 1 << 20
MAX_META_DEPTH = 64          # objects and arrays nested, the top object counted
MAX_INTEGER_DIGITS = 4300    # Python's own default bound on an integer's digits (sys.get_int_max_str_digits)


def _bounded_int(text):
    if len(text.lstrip("-")) > MAX_INTEGER_DIGITS:
        raise ValueError(f"an integer of more than {MAX_INTEGER_DIGITS} digits")
    return int(text)


def _finite(number):
    """Whether an int or float is a finite float (an int too large for a float is not)."""
    try:
        return math.isfinite(float(number))
    except OverflowError:
        return False


def _depth(value):
    """How deep objects and arrays nest in a parsed JSON value (a scalar is 0), without recursion."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, (dict, list)):
            deepest = max(deepest, d)
            stack.extend((x, d + 1) for x in (v.values() if isinstance(v, dict) else v))
    return deepest


def read_meta(root):
    """The folder's dataset.json as a dict ({} when there is none); DatasetError naming the file and its
    fault when it is not a regular file of at most MAX_META_BYTES, UTF-8, holding one JSON object nested at
    most MAX_META_DEPTH deep whose exclusion_frames (an integer in [0, MAX_EXCLUSION]) and gt_radius_m (a
    finite number >= 0) are valid. hsart run refuses the same files (tests/python/test_cli_dataset_meta.py)."""
    path = pathlib.Path(root) / "dataset.json"
    try:
        mode = path.stat().st_mode
    except (FileNotFoundError, NotADirectoryError):
        return {}
    except OSError as exc:
        raise DatasetError(f"{path}: {exc.strerror}") from None
    if not stat.S_ISREG(mode):
        raise DatasetError(f"{path}: not a regular file")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_META_BYTES + 1)
    except OSError as exc:
        raise DatasetError(f"{path}: {exc.strerror}") from None
    if len(data) > MAX_META_BYTES:
        raise DatasetError(f"{path}: larger than 1 MiB")
    try:
        meta = json.loads(data.decode("utf-8"), parse_int=_bounded_int)
    except UnicodeDecodeError:
        raise DatasetError(f"{path}: not UTF-8") from None
    except RecursionError:
        raise DatasetError(f"{path}: nested too deep") from None
    except ValueError as exc:  # json.JSONDecodeError, and _bounded_int's
        raise DatasetError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(meta, dict):
        raise DatasetError(f"{path}: must hold a JSON object")
    if _depth(meta) > MAX_META_DEPTH:
        raise DatasetError(f"{path}: nested too deep")
    exclusion = meta.get("exclusion_frames", 0)
    # an integer (not a bool, not 20.0), in the tracker's range
    if isinstance(exclusion, bool) or not isinstance(exclusion, int) or not 0 <= exclusion <= MAX_EXCLUSION:
        raise DatasetError(f"{path}: exclusion_frames must be an integer in [0, {MAX_EXCLUSION}], "
                           f"got {json.dumps(exclusion)[:40]}")
    radius = meta.get("gt_radius_m", 0.0)
    if isinstance(radius, bool) or not isinstance(radius, (int, float)) or not _finite(radius) or radius < 0:
        raise DatasetError(f"{path}: gt_radius_m must be a finite number of metres >= 0, got {json.dumps(radius)[:40]}")
    return meta


def _text(path):
    """A ground-truth file's text; DatasetError naming the file when it is not a regular file of UTF-8."""
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            raise DatasetError(f"{path}: not a regular file")
        with open(path, "rb") as f:
            return f.read().decode("utf-8")
    except UnicodeDecodeError:
        raise DatasetError(f"{path}: not UTF-8 text") from None
    except OSError as exc:
        raise DatasetError(f"{path}: {exc.strerror}") from None


def _header(path, reader):
    """The CSV file's first row, stripped; DatasetError naming the file when it is not CSV."""
    try:
        return [h.strip() for h in next(reader, [])]
    except csv.Error as exc:
        raise DatasetError(f"{path}: not CSV ({exc})") from None


def _rows(path, expected, text=None):
    """(line, row) of the CSV file's rows below its header, which must begin with the expected columns."""
    reader = csv.reader(io.StringIO(_text(path) if text is None else text, newline=""))
    header = _header(path, reader)
    if header[:len(expected)] != expected:
        raise DatasetError(f"{path}: header must be {','.join(expected)}, got {','.join(header)}")
    try:
        for line, row in enumerate(reader, start=2):
            if not row or not "".join(row).strip():
                continue
            if len(row) < len(expected):
                raise DatasetError(f"{path}:{line}: expected {len(expected)} columns")
            yield line, row
    except csv.Error as exc:
        raise DatasetError(f"{path}: not CSV ({exc})") from None


def read_loops(path, frames):
    """Ground-truth pairs as a boolean matrix gt[query, reference]."""
    gt = np.zeros((frames, frames), dtype=bool)
    for line, row in _rows(path, ["query", "reference"]):
        try:
            q, r = int(row[0]), int(row[1])
        except ValueError:
            raise DatasetError(f"{path}:{line}: frame indices must be integers") from None
        if not (0 <= r < q < frames):
            raise DatasetError(f"{path}:{line}: need 0 <= reference < query < {frames}, got {q},{r}")
        gt[q, r] = True
    return gt


def read_positions(path, frames):
    """Positions in metres, [frames, 2]; lat/lon are projected equirectangularly."""
    text = _text(path)
    geographic = _header(path, csv.reader(io.StringIO(text, newline="")))[1:3] == ["lat", "lon"]
    expected = ["frame", "lat", "lon"] if geographic else ["frame", "x", "y"]
    pos = np.full((frames, 2), np.nan)
    for line, row in _rows(path, expected, text):
        try:
            t, a, b = int(row[0]), float(row[1]), float(row[2])
        except ValueError:
            raise DatasetError(f"{path}:{line}: frame must be an integer and coordinates numbers") from None
        if not 0 <= t < frames:
            raise DatasetError(f"{path}:{line}: frame {t} outside 0..{frames - 1}")
        if not (math.isfinite(a) and math.isfinite(b)):
            raise DatasetError(f"{path}:{line}: coordinates must be finite numbers, got {row[1].strip()},{row[2].strip()}")
        if geographic and not (-90 <= a <= 90 and -180 <= b <= 180):
            raise DatasetError(f"{path}:{line}: lat must lie in [-90, 90] and lon in [-180, 180], got {a:g},{b:g}")
        pos[t] = (a, b)
    if np.isnan(pos).any():
        missing = int(np.isnan(pos[:, 0]).sum())
        raise DatasetError(f"{path}: {missing} frames have no position")
    if geographic:
        lat0 = math.radians(float(np.mean(pos[:, 0])))
        y = np.radians(pos[:, 0]) * EARTH_RADIUS_M
        x = np.radians(pos[:, 1]) * EARTH_RADIUS_M * math.cos(lat0)
        pos = np.stack([x, y], axis=1)
    return pos


# Pairs of positions compared at a time: a few float64 temporaries of 8 MB each.
_GT_BLOCK_ELEMENTS = 1 << 20


def ground_truth_from_positions(pos, exclusion_frames, radius_m):
    """gt[t, r] iff r < t - exclusion_frames and |pos[t] - pos[r]| <= radius_m (docs/contract.md section 8).
    bool [frames, frames]: one byte a pair, computed in blocks of rows so that a long recording needs no
    [frames, frames] array of distances (20,000 frames: 400 MB, not 10 GB)."""
    frames = len(pos)
    pos = np.asarray(pos, dtype=np.float64)
    gt = np.zeros((frames, frames), dtype=bool)
    block = max(1, _GT_BLOCK_ELEMENTS // max(1, frames))
    for t0 in range(0, frames, block):
        t1 = min(frames, t0 + block)
        # Only r < t - exclusion can be a pair: the columns before t1 - 1 - exclusion (all of them when the
        # exclusion is negative, as an API caller may give).
        width = min(frames, max(0, t1 - 1 - exclusion_frames))
        if width == 0:
            continue
        rows = pos[t0:t1]
        dx = rows[:, None, 0] - pos[None, :width, 0]
        dy = rows[:, None, 1] - pos[None, :width, 1]
        dist = np.sqrt(dx * dx + dy * dy)  # as np.linalg.norm sums the squares: the same pairs at the radius
        before = np.arange(width)[None, :] < (np.arange(t0, t1) - exclusion_frames)[:, None]
        gt[t0:t1, :width] = before & (dist <= radius_m)
    return gt


def first_existing(path):
    """path, or its nearest ancestor that exists: where the folders to make would go."""
    path = pathlib.Path(path)
    return next((p for p in (path, *path.parents) if p.exists()), path)


def check_new_folder(out):
    """DatasetError unless out (a path) is a new or empty folder under a folder: a folder a writer fills whole,
    where frames another recording left would become frames of this one."""
    out = pathlib.Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise DatasetError(f"{out} exists and is not an empty folder: give a new one")
    above = first_existing(out.resolve().parent)  # the folders to make go under it
    if above.exists() and not above.is_dir():
        raise DatasetError(f"{out}: {above} is not a folder")


def dataset_name(root, meta):
    """A recording's name: its dataset.json's (meta, read_meta's dict), else its folder's."""
    return str(meta.get("name", pathlib.Path(root).name))


class Dataset:
    """A dataset folder: frame files, metadata, ground truth and positions (or None)."""

    def __init__(self, root, exclusion_frames=None, gt_radius_m=None):
        self.root = pathlib.Path(root)
        if not self.root.is_dir():
            raise DatasetError(f"dataset folder {self.root} " + ("is not a folder" if self.root.exists()
                                                                  else "does not exist"))
        self.files = image_files(self.root)
        self.meta = read_meta(self.root)
        self.name = dataset_name(self.root, self.meta)
        self.exclusion_frames = int(exclusion_frames if exclusion_frames is not None
                                    else self.meta.get("exclusion_frames", 0))
        self.gt_radius_m = float(gt_radius_m if gt_radius_m is not None else self.meta.get("gt_radius_m", 0.0))
        n = len(self.files)
        loops = self.root / "loops.csv"
        positions = self.root / "positions.csv"
        self.positions = read_positions(positions, n) if positions.exists() else None
        if loops.exists():
            self.gt = read_loops(loops, n)
        elif self.positions is not None:
            if self.gt_radius_m <= 0:
                raise DatasetError(f"{self.root}: positions.csv needs gt_radius_m (dataset.json or option)")
            self.gt = ground_truth_from_positions(self.positions, self.exclusion_frames, self.gt_radius_m)
        else:
            raise DatasetError(f"{self.root}: no ground truth (loops.csv or positions.csv)")

    def __len__(self):
        return len(self.files)

    def frames(self):
        """Yield RGB uint8 frames in order, read with OpenCV."""
        import cv2
        for path in self.files:
            if not path.is_file():  # a FIFO would block imread; a folder or a link to nothing holds no image
                raise DatasetError(f"{path}: not a regular file")
            bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if bgr is None:
                raise DatasetError(f"{path}: OpenCV cannot read this image")
            yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
