"""The simulator's invariants, and the event scorer on hand-made cases."""

import json
from pathlib import Path

import numpy as np
import pytest

from helpers import vxp
from vxp.benchmarking import _match, occlusion_errors, score_events
from vxp.errors import VxpError
from vxp.simulation import SimConfig, _coverage, simulate


@pytest.fixture(scope="module")
def scene():
    cfg = SimConfig(seed=3, frames=300, objects=12)
    return cfg, simulate(cfg)


def test_deterministic_for_a_seed():
    a, b = simulate(SimConfig(seed=5, frames=120, objects=6)), simulate(SimConfig(seed=5, frames=120, objects=6))
    assert a["det"] == b["det"] and a["events"] == b["events"]
    c = simulate(SimConfig(seed=6, frames=120, objects=6))
    assert c["det"] != a["det"]


def test_boxes_inside_the_frame_or_crossing_a_border(scene):
    cfg, s = scene
    for f, i, x, y, w, h in s["gt"]:
        assert w > 0 and h > 0
        assert x < cfg.width and x + w > 0 and y < cfg.height and y + h > 0, (f, i)


def test_occlusion_events_agree_with_geometry(scene):
    cfg, s = scene
    boxes = {}
    for f, i, x, y, w, h in s["gt"]:
        boxes.setdefault(f, {})[i] = np.array([x, y, w, h])
    occ = [e for e in s["events"] if e["type"] == "occludes"]
    assert occ, "the scene should hold occlusions"
    for e in occ:
        p, o = e["objects"]
        t1, t2 = e["frames"]
        # in some frame of the gap the occluder is nearer and covers the person beyond the threshold
        covered = [f for f in range(t1 + 1, t2) if p in boxes.get(f, {}) and o in boxes[f]
                   and boxes[f][o][1] + boxes[f][o][3] > boxes[f][p][1] + boxes[f][p][3]
                   and _coverage(boxes[f][p], boxes[f][o][None]) > 0]
        assert covered, e
        # everyone it names hid it (was the nearer person covering it most) in some gap frame,
        # the atom's occluder first
        assert e["occluders"][0] == o
        for q in e["occluders"]:
            assert any(q in boxes.get(f, {}) and p in boxes[f]
                       and boxes[f][q][1] + boxes[f][q][3] > boxes[f][p][1] + boxes[f][p][3]
                       and _coverage(boxes[f][p], boxes[f][q][None]) > 0
                       for f in range(t1 + 1, t2)), (e, q)


def test_partners_walk_in_and_out_through_the_border_together():
    from vxp.simulation import _at_border

    cfg = SimConfig(seed=7, frames=600, objects=20, group_share=1.0)
    s = simulate(cfg)
    rows: dict = {}
    for f, i, x, y, w, h in s["gt"]:
        rows.setdefault(i, []).append((f, np.array([x, y, w, h])))
    groups = [e["objects"] for e in s["events"] if e["type"] == "moving_together"]
    assert len(groups) >= 5
    for pair in groups:
        for i in pair:
            (f0, b0), (f1, b1) = min(rows[i], key=lambda r: r[0]), max(rows[i], key=lambda r: r[0])
            # no one appears or vanishes mid-image: in view from the first frame, or entering
            assert f0 == 1 or _at_border(b0, cfg.width, cfg.height), (i, f0, b0)
            assert f1 == cfg.frames or _at_border(b1, cfg.width, cfg.height), (i, f1, b1)


@pytest.mark.parametrize("seed", [102, 103, 104])
def test_with_a_panning_camera_everyone_comes_and_goes_through_the_border(seed):
    # the harder world's camera pans: people walk in from outside its view at the time, and
    # on until out of it, not from and to the edges of a world the camera has moved across
    from vxp.simulation import _at_border

    cfg = SimConfig(seed=seed, frames=600, objects=20, hard=True)
    s = simulate(cfg)
    rows: dict = {}
    for f, i, x, y, w, h in s["gt"]:
        rows.setdefault(i, []).append((f, np.array([x, y, w, h])))
    runs = 0
    for i, rs in rows.items():
        rs.sort(key=lambda r: r[0])
        # each run of frames in view (the camera may pan away from someone and back)
        cut = [k for k in range(1, len(rs)) if rs[k][0] - rs[k - 1][0] > 1]
        for a, b in zip([0, *cut], [*cut, len(rs)]):
            (f0, b0), (f1, b1) = rs[a], rs[b - 1]
            assert f0 == 1 or _at_border(b0, cfg.width, cfg.height), (i, f0, b0)
            assert f1 == cfg.frames or _at_border(b1, cfg.width, cfg.height), (i, f1, b1)
            runs += 1
    assert runs >= 15


