"""Detector confidences on a per-sequence scale: ranks, or the probability of a true detection.

Detectors score on scales of their own (ACF unbounded and partly negative, Faster R-CNN in
0..1, MOT17's mostly exactly 1), so vxp never thresholds raw scores. It reads them either as
ranks in the sequence, or (``mixture``) as the posterior probability that a detection belongs
to the upper of two modes of the detector's scores in that sequence: P(true | score), which
the tracker thresholds and from which abduction's costs take P(false | score).

The mixture is fitted robustly: scores far outside the bulk (beyond Tukey-style fences on the
5-95 % range) are clipped to the fence for the fit and reported, each mode holds at least
``MIN_WEIGHT`` of the detections, and no mode is narrower than ``1 / SD_FLOOR`` of the 1-99 %
range,
so that one extreme score can never become the "true" mode on its own, and a detector whose
scores heap at one value (MOT17's 1.0) still gives its near-1 scores to the upper mode.
"""

from __future__ import annotations

import math

import numpy as np

from vxp.errors import warn


def rank_confidence(conf: np.ndarray, cls: np.ndarray | None = None) -> np.ndarray:
    """Each confidence's rank in its sequence (within its class, if ``cls`` is given), in
    (0, 1]: a scale-free confidence. Ties share their highest rank, so equal scores are
    treated equally; classes are ranked apart because their detectors' scales differ."""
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
    uniq, inv = np.unique(conf, return_inverse=True)
    best = np.zeros(len(uniq))
    np.maximum.at(best, inv, ranks)
    return best[inv]


def fences(x: np.ndarray, k: float = 1.5) -> tuple[float, float]:
    """Scores outside these bounds are outliers: ``k`` times the 5-95 % range beyond it (the
    5-95 % range, not the quartiles, because scores heap: most of MOT17's are exactly 1)."""
    lo, hi = np.quantile(x, [0.05, 0.95])
    r = hi - lo
    return float(lo - k * r), float(hi + k * r)


class ConfidenceMixture:
    """A detector's scores in one sequence as two modes, false and true responses: a
    two-component Gaussian mixture on the (clipped) scores, fitted by EM. ``score(c)`` is the
    probability that a detection of score ``c`` belongs to the upper mode, made
    non-decreasing in ``c`` (read off between the two means, with a running maximum).

    Written out (30 lines of numpy) rather than taken from OpenCV's ``cv2.ml.EM`` or
    scikit-learn: those start from k-means draws and know no weight or width floor; here the
    start is fixed by quantiles, so fits are deterministic and fast."""

    GRID = 256
    MIN_SCORES = 20  #: fewer scores: no fit (``fit`` returns None)
    MIN_WEIGHT = 0.05  #: each mode holds at least this share of the detections
    SD_FLOOR = 50  #: no mode is narrower than the scores' 1-99 % range / SD_FLOOR

    def __init__(self, means: np.ndarray, sds: np.ndarray, weights: np.ndarray,
                 bounds: tuple[float, float]):
        self.means, self.sds, self.weights, self.bounds = means, sds, weights, bounds
        lo, hi = float(means.min()), float(means.max())
        self.grid = np.linspace(lo, hi, self.GRID)
        self.table = np.maximum.accumulate(self._posterior(self.grid))

    @classmethod
    def fit(cls, conf: np.ndarray, iterations: int = 100) -> "ConfidenceMixture | None":
        x = np.asarray(conf, float)
        if len(x) < cls.MIN_SCORES or np.ptp(x) <= 0:
            return None
        bounds = fences(x)
        x = np.clip(x, *bounds)
        q1, q99 = np.quantile(x, [0.01, 0.99])  # robust: no outlier moves it
        floor = float(q99 - q1) / cls.SD_FLOOR
        if floor <= 0:
            return None
        mu = np.quantile(x, [0.1, 0.7])
        sd = np.maximum(np.full(2, x.std() / 2), floor)
        w = np.array([0.3, 0.7])
        for _ in range(iterations):
            r = w * np.exp(-0.5 * ((x[:, None] - mu) / sd) ** 2) / sd
            r /= np.maximum(r.sum(1, keepdims=True), 1e-300)
            n = np.maximum(r.sum(0), 1e-9)
            w = np.clip(n / len(x), cls.MIN_WEIGHT, 1 - cls.MIN_WEIGHT)
            mu = (r * x[:, None]).sum(0) / n
            sd = np.maximum(np.sqrt((r * (x[:, None] - mu) ** 2).sum(0) / n), floor)
        if abs(mu[1] - mu[0]) <= floor or not cls._two_modes(x, mu, sd, w, floor):
            return None
        order = np.argsort(mu)  # component 1 is the upper mode
        return cls(mu[order], sd[order], w[order], bounds)

    @staticmethod
    def _two_modes(x: np.ndarray, mu, sd, w, floor: float) -> bool:
        """Whether two modes explain the scores better than one by the Bayesian information
        criterion (three more parameters): scores spread evenly, or in one heap, show no
        false mode, and then say nothing of which detections are false."""
        def loglik(m, s, ww):
            d = (ww * np.exp(-0.5 * ((x[:, None] - m) / s) ** 2) / (s * math.sqrt(2 * math.pi))).sum(1)
            return float(np.log(np.maximum(d, 1e-300)).sum())
        one = loglik(np.array([x.mean()]), np.array([max(x.std(), floor)]), np.array([1.0]))
        return 2 * (loglik(mu, sd, w) - one) > 3 * math.log(len(x))

    def _posterior(self, x: np.ndarray) -> np.ndarray:
        d = self.weights * np.exp(-0.5 * ((x[:, None] - self.means) / self.sds) ** 2) / self.sds
        return d[:, 1] / np.maximum(d.sum(1), 1e-300)

    def score(self, conf: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(conf, float), self.grid, self.table)


