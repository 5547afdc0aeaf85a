"""Correction, last step: the results' boxes smoothed (the object's path, not the detector's jitter).

A detector's box jitters around the object from frame to frame (on the dev runs MOT15's
detectors by 1.4-7.8 % of the box height, MOT17's by 0.2-1.2 %). Each run of frames a track was detected in a row is
smoothed by a Rauch-Tung-Striebel smoother over a constant-velocity model per coordinate
(centre x, centre y, width, height, in units of the track's box height): the minimum-variance
estimate of the path given the detections. Its two variances, the detector's noise and the
object's acceleration per frame, are estimated from the sequence's own tracks, by the moments
of the second differences of their boxes (their variance and autocovariance at lags one and
two are linear in the two variances): no free parameter. Where a detection lies more than
``MANEUVER`` spreads from the filter's prediction (a person who stops or turns, which a
steady walk's small acceleration does not foresee), the run is smoothed as two pieces. Boxes
no detection supports (filled gaps, the tracker's bridged frames) are left as the correction
drew them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vxp.geometry import centre_size, from_centre_size
from vxp.observations import Boxes

#: the share of second differences left out of the moments as jumps (identity switches, a
#: box that changes shape): the largest ones
TRIM = 0.02
#: the fewest second differences a sequence needs for its estimates; with fewer the boxes stay
MIN_SAMPLES = 30


@dataclass
class BoxNoise:
    """Per coordinate (centre x, centre y, width, height), in units of the box height: the
    detector's measurement noise and the object's acceleration per frame (standard
    deviations)."""

    measurement: np.ndarray
    acceleration: np.ndarray

    def report(self) -> dict:
        return {"measurement": [round(float(x), 4) for x in self.measurement],
                "acceleration": [round(float(x), 4) for x in self.acceleration]}


def _runs(boxes: Boxes, measured: np.ndarray) -> list[np.ndarray]:
    """Rows of each identity's runs of measured boxes on consecutive frames (two or more)."""
    out = []
    order = np.lexsort((boxes.frame, boxes.ids))
    ids, frames, ok = boxes.ids[order], boxes.frame[order], measured[order]
    # a run breaks where the identity changes, a frame is skipped or a box is unmeasured
    brk = np.r_[True, (ids[1:] != ids[:-1]) | (frames[1:] != frames[:-1] + 1) | ~ok[1:] | ~ok[:-1]]
    for run in np.split(np.arange(len(order)), np.flatnonzero(brk)[1:]):
        if len(run) >= 2 and ok[run[0]]:
            out.append(order[run])
    return out


def estimate_noise(boxes: Boxes, measured: np.ndarray,
                   runs: list[np.ndarray] | None = None) -> BoxNoise | None:
    """The two variances from the runs' second differences d: for a constant-velocity path
    with white acceleration (variance s) seen with white noise (variance r), Var d = s/2 + 6r,
    Cov(d_t, d_t+1) = s/4 - 4r and Cov(d_t, d_t+2) = r, solved by non-negative least squares
    per coordinate (``runs``: ``_runs``' of the boxes, if found already). None where the
    sequence has too few runs to tell."""
    from scipy.optimize import nnls

    lag0, lag1, lag2 = [], [], []
    for run in _runs(boxes, measured) if runs is None else runs:
        if len(run) < 5:
            continue
        z = centre_size(boxes.box[run]) / float(np.median(boxes.box[run, 3]))
        d = z[2:] - 2 * z[1:-1] + z[:-2]
        lag0.append(d[:-2])
        lag1.append(d[:-2] * d[1:-1])
        lag2.append(d[:-2] * d[2:])
    if not lag0 or sum(len(x) for x in lag0) < MIN_SAMPLES:
        return None
    d0, d1, d2 = np.concatenate(lag0), np.concatenate(lag1), np.concatenate(lag2)
    size = np.abs(d0).max(1)
    keep = size <= np.quantile(size, 1 - TRIM)
    v = np.stack([(d0[keep] ** 2).mean(0), d1[keep].mean(0), d2[keep].mean(0)])  # (3, 4)
    a = np.array([[0.5, 6.0], [0.25, -4.0], [0.0, 1.0]])
    s, r = np.array([nnls(a, v[:, j])[0] for j in range(4)]).T
    return BoxNoise(np.sqrt(r), np.sqrt(s))


