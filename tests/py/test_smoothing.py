"""The corrected tracks' boxes smoothed: the RTS smoother, its noise estimates, where it acts."""

import numpy as np
import pytest

from helpers import EXAMPLE
from vxp.evidence import Camera
from vxp.observations import Boxes
from vxp.smoothing import BoxNoise, _rts, estimate_noise, smooth, smooth_where_still


def _paths(rng, tracks=40, frames=120, r=0.03, q=0.01, h=100.0):
    """Constant-velocity paths with white acceleration (sd q) seen with white noise (sd r),
    both in box heights, as result rows; and the true boxes."""
    rows, truth = [], []
    for i in range(tracks):
        x = np.zeros((frames, 4))
        v = np.r_[rng.normal(0, 0.02, 2), 0.0, 0.0]
        x[0] = [rng.uniform(0, 10), rng.uniform(0, 5), 0.4, 1.0]
        for t in range(1, frames):
            a = rng.normal(0, q, 4) * [1, 1, 0, 0]  # the box keeps its size
            x[t] = x[t - 1] + v + a / 2
            v = v + a
        z = x + rng.normal(0, r, x.shape)
        for arr, out in ((z, rows), (x, truth)):
            c = arr * h
            out.append(np.c_[np.arange(1, frames + 1), np.full(frames, i + 1),
                             c[:, 0] - c[:, 2] / 2, c[:, 1] - c[:, 3] / 2, c[:, 2], c[:, 3]])
    def boxes(parts):
        a = np.concatenate(parts)
        n = len(a)
        return Boxes(a[:, 0].astype(np.int64), a[:, 1].astype(np.int64), a[:, 2:6], np.ones(n),
                     np.ones(n, np.int64), np.full(n, -1, np.int64))
    return boxes(rows), boxes(truth)


def test_the_smoother_agrees_with_filterpys_kalman_filter_and_rts_smoother():
    from filterpy.kalman import KalmanFilter

    rng = np.random.default_rng(3)
    z = np.cumsum(rng.normal(0, 0.05, (60, 4)), 0) + rng.normal(0, 0.03, (60, 4))
    r2, q = np.array([9e-4, 4e-4, 1e-3, 2e-3]), np.array([1e-4, 2e-4, 5e-5, 1e-4])
    ours = _rts(z, r2, q, split=False)
    for j in range(4):
        kf = KalmanFilter(dim_x=2, dim_z=1)
        kf.F = np.array([[1.0, 1.0], [0.0, 1.0]])
        kf.H = np.array([[1.0, 0.0]])
        kf.R = np.array([[r2[j]]])
        kf.Q = q[j] * np.array([[0.25, 0.5], [0.5, 1.0]])
        kf.x = np.array([[z[0, j]], [0.0]])
        kf.P = np.diag([r2[j], 1.0])
        # filterpy predicts before its first update; ours starts at the first box, so prime it
        # with the state one step back
        kf.x = np.linalg.solve(kf.F, kf.x)
        kf.P = np.linalg.solve(kf.F, np.linalg.solve(kf.F, kf.P - kf.Q).T).T
        mu, cov, _, _ = kf.batch_filter(z[:, j])
        xs, _, _, _ = kf.rts_smoother(mu, cov)
        assert np.allclose(ours[:, j], xs[:, 0, 0], atol=1e-6)


def test_the_noise_estimates_recover_the_simulated_noise():
    rows, _ = _paths(np.random.default_rng(0), tracks=60, frames=200, r=0.02, q=0.02)
    noise = estimate_noise(rows, np.ones(len(rows), bool))
    assert noise is not None
    assert np.allclose(noise.measurement[:2], 0.02, rtol=0.1)
    assert np.allclose(noise.acceleration[:2], 0.02, rtol=0.2)


def test_smoothing_brings_the_boxes_nearer_the_truth_and_leaves_unmeasured_ones():
    rows, truth = _paths(np.random.default_rng(1))
    measured = np.ones(len(rows), bool)
    measured[::7] = False  # boxes no detection supports (a filled gap) stay as drawn
    out, noise = smooth(rows, measured)
    assert noise is not None
    err = lambda b: float(np.sqrt(((b.box - truth.box)[measured] ** 2).mean()))  # noqa: E731
    assert err(out) < 0.7 * err(rows)
    assert np.array_equal(out.box[~measured], rows.box[~measured])
    assert np.array_equal(out.frame, rows.frame) and np.array_equal(out.ids, rows.ids)


