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

    CHOICES = {"confidence": ("raw", "rank"), "cost": ("iou", "centre")}

    min_conf: float = 0.0  #: detections at or above this start and continue tracks
    low_conf: float | None = None  #: detections in [low_conf, min_conf) only continue tracks
    confidence: str = "raw"  #: "raw" or "rank" (thresholds on the per-sequence rank in 0..1)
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
    low_lost: int = 0  #: uncertain detections also continue tracks lost up to this many frames
    write_bridged: bool = True  #: results include the gap frames a track bridged (predicted)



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


def rank_confidence(conf: np.ndarray, cls: np.ndarray | None = None) -> np.ndarray:
    """Each confidence's rank in its sequence (within its class, if ``cls`` is given), in
    (0, 1]: a scale-free confidence.

    ACF scores are unbounded, Faster R-CNN's lie in 0..1; thresholds on ranks mean the same
    for both. Classes are ranked apart because their detectors' scales differ too (the faces
    domain's HOG people and Haar faces).
    """
    if cls is not None and len(conf):
        out = np.empty(len(conf))
        for c in np.unique(cls):
            m = cls == c
            out[m] = rank_confidence(conf[m])
        return out
    if len(conf) == 0:
        return conf.astype(np.float64)
    order = np.argsort(conf, kind="stable")
    ranks = np.empty(len(conf))
    ranks[order] = np.arange(1, len(conf) + 1) / len(conf)
    # ties share their highest rank, so equal scores are treated equally
    uniq, inv = np.unique(conf, return_inverse=True)
    best = np.zeros(len(uniq))
    np.maximum.at(best, inv, ranks)
    return best[inv]


def box_intersection(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Intersection areas of boxes ``a`` and ``b`` (ltwh in the last axis), broadcast."""
    iw = np.minimum(a[..., 0] + a[..., 2], b[..., 0] + b[..., 2]) - np.maximum(a[..., 0], b[..., 0])
    ih = np.minimum(a[..., 1] + a[..., 3], b[..., 1] + b[..., 3]) - np.maximum(a[..., 1], b[..., 1])
    return np.clip(iw, 0, None) * np.clip(ih, 0, None)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in ``a`` (n,4 ltwh) with every box in ``b`` (m,4)."""
    inter = box_intersection(a[:, None], b[None])
    union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None] - inter
    return inter / np.maximum(union, 1e-9)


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
        while self.kf_frame < frame:
            h = max(self.kf.x[3, 0], 1.0)
            q = np.r_[np.full(4, (self.cfg.std_pos * h) ** 2), np.full(4, (self.cfg.std_vel * h) ** 2)]
            if self.kf.x[2, 0] + self.kf.x[6, 0] <= 1 or self.kf.x[3, 0] + self.kf.x[7, 0] <= 1:
                self.kf.x[6:, 0] = 0  # never let the size shrink through zero
            self.kf.predict(Q=np.diag(q))
            self.kf_frame += 1
        return _to_box(self.kf.x[:4, 0])

    def update(self, frame: int, box: np.ndarray, conf: float, det: int) -> None:
        r = (self.cfg.std_pos * box[3]) ** 2
        self.kf.update(_to_z(box), R=np.diag(np.full(4, r)))
        # bridge a gap with the filter's predictions, marked as predicted
        last = self.frames[-1]
        if frame - last > 1:
            a, b = self.boxes[-1], box
            for k, f in enumerate(range(last + 1, frame), 1):
                # linear between the anchors: the filter's forward-only predictions drift
                w = k / (frame - last)
                self.frames.append(f)
                self.boxes.append((1 - w) * a + w * b)
                self.conf.append(0.0)
                self.det.append(-1)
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


def _to_z(box: np.ndarray) -> np.ndarray:
    return np.array([box[0] + box[2] / 2, box[1] + box[3] / 2, box[2], box[3]])


def _to_box(z: np.ndarray) -> np.ndarray:
    w, h = max(z[2], 1.0), max(z[3], 1.0)
    return np.array([z[0] - w / 2, z[1] - h / 2, w, h])


def _match(cost: np.ndarray, gate: float) -> list[tuple[int, int]]:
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
        """The confidences the thresholds apply to (raw, or ranks in the sequence)."""
        return rank_confidence(dets.conf, dets.cls) if self.cfg.confidence == "rank" else dets.conf

    def run(self, dets: Boxes, classes: list[int] | None = None) -> list[Tracklet]:
        """Track every class (or those in ``classes``) separately; tracklets ordered by id."""
        out: list[Tracklet] = []
        score = self.scores(dets)
        next_id = 1
        for c in np.unique(dets.cls):
            if classes is not None and c not in classes:
                continue
            idx = np.flatnonzero(dets.cls == c)
            tl, next_id = self._run_class(dets, idx, score, int(c), next_id)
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

    def _run_class(self, dets: Boxes, idx: np.ndarray, score: np.ndarray, cls: int, next_id: int):
        cfg = self.cfg
        low = cfg.min_conf if cfg.low_conf is None else min(cfg.low_conf, cfg.min_conf)
        idx = idx[score[idx] >= low]
        bounds = np.flatnonzero(np.diff(dets.frame[idx])) + 1
        state = ClassState(self, cls)
        for chunk in np.split(idx, bounds) if len(idx) else []:
            next_id = state.step(int(dets.frame[chunk[0]]), chunk, dets, score, next_id)
        return state.tracklets(), next_id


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
        # round 2: uncertain detections only continue confirmed tracks seen last frame (or
        # lost for at most low_lost frames)
        est = [i for i in unmatched_t if live[i].state is not State.TENTATIVE
               and live[i].lost <= cfg.low_lost]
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


def split_at_gaps(tracklets: list[Tracklet], min_gap: int) -> tuple[list[Tracklet], list[tuple[int, int]]]:
    """Cut tracklets where ``min_gap`` or more frames in a row were only predicted.

    Abduction then explains every such gap (occlusion or missed detection) instead of the
    tracker bridging it silently; the tracker's own continuations are returned as
    ``(before, after)`` pairs, a prior for the links. Pieces are renumbered 1..n in order of
    their original track and start, so ids stay deterministic.
    """
    if min_gap <= 0:
        return tracklets, []
    pieces: list[tuple[Tracklet, int, int]] = []  # (track, first index, last index)
    for t in tracklets:
        obs = np.flatnonzero(t.observed)
        if len(obs) == 0:
            continue
        cuts = np.flatnonzero(np.diff(obs) > min_gap)
        starts = np.r_[obs[0], obs[cuts + 1]]
        ends = np.r_[obs[cuts], obs[-1]]
        for a, b in zip(starts, ends):
            pieces.append((t, int(a), int(b)))
    out, links = [], []
    prev_of: dict[int, int] = {}
    for n, (t, a, b) in enumerate(pieces, 1):
        sl = slice(a, b + 1)
        out.append(Tracklet(n, t.frames[sl], t.boxes[sl], t.conf[sl], t.observed[sl],
                            t.det_index[sl], t.cls, t.confirmed, t.unsure))
        if t.id in prev_of:
            links.append((prev_of[t.id], n))
        prev_of[t.id] = n
    return out, links
