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

import enum
from dataclasses import dataclass, replace

import numpy as np
from filterpy.kalman import KalmanFilter
from scipy.optimize import linear_sum_assignment

from vxp.confidence import detections_scale
from vxp.errors import VxpError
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
    #: a piece ``split_tracklets`` began where its tracker track's boxes jumped to it from
    #: another object's (``jump_cuts``): the tracker's continuation into it is suspect
    jumped: bool = False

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


def interpolate_boxes(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """The ``n`` boxes strictly between box ``a`` and box ``b`` (``n + 1`` frames apart),
    linearly: what the tracker, the facts and the corrected tracks put in a gap."""
    w = (np.arange(1, n + 1) / (n + 1))[:, None]
    return (1 - w) * a + w * b


def box_intersection(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Intersection areas of boxes ``a`` and ``b`` (ltwh in the last axis), broadcast."""
    iw = np.minimum(a[..., 0] + a[..., 2], b[..., 0] + b[..., 2]) - np.maximum(a[..., 0], b[..., 0])
    ih = np.minimum(a[..., 1] + a[..., 3], b[..., 1] + b[..., 3]) - np.maximum(a[..., 1], b[..., 1])
    return np.clip(iw, 0, None) * np.clip(ih, 0, None)


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of boxes ``a`` and ``b`` (ltwh in the last axis), broadcast."""
    inter = box_intersection(a, b)
    return inter / np.maximum(a[..., 2] * a[..., 3] + b[..., 2] * b[..., 3] - inter, 1e-9)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in ``a`` (n,4 ltwh) with every box in ``b`` (m,4)."""
    return box_iou(a[:, None], b[None])


def centre_cost(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Centre distance divided by the mean height of the two boxes."""
    ac = a[:, :2] + a[:, 2:] / 2
    bc = b[:, :2] + b[:, 2:] / 2
    d = np.linalg.norm(ac[:, None] - bc[None], axis=2)
    return d / ((a[:, 3][:, None] + b[:, 3][None]) / 2)


class _Track:
    """A live track: its Kalman filter, state and history."""

    __slots__ = ("id", "kf", "state", "hits", "lost", "frames", "boxes", "conf", "det", "cls",
                 "cfg", "kf_frame")

    def __init__(self, tid: int, frame: int, box: np.ndarray, conf: float, det: int, cls: int,
                 cfg: TrackerConfig):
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
        self.kf.update(_to_z(box), R=np.diag(np.full(4, r)))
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


def _to_z(box: np.ndarray) -> np.ndarray:
    return np.array([box[0] + box[2] / 2, box[1] + box[3] / 2, box[2], box[3]])


def _to_box(z: np.ndarray) -> np.ndarray:
    w, h = max(z[2], 1.0), max(z[3], 1.0)
    return np.array([z[0] - w / 2, z[1] - h / 2, w, h])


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
                refill_gaps(tl, dets, idx[score[idx] >= self._low()], self.cfg.refill_gaps)
            out.extend(tl)
            if self.cfg.leftovers:
                used = np.concatenate([t.det_index for t in tl] + [np.zeros(0, np.int64)])
                rest = _not_duplicates(dets, np.setdiff1d(idx, used[used >= 0]), used[used >= 0])
                again = Tracker(replace(self.cfg, min_conf=0.0, low_conf=None,
                                        keep_tentative=True, leftovers=False))
                tl, next_id = again._run_class(dets, rest, score, int(c), next_id)
                for t in tl:
                    t.unsure = True
                out.extend(tl)
        out.sort(key=lambda t: t.id)
        for n, t in enumerate(out, 1):  # ids 1..n: dropped tentative tracks leave no holes
            t.id = n
        return out

    def _low(self) -> float:
        """The lowest score a detection may have to take part at all."""
        cfg = self.cfg
        return cfg.min_conf if cfg.low_conf is None else min(cfg.low_conf, cfg.min_conf)

    def _run_class(self, dets: Boxes, idx: np.ndarray, score: np.ndarray, cls: int, next_id: int):
        idx = idx[score[idx] >= self._low()]
        bounds = np.flatnonzero(np.diff(dets.frame[idx])) + 1
        state = ClassState(self, cls)
        for chunk in np.split(idx, bounds) if len(idx) else []:
            next_id = state.step(int(dets.frame[chunk[0]]), chunk, dets, score, next_id)
        return state.tracklets(), next_id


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


def _not_duplicates(dets: Boxes, rest: np.ndarray, used: np.ndarray, max_iou: float = 0.3) -> np.ndarray:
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
        self.done: list[_Track] = []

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
        self._retire()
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
            matched_d.add(d)
        # unmatched tracks: tentative ones die, confirmed ones become lost
        for i in unmatched_t:
            t = live[i]
            t.state = State.REMOVED if t.state is State.TENTATIVE else State.LOST
        for d in hi:
            if d not in matched_d:
                live.append(_Track(next_id, frame, boxes[d], float(dets.conf[chunk[d]]),
                                   int(chunk[d]), self.cls, cfg))
                next_id += 1
        self._retire()
        return next_id

    def _retire(self) -> None:
        self.done.extend(t for t in self.live if t.state is State.REMOVED)
        self.live = [t for t in self.live if t.state is not State.REMOVED]

    def tracklets(self) -> list[Tracklet]:
        out = sorted(self.done + self.live, key=lambda t: t.id)
        tl = [t.tracklet() for t in out]
        return tl if self.cfg.keep_tentative else [t for t in tl if t.confirmed]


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
    for k, fs in cuts.items():
        kept: list[int] = []
        for f in sorted(set(fs)):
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
        obs = np.flatnonzero(t.observed)
        if t.unsure or len(obs) < 3:
            continue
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
            continue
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
                    left_behind(i, planned[0], v, int(t.frames[k])):
                cuts.setdefault(i, []).append(int(t.frames[k]))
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