def test_with_too_few_detections_or_none_the_boxes_stay():
    rows, _ = _paths(np.random.default_rng(2), tracks=1, frames=6)
    out, noise = smooth(rows, np.ones(len(rows), bool))
    assert noise is None and out is rows
    empty, noise = smooth(Boxes.empty(), np.zeros(0, bool))
    assert noise is None and len(empty) == 0


def test_where_the_camera_moves_the_boxes_stay_and_the_report_says_why():
    rows, _ = _paths(np.random.default_rng(4))
    moving = Camera(np.array([5, 6], np.int64), np.array([[3.0, 0.0], [6.0, 0.0]]), 120)
    out, report = smooth_where_still(rows, np.ones(len(rows), bool), moving)
    assert out is rows and report == {"smoothed": False, "why": "the camera moves"}
    out, report = smooth_where_still(rows, np.ones(len(rows), bool), Camera.still())
    assert report["smoothed"] and len(report["measurement"]) == 4
    assert not np.array_equal(out.box, rows.box)


@pytest.mark.parametrize("given", [BoxNoise(np.full(4, 1e-9), np.full(4, 1.0))])
def test_with_no_measurement_noise_the_boxes_are_the_detections(given):
    rows, _ = _paths(np.random.default_rng(5), tracks=3)
    out, _ = smooth(rows, np.ones(len(rows), bool), given)
    assert np.allclose(out.box, rows.box, atol=1e-3)


def test_runs_smoothed_side_by_side_are_smoothed_as_alone():
    from vxp.smoothing import _rts_batch

    rng = np.random.default_rng(6)
    zs = [np.cumsum(rng.normal(0, 0.05, (n, 4)), 0) for n in (2, 9, 40, 41, 3)]
    r2, q = np.full(4, 1e-3), np.full(4, 2e-4)
    together = _rts_batch(zs, r2, q)
    for z, x in zip(zs, together):
        assert np.allclose(x, _rts_batch([z], r2, q)[0], atol=1e-12)
    assert [len(x) for x in together] == [len(z) for z in zs]


def test_with_a_lag_no_box_rests_on_detections_that_many_frames_later():
    rng = np.random.default_rng(7)
    z = np.cumsum(rng.normal(0, 0.05, (120, 4)), 0)
    r2, q = np.full(4, 4e-3), np.full(4, 1e-8)  # almost no acceleration: a long memory
    later = z.copy()
    later[70:] += 5.0  # what the stream shows from frame 70 on
    for split in (False, True):
        for lag in (1, 2, 7, 30):
            a, b = _rts(z, r2, q, lag, split), _rts(later, r2, q, lag, split)
            assert np.allclose(a[:70 - lag + 1], b[:70 - lag + 1], rtol=0, atol=1e-12)
    # without a lag the whole run speaks, and a filter alone (lag 1) is causal
    assert not np.allclose(_rts(z, r2, q, split=False)[:40], _rts(later, r2, q, split=False)[:40])
    assert np.allclose(_rts(z, r2, q, 10 ** 6), _rts(z, r2, q))


def test_a_person_who_stops_is_smoothed_apart_before_and_after():
    # precise detections (1 % of a height) of a walk that stops dead at frame 60: with the
    # acceleration a steady walk shows (none), one straight line would cut the corner
    t = np.arange(120.0)
    truth = np.zeros((120, 4))
    truth[:, 0] = np.minimum(t, 60) * 0.05
    truth[:, 2:] = [0.4, 1.0]
    z = truth + np.random.default_rng(8).normal(0, 0.01, truth.shape)
    r2, q = np.full(4, 1e-4), np.full(4, 1e-12)
    kept = np.abs(_rts(z, r2, q) - truth)[:, 0].max()
    cut = np.abs(_rts(z, r2, q, split=False) - truth)[:, 0].max()
    assert kept < 0.05 < cut


def test_solve_reports_the_smoothing_and_smooths_only_detected_boxes():
    from vxp.api import solve_sequence
    from vxp.domains import get_domain
    from vxp.observations import read_sequence

    seq = read_sequence(EXAMPLE)
    plain = get_domain("pedestrians")
    plain.tracker["smooth"] = False
    raw, smoothed = solve_sequence(seq, plain), solve_sequence(seq, get_domain("pedestrians"))
    report = smoothed.explanation.estimates["box_noise"]
    assert report["smoothed"] and all(0 < m < 0.2 for m in report["measurement"])
    assert "box_noise" not in raw.explanation.estimates
    a, b = raw.corrected, smoothed.corrected
    assert np.array_equal(a.frame, b.frame) and np.array_equal(a.ids, b.ids)
    drawn = a.extra["interpolated"]
    assert np.array_equal(a.box[drawn], b.box[drawn]) and not np.allclose(a.box[~drawn], b.box[~drawn])