def test_detections_are_missing_in_detector_gaps(scene):
    cfg, s = scene
    gaps = [e for e in s["events"] if e["type"] == "missing_det"]
    assert gaps
    # the person is in the ground truth during the gap, so the gap is the detector's
    gt = {(f, i) for f, i, *_ in s["gt"]}
    for e in gaps[:50]:
        p = e["objects"][0]
        assert all((f, p) in gt for f in range(e["frames"][0], e["frames"][1] + 1))


def test_false_positives_are_short_and_unsure(scene):
    _, s = scene
    ids = {}
    for f, i, *_ in s["fp"]:
        ids.setdefault(i, []).append(f)
    assert ids and all(len(v) <= 3 for v in ids.values())
    fp_boxes = {(r[0], round(r[2], 1)) for r in s["fp"]}
    confs = [r[5] for r in s["det"] if (r[0], round(r[1], 1)) in fp_boxes]
    true = [r[5] for r in s["det"] if (r[0], round(r[1], 1)) not in fp_boxes]
    assert np.mean(confs) < np.mean(true)


def test_faces_lie_in_the_upper_part_of_their_person():
    s = simulate(SimConfig(domain="faces", seed=2, frames=100, objects=5))
    person = {(f, i): (x, y, w, h) for f, i, x, y, w, h in s["gt"]}
    for f, i, x, y, w, h in s["faces"]:
        px, py, pw, ph = person[(f, i)]
        assert px <= x and x + w <= px + pw and py <= y and y + h <= py + ph / 2


def test_in_the_harder_world_no_face_is_found_smaller_than_the_cascade_sees():
    # perspective makes far people's faces a few pixels tall; the face cascade vxp ships
    # finds none under its window, and neither does the simulated detector
    from vxp.detection import HaarCascade
    from vxp.simulation import FACE_MIN_PX

    assert FACE_MIN_PX == HaarCascade.min_size
    s = simulate(SimConfig(domain="faces", seed=109, frames=600, objects=20, hard=True))
    heights = np.array([r[5] for r in s["faces"]])
    assert (heights < FACE_MIN_PX).mean() > 0.1  # the truth has them
    found = np.array([r[4] for r in s["det"] if r[-1] == 2])
    # jitter may make a box of a face at the limit a little shorter, not a third shorter
    assert len(found) and found.min() > 0.66 * FACE_MIN_PX


def test_writes_a_sequence_folder_vxp_reads(tmp_path):
    r = vxp("simulate", "--seed", "1", "--frames", "80", "--objects", "5", "--out", tmp_path / "s")
    assert r.returncode == 0, r.stderr
    ev = json.loads((tmp_path / "s" / "gt" / "events.json").read_text())
    assert ev["atoms"] and all("(" in a for a in ev["atoms"])
    r = vxp("solve", tmp_path / "s", "--explanation", tmp_path / "e.json", "--out", tmp_path / "r.txt")
    assert r.returncode == 0, r.stderr
    r = vxp("bench", "events", tmp_path / "s", tmp_path / "e.json", "--json")
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert all(set(v) >= {"precision", "recall", "f1"} for v in res.values())
    r = vxp("bench", "events", tmp_path / "s", tmp_path / "e.json", "--errors")
    assert r.returncode == 0, r.stderr
    assert "occludes missed: " in r.stdout and "occludes false: " in r.stdout


def test_event_matching_by_type_objects_and_frames():
    true = [{"type": "exits", "objects": [3], "frames": [100, 100]},
            {"type": "exits", "objects": [4], "frames": [200, 200]}]
    assert _match([{"type": "exits", "objects": [3], "frames": [104, 104]}], true, 5) == 1
    assert _match([{"type": "exits", "objects": [3], "frames": [106, 106]}], true, 5) == 0
    assert _match([{"type": "exits", "objects": [5], "frames": [100, 100]}], true, 5) == 0
    assert _match([{"type": "exits", "objects": [None], "frames": [100, 100]}], true, 5) == 0
    # one-to-one: two predictions of one true event match once
    two = [{"type": "exits", "objects": [3], "frames": [100, 100]}] * 2
    assert _match(two, true, 5) == 1


