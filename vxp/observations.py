"""Stage 1: visuo-spatial observations (VO) in the MOTChallenge layout.

Reads a sequence folder (``seqinfo.ini``, ``det/det.txt``, ``gt/gt.txt``) and writes tracking
results. Formats (1-based frames, boxes as left, top, width, height in pixels):

* detections: ``frame,id,left,top,width,height,conf[,x,y,z]`` (7 or 10 columns). Column 8
  carries the object class (``1`` person, ``2`` face, see ``CLASS_IDS``) when every row of
  the file holds a positive integer there; MOT15 files hold ``-1`` or world coordinates there,
  and then every box is of the domain's main class.
* ground truth: MOT15 ``frame,id,left,top,w,h,consider,x,y,z`` (10 columns) or MOT16/17
  ``frame,id,left,top,w,h,consider,class,visibility`` (9 columns).
* results: ``frame,id,left,top,w,h,conf,-1,-1,-1``.

Every problem is a :class:`~vxp.errors.VxpError` naming the file and the line.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vxp.errors import VxpError, warn
from vxp.files import atomic_write

#: Class ids used in the class column; domains name the classes they use.
CLASS_IDS = {"person": 1, "face": 2}

#: The largest values vxp accepts. The encodings' integers are clingo's 32-bit ones, which
#: wrap silently beyond 2^31 - 1, and they compute with frames and pixels (sums, differences,
#: per-cent products); these bounds keep every such term well inside.
MAX_FRAME = 10**9  #: frame numbers and seqLength
MAX_PIXELS = 10**6  #: image sizes, box sizes, and how far a box may lie outside the image
MAX_CONF = 10**6  #: |confidence|: no detector's score comes near; beyond is corrupt data
MAX_FPS = 1000.0

SEQINFO_REQUIRED = ("imWidth", "imHeight", "seqLength")
SEQINFO_INT = ("imWidth", "imHeight", "seqLength")
SEQINFO_FLOAT = ("frameRate",)


@dataclass
class SeqInfo:
    """What ``seqinfo.ini`` says about a sequence (or what was inferred without one)."""

    name: str
    width: int
    height: int
    length: int
    fps: float = 25.0
    inferred: bool = False


@dataclass
class Boxes:
    """Rows of a MOTChallenge file as column arrays, sorted by (frame, id).

    ``line`` keeps each row's line number in its file, so that every detection can be
    accounted for downstream.
    """

    frame: np.ndarray  # int64 (N,)
    ids: np.ndarray  # int64 (N,), -1 for detections
    box: np.ndarray  # float64 (N, 4): left, top, width, height
    conf: np.ndarray  # float64 (N,)
    cls: np.ndarray  # int64 (N,)
    line: np.ndarray  # int64 (N,)
    path: str | None = None
    extra: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.frame.shape[0])

    @classmethod
    def empty(cls, path: str | None = None) -> "Boxes":
        z = np.zeros(0, dtype=np.int64)
        return cls(z, z.copy(), np.zeros((0, 4)), np.zeros(0), z.copy(), z.copy(), path)

    def subset(self, mask: np.ndarray) -> "Boxes":
        extra = {k: v[mask] for k, v in self.extra.items()}
        return Boxes(self.frame[mask], self.ids[mask], self.box[mask], self.conf[mask],
                     self.cls[mask], self.line[mask], self.path, extra)


@dataclass
class Sequence:
    """One video's observations: its info, detections and (when present) ground truth."""

    path: Path | None
    info: SeqInfo
    dets: Boxes
    gt: Boxes | None = None
    det_path: Path | None = None

    @property
    def name(self) -> str:
        return self.info.name


# --------------------------------------------------------------------------- parsing

def _read_lines(path: Path, comments: bool = False):
    """Yield (line number, text) for non-blank lines; undecodable bytes are an error. With
    ``comments``, lines starting with ``#`` are skipped (with one warning naming the first)."""
    try:
        fh = open(path, "rb")
    except FileNotFoundError:
        raise VxpError("file not found", path) from None
    except IsADirectoryError:
        raise VxpError("is a directory, expected a text file", path) from None
    except OSError as e:
        raise VxpError(f"cannot read: {e.strerror}", path) from None
    skipped, first = 0, 0
    with fh:
        for n, raw in enumerate(fh, 1):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as e:
                raise VxpError(f"undecodable bytes (not UTF-8 text) at byte {e.start} "
                               "of the line", path, n) from None
            text = text.strip().lstrip("\ufeff")
            if comments and text.startswith("#"):
                if not skipped:
                    first = n
                skipped += 1
                continue
            if text:
                yield n, text
    if skipped:
        warn(f"{skipped} comment line(s) starting with '#' skipped", path, first)


_SPLIT = re.compile(r"\s*,\s*|\s+")


