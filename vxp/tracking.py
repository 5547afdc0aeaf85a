"""Stage 2: Σ_trk, tracking by detection.

The paper's "min cost assignment and Kalman filters": one filterpy ``KalmanFilter`` per track
with a constant-velocity model of the box centre and size, a cost between each track's
prediction and each detection (IoU or size-normalised centre distance), and
``scipy.optimize.linear_sum_assignment`` with gating. Tracks move through an explicit state
machine (ByteTrack's, read for ideas)::

    TENTATIVE --hits_to_confirm--> CONFIRMED <--matched-- LOST --max_lost--> REMOVED
        \\--missed--> REMOVED                  --missed--> LOST

Association runs in two rounds, as in ByteTrack: confident detections first against every
live track, then the remaining uncertain detections (between ``low_conf`` and ``min_conf``)
only to continue tracks that are already confirmed. Only confident detections start tracks.

The output is a list of :class:`Tracklet` with, per frame, the box, the confidence and whether
the box was observed or predicted (gap frames bridged by the filter).
"""

from __future__ import annotations

import bisect
import enum
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from vxp.confidence import detections_scale
from vxp.geometry import box_iou, centre_cost, centre_size, from_centre_size, interpolate_boxes, iou_matrix
from vxp.observations import Boxes
from vxp.settings import Settings


class State(enum.Enum):
    TENTATIVE = "tentative"
    CONFIRMED = "confirmed"
    LOST = "lost"
    REMOVED = "removed"


@dataclass
class TrackerConfig(Settings):
    """Tracker parameters; domains set them in YAML (``tracker:``), the CLI can override."""

    CHOICES = {"confidence": ("raw", "rank", "mixture"), "cost": ("iou", "centre")}

    min_conf: float = 0.0  #: detections at or above this start and continue tracks
    low_conf: float | None = None  #: detections in [low_conf, min_conf) only continue tracks
    #: "raw", "rank" (thresholds on the per-sequence rank in 0..1) or "mixture" (on the
    #: probability that a detection belongs to the detector's upper mode, see ConfidenceMixture)
    confidence: str = "raw"
    cost: str = "iou"  #: "iou" (1 - IoU) or "centre" (centre distance / mean box height)
    gate: float = 0.7  #: maximum assignment cost (IoU cost: 1 - minimum IoU)
    low_gate: float = 0.5  #: gate for the second round (uncertain detections)
    hits_to_confirm: int = 3  #: matched frames before a track is confirmed
    max_lost: int = 30  #: frames a lost track survives without a detection
    std_pos: float = 0.05  #: measurement noise, fraction of box height
    std_vel: float = 0.00625  #: process noise on velocity, fraction of box height
    keep_tentative: bool = False  #: also return tracks that were never confirmed
    #: then track the detections the tracks left unused (below the thresholds, or unmatched)
    #: once more among themselves, and return those tracklets marked ``unsure``: abduction
    #: judges them (noise, or fragments of real objects) without their competing with the
    #: confident detections for the tracks
    leftovers: bool = False
    write_bridged: bool = True  #: results include the gap frames a track bridged (predicted)
    #: the results' boxes smoothed over each run of detected frames, where the camera is
    #: still (``vxp.smoothing``: the detector's jitter, estimated per sequence, taken out);
    #: the tracker's results and abduction's corrected tracks alike
    smooth: bool = True
    #: after tracking, detections no track took that overlap a bridged gap's interpolated
    #: boxes by this IoU join the track there (0: off; offline only, a stream cannot look
    #: back); see refill_gaps
    refill_gaps: float = 0.0


@dataclass
class Tracklet:
    """One track of the tracker: per frame a box, a confidence, and observed or predicted."""

    id: int
    frames: np.ndarray  # int64 (n,), consecutive
    boxes: np.ndarray  # float64 (n, 4) left, top, width, height
    conf: np.ndarray  # float64 (n,), 0 where predicted
    observed: np.ndarray  # bool (n,)
    det_index: np.ndarray  # int64 (n,), row in the input Boxes, -1 where predicted
    cls: int = 1
    confirmed: bool = True
    unsure: bool = False  #: made of leftover detections only (``TrackerConfig.leftovers``)

    @property
    def start(self) -> int:
        return int(self.frames[0])

    @property
    def end(self) -> int:
        return int(self.frames[-1])

    def __len__(self) -> int:
        return int(self.frames.shape[0])