def smooth(boxes: Boxes, measured: np.ndarray, noise: BoxNoise | None = None,
           lag: int | None = None) -> tuple[Boxes, BoxNoise | None]:
    """The boxes with every run of measured frames smoothed (``noise``: estimated from
    ``boxes`` if not given); the rest as they are. For a still camera: where the camera moves,
    the image's own shake is in every box, and the truth moves with it. ``lag``: each box
    from the detections up to ``lag`` - 1 frames after it only (a stream's), else the run's."""
    runs = _runs(boxes, measured)
    noise = noise if noise is not None else estimate_noise(boxes, measured, runs)
    if noise is None:
        return boxes, None
    out = boxes.box.astype(float).copy()
    r2 = np.maximum(noise.measurement ** 2, 1e-12)
    q = np.maximum(noise.acceleration ** 2, 1e-12)
    heights = [float(np.median(boxes.box[run, 3])) for run in runs]
    paths = _rts_batch([centre_size(boxes.box[run]) / h for run, h in zip(runs, heights)], r2, q, lag)
    for run, h, c in zip(runs, heights, paths):
        out[run] = from_centre_size(c * h)
    return Boxes(boxes.frame, boxes.ids, out, boxes.conf, boxes.cls, boxes.line, boxes.path,
                 dict(boxes.extra)), noise


def smooth_where_still(rows: Boxes, measured: np.ndarray, camera,
                       lag: int | None = None) -> tuple[Boxes, dict]:
    """``smooth`` where the sequence's camera (``vxp.evidence.Camera``) is still, and what the
    explanation reports of it."""
    if not camera.is_still:
        return rows, {"smoothed": False, "why": "the camera moves"}
    out, noise = smooth(rows, measured, lag=lag)
    if noise is None:
        return rows, {"smoothed": False, "why": "too few runs of detections to estimate the noise"}
    return out, {"smoothed": True, **noise.report()}


def _rts(z: np.ndarray, r2: np.ndarray, q: np.ndarray, lag: int | None = None,
         split: bool = True) -> np.ndarray:
    """Kalman filter and RTS smoother over one run z (n, 4), each coordinate its own
    (position, velocity) model; ``split``: apart at manoeuvres (``MANEUVER``)."""
    return _rts_batch([z], r2, q, lag, split)[0]


#: a detection this many spreads of the filter's innovation from its prediction is a
#: manoeuvre (a person who stops or turns), not jitter: the run is smoothed apart there
MANEUVER = 3.0
#: runs smoothed side by side, sorted by length (so that little is padded)
BATCH = 64


def _rts_batch(zs: list[np.ndarray], r2: np.ndarray, q: np.ndarray,
               lag: int | None = None, split: bool = True) -> list[np.ndarray]:
    """``_rts`` over many runs at once. Written out rather than filterpy's ``batch_filter``
    and ``rts_smoother`` (which the tests check it against): those step an 8-state filter
    one matrix product at a time, one run after another, and a sequence's runs hold tens of
    thousands of boxes; here every coordinate of every run in a batch is one scalar model."""
    out: list[np.ndarray] = [np.zeros((0, 4))] * len(zs)
    pieces: list[tuple[int, np.ndarray]] = []  # (run, its rows) to smooth again, apart
    order = sorted(range(len(zs)), key=lambda k: len(zs[k]))
    for lo in range(0, len(order), BATCH):
        part = order[lo:lo + BATCH]
        lens = np.array([len(zs[k]) for k in part])
        n = int(lens.max())
        z = np.stack([np.r_[zs[k], np.repeat(zs[k][-1:], n - len(zs[k]), 0)] for k in part])
        paths, jumps = _smooth_padded(z, lens, r2, q, lag)
        for k, x, j in zip(part, paths, jumps):
            out[k] = x[:len(zs[k])]
            at = np.flatnonzero(j[:len(zs[k])])
            if len(at) and split:
                # a manoeuvre (a stop, a turn) the model did not expect: the run is smoothed
                # as pieces either side of it, each its own constant-velocity path
                pieces.extend((k, pc) for pc in np.split(np.arange(len(zs[k])), at))
    if pieces:  # every run's pieces at once (each strictly shorter: this ends)
        for (k, pc), x2 in zip(pieces, _rts_batch([zs[k][pc] for k, pc in pieces], r2, q, lag)):
            out[k][pc] = x2
    return out


