"""Stage 3a: the probabilities abduction's costs are made of, estimated per sequence.

Every weak-constraint weight of the encodings is a scaled negative log-probability (or log
likelihood ratio) of the hypothesis it charges, as in the min-cost-flow tracker of Zhang, Li
and Nevatia (CVPR 2008) and in multiple-hypothesis tracking. Nothing here is read from ground
truth: each sequence's own detections and the tracker's own tracks tell

* P(true | score) of every detection (the detector's confidence mixture, ``vxp.confidence``),
  whose log-odds, summed over a track and weighted by ``detection_weight``, are the evidence
  against calling it noise; the scene's ground plane adds its own evidence, weighted by how
  well that sequence's fit holds;
* how far an object strays from constant velocity over k frames (the spread of the tracker's
  own prediction errors at each lag: the innovation covariance, measured), which makes a
  link's motion likelihood;
* how often and for how long the detector misses a tracked object, alone or behind another
  (the gaps the tracker bridged), which makes a gap's cost by cause;
* where tracks start and end, and which way they head there, against where detections are
  (an excess of starts at the border, heading in, is the entries), which makes the priors of
  enters, exits, appears, vanishes and of a start or end being a continuation.

All costs are integers in units of 1/``SCALE`` nat. The estimates are reported in the
explanation (``Explanation.estimates``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from vxp.geometry import box_intersection
from vxp.settings import Settings
from vxp.tracking import Tracklet

#: cost units per nat
SCALE = 10
#: lags (frames) at which the tracker's prediction errors are measured
LAGS = (1, 2, 4, 8, 16, 32, 64)
#: observed frames a velocity is fitted over (before the anchor of a prediction)
FIT_FRAMES = 10
#: a box within this share (per mille) of the image width or height of an edge is at the
#: border (space/borders.lp reads it as border_band/2)
BORDER_PER_MILLE = 20
#: Beta pseudo-counts that pull a rate measured on few events towards its default
PSEUDO = 4.0


@dataclass
class EvidenceConfig(Settings):
    """Abduction's free parameters (domain YAML ``evidence:``); everything else is estimated.

    ``detection_weight``: how much one detection's log-odds count (0..1): a track's
    detections are not independent (a false response that persists), so its evidence is
    less than their sum. ``tracker_weight``: nats the tracker's own association counts in
    favour of a link it made itself (cut apart by vxp), against any other explanation of
    those two tracks' end and start: how much its Kalman-gated, IoU-based choice says.
    ``confidence_clip`` is a definition, not tuned: no detection is taken as surer than 98 %
    either way (a detector's score says no more)."""

    detection_weight: float = 0.5
    confidence_clip: float = 0.02
    tracker_weight: float = 2.0


@dataclass
class Rates:
    """Per-frame detection process of a tracked object, as the tracker's tracks show it."""

    miss_onset: float = 0.05  #: P(a detected frame is followed by a run of misses)
    miss_length: float = 2.0  #: mean length (frames) of a run of misses with no one in front
    occlusion_onset: float = 0.1  #: P(miss run | detected frame with someone in front)
    occlusion_length: float = 10.0  #: mean length of a run of misses with someone in front


@dataclass
class Priors:
    """How often a real object's track starts (or ends) at one of its detections, per cause:
    hazards per detection, as the gap rates are (``Rates``), so that every cause of a start,
    end or gap is weighed on one scale (Zhang, Li and Nevatia's P_entr and P_exit). ``border``
    is per detection in the border band, by the cell of the start (``in``: heading as an
    entry (exit) would, ``out`` the other way, ``unknown``); ``fresh`` per detection
    mid-image (an object appearing or vanishing where no border explains it)."""

    border: dict = field(default_factory=lambda: {"in": 0.05, "out": 0.002, "unknown": 0.02})
    fresh: float = 0.003


def _default_spread(k: np.ndarray, a: float, b: float) -> np.ndarray:
    return np.sqrt(a + b * np.asarray(k, float) ** 2)


@dataclass
class Motion:
    """The spread of an object's box centre (in box heights, per axis) and log height around a
    constant-velocity prediction k frames ahead, measured at the lags ``LAGS``: read between
    them in log-log, before the first at its value, beyond the last growing with k (the
    velocity's error, carried on)."""

    lags: tuple = LAGS
    x: tuple = tuple(_default_spread(np.array(LAGS), 0.05 ** 2, 0.02 ** 2))
    y: tuple = tuple(_default_spread(np.array(LAGS), 0.03 ** 2, 0.01 ** 2))
    h: tuple = tuple(_default_spread(np.array(LAGS), 0.05 ** 2, 0.005 ** 2))
    #: the change of the fitted velocity (heights per frame) from k frames before
    vx: tuple = tuple(_default_spread(np.array(LAGS), 0.004 ** 2, 0.0005 ** 2))
    vy: tuple = tuple(_default_spread(np.array(LAGS), 0.004 ** 2, 0.0005 ** 2))
    speed: float = 0.05  #: spread of velocities (heights per frame), for tracks with none
    log_height: tuple[float, float] = (4.5, 0.5)  #: median and spread of log box heights

    def sigma(self, k, what: str) -> np.ndarray:
        # the logs of the table, made once (a link's motion asks for five spreads)
        logs = self.__dict__.setdefault("_logs", {})
        if what not in logs:
            logs[what] = (np.log(np.asarray(self.lags, float)), np.log(np.asarray(getattr(self, what), float)))
        lags, vals = logs[what]
        lk = np.log(np.maximum(np.asarray(k, float), 1.0))
        out = np.exp(np.interp(lk, lags, vals))
        beyond = lk > lags[-1]
        return np.where(beyond, np.exp(vals[-1] + (lk - lags[-1])), out)


@dataclass
class Density:
    """Where the sequence's boxes are: box centres counted on a grid of cells a median box
    height wide (plus one in each cell, Laplace's rule), as a density per pixel. An object
    that starts somewhere is more likely new where many boxes are (a pavement) than where
    none are: the alternative against which a link's position counts as evidence
    (``link_motion``)."""

    cell: float
    counts: np.ndarray  #: (rows, columns)

    @classmethod
    def of(cls, centres: np.ndarray, heights: np.ndarray, width: int, height: int) -> "Density":
        cell = max(float(np.median(heights)) if len(heights) else 1.0, 1.0)
        nx, ny = max(int(math.ceil(width / cell)), 1), max(int(math.ceil(height / cell)), 1)
        counts = np.ones((ny, nx))
        if len(centres):
            ix = np.clip((centres[:, 0] // cell).astype(int), 0, nx - 1)
            iy = np.clip((centres[:, 1] // cell).astype(int), 0, ny - 1)
            np.add.at(counts, (iy, ix), 1.0)
        return cls(cell, counts)

    def log_pdf(self, x: float, y: float) -> float:
        """log density (per pixel) of a box centre at (x, y)."""
        ny, nx = self.counts.shape
        i = min(max(int(y // self.cell), 0), ny - 1)
        j = min(max(int(x // self.cell), 0), nx - 1)
        return math.log(self.counts[i, j] / self.counts.sum()) - 2 * math.log(self.cell)


@dataclass
class Camera:
    """The image motion all objects share (a camera that pans, turns or shakes), estimated
    from the tracks alone: in each frame, the median shift of the box centres of the
    tracks seen in it and in the frame before (0 with fewer than ``CAMERA_MIN_TRACKS``),
    summed into the image's offset since the start. A static camera's is the detector's jitter and the
    crowd's common motion, which cost nothing to carry. It moves a prediction: an object
    keeps its own velocity (its image velocity less the camera's) and the camera moves on
    as it did (``offset``), so a link across a pan is judged where the object went."""

    frames: np.ndarray  #: (k,) the frames the image shifted at, ascending
    offset: np.ndarray  #: (k, 2) pixels: the image's shift from the start up to each
    length: int = 1  #: frames the estimate spans (the others shifted by nothing)

    @classmethod
    def still(cls) -> "Camera":
        return cls(np.zeros(0, np.int64), np.zeros((0, 2)))

    @classmethod
    def of(cls, tracks: list[Tracklet], first: int, last: int) -> "Camera":
        frames, shifts = [np.zeros(0, np.int64)], [np.zeros((0, 2))]
        for t in tracks:
            ok = t.observed[1:] & t.observed[:-1]
            c = _centres(t)
            frames.append(t.frames[1:][ok])
            shifts.append((c[1:] - c[:-1])[ok])
        f, d = np.concatenate(frames), np.concatenate(shifts)
        keep = (f >= first) & (f <= last)
        f, d = f[keep], d[keep]
        order = np.argsort(f, kind="stable")
        f, d = f[order], d[order]
        at, step = [], []
        cut = np.flatnonzero(np.diff(f)) + 1
        for lo, hi in zip(np.r_[0, cut], np.r_[cut, len(f)]):
            if hi - lo >= CAMERA_MIN_TRACKS:
                at.append(int(f[lo]))
                step.append(np.median(d[lo:hi], axis=0))
        # sparse in frames: a video's frame numbers may run to 10^9 with few of them used
        return cls(np.array(at, np.int64), np.cumsum(np.array(step).reshape(-1, 2), axis=0),
                   max(last - first + 1, 1))

    @property
    def is_still(self) -> bool:
        return not self.offset.any()

    def at(self, f) -> np.ndarray:
        """The image's shift (px) from the start up to frame(s) f."""
        f = np.asarray(f, np.int64)
        if not len(self.frames):
            return np.zeros((*f.shape, 2))
        i = np.searchsorted(self.frames, f, side="right") - 1
        return np.where((i >= 0)[..., None], self.offset[np.maximum(i, 0)], 0.0)

    def velocity(self, f) -> np.ndarray:
        """The camera's image velocity (px/frame) over the ``FIT_FRAMES`` frames up to f."""
        return (self.at(f) - self.at(np.asarray(f) - FIT_FRAMES)) / FIT_FRAMES

    def predict(self, centre, v, f1, f2) -> np.ndarray:
        """Where an object at ``centre`` in frame f1 moving at image velocity ``v`` is in
        frame f2 (arrays broadcast: one row per pair)."""
        g = np.asarray(f2) - np.asarray(f1)
        return (np.asarray(centre) + (np.asarray(v) - self.velocity(f1)) * np.asarray(g)[..., None]
                + self.at(f2) - self.at(f1))

    def moved(self) -> float:
        """Median image shift per frame (px): what the report says of the camera."""
        d = np.diff(np.r_[np.zeros((1, 2)), self.offset], axis=0)
        mags = np.hypot(d[:, 0], d[:, 1])
        still = self.length - len(mags)  # frames with no shift
        if still > len(mags):
            return 0.0
        return float(np.median(np.r_[np.zeros(max(still, 0)), mags]))


#: tracks seen in two frames running whose median shift is the camera's
CAMERA_MIN_TRACKS = 5


@dataclass
class SequenceModel:
    """What one sequence's observations say, for the costs (per class of object)."""

    width: int
    height: int
    rates: dict[int, Rates] = field(default_factory=dict)
    starts: dict[int, Priors] = field(default_factory=dict)
    ends: dict[int, Priors] = field(default_factory=dict)
    motion: dict[int, Motion] = field(default_factory=dict)
    #: per class: (a, b, sigma, weight) of the ground plane, log h = log(a y + b) +- sigma;
    #: weight in 0..1 is how well that sequence's fit holds (its R^2)
    plane: dict[int, tuple[float, float, float, float]] = field(default_factory=dict)
    #: per class: where its boxes are (the position a new object is likely to start at)
    where: dict[int, Density] = field(default_factory=dict)
    camera: Camera = field(default_factory=Camera.still)
    config: EvidenceConfig = field(default_factory=EvidenceConfig)
    #: what the windows that see a track (or a gap) would each work out again: its
    #: evidence, a link's motion, the leftovers on a gap's path (``facts``)
    memo: dict = field(default_factory=dict, repr=False, compare=False)

    def remember(self, key, make):
        """``make()``, worked out once per ``key`` for all the windows that ask
        (``functools.cache`` would key on the arguments, which are arrays here)."""
        if key not in self.memo:
            self.memo[key] = make()
        return self.memo[key]

    def report(self) -> dict:
        """The estimates, for the explanation JSON (probabilities and spreads)."""
        def r(x):
            return round(float(x), 4)
        return {str(c): {"rates": {k: r(v) for k, v in asdict(self.rates.get(c, Rates())).items()},
                         "starts": {"border": {k: r(v) for k, v in self.starts.get(c, Priors()).border.items()},
                                    "fresh": r(self.starts.get(c, Priors()).fresh)},
                         "ends": {"border": {k: r(v) for k, v in self.ends.get(c, Priors()).border.items()},
                                  "fresh": r(self.ends.get(c, Priors()).fresh)},
                         "motion_spread": {"lags": list(m.lags), "x": [r(v) for v in m.x],
                                           "y": [r(v) for v in m.y], "log_height": [r(v) for v in m.h],
                                           "velocity_x": [r(v) for v in m.vx],
                                           "velocity_y": [r(v) for v in m.vy]}
                         if (m := self.motion.get(c)) else None,
                         "ground_plane_weight": r(self.plane[c][3]) if c in self.plane else 0.0,
                         "camera_shift_px_per_frame": r(self.camera.moved())}
                for c in sorted(set(self.rates) | set(self.motion) | set(self.starts))}

    def band(self) -> tuple[int, int]:
        """The border band in pixels (x, y)."""
        return (self.width * BORDER_PER_MILLE // 1000 + 1, self.height * BORDER_PER_MILLE // 1000 + 1)


def nats(x: float) -> int:
    """A cost in nats as the integer the encodings add up."""
    return int(round(SCALE * x))


def _centres(t: Tracklet) -> np.ndarray:
    return t.boxes[:, :2] + t.boxes[:, 2:] / 2


def _fit_v(frames: np.ndarray, c: np.ndarray) -> np.ndarray:
    f = frames - frames.mean()
    d = float((f * f).sum())
    return (f[:, None] * (c - c.mean(0))).sum(0) / d if d > 0 else np.zeros(2)


def _window_velocities(frames: np.ndarray, c: np.ndarray, n: int) -> np.ndarray:
    """``_fit_v`` over every window of ``n`` consecutive rows at once (row e: the window
    ending there; rows before n - 1: nan), by running sums, frames counted from the first."""
    f = frames - frames[0]
    s1, s2 = (np.cumsum(np.r_[0.0, x]) for x in (f, f * f))
    sc = np.cumsum(np.r_[np.zeros((1, 2)), c], 0)
    sfc = np.cumsum(np.r_[np.zeros((1, 2)), f[:, None] * c], 0)
    out = np.full((len(f), 2), np.nan)
    if len(f) < n:
        return out
    a, b = np.arange(len(f) - n + 1), np.arange(n, len(f) + 1)
    w1, w2 = s1[b] - s1[a], s2[b] - s2[a]
    wc, wfc = sc[b] - sc[a], sfc[b] - sfc[a]
    d = w2 - w1 * w1 / n
    with np.errstate(invalid="ignore", divide="ignore"):
        v = (wfc - w1[:, None] * wc / n) / d[:, None]
    out[n - 1:] = np.where((d > 1e-9)[:, None], v, 0.0)
    return out


def _spread(x: list[float]) -> float:
    """The scale of the errors' core: their median absolute value over the normal's (0.6745
    sigma), robust to the heavy tails that ``T_DOF`` models; but at least half of what their
    mean absolute value says, for detectors whose boxes come in steps (most errors exactly
    0: ACF's heights), where the median says nothing."""
    a = np.abs(np.asarray(x, float))
    return max(float(np.median(a)) / 0.6745, 0.5 * float(a.mean()) * math.sqrt(math.pi / 2))


#: degrees of freedom of the Student t that prediction errors follow on each axis: people
#: turn, stop and start, so their errors have heavy tails (a Gaussian would make a link 10
#: spreads off cost 50 nats; the t 7)
T_DOF = 3.0
#: log of the t's density at 0 (scale 1)
_T_PEAK = math.lgamma((T_DOF + 1) / 2) - math.lgamma(T_DOF / 2) - 0.5 * math.log(T_DOF * math.pi)


def t_log_density(z: float) -> float:
    """log of the Student t density (``T_DOF``, scale 1) at z."""
    return _T_PEAK - (T_DOF + 1) / 2 * math.log1p(z * z / T_DOF)


def estimate_motion(tracks: list[Tracklet], heights: np.ndarray, camera: Camera | None = None) -> Motion:
    """The tracker's own prediction errors at each lag of ``LAGS``: a velocity fitted on
    ``FIT_FRAMES`` observed frames, carried k frames on (with the ``camera``), against the
    box seen there."""
    cam = camera if camera is not None and not camera.is_still else None
    errs: dict[int, list[tuple[float, float, float]]] = {k: [] for k in LAGS}
    dvs: dict[int, list[tuple[float, float]]] = {k: [] for k in LAGS}
    speeds = []
    for t in tracks:
        obs = np.flatnonzero(t.observed)
        if len(obs) < FIT_FRAMES + 2:
            continue
        c, h, fr = _centres(t), t.boxes[:, 3], t.frames
        # the camera at each frame of the track: its offset and velocity
        off = cam.at(fr) if cam else np.zeros((len(t), 2))
        cv = cam.velocity(fr) if cam else np.zeros((len(t), 2))
        where = np.full(len(t), -1, np.int64)  # each observed frame's place among them
        where[obs] = np.arange(len(obs))
        # the velocity fitted on the FIT_FRAMES observed frames ending at each observed frame
        fitted = _window_velocities(fr[obs].astype(float), c[obs], FIT_FRAMES)
        n = np.arange(FIT_FRAMES - 1, len(obs) - 1, 5)  # anchors every 5 observed frames
        n = n[fr[obs[n]] - fr[obs[n - FIT_FRAMES + 1]] <= 2 * FIT_FRAMES]
        if not len(n):
            continue
        i = obs[n]
        own = fitted[n] - cv[i]  # the object's velocity, the camera's taken off
        speeds.extend(np.hypot(own[:, 0] / h[i], own[:, 1] / h[i]).tolist())
        for k in LAGS:
            j = i + k
            ok = j < len(t)
            ok[ok] = t.observed[j[ok]]
            if not ok.any():
                continue
            ik, jk, vk = i[ok], j[ok], own[ok]
            e = (c[ik] + vk * k + off[jk] - off[ik] - c[jk]) / h[ik][:, None]
            errs[k].extend(zip(e[:, 0].tolist(), e[:, 1].tolist(), np.log(h[jk] / h[ik]).tolist()))
            p = where[jk]
            end = p + FIT_FRAMES - 1
            full = end < len(obs)
            full[full] = fr[obs[end[full]]] - fr[obs[p[full]]] <= 2 * FIT_FRAMES
            if full.any():
                later = fitted[end[full]] - cv[obs[end[full]]]
                dv = (later - vk[full]) / h[ik[full]][:, None]
                dvs[k].extend(zip(dv[:, 0].tolist(), dv[:, 1].tolist()))
    m = Motion()
    got = [k for k in LAGS if len(errs[k]) >= 20]
    if got:
        lags = tuple(got)
        # no spread below a box's resolution: 1 % of its height
        table: dict[str, list[float]] = {
            w: [max(_spread([e[col] for e in errs[k]]), 0.01) for k in got]
            for w, col in (("x", 0), ("y", 1), ("h", 2))}
        # a spread never shrinks with the lag (few long-lag samples must not say otherwise)
        for w, col in (("vx", 0), ("vy", 1)):
            table[w] = [max(_spread([e[col] for e in dvs[k]]), 0.001) if len(dvs[k]) >= 20
                        else float(getattr(Motion(), w)[LAGS.index(k)]) for k in got]
        grown = {w: tuple(float(x) for x in np.maximum.accumulate(v)) for w, v in table.items()}
        m = Motion(lags=lags, x=grown["x"], y=grown["y"], h=grown["h"], vx=grown["vx"],
                   vy=grown["vy"])
    if len(speeds) >= 20:
        m.speed = max(_spread(speeds), 0.005)
    if len(heights) >= 20:
        lh = np.log(heights)
        m.log_height = (float(np.median(lh)), max(_spread(list(lh - np.median(lh))), 0.05))
    return m


def _covered(box: np.ndarray, others: np.ndarray) -> float:
    """The largest share of ``box`` one of ``others`` (n,4) covers."""
    if not len(others):
        return 0.0
    inter = box_intersection(box[None], others)
    return float(inter.max() / max(box[2] * box[3], 1e-9))


def estimate_rates(tracks: list[Tracklet]) -> Rates:
    """Runs of misses inside the tracker's confirmed tracks: how often one begins after a
    detected frame and how long it lasts, apart for runs with another track in front (at
    least half the hidden box covered at the run's middle frame)."""
    by_frame: dict[int, list[tuple[int, np.ndarray]]] = {}
    for k, t in enumerate(tracks):
        for f, b in zip(t.frames, t.boxes):
            by_frame.setdefault(int(f), []).append((k, b))

    def others(k: int, f: int) -> np.ndarray:
        return np.array([b for u, b in by_frame.get(f, []) if u != k]).reshape(-1, 4)

    det_runs: list = []
    occ_runs: list = []
    frames_alone = frames_behind = 0
    for k, t in enumerate(tracks):
        obs = np.flatnonzero(t.observed)
        # a detected frame is "behind" someone when another track covers a quarter of it
        for i in obs[::3]:  # every third: a fair sample at a third of the cost
            if _covered(t.boxes[i], others(k, int(t.frames[i]))) >= 0.25:
                frames_behind += 3
            else:
                frames_alone += 3
        for a, b in zip(obs, obs[1:]):
            n = int(b - a - 1)
            if n <= 0:
                continue
            mid = (a + b) // 2
            (occ_runs if _covered(t.boxes[mid], others(k, int(t.frames[mid]))) >= 0.5
             else det_runs).append(n)
    d = Rates()

    def rate(events: int, trials: int, prior: float) -> float:
        return (events + PSEUDO * prior) / (trials + PSEUDO)

    def length(runs: list[int], prior: float) -> float:
        return (sum(runs) + PSEUDO * prior) / (len(runs) + PSEUDO)

    return Rates(miss_onset=float(np.clip(rate(len(det_runs), frames_alone, d.miss_onset), 1e-3, 0.5)),
                 miss_length=float(np.clip(length(det_runs, d.miss_length), 1.05, 500)),
                 occlusion_onset=float(np.clip(rate(len(occ_runs), frames_behind, d.occlusion_onset),
                                               1e-3, 0.9)),
                 occlusion_length=float(np.clip(length(occ_runs, d.occlusion_length), 1.05, 500)))


BORDERS = ("left", "right", "top", "bottom")


def _border_flags(boxes: np.ndarray, w: int, h: int, band: tuple[int, int]) -> np.ndarray:
    """(n, 4) for (n, 4) boxes: whether each box's interior meets the strip of each border
    (``BORDERS``), as space/borders.lp decides it on the integer box the facts give
    (``facts._ibox``: rounded half to even, as Python's ``round``)."""
    x1, y1 = np.round(boxes[:, 0]), np.round(boxes[:, 1])
    x2 = np.maximum(np.round(boxes[:, 0] + boxes[:, 2]), x1 + 1)
    y2 = np.maximum(np.round(boxes[:, 1] + boxes[:, 3]), y1 + 1)
    return np.stack([x1 < band[0], x2 > w - band[0], y1 < band[1], y2 > h - band[1]], 1)


def _at_border(box: np.ndarray, w: int, h: int, band: tuple[int, int]) -> list[str]:
    """The borders whose strip the box's interior meets."""
    return [b for b, f in zip(BORDERS, _border_flags(box[None], w, h, band)[0]) if f]


#: a velocity (px/frame) pointing out through each border is positive along this axis
OUTWARD = {"left": (0, -1), "right": (0, 1), "top": (1, -1), "bottom": (1, 1)}


def cell(box: np.ndarray, v: np.ndarray | None, side: str, w: int, h: int,
         band: tuple[int, int]) -> str:
    """Where a start (``side`` "start") or end lies: "mid", or at the border with the
    track heading the way an entry (exit) would ("in"), the other way ("out"), or
    "unknown"."""
    borders = _at_border(box, w, h, band)
    if not borders:
        return "mid"
    if v is None or not np.isfinite(v).all():
        return "unknown"
    outward = [s * v[a] for a, s in (OUTWARD[b] for b in borders)]
    moving_out = max(outward) > 0
    if side == "start":
        return "out" if moving_out and min(outward) > 0 else "in"
    return "in" if moving_out else "out"


def estimate_priors(tracks: list[Tracklet], side: str, first: int, last: int, w: int, h: int,
                    band: tuple[int, int], band_share: float, fresh: float) -> Priors:
    """Hazards of entries (exits) and of appearing (vanishing), per detection, from where the
    tracker's confirmed tracks start (end) and where their detections lie: continuations,
    and new objects seen mid-image, start where detections are (``band_share`` of them at
    the border, heading either way), entries at the border heading in; their excess there is
    the entries. ``fresh`` is the measured share of new objects among the starts mid-image
    (``facts.fresh_shares``)."""
    n = {"mid": 0, "in": 0, "out": 0, "unknown": 0}
    dets_band = dets_mid = 0
    for t in tracks:
        obs = np.flatnonzero(t.observed)
        at = int(_border_flags(t.boxes[obs], w, h, band).any(1).sum())
        dets_band += at
        dets_mid += len(obs) - at
        f = t.start if side == "start" else t.end
        if f <= first or f >= last:
            continue
        pick = obs[:FIT_FRAMES] if side == "start" else obs[-FIT_FRAMES:]
        v = _fit_v(t.frames[pick].astype(float), _centres(t)[pick]) if len(pick) >= 3 else None
        n[cell(t.boxes[0] if side == "start" else t.boxes[-1], v, side, w, h, band)] += 1
    d = Priors()
    share = min(max(band_share, 0.02), 0.9)
    inner = n["mid"] / (1 - share)  # continuations and new objects, in all cells
    at = n["in"] + n["out"] + n["unknown"]
    known = (n["in"] + n["out"]) / at if at else 0.5
    # those at the border head either way alike; an entry (exit) heads in (out)
    expected = {"in": inner * share * known / 2, "out": inner * share * known / 2,
                "unknown": inner * share * (1 - known)}
    entries = {c: max(n[c] - expected[c], 0.0) for c in ("in", "out", "unknown")}
    # per detection of the band heading that way (half of them each), or, with no heading
    # known, per detection of the band whatever the heading: all the entries
    border = {c: float(np.clip((entries[c] + PSEUDO * d.border[c]) / (dets_band / 2 + PSEUDO),
                               1e-4, 0.5)) for c in ("in", "out")}
    border["unknown"] = float(np.clip((sum(entries.values()) + PSEUDO * d.border["unknown"])
                                      / (dets_band + PSEUDO), 1e-4, 0.5))
    new = fresh * n["mid"]
    return Priors(border=border,
                  fresh=float(np.clip((new + PSEUDO * d.fresh) / (dets_mid + PSEUDO), 1e-4, 0.5)))


def estimate(tracklets: list[Tracklet], dets, first: int, last: int,
             width: int, height: int, config: EvidenceConfig, links=None) -> SequenceModel:
    """The sequence's model from the tracker's tracks (``tracklets``, before any cut; its
    confirmed ones, not leftovers, are the evidence) and its detections. ``links(tracks,
    model)``: the shares of the tracks' starts and ends mid-image that no other track could
    continue (``facts.fresh_shares``): new objects for sure."""
    model = SequenceModel(width, height, config=config,
                          plane=ground_plane([t for t in tracklets if t.confirmed]))
    band = model.band()
    classes = sorted({t.cls for t in tracklets} | set(np.unique(dets.cls).tolist() if len(dets) else []))
    model.camera, model.motion = _motion_models(tracklets, dets, classes, first, last)
    for c in classes:
        tracks = [t for t in tracklets if t.cls == c and t.confirmed and not t.unsure]
        boxes = dets.box[dets.cls == c]
        heights = boxes[:, 3] if len(boxes) else np.zeros(0)
        if len(boxes):
            model.where[c] = Density.of(boxes[:, :2] + boxes[:, 2:] / 2, heights, width, height)
        model.rates[c] = estimate_rates(tracks)
        if len(boxes):
            share = float(_border_flags(boxes, width, height, band).any(1).mean())
        else:
            share = 0.1
        fresh_s = fresh_e = 0.3
        if links is not None and tracks:
            fresh_s, fresh_e = links(tracks, model)
        model.starts[c] = estimate_priors(tracks, "start", first, last, width, height, band,
                                          share, fresh_s)
        model.ends[c] = estimate_priors(tracks, "end", first, last, width, height, band, share,
                                        fresh_e)
    return model


def camera_of(tracklets: list[Tracklet], dets, first: int, last: int) -> Camera:
    """The sequence's camera as ``estimate`` decides it (still unless its motion predicts the
    tracks better), for what needs no other estimate."""
    classes = sorted({t.cls for t in tracklets})
    return _motion_models(tracklets, dets, classes, first, last)[0]


def _motion_models(tracklets: list[Tracklet], dets, classes: list[int], first: int,
                   last: int) -> tuple[Camera, dict[int, Motion]]:
    """The camera's motion and each class's prediction spreads: with the camera's motion
    taken into account where that predicts the sequence's own tracks better (smaller
    spreads over the lags, summed in log: a likelihood ratio of the two motion models),
    else a still camera (the shared motion of a few people walking is not the camera's)."""
    confirmed = [t for t in tracklets if t.confirmed and not t.unsure]

    def fit(cam: Camera) -> dict[int, Motion]:
        out = {}
        for c in classes:
            heights = dets.box[dets.cls == c, 3]
            out[c] = estimate_motion([t for t in confirmed if t.cls == c], heights, cam)
        return out

    def score(table: dict[int, Motion]) -> float:
        return sum(float(np.log(m.x).sum() + np.log(m.y).sum()) for m in table.values())

    still, moving = Camera.still(), Camera.of(confirmed, first, last)
    at_rest = fit(still)
    if moving.is_still:
        return still, at_rest
    panning = fit(moving)
    comparable = all(panning[c].lags == at_rest[c].lags for c in classes)
    if comparable and score(panning) < score(at_rest):
        return moving, panning
    return still, at_rest


#: ground-plane fit: at least this many observed boxes of a class, from tracks of at least
#: PLANE_TRACK_FRAMES observed frames
PLANE_MIN_BOXES = 50
PLANE_TRACK_FRAMES = 5
#: the spread never counts as less than this (log height): a scene whose people all stand at
#: one depth (TUD-Campus) fits almost exactly and would make every box an outlier
PLANE_SIGMA_FLOOR = 0.05


def ground_plane(tracks: list[Tracklet]) -> dict[int, tuple[float, float, float, float]]:
    """Per class, the scene's height model: box height linear in the box's foot row
    (``h = a * y_bottom + b``, what a fixed camera over a ground plane sees), fitted by least
    squares with outliers trimmed; the robust spread sigma of log(h / fitted h); and the
    fit's weight as evidence, its R^2 on log heights (near 0 where the camera moves or people
    stand at one depth, so that the plane then says little). A few lines of numpy: a robust
    linear fit of two parameters needs no library."""
    out = {}
    for c in {t.cls for t in tracks}:
        ts = [t for t in tracks if t.cls == c and not t.unsure
              and int(t.observed.sum()) >= PLANE_TRACK_FRAMES]
        if not ts:
            continue
        b = np.concatenate([t.boxes[t.observed] for t in ts])
        if len(b) < PLANE_MIN_BOXES:
            continue
        y, h = b[:, 1] + b[:, 3], b[:, 3]
        a_mat = np.c_[y, np.ones(len(y))]
        keep = np.ones(len(y), bool)
        sigma, res = PLANE_SIGMA_FLOOR, np.zeros(len(y))
        coef = np.zeros(2)
        for _ in range(4):  # trimmed least squares: refit without the boxes beyond 2.5 sigma
            coef = np.linalg.lstsq(a_mat[keep], h[keep], rcond=None)[0]
            res = np.log(h / np.maximum(a_mat @ coef, 1.0))
            sigma = max(1.4826 * float(np.median(np.abs(res[keep]))), PLANE_SIGMA_FLOOR)
            keep = np.abs(res) <= 2.5 * sigma
            if keep.sum() < PLANE_MIN_BOXES // 2:
                break
        lh = np.log(h[keep])
        total = float(np.var(lh)) if keep.sum() > 1 else 0.0
        r2 = 1 - float(np.var(res[keep])) / total if total > 0 else 0.0
        out[int(c)] = (float(coef[0]), float(coef[1]), sigma, float(np.clip(r2, 0.0, 1.0)))
    return out


def true_share(tracklets: list[Tracklet], dets) -> dict[int, float]:
    """Per class, the share of the detections that the tracker's confirmed tracks take: what
    P(true) is for a detection whose score says nothing (a detector whose scores are all
    equal), clipped to 0.05..0.95."""
    out = {}
    for c in np.unique(dets.cls) if len(dets) else []:
        n = int((dets.cls == c).sum())
        used = sum(int(t.observed.sum()) for t in tracklets if t.cls == c and t.confirmed
                   and not t.unsure)
        out[int(c)] = float(np.clip((used + 1) / (n + 2), 0.05, 0.95))
    return out


# ---------------------------------------------------------------------------- the costs


def track_evidence(t: Tracklet, p_true: np.ndarray, model: SequenceModel) -> float:
    """Nats in favour of ``t`` showing a real object rather than false detections: its
    detections' log-odds (clipped, weighted by ``detection_weight``) plus, where the
    sequence has a ground plane, how well its boxes' heights fit it (weighted by the fit's
    quality)."""
    return model.remember(("evidence", id(p_true), t.id, t.start, t.end, int(t.observed.sum())),
                          lambda: _track_evidence(t, p_true, model))


def _track_evidence(t: Tracklet, p_true: np.ndarray, model: SequenceModel) -> float:
    cfg = model.config
    obs = t.observed
    if not obs.any():
        return 0.0
    p = np.clip(p_true[t.det_index[obs]], cfg.confidence_clip, 1 - cfg.confidence_clip)
    e = cfg.detection_weight * float(np.log(p / (1 - p)).sum())
    if t.cls in model.plane:
        a, b, sigma, weight = model.plane[t.cls]
        bx = t.boxes[obs]
        fit = np.maximum(a * (bx[:, 1] + bx[:, 3]) + b, 1.0)
        r = float(np.median(np.log(bx[:, 3] / fit)))
        # a person's height is where the plane puts it (N(0, sigma)); a false response's
        # anything within a factor e of it (uniform over +-1 in log height)
        llr = -math.log(sigma * math.sqrt(2 * math.pi)) - 0.5 * (r / sigma) ** 2 - math.log(0.5)
        e += weight * max(llr, -10.0)
    return e


def prior_costs(t: Tracklet, side: str, model: SequenceModel, v: np.ndarray | None) -> dict[str, int]:
    """-log P(cause) of the start (or end) of ``t`` at its first (last) detection, for each
    cause: entering (exiting) through the border, appearing (vanishing) mid-image. A
    continuation ("link") costs nothing here: its gap and motion are charged (costs/gap,
    costs/motion), as the miss run that a gap is has its own hazard (``Rates``)."""
    pri = (model.starts if side == "start" else model.ends).get(t.cls, Priors())
    box = t.boxes[0] if side == "start" else t.boxes[-1]
    c = cell(box, v, side, model.width, model.height, model.band())
    out = {"link": 0, ("appears" if side == "start" else "vanishes"): nats(-math.log(pri.fresh))}
    if c != "mid":
        out["enters" if side == "start" else "exits"] = nats(-math.log(pri.border[c]))
    return out


def gap_costs(k: int, rates: Rates) -> dict[str, int]:
    """-log P(k frames unseen | cause), each cause a run starting after a detected frame and
    continuing frame by frame (geometric length)."""
    out = {}
    for cause, onset, length in (("detector", rates.miss_onset, rates.miss_length),
                                 ("occlusion", rates.occlusion_onset, rates.occlusion_length)):
        go_on = 1 - 1 / length
        out[cause] = nats(-math.log(onset) - (k - 1) * math.log(go_on) - math.log(1 - go_on))
    return out


def gap_rates(rates: Rates) -> dict[str, tuple[int, int]]:
    """Each cause's gap cost as (onset, per unseen frame after the first), so that the
    encodings charge onset + per_frame * (k - 1) for k unseen frames (costs/gap.lp)."""
    out = {}
    for cause, onset, length in (("detector", rates.miss_onset, rates.miss_length),
                                 ("occlusion", rates.occlusion_onset, rates.occlusion_length)):
        go_on = 1 - 1 / length
        out[cause] = (nats(-math.log(onset) - math.log(1 - go_on)), nats(-math.log(go_on)))
    return out


def link_motion(a: Tracklet, b: Tracklet, va: np.ndarray | None, model: SequenceModel,
                gate: float = 10.0, tracker_link: bool = False,
                vb: np.ndarray | None = None) -> int:
    """-log of the likelihood ratio that ``b`` continues ``a`` against ``b`` being a new
    object: on each axis (centre x, y in box heights, log height) the error of where ``a``'s
    end, moved on at ``a``'s velocity for the frames between, predicts ``b``'s start (and,
    where both are known, of ``b``'s starting velocity against ``a``'s ending one), under a
    Student t of the spread the sequence's own tracks show over that many frames
    (``Motion``), against the density of a new object's first box there
    (``new_object_log_density``: where the sequence's boxes are, as tall as people are at
    that row): a match where people crowd, at the height anyone there has, says less than
    one in an empty corner. ``gate`` is the candidates' gate (``FactConfig.link_gate``), not
    used in the ratio. A link the tracker made itself costs ``EvidenceConfig.tracker_weight``
    less."""
    m = model.motion.get(a.cls, Motion())
    g = b.start - a.end
    h = 0.5 * (a.boxes[-1, 3] + b.boxes[0, 3])
    ca = a.boxes[-1, :2] + a.boxes[-1, 2:] / 2
    cb = b.boxes[0, :2] + b.boxes[0, 2:] / 2
    sx, sy, sh = float(m.sigma(g, "x")), float(m.sigma(g, "y")), float(m.sigma(g, "h"))
    cam = model.camera
    if va is None or not np.isfinite(va).all():
        va = cam.velocity(a.end)  # standing still where it is, as far as anyone knows
        sx = math.hypot(sx, m.speed * g)
        sy = math.hypot(sy, m.speed * g)
        known = False
    else:
        known = True
    d = (cam.predict(ca, va, a.end, b.start) - cb) / h
    r = math.log(b.boxes[0, 3] / a.boxes[-1, 3])
    # the continuation's density (per pixel, per unit of log height; a spread no wider than
    # the image or the heights it shows) against a new object's: starting where the boxes
    # of the sequence are, as tall as people are there
    sxh, syh = min(sx * h, model.width), min(sy * h, model.height)
    sh = min(sh, 6 * m.log_height[1])
    llr = (t_log_density(d[0] / sx) - math.log(sxh) + t_log_density(d[1] / sy) - math.log(syh)
           + t_log_density(r / sh) - math.log(sh)
           - new_object_log_density(model, a.cls, b.boxes[0]))
    if vb is not None and np.isfinite(vb).all() and known and va.any():
        # the velocity b starts with: near the one a ended with (the spread of velocity
        # changes over g frames), against any velocity the sequence's tracks show (each
        # the object's own, the camera's taken off)
        own_a, own_b = va - cam.velocity(a.end), vb - cam.velocity(b.start)
        dv, sp = (own_b - own_a) / h, max(m.speed, 1e-3)
        for z, sv, u in ((dv[0] / float(m.sigma(g, "vx")), float(m.sigma(g, "vx")), own_b[0] / h),
                         (dv[1] / float(m.sigma(g, "vy")), float(m.sigma(g, "vy")), own_b[1] / h)):
            llr += (t_log_density(z) - math.log(sv)) - (t_log_density(u / sp) - math.log(sp))
    extra = -model.config.tracker_weight if tracker_link else 0.0
    return nats(min(max(-llr, -20.0), 50.0) + extra)


def new_object_log_density(model: SequenceModel, cls: int, box: np.ndarray) -> float:
    """log density of a new object's first box: its centre where the class's boxes are
    (``Density``; uniform over the image without them), its log height as the sequence's
    heights go at its foot row: the ground plane's, as far as that sequence's fit holds
    (its weight), else the spread of all heights (``Motion.log_height``)."""
    cx, cy = box[0] + box[2] / 2, box[1] + box[3] / 2
    dens = model.where.get(cls)
    pos = dens.log_pdf(cx, cy) if dens is not None else -math.log(model.width * model.height)
    med, spread = model.motion.get(cls, Motion()).log_height
    lh = math.log(max(box[3], 1e-6))

    def normal(z: float, s: float) -> float:
        return math.exp(-0.5 * (z / s) ** 2) / (s * math.sqrt(2 * math.pi))

    p = normal(lh - med, spread)
    if cls in model.plane:
        a, b, sigma, weight = model.plane[cls]
        fit = max(a * (box[1] + box[3]) + b, 1.0)
        p = weight * normal(lh - math.log(fit), sigma) + (1 - weight) * p
    return pos + math.log(max(p, 1e-12))


def sighting_fit(u: Tracklet, hidden: np.ndarray, t1: int, lag: int, p_true: np.ndarray,
                 model: SequenceModel) -> int:
    """How much it lying on a hidden object's path (``hidden``: one box a frame of the gap
    that starts after t1, ``lag`` frames from the nearest seen end) speaks for leftover
    ``u`` showing that object: its first box against the path's box there, under the
    prediction spread over ``lag`` frames, against a false detection anywhere in the image.
    Capped at the evidence against ``u``'s own detections: a sighting on the path is at most
    made free, never rewarded (a reward would buy the link it lies in)."""
    m = model.motion.get(u.cls, Motion())
    i = int(np.flatnonzero(u.observed)[0])
    box, path = u.boxes[i], hidden[int(u.frames[i]) - t1 - 1]
    h = 0.5 * (box[3] + path[3])
    d = ((box[:2] + box[2:] / 2) - (path[:2] + path[2:] / 2)) / h
    sx, sy = float(m.sigma(lag, "x")), float(m.sigma(lag, "y"))
    llr = (t_log_density(d[0] / sx) + t_log_density(d[1] / sy)
           + math.log(model.width * model.height / (sx * sy * h * h)))
    against = -track_evidence(u, p_true, model)
    return nats(max(0.0, min(llr, against)))
