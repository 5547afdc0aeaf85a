"""Σ_trk behaviour on small synthetic scenes: a new object, a gap, a crossing; determinism."""

import numpy as np

from helpers import EXAMPLE
from vxp.confidence import rank_confidence
from vxp.observations import Boxes, read_sequence
from vxp.tracking import Tracker, TrackerConfig


def boxes(rows):
    a = np.array(rows, float)
    n = len(a)
    return Boxes(a[:, 0].astype(int), np.full(n, -1), a[:, 1:5], a[:, 5], np.ones(n, int),
                 np.arange(1, n + 1))


CFG = TrackerConfig(min_conf=0.5, hits_to_confirm=2, max_lost=10)


def walker(x0, vx, frames, y=100, conf=0.9, skip=()):
    return [(f, x0 + vx * (f - 1), y, 40, 100, conf) for f in frames if f not in skip]


def test_one_object_one_track_and_a_new_object_starts_a_track():
    rows = walker(10, 5, range(1, 21)) + walker(400, -5, range(8, 21))
    tl = Tracker(CFG).run(boxes(sorted(rows)))
    assert len(tl) == 2
    assert (tl[0].start, tl[0].end) == (1, 20) and (tl[1].start, tl[1].end) == (8, 20)
    assert tl[0].observed.all()


def test_gap_is_bridged_with_predicted_boxes():
    rows = walker(10, 5, range(1, 31), skip=range(12, 17))
    [t] = Tracker(CFG).run(boxes(rows))
    assert (t.start, t.end) == (1, 30) and len(t) == 30
    gap = (t.frames >= 12) & (t.frames <= 16)
    assert not t.observed[gap].any() and t.observed[~gap].all()
    assert np.allclose(t.boxes[gap, 0], 10 + 5 * (t.frames[gap] - 1), atol=1.0)
    assert (t.det_index[gap] == -1).all() and (t.conf[gap] == 0).all()


def test_gap_longer_than_max_lost_splits_the_track():
    rows = walker(10, 5, range(1, 41), skip=range(12, 30))
    tl = Tracker(CFG).run(boxes(rows))
    assert len(tl) == 2 and tl[0].end == 11 and tl[1].start == 30


def test_crossing_keeps_identities_under_constant_velocity():
    a = walker(100, 6, range(1, 41), y=100)
    b = walker(334, -6, range(1, 41), y=110)
    tl = Tracker(CFG).run(boxes(sorted(a + b)))
    assert len(tl) == 2
    left = next(t for t in tl if t.boxes[0, 0] < 200)
    assert left.boxes[-1, 0] > 300  # the one that started left ends right
    assert left.observed.sum() >= 38


def test_low_confidence_detections_continue_but_never_start_tracks():
    rows = walker(10, 5, range(1, 21), conf=0.9)
    rows = [(f, x, y, w, h, 0.2 if 8 <= f <= 12 else c) for f, x, y, w, h, c in rows]
    rows += walker(400, 0, range(1, 21), conf=0.2)  # never confident
    cfg = TrackerConfig(min_conf=0.5, low_conf=0.1, hits_to_confirm=2)
    tl = Tracker(cfg).run(boxes(sorted(rows)))
    assert len(tl) == 1 and tl[0].observed.all() and len(tl[0]) == 20


def test_rank_confidence_is_scale_free():
    c = np.array([3.0, -1.0, 50.0, 3.0])
    assert np.allclose(rank_confidence(c), rank_confidence(c / 100))
    assert rank_confidence(c).tolist() == [0.75, 0.25, 1.0, 0.75]


def test_deterministic_ids_on_real_data():
    seq = read_sequence(EXAMPLE)
    cfg = TrackerConfig(confidence="rank", min_conf=0.3)
    a = Tracker(cfg).run(seq.dets)
    b = Tracker(cfg).run(seq.dets)
    assert [(t.id, t.start, t.end) for t in a] == [(t.id, t.start, t.end) for t in b]
    assert [t.id for t in a] == list(range(1, len(a) + 1))