def tracklets_from_ids(boxes: Boxes, ids: np.ndarray, max_gap: int) -> list[Tracklet]:
    """Tracklets from an association made elsewhere (another tracker's output, or the truth
    of a simulated scene): the rows of ``boxes`` with one id (>= 0; at most one a frame) are
    one object's, a tracklet per stretch seen no more than ``max_gap`` frames apart, its boxes
    in between linear (as the tracker bridges a gap) and ``det_index`` the rows. Rows whose id
    is below 0 (no object) are left out. Tracklets are numbered 1.. in order of id and start."""
    out: list[Tracklet] = []
    for oid in np.unique(ids[ids >= 0]):
        rows = np.flatnonzero(ids == oid)
        rows = rows[np.argsort(boxes.frame[rows], kind="stable")]
        cuts = np.flatnonzero(np.diff(boxes.frame[rows]) - 1 > max_gap) + 1
        for run in np.split(rows, cuts):
            fr = boxes.frame[run]
            at = fr - fr[0]
            n = int(at[-1] + 1)
            # linear between the seen boxes, as interpolate_boxes draws one gap (all at once)
            box = np.stack([np.interp(np.arange(n), at, boxes.box[run, c]) for c in range(4)], 1)
            observed, conf, index = np.zeros(n, bool), np.zeros(n), np.full(n, -1)
            observed[at], conf[at], index[at] = True, boxes.conf[run], run
            out.append(Tracklet(len(out) + 1, np.arange(fr[0], fr[-1] + 1), box, conf, observed,
                                index, int(boxes.cls[run[0]])))
    return out


def tracklets_to_boxes(tracklets: list[Tracklet], observed_only: bool = False) -> Boxes:
    """Flatten tracklets into result rows (for writing or scoring)."""
    parts = [(t, t.observed if observed_only else np.ones(len(t), bool)) for t in tracklets]
    if not parts:
        return Boxes.empty()
    frame = np.concatenate([t.frames[m] for t, m in parts])
    ids = np.concatenate([np.full(int(m.sum()), t.id) for t, m in parts])
    box = np.concatenate([t.boxes[m] for t, m in parts]).reshape(-1, 4)
    conf = np.concatenate([t.conf[m] for t, m in parts])
    cls = np.concatenate([np.full(int(m.sum()), t.cls) for t, m in parts])
    return Boxes(frame.astype(np.int64), ids.astype(np.int64), box, conf, cls.astype(np.int64),
                 np.full(len(frame), -1, np.int64))


