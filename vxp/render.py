"""Stage 8: pictures: tracks and explanations drawn on frames, timelines, an HTML report.

Boxes carry their identity in a stable colour (from the id, not the drawing order);
interpolated boxes (confidence 0 in the result file: gap frames that no detection supports)
are drawn dashed; noise tracks of the explanation are drawn grey with "noise"; event labels
("occluded by 5", "exits left", "passes behind 2") stay up for a second around their frame.
Without video frames (the MOT15 folders here have none), boxes go on a blank canvas.
"""

from __future__ import annotations

import base64
import colorsys
import html
import io
import json
import os
from pathlib import Path

import numpy as np

from vxp import vocabulary
from vxp.errors import VxpError
from vxp.files import atomic_write, write_bytes
from vxp.observations import Boxes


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


def draw(img: np.ndarray, boxes: Boxes, idx: np.ndarray, lab: list[tuple[int, str]],
         noise: dict[int, list] | None = None, frame: int = 0, title: str = "") -> np.ndarray:
    import cv2

    for i in idx:
        x, y, w, h = boxes.box[i]
        oid = int(boxes.ids[i])
        col = colour(oid)
        p1, p2 = (int(x), int(y)), (int(x + w), int(y + h))
        if boxes.conf[i] == 0:
            _dashed(img, p1, p2, col)
        else:
            cv2.rectangle(img, p1, p2, col, 2)
        cv2.putText(img, str(oid), (p1[0] + 2, p1[1] + 16), cv2.FONT_HERSHEY_SIMPLEX, 0.55, col, 2)
        mine = list(dict.fromkeys(text for who, text in lab if who == oid))
        for k, text in enumerate(mine):  # stacked under the box
            cv2.putText(img, text, (p1[0], p2[1] + 16 + 16 * k), cv2.FONT_HERSHEY_SIMPLEX, 0.5, col, 2)
    for tid, bs in (noise or {}).items():
        for f, x, y, w, h in bs:
            if f == frame:
                cv2.rectangle(img, (int(x), int(y)), (int(x + w), int(y + h)), (150, 150, 150), 1)
                cv2.putText(img, "noise", (int(x), int(y) - 3), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                            (150, 150, 150), 1)
    if title:
        cv2.putText(img, title, (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (255, 255, 255), 2)
    return img


def _frame_source(video: str | Path | None, size: tuple[int, int], n: int):
    if video is not None:
        from vxp.detection import frames

        yield from frames(video)
        return
    w, h = size
    for i in range(1, n + 1):
        yield i, np.full((h, w, 3), 40, np.uint8)


def render(tracks: Boxes, out: str | Path, size: tuple[int, int], n_frames: int,
           video: str | Path | None = None, expl: dict | None = None, fps: float = 25.0,
           before: Boxes | None = None, frames_only: list[int] | None = None) -> Path:
    """Draw ``tracks`` (and, side by side, ``before``: the tracker's own) into an MP4 or a
    folder of PNGs (when ``out`` does not end in .mp4)."""

    out = Path(out)
    noise_ids = {r["trk"] for r in (expl or {}).get("beliefs", []) if r["type"] == "noise"}
    noise = {t["id"]: t.get("boxes", []) for t in (expl or {}).get("tracks", []) if t["id"] in noise_ids}
    lab = labels(expl, fps)
    order = np.argsort(tracks.frame, kind="stable")
    fr = tracks.frame[order]
    b_order = np.argsort(before.frame, kind="stable") if before is not None else None
    suffix = out.suffix.lower()
    if suffix and suffix not in VIDEO_CODECS:
        raise VxpError(f"cannot render to {suffix} (a video: {', '.join(VIDEO_CODECS)}; no suffix: "
                       "a folder of PNGs)", out)
    as_video = bool(suffix)
    wanted = set(frames_only) if frames_only else None

    def drawn():
        for i, img in _frame_source(video, size, n_frames):
            if i > n_frames and video is None:
                break
            if wanted is not None and i not in wanted:
                continue
            a, z = np.searchsorted(fr, i), np.searchsorted(fr, i, side="right")
            pic = draw(img.copy(), tracks, order[a:z], lab.get(i, []), noise, i,
                       f"frame {i}" + (" - explained" if before is not None else ""))
            if before is not None:
                bf = before.frame[b_order]
                a2, z2 = np.searchsorted(bf, i), np.searchsorted(bf, i, side="right")
                left = draw(img.copy(), before, b_order[a2:z2], [], None, i, f"frame {i} - tracker")
                pic = np.hstack([left, pic])
            yield i, pic

    if as_video:
        write_video(out, drawn(), fps, VIDEO_CODECS[suffix])
    else:
        write_pictures(out, drawn())
    return out


#: video suffixes vxp renders to, and OpenCV's codec for each
VIDEO_CODECS = {".mp4": "mp4v", ".avi": "MJPG"}


def write_video(out: Path, pictures, fps: float, codec: str = "mp4v") -> Path:
    """Encode ``(frame, picture)`` pairs as an MP4 through a temporary beside ``out``, check
    that the file holds every frame (a full disk truncates it without an error from OpenCV),
    then rename it into place."""
    import cv2

    from vxp.files import _prepare, _replace, _unlink, cannot_write, temp_path

    _prepare(out)
    tmp = temp_path(out, out.suffix)
    writer, n = None, 0
    try:
        for _, pic in pictures:
            if writer is None:
                writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter.fourcc(*codec), fps,
                                         (pic.shape[1], pic.shape[0]))
                if not writer.isOpened():
                    raise cannot_write(out, f"OpenCV cannot encode {out.suffix} video here")
            writer.write(pic)
            n += 1
        if writer is None:
            raise VxpError("no frames to render", out)
        writer.release()
        writer = None
        got = _count_frames(tmp)
        if got != n:
            raise cannot_write(out, f"the video holds {got} of its {n} frames (is the disk full?)")
    except BaseException:
        if writer is not None:
            writer.release()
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
    """One row per object: its tracks as bars, gaps coloured by cause, events as marks."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.fonttype"] = "none"  # an SVG's text stays text (searchable, selectable)
    tracks = {t["id"]: t for t in expl.get("tracks", [])}
    objects = expl.get("objects", [])
    cause = {}
    for r in expl.get("events", []):
        if r["type"] in ("occludes", "missing_det"):
            cause[(r["trk1"], r["trk2"])] = r["type"]
    fig, ax = plt.subplots(figsize=(11, max(2.0, 0.32 * len(objects) + 1.2)))
    row = {o["id"]: k for k, o in enumerate(objects)}
    for o in objects:
        y = row[o["id"]]
        ts = o["tracks"]
        for t in ts:
            tr = tracks.get(t, {"start": o["start"], "end": o["end"]})
            ax.barh(y, tr["end"] - tr["start"] + 1, left=tr["start"], height=0.6, color="#4c72b0")
        for a, b in zip(ts, ts[1:]):
            ta, tb = tracks.get(a), tracks.get(b)
            if ta and tb:
                c = {"occludes": "#dd8452", "missing_det": "#c44e52"}.get(cause.get((a, b), ""), "#999999")
                ax.barh(y, tb["start"] - ta["end"] - 1, left=ta["end"] + 1, height=0.6, color=c)
    marks = {"enters": ">", "exits": "|", "appears": "o", "vanishes": "x"}
    obj_of = {t: o["id"] for o in objects for t in o["tracks"]}
    for r in expl.get("events", []):
        if r["type"] in marks and obj_of.get(r["trk"]) in row:
            ax.plot(r["t"], row[obj_of[r["trk"]]], marks[r["type"]], color="black", ms=6)
        if r["type"] in ("passing_behind", "moving_together") and r["o1"] in row:
            ax.plot([r["t1"], r["t2"]], [row[r["o1"]] + 0.35] * 2, lw=3,
                    color="#55a868" if r["type"] == "moving_together" else "#8172b2")
    # any other event a module declares (vxp.vocabulary): a star at its frame, or a line over
    # its frames, on the row of the object it is about, one colour a type
    vocab = vocabulary.from_dict(expl.get("vocabulary", {}))
    drawn = {"enters", "exits", "appears", "vanishes", "passing_behind", "moving_together",
             "occludes", "missing_det", "occluded_in_turn", "occluded_crossed"}
    palette = ["#937860", "#da8bc3", "#8c8c8c", "#ccb974", "#64b5cd"]
    extra: dict[str, str] = {}
    for r in expl.get("events", []):
        w = vocab.get(f"{r['type']}/{len(r) - 1}")
        if r["type"] in drawn or w is None:
            continue
        who, span_of = vocabulary.subject(w, r, obj_of), vocabulary.frames(w, r)
        if who not in row or span_of is None:
            continue
        c = extra.setdefault(r["type"], palette[len(extra) % len(palette)])
        if span_of[0] == span_of[1]:
            ax.plot(span_of[0], row[who], "*", color=c, ms=9)
        else:
            ax.plot(list(span_of), [row[who] - 0.35] * 2, lw=3, color=c)
    ax.set_yticks(range(len(objects)), [f"object {o['id']}" for o in objects], fontsize=7)
    ax.set_xlabel("frame")
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color="#4c72b0", label="track"), Patch(color="#dd8452", label="occluded"),
                       Patch(color="#999999", label="gap, no cause shown"),
                       *[Line2D([], [], color=c, lw=3, marker="*", label=k) for k, c in extra.items()],
                       Patch(color="#c44e52", label="missed detection"),
                       Patch(color="#8172b2", label="passes behind"), Patch(color="#55a868", label="moves together"),
                       *[Line2D([], [], ls="", marker=m, color="black", label=k) for k, m in marks.items()]],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(f"{expl.get('sequence', '')}: {len(objects)} objects", fontsize=9)
    ax.invert_yaxis()
    fig.tight_layout()
    out = Path(out)
    fmt = out.suffix.lower().lstrip(".") or "png"
    if fmt not in ("png", "svg", "pdf"):
        plt.close(fig)
        raise VxpError(f"cannot write a timeline as .{fmt} (use .png, .svg or .pdf)", out)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=110)  # in memory first: a failed write leaves no file
    plt.close(fig)
    write_bytes(out, buf.getvalue())
    return out


def _png_b64(img: np.ndarray) -> str:
    import cv2

    ok, buf = cv2.imencode(".png", img)
    return base64.b64encode(buf.tobytes()).decode()


def report(expl: dict, tracks: Boxes, out: str | Path, size: tuple[int, int], n_frames: int,
           video: str | Path | None = None, scores: dict | None = None, fps: float = 25.0) -> Path:
    """One self-contained HTML page: scores, narrative, timeline, key frames of each event."""
    import tempfile

    from vxp.explanation import Explanation

    fields = Explanation.__dataclass_fields__
    e = Explanation(**{k: v for k, v in expl.items() if k in fields})
    with tempfile.TemporaryDirectory() as tmpd:
        tl = timeline(expl, Path(tmpd) / "t.png")
        tl_b64 = base64.b64encode(tl.read_bytes()).decode()
    key = []
    for r in expl.get("events", [])[:24]:
        f = r.get("t", r.get("t1"))
        if f is not None:
            key.append((int(f), r))
    want = sorted({f for f, _ in key})
    shots: dict[int, str] = {}
    if want:
        order = np.argsort(tracks.frame, kind="stable")
        fr = tracks.frame[order]
        lab = labels(expl, fps)
        for i, img in _frame_source(video, size, max(want)):
            if i in want:
                a, z = np.searchsorted(fr, i), np.searchsorted(fr, i, side="right")
                pic = draw(img.copy(), tracks, order[a:z], lab.get(i, []), None, i, f"frame {i}")
                scale = 480 / max(pic.shape[1], 1)
                if scale < 1:
                    import cv2

                    pic = cv2.resize(pic, None, fx=scale, fy=scale)
                shots[i] = _png_b64(pic)
            if i >= max(want):
                break
    esc = html.escape
    rows = "".join(f"<tr><td>{esc(k)}</td><td>{v:.1f}</td></tr>" if isinstance(v, float) else
                   f"<tr><td>{esc(k)}</td><td>{v}</td></tr>" for k, v in (scores or {}).items()
                   if isinstance(v, (int, float)))
    narrative = "".join(f"<li>{esc(s)}</li>" for s in e.narrative())
    frames_html = "".join(
        f"<figure><img alt='frame {f}' src='data:image/png;base64,{shots[f]}'><figcaption>frame {f}: "
        f"{esc(r['type'])} {esc(json.dumps({k: v for k, v in r.items() if k != 'type'}))}</figcaption></figure>"
        for f, r in key if f in shots)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>vxp report: {esc(e.sequence)}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:1em auto;color:#222}}
table{{border-collapse:collapse}}td{{border:1px solid #ccc;padding:2px 8px}}
figure{{display:inline-block;margin:4px;font-size:12px;max-width:490px}}img{{max-width:100%}}
pre{{background:#f4f4f4;padding:6px}}</style></head><body>
<h1>vxp explanation: {esc(e.sequence)} ({esc(e.domain)} domain)</h1>
<pre>{esc(e.summary())}</pre>
{"<h2>Scores</h2><table>" + rows + "</table>" if rows else ""}
<h2>What happened</h2><ol>{narrative}</ol>
<h2>Timeline</h2><img alt="timeline" src="data:image/png;base64,{tl_b64}">
<h2>Key frames</h2>{frames_html or "<p>no events</p>"}
</body></html>"""
    out = Path(out)
    with atomic_write(out) as fh:
        fh.write(page)
    return out
