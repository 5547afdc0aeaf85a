"""Stage 2b: where to cut the tracker's tracks, so that abduction decides what the tracker
decided silently: long predicted gaps and encounters of two tracks. :func:`split_tracklets`
makes the pieces and returns the tracker's own continuations of them, a prior for the links."""

from __future__ import annotations

import numpy as np

from vxp.errors import VxpError
from vxp.geometry import iou_matrix
from vxp.tracking import Tracklet


def encounter_cuts(tracklets: list[Tracklet], min_iou: float, spacing: int = 5,
                   until: int | None = None) -> dict[int, list[int]]:
    """Frames at which to cut tracks where two of them meet: per pair of tracks of one class
    whose observed boxes overlap by ``min_iou`` or more, the frame of their largest overlap in
    each run of such frames (runs broken by more than ``spacing`` frames). Both tracks are cut
    there, so that abduction can decide who continues whom: a tracker swaps identities where
    boxes meet. Returns ``{track index: [frames]}`` (cuts closer than ``spacing`` merged).
    ``until`` (a stream's current frame): only runs over by then are cut, so that a cut, once
    made, stays where it is as the stream grows."""
    if min_iou <= 0 or len(tracklets) < 2:
        return {}
    # leftover tracks (unsure) cut nothing: the confident tracks' cuts do not depend on them
    rows = [(int(f), i, b) for i, t in enumerate(tracklets) if not t.unsure
            for f, b in zip(t.frames[t.observed], t.boxes[t.observed])]
    if not rows:
        return {}
    frame = np.array([r[0] for r in rows])
    who = np.array([r[1] for r in rows])
    box = np.array([r[2] for r in rows]).reshape(-1, 4)
    cls = np.array([tracklets[i].cls for i in who])
    order = np.argsort(frame, kind="stable")
    frame, who, box, cls = frame[order], who[order], box[order], cls[order]
    bounds = np.r_[0, np.flatnonzero(np.diff(frame)) + 1, len(frame)]
    meets: dict[tuple[int, int], list[tuple[int, float]]] = {}
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b - a < 2:
            continue
        iou = iou_matrix(box[a:b], box[a:b])
        same = cls[a:b, None] == cls[None, a:b]
        for x, y in zip(*np.nonzero(np.triu((iou >= min_iou) & same, 1))):
            i, j = sorted((int(who[a + x]), int(who[a + y])))
            meets.setdefault((i, j), []).append((int(frame[a]), float(iou[x, y])))
    cuts: dict[int, list[int]] = {}
    for (i, j), fs in meets.items():
        run: list[tuple[int, float]] = []
        end = 10 ** 9 if until is None else until  # a sentinel closes the last run, if over
        for f, v in fs + [(end, 0.0)]:
            if run and f - run[-1][0] > spacing:
                peak = max(run, key=lambda r: r[1])[0]
                for k in (i, j):
                    cuts.setdefault(k, []).append(peak)
                run = []
            run.append((f, v))
    for k, found in cuts.items():
        kept: list[int] = []
        for f in sorted(set(found)):
            if not kept or f - kept[-1] > spacing:
                kept.append(f)
        cuts[k] = kept
    return cuts


#: a part's box lies in its whole's upper part: the top half of the box, or up to a tenth of
#: its height above it (boxes cut heads), as ``beliefs/belongs_to``'s default region
UPPER_PART, UPPER_MARGIN = 0.5, 0.1


def _boxes_by_frame(wholes: list[Tracklet]) -> dict[int, list[tuple[int, np.ndarray]]]:
    """Each frame's observed boxes of ``wholes``, with the whole's index."""
    by_frame: dict[int, list[tuple[int, np.ndarray]]] = {}
    for k, w in enumerate(wholes):
        for f, b in zip(w.frames[w.observed], w.boxes[w.observed]):
            by_frame.setdefault(int(f), []).append((k, b))
    return by_frame


