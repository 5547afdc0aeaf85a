"""Facts about gaps: the tracker's bridged gaps become inner_gap/3, and the tracks that may
hide them gap_occluder/4 with the share of the hidden box they cover."""

import re

import numpy as np

from vxp.domains import ENCODINGS, get_domain
from vxp.facts import FactConfig, inner_gaps, make_facts
from vxp.observations import SeqInfo
from vxp.schema import signatures_used
from vxp.tracking import Tracklet


def _track(tid, first, boxes, observed):
    n = len(boxes)
    return Tracklet(tid, np.arange(first, first + n), np.asarray(boxes, float), np.ones(n),
                    np.asarray(observed, bool), np.arange(n), 1, True)


def _scene(occluder_x):
    # track 1 walks right, undetected in frames 11..14 (predicted there); track 2 stands
    obs = [True] * 10 + [False] * 4 + [True] * 6
    walker = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(20)], obs)
    stander = _track(2, 1, [[occluder_x, 195, 50, 110]] * 20, [True] * 20)
    return walker, stander


def test_bridged_gaps_are_found_between_detected_frames():
    walker, _ = _scene(150)
    assert inner_gaps(walker) == [(10, 15)]
    assert inner_gaps(_track(3, 5, [[0, 0, 1, 1]] * 3, [True] * 3)) == []


def test_inner_gap_facts_name_the_occluder_and_its_cover():
    info = SeqInfo("s", 640, 480, 20)
    text = make_facts(list(_scene(150)), info, FactConfig()).text
    assert "inner_gap(1,10,15)." in text
    [p] = re.findall(r"gap_occluder\(1,10,2,(\d+)\)\.", text)
    # the predicted box (40 wide, at x 150..175) lies inside the occluder's 150..200 for a
    # frame: fully covered at best
    assert int(p) == 100
    for f in (10, 15):  # the boxes the preconditions look at
        assert re.search(rf"box\(1,{f},", text) and re.search(rf"box\(2,{f},", text)
    far = make_facts(list(_scene(500)), info, FactConfig()).text
    assert "inner_gap(1,10,15)." in far and "gap_occluder" not in far


# ------------------------------------------------------------------ the ground plane

def test_ground_plane_fit_flags_boxes_of_the_wrong_size():
    from vxp.evidence import SequenceModel, ground_plane, track_evidence

    # people whose height grows with the foot row (h = 0.4 y_bottom - 20), one "person" 3x
    # too small for where it stands (a false detection on a shop window, say)
    rng = np.random.default_rng(0)
    people = []
    for k in range(6):
        y0 = 150 + 40 * k
        rows = []
        for f in range(30):
            yb = y0 + f
            h = (0.4 * yb - 20) * (1 + 0.02 * rng.standard_normal())
            rows.append([50 + 10 * k, yb - h, h / 2.5, h])
        people.append(_track(k + 1, 1, rows, [True] * 30))
    fake = _track(9, 1, [[400, 300 - 20, 8, 20]] * 10, [True] * 10)
    plane = ground_plane(people + [fake])
    a, b, sigma, weight = plane[1]
    assert abs(a - 0.4) < 0.05 and sigma < 0.05 + 1e-9 and weight > 0.9
    model = SequenceModel(640, 480, plane=plane)
    half = np.full(400, 0.5)  # scores that say nothing: only the plane speaks
    assert all(track_evidence(t, half, model) > 0 for t in people)
    assert track_evidence(fake, half, model) < -5
    # no plane (a moving camera, people at one depth): no evidence either way
    assert track_evidence(fake, half, SequenceModel(640, 480)) == 0