def _smooth_padded(z: np.ndarray, lens: np.ndarray, r2: np.ndarray, q: np.ndarray,
                   lag: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The filter and smoother over runs padded to one length z (b, n, 4), each ``lens``
    long: the padding is no measurement (predicted through, which leaves the smoothed run
    as it would be alone) and is cut off by the caller. With a ``lag``, the backward pass
    runs over blocks of half of it, each from at most the other half beyond the block's end,
    so that no frame's value rests on a detection ``lag`` or more frames later. Also returns
    where (b, n) a detection lay beyond ``MANEUVER`` spreads of its prediction."""
    b, n, _ = z.shape
    jumps = np.zeros((b, n), bool)
    q11, q12, q22 = q / 4, q / 2, q  # discrete white-noise acceleration: q [[1/4, 1/2], [1/2, 1]]
    x = np.zeros((n, b, 4, 2))
    p = np.zeros((n, b, 4, 3))  # covariances as (p11, p12, p22)
    xp = np.zeros((n, b, 4, 2))
    pp = np.zeros((n, b, 4, 3))
    x0, x1 = z[:, 0].copy(), np.zeros((b, 4))
    # an unknown velocity at first: one box height a frame
    a, bb, c = np.broadcast_to(r2, (b, 4)).copy(), np.zeros((b, 4)), np.ones((b, 4))
    for t in range(n):
        if t:
            x0, x1 = x0 + x1, x1
            a, bb, c = a + 2 * bb + c + q11, bb + c + q12, c + q22
        xp[t, ..., 0], xp[t, ..., 1] = x0, x1
        pp[t, ..., 0], pp[t, ..., 1], pp[t, ..., 2] = a, bb, c
        s = a + r2
        seen = (t < lens)[:, None]
        k0, k1 = np.where(seen, a / s, 0.0), np.where(seen, bb / s, 0.0)
        y = z[:, t] - x0
        jumps[:, t] = (np.abs(y) > MANEUVER * np.sqrt(s)).any(1) & (t < lens)
        x0, x1 = x0 + k0 * y, x1 + k1 * y
        a, bb, c = (1 - k0) * a, (1 - k0) * bb, c - k1 * bb
        x[t, ..., 0], x[t, ..., 1] = x0, x1
        p[t, ..., 0], p[t, ..., 1], p[t, ..., 2] = a, bb, c
    out = np.zeros((b, n, 4))
    block = n if lag is None else max(lag // 2, 1)
    ahead = n if lag is None else max(lag - block, 1)
    for lo in range(0, n, block):
        hi = min(lo + block, n)  # the block's frames [lo, hi), smoothed from frame `last` back
        last = min(hi - 1 + ahead - 1, n - 1) if lag is not None else n - 1
        s0, s1 = x[last, ..., 0].copy(), x[last, ..., 1].copy()
        if last < hi:
            out[:, last] = s0
        for t in range(last - 1, lo - 1, -1):
            # gain C = P_t F' Pp_{t+1}^-1, F = [[1, 1], [0, 1]]
            a, bb, c = p[t, ..., 0], p[t, ..., 1], p[t, ..., 2]
            m11, m12, m21, m22 = a + bb, bb, bb + c, c  # P_t F'
            e, f, g = pp[t + 1, ..., 0], pp[t + 1, ..., 1], pp[t + 1, ..., 2]
            det = np.maximum(e * g - f * f, 1e-300)
            i11, i12, i22 = g / det, -f / det, e / det
            d0, d1 = s0 - xp[t + 1, ..., 0], s1 - xp[t + 1, ..., 1]
            s0 = x[t, ..., 0] + (m11 * i11 + m12 * i12) * d0 + (m11 * i12 + m12 * i22) * d1
            s1 = x[t, ..., 1] + (m21 * i11 + m22 * i12) * d0 + (m21 * i12 + m22 * i22) * d1
            if t < hi:
                out[:, t] = s0
    return out, jumps