def holders(part: Tracklet, wholes: list[Tracklet],
            by_frame: dict[int, list[tuple[int, np.ndarray]]] | None = None) -> np.ndarray:
    """Per frame of ``part`` (a face track), which of ``wholes`` (person tracks) holds it:
    the index of the one observed then whose upper part holds the part's observed box
    centre, the nearest centre where several do; -1 where none does or the part is unseen.
    ``by_frame``: ``wholes``' boxes by frame, if made already (one index for every part)."""
    if by_frame is None:
        by_frame = _boxes_by_frame(wholes)
    out = np.full(len(part.frames), -1, np.int64)
    for i in np.flatnonzero(part.observed):
        b = part.boxes[i]
        cx, cy = b[0] + b[2] / 2, b[1] + b[3] / 2
        best, dist = -1, np.inf
        for k, box in by_frame.get(int(part.frames[i]), []):
            x1, y1, ww, wh = box
            if x1 <= cx <= x1 + ww and y1 - UPPER_MARGIN * wh <= cy <= y1 + UPPER_PART * wh:
                d = abs(cx - (x1 + ww / 2))
                if d < dist:
                    best, dist = k, d
        out[i] = best
    return out


def _runs(held, min_run: int) -> list[list[int]]:
    """Runs of one holder in ``held`` ((position, holder) pairs in order), as [holder, first
    position, length]: those at least ``min_run`` long (shorter ones are box jitter)."""
    runs: list[list[int]] = []
    for pos, who in held:
        if runs and runs[-1][0] == who:
            runs[-1][2] += 1
        else:
            runs.append([who, pos, 1])
    return [r for r in runs if r[2] >= min_run]


def _at_once(a: Tracklet, b: Tracklet) -> bool:
    return a.start <= b.end and b.start <= a.end


Holdings = tuple[list[int], dict[int, np.ndarray]]


def holdings(tracklets: list[Tracklet], part_cls: int, whole_cls: int) -> Holdings:
    """The whole tracks (their indices in ``tracklets``: confident persons) and, per part
    track (face) by its index, :func:`holders` over them: what :func:`part_cuts` and
    :func:`whole_cuts` both read, worked out once."""
    index = [i for i, t in enumerate(tracklets) if t.cls == whole_cls and not t.unsure]
    if not index:
        return index, {}
    wholes = [tracklets[i] for i in index]
    by_frame = _boxes_by_frame(wholes)
    return index, {i: holders(t, wholes, by_frame) for i, t in enumerate(tracklets)
                   if t.cls == part_cls}


def part_cuts(tracklets: list[Tracklet], part_cls: int, whole_cls: int,
              min_run: int = 3, held: Holdings | None = None) -> dict[int, list[int]]:
    """Frames at which to cut part tracks (faces) whose whole (the person holding them,
    :func:`holders`) changes: a face tracker swaps two faces where their people cross, and a
    face track then belongs half to one person and half to another, so to neither. A cut
    lies at the first frame of a new holder held for ``min_run`` observed frames after one
    held as long (a holder seen in fewer is box jitter). Returns ``{track index: [frames]}``;
    cuts of frames already seen stay where they are as a stream grows. ``held``:
    :func:`holdings`, if worked out already."""
    _, by_part = held or holdings(tracklets, part_cls, whole_cls)
    cuts: dict[int, list[int]] = {}
    for i, h in by_part.items():
        runs = _runs(((int(j), int(h[j])) for j in np.flatnonzero(h >= 0)), min_run)
        found = [int(tracklets[i].frames[b[1]]) for a, b in zip(runs, runs[1:]) if a[0] != b[0]]
        if found:
            cuts[i] = found
    return cuts


