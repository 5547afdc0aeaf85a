"""Stage 9: one self-contained HTML page a person would open: scores, key frames, the
timeline, each object's story, how sure the explanation is.

The page is rendered from a Jinja2 template (``vxp/templates/report.html.j2``); pictures are
inlined (JPEG thumbnails, the timeline as PNG), so the page is one file that opens anywhere.
Key frames are chosen by event and spread over the whole video: the video is cut into as
many equal spans as there are pictures to show, and each span shows its most telling event
(the rarest type first: an exit says more than the fifth missed detection).
"""

from __future__ import annotations

import base64
import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from vxp import __version__
from vxp.errors import VxpError
from vxp.explanation import Explanation, Sentence
from vxp.files import atomic_write
from vxp.observations import Boxes
from vxp.render import draw, frame_source, labels, rows_by_frame, timeline_bytes

#: key frames at most, and the width of their thumbnails (pixels)
KEY_FRAMES = 12
THUMB_WIDTH = 480
JPEG_QUALITY = 80
#: captions at most per key frame
CAPTIONS = 3


@dataclass
class Shot:
    frame: int
    captions: list[str]
    jpeg: str = ""


def key_frames(told: list[Sentence], n_frames: int, k: int = KEY_FRAMES) -> list[Shot]:
    """Up to ``k`` frames, one per equal span of the video that has an event: in each, the
    event of the rarest type (ties: the earliest), shown at its middle frame; captioned with
    every sentence whose frames hold that frame (the chosen one first)."""
    timed = [s for s in told if s.first is not None]
    if not timed:
        return []
    count: dict[str, int] = {}
    for s in timed:
        count[s.type] = count.get(s.type, 0) + 1
    n = max(n_frames, max(s.last or s.first or 1 for s in timed), 1)
    spans: dict[int, Sentence] = {}
    for s in timed:
        mid = (s.first + (s.last or s.first)) // 2  # type: ignore[operator]
        b = min((mid - 1) * k // n, k - 1)
        best = spans.get(b)
        if best is None or (count[s.type], s.first) < (count[best.type], best.first):
            spans[b] = s
    shots = []
    for b in sorted(spans):
        s = spans[b]
        f = (s.first + (s.last or s.first)) // 2  # type: ignore[operator]
        around = [t.text for t in timed if t is not s and t.first <= f <= (t.last or t.first)]  # type: ignore[operator]
        shots.append(Shot(f, [s.text, *around][:CAPTIONS]))
    return shots


def _jpeg_b64(img: np.ndarray) -> str:
    import cv2

    ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    if not ok:
        raise VxpError("OpenCV cannot encode a JPEG thumbnail")
    return base64.b64encode(buf.tobytes()).decode()


def _pictures(shots: list[Shot], expl: dict, tracks: Boxes, size: tuple[int, int], n_frames: int,
              video, fps: float) -> None:
    """Each shot's thumbnail: the frame shrunk to ``THUMB_WIDTH`` first and the boxes drawn
    on it at that scale, so that labels stay legible in the page."""
    import cv2

    want = {s.frame for s in shots}
    if not want:
        return
    scale = min(THUMB_WIDTH / max(size[0], 1), 1.0)
    small = replace(tracks, box=tracks.box * scale)
    rows_at = rows_by_frame(small)
    lab = labels(expl, fps)
    got: dict[int, str] = {}
    for i, img in frame_source(video, size, max(want)):
        if i in want:
            if scale < 1:
                img = cv2.resize(img, (round(img.shape[1] * scale), round(img.shape[0] * scale)),
                                 interpolation=cv2.INTER_AREA)
            got[i] = _jpeg_b64(draw(img.copy(), small, rows_at(i), lab.get(i, []), None, i,
                                    f"frame {i}"))
        if i >= max(want):
            break
    for s in shots:
        s.jpeg = got.get(s.frame, "")
    shots[:] = [s for s in shots if s.jpeg]


def check_inputs(expl: dict, tracks: Boxes, n_frames: int, name: str | None, where) -> None:
    """Refuse a report whose tracks, explanation and frames cannot be of one sequence: a
    different sequence name, tracks none of which the explanation knows, or an explanation
    (or tracks) beyond the video's frames."""
    seq = expl.get("sequence") or ""
    if name and seq and name != seq:
        raise VxpError(f"the explanation is of sequence {seq!r}, the frames of {name!r}", where)
    known = {o["id"] for o in expl.get("objects", [])} | {t["id"] for t in expl.get("tracks", [])}
    ids = set(np.unique(tracks.ids).astype(int).tolist()) if len(tracks) else set()
    if ids and known and not ids & known:
        raise VxpError("no track of the tracks file is an object or track of the explanation "
                       "(are they of different sequences?)", where)
    last = max([t.get("end", 0) for t in expl.get("tracks", [])] + [0])
    if len(tracks):
        last = max(last, int(tracks.frame.max()))
    if n_frames and last > n_frames:
        raise VxpError(f"the tracks and explanation reach frame {last}, the video has "
                       f"{n_frames} frames", where)


def report(expl: dict, tracks: Boxes, out: str | Path, size: tuple[int, int], n_frames: int,
           video: str | Path | None = None, scores: dict | None = None, fps: float = 25.0) -> Path:
    """Write the page to ``out`` (atomically) and return its path."""
    import jinja2

    if Path(out).suffix.lower() not in (".html", ".htm"):
        raise VxpError(f"a report is an HTML page: name it .html, not {Path(out).suffix or 'no suffix'}", out)

    fields = Explanation.__dataclass_fields__
    e = Explanation(**{k: v for k, v in expl.items() if k in fields})
    told = e.sentences()
    shots = key_frames(told, n_frames)
    _pictures(shots, expl, tracks, size, n_frames, video, fps)
    stories = e.stories(told)
    in_story = {id(s) for _, ss in stories for s in ss}
    others = [s for s in told if id(s) not in in_story]  # the same objects: told once
    noise = sum(1 for b in e.beliefs if b["type"] == "noise")
    c = e.counts()
    events = sum(v for k, v in c.items() if k not in ("noise", "same_object", "continues"))
    headline = f"{events} events and beliefs explain {len(e.tracks)} tracks"
    order = ("HOTA", "MOTA", "IDF1", "MOTP", "IDSW", "FP", "FN")
    shown = [(k, f"{scores[k]:.1f}" if isinstance(scores[k], float) else str(scores[k]))
             for k in order if scores and k in scores]
    env = jinja2.Environment(loader=jinja2.PackageLoader("vxp", "templates"),
                             autoescape=True, undefined=jinja2.StrictUndefined,
                             trim_blocks=True, lstrip_blocks=True)
    page = env.get_template("report.html.j2").render(
        e=e, n_frames=n_frames, shots=shots, stories=stories, others=others, scores=shown,
        timeline=base64.b64encode(timeline_bytes(expl, "png")).decode(), noise_tracks=noise,
        headline=headline, estimates=json.dumps(e.estimates, indent=1), version=__version__)
    out = Path(out)
    with atomic_write(out) as fh:
        fh.write(page)
    return out
