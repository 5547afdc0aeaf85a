"""Scoring with TrackEval's metric classes agrees with hand-computed small cases."""

import numpy as np

from vxp.observations import Boxes
from vxp.scoring import evaluate


def rows(data, gt=False, mot15=True):
    a = np.array(data, float)
    n = len(a)
    b = Boxes(a[:, 0].astype(int), a[:, 1].astype(int), a[:, 2:6], np.ones(n),
              a[:, 6].astype(int) if a.shape[1] > 6 else np.ones(n, int), np.arange(n))
    if gt:
        b.extra = {"consider": np.ones(n), "visibility": np.ones(n), "mot15": np.full(n, mot15)}
    return b


# two objects over 4 frames
GT = rows([(f, i, 100 * i, 0, 50, 100) for f in range(1, 5) for i in (1, 2)], gt=True)


def test_perfect_tracks():
    _, c = evaluate([("s", GT, rows([(f, i + 10, 100 * i, 0, 50, 100) for f in range(1, 5)
                                      for i in (1, 2)]), 4)])
    assert c["MOTA"] == 100 and c["IDF1"] == 100 and c["IDSW"] == 0 and c["FP"] == 0
    assert abs(c["HOTA"] - 100) < 1e-6


def test_hand_computed_case():
    # object 1: tracked by id 7 in frames 1-2, then by id 8 in frames 3-4 (one IDSW)
    # object 2: missed in frame 4 (one FN); one false box in frame 1 (one FP)
    pred = [(1, 7, 100, 0, 50, 100), (2, 7, 100, 0, 50, 100), (3, 8, 100, 0, 50, 100),
            (4, 8, 100, 0, 50, 100), (1, 9, 200, 0, 50, 100), (2, 9, 200, 0, 50, 100),
            (3, 9, 200, 0, 50, 100), (1, 5, 500, 300, 50, 100)]
    _, c = evaluate([("s", GT, rows(pred), 4)])
    # MOTA = 1 - (FN + FP + IDSW) / GT = 1 - (1 + 1 + 1) / 8
    assert (c["FN"], c["FP"], c["IDSW"]) == (1, 1, 1)
    assert abs(c["MOTA"] - 62.5) < 1e-9
    # IDF1: best one-to-one id matching: 1<->7 (2 frames) or 1<->8 (2), 2<->9 (3)
    # IDTP = 5, IDFP = 8 - 5 = 3, IDFN = 8 - 5 = 3 -> IDF1 = 2*5 / (2*5 + 3 + 3) = 0.625
    assert abs(c["IDF1"] - 62.5) < 1e-9


def test_distractor_matches_are_removed_for_mot16_ground_truth():
    gt = rows([(1, 1, 0, 0, 50, 100, 1), (1, 2, 200, 0, 50, 100, 7)], gt=True, mot15=False)
    pred = rows([(1, 1, 0, 0, 50, 100), (1, 2, 200, 0, 50, 100)])
    _, c = evaluate([("s", gt, pred, 1)])
    assert c["FP"] == 0 and c["MOTA"] == 100  # the box on the static person (class 7) is not FP
    gt15 = rows([(1, 1, 0, 0, 50, 100), (1, 2, 200, 0, 50, 100)], gt=True, mot15=True)
    _, c15 = evaluate([("s", gt15, rows([(1, 1, 0, 0, 50, 100)]), 1)])
    assert c15["FN"] == 1


def test_combined_sums_counts_over_sequences():
    pred = rows([(f, i, 100 * i, 0, 50, 100) for f in range(1, 5) for i in (1, 2)])
    half = rows([(f, 1, 100, 0, 50, 100) for f in range(1, 5)])
    per, c = evaluate([("a", GT, pred, 4), ("b", GT, half, 4)])
    assert per[0]["FN"] == 0 and per[1]["FN"] == 4 and c["FN"] == 4
    assert abs(c["MOTA"] - 100 * (1 - 4 / 16)) < 1e-9