def test_centre_cost_tracks_too():
    rows = walker(10, 5, range(1, 21))
    tl = Tracker(TrackerConfig(min_conf=0.5, cost="centre", gate=0.5, hits_to_confirm=2)).run(boxes(rows))
    assert len(tl) == 1 and len(tl[0]) == 20


def test_no_detections_no_tracks():
    assert Tracker(CFG).run(Boxes.empty()) == []


def test_leftover_detections_become_unsure_tracklets_without_changing_the_tracks():
    # a confident walker; a low-confidence one the thresholds ignore; a duplicate response
    # to the walker, low and overlapping it
    rows = (walker(10, 5, range(1, 21)) + walker(400, -5, range(5, 15), y=300, conf=0.2)
            + [(f, 12 + 5 * (f - 1), 102, 40, 100, 0.1) for f in range(3, 9)])
    plain = Tracker(CFG).run(boxes(sorted(rows)))
    cfg = TrackerConfig(**{**CFG.__dict__, "leftovers": True, "keep_tentative": True})
    tl = Tracker(cfg).run(boxes(sorted(rows)))
    sure = [t for t in tl if not t.unsure]
    assert [(t.start, t.end) for t in sure] == [(t.start, t.end) for t in plain] == [(1, 20)]
    [low] = [t for t in tl if t.unsure]  # the duplicates are not tracked again
    assert (low.start, low.end) == (5, 14) and low.observed.all()
    assert np.allclose(low.boxes[:, 1], 300)


def test_weak_detections_just_before_and_after_a_track_join_it_as_leftovers():
    # a walker detected weakly in frames 1-6 (a track is only born at a confident one) and,
    # after a miss at 27, weakly from 28 on (a lost track takes no weak detection); a weak
    # stranger far away
    rows = [(*r[:5], 0.2 if r[0] <= 6 or r[0] >= 28 else 0.9)
            for r in walker(10, 5, range(1, 36), skip=[27])]
    rows += walker(500, -5, range(3, 12), y=300, conf=0.2)
    dets = boxes(sorted(rows))
    byte = {**CFG.__dict__, "low_conf": 0.0, "max_lost": 5}
    [plain] = Tracker(TrackerConfig(**byte)).run(dets)
    assert (plain.start, plain.end) == (7, 26)  # vxp track's own track is unchanged
    cfg = TrackerConfig(**{**byte, "leftovers": True, "keep_tentative": True})
    tl = Tracker(cfg).run(dets)
    [t] = [t for t in tl if not t.unsure]
    assert (t.start, t.end) == (1, 35) and not t.observed[t.frames == 27].any()
    assert t.observed[t.frames != 27].all()
    assert np.allclose(t.boxes[t.frames == 27, 0], 10 + 5 * 26)  # the gap bridged linearly
    assert sorted(dets.box[t.det_index[t.observed], 0]) == sorted(
        x for f, x, *_ in rows if x < 400)  # every row of the walker, each once
    [stranger] = [t for t in tl if t.unsure]
    assert (stranger.start, stranger.end) == (3, 11) and np.allclose(stranger.boxes[:, 1], 300)


def test_uncertain_detections_continue_only_a_track_seen_the_frame_before():
    # the walker is detected only with low confidence in frames 12..16 after a miss at 11
    rows = [r if not 12 <= r[0] <= 16 else (*r[:5], 0.2) for r in walker(10, 5, range(1, 31), skip=[11])]
    byte = TrackerConfig(**{**CFG.__dict__, "low_conf": 0.0})
    [t] = Tracker(byte).run(boxes(rows))
    assert not t.observed[(t.frames >= 11) & (t.frames <= 16)].any()  # lost: low ones unused
    seen = [r if not 12 <= r[0] <= 16 else (*r[:5], 0.2) for r in walker(10, 5, range(1, 31))]
    [t] = Tracker(byte).run(boxes(seen))
    assert t.observed[(t.frames >= 12) & (t.frames <= 16)].all()