#: (file, first outlier line) pairs already reported, so that the tracker and the facts,
#: which both read one sequence's scores, report its outliers once
_REPORTED: set = set()


def _report_outliers(conf: np.ndarray, model: ConfidenceMixture, lines, path) -> None:
    lo, hi = model.bounds
    out = np.flatnonzero((conf < lo) | (conf > hi))
    if not len(out):
        return
    first = int(lines[out[0]]) if lines is not None else None
    key = (path, first, len(out))
    if key in _REPORTED:
        return
    _REPORTED.add(key)
    warn(f"{len(out)} detection(s) with an outlying confidence (this one {conf[out[0]]:g}; the "
         f"bulk lies in {lo:.4g}..{hi:.4g}): counted at the nearest bound for the confidence "
         "model", path, first)


def mixture_confidence(conf: np.ndarray, cls: np.ndarray | None = None, lines=None,
                       path=None) -> np.ndarray:
    """Each detection's :class:`ConfidenceMixture` score, fitted per class in its sequence.
    A class whose scores show no two modes (too few, all equal, spread evenly) has no false
    mode to tell apart: its detections all score 1, confident alike. ``lines`` and ``path``
    name the detections in the warning about outliers."""
    if cls is None:
        cls = np.zeros(len(conf), np.int64)
    out = np.empty(len(conf))
    for c in np.unique(cls):
        m = cls == c
        model = ConfidenceMixture.fit(conf[m])
        if model is None:
            out[m] = 1.0
            continue
        _report_outliers(conf[m], model, None if lines is None else np.asarray(lines)[m], path)
        out[m] = model.score(conf[m])
    return out


def confidence_scale(conf: np.ndarray, cls: np.ndarray | None, mode: str, lines=None,
                     path=None) -> np.ndarray:
    """Confidences on one of the per-sequence scales (``TrackerConfig.confidence``): raw,
    ranks, or mixture scores; the tracker's thresholds and the facts both read them so."""
    if mode == "rank":
        return rank_confidence(conf, cls)
    if mode == "mixture":
        return mixture_confidence(conf, cls, lines, path)
    return conf


def detections_scale(dets, mode: str) -> np.ndarray:
    """:func:`confidence_scale` of a detection table (its lines name the outliers)."""
    return confidence_scale(dets.conf, dets.cls, mode, dets.line, dets.path)