def test_mismatch_kinds_and_track_precision_recall_by_hand():
    from vxp.scoring import table2

    # target 1: track 7 (frames 1-2) ends, track 8 takes over (3-4): a recoverable switch
    # target 2: track 9 (1-2), then track 10 (3-4) while track 9 lives on elsewhere: non-recoverable
    pred = [(1, 7, 100, 0, 50, 100), (2, 7, 100, 0, 50, 100), (3, 8, 100, 0, 50, 100),
            (4, 8, 100, 0, 50, 100),
            (1, 9, 200, 0, 50, 100), (2, 9, 200, 0, 50, 100), (3, 9, 600, 0, 50, 100),
            (4, 9, 600, 0, 50, 100), (3, 10, 200, 0, 50, 100), (4, 10, 200, 0, 50, 100),
            (1, 11, 900, 300, 50, 100)]  # a false track
    t = table2(GT, rows(pred), 4)
    assert (t["recoverable"], t["nonrecoverable"], t["mismatches"]) == (1, 1, 2)
    # tracks: 7, 8, 10 fully on targets; 9 half on target 2 (2 of 4): correct; 11 false
    assert (t["tracks"], t["correct_tracks"]) == (5, 4) and t["track_precision"] == 80.0
    # targets: 1 is covered by 7 or 8 for 2 of 4 frames (half): found; 2 by 9 or 10: found
    assert (t["targets"], t["found_targets"]) == (2, 2) and t["track_recall"] == 100.0
    _, c = evaluate([("s", GT, rows(pred), 4)])
    assert c["IDSW"] == t["mismatches"]


def test_clear_matches_agree_with_trackeval_idsw_on_real_data():
    from helpers import EXAMPLE
    from vxp.api import track_only
    from vxp.observations import read_sequence
    from vxp.scoring import table2
    from vxp.tracking import TrackerConfig

    seq = read_sequence(EXAMPLE)
    pred = track_only(seq, TrackerConfig(confidence="rank", min_conf=0.2, hits_to_confirm=1))
    _, c = evaluate([("s", seq.gt, pred, seq.info.length)])
    assert table2(seq.gt, pred, seq.info.length)["mismatches"] == c["IDSW"] > 0


def test_error_analysis_counts_a_missed_link_by_the_objects_and_not_a_sighting():
    from types import SimpleNamespace

    from vxp.benchmarking import error_analysis
    from vxp.tracking import Tracklet

    def tracklet(tid, frames, x, unsure=False):
        f = np.arange(frames[0], frames[1] + 1)
        boxes = np.array([[x + 2 * k, 50, 20, 60] for k in range(len(f))], float)
        return Tracklet(tid, f, boxes, np.ones(len(f)), np.ones(len(f), bool),
                        np.arange(len(f)) + 100 * tid, unsure=unsure)

    # one target walking right over frames 1-30, seen as four fragments: 1 and 2 joined, 3 a
    # leftover seen in the gap between 2 and 4, 4 left apart as an object of its own
    parts = [tracklet(1, (1, 8), 0), tracklet(2, (10, 15), 18), tracklet(3, (17, 18), 32, True),
             tracklet(4, (20, 30), 38)]
    rows = [(f, 2 * (f - 1)) for f in range(1, 31)]
    gt = Boxes(np.array([f for f, _ in rows]), np.ones(30, np.int64),
               np.array([[x, 50, 20, 60] for _, x in rows], float), np.ones(30),
               np.ones(30, np.int64), np.arange(30))
    expl = SimpleNamespace(
        beliefs=[{"type": "same_object", "trk1": 1, "trk2": 2},
                 {"type": "seen_in_gap", "trk": 3, "trk1": 2, "trk2": 4}],
        objects=[{"id": 1, "tracks": [1, 2]}, {"id": 4, "tracks": [4]}])
    res = error_analysis(SimpleNamespace(tracklets=parts, explanation=expl), gt)
    assert res["links"] == 1 and res["links_right"] == 1
    assert res["links_missed"] == 1  # 2 -> 4; the sighting is no fragment of its own
    expl.objects = [{"id": 1, "tracks": [1, 2, 4]}]
    assert error_analysis(SimpleNamespace(tracklets=parts, explanation=expl), gt)["links_missed"] == 0
