"""Stage 3: tracklets become observation facts (the schema in :mod:`vxp.schema`).

Heavy geometry stays here, in numpy: velocity fits, gating of candidate links and occluders,
integer boxes. The encodings get only what their preconditions look at: each track's box at
its start and end, and each candidate occluder's box at the two ends of the gap it may cover.
"""

from __future__ import annotations

from collections.abc import Callable, Set
from dataclasses import dataclass, replace

import numpy as np
from scipy.ndimage import uniform_filter1d

from vxp import schema
from vxp.evidence import (
    PSEUDO,
    Camera,
    Motion,
    Rates,
    SequenceModel,
    _at_border,
    gap_costs,
    gap_rates,
    link_motion,
    nats,
    prior_costs,
    sighting_fit,
    track_evidence,
)
from vxp.geometry import box_intersection, box_iou, interpolate_boxes
from vxp.observations import CLASS_IDS, SeqInfo
from vxp.settings import Settings
from vxp.tracking import Tracklet, chains


@dataclass
class FactConfig(Settings):
    """How candidate hypotheses are pre-gated (domain YAML ``facts:``)."""

    max_gap: int = 60  #: longest gap (frames) a link may bridge
    #: a link's start may lie at most this many spreads of the sequence's own prediction
    #: errors (vxp.evidence.Motion) from where the earlier track's motion puts it, on each
    #: axis (and its log height as far from the earlier one's): a 99.9 % gate of the t
    #: those errors follow
    link_gate: float = 10.0
    velocity_frames: int = 10  #: observed frames used to fit start and end velocities
    min_velocity_frames: int = 3  #: fewer observed frames: no velocity estimate
    #: the likeliest candidate links kept per track end and start (by the link's cost; the
    #: tracker's own always): bounded branching for the solver
    max_links_per_track: int = 4
    sample_every: int = 5  #: frames between sampled boxes of co-visible pairs
    split_gaps: int = 0  #: cut tracklets at this many predicted frames in a row (0: never)
    #: cut both tracks where their boxes overlap by this IoU (0: never), at the largest overlap
    split_encounters: float = 0.0
    #: cut face tracks where the person holding them changes, and person tracks where the
    #: face they hold changes to another seen at the same time (trackers swap faces, and
    #: people, where people cross), so that each piece can belong to its own person
    split_parts: bool = False
    pair_gate: float = 2.0  #: a pair is co-visible if its centres come this close (in heights)
    #: a leftover tracklet inside a gap is a weak sighting of the hidden object (gap_detection/3)
    #: when its observed boxes overlap the gap's interpolated (or predicted) boxes by this mean IoU
    gap_detection_iou: float = 0.3
    #: link candidates to and from leftover tracklets (track_unsure/1), for a domain whose
    #: modules let a leftover extend an object; beliefs/leftovers.lp forbids such links, so a
    #: domain using it sets this off (fewer candidates to ground)
    leftover_links: bool = True
    #: an occluder may be unseen itself for this many frames that the tracker carried it over
    #: (a tracker_link across a gap), standing linearly between its pieces; 0: only the pieces
    #: the tracker ran on without a gap
    occluder_gaps: int = 0
    #: link candidates across gaps longer than max_gap, up to this many frames, where an
    #: occluder's box meets the hidden object's path at every frame of the gap (a long
    #: occlusion: someone standing in front of it); 0: none
    occluded_max_gap: int = 0

    @property
    def cuts(self) -> dict:
        """``split_tracklets``'s keyword arguments: where to cut the tracker's tracks."""
        return {"min_gap": self.split_gaps, "encounter_iou": self.split_encounters,
                "parts": (CLASS_IDS["face"], CLASS_IDS["person"]) if self.split_parts else None}

    @property
    def longest_gap(self) -> int:
        """The longest gap a link candidate may bridge (windows look this far around)."""
        return max(self.max_gap, self.occluded_max_gap)


@dataclass
class TrackSummary:
    """What the facts say about one tracklet, kept as arrays for gating."""

    ids: np.ndarray
    start: np.ndarray
    end: np.ndarray
    start_box: np.ndarray  # (n, 4) ltwh
    end_box: np.ndarray
    v_start: np.ndarray  # (n, 2) px/frame, nan if unknown
    v_end: np.ndarray
    cls: np.ndarray
    unsure: np.ndarray  # made of leftover detections