def p_true(dets, prior: dict[int, float] | None = None, tracks=None) -> np.ndarray:
    """P(true | score) of every detection: its upper-mode probability under its class's
    mixture in the sequence, or, given the tracker's ``tracks`` (tracklets of any kind,
    leftovers too), under the latent classes of those tracks (``TrackClasses``), which the
    mixture starts. Where a class has too few or only equal scores for a fit, the score says
    nothing and the detection gets its class's ``prior`` (P(true) without a score:
    ``vxp.evidence.true_share``, the share the tracker confirms), else 0.5."""
    out = np.array([(prior or {}).get(int(c), 0.5) for c in dets.cls], float)
    for c in np.unique(dets.cls) if len(dets) else []:
        m = dets.cls == c
        model = ConfidenceMixture.fit(dets.conf[m])
        if model is not None:
            _report_outliers(dets.conf[m], model, dets.line[m], dets.path)
            out[m] = model.score(dets.conf[m])
            if tracks is not None:
                out[m] = TrackClasses.fit(dets.conf[m], np.flatnonzero(m),
                                          [t for t in tracks if t.cls == c], out[m]).posterior
    return out


class TrackClasses:
    """A detector's scores as two latent classes of whole tracks, real objects and false
    responses, each with its own distribution of scores (over the sequence's score deciles,
    add-one smoothed), fitted by EM over the tracker's tracks and the detections no track
    took (each a track of its own); a track's detections share its class. Started from the
    score mixture's posterior. The two modes of a detector's scores need not be its two
    classes: on MOT17, 38-95 % of the detections the mixture puts in the lower mode belong
    to real people's tracks (whose scores dip where they are half hidden), which the tracks
    show and the scores alone do not. ``posterior``: P(true | score) per detection; the real
    class is the one whose scores lie higher.

    Written out (20 lines of numpy) rather than taken from a library: a two-class mixture
    of multinomials over groups is in none of this project's dependencies."""

    BINS = 10  #: score deciles (fewer where scores heap on one value)
    ITERATIONS = 100

    def __init__(self, posterior: np.ndarray, share: float):
        self.posterior, self.share = posterior, share

    @classmethod
    def fit(cls, conf: np.ndarray, rows: np.ndarray, tracks, start: np.ndarray) -> "TrackClasses":
        edges = np.unique(np.quantile(conf, np.linspace(0, 1, cls.BINS + 1)[1:-1]))
        nb = len(edges) + 1
        if nb < 2:
            return cls(start, float(start.mean()))
        b = np.searchsorted(edges, conf, side="right")
        where = np.full(int(rows.max()) + 1 if len(rows) else 0, -1, np.int64)
        where[rows] = np.arange(len(rows))
        unit = np.full(len(rows), -1, np.int64)  # each detection's track (its unit)
        n_units = 0
        for t in tracks:
            k = t.det_index[t.observed]
            k = where[k[(k >= 0) & (k < len(where))]]
            k = k[k >= 0]
            if len(k):
                unit[k] = n_units
                n_units += 1
        alone = unit < 0  # detections no track took: a unit each
        unit[alone] = n_units + np.arange(int(alone.sum()))
        n_units += int(alone.sum())
        counts = np.zeros((n_units, nb))
        np.add.at(counts, (unit, b), 1.0)
        r1 = np.bincount(unit, weights=start, minlength=n_units) / counts.sum(1)
        r = np.c_[1 - r1, r1]
        theta = np.full((2, nb), 1.0 / nb)
        for _ in range(cls.ITERATIONS):
            prior = np.clip(r.mean(0), 1e-6, 1 - 1e-6)
            theta = r.T @ counts + 1.0
            theta /= theta.sum(1, keepdims=True)
            ll = np.log(prior) + counts @ np.log(theta).T
            r = np.exp(ll - ll.max(1, keepdims=True))
            r /= r.sum(1, keepdims=True)
        n = counts.sum(1)
        share = float((r[:, 1] * n).sum() / n.sum())  # of the detections, in real tracks
        if (theta[1] * np.arange(nb)).sum() < (theta[0] * np.arange(nb)).sum():
            theta, share = theta[::-1], 1 - share
        post = share * theta[1] / (share * theta[1] + (1 - share) * theta[0])
        return cls(post[b], share)