CHUNK = 65536  # lines parsed at once: memory stays bounded by the arrays being built


def _parse_slow(path: Path, texts: list[str], numbers: list[int], allowed, what, ncols):
    """Parse lines one by one, naming the first bad one (the fast path's fallback)."""
    rows = []
    for n, text in zip(numbers, texts):
        parts = _SPLIT.split(text.strip(","))
        if len(parts) not in allowed:
            exp = " or ".join(str(a) for a in allowed)
            raise VxpError(f"{len(parts)} columns, expected {exp} ({what})", path, n)
        if ncols is None:
            ncols = len(parts)
        elif len(parts) != ncols:
            raise VxpError(f"{len(parts)} columns, expected {ncols} like the lines before", path, n)
        vals = []
        for col, p in enumerate(parts, 1):
            try:
                v = float(p)
            except ValueError:
                raise VxpError(f"column {col}: {p!r} is not a number", path, n) from None
            if not math.isfinite(v):
                raise VxpError(f"column {col}: {p!r} is not a finite number", path, n)
            vals.append(v)
        rows.append(vals)
    return np.asarray(rows, dtype=np.float64).reshape(len(rows), ncols), ncols


def _parse_chunk(path: Path, texts: list[str], numbers: list[int], allowed, what, ncols):
    # numpy's C parser for the common case; anything odd goes through the slow path, which
    # finds and names the offending line
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            a = np.loadtxt(texts, delimiter=",", dtype=np.float64, ndmin=2, comments=None)
        if (a.shape[1] in allowed and (ncols is None or a.shape[1] == ncols)
                and np.isfinite(a).all()):
            return a, a.shape[1]
    except (ValueError, UserWarning):
        pass
    return _parse_slow(path, texts, numbers, allowed, what, ncols)


def _parse_table(path: Path, allowed: tuple[int, ...], what: str):
    """Parse a comma-separated numeric table into a float array and line numbers.

    The file is read as a stream, a chunk of lines at a time."""
    chunks: list[np.ndarray] = []
    lines: list[np.ndarray] = []
    ncols = None
    texts: list[str] = []
    numbers: list[int] = []
    for n, text in _read_lines(path, comments=True):
        texts.append(text)
        numbers.append(n)
        if len(texts) >= CHUNK:
            a, ncols = _parse_chunk(path, texts, numbers, allowed, what, ncols)
            chunks.append(a)
            lines.append(np.asarray(numbers, dtype=np.int64))
            texts, numbers = [], []
    if texts:
        a, ncols = _parse_chunk(path, texts, numbers, allowed, what, ncols)
        chunks.append(a)
        lines.append(np.asarray(numbers, dtype=np.int64))
    if not chunks:
        return np.zeros((0, allowed[0])), np.zeros(0, dtype=np.int64)
    return np.concatenate(chunks), np.concatenate(lines)


def _check_rows(path: Path, a: np.ndarray, lines: np.ndarray) -> None:
    frames = a[:, 0]
    bad = (frames < 1) | (frames != np.floor(frames))
    if bad.any():
        i = int(np.argmax(bad))
        raise VxpError(f"column 1: frame {a[i, 0]:g} is not a positive integer", path, int(lines[i]))
    bad = frames > MAX_FRAME
    if bad.any():
        i = int(np.argmax(bad))
        raise VxpError(f"column 1: frame {a[i, 0]:g} is beyond the largest frame vxp takes "
                       f"({MAX_FRAME:g}: clingo's integers are 32-bit)", path, int(lines[i]))
    for col, what in ((2, "left"), (3, "top"), (4, "width"), (5, "height")):
        bad = np.abs(a[:, col]) > MAX_PIXELS
        if bad.any():
            i = int(np.argmax(bad))
            raise VxpError(f"column {col + 1}: box {what} {a[i, col]:g} is beyond "
                           f"{MAX_PIXELS:g} pixels", path, int(lines[i]))
    bad = np.abs(a[:, 6]) > MAX_CONF
    if bad.any():
        i = int(np.argmax(bad))
        raise VxpError(f"column 7: confidence {a[i, 6]:g} is beyond +-{MAX_CONF:g}, no "
                       "detector's score", path, int(lines[i]))
    bad = (a[:, 4] <= 0) | (a[:, 5] <= 0)
    if bad.any():
        i = int(np.argmax(bad))
        raise VxpError(f"box width {a[i, 4]:g} and height {a[i, 5]:g}: both must be > 0",
                       path, int(lines[i]))
    ids = a[:, 1]
    bad = ids != np.floor(ids)
    if bad.any():
        i = int(np.argmax(bad))
        raise VxpError(f"column 2: id {a[i, 1]:g} is not an integer", path, int(lines[i]))