class _Track:
    """A live track: its Kalman filter, state and history."""

    __slots__ = ("id", "kf", "state", "hits", "lost", "frames", "boxes", "conf", "det", "cls",
                 "cfg", "kf_frame")

    def __init__(self, tid: int, frame: int, box: np.ndarray, conf: float, det: int, cls: int,
                 cfg: TrackerConfig):
        # imported here, not at the top: filterpy's package pulls in scipy.stats (about 1 s),
        # which the commands that do not track (eval, render, query over a saved explanation)
        # need not pay; after the first track it is a dictionary lookup
        from filterpy.kalman import KalmanFilter

        self.id, self.cfg, self.cls = tid, cfg, cls
        kf = KalmanFilter(dim_x=8, dim_z=4)
        kf.F = np.eye(8)
        kf.F[:4, 4:] = np.eye(4)  # constant velocity on (cx, cy, w, h)
        kf.H = np.eye(4, 8)
        z = _to_z(box)
        kf.x[:4, 0] = z
        h = box[3]
        kf.P = np.diag(np.r_[np.full(4, (2 * cfg.std_pos * h) ** 2),
                             np.full(4, (10 * cfg.std_vel * h) ** 2)])
        self.kf = kf
        self.kf_frame = frame  # the frame the filter's state refers to
        self.state = State.TENTATIVE if cfg.hits_to_confirm > 1 else State.CONFIRMED
        self.hits, self.lost = 1, 0
        self.frames, self.boxes, self.conf, self.det = [frame], [box.copy()], [conf], [det]

    def predict(self, frame: int) -> np.ndarray:
        """Advance the filter to ``frame`` (one step per frame, also across empty frames)."""
        kf = self.kf
        q = np.zeros((8, 8))
        while self.kf_frame < frame:
            h = max(kf.x[3, 0], 1.0)
            if kf.x[2, 0] + kf.x[6, 0] <= 1 or kf.x[3, 0] + kf.x[7, 0] <= 1:
                kf.x[6:, 0] = 0  # never let the size shrink through zero
            # filterpy's KalmanFilter.predict, written out: its per-call bookkeeping (copies
            # of the prior) cost half the tracker's time across long gaps
            a, b = (self.cfg.std_pos * h) ** 2, (self.cfg.std_vel * h) ** 2
            q[_DIAG4, _DIAG4] = a
            q[_DIAG8, _DIAG8] = b
            kf.x = np.dot(kf.F, kf.x)
            kf.P = kf._alpha_sq * np.dot(np.dot(kf.F, kf.P), kf.F.T) + q
            self.kf_frame += 1
        return _to_box(self.kf.x[:4, 0])

    def update(self, frame: int, box: np.ndarray, conf: float, det: int) -> None:
        r = (self.cfg.std_pos * box[3]) ** 2
        # filterpy's KalmanFilter.update, written out with the same arithmetic (Joseph form):
        # its bookkeeping (the measurement deep-copied, the posterior copied twice) cost as
        # much as the update itself, on every detection a track takes
        kf, R = self.kf, np.diag(np.full(4, r))
        y = _to_z(box)[:, None] - np.dot(kf.H, kf.x)
        pht = np.dot(kf.P, kf.H.T)
        gain = np.dot(pht, np.linalg.inv(np.dot(kf.H, pht) + R))
        kf.x = kf.x + np.dot(gain, y)
        i_kh = kf._I - np.dot(gain, kf.H)
        kf.P = np.dot(np.dot(i_kh, kf.P), i_kh.T) + np.dot(np.dot(gain, R), gain.T)
        # bridge a gap with the filter's predictions, marked as predicted
        last = self.frames[-1]
        if frame - last > 1:
            # linear between the anchors: the filter's forward-only predictions drift
            n = frame - last - 1
            self.frames.extend(range(last + 1, frame))
            self.boxes.extend(interpolate_boxes(self.boxes[-1], box, n))
            self.conf.extend([0.0] * n)
            self.det.extend([-1] * n)
        self.frames.append(frame)
        self.boxes.append(box.copy())
        self.conf.append(conf)
        self.det.append(det)
        self.hits += 1
        self.lost = 0
        if self.state is State.LOST or (self.state is State.TENTATIVE
                                        and self.hits >= self.cfg.hits_to_confirm):
            self.state = State.CONFIRMED

    def tracklet(self) -> Tracklet:
        det = np.asarray(self.det, np.int64)
        return Tracklet(self.id, np.asarray(self.frames, np.int64), np.asarray(self.boxes),
                        np.asarray(self.conf, np.float64), det >= 0, det, self.cls,
                        self.hits >= self.cfg.hits_to_confirm)


_DIAG4, _DIAG8 = np.arange(4), np.arange(4, 8)


_to_z, _to_box = centre_size, from_centre_size  # the filter's measurement and back


def _match(cost: np.ndarray, gate: float) -> list[tuple[int, int]]:
    """Min-cost assignment of rows to columns within ``gate``."""
    if cost.size == 0:
        return []
    c = np.where(cost <= gate, cost, gate + 1e3)
    rows, cols = linear_sum_assignment(c)
    return [(r, k) for r, k in zip(rows, cols) if cost[r, k] <= gate]