def test_durative_events_match_by_temporal_overlap():
    true = [{"type": "moving_together", "objects": [1, 2], "frames": [1, 200]}]

    def walk(a, b):
        return [{"type": "moving_together", "objects": [1, 2], "frames": [a, b]}]

    assert _match(walk(20, 180), true, 5) == 1  # ends 20 frames off, IoU 0.8
    assert _match(walk(1, 90), true, 5) == 0  # IoU 0.45
    assert _match(walk(150, 400), true, 5) == 0


def test_score_events_on_a_hand_made_explanation(tmp_path):
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    (sim / "gt" / "gt.txt").write_text("".join(f"{f},1,100,100,40,100,1,-1,-1,-1\n" for f in range(1, 11)))
    (sim / "gt" / "false_positives.txt").write_text("5,100001,500,100,40,100,1,-1,-1,-1\n")
    (sim / "gt" / "events.json").write_text(json.dumps({"events": [
        {"type": "exits", "objects": [1], "frames": [10, 10]},
        {"type": "noise", "objects": [100001], "frames": [5, 5]}]}))
    expl = {"events": [{"type": "exits", "border": "left", "trk": 7, "t": 9},
                       {"type": "enters", "border": "left", "trk": 7, "t": 1}],
            "beliefs": [{"type": "noise", "trk": 8}],
            "tracks": [{"id": 7, "boxes": [[f, 100, 100, 40, 100] for f in range(1, 10)]},
                       {"id": 8, "boxes": [[5, 500, 100, 40, 100]]}]}
    (tmp_path / "e.json").write_text(json.dumps(expl))
    res = score_events(sim, tmp_path / "e.json")
    assert res["exits"]["f1"] == 1.0 and res["noise"]["f1"] == 1.0
    assert res["enters"]["precision"] == 0.0 and res["enters"]["true"] == 0
    # a hand-checked truth that lists only some types is scored on those alone
    doc = json.loads((sim / "gt" / "events.json").read_text())
    (sim / "gt" / "events.json").write_text(json.dumps({**doc, "types": ["exits"]}))
    assert set(score_events(sim, tmp_path / "e.json")) == {"exits"}
    (sim / "gt" / "events.json").write_text(json.dumps({**doc, "types": "exits"}))
    with pytest.raises(VxpError, match="'types' must be a list"):
        score_events(sim, tmp_path / "e.json")


def test_the_bundled_movies_scene_truth_names_people_seen_then():
    # every hand-checked event names ground-truth people present in its frames, the one
    # behind covered at least half by the nearer one somewhere in them
    from vxp.observations import read_groundtruth

    root = Path(__file__).resolve().parents[2] / "examples" / "pets09-movie"
    doc = json.loads((root / "gt" / "events.json").read_text())
    gt = read_groundtruth(root / "gt" / "gt.txt")
    assert set(doc["types"]) == {e["type"] for e in doc["events"]} == {"passing_behind", "moving_together"}
    at = {(int(f), int(i)): b for f, i, b in zip(gt.frame, gt.ids, gt.box)}
    for e in doc["events"]:
        a, b = e["objects"]
        frames = range(e["frames"][0], e["frames"][1] + 1)
        assert all((f, a) in at and (f, b) in at for f in frames), e
        if e["type"] == "passing_behind":
            def cover(f):
                p, q = at[f, a], at[f, b]
                w = min(p[0] + p[2], q[0] + q[2]) - max(p[0], q[0])
                h = min(p[1] + p[3], q[1] + q[3]) - max(p[1], q[1])
                return max(w, 0) * max(h, 0) / (p[2] * p[3])
            assert max(cover(f) for f in frames) >= 0.5, e
            assert all(at[f, b][1] + at[f, b][3] > at[f, a][1] + at[f, a][3] for f in frames), e


