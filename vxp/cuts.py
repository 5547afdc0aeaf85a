"""Stage 2b: where to cut the tracker's tracks, so that abduction decides what the tracker
decided silently: long predicted gaps, encounters of two tracks, and jumps of a track's boxes
to another object. :func:`split_tracklets` makes the pieces and returns the tracker's own
continuations of them, a prior for the links."""

from __future__ import annotations

import numpy as np

from vxp.errors import VxpError
from vxp.geometry import box_iou, iou_matrix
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


#: jump_cuts: observed boxes further apart than this many frames are not compared (a tracker
#: bridging a longer gap is cut there by split_gaps, if at all)
JUMP_SPAN = 4
#: jump_cuts: a track's velocity is the mean motion over this many observed boxes
JUMP_HISTORY = 5
#: jump_cuts: another track's box standing where the jumped track's object should be, by at
#: least this IoU, is that object, left behind (SAME_BOX_IOU of facts.py)
LEFT_IOU = 0.5


def _jumps(t: Tracklet, max_iou: float, until: int | None, left_behind) -> list[int]:
    """``jump_cuts`` for one track: the frames of its jumps, in order."""
    cuts: list[int] = []
    obs = np.flatnonzero(t.observed)
    if t.unsure or len(obs) < 3:
        return []
    # While every box so far is on the path (no stray left out, no cut), the prediction
    # of each is its predecessor moved on at the mean velocity of the JUMP_HISTORY before:
    # one numpy pass gives those predictions' misses, and the loop below, which leaves
    # strays out and starts the path afresh at a cut, runs only from a miss until its
    # path is again the last JUMP_HISTORY + 1 boxes (most tracks have no miss at all).
    ks = obs[1:-1]  # each box but the first and the last, after its predecessor js
    js, hs = obs[:-2], obs[np.maximum(0, np.arange(len(ks)) - JUMP_HISTORY)]
    vs = np.zeros((len(ks), 4))
    vs[:, :2] = (t.boxes[js, :2] - t.boxes[hs, :2]) / np.maximum(js - hs, 1)[:, None]
    fits = box_iou(t.boxes[ks], t.boxes[js] + vs * (ks - js)[:, None])
    misses = np.flatnonzero((fits < max_iou) & (ks - js <= JUMP_SPAN)) + 1  # obs positions
    if not len(misses):
        return []
    n = int(misses[0])
    base = list(obs[:n])  # the boxes of the object followed since the last cut, strays out
    run = len(base)  # boxes appended in a row (no stray, no cut) since
    while n < len(obs) - 1:
        j, k, m = base[-1], obs[n], obs[n + 1]
        if until is not None and t.frames[k] + JUMP_SPAN > until:
            break  # the witnesses of this jump may be yet to come
        h = base[max(0, len(base) - 1 - JUMP_HISTORY)]
        v = np.zeros(4)
        if j > h:
            v[:2] = (t.boxes[j, :2] - t.boxes[h, :2]) / (j - h)
        seen = t.boxes[[k, m]]
        planned = t.boxes[j] + np.outer([k - j, m - j], v)
        fit = box_iou(seen, planned)
        if k - j > JUMP_SPAN or fit[0] >= max_iou:
            base.append(k)
            run += 1
        elif box_iou(seen[1], seen[0]) > fit[1] and \
                left_behind(planned[0], v, int(t.frames[k])):
            cuts.append(int(t.frames[k]))
            base, run = [k], 1
        else:
            run = 0  # a stray, or a jump nobody is seen left behind by: not on the path
        n += 1
        if run > JUMP_HISTORY:  # the path is the last boxes again: on to the next miss
            later = misses[misses >= n]
            if not len(later):
                break
            n = int(later[0])
            base = list(obs[n - JUMP_HISTORY - 1:n])
    return cuts