class Tracker:
    """Online multi-object tracker; :meth:`run` tracks a whole detection table."""

    def __init__(self, config: TrackerConfig | None = None):
        self.cfg = config or TrackerConfig()
        self._cost = {"iou": lambda a, b: 1.0 - iou_matrix(a, b), "centre": centre_cost}[self.cfg.cost]

    def scores(self, dets: Boxes) -> np.ndarray:
        """The confidences the thresholds apply to (raw, ranks, or mixture scores)."""
        return detections_scale(dets, self.cfg.confidence)

    def run(self, dets: Boxes, classes: list[int] | None = None,
            scores: np.ndarray | None = None) -> list[Tracklet]:
        """Track every class (or those in ``classes``) separately; tracklets ordered by id.
        ``scores``: :meth:`scores` of ``dets`` if the caller has them already."""
        out: list[Tracklet] = []
        score = self.scores(dets) if scores is None else scores
        next_id = 1
        for c in np.unique(dets.cls):
            if classes is not None and c not in classes:
                continue
            idx = np.flatnonzero(dets.cls == c)
            tl, next_id = self._run_class(dets, idx, score, int(c), next_id)
            if self.cfg.refill_gaps > 0:  # from the detections the tracker could have used
                refill_gaps(tl, dets, idx[score[idx] >= self.lowest_score()], self.cfg.refill_gaps)
            out.extend(tl)
            if self.cfg.leftovers:
                used = np.concatenate([t.det_index for t in tl] + [np.zeros(0, np.int64)])
                rest = not_duplicates(dets, np.setdiff1d(idx, used[used >= 0]), used[used >= 0])
                tl2, next_id = self.for_leftovers()._run_class(dets, rest, score, int(c), next_id)
                for t in tl2:
                    t.unsure = True
                joined = extend_ends([t for t in tl if t.confirmed], tl2, self._cost,
                                     self.cfg.low_gate, self.cfg.max_lost)
                out.extend(t for t in tl2 if id(t) not in joined)
        out.sort(key=lambda t: t.id)
        for n, t in enumerate(out, 1):  # ids 1..n: dropped tentative tracks leave no holes
            t.id = n
        return out

    def for_leftovers(self) -> "Tracker":
        """The tracker of the detections this one left (``TrackerConfig.leftovers``): any
        score may start a track, every track is kept."""
        return Tracker(replace(self.cfg, min_conf=0.0, low_conf=None, keep_tentative=True,
                               leftovers=False))

    def lowest_score(self) -> float:
        """The lowest score a detection may have to take part at all."""
        cfg = self.cfg
        return cfg.min_conf if cfg.low_conf is None else min(cfg.low_conf, cfg.min_conf)

    def _run_class(self, dets: Boxes, idx: np.ndarray, score: np.ndarray, cls: int, next_id: int):
        idx = idx[score[idx] >= self.lowest_score()]
        bounds = np.flatnonzero(np.diff(dets.frame[idx])) + 1
        state = ClassState(self, cls)
        for chunk in np.split(idx, bounds) if len(idx) else []:
            next_id = state.step(int(dets.frame[chunk[0]]), chunk, dets, score, next_id)
        return state.tracklets(), next_id