def test_occlusion_errors_say_what_became_of_each_missed_and_false_occlusion(tmp_path):
    # people 1, 2 and 3 stand apart for 60 frames; the truth: 1 hidden by 2 from 10 to 20,
    # 3 hidden by 2 from 40 to 50
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    x = {1: 100, 2: 300, 3: 500}
    (sim / "gt" / "gt.txt").write_text("".join(f"{f},{p},{x[p]},100,40,100,1,-1,-1,-1\n"
                                               for f in range(1, 61) for p in x))
    (sim / "gt" / "events.json").write_text(json.dumps({"events": [
        {"type": "occludes", "objects": [1, 2], "frames": [10, 20]},
        {"type": "occludes", "objects": [3, 2], "frames": [40, 50]}]}))

    def track(tid, person, a, b):
        return {"id": tid, "boxes": [[f, x[person], 100, 40, 100] for f in range(a, b + 1)]}

    expl = {"events": [
        # 1 hidden, but by 3: a miss (another occluder) and a false occlusion at once
        {"type": "occludes", "trk1": 7, "trk2": 8, "trk3": 12, "t1": 10, "t2": 20},
        # 3's gap explained as the detector's
        {"type": "missing_det", "trk1": 10, "trk2": 11, "t1": 40, "t2": 50},
        # 1's track continued by 3's: an identity error
        {"type": "occludes", "trk1": 8, "trk2": 10, "trk3": 9, "t1": 30, "t2": 31}],
        "beliefs": [],
        "tracks": [track(7, 1, 1, 10), track(8, 1, 20, 30), track(9, 2, 1, 60),
                   track(12, 3, 1, 30), track(10, 3, 31, 40), track(11, 3, 50, 60)]}
    (tmp_path / "e.json").write_text(json.dumps(expl))
    res = occlusion_errors(sim, tmp_path / "e.json")
    assert {k: n for k, n in res["missed"].items() if n} == {"another occluder": 1, "a detector miss": 1}
    assert {k: n for k, n in res["false"].items() if n} == {"another occluder in the truth": 1,
                                                            "joins two people": 1}
    # and one by one, by ground-truth ids (a false one with the explanation's tracks)
    assert {"side": "missed", "reason": "another occluder", "person": 1, "occluders": [2],
            "frames": [10, 20]} in res["cases"]
    assert {"side": "false", "reason": "joins two people", "person": [1, 3], "occluders": [2],
            "frames": [30, 31], "tracks": [8, 10, 9]} in res["cases"]
    assert len(res["cases"]) == 4
    occ = score_events(sim, tmp_path / "e.json")["occludes"]
    assert sum(res["missed"].values()) == occ["true"] - round(occ["recall"] * occ["true"]) == 2
    assert sum(res["false"].values()) == occ["predicted"] - round(occ["precision"] * occ["predicted"]) == 2


def test_a_complex_event_names_the_people_its_object_follows_then():
    from vxp.benchmarking import predicted_events

    # object 1 is tracks 1 (person 5, frames 1-50) and 2 (person 6, frames 60-100): an
    # identity error. Its event at 70-90 is about person 6, whom it follows then.
    expl = {"events": [{"type": "passing_behind", "o1": 1, "o2": 3, "t1": 70, "t2": 90}],
            "beliefs": [],
            "objects": [{"id": 1, "tracks": [1, 2]}, {"id": 3, "tracks": [3]}],
            "tracks": [{"id": 1, "start": 1, "end": 50, "boxes": [[f, 0, 0, 1, 1] for f in range(1, 51)]},
                       {"id": 2, "start": 60, "end": 100, "boxes": [[f, 0, 0, 1, 1] for f in range(60, 101)]},
                       {"id": 3, "start": 1, "end": 100, "boxes": [[f, 0, 0, 1, 1] for f in range(1, 101)]}]}
    [e] = predicted_events(expl, {1: 5, 2: 6, 3: 7}, {})
    assert e["objects"] == [6, 7]
    # without a table of objects (older explanations) the object's own track decides
    del expl["objects"]
    [e] = predicted_events(expl, {1: 5, 2: 6, 3: 7}, {})
    assert e["objects"] == [5, 7]