def test_confidence_ranks_are_taken_within_each_class():
    conf = np.array([0.9, 0.1, 0.5, 0.05, 0.2])
    cls = np.array([1, 1, 1, 2, 2])
    assert rank_confidence(conf, cls).tolist() == [1.0, 1 / 3, 2 / 3, 0.5, 1.0]
    assert rank_confidence(conf, np.ones(5, int)).tolist() == rank_confidence(conf).tolist()


def test_confidence_mixture_finds_the_false_mode_whatever_the_scale():
    from vxp.confidence import ConfidenceMixture, mixture_confidence

    rng = np.random.default_rng(3)
    false = rng.normal(0.3, 0.1, 100)  # 5 % false responses, low scores
    true = rng.normal(0.85, 0.05, 1900)
    conf = np.r_[false, true]
    m = ConfidenceMixture.fit(conf)
    assert abs(m.means[0] - 0.3) < 0.05 and abs(m.means[1] - 0.85) < 0.02
    assert abs(m.weights[0] - 0.05) < 0.02
    s = mixture_confidence(conf)
    assert np.all(np.diff(s[np.argsort(conf)]) >= -1e-12)  # non-decreasing in the score
    # a threshold of 0.5 keeps almost all true detections and drops almost all false ones,
    # where a rank threshold of 0.5 would drop half of the true ones
    assert (s[100:] >= 0.5).mean() > 0.98 and (s[:100] >= 0.5).mean() < 0.1
    # the same scores on another scale (ACF-like, unbounded) give the same mixture scores
    assert np.allclose(mixture_confidence(40 * conf - 7), s, atol=1e-6)
    # too few scores, all equal, or spread evenly: no false mode, all detections confident
    even = np.linspace(60, 66, 40)
    for no in (conf[:10], np.ones(50), even):
        assert ConfidenceMixture.fit(no) is None and np.all(mixture_confidence(no) == 1.0)


def test_tracks_tell_real_people_in_the_lower_score_mode_from_false_responses():
    # MOT17's way: real people score 1.0 mostly but dip (half hidden) into a lower mode
    # that false responses share; a false response is a short track of low scores alone
    from vxp.confidence import p_true
    from vxp.observations import Boxes
    from vxp.tracking import Tracklet

    rng = np.random.default_rng(5)
    conf, tracks, real = [], [], []
    for k in range(20):  # 20 people, 60 frames each, a fifth of their scores in the dip
        n = 60
        c = np.where(rng.random(n) < 0.2, rng.uniform(0.05, 0.8, n), 1.0)
        tracks.append((len(conf), n))
        conf += c.tolist()
        real += [True] * n
    for k in range(60):  # false responses: 1-3 frames of low scores
        n = int(rng.integers(1, 4))
        tracks.append((len(conf), n))
        conf += rng.uniform(0.05, 0.8, n).tolist()
        real += [False] * n
    conf, real = np.array(conf), np.array(real)
    n = len(conf)
    dets = Boxes(np.zeros(n, np.int64), np.full(n, -1, np.int64), np.zeros((n, 4)), conf,
                 np.ones(n, np.int64), np.arange(n))
    made = [Tracklet(i + 1, np.arange(n), np.zeros((n, 4)), conf[a:a + n], np.ones(n, bool),
                     np.arange(a, a + n)) for i, (a, n) in enumerate(tracks)]
    scores_only, with_tracks = p_true(dets), p_true(dets, None, made)
    dip = conf < 1.0
    # the mixture calls the dip false; with the tracks, P(true) in the dip is the share of
    # real people's detections there (a score alone tells no more)
    assert scores_only[dip & real].mean() < 0.2
    assert abs(with_tracks[dip].mean() - real[dip].mean()) < 0.1
    assert with_tracks[~dip].min() > 0.9
    # and the log-likelihood of the truth is higher
    def ll(p):
        p = np.clip(p, 0.02, 0.98)
        return float(np.where(real, np.log(p), np.log(1 - p)).mean())
    assert ll(with_tracks) > ll(scores_only) + 0.1