def extend_ends(tracks: list[Tracklet], leftovers: list[Tracklet], cost, gate: float,
                max_gap: int, no_after: set[int] | None = None,
                record: list | None = None, no_before: set[int] | None = None) -> set[int]:
    """Join to each confirmed track the leftover tracklet that ends at most ``max_gap``
    frames before it starts (then one that starts after it ends) and whose nearest box
    passes the tracker's gate for uncertain detections against the track's (``cost``,
    ``gate``: the second round's), the closest first, each leftover once; the gap between
    is bridged as the tracker bridges one. A track is only born at a confident detection, so
    the weak detections of the same object just before it (and those after it was lost,
    which round 2 does not give a lost track) are left over, to be judged alone as noise;
    joined, abduction judges them with the track. Returns the ``id()`` of the leftovers
    joined; the tracks are changed in place. Nothing joins after the tracks and leftovers
    whose ``id()`` is in ``no_after``, nor do such leftovers join before a track (a
    stream's: those that may still go on, or whose end is final already; a track that
    joins such a leftover is one then), and nothing before the tracks in ``no_before``.
    ``record`` gets ``(track, leftover, before)`` of each join, in order."""
    joined: set[int] = set()
    free = np.ones(len(leftovers), bool)  # not joined yet
    starts = np.array([u.start for u in leftovers], np.int64)
    ends = np.array([u.end for u in leftovers], np.int64)
    classes = np.array([u.cls for u in leftovers], np.int64)
    by_end, by_start = np.argsort(ends, kind="stable"), np.argsort(starts, kind="stable")
    index = (classes, free, (by_end, ends[by_end]), (by_start, starts[by_start]))
    grew = True
    while grew:  # until no leftover joins: a chain of them is joined piece by piece
        grew = False
        for before in (True, False):
            grew |= _extend(tracks, leftovers, index, cost, gate, max_gap, before, joined,
                            no_after, record, no_before)
    return joined


def _extend(tracks: list[Tracklet], leftovers: list[Tracklet], index, cost, gate: float,
            max_gap: int, before: bool, joined: set[int], no_after: set[int] | None = None,
            record: list | None = None, no_before: set[int] | None = None) -> bool:
    """One pass of ``extend_ends`` on one side of the tracks; whether any leftover joined.
    ``index``: the leftovers' classes, which are still free, and their order by end and by
    start with those frames sorted, so that a track's candidates are found by bisection, not
    by looking at every leftover (a long video has many)."""
    classes, free, (by_end, end_sorted), (by_start, start_sorted) = index
    grew = False
    for t in sorted(tracks, key=lambda x: (x.start, x.id)):
        if not before and no_after is not None and id(t) in no_after:
            continue
        if before and no_before is not None and id(t) in no_before:
            continue
        ti = np.flatnonzero(t.observed)
        near = ti[0] if before else ti[-1]
        best, best_k, best_cost = None, -1, gate
        if before:  # those ending 1..max_gap frames before the track starts
            order, lo, hi = by_end, t.start - max_gap, t.start - 1
            frames = end_sorted
        else:  # those starting 1..max_gap frames after it ends
            order, lo, hi = by_start, t.end + 1, t.end + max_gap
            frames = start_sorted
        near_j = np.sort(order[np.searchsorted(frames, lo):np.searchsorted(frames, hi, side="right")])
        for j in near_j[free[near_j] & (classes[near_j] == t.cls)]:
            u = leftovers[int(j)]
            if before and no_after is not None and id(u) in no_after:
                continue  # it may go on yet, into the track
            ui = np.flatnonzero(u.observed)
            c = float(cost(u.boxes[ui[-1] if before else ui[0]][None], t.boxes[near][None])[0, 0])
            if c <= best_cost:
                best, best_k, best_cost = u, int(j), c
        if best is not None:
            joined.add(id(best))
            free[best_k] = False
            grew = True
            if record is not None:
                record.append((t, best, before))
            if no_after is not None and not before and id(best) in no_after:
                no_after.add(id(t))
            join_into(t, *((best, t) if before else (t, best)))
    return grew


def join_into(t: Tracklet, a: Tracklet, b: Tracklet) -> None:
    """Make ``t`` tracklet ``a`` followed by ``b`` (which starts after ``a`` ends), the gap
    between bridged as the tracker bridges one."""
    k = b.start - a.end - 1
    t.boxes = np.r_[a.boxes, interpolate_boxes(a.boxes[-1], b.boxes[0], k).reshape(-1, 4), b.boxes]
    t.frames = np.arange(a.start, b.end + 1)
    t.conf = np.r_[a.conf, np.zeros(k), b.conf]
    t.observed = np.r_[a.observed, np.zeros(k, bool), b.observed]
    t.det_index = np.r_[a.det_index, np.full(k, -1, np.int64), b.det_index]