def test_belongs_to_accuracy_judges_the_person_in_each_frame(tmp_path):
    # persons 1 (left) and 2 (right), their faces; person track 7 follows 1 in frames 1-10,
    # then (an identity switch) 2 in 11-30; face track 20 is 1's face in 1-10, given to 7:
    # right, although track 7 mostly follows 2. Face track 21 is 2's face in 11-20, given to
    # track 8 (which follows 1 throughout): wrong.
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    rows = [f"{f},1,100,100,40,100,1,-1,-1,-1\n" for f in range(1, 31)]
    rows += [f"{f},2,400,100,40,100,1,-1,-1,-1\n" for f in range(1, 31)]
    (sim / "gt" / "gt.txt").write_text("".join(rows))
    faces = [f"{f},1,112,104,16,14,1,-1,-1,-1\n" for f in range(1, 31)]
    faces += [f"{f},2,412,104,16,14,1,-1,-1,-1\n" for f in range(1, 31)]
    (sim / "gt" / "faces.txt").write_text("".join(faces))
    (sim / "gt" / "events.json").write_text(json.dumps({"events": []}))
    expl = {"events": [], "beliefs": [{"type": "belongs_to", "face": 20, "person": 7},
                                      {"type": "belongs_to", "face": 21, "person": 8}],
            "tracks": [{"id": 7, "boxes": [[f, 100 if f <= 10 else 400, 100, 40, 100] for f in range(1, 31)]},
                       {"id": 8, "boxes": [[f, 100, 100, 40, 100] for f in range(11, 31)]},
                       {"id": 20, "class": "face", "boxes": [[f, 112, 104, 16, 14] for f in range(1, 11)]},
                       {"id": 21, "class": "face", "boxes": [[f, 412, 104, 16, 14] for f in range(11, 21)]}]}
    (tmp_path / "e.json").write_text(json.dumps(expl))
    res = score_events(sim, tmp_path / "e.json")
    assert res["belongs_to"]["face_tracks"] == 2
    assert res["belongs_to"]["accuracy"] == 0.5


def test_a_face_given_to_fragments_of_its_person_is_judged_by_the_one_seen_then(tmp_path):
    # person 1's face track 20 (frames 1-10) belongs to person tracks 7 (frames 1-10, person
    # 1) and 9 (frames 11-30: one object with 7; person 1 in 11-12, then person 2, so its
    # owner is 2). In frames 1-10 track 7 shows the face's person: all right.
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    rows = [f"{f},1,{100 if f <= 12 else 700},100,40,100,1,-1,-1,-1\n" for f in range(1, 31)]
    rows += [f"{f},2,400,100,40,100,1,-1,-1,-1\n" for f in range(13, 31)]
    (sim / "gt" / "gt.txt").write_text("".join(rows))
    (sim / "gt" / "faces.txt").write_text("".join(f"{f},1,112,104,16,14,1,-1,-1,-1\n" for f in range(1, 11)))
    (sim / "gt" / "events.json").write_text(json.dumps({"events": []}))
    expl = {"events": [], "beliefs": [{"type": "belongs_to", "face": 20, "person": 7},
                                      {"type": "belongs_to", "face": 20, "person": 9}],
            "objects": [{"id": 1, "tracks": [7, 9]}],
            "tracks": [{"id": 7, "boxes": [[f, 100, 100, 40, 100] for f in range(1, 11)]},
                       {"id": 9, "boxes": [[f, 100 if f <= 12 else 400, 100, 40, 100] for f in range(11, 31)]},
                       {"id": 20, "class": "face", "boxes": [[f, 112, 104, 16, 14] for f in range(1, 11)]}]}
    (tmp_path / "e.json").write_text(json.dumps(expl))
    assert score_events(sim, tmp_path / "e.json")["belongs_to"]["accuracy"] == 1.0
    # given to track 9 alone, the face is judged by 9's person, the one nearest its frames
    expl["beliefs"] = expl["beliefs"][1:]
    (tmp_path / "e.json").write_text(json.dumps(expl))
    assert score_events(sim, tmp_path / "e.json")["belongs_to"]["accuracy"] == 0.0


def test_a_face_whose_person_is_unseen_is_right_to_have_a_missing_person(tmp_path):
    # person 2's face track 22 (frames 1-10); the detector sees person 2 in frames 1-4 only.
    # missing_person(22) is right in frames 5-10, where no person detection shows person 2.
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    (sim / "det").mkdir()
    (sim / "gt" / "gt.txt").write_text("".join(f"{f},2,400,100,40,100,1,-1,-1,-1\n" for f in range(1, 11)))
    (sim / "gt" / "faces.txt").write_text("".join(f"{f},2,412,104,16,14,1,-1,-1,-1\n" for f in range(1, 11)))
    dets = [f"{f},-1,401,100,40,100,1,1,-1,-1\n" for f in range(1, 5)]
    dets += [f"{f},-1,412,104,16,14,1,2,-1,-1\n" for f in range(1, 11)]
    (sim / "det" / "det.txt").write_text("".join(dets))
    (sim / "gt" / "events.json").write_text(json.dumps({"events": []}))
    expl = {"events": [], "beliefs": [{"type": "missing_person", "face": 22}],
            "tracks": [{"id": 22, "class": "face", "boxes": [[f, 412, 104, 16, 14] for f in range(1, 11)]}]}
    (tmp_path / "e.json").write_text(json.dumps(expl))
    assert score_events(sim, tmp_path / "e.json")["belongs_to"]["accuracy"] == 0.6