def jump_cuts(tracklets: list[Tracklet], max_iou: float,
              until: int | None = None) -> dict[int, list[int]]:
    """Frames at which a track's detections jump to another object for good, leaving its own
    behind: its observed box overlaps the box its motion so far predicts (its last observed
    box moved on by the mean velocity of up to ``JUMP_HISTORY`` observed boxes before) by
    less than ``max_iou``; the next observed box agrees more with the jumped box than with
    that prediction; and within ``JUMP_SPAN`` frames another confident track is seen where
    the prediction stands (IoU >= ``LEFT_IOU``): the object the track followed is still
    there, in someone else's track. A tracker whose object passed behind another, or
    crossed it, often goes on with the other's detections without the boxes ever
    overlapping, where ``encounter_cuts`` sees nothing. A lone stray box, which the next one
    jumps back from, is no cut (the facts mend those: ``facts._without_jumps``).
    Returns ``{track index: [frames]}``.

    ``until`` (a stream's current frame): a jump is judged only once the ``JUMP_SPAN`` frames
    after it are in, so that each judgement is final when made (one cut moves the motion the
    next ones are measured against) and a cut, once made, stays as the stream grows."""
    if max_iou <= 0:
        return {}
    seen_at: dict[int, list[tuple[int, np.ndarray]]] = {}  # frame -> (track index, box)

    def left_behind(i: int, box: np.ndarray, v: np.ndarray, frame: int) -> bool:
        if not seen_at:  # built at the first jump: most calls find none
            for u, t in enumerate(tracklets):
                if not t.unsure:  # leftovers cut nothing and witness nothing (encounter_cuts)
                    for f, b in zip(t.frames[t.observed], t.boxes[t.observed]):
                        seen_at.setdefault(int(f), []).append((u, b))
        for f in range(frame, frame + JUMP_SPAN + 1):
            others = [b for k, b in seen_at.get(f, []) if k != i]
            if others:
                planned = box + v * (f - frame)
                if iou_matrix(planned[None], np.array(others)).max() >= LEFT_IOU:
                    return True
        return False

    cuts: dict[int, list[int]] = {}
    for i, t in enumerate(tracklets):
        found = _jumps(t, max_iou, until, lambda box, v, frame, i=i: left_behind(i, box, v, frame))
        if found:
            cuts[i] = found
    return cuts


#: stable piece ids (online mode): piece k of track t is t * PIECES + k
PIECES = 10000


def split_tracklets(tracklets: list[Tracklet], min_gap: int = 0, encounter_iou: float = 0.0,
                    stable_ids: bool = False, until: int | None = None, jump_iou: float = 0.0,
                    ) -> tuple[list[Tracklet], list[tuple[int, int]]]:
    """Cut tracklets where ``min_gap`` or more frames in a row were only predicted, where
    two tracks meet (``encounter_iou``, see :func:`encounter_cuts`) and where a track's boxes
    jump to another object (``jump_iou``, see :func:`jump_cuts`).

    Abduction then explains every such cut (an occlusion or missed detection across a gap,
    the object continuing, or another one, where tracks met) instead of the tracker deciding
    it silently; the tracker's own continuations are returned as ``(before, after)`` pairs, a
    prior for the links and the occluders' chains, except into a piece marked ``jumped``
    (the tracker's boxes jumped there: ``make_facts`` states those as ``tracker_jump/2``,
    which neither spares the link its cost nor makes one occluder). Pieces are renumbered
    1..n in order of their original track and start, so ids stay deterministic; with
    ``stable_ids`` piece k of track t is ``t * PIECES + k`` instead, so that a growing stream
    keeps the ids it has committed (with ``until``, its current frame: see
    :func:`encounter_cuts` and :func:`jump_cuts`).
    """
    meets = encounter_cuts(tracklets, encounter_iou, until=until)
    jumps = jump_cuts(tracklets, jump_iou, until=until)
    if min_gap <= 0 and not meets and not jumps and not stable_ids:
        return tracklets, []
    pieces: list[tuple[Tracklet, int, int, bool]] = []  # (track, first, last index, jumped to)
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
        jumped = {int(f) - t.start for f in jumps.get(i, [])}  # observed indices, as cut
        firsts = [int(obs[0])] + sorted(starts | jumped)
        for a, nxt in zip(firsts, firsts[1:] + [None]):
            b = int(obs[obs < nxt][-1]) if nxt is not None else int(obs[-1])
            pieces.append((t, a, b, a in jumped))
    out, links = [], []
    prev_of: dict[int, int] = {}
    count: dict[int, int] = {}
    for n, (t, a, b, jumped_to) in enumerate(pieces, 1):
        if stable_ids:
            k = count[t.id] = count.get(t.id, -1) + 1
            if k >= PIECES:
                raise VxpError(f"track {t.id} cut into more than {PIECES} pieces (stable ids)")
            n = t.id * PIECES + k
        sl = slice(a, b + 1)
        out.append(Tracklet(n, t.frames[sl], t.boxes[sl], t.conf[sl], t.observed[sl],
                            t.det_index[sl], t.cls, t.confirmed, t.unsure, jumped_to))
        if t.id in prev_of:
            links.append((prev_of[t.id], n))
        prev_of[t.id] = n
    return out, links