def test_tracks_are_cut_where_they_meet_and_the_tracker_links_kept_as_prior():
    from vxp.cuts import PIECES, encounter_cuts, split_tracklets

    # 1 walks right, 2 walks left; they overlap most at frame 21 (same x)
    a = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    b = _track(2, 1, [[300 - 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    far = _track(3, 1, [[600, 10, 20, 50]] * 40, [True] * 40)
    assert encounter_cuts([a, b, far], 0.3) == {0: [21], 1: [21]}
    # a stream at frame 22 is still inside the meeting: no cut yet; once it is over, the cut
    # is where the whole run puts it
    assert encounter_cuts([a, b, far], 0.3, until=22) == {}
    assert encounter_cuts([a, b, far], 0.3, until=40) == {0: [21], 1: [21]}
    pieces, prior = split_tracklets([a, b, far], encounter_iou=0.3)
    assert [(t.id, t.start, t.end) for t in pieces] == [(1, 1, 20), (2, 21, 40), (3, 1, 20),
                                                         (4, 21, 40), (5, 1, 40)]
    assert prior == [(1, 2), (3, 4)]
    stable, prior = split_tracklets([a, b, far], encounter_iou=0.3, stable_ids=True)
    assert [t.id for t in stable] == [PIECES, PIECES + 1, 2 * PIECES, 2 * PIECES + 1, 3 * PIECES]
    assert prior == [(PIECES, PIECES + 1), (2 * PIECES, 2 * PIECES + 1)]
    # gaps: cut where 3 or more frames in a row were only predicted
    obs = [True] * 10 + [False] * 4 + [True] * 6
    g = _track(1, 1, [[100, 200, 40, 100]] * 20, obs)
    pieces, prior = split_tracklets([g], min_gap=3)
    assert [(t.start, t.end) for t in pieces] == [(1, 10), (15, 20)] and prior == [(1, 2)]
    pieces, prior = split_tracklets([g], min_gap=5)  # a 4-frame gap stays bridged
    assert [(t.start, t.end) for t in pieces] == [(1, 20)] and prior == []


def test_a_face_track_is_cut_where_the_person_holding_it_changes():
    from dataclasses import replace

    from vxp.cuts import part_cuts, split_tracklets

    # two people cross at frame 21; the face tracker swaps their faces there: face track 3
    # rides on person 1 until frame 20, then on person 2
    p1 = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    p2 = _track(2, 1, [[300 - 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    swapped = [[110 + 5 * k, 205, 20, 20] for k in range(20)] + \
              [[310 - 5 * k, 205, 20, 20] for k in range(20, 40)]
    f3 = replace(_track(3, 1, swapped, [True] * 40), cls=2)
    kept = replace(_track(4, 1, [[110 + 5 * k, 205, 20, 20] for k in range(40)], [True] * 40),
                   cls=2)
    # at frame 21 the two people's boxes coincide (either holds it): the cut is at 22
    assert part_cuts([p1, p2, f3, kept], part_cls=2, whole_cls=1) == {2: [22]}
    # a face that leaves its person for a frame or two (box jitter) is not cut
    jitter = [[110 + 5 * k, 205, 20, 20] for k in range(40)]
    jitter[10] = jitter[11] = [310 - 50, 205, 20, 20]
    f5 = replace(_track(5, 1, jitter, [True] * 40), cls=2)
    assert part_cuts([p1, p2, f5], 2, 1) == {}
    pieces, prior = split_tracklets([p1, p2, f3], parts=(2, 1))
    assert [(t.id, t.cls, t.start, t.end) for t in pieces] == [(1, 1, 1, 40), (2, 1, 1, 40),
                                                                (3, 2, 1, 21), (4, 2, 22, 40)]
    assert prior == [(3, 4)]


def test_person_tracks_are_cut_where_they_take_another_face_seen_at_the_same_time():
    from dataclasses import replace

    from vxp.cuts import split_tracklets, whole_cuts

    # two people cross at frame 21 and the person tracker swaps them there: track 1 follows
    # the walker going right until frame 20, then the one going left (and track 2 the other
    # way round), while the face tracker follows each face throughout (faces 3 and 4)
    right = [[100 + 5 * k, 200, 40, 100] for k in range(40)]
    left = [[300 - 5 * k, 200, 40, 100] for k in range(40)]
    p1 = _track(1, 1, right[:20] + left[20:], [True] * 40)
    p2 = _track(2, 1, left[:20] + right[20:], [True] * 40)
    f3 = replace(_track(3, 1, [[b[0] + 10, 205, 20, 20] for b in right], [True] * 40), cls=2)
    f4 = replace(_track(4, 1, [[b[0] + 10, 205, 20, 20] for b in left], [True] * 40), cls=2)
    # at frame 21 the two boxes coincide and track 1 holds both faces: it is cut where the
    # other face starts (21), track 2 where it next holds one (22)
    assert whole_cuts([p1, p2, f3, f4], part_cls=2, whole_cls=1) == {0: [21], 1: [22]}
    pieces, prior = split_tracklets([p1, p2, f3, f4], parts=(2, 1))
    assert [(t.cls, t.start, t.end) for t in pieces if t.cls == 1] == [(1, 1, 20), (1, 21, 40),
                                                                     (1, 1, 21), (1, 22, 40)]
    # the faces are cut there too (their holders change): four continuations to judge
    assert len(prior) == 4
    # a face track lost and found again (its pieces never seen at once) is one face: no cut
    f5 = replace(_track(5, 1, [[b[0] + 10, 205, 20, 20] for b in right[:20]], [True] * 20), cls=2)
    f6 = replace(_track(6, 21, [[b[0] + 10, 205, 20, 20] for b in right[20:]], [True] * 20), cls=2)
    straight = _track(7, 1, right, [True] * 40)
    assert whole_cuts([straight, f5, f6], 2, 1) == {}


def test_p_true_is_the_mixture_posterior_or_the_share_the_tracker_confirms():
    from vxp.confidence import mixture_confidence, p_true
    from vxp.observations import Boxes

    rng = np.random.default_rng(1)
    conf = np.r_[rng.normal(10, 3, 60), rng.normal(60, 10, 400)]
    n = len(conf)
    dets = Boxes(np.arange(n), np.full(n, -1), np.ones((n, 4)), conf, np.ones(n, np.int64), np.arange(n))
    p = p_true(dets)
    assert np.allclose(p, mixture_confidence(conf))
    assert p[:60].mean() < 0.1 < 0.9 < p[60:].mean()
    # scores all equal say nothing: the prior the caller gives, else 0.5
    same = Boxes(np.arange(n), np.full(n, -1), np.ones((n, 4)), np.ones(n), np.ones(n, np.int64), np.arange(n))
    assert np.allclose(p_true(same), 0.5) and np.allclose(p_true(same, {1: 0.8}), 0.8)


def test_leftovers_on_a_gap_path_are_sightings_and_the_corrected_track_passes_through_them():
    from vxp.correction import correct, weave_sightings

    a = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    b = _track(2, 21, [[200 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    on_path = _track(3, 14, [[165 + 5 * k, 200, 40, 100] for k in range(3)], [True] * 3)
    off_path = _track(4, 14, [[500, 10, 40, 100]] * 3, [True] * 3)
    for t in (on_path, off_path):
        t.unsure = True
    text = make_facts([a, b, on_path, off_path], SeqInfo("s", 640, 480, 40), FactConfig()).text
    assert "gap_detection(1,2,3)." in text and "gap_detection(1,2,4)" not in text
    links, hidden = weave_sightings([a, b, on_path, off_path], [(1, 2)], [(3, 1, 2)])
    assert links == [(1, 3), (3, 2)] and hidden == set()
    rows, objects = correct([a, b, on_path, off_path], links, {4} | hidden)
    assert [o.tracks for o in objects] == [[1, 3, 2]]
    at = rows.box[rows.frame == 15][0]
    assert np.allclose(at, on_path.boxes[1])  # the sighting's box, not an interpolated one
    # a sighting inside a track's own bridged gap is covered by the track: left out
    assert weave_sightings([a, on_path], [], [(3, 1, 1)]) == ([], {3})



def test_leftover_tracklets_change_no_cut_fit_or_candidate_of_the_confident_tracks():
    from vxp.cuts import encounter_cuts
    from vxp.facts import TrackSummary, link_candidates

    a = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    b = _track(2, 1, [[300 - 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    c = _track(3, 1, [[300 - 5 * k, 200, 40, 100] for k in range(40)], [True] * 40)
    c.unsure = True  # a leftover tracklet crossing a as b does
    assert encounter_cuts([a, b, c], 0.3) == {0: [21], 1: [21]}
    c.unsure = False
    assert 2 in encounter_cuts([a, b, c], 0.3)
    # one end, two confident and two leftover starts after it: with one candidate per end,
    # the best confident one and the best leftover one are both kept
    n = 5
    ends = np.array([10, 50, 50, 50, 50])
    starts = np.array([1, 12, 13, 12, 13])
    box = np.tile([100.0, 200, 40, 100], (n, 1))
    s = TrackSummary(np.arange(1, n + 1), starts, ends, box, box, np.zeros((n, 2)), np.zeros((n, 2)),
                     np.ones(n, np.int64), np.array([False, False, False, True, True]))
    got = {(i, j) for i, j, _ in link_candidates(s, FactConfig(max_links_per_track=1))}
    assert got == {(0, 1), (0, 3)}
    # a domain that forbids links to leftovers generates none
    assert {(i, j) for i, j, _ in link_candidates(s, FactConfig(leftover_links=False))} == {(0, 1), (0, 2)}
    s.unsure = np.zeros(n, bool)  # no leftovers at all
    assert {(i, j) for i, j, _ in link_candidates(s, FactConfig(max_links_per_track=1))} == {(0, 1)}
    # a leftover tracklet standing over a confident track's gap is no occluder
    walker, stander = _scene(150)
    info = SeqInfo("s", 640, 480, 20)
    assert "gap_occluder(1,10,2," in make_facts([walker, stander], info, FactConfig()).text
    stander.unsure = True
    assert "gap_occluder" not in make_facts([walker, stander], info, FactConfig()).text
    # the ground plane is fitted on confident tracks only
    rows = [[50, 300 - (0.4 * (300 + f) - 20), 20, 0.4 * (300 + f) - 20] for f in range(30)]
    people = [_track(k, 1, [[x + 10 * k, *r[1:]] for x, *_ in [rows[0]] for r in rows], [True] * 30)
              for k in range(1, 5)]
    odd = [_track(10 + k, 1, [[400 + 5 * k, 100, 30, 300]] * 30, [True] * 30) for k in range(8)]
    for t in odd:
        t.unsure = True
    from vxp.evidence import ground_plane

    assert ground_plane(people + odd) == ground_plane(people)


def test_an_occluder_cut_apart_is_still_one_occluder_for_the_facts():
    walker, stander = _scene(150)
    first = _track(2, 1, [[150, 195, 50, 110]] * 12, [True] * 12)
    second = _track(3, 13, [[150, 195, 50, 110]] * 8, [True] * 8)
    info = SeqInfo("s", 640, 480, 20)
    text = make_facts([walker, first, second], info, FactConfig(), prior=[(2, 3)]).text
    assert re.search(r"gap_occluder\(1,10,2,\d+\)\.", text)
    assert "box(3,15," in text  # where the occluder is at the gap's far end
    assert "occluder_at(2,15,3)." in text  # and which piece shows it there
    assert "gap_occluder" not in make_facts([walker, first, second], info, FactConfig()).text


def test_an_occluder_unseen_itself_stands_where_the_tracker_carried_it():
    # the occluder is cut into pieces 2 (1..11) and 3 (15..20) at frames the tracker only
    # predicted (12..14): with occluder_gaps >= 3 it is one occluder, standing between its
    # pieces, so at the walker's gap end (15) it is piece 3 and at frame 13 piece 2
    walker, _ = _scene(150)
    first = _track(2, 1, [[150, 195, 50, 110]] * 11, [True] * 11)
    second = _track(3, 15, [[170, 195, 50, 110]] * 6, [True] * 6)
    info = SeqInfo("s", 640, 480, 20)
    facts = lambda gaps: make_facts([walker, first, second], info, FactConfig(occluder_gaps=gaps),
                                    prior=[(2, 3)]).text
    assert "gap_occluder" not in facts(0) and "gap_occluder" not in facts(2)
    text = facts(3)
    assert re.search(r"gap_occluder\(1,10,2,\d+\)\.", text)
    assert "box(2,10,150,195,200,305)." in text and "box(3,15,170,195,220,305)." in text
    assert "occluder_at(2,15,3)." in text
    # at frame 11 the occluder's last seen box covers the walker's whole box
    assert "gap_occluder(1,10,2,100)." in text
    # an occluder carried over more frames than occluder_gaps allows is not one
    second.frames += 10
    assert "gap_occluder" not in facts(5)


def test_a_track_seen_on_fewer_than_min_velocity_frames_has_no_velocity():
    # a four-frame fragment's fitted velocity measures its boxes' jitter: below
    # min_velocity_frames (the pedestrians domain's 6) no velocity fact, so links through it
    # pay no velocity change
    info = SeqInfo("s", 640, 480, 20)
    frag = _track(1, 1, [[100, 200, 40, 100], [104, 190, 40, 100], [103, 206, 40, 100],
                         [109, 195, 40, 100]], [True] * 4)
    long_ = _track(2, 10, [[300 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    for k, with_frag in ((3, True), (6, False)):
        text = make_facts([frag, long_], info, FactConfig(min_velocity_frames=k)).text
        assert bool(re.search(r"velocity\(1,(start|end),", text)) == with_frag
        assert "velocity(2,start,125,0)." in text and "velocity(2,end,125,0)." in text  # 5 px a frame at 25 fps


def _pair_scene(a_x, b_x):
    """The walker of _scene (lost at 10 at x 145..185, back at 15 at x 170..210) and two people
    standing at a_x and b_x (60 wide, nearer: their boxes end lower)."""
    walker, _ = _scene(0)
    a = _track(2, 1, [[a_x, 195, 50, 110]] * 20, [True] * 20)
    b = _track(3, 1, [[b_x, 195, 50, 110]] * 20, [True] * 20)
    return [walker, a, b]


def test_a_gap_behind_one_person_then_another_names_the_pair_of_occluders():
    info = SeqInfo("s", 640, 480, 20)
    # 2 (120..170) meets the walker at 10 only, 3 (185..235) at 15 only; between, the walker's
    # box always meets one of them
    tracks = _pair_scene(120, 185)
    text = make_facts(tracks, info, FactConfig()).text
    [p] = re.findall(r"gap_occluder_pair\(1,10,2,3,(\d+)\)\.", text)
    assert 0 < int(p) <= 100
    assert "gap_occluder_pair(1,10,3,2," not in text  # 3 does not meet the walker at 10
    assert "box(2,10," in text and "box(3,15," in text  # what the preconditions compare
    assert "gap_occluder(" not in text  # neither hides it alone at both ends
    # computed only for encodings that read it: the pedestrian modules but occludes_in_turn
    mods = tuple(m for m in get_domain("pedestrians").modules if "occludes_in_turn" not in str(m))
    without = make_facts(tracks, info, FactConfig(), uses=signatures_used(mods)).text
    assert "gap_occluder_pair" not in without and "gap_occluder_pair" in make_facts(
        tracks, info, FactConfig(), uses=signatures_used(mods + (ENCODINGS / "events" / "occludes_in_turn.lp",))).text
    # the hidden one seen on its path in the gap (any track): it came out between the two
    seen = _track(4, 12, [[155, 200, 40, 100], [160, 200, 40, 100]], [True, True])
    assert "gap_occluder_pair" not in make_facts(tracks + [seen], info, FactConfig()).text
    # 3 at 200..250 meets the walker at 15, but 2 hides more of it at every frame between
    # (they tie at 14): 3 only stands by, and 2 alone is no occluder at 15
    assert "gap_occluder_pair" not in make_facts(_pair_scene(120, 200), info, FactConfig()).text
    # a stretch of the gap behind nobody: 2 at 100..150 and 3 at 200..250 meet its ends, but
    # at frame 11 it is at 150..190, clear of both
    far = _pair_scene(100, 200)
    assert "gap_occluder_pair" not in make_facts(far, info, FactConfig()).text


def test_two_people_who_hide_a_gap_together_are_named_in_one_order():
    info = SeqInfo("s", 640, 480, 20)
    # both meet the walker at both ends; 2 (140..190) overlaps its box at 10 more than 3
    # (160..210) does, so 2 is the one it went behind
    text = make_facts(_pair_scene(140, 160), info, FactConfig()).text
    assert re.search(r"gap_occluder_pair\(1,10,2,3,\d+\)\.", text)
    assert "gap_occluder_pair(1,10,3,2," not in text


# ------------------------------------------------------------------ cover by others


def test_an_occluder_the_tracker_swapped_with_the_hidden_walker_is_given_across_the_swap():
    # the walker (1 until 10, 4 from 15) passes behind a person standing at x=150, whom the
    # tracker follows as 2 (1..12) and 3 (13..20); but the tracker continued 1 by 3 and 2 by 4
    # (it swapped them): the occluder of the link 1 -> 4 is 2 up to the swap, then 3
    walker = _track(1, 1, [[80 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    after = _track(4, 15, [[150 + 5 * k, 200, 40, 100] for k in range(6)], [True] * 6)
    before_swap = _track(2, 1, [[150, 195, 50, 110]] * 12, [True] * 12)
    after_swap = _track(3, 13, [[150, 195, 50, 110]] * 8, [True] * 8)
    info = SeqInfo("s", 640, 480, 20)
    tracks = [walker, before_swap, after_swap, after]

    def facts(prior, **kw):
        return make_facts(tracks, info, FactConfig(**kw), prior=prior).text

    text = facts([(1, 3), (2, 4)])
    [cov] = re.findall(r"occluder_crossed\(1,4,2,3,2,3,(\d+)\)\.", text)
    assert int(cov) == 88  # at frame 14 the walker (x 145-185) is 35 of its 40 px behind 150-200
    assert "link_candidate(2,3)." in text  # the occluder's own link, which it needs
    assert "box(2,10," in text and "box(3,15," in text
    assert not re.search(r"occluder_candidate\(1,4,", text)  # both chains run into the walker
    # the tracker did not swap them: an ordinary occluder, nothing crossed
    plain = facts([(2, 3)])
    assert "occluder_crossed" not in plain and re.search(r"occluder_candidate\(1,4,2\)\.", plain)
    # computed only for encodings that read it (events/occludes_crossed)
    uses = signatures_used((ENCODINGS / "events" / "occludes.lp",))
    assert "occluder_crossed" not in make_facts(tracks, info, FactConfig(), prior=[(1, 3), (2, 4)],
                                                uses=uses).text
    # where the walker's last box is the occluder's own (IoU 0.58), it is a duplicate of it
    walker.boxes[:, 0] += 20
    assert "occluder_crossed" not in facts([(1, 3), (2, 4)])


def test_an_occluder_track_that_took_the_hidden_walkers_detection_for_a_frame_does_not_cover_it():
    # the walker (x 100 + 5 (f - 1), 40 wide) is missed at 11..14; a second walker beside it
    # overlaps 5 px of its width throughout, and at frame 12 its track took a detection on the
    # walker's path (its own detection missed): a lone jump, which shows the walker rather
    # than the neighbour over it
    walker, _ = _scene(150)
    boxes = [[135 + 5 * k, 195, 50, 110] for k in range(20)]
    boxes[11] = [100 + 5 * 11, 200, 40, 100]
    beside = _track(2, 1, boxes, [True] * 20)
    info = SeqInfo("s", 640, 480, 20)
    [p] = re.findall(r"gap_occluder\(1,10,2,(\d+)\)\.", make_facts([walker, beside], info, FactConfig()).text)
    assert int(p) == 12  # 5 of 40 px: its steady box, not the jump's 100
    from vxp.facts import _without_jumps
    path = np.array([[150, 195, 50, 110]] * 5, float)
    path[2] = [400, 195, 50, 110]
    assert np.allclose(_without_jumps(path, np.ones(5, bool)), [[150, 195, 50, 110]] * 5)
    # the detections around a jump two frames apart: the frame between (predicted) is the
    # line too, the rest stays
    path[3] = [0, 0, 1, 1]
    fixed = _without_jumps(path, np.array([True, True, True, False, True]))
    assert np.allclose(fixed[1:4], [[150, 195, 50, 110]] * 3) and np.allclose(fixed[4], path[4])
    # neighbours that disagree with each other (a fast walker) are left alone
    fast = np.array([[100 * k, 195, 50, 110] for k in range(5)], float)
    assert np.allclose(_without_jumps(fast, np.ones(5, bool)), fast)


def test_an_occluders_cover_is_measured_on_its_boxes_running_mean_not_their_jitter():
    # the walker (40 wide, at x 150..165 in its gap 11..14) goes behind a stander whose box
    # jitters 10 px left and right frame by frame about x 170: at frame 13 a jittered box
    # (x 160) covers it whole, the steady one (x 170) 88 % at most
    walker, _ = _scene(150)
    info = SeqInfo("s", 640, 480, 20)

    def cover(xs):
        stander = _track(2, 1, [[x, 195, 50, 110] for x in xs], [True] * 20)
        [p] = re.findall(r"gap_occluder\(1,10,2,(\d+)\)\.",
                         make_facts([walker, stander], info, FactConfig()).text)
        return int(p)

    jittery = [170 + (10 if k % 2 else -10) for k in range(20)]
    assert cover([170] * 20) == 88
    assert abs(cover(jittery) - 88) <= 8  # not 100
    from vxp.facts import _steady
    boxes = np.array([[x, 195, 50, 110] for x in jittery], float)
    assert np.allclose(_steady(boxes)[2:-2, 0], 170, atol=4)


def test_a_gap_longer_than_max_gap_is_linked_only_behind_an_occluder_throughout():
    # a walker (right, 2 px a frame) unseen for frames 11..69, then seen again
    def walker(tid, first, n):
        return _track(tid, first, [[100 + 2 * (first - 1 + k), 200, 40, 100] for k in range(n)],
                      [True] * n)
    before, after = walker(1, 1, 10), walker(3, 70, 10)
    info = SeqInfo("s", 640, 480, 80)
    behind = _track(2, 1, [[110, 190, 150, 120]] * 80, [True] * 80)  # a wide one in front
    far = _track(2, 1, [[500, 190, 60, 120]] * 80, [True] * 80)
    cfg = FactConfig(max_gap=45)
    long = FactConfig(max_gap=45, occluded_max_gap=90)
    assert "link_candidate(1,3)." not in make_facts([before, behind, after], info, cfg).text
    text = make_facts([before, behind, after], info, long).text
    assert "link_candidate(1,3)." in text and "occluder_candidate(1,3,2)." in text
    assert "link_candidate(1,3)." not in make_facts([before, far, after], info, long).text
    # an occluder that leaves the path for a stretch of the gap does not hide it throughout
    moves = _track(2, 1, [[110, 190, 150, 120]] * 30 + [[500, 190, 60, 120]] * 10
                   + [[110, 190, 150, 120]] * 40, [True] * 80)
    assert "link_candidate(1,3)." not in make_facts([before, moves, after], info, long).text
    assert FactConfig(max_gap=45, occluded_max_gap=90).longest_gap == 90
    assert FactConfig(max_gap=45, occluded_max_gap=30).longest_gap == 45


# ------------------------------------------------------------------ the camera's motion

def _walkers(pan: bool, seed: int = 0):
    """Eight people walking straight at their own speeds for 200 frames, boxes jittered
    by a pixel; with ``pan`` the camera sways (the image shifts by up to 60 px)."""
    rng = np.random.default_rng(seed)
    shift = 60 * np.sin(np.arange(200) / 15) if pan else np.zeros(200)
    out = []
    for k in range(8):
        vx = rng.uniform(-1.5, 1.5)
        rows = [[100 + 50 * k + vx * f + shift[f] + rng.normal(0, 1), 200 + rng.normal(0, 1), 40, 100]
                for f in range(200)]
        out.append(_track(k + 1, 1, rows, [True] * 200))
    return out


def test_a_camera_that_pans_is_found_and_followed_and_a_still_one_left_still():
    from types import SimpleNamespace

    from vxp.evidence import SequenceModel, _motion_models, estimate_motion, link_motion

    for pan in (True, False):
        tracks = _walkers(pan)
        dets = SimpleNamespace(box=np.concatenate([t.boxes for t in tracks]),
                               cls=np.ones(sum(len(t) for t in tracks), int))
        camera, motion = _motion_models(tracks, dets, [1], 1, 200)
        assert (camera.moved() > 1.0) == pan
        if not pan:
            continue
        still, still_motion = _motion_models(tracks[:0], dets, [1], 1, 200)
        # one walker unseen for 20 frames while the camera swings: the same person after the
        # gap is a far likelier continuation under the camera's motion than under none
        t = tracks[0]
        a = _track(1, 1, t.boxes[:90], [True] * 90)
        b = _track(2, 111, t.boxes[110:], [True] * 90)
        c = t.boxes[:, :2] + t.boxes[:, 2:] / 2
        va = (c[89] - c[80]) / 9
        follow = SequenceModel(640, 480, motion=motion, camera=camera)
        ignore = SequenceModel(640, 480, motion={1: estimate_motion(tracks, dets.box[:, 3])})
        assert motion[1].x[-1] < ignore.motion[1].x[-1] / 2  # the pan is no one's own motion
        other = _track(3, 111, tracks[1].boxes[110:], [True] * 90)  # the next walker
        # the right continuation is likelier, and told from the wrong one by more
        right, wrong = link_motion(a, b, va, follow), link_motion(a, other, va, follow)
        assert right < link_motion(a, b, va, ignore)
        assert wrong - right > link_motion(a, other, va, ignore) - link_motion(a, b, va, ignore) + 20
        assert still.moved() == 0


def test_each_end_keeps_its_likeliest_continuations_not_the_nearest():
    # track 1 walks right; track 2 starts just where it was headed but walks back, track 3
    # a little further on and walks on: the nearer by the gates is the less likely
    # continuation, and with one candidate per end the likelier one is kept
    a = _track(1, 1, [[100 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    b = _track(2, 13, [[160 - 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    c = _track(3, 13, [[180 + 5 * k, 200, 40, 100] for k in range(10)], [True] * 10)
    tl, info = [a, b, c], SeqInfo("s", 640, 480, 40)
    from vxp.facts import link_candidates, summarise

    near = link_candidates(summarise(tl, FactConfig()), FactConfig(), ranked=False)
    assert sorted(near, key=lambda x: x[2])[0][:2] == (0, 1)  # track 2 is the nearer
    text = make_facts(tl, info, FactConfig(max_links_per_track=1)).text
    assert "link_candidate(1,3)" in text and "link_candidate(1,2)" not in text
    # the tracker's own continuation stays a candidate whatever its rank
    text = make_facts(tl, info, FactConfig(max_links_per_track=1), prior=[(1, 2)]).text
    assert "link_candidate(1,2)" in text and "link_candidate(1,3)" in text