def test_truth_tracks_follow_one_object_each_and_abduction_starts_from_them(tmp_path):
    from vxp.api import solve_sequence, with_tracks
    from vxp.benchmarking import scene_truth, truth_tracks
    from vxp.domains import get_domain
    from vxp.geometry import iou_matrix
    from vxp.observations import read_sequence
    from vxp.simulation import write_scene
    from vxp.tracking import tracklets_from_ids

    cfg = SimConfig(seed=4, frames=150, objects=6)
    path = write_scene(simulate(cfg), cfg, tmp_path / "s")
    seq, truth = read_sequence(path), scene_truth(path)
    tracks = truth_tracks(seq.dets, truth)
    tracklets = tracklets_from_ids(tracks, tracks.ids, max_gap=5)
    assert tracklets
    owners = []
    for t in tracklets:
        obs = np.flatnonzero(t.observed)
        assert np.all(np.diff(t.frames[obs]) - 1 <= 5)  # cut where unseen longer than max_gap
        assert np.array_equal(t.boxes[obs], seq.dets.box[t.det_index[obs]])
        who = set()
        for f, b in zip(t.frames[obs], t.boxes[obs]):
            here = truth.frame == f
            iou = iou_matrix(b[None], truth.box[here])[0]
            assert iou.max() >= 0.5
            who.add(int(truth.ids[here][np.argmax(iou)]))
        assert len(who) == 1  # one object each
        owners.append(who.pop())
    # one object's tracklets do not overlap in time
    for o in set(owners):
        spans = sorted((t.start, t.end) for t, w in zip(tracklets, owners) if w == o)
        assert all(a[1] < b[0] for a, b in zip(spans, spans[1:]))
    # abduction over them (half of them, so that the tracker's could not pass): its tracks
    # are these tracklets, cut as the tracker's are (each the detections of one of them),
    # covering all they hold
    seq, tracklets = with_tracks(seq, get_domain("pedestrians"), tracks)
    tracklets = tracklets[::2]
    run = solve_sequence(seq, get_domain("pedestrians"), tracklets=tracklets)
    of = {int(i): k for k, t in enumerate(tracklets) for i in t.det_index[t.observed]}
    for t in run.tracklets:
        assert len({of[int(i)] for i in t.det_index[t.observed]}) == 1
    assert {int(i) for t in run.tracklets for i in t.det_index[t.observed]} == set(of)


def test_an_occlusion_by_two_people_matches_an_explanation_naming_either(tmp_path):
    # 1 is hidden from 10 to 20; 2 and 3 stand beside it
    sim = tmp_path / "s"
    (sim / "gt").mkdir(parents=True)
    x = {1: 100, 2: 300, 3: 500}
    (sim / "gt" / "gt.txt").write_text("".join(f"{f},{p},{x[p]},100,40,100,1,-1,-1,-1\n"
                                               for f in range(1, 31) for p in x))
    tracks = [{"id": 7, "boxes": [[f, 100, 100, 40, 100] for f in range(1, 11)]},
              {"id": 8, "boxes": [[f, 100, 100, 40, 100] for f in range(20, 31)]},
              {"id": 9, "boxes": [[f, 300, 100, 40, 100] for f in range(1, 31)]},
              {"id": 12, "boxes": [[f, 500, 100, 40, 100] for f in range(1, 31)]}]
    by_3 = {"type": "occludes", "trk1": 7, "trk2": 8, "trk3": 12, "t1": 10, "t2": 20}

    def f1(truth: dict, events: list) -> float:
        (sim / "gt" / "events.json").write_text(json.dumps({"events": [truth]}))
        (tmp_path / "e.json").write_text(json.dumps({"events": events, "beliefs": [], "tracks": tracks}))
        return score_events(sim, tmp_path / "e.json")["occludes"]["f1"]

    hidden_by_2 = {"type": "occludes", "objects": [1, 2], "frames": [10, 20]}
    assert f1(hidden_by_2, [by_3]) == 0.0
    # the truth says it went from behind 2 to behind 3: naming 3 is right
    assert f1({**hidden_by_2, "occluders": [2, 3]}, [by_3]) == 1.0
    # the explanation says it was hidden by 3, then by 2 (occluded_in_turn): right too
    in_turn = {"type": "occluded_in_turn", "trk1": 7, "trk2": 8, "trk3": 12, "trk4": 9, "t1": 10, "t2": 20}
    assert f1(hidden_by_2, [by_3, in_turn]) == 1.0
    assert f1(hidden_by_2, [by_3, {**in_turn, "trk4": 12}]) == 0.0
    # the first occluder's track shows nobody (13 stands where no one is); the second is 2
    tracks.append({"id": 13, "boxes": [[f, 900, 400, 40, 100] for f in range(1, 31)]})
    nobody = {**by_3, "trk3": 13}
    assert f1(hidden_by_2, [nobody]) == 0.0
    assert f1(hidden_by_2, [nobody, {**in_turn, "trk3": 13}]) == 1.0