def _to_boxes(path: Path, a: np.ndarray, lines: np.ndarray, cls: np.ndarray,
              extra: dict | None = None) -> Boxes:
    _check_rows(path, a, lines)
    frame = a[:, 0].astype(np.int64)
    ids = a[:, 1].astype(np.int64)
    if len(frame) > 1 and np.any(np.diff(frame) < 0):
        i = int(np.argmax(np.diff(frame) < 0)) + 1
        warn(f"frames out of order (frame {frame[i]} after {frame[i - 1]}); sorted", path, int(lines[i]))
    order = np.lexsort((ids, frame))
    if np.array_equal(order, np.arange(len(order))):  # already sorted: no copies
        b = Boxes(frame, ids, np.ascontiguousarray(a[:, 2:6]), a[:, 6].copy(), cls.astype(np.int64),
                  lines, str(path), dict(extra or {}))
    else:
        b = Boxes(frame[order], ids[order], a[order, 2:6], a[order, 6], cls[order].astype(np.int64),
                  lines[order], str(path), {k: v[order] for k, v in (extra or {}).items()})
    if len(b) > 1:
        # duplicated rows, compared column by column (no big temporary key table)
        same = (b.frame[1:] == b.frame[:-1]) & (b.ids[1:] == b.ids[:-1]) & (b.conf[1:] == b.conf[:-1])
        for c in range(4):
            same &= b.box[1:, c] == b.box[:-1, c]
        if same.any():
            i = int(np.argmax(same)) + 1
            warn(f"{int(same.sum())} duplicated row(s), first a copy of line {b.line[i - 1]}; kept",
                 path, int(b.line[i]))
    return b


def read_detections(path: str | Path, default_class: int = CLASS_IDS["person"]) -> Boxes:
    """Read a detection (or result) file with 7, 9 or 10 columns."""
    path = Path(path)
    a, lines = _parse_table(path, (7, 9, 10), "frame,id,left,top,width,height,conf[,x,y,z]")
    cls = np.full(len(a), default_class, dtype=np.int64)
    if len(a) and a.shape[1] >= 8:
        c = a[:, 7]
        if np.all((c >= 1) & (c == np.floor(c))):
            cls = c.astype(np.int64)
    return _to_boxes(path, a, lines, cls)


def read_tracks(path: str | Path, default_class: int = CLASS_IDS["person"]) -> Boxes:
    """Read another tracker's output (a MOTChallenge results file: frame, id, left, top,
    width, height, conf[, ...]): every box has its object's id (>= 0), an object one box a
    frame."""
    path = Path(path)
    b = read_detections(path, default_class)
    if (b.ids < 0).any():
        i = int(np.argmax(b.ids < 0))
        raise VxpError(f"column 2: id {b.ids[i]}: a tracker's output names each box's object "
                       "(ids >= 0)", path, int(b.line[i]))
    order = np.lexsort((b.frame, b.ids))
    same = (np.diff(b.ids[order]) == 0) & (np.diff(b.frame[order]) == 0)
    if same.any():
        k = int(np.argmax(same))
        first, second = sorted((int(b.line[order[k]]), int(b.line[order[k + 1]])))
        raise VxpError(f"object {b.ids[order[k]]} has a second box in frame {b.frame[order[k]]} "
                       f"(the first on line {first})", path, second)
    return b