def refill_gaps(tracklets: list[Tracklet], dets: Boxes, idx: np.ndarray, min_iou: float) -> int:
    """Give the gaps a track bridged the detections no track took there: where a row of
    ``idx`` (one the tracker could have used) overlaps the box interpolated between the gap's
    two ends by ``min_iou``, it becomes the track's observation in that frame (greedily by
    IoU, each detection once). The online tracker predicted those frames with a Kalman filter
    from one side only and missed them (a person half hidden or drifting); seen from both
    ends of the gap the path is known. A gap with a detection in it is two gaps, which is what
    abduction should explain (an object hidden by one person, then by another). Returns the
    number of frames filled."""
    used = np.concatenate([t.det_index for t in tracklets] + [np.zeros(0, np.int64)])
    free = np.setdiff1d(idx, used[used >= 0])
    if not len(free):
        return 0
    order = np.argsort(dets.frame[free], kind="stable")
    free = free[order]
    ff = dets.frame[free]
    cand = []  # (iou, track index, position in track, detection row)
    for k, t in enumerate(tracklets):
        obs = np.flatnonzero(t.observed)
        for a, b in zip(obs, obs[1:]):
            if b - a < 2:
                continue
            lo, hi = np.searchsorted(ff, t.frames[a] + 1), np.searchsorted(ff, t.frames[b])
            if lo == hi:
                continue
            rows = free[lo:hi]
            pos = dets.frame[rows] - t.start
            # the bridged boxes are the path interpolated between the gap's ends already
            iou = box_iou(dets.box[rows], t.boxes[pos])
            cand += [(float(v), k, int(q), int(r)) for v, q, r in zip(iou, pos, rows) if v >= min_iou]
    taken, touched = set(), set()
    for v, k, q, r in sorted(cand, reverse=True):
        t = tracklets[k]
        if r in taken or t.observed[q]:
            continue
        t.boxes[q], t.conf[q], t.observed[q], t.det_index[q] = dets.box[r], dets.conf[r], True, r
        taken.add(r)
        touched.add(k)
    # the frames still unseen: redrawn between their new ends (facts, occluder geometry and
    # the written tracks read them)
    for k in touched:
        t = tracklets[k]
        obs = np.flatnonzero(t.observed)
        for c in range(4):
            t.boxes[:, c] = np.interp(np.arange(len(t)), obs, t.boxes[obs, c])
    return len(taken)


def not_duplicates(dets: Boxes, rest: np.ndarray, used: np.ndarray, max_iou: float = 0.3) -> np.ndarray:
    """The rows of ``rest`` that overlap no used detection of their frame by more than
    ``max_iou``: a second response to a tracked object is not a leftover worth tracking."""
    if len(rest) == 0 or len(used) == 0:
        return rest
    keep = np.ones(len(rest), bool)
    order = np.argsort(dets.frame[used], kind="stable")
    uf = dets.frame[used][order]
    for n, r in enumerate(rest):
        a, b = np.searchsorted(uf, dets.frame[r]), np.searchsorted(uf, dets.frame[r], side="right")
        if b > a and iou_matrix(dets.box[r][None], dets.box[used[order[a:b]]]).max() > max_iou:
            keep[n] = False
    return rest[keep]