def test_mixture_thresholds_track_and_stream():
    from vxp.api import solve_online, track_only, tracker_config
    from vxp.domains import get_domain

    seq = read_sequence(EXAMPLE)
    d = get_domain("pedestrians")
    for section in (d.tracker, d.abduction_tracker):
        section.update(confidence="mixture", min_conf=0.5)
    assert len(track_only(seq, tracker_config(d))) > 0
    run = solve_online(seq, d, delay=20, step=10)
    assert len(run.corrected) > 0


def test_refill_gaps_gives_a_bridged_gap_the_detection_the_online_tracker_missed():
    # the walker is unseen in 12..24 but for one weak detection at 18 on its path, which the
    # online tracker cannot use (a lost track takes no weak detections)
    rows = walker(10, 5, range(1, 31), skip=range(12, 25)) + [(18, 10 + 5 * 17, 100, 40, 100, 0.3)]
    cfg = TrackerConfig(**{**CFG.__dict__, "low_conf": 0.2, "max_lost": 20})
    [t] = Tracker(cfg).run(boxes(sorted(rows)))
    assert not t.observed[t.frames == 18].any()
    [t] = Tracker(TrackerConfig(**{**cfg.__dict__, "refill_gaps": 0.3})).run(boxes(sorted(rows)))
    at = lambda f: int(np.flatnonzero(t.frames == f)[0])
    assert t.observed[at(18)] and t.conf[at(18)] == 0.3
    assert t.observed.sum() == 30 - 13 + 1
    # the frames still unseen lie on the line between their two ends
    assert np.allclose(t.boxes[at(15), 0], 10 + 5 * 14) and np.allclose(t.boxes[at(21), 0], 10 + 5 * 20)
    # a detection off the path stays out
    off = walker(10, 5, range(1, 31), skip=range(12, 25)) + [(18, 400, 100, 40, 100, 0.3)]
    [t] = Tracker(TrackerConfig(**{**cfg.__dict__, "refill_gaps": 0.3})).run(boxes(sorted(off)))
    assert not t.observed[t.frames == 18].any()




def test_kalman_update_written_out_matches_filterpy():
    """The tracker's update does filterpy's arithmetic without its bookkeeping: the same state
    and covariance after predictions, updates and a gap."""
    from filterpy.kalman import KalmanFilter

    from vxp.tracking import _to_z, _Track

    rng = np.random.default_rng(3)
    cfg = TrackerConfig()
    box = np.array([100.0, 50.0, 40.0, 100.0])
    mine = _Track(1, 1, box, 0.9, 0, 1, cfg)
    ref = KalmanFilter(dim_x=8, dim_z=4)
    ref.F, ref.H, ref.x, ref.P = mine.kf.F.copy(), mine.kf.H.copy(), mine.kf.x.copy(), mine.kf.P.copy()
    frame = 1
    for step in (1, 1, 3, 1, 7, 1):
        frame += step
        mine.predict(frame)
        ref.x, ref.P = mine.kf.x.copy(), mine.kf.P.copy()  # predict is checked elsewhere
        box = box + np.r_[rng.normal(0, 3, 2), rng.normal(0, 1, 2)]
        mine.update(frame, box, 0.9, frame)
        ref.update(_to_z(box), R=np.diag(np.full(4, (cfg.std_pos * box[3]) ** 2)))
        assert np.allclose(mine.kf.x, ref.x, rtol=1e-12, atol=1e-9)
        assert np.allclose(mine.kf.P, ref.P, rtol=1e-12, atol=1e-9)