def test_the_hard_world_is_harder_in_the_ways_it_says():
    import numpy as np

    from vxp.simulation import SimConfig, simulate

    easy, hard = simulate(SimConfig(seed=7)), simulate(SimConfig(seed=7, hard=True))

    def fp_lengths(scene):
        ids = [r[1] for r in scene["fp"]]
        return np.array([ids.count(i) for i in sorted(set(ids))])

    assert fp_lengths(easy).max() <= 3 and fp_lengths(hard).max() >= 10  # persistent ones

    # perspective: a box's height follows its foot row
    g = np.array([r[2:] for r in hard["gt"]])
    assert np.corrcoef(g[:, 1] + g[:, 3], g[:, 3])[0, 1] > 0.9
    ge = np.array([r[2:] for r in easy["gt"]])
    assert np.corrcoef(ge[:, 1] + ge[:, 3], ge[:, 3])[0, 1] < 0.9
    # faces are detected with or without their person's box (and some false ones)

    def alone(scene):
        persons = {}
        for r in scene["det"]:
            if r[-1] == 1:
                persons.setdefault(r[0], []).append(r[1:5])
        faces = [r for r in scene["det"] if r[-1] == 2]
        inside = [any(x <= f[1] + f[3] / 2 <= x + w and y <= f[2] + f[4] / 2 <= y + h
                      for x, y, w, h in persons.get(f[0], [])) for f in faces]
        return 1 - np.mean(inside)

    assert alone(simulate(SimConfig(seed=7, domain="faces"))) < 0.02
    assert alone(simulate(SimConfig(seed=7, hard=True, domain="faces"))) > 0.05


def test_hard_misses_come_in_runs_at_about_the_same_rate():
    import numpy as np

    from vxp.simulation import SimConfig, simulate

    def runs_and_rate(scene):
        detected = {}
        for r in scene["det"]:
            detected.setdefault(r[0], []).append(r[1:5])
        lengths, missed, total = [], 0, 0
        by_person = {}
        for r in scene["gt"]:
            by_person.setdefault(r[1], []).append(r)
        for rows in by_person.values():
            run = 0
            for f, _, x, y, w, h in rows:
                hit = any(abs(b[0] - x) < 0.3 * w and abs(b[1] - y) < 0.3 * h for b in detected.get(f, []))
                total += 1
                if not hit:
                    missed += 1
                    run += 1
                elif run:
                    lengths.append(run)
                    run = 0
        return np.mean(lengths), missed / total

    easy_len, easy_rate = runs_and_rate(simulate(SimConfig(seed=9)))
    hard_len, hard_rate = runs_and_rate(simulate(SimConfig(seed=9, hard=True)))
    assert hard_len > 2 * easy_len and abs(hard_rate - easy_rate) < 0.1


def test_events_of_face_tracks_are_not_scored_against_peoples_truth():
    from vxp.benchmarking import predicted_events

    expl = {"tracks": [{"id": 1, "class": "person"}, {"id": 2, "class": "face"}], "objects": [],
            "events": [{"type": "enters", "border": "left", "trk": 1, "t": 5},
                       {"type": "enters", "border": "left", "trk": 2, "t": 6},
                       {"type": "missing_det", "trk1": 2, "trk2": 2, "t1": 9, "t2": 12}],
            "beliefs": [{"type": "belongs_to", "face": 2, "person": 1}]}
    got = predicted_events(expl, {1: 7}, {2: 7})
    assert [e["type"] for e in got] == ["enters", "belongs_to"] and got[0]["objects"] == [7]