def _fit_velocity(frames: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Least-squares velocity (px/frame) of centres over frames."""
    f = frames - frames.mean()
    denom = float((f * f).sum())
    if denom == 0:
        return np.array([np.nan, np.nan])
    return (f[:, None] * (centres - centres.mean(axis=0))).sum(axis=0) / denom


def summarise(tracklets: list[Tracklet], cfg: FactConfig) -> TrackSummary:
    n = len(tracklets)
    start = np.array([t.start for t in tracklets], np.int64)
    end = np.array([t.end for t in tracklets], np.int64)
    sb = np.array([t.boxes[0] for t in tracklets]).reshape(n, 4)
    eb = np.array([t.boxes[-1] for t in tracklets]).reshape(n, 4)
    vs = np.full((n, 2), np.nan)
    ve = np.full((n, 2), np.nan)
    k = cfg.velocity_frames
    for i, t in enumerate(tracklets):
        obs = np.flatnonzero(t.observed)
        if len(obs) < cfg.min_velocity_frames:
            continue
        c = t.boxes[:, :2] + t.boxes[:, 2:] / 2
        first, last = obs[:k], obs[-k:]
        vs[i] = _fit_velocity(t.frames[first].astype(float), c[first])
        ve[i] = _fit_velocity(t.frames[last].astype(float), c[last])
    ids = np.array([t.id for t in tracklets], np.int64)
    cls = np.array([t.cls for t in tracklets], np.int64)
    return TrackSummary(ids, start, end, sb, eb, vs, ve, cls,
                        np.array([t.unsure for t in tracklets], bool))


def link_candidates(s: TrackSummary, cfg: FactConfig, hidden_throughout=None,
                    model: SequenceModel | None = None,
                    ranked: bool = True) -> list[tuple[int, int, float]]:
    """Pairs (i, j) of track indices where j may continue i, with their gating distance (in
    standard deviations of the sequence's prediction spread, ``model.motion``). Gaps longer
    than ``max_gap`` (up to ``occluded_max_gap``) only where ``hidden_throughout(i, j)`` says
    an occluder covers the gap. ``ranked``: only the ``max_links_per_track`` nearest of each
    end and start (``nearest``; else all that pass the gates)."""
    if len(s.ids) < 2:
        return []
    gap = s.start[None, :] - s.end[:, None]  # (i ends) -> (j starts)
    longest = cfg.longest_gap if hidden_throughout else cfg.max_gap
    ok = (gap >= 1) & (gap <= longest) & (s.cls[:, None] == s.cls[None, :])
    if not cfg.leftover_links:
        ok &= ~s.unsure[:, None] & ~s.unsure[None, :]
    # the gate's distance only for the pairs near in time (of n^2, a few per track end)
    ii, jj = np.nonzero(ok)
    g = gap[ii, jj]
    he, hs = s.end_box[ii, 3], s.start_box[jj, 3]
    ce = s.end_box[ii, :2] + s.end_box[ii, 2:] / 2
    cs = s.start_box[jj, :2] + s.start_box[jj, 2:] / 2
    known = np.isfinite(s.v_end[ii]).all(axis=1)
    cam = model.camera if model else Camera.still()
    # no velocity: standing still in the scene (the camera's own motion)
    v = np.where(known[:, None], np.nan_to_num(s.v_end[ii]), cam.velocity(s.end[ii]))
    pred = cam.predict(ce, v, s.end[ii], s.start[jj])
    h = (he + hs) / 2
    gf = np.maximum(g, 1).astype(float)
    dist = np.full(len(ii), np.inf)
    for c in np.unique(s.cls[ii]):
        m = (model.motion.get(int(c)) if model else None) or Motion()
        rows = s.cls[ii] == c
        sx, sy, sh = m.sigma(gf[rows], "x"), m.sigma(gf[rows], "y"), m.sigma(gf[rows], "h")
        extra = np.where(known[rows], 0.0, m.speed * gf[rows])  # no velocity: any heading
        sx, sy = np.hypot(sx, extra), np.hypot(sy, extra)
        d = pred[rows] - cs[rows]
        dx, dy = np.abs(d[:, 0] / (h[rows] * sx)), np.abs(d[:, 1] / (h[rows] * sy))
        dh = np.abs(np.log(hs[rows] / he[rows])) / sh
        dist[rows] = np.maximum(np.maximum(dx, dy), dh)
    near = dist <= cfg.link_gate
    for k in np.flatnonzero(near & (g > cfg.max_gap)):
        near[k] = hidden_throughout(int(ii[k]), int(jj[k]))
    ii, jj, d = ii[near], jj[near], dist[near]
    keep = nearest(ii, jj, d, s.unsure, cfg.max_links_per_track) if ranked else np.ones(len(ii), bool)
    return [(int(i), int(j), float(x)) for i, j, x, kk in zip(ii, jj, d, keep) if kk]


def nearest(ii: np.ndarray, jj: np.ndarray, cost: np.ndarray, unsure: np.ndarray, k: int) -> np.ndarray:
    """Which links (ii -> jj) are among the ``k`` cheapest of their end and of their start:
    bounded branching for the solver. Confident and leftover (unsure) partners are ranked
    apart, so that leftovers take no confident track's candidates."""
    keep = np.ones(len(ii), bool)
    for idx in (2 * ii + unsure[jj], 2 * jj + unsure[ii]):
        order = np.lexsort((cost, idx))
        rank = np.empty(len(order), np.int64)
        sorted_idx = idx[order]
        firsts = np.r_[0, np.flatnonzero(np.diff(sorted_idx)) + 1]
        counts = np.diff(np.r_[firsts, len(order)])
        rank[order] = np.arange(len(order)) - np.repeat(firsts, counts)
        keep &= rank < k
    return keep


def _on_path(tracklets: list[Tracklet], inside: np.ndarray, hidden: np.ndarray, t1: int,
             min_iou: float) -> np.ndarray:
    """Which of the tracklets ``inside`` (indices; strictly inside a gap starting at t1)
    overlap the hidden object's boxes there (``hidden``: one box a gap frame) by ``min_iou``
    on mean: one IoU over all their observed boxes at once."""
    if not len(inside):
        return np.zeros(0, bool)
    parts = [tracklets[k] for k in inside]
    masks = [t.observed for t in parts]
    n = np.array([int(m.sum()) for m in masks])
    boxes = np.concatenate([t.boxes[m] for t, m in zip(parts, masks)]).reshape(-1, 4)
    frames = np.concatenate([t.frames[m] for t, m in zip(parts, masks)])
    if not len(frames):
        return np.zeros(len(inside), bool)
    iou = box_iou(boxes, hidden[frames - t1 - 1])
    starts = np.r_[0, np.cumsum(n)[:-1]]
    mean = np.add.reduceat(iou, np.minimum(starts, len(iou) - 1)) / np.maximum(n, 1)
    return (n > 0) & (mean >= min_iou)


def _inside(s: "TrackSummary", t1: int, t2: int, cls: int, unsure_only: bool) -> np.ndarray:
    """Indices of the tracklets of class ``cls`` strictly inside the gap (t1, t2)."""
    m = (s.start > t1) & (s.end < t2) & (s.cls == cls)
    return np.flatnonzero(m & s.unsure if unsure_only else m)


def _on_path_memo(tracklets: list[Tracklet], s: "TrackSummary", inside: np.ndarray,
                  hidden: np.ndarray, t1: int, min_iou: float, model: SequenceModel | None,
                  path_key) -> np.ndarray:
    """``_on_path``, remembered per path (``path_key`` names what the path is made of) and
    tracklets inside it: the windows overlap, so each gap is asked about in two or three."""
    if model is None or path_key is None:
        return _on_path(tracklets, inside, hidden, t1, min_iou)
    return model.remember(("on_path", path_key, min_iou, s.ids[inside].tobytes(),
                           s.start[inside].tobytes(), s.end[inside].tobytes()),
                          lambda: _on_path(tracklets, inside, hidden, t1, min_iou))


def _seen_on_path(tracklets: list[Tracklet], s: "TrackSummary", t1: int, t2: int,
                  hidden: np.ndarray, cls: int, min_iou: float,
                  model: SequenceModel | None = None, path_key=None) -> bool:
    """Whether any tracklet, confident or leftover, lies strictly inside the gap (t1, t2) on
    the hidden object's path: the object may have been seen there."""
    inside = _inside(s, t1, t2, cls, False)
    return bool(_on_path_memo(tracklets, s, inside, hidden, t1, min_iou, model, path_key).any())


def _sightings(tracklets: list[Tracklet], s: "TrackSummary", t1: int, t2: int,
               hidden: np.ndarray, cls: int, min_iou: float,
               model: SequenceModel | None = None, path_key=None) -> list[Tracklet]:
    """Leftover tracklets lying strictly inside the gap (t1, t2) on the hidden object's path
    (``_on_path``)."""
    inside = _inside(s, t1, t2, cls, True)
    on = _on_path_memo(tracklets, s, inside, hidden, t1, min_iou, model, path_key)
    return [tracklets[k] for k in inside[on]]


def _dominated(tracklets: list[Tracklet], i: int, j: int, motion: int, alone: dict,
               model: SequenceModel, seen: list[Tracklet], p_true: np.ndarray) -> bool:
    """Whether the link i -> j can never be part of an optimal explanation: it costs more
    (motion and its gap's cheapest cause) than ending i and starting j otherwise, which is
    always possible, plus what it could save by letting the leftovers in its gap be
    sightings rather than noise. Dropping it shrinks the problem and changes no optimum."""
    a, b = tracklets[i], tracklets[j]
    k = b.start - a.end - 1
    gap = min(gap_costs(k, model.rates.get(a.cls, Rates())).values()) if k > 0 else 0
    saving = sum(max(nats(track_evidence(u, p_true, model)), 0) for u in seen)
    return motion + gap > alone[i, "end"] + alone[j, "start"] + saving + 2  # 2: rounding


def _gap_path(a: Tracklet, b: Tracklet) -> np.ndarray:
    """The boxes of an object unseen between the end of ``a`` and the start of ``b``, one a
    gap frame, interpolated linearly between the two."""
    return interpolate_boxes(a.boxes[-1], b.boxes[0], b.start - a.end - 1)


def _ibox(b: np.ndarray) -> tuple[int, int, int, int]:
    x1, y1 = int(round(b[0])), int(round(b[1]))
    x2, y2 = max(int(round(b[0] + b[2])), x1 + 1), max(int(round(b[1] + b[3])), y1 + 1)
    return x1, y1, x2, y2


def _meet(a: np.ndarray, b: np.ndarray) -> bool:
    return (a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3])


#: frames of the running mean ``_steady`` takes
COVER_SMOOTH = 5


def _steady(path: np.ndarray) -> np.ndarray:
    """An occluder's boxes (n,4, one a frame) as the running mean over COVER_SMOOTH frames:
    what its cover of a gap is measured with. Each detection's box jitters on its own, and the
    largest share over a gap's frames picks the jitter's peaks, so that a neighbour passing
    close by would count as covering more than half of the object at some frame. (scipy's
    filter; its edge handling, ``nearest``, keeps the ends' boxes.)"""
    return uniform_filter1d(path, COVER_SMOOTH, axis=0, mode="nearest") if len(path) else path


def _cover(hidden: np.ndarray, occluder: np.ndarray) -> int:
    """Largest share (per cent) of the hidden boxes (n,4 ltwh) the occluder's (n,4) cover."""
    share = box_intersection(hidden, occluder) / np.maximum(hidden[:, 2] * hidden[:, 3], 1e-9)
    return int(round(100 * float(share.max()))) if len(share) else 0


#: boxes overlapping this much show one object (the convention of non-maximum suppression and
#: of CLEAR MOT's matching)
SAME_BOX_IOU = 0.5
#: frames between the detections around a jump (``_without_jumps``)
JUMP_SPAN = 4


def _without_jumps(path: np.ndarray, observed: np.ndarray) -> np.ndarray:
    """A track's boxes (n,4 ltwh, one a frame; ``observed``: which are detections) with each
    lone jump taken out: a detection that shows another object than the detections around it
    (IoU below SAME_BOX_IOU with both, which show one object and lie at most JUMP_SPAN frames
    apart) is replaced by the line between them. A permissive gate lets a track take its
    neighbour's detection for a frame where its own is missed; as an occluder it would cover
    the neighbour with the neighbour's own box there."""
    obs = np.flatnonzero(observed)
    if len(obs) < 3:
        return path
    out = path.copy()
    p, f, n = obs[:-2], obs[1:-1], obs[2:]
    near = n - p <= JUMP_SPAN
    jump = near & (box_iou(path[p], path[n]) >= SAME_BOX_IOU) \
        & (box_iou(path[p], path[f]) < SAME_BOX_IOU) & (box_iou(path[f], path[n]) < SAME_BOX_IOU)
    for a, b in zip(p[jump], n[jump]):
        out[a + 1:b] = interpolate_boxes(path[a], path[b], b - a - 1)
    return out


@dataclass
class _Occluders:
    """The tracker's tracks as occluders: the pieces vxp cut apart (``split_tracklets``) are
    one occluder, so that a cut where two people meet, which is where one hides the other,
    does not hide the occluder too. Across a cut at the tracker's own predicted frames (at most
    ``max_gap`` of them), the occluder stands where the tracker carried it, linearly between
    the pieces: two people walking together are often missed together."""

    chains: list[list[int]]  # piece indices, in time order, of each tracker track
    start: np.ndarray
    end: np.ndarray
    cls: np.ndarray
    paths: list[np.ndarray]  # per chain, a box per frame from its start to its end
    owner: list[np.ndarray]  # per chain and frame, the piece standing there (the last started)
    chain_of: dict[int, int]  # piece index -> its chain
    steady: list[np.ndarray]  # per chain, its path as _steady gives it, for covers

    @classmethod
    def of(cls, tracklets: list[Tracklet], prior: list[tuple[int, int]],
           index: dict[int, int], max_gap: int = 0) -> "_Occluders":
        """``prior``: the tracker's continuations among ``tracklets`` (track ids, both in
        ``index``); ``index``: track id -> index."""
        joined = [(index[a], index[b]) for a, b in prior
                  if 0 <= tracklets[index[b]].start - tracklets[index[a]].end - 1 <= max_gap]
        # leftovers hide nothing
        found = chains([i for i, t in enumerate(tracklets) if not t.unsure], joined)
        paths, owner = [], []
        for c in found:
            parts, who = [tracklets[c[0]].boxes], [np.full(len(tracklets[c[0]]), c[0])]
            seen = [tracklets[c[0]].observed]
            for a, b in zip(c, c[1:]):
                n = tracklets[b].start - tracklets[a].end - 1
                parts += [interpolate_boxes(tracklets[a].boxes[-1], tracklets[b].boxes[0], n),
                          tracklets[b].boxes]
                who += [np.full(n, a), np.full(len(tracklets[b]), b)]
                seen += [np.zeros(n, bool), tracklets[b].observed]
            paths.append(_without_jumps(np.concatenate(parts), np.concatenate(seen)))
            owner.append(np.concatenate(who))
        return cls(found, np.array([tracklets[c[0]].start for c in found], np.int64),
                   np.array([tracklets[c[-1]].end for c in found], np.int64),
                   np.array([tracklets[c[0]].cls for c in found], np.int64), paths, owner,
                   {i: k for k, c in enumerate(found) for i in c}, [_steady(p) for p in paths])

    def crossed(self, tracklets: list[Tracklet], p: int, x: int, before: np.ndarray,
                after: np.ndarray, hidden: np.ndarray, t1: int, t2: int, max_gap: int):
        """The occluder of an object unseen strictly between t1 and t2 whose tracker track
        swapped with it in the gap: the occluder's chain up to piece ``p`` (which the tracker
        continued by the object's later track), then piece ``x`` (which it continued the
        object's earlier track by) and x's chain on, across at most ``max_gap`` frames
        between them, both within the gap. One of ``find``'s tuples if that path meets both
        ends, else None."""
        kp, kx = self.chain_of.get(p), self.chain_of.get(x)
        if kp is None or kx is None or kp == kx:
            return None
        a, b = tracklets[p], tracklets[x]
        n = b.start - a.end - 1
        sp, sx = int(self.start[kp]), int(self.start[kx])
        if not (0 <= n <= max_gap and t1 <= a.end and b.start <= t2 and sp <= t1
                and self.end[kx] >= t2):
            return None
        path = np.concatenate([self.paths[kp][:a.end - sp + 1],
                               interpolate_boxes(a.boxes[-1], b.boxes[0], n),
                               self.paths[kx][b.start - sx:]])
        owner = np.concatenate([self.owner[kp][:a.end - sp + 1], np.full(n, p),
                                self.owner[kx][b.start - sx:]])
        c1, c2 = path[t1 - sp], path[t2 - sp]
        if not (_meet(before, c1) and _meet(after, c2)):
            return None
        return (tracklets[owner[t1 - sp]], tracklets[owner[t2 - sp]], c1, c2,
                _cover(hidden, _steady(path)[t1 - sp + 1:t2 - sp]))

    def find(self, tracklets: list[Tracklet], before: np.ndarray, after: np.ndarray,
             hidden: np.ndarray, t1: int, t2: int, cls: int, skip: set):
        """Occluders of an object unseen strictly between t1 and t2: of its class (a person's
        own box covers its face), tracked from t1 to t2, meeting its box ``before`` at t1 and
        ``after`` at t2; never a leftover tracklet, nor a chain holding a piece of ``skip``
        (the object's own tracks). Yields (piece at t1, piece at t2, box at t1, box at t2,
        per cent of ``hidden`` covered)."""
        for k in self._spanning(t1, t2, cls, skip):
            path, s, steady, owner = self.paths[k], self.start[k], self.steady[k], self.owner[k]
            c1, c2 = path[t1 - s], path[t2 - s]
            if _meet(before, c1) and _meet(after, c2):
                yield (tracklets[owner[t1 - s]], tracklets[owner[t2 - s]], c1, c2,
                       _cover(hidden, steady[t1 - s + 1:t2 - s]))

    def _spanning(self, t1: int, t2: int, cls: int, skip: set) -> list[int]:
        """The chains of class ``cls`` tracked from t1 to t2 that hold no piece of ``skip``."""
        return [int(k) for k in np.flatnonzero((self.start <= t1) & (self.end >= t2) & (self.cls == cls))
                if not skip.intersection(self.chains[k])]

    def throughout(self, before: np.ndarray, after: np.ndarray, hidden: np.ndarray, t1: int,
                   t2: int, cls: int, skip: set) -> bool:
        """Whether an occluder (as ``find``: of the class, tracked from t1 to t2, meeting
        ``before`` at t1 and ``after`` at t2) meets the ``hidden`` boxes at every frame
        strictly between."""
        for k in self._spanning(t1, t2, cls, skip):
            path, s = self.paths[k], self.start[k]
            if _meet(before, path[t1 - s]) and _meet(after, path[t2 - s]) and \
                    (box_intersection(hidden, path[t1 - s + 1:t2 - s]) > 0).all():
                return True
        return False

    def pairs(self, tracklets: list[Tracklet], before: np.ndarray, after: np.ndarray,
              hidden: np.ndarray, t1: int, t2: int, cls: int, skip: set):
        """Pairs of occluders of an object unseen strictly between t1 and t2 (``hidden``: its
        box at each of those frames), as ``find`` but two: the first meets ``before`` at t1,
        the second (another object) ``after`` at t2, both are tracked from t1 to t2, at
        every frame between the hidden box meets one of them (it is behind someone
        throughout), and each covers more of it than the other at some frame (it passes from
        one to the other: a bystander who only touches it adds nothing). Where each meets
        both ends (two hide it together) one order is given, the one meeting ``before`` most
        first. Yields (piece of the first at t1, piece of the second at t2, box at t1, box at
        t2, largest per cent of ``hidden`` both cover)."""
        if not len(hidden):
            return
        ks = self._spanning(t1, t2, cls, skip)
        if len(ks) < 2:
            return
        ends = {k: (self.paths[k][t1 - self.start[k]], self.paths[k][t2 - self.start[k]]) for k in ks}
        first = [k for k in ks if _meet(before, ends[k][0])]
        last = {k for k in ks if _meet(after, ends[k][1])}
        for k1 in first:
            for k2 in last:
                if k1 == k2:
                    continue
                if k2 in first and k1 in last and \
                        (box_intersection(before, ends[k1][0]), -k1) < (box_intersection(before, ends[k2][0]), -k2):
                    continue  # together: the other order is given
                g1 = self.steady[k1][t1 - self.start[k1] + 1:t2 - self.start[k1]]
                g2 = self.steady[k2][t1 - self.start[k2] + 1:t2 - self.start[k2]]
                i1, i2 = box_intersection(hidden, g1), box_intersection(hidden, g2)
                if not ((i1 > 0) | (i2 > 0)).all() or not ((i1 > i2).any() and (i2 > i1).any()):
                    continue  # a stretch behind nobody; or one of them hides less throughout
                both = box_intersection(hidden, _intersection_box(g1, g2))
                share = (i1 + i2 - both) / np.maximum(hidden[:, 2] * hidden[:, 3], 1e-9)
                yield (tracklets[self.owner[k1][t1 - self.start[k1]]],
                       tracklets[self.owner[k2][t2 - self.start[k2]]], ends[k1][0], ends[k2][1],
                       int(round(100 * float(share.max()))))


#: the gate (in spreads) within which fresh_shares looks for a track another could continue
FRESH_GATE = 3.0


def fresh_shares(tracks: list[Tracklet], cfg: FactConfig, first: int, last: int,
                 model: SequenceModel) -> tuple[float, float]:
    """The share of the tracks' starts (and ends) mid-image, not at the video's ends, that no other track
    could continue (no link candidate ends before it, within the gates): those are new
    objects for sure, a lower bound of the share of new objects among the starts that are no
    entries (``Priors.fresh``), shrunk towards its default on few tracks."""
    s = summarise(tracks, cfg)
    # a tight gate: a start with no end within it is a new object whatever the spreads
    links = link_candidates(s, replace(cfg, link_gate=FRESH_GATE), None, model)
    has_before = {j for _, j, _ in links}
    has_after = {i for i, _, _ in links}
    band, w, h = model.band(), model.width, model.height
    starts = [k for k, t in enumerate(tracks)
              if t.start > first and not _at_border(t.boxes[0], w, h, band)]
    ends = [k for k, t in enumerate(tracks)
            if t.end < last and not _at_border(t.boxes[-1], w, h, band)]
    d = 0.3  # a guess, for sequences with few tracks

    def share(ks, have):
        return (sum(k not in have for k in ks) + PSEUDO * d) / (len(ks) + PSEUDO)

    return (float(np.clip(share(starts, has_before), 0.02, 0.98)),
            float(np.clip(share(ends, has_after), 0.02, 0.98)))


def crossed_occluders(o: "_Out", tracklets: list[Tracklet], links, paths: dict,
                      prior: list[tuple[int, int]], index: dict[int, int], occluders: _Occluders,
                      cfg: FactConfig) -> None:
    """occluder_crossed/7 for the links A -> B where the tracker swapped identities in the gap:
    it continued A by X and the occluder's piece P by B, so that its chains cross; the
    occluder is P's chain, then X's. Only where P -> X is a link candidate too, so that the
    explanation can make the occluder one object (events/occludes_crossed requires it), and
    where A's last box is not the occluder's (the tracker then made a duplicate of the
    occluder, and which of the two was swapped is not to be told)."""
    nxt = dict(prior)  # the tracker's continuations
    prv = {b: a for a, b in nxt.items()}
    linked = {(tracklets[i].id, tracklets[j].id) for i, j, _ in links}
    for i, j, _ in links:
        a, b = tracklets[i], tracklets[j]
        x, p = nxt.get(a.id), prv.get(b.id)
        if x is None or p is None or x == b.id or p == a.id or (p, x) not in linked:
            continue
        found = occluders.crossed(tracklets, index[p], index[x], a.boxes[-1], b.boxes[0],
                                  paths[i, j], a.end, b.start, cfg.occluder_gaps)
        if found is None:
            continue
        c, d, c1, c2, cov = found
        if box_iou(a.boxes[-1:], c1[None])[0] >= SAME_BOX_IOU:
            continue  # A's last box is the occluder's own: a duplicate of it, not hidden by it
        o.add(schema.OccluderCrossed, a.id, b.id, c.id, d.id, p, x, cov)
        o.box(c.id, a.end, c1)
        o.box(d.id, b.start, c2)


def _intersection_box(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The boxes (ltwh, n,4) where ``a`` and ``b`` overlap; empty ones have zero width."""
    lt = np.maximum(a[:, :2], b[:, :2])
    rb = np.minimum(a[:, :2] + a[:, 2:], b[:, :2] + b[:, 2:])
    return np.concatenate([lt, np.clip(rb - lt, 0, None)], axis=1)


def inner_gaps(t: Tracklet) -> list[tuple[int, int]]:
    """(last detected frame, next detected frame) around each gap the tracker bridged in t."""
    obs = np.flatnonzero(t.observed)
    at = np.flatnonzero(np.diff(obs) > 1)
    return [(int(t.frames[obs[k]]), int(t.frames[obs[k + 1]])) for k in at]


@dataclass
class Facts:
    """The generated program text and what Python needs to read the answer back."""

    text: str
    n_tracks: int
    n_links: int
    n_occluders: int
    n_pairs: int = 0


#: Blocks of facts worth computing only for the encodings that read them (vxp.schema's
#: signatures_used decides, as clinguin computes a block only if its predicate is used):
#: pairs of occluders for events/occludes_in_turn, crossed occluders for
#: events/occludes_crossed, co-visible pairs with sampled boxes for complex events and faces.
OCCLUDER_PAIRS = (schema.OccluderPair, schema.GapOccluderPair)
CROSSED_OCCLUDERS = (schema.OccluderCrossed,)
CO_VISIBILITY = (schema.CoVisible, schema.Sample, schema.SampleVelocity, schema.SampleStep)


class _Out:
    """The facts being written, through the schema's writers; ``uses`` (None: everything)
    drops those of predicates no loaded module reads. Boxes and occluder pieces that several
    blocks name are kept as sets and written once, at the end."""

    def __init__(self, uses: frozenset[tuple[str, int]] | None):
        self.uses = uses
        self.lines: list[str] = []
        self.boxes: set[tuple] = set()
        self.seen_at: set[tuple[int, int, int]] = set()  # occluder_at/3
        self.n_occ = 0
        self.n_pairs = 0
        self._write: dict[type, Callable[..., str] | None] = {}

    def wants(self, preds) -> bool:
        return self.uses is None or bool(schema.signatures(preds) & self.uses)

    def add(self, p, *args) -> None:
        if p not in self._write:
            self._write[p] = schema.writer(p) if self.wants((p,)) else None
        w = self._write[p]
        if w is not None:
            self.lines.append(w(*args))

    def box(self, trk: int, t: int, b: np.ndarray) -> None:
        self.boxes.add((trk, t, *_ibox(b)))

    def occluder(self, c: Tracklet, d: Tracklet, t1: int, t2: int, c1, c2) -> None:
        """An occluder whose piece c hides at t1 and piece d at t2."""
        self.box(c.id, t1, c1)
        self.box(d.id, t2, c2)

    def text(self) -> str:
        for x in sorted(self.seen_at):
            self.add(schema.OccluderAt, *x)
        for b in sorted(self.boxes):
            self.add(schema.Box, *b)
        return "\n".join(self.lines) + "\n"


def _scene_facts(o: _Out, info: SeqInfo, first: int, last: int, window: tuple[int, int],
                 fps: int, model: SequenceModel, classes: list[tuple[int, str]]) -> None:
    o.add(schema.FrameSize, info.width, info.height)
    o.add(schema.Video, first, last)
    o.add(schema.Window, *window)
    o.add(schema.FrameRate, fps)
    o.add(schema.BorderBand, *model.band())
    for c, name in classes:
        for cause, (onset, per) in gap_rates(model.rates.get(c, Rates())).items():
            o.add(schema.GapRate, name, cause, onset, per)


def _track_facts(o: _Out, tracklets: list[Tracklet], s: TrackSummary, p_true: np.ndarray,
                 model: SequenceModel, names: dict[int, str], fps: int) -> dict:
    """Each track's own facts; returns the cheapest cause of each start and end but a link."""
    alone: dict[tuple[int, str], int] = {}
    for i, t in enumerate(tracklets):
        obs = t.observed
        n_obs = int(obs.sum())
        tid = t.id
        o.add(schema.Track, tid)
        o.add(schema.TrackClass, tid, names[t.cls])
        o.add(schema.TrackStart, tid, t.start)
        o.add(schema.TrackEnd, tid, t.end)
        o.add(schema.TrackLen, tid, n_obs)
        o.add(schema.TrackConf, tid,
              int(round(1000 * float(p_true[t.det_index[obs]].mean()))) if n_obs else 500)
        o.add(schema.Evidence, tid, nats(track_evidence(t, p_true, model)))
        for side, v, prior in (("start", s.v_start[i], schema.StartPrior),
                               ("end", s.v_end[i], schema.EndPrior)):
            costs = prior_costs(t, side, model, v)
            for cause, w in costs.items():
                o.add(prior, tid, cause, w)
            alone[i, side] = min(w for cause, w in costs.items() if cause != "link")
        if t.unsure:
            o.add(schema.TrackUnsure, tid)
        elif t.confirmed:
            o.add(schema.TrackConfirmed, tid)
        o.add(schema.Height, tid, "start", int(round(t.boxes[0, 3])))
        o.add(schema.Height, tid, "end", int(round(t.boxes[-1, 3])))
        for side, v in (("start", s.v_start[i]), ("end", s.v_end[i])):
            if np.isfinite(v).all():
                o.add(schema.Velocity, tid, side, int(round(fps * v[0])), int(round(fps * v[1])))
        o.box(tid, t.start, t.boxes[0])
        o.box(tid, t.end, t.boxes[-1])
    return alone


@dataclass
class _Links:
    """The candidate links (index pairs and score) with what each needs, computed once."""

    links: list
    paths: dict
    seen: dict
    motion: dict
    continued: list
    index: dict
    occluders: _Occluders


def _sighting_fit(u: Tracklet, path: np.ndarray, t1: int, t2: int, p_true: np.ndarray,
                  model: SequenceModel, path_key) -> int:
    """``sighting_fit`` of leftover ``u`` on the gap (t1, t2), once for all windows."""
    return model.remember(("sighting", path_key, u.id, u.start, u.end, id(p_true)),
                          lambda: sighting_fit(u, path, t1, min(u.start - t1, t2 - u.start),
                                               p_true, model))


def _link_key(a: Tracklet, b: Tracklet) -> tuple:
    """What a link's gap path and motion are made of (a track of the online explainer grows)."""
    return (a.id, a.start, a.end, b.id, b.start, b.end)


def _link_facts(o: _Out, tracklets: list[Tracklet], s: TrackSummary, cfg: FactConfig,
                p_true: np.ndarray, model: SequenceModel, alone: dict,
                prior: list[tuple[int, int]]) -> _Links:
    index = {t.id: i for i, t in enumerate(tracklets)}
    continued = [(a, b) for a, b in prior if a in index and b in index]
    occluders = _Occluders.of(tracklets, continued, index, cfg.occluder_gaps)

    def hidden_throughout(i: int, j: int) -> bool:
        a, b = tracklets[i], tracklets[j]
        # the occluders of a gap are tracks spanning it: in every window that holds its ends
        return model.remember(("hidden", _link_key(a, b)), lambda: occluders.throughout(
            a.boxes[-1], b.boxes[0], _gap_path(a, b), a.end, b.start, a.cls, {i, j}))

    links = link_candidates(s, cfg, hidden_throughout if cfg.occluded_max_gap > cfg.max_gap else None,
                            model, ranked=False)
    have = {(i, j) for i, j, _ in links}
    tracked = set(continued)
    for ta, tb in continued:
        o.add(schema.TrackerLink, ta, tb)
        if (index[ta], index[tb]) not in have:
            links.append((index[ta], index[tb], 0.0))
    # each candidate link's motion, then, for those kept, its gap path and the leftovers seen
    # on it, once
    paths, seen, motion = {}, {}, {}
    for i, j, _ in links:
        a, b = tracklets[i], tracklets[j]
        mine = (a.id, b.id) in tracked
        motion[i, j] = model.remember(("motion", _link_key(a, b), mine), lambda: link_motion(
            a, b, s.v_end[i], model, cfg.link_gate, mine, s.v_start[j]))
    # the likeliest few per end and per start (the tracker's own continuations always):
    # ranked by the link's cost, not by the gates' distance, which in a crowd (or at a low
    # frame rate, where spreads are wide) puts the right continuation behind nearer pieces
    if links:
        ii, jj = np.array([x[0] for x in links]), np.array([x[1] for x in links])
        cost = np.array([motion[i, j] for i, j, _ in links], float)
        keep = nearest(ii, jj, cost, s.unsure, cfg.max_links_per_track)
        links = [x for x, kk in zip(links, keep)
                 if kk or (tracklets[x[0]].id, tracklets[x[1]].id) in tracked]
    for i, j, _ in links:
        a, b = tracklets[i], tracklets[j]
        paths[i, j] = _gap_path(a, b)
        seen[i, j] = _sightings(tracklets, s, a.end, b.start, paths[i, j], a.cls,
                                cfg.gap_detection_iou, model, _link_key(a, b))
    links = [(i, j, x) for i, j, x in links if not _dominated(
        tracklets, i, j, motion[i, j], alone, model, seen[i, j], p_true)]
    return _Links(links, paths, seen, motion, continued, index, occluders)


def _gap_facts(o: _Out, tracklets: list[Tracklet], s: TrackSummary, cfg: FactConfig,
               p_true: np.ndarray, model: SequenceModel, lk: _Links, window: tuple[int, int],
               decided_gaps: Set[tuple[int, int]]) -> None:
    """Gaps the tracker bridged inside a track, the leftovers seen in them and the tracks
    that may hide it there."""
    pairs = o.wants(OCCLUDER_PAIRS)
    for i, t in enumerate(tracklets):
        for t1, t2 in inner_gaps(t):
            if not window[0] <= t1 <= window[1] and (t.id, t1) not in decided_gaps:
                continue  # decided by another window (needs/2 asks only for these)
            o.add(schema.InnerGap, t.id, t1, t2)
            before, after = t.boxes[t1 - t.start], t.boxes[t2 - t.start]
            path = t.boxes[t1 - t.start + 1:t2 - t.start]
            gap_key = ("gap", t.id, t.start, t1, t2)
            for u in _sightings(tracklets, s, t1, t2, path, t.cls, cfg.gap_detection_iou,
                                model, gap_key):
                fit = _sighting_fit(u, path, t1, t2, p_true, model, gap_key)
                o.add(schema.GapDetection, t.id, t.id, u.id)
                o.add(schema.SightingFit, t.id, t.id, u.id, fit)
            o.box(t.id, t1, before)
            o.box(t.id, t2, after)
            for c, d, c1, c2, p in lk.occluders.find(tracklets, before, after, path, t1, t2,
                                                     t.cls, {i}):
                o.add(schema.GapOccluder, t.id, t1, c.id, p)
                o.seen_at.add((c.id, t2, d.id))
                o.occluder(c, d, t1, t2, c1, c2)
                o.n_occ += 1
            if pairs and not _seen_on_path(tracklets, s, t1, t2, path, t.cls,
                                           cfg.gap_detection_iou, model, gap_key):
                for c, d, c1, c2, p in lk.occluders.pairs(tracklets, before, after, path, t1, t2,
                                                          t.cls, {i}):
                    o.add(schema.GapOccluderPair, t.id, t1, c.id, d.id, p)
                    o.occluder(c, d, t1, t2, c1, c2)


def _candidate_facts(o: _Out, tracklets: list[Tracklet], s: TrackSummary, cfg: FactConfig,
                     p_true: np.ndarray, model: SequenceModel, lk: _Links) -> None:
    """Each candidate link, its motion, the leftovers seen on its gap and its occluders:
    tracks that span the gap and meet both ends of it."""
    pairs = o.wants(OCCLUDER_PAIRS)
    for i, j, _ in lk.links:
        a, b = tracklets[i], tracklets[j]
        o.add(schema.LinkCandidate, a.id, b.id)
        o.add(schema.LinkMotion, a.id, b.id, lk.motion[i, j])
        t1, t2 = a.end, b.start
        hidden = lk.paths[i, j]
        for u in lk.seen[i, j]:
            fit = _sighting_fit(u, hidden, t1, t2, p_true, model, _link_key(a, b))
            o.add(schema.GapDetection, a.id, b.id, u.id)
            o.add(schema.SightingFit, a.id, b.id, u.id, fit)
        for c, d, c1, c2, p in lk.occluders.find(tracklets, a.boxes[-1], b.boxes[0], hidden,
                                                 t1, t2, a.cls, {i, j}):
            o.add(schema.OccluderCandidate, a.id, b.id, c.id)
            o.add(schema.OccluderCover, a.id, b.id, c.id, p)
            o.seen_at.add((c.id, t2, d.id))
            o.occluder(c, d, t1, t2, c1, c2)
            o.n_occ += 1
        if pairs and not _seen_on_path(tracklets, s, t1, t2, hidden, a.cls,
                                       cfg.gap_detection_iou, model, _link_key(a, b)):
            for c, d, c1, c2, p in lk.occluders.pairs(tracklets, a.boxes[-1], b.boxes[0],
                                                      hidden, t1, t2, a.cls, {i, j}):
                o.add(schema.OccluderPair, a.id, b.id, c.id, d.id, p)
                o.occluder(c, d, t1, t2, c1, c2)


def _co_visibility_facts(o: _Out, tracklets: list[Tracklet], s: TrackSummary, cfg: FactConfig,
                         fps: int) -> None:
    k = max(cfg.sample_every, 1)
    o.add(schema.SampleStep, k)
    for a, b, frames in co_visible_pairs(tracklets, s, cfg):
        o.add(schema.CoVisible, a.id, b.id)
        o.n_pairs += 1
        for t in (a, b):
            for f in frames:
                o.add(schema.Sample, t.id, f)
                o.box(t.id, int(f), t.boxes[f - t.start])
                v = _sample_velocity(t, f, k)
                if v is not None:
                    o.add(schema.SampleVelocity, t.id, f, int(round(fps * v[0])),
                          int(round(fps * v[1])))


def make_facts(tracklets: list[Tracklet], info: SeqInfo, cfg: FactConfig,
               p_true: np.ndarray | None = None, class_names: dict[int, str] | None = None,
               first_frame: int = 1, last_frame: int | None = None,
               window: tuple[int, int] | None = None, extra: str = "",
               prior: list[tuple[int, int]] | None = None,
               decided_gaps: Set[tuple[int, int]] = frozenset(),
               model: SequenceModel | None = None,
               uses: frozenset[tuple[str, int]] | None = None) -> Facts:
    """Observation facts for the encodings; ``p_true`` maps detection rows to P(true | score)
    (``vxp.confidence.p_true``), ``model`` is the sequence's estimates (``vxp.evidence``) the
    costs are made of (None: the defaults, no evidence from scores without ``p_true``).

    ``window`` limits the starts and ends to decide (default: the whole video); ``extra`` is
    appended verbatim (committed decisions of earlier windows); ``prior`` are the tracker's own
    continuations of split tracklets (``tracker_link/2``, always link candidates);
    ``decided_gaps`` are inner gaps (track, first frame) outside ``window`` that committed
    hypotheses explain: they are described too, so that what rests on those hypotheses (a
    complex event over a committed occlusion) is derived again. ``uses``: the (name, arity)
    the program reads (``vxp.schema.signatures_used``); facts of other predicates are not
    written and blocks that only they need not computed (None: all of them)."""
    class_names = class_names or {1: "person", 2: "face"}
    names = {c: class_names.get(c, "c" + str(c)) for c in sorted({t.cls for t in tracklets})}
    last_frame = info.length if last_frame is None else last_frame
    window = window or (first_frame, last_frame)
    fps = max(int(round(info.fps)), 1)
    model = model or SequenceModel(info.width, info.height)
    if p_true is None:
        p_true = np.full(max([int(t.det_index.max()) + 1 for t in tracklets if len(t)] + [0]), 0.5)
    o = _Out(uses)
    _scene_facts(o, info, first_frame, last_frame, window, fps, model, list(names.items()))
    s = summarise(tracklets, cfg)
    alone = _track_facts(o, tracklets, s, p_true, model, names, fps)
    lk = _link_facts(o, tracklets, s, cfg, p_true, model, alone, prior or [])
    _gap_facts(o, tracklets, s, cfg, p_true, model, lk, window, decided_gaps)
    _candidate_facts(o, tracklets, s, cfg, p_true, model, lk)
    if o.wants(CROSSED_OCCLUDERS):
        crossed_occluders(o, tracklets, lk.links, lk.paths, lk.continued, lk.index, lk.occluders,
                          cfg)
    if o.wants(CO_VISIBILITY):
        _co_visibility_facts(o, tracklets, s, cfg, fps)
    text = o.text()
    if extra:
        text += extra + "\n"
    return Facts(text, len(tracklets), len(lk.links), o.n_occ, o.n_pairs)


def _sample_velocity(t: Tracklet, f: int, k: int) -> np.ndarray | None:
    """Velocity (px/frame) of t's box centre at frame f, fitted over its observed frames in
    [f-2k, f+2k]: a least-squares fit, since two jittered boxes k frames apart give a velocity
    too noisy to compare (measured on simulated scenes with 3 % box jitter)."""
    lo, hi = max(f - 2 * k, t.start) - t.start, min(f + 2 * k, t.end) - t.start
    idx = np.arange(lo, hi + 1)
    idx = idx[t.observed[idx]]
    if len(idx) < 3:
        return None
    c = t.boxes[idx, :2] + t.boxes[idx, 2:] / 2
    v = _fit_velocity(t.frames[idx].astype(float), c)
    return v if np.isfinite(v).all() else None


def co_visible_pairs(tracklets: list[Tracklet], s: TrackSummary, cfg: FactConfig):
    """Pairs of tracks visible at once and close at some sampled frame, with those frames.

    Samples lie on the global grid of multiples of ``sample_every``, so both tracks of a pair
    (and all pairs) are sampled at the same frames."""
    k = max(cfg.sample_every, 1)
    # pairs that share a sampled frame, found with numpy before any per-pair work
    first = -(-np.maximum(s.start[:, None], s.start[None, :]) // k) * k
    last = np.minimum(s.end[:, None], s.end[None, :])
    for i, j in zip(*np.nonzero(np.triu(first <= last, 1))):
        a, b = tracklets[i], tracklets[j]
        frames = np.arange(first[i, j], last[i, j] + 1, k)
        ba, bb = a.boxes[frames - a.start], b.boxes[frames - b.start]
        ca, cb = ba[:, :2] + ba[:, 2:] / 2, bb[:, :2] + bb[:, 2:] / 2
        d = np.linalg.norm(ca - cb, axis=1) / np.maximum(ba[:, 3], bb[:, 3])
        if (d <= cfg.pair_gate).any():
            yield a, b, frames.tolist()
