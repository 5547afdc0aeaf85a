"""Stage 8: pictures: tracks and explanations drawn on frames, timelines (the report,
``vxp.report``, puts them on one page).

Boxes carry their identity in a stable colour (from the id, not the drawing order);
interpolated boxes (confidence 0 in the result file: gap frames that no detection supports)
are drawn dashed; noise tracks of the explanation are drawn grey with "noise"; event labels
("occluded by 5", "exits left", "passes behind 2") stay up for a second around their frame.
Without video frames (the MOT15 folders here have none), boxes go on a blank canvas.
"""

from __future__ import annotations

import colorsys
import io
import logging
import os
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from vxp import vocabulary
from vxp.errors import VxpError
from vxp.files import write_bytes
from vxp.observations import Boxes

log = logging.getLogger("vxp")


def colour(i: int) -> tuple[int, int, int]:
    """A stable, well-spread BGR colour for an identity."""
    h = (i * 0.6180339887) % 1.0
    r, g, b = colorsys.hsv_to_rgb(h, 0.85, 0.95)
    return int(b * 255), int(g * 255), int(r * 255)


def _dashed(img, p1, p2, col, thick=2, dash=8):
    import cv2

    x1, y1 = p1
    x2, y2 = p2
    for (a, b) in (((x1, y1), (x2, y1)), ((x2, y1), (x2, y2)), ((x2, y2), (x1, y2)), ((x1, y2), (x1, y1))):
        n = max(int(np.hypot(b[0] - a[0], b[1] - a[1]) // dash), 1)
        for k in range(0, n, 2):
            s = (int(a[0] + (b[0] - a[0]) * k / n), int(a[1] + (b[1] - a[1]) * k / n))
            e = (int(a[0] + (b[0] - a[0]) * min(k + 1, n) / n), int(a[1] + (b[1] - a[1]) * min(k + 1, n) / n))
            cv2.line(img, s, e, col, thick)


def labels(expl: dict | None, fps: float) -> dict[int, list[tuple[int, str]]]:
    """Per frame, (object or track id, text) labels from the explanation's events."""
    if not expl:
        return {}
    obj_of = {t: o["id"] for o in expl.get("objects", []) for t in o["tracks"]}
    span = max(int(fps), 1)
    out: dict[int, list[tuple[int, str]]] = {}

    def put(t0, t1, who, text):
        for f in range(t0, t1 + 1):
            out.setdefault(f, []).append((who, text))

    vocab = vocabulary.from_dict(expl.get("vocabulary", {}))
    for r in expl.get("events", []):
        w = vocab.get(f"{r['type']}/{len(r) - 1}")
        if w is None or not w.label:
            continue
        who = vocabulary.subject(w, r, obj_of)
        span_of = vocabulary.frames(w, r)
        if who is None or span_of is None:
            continue
        t0, t1 = span_of
        if t0 == t1:  # an instant: up for a second around it
            t0, t1 = t0 - span // 2, t1 + span // 2
        text = vocabulary.fill(w.label, w, r, lambda t: str(obj_of.get(t, t)), str)
        put(t0, t1, who, text)
    return out


#: label text: OpenCV's plain font, its scale and stroke
FONT, SCALE, STROKE = 0, 0.45, 1  # 0: cv2.FONT_HERSHEY_SIMPLEX (cv2 is imported lazily)


class _Placer:
    """Places text blocks inside the frame without overlap: each block goes at the first of
    its preferred spots (under the box, over it, then further down or up, then beside) that
    is inside the image and clear of the blocks placed before; else where it overlaps least.
    OpenCV draws text but does not lay it out, so this does, in a few lines."""

    def __init__(self, width: int, height: int) -> None:
        self.w, self.h = width, height
        self.taken: list[tuple[int, int, int, int]] = []

    def _clash(self, r: tuple[int, int, int, int]) -> int:
        x1, y1, x2, y2 = r
        return sum(max(0, min(x2, a2) - max(x1, a1)) * max(0, min(y2, b2) - max(y1, b1))
                   for a1, b1, a2, b2 in self.taken)

    def place(self, bw: int, bh: int, box: tuple[int, int, int, int]) -> tuple[int, int]:
        x1, y1, x2, y2 = box
        spots = []
        for k in range(6):
            spots.append((x1, y2 + 2 + k * bh))  # under the box, then further down
            spots.append((x1, y1 - bh - 2 - k * bh))  # over it, then further up
        spots += [(x2 + 2, y1), (x1 - bw - 2, y1)]
        best, best_clash = None, None
        for sx, sy in spots:
            sx = min(max(sx, 0), max(self.w - bw, 0))  # kept inside the frame
            sy = min(max(sy, 0), max(self.h - bh, 0))
            r = (sx, sy, sx + bw, sy + bh)
            c = self._clash(r)
            if best_clash is None or c < best_clash:
                best, best_clash = r, c
            if c == 0:
                break
        assert best is not None
        self.taken.append(best)
        return best[0], best[1]


def _text_block(img: np.ndarray, lines: list[str], col, placer: _Placer,
                box: tuple[int, int, int, int]) -> None:
    import cv2

    sizes = [cv2.getTextSize(t, FONT, SCALE, STROKE)[0] for t in lines]
    lh = max(h for _, h in sizes) + 6
    bw, bh = max(w for w, _ in sizes) + 6, lh * len(lines)
    x, y = placer.place(bw, bh, box)
    sub = img[y:y + bh, x:x + bw]
    sub[:] = (sub * 0.35).astype(img.dtype)  # a dark backing: legible on any frame
    for k, t in enumerate(lines):
        cv2.putText(img, t, (x + 3, y + lh * (k + 1) - 4), FONT, SCALE, col, STROKE, cv2.LINE_AA)


def _key(img: np.ndarray, placer: _Placer, noise: bool) -> None:
    """The marks' key, bottom left: a box seen by the detector, one interpolated (dashed),
    and, where noise is drawn, a false detection (grey)."""
    import cv2

    rows = [("seen", False, (230, 230, 230)), ("interpolated", True, (230, 230, 230))]
    if noise:
        rows.append(("false detection (noise)", False, (150, 150, 150)))
    lh, h = 16, img.shape[0]
    bw = 20 + max(cv2.getTextSize(t, FONT, SCALE, STROKE)[0][0] for t, _, _ in rows) + 8
    y0 = h - lh * len(rows) - 4
    sub = img[max(y0, 0):h, 0:min(bw, img.shape[1])]
    sub[:] = (sub * 0.35).astype(img.dtype)
    for k, (text, dashed, col) in enumerate(rows):
        y = y0 + k * lh + 3
        if dashed:
            _dashed(img, (4, y), (16, y + 10), col, 1, 3)
        else:
            cv2.rectangle(img, (4, y), (16, y + 10), col, 1)
        cv2.putText(img, text, (20, y + 10), FONT, SCALE, col, STROKE, cv2.LINE_AA)
    placer.taken.append((0, y0, bw, h))


def draw(img: np.ndarray, boxes: Boxes, idx: np.ndarray, lab: list[tuple[int, str]],
         noise: dict[int, list] | None = None, frame: int = 0, title: str = "",
         key: bool = False) -> np.ndarray:
    """Draw boxes ``idx`` of ``boxes`` on ``img``: each in its identity's colour (dashed where
    interpolated), its id and its labels (``lab``: (id, text)) in one block placed inside
    the frame and clear of the other blocks; noise boxes grey; with ``key``, the marks' key."""
    import cv2

    placer = _Placer(img.shape[1], img.shape[0])
    if key:
        _key(img, placer, noise is not None)
    if title:
        cv2.putText(img, title, (8, 22), FONT, 0.6, (255, 255, 255), 2, cv2.LINE_AA)
        placer.taken.append((0, 0, 8 + 12 * len(title), 30))
    blocks = []
    for i in idx:
        x, y, w, h = boxes.box[i]
        oid = int(boxes.ids[i])
        col = colour(oid)
        p1, p2 = (int(x), int(y)), (int(x + w), int(y + h))
        if boxes.conf[i] == 0:
            _dashed(img, p1, p2, col)
        else:
            cv2.rectangle(img, p1, p2, col, 2)
        mine = list(dict.fromkeys(text for who, text in lab if who == oid))
        blocks.append(([f"{oid}" + (f": {mine[0]}" if mine else ""), *mine[1:]], col,
                       (*p1, *p2)))
    for tid, bs in (noise or {}).items():
        for f, x, y, w, h in bs:
            if f == frame:
                cv2.rectangle(img, (int(x), int(y)), (int(x + w), int(y + h)), (150, 150, 150), 1)
                blocks.append((["noise"], (150, 150, 150), (int(x), int(y), int(x + w), int(y + h))))
    for lines, col, box in blocks:
        _text_block(img, lines, col, placer, box)
    return img


def rows_by_frame(boxes: Boxes):
    """A function from a frame to the indices of ``boxes``' rows there (sorted once)."""
    order = np.argsort(boxes.frame, kind="stable")
    fr = boxes.frame[order]
    return lambda i: order[np.searchsorted(fr, i):np.searchsorted(fr, i, side="right")]


def frame_source(video: str | Path | None, size: tuple[int, int], n: int):
    if video is not None:
        from vxp.detection import frames

        yield from frames(video)
        return
    w, h = size
    for i in range(1, n + 1):
        yield i, np.full((h, w, 3), 40, np.uint8)


def render(tracks: Boxes, out: str | Path, size: tuple[int, int], n_frames: int,
           video: str | Path | None = None, expl: dict | None = None, fps: float = 25.0,
           before: Boxes | None = None, frames_only: list[int] | None = None,
           progress=None) -> Path:
    """Draw ``tracks`` (and, side by side, ``before``: the tracker's own) into a video whose
    format the suffix of ``out`` names (``VIDEO_CODECS``), or, with no suffix, a folder of
    PNGs. ``progress(frame, frames)`` after each frame drawn."""

    out = Path(out)
    noise_ids = {r["trk"] for r in (expl or {}).get("beliefs", []) if r["type"] == "noise"}
    noise = {t["id"]: t.get("boxes", []) for t in (expl or {}).get("tracks", []) if t["id"] in noise_ids}
    lab = labels(expl, fps)
    rows_at = rows_by_frame(tracks)
    before_at = rows_by_frame(before) if before is not None else None
    suffix = out.suffix.lower()
    if suffix and suffix not in VIDEO_CODECS:
        raise VxpError(f"cannot render to {suffix} (a video: {', '.join(VIDEO_CODECS)}; no suffix: "
                       "a folder of PNGs)", out)
    as_video = bool(suffix)
    wanted = set(frames_only) if frames_only else None

    def drawn():
        for i, img in frame_source(video, size, n_frames):
            if i > n_frames and video is None:
                break
            if wanted is not None and i not in wanted:
                continue
            pic = draw(img.copy(), tracks, rows_at(i), lab.get(i, []), noise if expl else None, i,
                       f"frame {i}" + (" - explained" if before is not None else ""), key=True)
            if before is not None and before_at is not None:
                left = draw(img.copy(), before, before_at(i), [], None, i, f"frame {i} - tracker",
                            key=True)
                pic = np.hstack([left, pic])
            if progress:
                progress(i, n_frames)
            yield i, pic

    if as_video:
        write_video(out, drawn(), fps, VIDEO_CODECS[suffix])
    else:
        write_pictures(out, drawn())
    return out


#: video suffixes vxp renders to, and OpenCV's codec for each: .webm (VP8) and, with PyAV,
#: .mp4 (H.264) play in every browser; OpenCV's own .mp4 codec (MPEG-4 part 2) plays in
#: players, not in browsers
VIDEO_CODECS = {".mp4": "mp4v", ".webm": "VP80", ".avi": "MJPG"}


def _h264_writer(path: Path, fps: float, size: tuple[int, int]):
    """A ``write(picture)`` / ``close()`` pair that encodes H.264 with PyAV (the ``video``
    extra), or None where PyAV is not installed."""
    try:
        import av
    except ImportError:
        return None
    from fractions import Fraction

    box = av.open(str(path), "w")
    stream = box.add_stream("libx264" if "libx264" in av.codecs_available else "h264",
                            rate=Fraction(fps).limit_denominator(1001))
    # yuv420p (what browsers decode) needs even sides: the last odd row or column is cut
    stream.width, stream.height = size[0] - size[0] % 2, size[1] - size[1] % 2
    stream.pix_fmt = "yuv420p"

    def write(pic: np.ndarray) -> None:
        frame = av.VideoFrame.from_ndarray(
            np.ascontiguousarray(pic[:stream.height, :stream.width]), format="bgr24")
        for packet in stream.encode(frame):
            box.mux(packet)

    def close() -> None:
        for packet in stream.encode():
            box.mux(packet)
        box.close()
    return write, close


@contextmanager
def _quiet_stderr():
    """OpenCV's FFmpeg backend prints a harmless note ("tag ... is not supported", then it
    uses the right tag) straight to the process's stderr, past its log level: silenced here
    at the file descriptor, for the one call that prints it."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):
        yield
        return
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
            yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _opencv_writer(path: Path, fps: float, size: tuple[int, int], codec: str, out: Path):
    import cv2

    from vxp.files import cannot_write

    with _quiet_stderr():
        writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*codec), fps, size)
    if not writer.isOpened():
        raise cannot_write(out, f"OpenCV cannot encode {out.suffix} video here")
    return writer.write, writer.release


def write_video(out: Path, pictures, fps: float, codec: str = "mp4v") -> Path:
    """Encode ``(frame, picture)`` pairs as a video through a temporary beside ``out`` (an
    .mp4 as H.264 with PyAV where it is installed, else with OpenCV's ``codec``), check that
    the file holds every frame (a full disk truncates it without an error), then rename it
    into place."""
    from vxp.files import _mode_bits, _prepare, _replace, _unlink, cannot_write, temp_path

    _prepare(out)
    tmp = temp_path(out, out.suffix)
    close = None
    n = 0
    try:
        for _, pic in pictures:
            if close is None:
                size = (pic.shape[1], pic.shape[0])
                pair = _h264_writer(tmp, fps, size) if out.suffix.lower() == ".mp4" else None
                if pair is None and out.suffix.lower() == ".mp4":
                    log.warning("%s: OpenCV's MPEG-4 part 2, which browsers do not play; "
                                "pip install 'vxp[video]' for H.264, or render to .webm", out)
                write, close = pair or _opencv_writer(tmp, fps, size, codec, out)
            write(pic)
            n += 1
        if close is None:
            raise VxpError("no frames to render", out)
        close()
        close = None
        got = _count_frames(tmp)
        if got != n:
            raise cannot_write(out, f"the video holds {got} of its {n} frames (is the disk full?)")
        _mode_bits(tmp)
    except BaseException:
        if close is not None:
            try:
                close()
            except Exception:  # the error that stopped the writing is the one to report
                pass
        _unlink(tmp)
        raise
    _replace(tmp, out)
    return out


def _count_frames(path: Path) -> int:
    import cv2

    cap = cv2.VideoCapture(str(path))
    n = 0
    try:
        while cap.isOpened():
            ok, _ = cap.read()
            if not ok:
                break
            n += 1
    finally:
        cap.release()
    return n


def write_pictures(out: Path, pictures) -> Path:
    """``(frame, picture)`` pairs as PNGs ``NNNNNN.png`` in the folder ``out``: written into
    a temporary folder beside it, each PNG encoded in memory and written whole (so a full
    disk is an error, not a broken file), then swapped for the old folder."""
    import shutil

    import cv2

    from vxp.files import _prepare, cannot_write, temp_path

    if out.exists() and not out.is_dir():
        raise cannot_write(out, "a file is in the way (a folder of PNGs is written there)")
    _prepare(out / "x.png")  # the parent and stale temporaries
    tmp = temp_path(out)
    tmp.unlink()
    try:
        tmp.mkdir()
        for i, pic in pictures:
            ok, buf = cv2.imencode(".png", pic)
            if not ok:
                raise cannot_write(out / f"{i:06d}.png", "OpenCV cannot encode the PNG")
            with open(tmp / f"{i:06d}.png", "wb") as fh:
                fh.write(buf.tobytes())
                fh.flush()
                os.fsync(fh.fileno())
        old = None
        if out.exists():
            old = temp_path(out)
            old.unlink()
            os.replace(out, old)
        os.replace(tmp, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise cannot_write(out, e) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def timeline(expl: dict, out: str | Path) -> Path:
    """The timeline (:func:`timeline_bytes`) written to ``out``, in the format its suffix names
    (.png, .svg or .pdf)."""
    out = Path(out)
    fmt = out.suffix.lower().lstrip(".") or "png"
    if fmt not in ("png", "svg", "pdf"):
        raise VxpError(f"cannot write a timeline as .{fmt} (use .png, .svg or .pdf)", out)
    write_bytes(out, timeline_bytes(expl, fmt))  # made in memory: a failed write leaves no file
    return out


#: timeline colours: track, unseen by cause, complex events
TRACK, UNSEEN = "#4c72b0", "#999999"
GAP_CAUSE = {"missing_det": ("#c44e52", "missed by the detector"), "occlude": ("#dd8452", "occluded")}
MARKS = {"enters": ">", "exits": "|", "appears": "o", "vanishes": "x"}
SPANS = {"passing_behind": "#8172b2", "moving_together": "#55a868"}
PALETTE = ["#937860", "#da8bc3", "#8c8c8c", "#ccb974", "#64b5cd"]


def _gap_cause(kind: str) -> tuple[str, str] | None:
    return GAP_CAUSE.get(kind) or (GAP_CAUSE["occlude"] if kind.startswith("occlude") else None)


class _Timeline:
    """The timeline's layers, drawn on one matplotlib axis; each mark used gets one legend
    entry, in order of first use."""

    def __init__(self, expl: dict, ax) -> None:
        self.ax, self.expl = ax, expl
        self.tracks = {t["id"]: t for t in expl.get("tracks", [])}
        self.objects = expl.get("objects", [])
        self.row = {o["id"]: k for k, o in enumerate(self.objects)}
        self.obj_of = {t: o["id"] for o in self.objects for t in o["tracks"]}
        self.vocab = vocabulary.from_dict(expl.get("vocabulary", {}))
        self.legend: dict[str, object] = {}

    def _bar(self, y: int, a: int, b: int, colour: str, label: str) -> None:
        from matplotlib.patches import Patch

        if b >= a:
            self.ax.barh(y, b - a + 1, left=a, height=0.6, color=colour)
            self.legend.setdefault(label, Patch(color=colour, label=label))

    def _placed(self):
        """(record, row, (first, last)) of every event on an object's row."""
        for r in self.expl.get("events", []):
            w = self.vocab.get(f"{r['type']}/{len(r) - 1}")
            if w is None:
                continue
            who, span = vocabulary.subject(w, r, self.obj_of), vocabulary.frames(w, r)
            if who in self.row and span is not None:
                yield r, self.row[who], span

    def tracks_and_gaps(self) -> None:
        """Tracks as bars; the frames between them coloured by the gap's abduced cause, grey
        where none is."""
        causes: dict[int, list[tuple[int, int, str, str]]] = {}
        for r, y, (t1, t2) in self._placed():
            if (c := _gap_cause(r["type"])) is not None:
                causes.setdefault(y, []).append((t1 + 1, t2 - 1, *c))
        for o in self.objects:
            y = self.row[o["id"]]
            spans = sorted((self.tracks[t]["start"], self.tracks[t]["end"]) if t in self.tracks
                           else (o["start"], o["end"]) for t in o["tracks"])
            for a, b in spans:
                self._bar(y, a, b, TRACK, "track")
            reach = spans[0][1]
            for a, b in spans[1:]:
                if a - 1 > reach:
                    free = np.ones(a - 1 - reach, bool)
                    for c1, c2, _, _ in causes.get(y, []):
                        free[max(c1 - reach - 1, 0):max(c2 - reach, 0)] = False
                    edges = np.flatnonzero(np.diff(np.r_[0, free.astype(int), 0]))
                    for i, j in zip(edges[::2], edges[1::2]):
                        self._bar(y, reach + 1 + i, reach + j, UNSEEN, "unseen, no cause abduced")
                reach = max(reach, b)
        for y, spans_ in causes.items():
            for c1, c2, colour, label in spans_:
                self._bar(y, c1, c2, colour, label)

    def events(self) -> None:
        """Starts and ends as marks, complex events as lines over the row; any other event
        a module declares (vxp.vocabulary) as a star at its frame or a line over its frames,
        one colour a type."""
        from matplotlib.lines import Line2D

        extra: dict[str, str] = {}
        for r, y, (t1, t2) in self._placed():
            k = r["type"]
            if k in MARKS:
                self.ax.plot(t1, y, MARKS[k], color="black", ms=6)
                self.legend.setdefault(k, Line2D([], [], ls="", marker=MARKS[k], color="black", label=k))
            elif k in SPANS:
                self.ax.plot([t1, t2], [y + 0.35] * 2, lw=3, color=SPANS[k])
                self.legend.setdefault(k, Line2D([], [], color=SPANS[k], lw=3, label=k.replace("_", " ")))
            elif _gap_cause(k) is None:
                c = extra.setdefault(k, PALETTE[len(extra) % len(PALETTE)])
                one = t1 == t2
                if one:
                    self.ax.plot(t1, y, "*", color=c, ms=9)
                else:
                    self.ax.plot([t1, t2], [y - 0.35] * 2, lw=3, color=c)
                self.legend.setdefault(k, Line2D([], [], color=c, lw=0 if one else 3,
                                                 marker="*" if one else "", label=k))


def timeline_bytes(expl: dict, fmt: str = "png") -> bytes:
    """One row per object: its tracks as bars, gaps coloured by cause, events as marks."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.fonttype"] = "none"  # an SVG's text stays text (searchable, selectable)
    objects = expl.get("objects", [])
    fig, ax = plt.subplots(figsize=(11, max(2.0, 0.32 * len(objects) + 1.2)))
    t = _Timeline(expl, ax)
    t.tracks_and_gaps()
    t.events()
    ax.set_yticks(range(len(objects)), [f"object {o['id']}" for o in objects], fontsize=7)
    ax.set_xlabel("frame")
    if t.legend:
        ax.legend(handles=list(t.legend.values()), fontsize=7, loc="upper left",
                  bbox_to_anchor=(1.0, 1.0))
    ax.set_title(f"{expl.get('sequence', '')}: {len(objects)} objects", fontsize=9)
    ax.invert_yaxis()
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=110)
    plt.close(fig)
    return buf.getvalue()