class ClassState:
    """The live and finished tracks of one class; :meth:`step` takes one frame's detections.

    ``Tracker.run`` feeds it a whole table; online use (``vxp.windowing.OnlineExplainer``)
    feeds it frame by frame as detections arrive."""

    def __init__(self, tracker: Tracker, cls: int):
        self.tracker, self.cfg, self.cls = tracker, tracker.cfg, cls
        self.live: list[_Track] = []
        #: the tracklets of finished tracks, made once as they finish (a stream asks for them
        #: every step), with the frame each finished in (non-decreasing): a track finished
        #: before frame f ended before it, so a stream's recent tracks are found without
        #: scanning its whole past
        self.done: list[Tracklet] = []
        self.finished_at: list[int] = []

    def step(self, frame: int, chunk: np.ndarray, dets: Boxes, score: np.ndarray, next_id: int) -> int:
        """Associate the rows ``chunk`` of ``dets`` (all in ``frame``); returns the next free id."""
        cfg, cost = self.cfg, self.tracker._cost
        boxes = dets.box[chunk]
        high = score[chunk] >= cfg.min_conf
        # frames a track was not matched in since its last update; too many: removed
        for t in self.live:
            t.lost = frame - t.frames[-1] - 1
            if t.lost > cfg.max_lost:
                t.state = State.REMOVED
        self._retire(frame)
        live = self.live
        preds = np.array([t.predict(frame) for t in live]).reshape(-1, 4)
        unmatched_t = list(range(len(live)))
        hi = np.flatnonzero(high)
        lo = np.flatnonzero(~high)
        # round 1: confident detections against confirmed and lost tracks
        est = [i for i in unmatched_t if live[i].state is not State.TENTATIVE]
        matched_d: set[int] = set()
        for r, k in _match(cost(preds[est], boxes[hi]), cfg.gate):
            t, d = live[est[r]], hi[k]
            t.update(frame, boxes[d], float(dets.conf[chunk[d]]), int(chunk[d]))
            unmatched_t.remove(est[r])
            matched_d.add(d)
        # round 2: uncertain detections only continue confirmed tracks seen last frame (a
        # lost track takes none: ByteTrack's rule)
        est = [i for i in unmatched_t if live[i].state is not State.TENTATIVE
               and live[i].lost == 0]
        for r, k in _match(cost(preds[est], boxes[lo]), cfg.low_gate):
            t, d = live[est[r]], lo[k]
            t.update(frame, boxes[d], float(dets.conf[chunk[d]]), int(chunk[d]))
            unmatched_t.remove(est[r])
        # round 3: tentative tracks against the confident detections left
        rest = [d for d in hi if d not in matched_d]
        tent = [i for i in unmatched_t if live[i].state is State.TENTATIVE]
        for r, k in _match(cost(preds[tent], boxes[rest]), cfg.gate):
            t, d = live[tent[r]], rest[k]
            t.update(frame, boxes[d], float(dets.conf[chunk[d]]), int(chunk[d]))
            unmatched_t.remove(tent[r])
            matched_d.add(int(d))
        # unmatched tracks: tentative ones die, confirmed ones become lost
        for i in unmatched_t:
            t = live[i]
            t.state = State.REMOVED if t.state is State.TENTATIVE else State.LOST
        for d in hi:
            if d not in matched_d:
                live.append(_Track(next_id, frame, boxes[d], float(dets.conf[chunk[d]]),
                                   int(chunk[d]), self.cls, cfg))
                next_id += 1
        self._retire(frame)
        return next_id

    def _retire(self, frame: int) -> None:
        for t in self.live:
            if t.state is State.REMOVED:
                self.done.append(t.tracklet())
                self.finished_at.append(frame)
        self.live = [t for t in self.live if t.state is not State.REMOVED]

    def tracklets(self, since: int | None = None) -> list[Tracklet]:
        """Every track's tracklet so far (``since``: those ending at that frame or later), in
        id order."""
        first = 0 if since is None else bisect.bisect_left(self.finished_at, since)
        out = self.done[first:] + [t.tracklet() for t in self.live]
        if since is not None:
            out = [t for t in out if t.end >= since]
        out.sort(key=lambda t: t.id)
        return out if self.cfg.keep_tentative else [t for t in out if t.confirmed]

    def used_in(self, frame: int) -> list[int]:
        """The detection rows the live tracks took in ``frame`` (the latest stepped)."""
        return [t.det[-1] for t in self.live if t.frames[-1] == frame]

    def count(self) -> int:
        """How many tracks (finished or live) there are so far."""
        return len(self.done) + len(self.live)


def chains(items, links) -> list[list]:
    """Maximal chains along ``links`` ((a, b): b follows a, at most one each way), one per
    item of ``items`` that follows nothing, in the order of ``items``."""
    succ = dict(links)
    has_pred = set(succ.values())
    out = []
    for t in items:
        if t in has_pred:
            continue
        chain = [t]
        while chain[-1] in succ:
            chain.append(succ[chain[-1]])
        out.append(chain)
    return out