def whole_cuts(tracklets: list[Tracklet], part_cls: int, whole_cls: int,
               min_run: int = 3, held: Holdings | None = None) -> dict[int, list[int]]:
    """Frames at which to cut whole tracks (persons) whose part (the face they hold,
    :func:`holders`) changes to another part track that exists at the same time as the first:
    two faces seen at once are two people, so the person tracker swapped people where they
    crossed, and the person track then shows one person and then another. Runs shorter than
    ``min_run`` observed frames are box jitter, as in :func:`part_cuts`. Returns ``{track
    index: [frames]}``. ``held``: :func:`holdings`, if worked out already."""
    index, by_part = held or holdings(tracklets, part_cls, whole_cls)
    seen_by: dict[int, list[tuple[int, int]]] = {}  # whole -> [(frame, part track index)]
    for j, h in by_part.items():
        p = tracklets[j]
        if p.unsure:
            continue
        for i in np.flatnonzero(h >= 0):
            seen_by.setdefault(int(h[i]), []).append((int(p.frames[i]), j))
    cuts: dict[int, list[int]] = {}
    for k, seen in seen_by.items():
        runs = _runs(sorted(seen), min_run)
        found = [b[1] for a, b in zip(runs, runs[1:])
                 if a[0] != b[0] and _at_once(tracklets[a[0]], tracklets[b[0]])]
        if found:
            cuts[index[k]] = found
    return cuts


#: stable piece ids (online mode): piece k of track t is t * PIECES + k
PIECES = 10000


def split_tracklets(tracklets: list[Tracklet], min_gap: int = 0, encounter_iou: float = 0.0,
                    stable_ids: bool = False, until: int | None = None,
                    parts: tuple[int, int] | None = None,
                    ) -> tuple[list[Tracklet], list[tuple[int, int]]]:
    """Cut tracklets where ``min_gap`` or more frames in a row were only predicted, where
    two tracks meet (``encounter_iou``, see :func:`encounter_cuts`) and, with ``parts`` (the
    part and whole class ids), where a part track's whole changes (:func:`part_cuts`) or a
    whole track's part changes to another seen at the same time (:func:`whole_cuts`).

    Abduction then explains every such cut (an occlusion or missed detection across a gap,
    the object continuing, or another one, where tracks met) instead of the tracker deciding
    it silently; the tracker's own continuations are returned as ``(before, after)`` pairs, a
    prior for the links and the occluders' chains. Pieces are renumbered 1..n in order of
    their original track and start, so ids stay deterministic; with ``stable_ids`` piece k of
    track t is ``t * PIECES + k`` instead, so that a growing stream keeps the ids it has
    committed (with ``until``, its current frame: see :func:`encounter_cuts`).
    """
    meets = encounter_cuts(tracklets, encounter_iou, until=until)
    if parts is not None:
        held = holdings(tracklets, *parts)
        for cut in (part_cuts, whole_cuts):
            for i, fs in cut(tracklets, *parts, held=held).items():
                meets[i] = sorted(set(meets.get(i, [])) | set(fs))
    if min_gap <= 0 and not meets and not stable_ids:
        return tracklets, []
    pieces: list[tuple[Tracklet, int, int]] = []  # (track, first, last observed index)
    for i, t in enumerate(tracklets):
        obs = np.flatnonzero(t.observed)
        if len(obs) == 0:
            continue
        starts = set()  # observed indices that begin a new piece
        if min_gap > 0:
            starts.update(obs[np.flatnonzero(np.diff(obs) > min_gap) + 1].tolist())
        for f in meets.get(i, []):
            k = int(np.searchsorted(obs, f - t.start))  # first observed index at or after f
            if 0 < k < len(obs):
                starts.add(int(obs[k]))
        firsts = [int(obs[0])] + sorted(starts)
        for a, nxt in zip(firsts, firsts[1:] + [None]):
            b = int(obs[obs < nxt][-1]) if nxt is not None else int(obs[-1])
            pieces.append((t, a, b))
    out, links = [], []
    prev_of: dict[int, int] = {}
    count: dict[int, int] = {}
    for n, (t, a, b) in enumerate(pieces, 1):
        if stable_ids:
            k = count[t.id] = count.get(t.id, -1) + 1
            if k >= PIECES:
                raise VxpError(f"track {t.id} cut into more than {PIECES} pieces (stable ids)")
            n = t.id * PIECES + k
        sl = slice(a, b + 1)
        out.append(Tracklet(n, t.frames[sl], t.boxes[sl], t.conf[sl], t.observed[sl],
                            t.det_index[sl], t.cls, t.confirmed, t.unsure))
        if t.id in prev_of:
            links.append((prev_of[t.id], n))
        prev_of[t.id] = n
    return out, links