def read_groundtruth(path: str | Path) -> Boxes:
    """Read MOT15 (10-column) or MOT16/17 (9-column) ground truth.

    ``extra['consider']`` holds column 7 and ``extra['visibility']`` column 9 (1 for MOT15);
    ``extra['mot15']`` tells which form the file had.
    """
    path = Path(path)
    a, lines = _parse_table(path, (9, 10), "MOT15 frame,id,l,t,w,h,consider,x,y,z or "
                                           "MOT16/17 frame,id,l,t,w,h,consider,class,visibility")
    mot15 = a.shape[1] == 10
    if mot15:
        cls = np.ones(len(a), dtype=np.int64)
        vis = np.ones(len(a))
    else:
        c = a[:, 7]
        bad = (c != np.floor(c)) | (c < 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise VxpError(f"column 8: class {c[i]:g} is not a non-negative integer", path, int(lines[i]))
        cls = c.astype(np.int64)
        vis = a[:, 8]
    b = _to_boxes(path, a, lines, cls, {"consider": a[:, 6].copy(), "visibility": vis})
    b.extra["mot15"] = np.full(len(b), mot15)
    return b


def _ini_fields(path: Path) -> dict[str, tuple[str, int]]:
    """The [Sequence] section's key -> (value, line). configparser would do it but cannot
    say on which line a value stood, which every error here names."""
    fields: dict[str, tuple[str, int]] = {}
    section = None
    for n, text in _read_lines(path):
        if text.startswith((";", "#")):
            continue
        if text.startswith("["):
            if not text.endswith("]"):
                raise VxpError(f"malformed section header {text!r}", path, n)
            section = text[1:-1].strip()
            continue
        if "=" not in text:
            raise VxpError(f"expected 'key=value', got {text!r}", path, n)
        if section is None:
            raise VxpError("key before the [Sequence] section header", path, n)
        key, value = (s.strip() for s in text.split("=", 1))
        if section == "Sequence":
            fields[key] = (value, n)
    if section is None and not fields:
        raise VxpError("no [Sequence] section", path)
    return fields


def _ini_number(path: Path, key: str, value: str, n: int) -> float:
    try:
        v = float(value)
    except ValueError:
        raise VxpError(f"{key}={value!r} is not a number", path, n) from None
    if not math.isfinite(v) or v <= 0 or (key in SEQINFO_INT and v != int(v)):
        kind = "positive integer" if key in SEQINFO_INT else "positive number"
        raise VxpError(f"{key}={value!r} is not a {kind}", path, n)
    top = {"seqLength": MAX_FRAME, "frameRate": MAX_FPS}.get(key, MAX_PIXELS)
    if v > top:
        raise VxpError(f"{key}={value} is beyond the largest vxp takes ({top:g})", path, n)
    return v


def read_seqinfo(path: str | Path) -> SeqInfo:
    """Read ``seqinfo.ini``; a missing or malformed required field is an error with its line."""
    path = Path(path)
    fields = _ini_fields(path)
    for key in SEQINFO_REQUIRED:
        if key not in fields:
            raise VxpError(f"missing field {key} in [Sequence]", path)
    vals = {key: _ini_number(path, key, *fields[key]) for key in SEQINFO_INT + SEQINFO_FLOAT
            if key in fields}
    name = fields.get("name", (path.parent.name, 0))[0] or path.parent.name
    return SeqInfo(name=name, width=int(vals["imWidth"]), height=int(vals["imHeight"]),
                   length=int(vals["seqLength"]), fps=float(vals.get("frameRate", 25.0)))


def infer_seqinfo(name: str, boxes: Boxes, where: Path) -> SeqInfo:
    """Image size and length from the boxes, for sequences without ``seqinfo.ini``."""
    if len(boxes):
        right = boxes.box[:, 0] + boxes.box[:, 2]
        bottom = boxes.box[:, 1] + boxes.box[:, 3]
        w, h, n = int(math.ceil(right.max())), int(math.ceil(bottom.max())), int(boxes.frame.max())
    else:
        w, h, n = 1920, 1080, 0
    warn(f"no seqinfo.ini; assuming image size {w}x{h} and {n} frames from the boxes", where)
    return SeqInfo(name=name, width=max(w, 1), height=max(h, 1), length=n, inferred=True)


def read_sequence(seq_dir: str | Path, det: str = "det/det.txt", with_gt: bool = True) -> Sequence:
    """Read a MOTChallenge sequence folder; ``det`` is relative to it."""
    seq_dir = Path(seq_dir)
    if not seq_dir.is_dir():
        raise VxpError("not a sequence folder (expected seqinfo.ini and det/det.txt inside)", seq_dir)
    det_path = seq_dir / det
    dets = read_detections(det_path)
    gt = None
    gt_path = seq_dir / "gt" / "gt.txt"
    if with_gt and gt_path.exists():
        gt = read_groundtruth(gt_path)
    ini = seq_dir / "seqinfo.ini"
    if ini.exists():
        info = read_seqinfo(ini)
    else:
        info = infer_seqinfo(seq_dir.resolve().name, dets, ini)
    if len(dets) and dets.frame.max() > info.length:
        if not info.inferred:
            warn(f"detections reach frame {dets.frame.max()}, beyond seqLength={info.length}; "
                 "extending the sequence", det_path)
        info.length = int(dets.frame.max())
    return Sequence(path=seq_dir, info=info, dets=dets, gt=gt, det_path=det_path)


def format_results(boxes: Boxes) -> str:
    """Tracks in the MOTChallenge result format (rows by frame, then id)."""
    order = np.lexsort((boxes.ids, boxes.frame))
    return "".join(f"{boxes.frame[i]},{boxes.ids[i]},{boxes.box[i, 0]:.2f},{boxes.box[i, 1]:.2f},"
                   f"{boxes.box[i, 2]:.2f},{boxes.box[i, 3]:.2f},{boxes.conf[i]:.4g},-1,-1,-1\n"
                   for i in order)


def write_results(path: str | Path, boxes: Boxes) -> None:
    """Write tracks in the MOTChallenge result format, atomically."""
    with atomic_write(path) as fh:
        fh.write(format_results(boxes))
