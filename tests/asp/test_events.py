"""Σ_events, beliefs and costs on fixture scenes: each asserts on the optimal model(s) of the
pedestrians domain's modules. The frame is 640x480, the video frames 1..100."""

import pytest

from vxp.testing import Fixture, complete, track_facts

SCENE = "frame_size(640,480). video(1,100). frame_rate(25).\n"


@pytest.fixture(scope="module")
def fx():
    return Fixture.domain("pedestrians", tuned=False)


def test_track_spanning_the_video_needs_no_explanation(fx):
    facts = SCENE + track_facts(1, 1, 100, (300, 200, 340, 300), (300, 200, 340, 300))
    [m] = fx.assert_optimal(facts, excludes=["noise(1)"], count=1)
    assert m == frozenset(), m


def test_isolated_short_low_confidence_track_is_noise(fx):
    facts = SCENE + track_facts(1, 40, 42, (300, 200, 340, 300), (302, 200, 342, 300), conf=100)
    fx.assert_optimal(facts, contains=["noise(1)"])


def test_long_confident_track_in_the_middle_is_not_noise(fx):
    facts = SCENE + track_facts(1, 10, 90, (300, 200, 340, 300), (302, 200, 342, 300), conf=900)
    fx.assert_optimal(facts, contains=["appears(1,10)", "vanishes(1,90)"], excludes=["noise(1)"])


def test_track_ending_on_the_border_exits(fx):
    facts = SCENE + track_facts(1, 1, 40, (300, 200, 340, 300), (610, 200, 650, 300), v_end=(200, 0))
    fx.assert_optimal(facts, contains=["exits(right,1,40)"], excludes=["noise(1)"])


def test_track_starting_on_the_border_enters(fx):
    facts = SCENE + track_facts(1, 30, 100, (-10, 200, 30, 300), (300, 200, 340, 300))
    fx.assert_optimal(facts, contains=["enters(left,1,30)"])


OCCLUSION = SCENE + (
    track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
    + track_facts(2, 50, 100, (350, 200, 390, 300), (600, 200, 620, 300), v_start=(125, 0))
    + track_facts(3, 1, 100, (330, 190, 380, 310), (330, 190, 380, 310), v_start=(0, 0), v_end=(0, 0))
    + "box(3,40,330,190,380,310). box(3,50,330,190,380,310).\n"
    + "link_candidate(1,2). occluder_candidate(1,2,3). occluder_at(3,50,3).\n")


def _cut_occluder(end3: int, start4: int, seen_in: int) -> str:
    """OCCLUSION with the occluder's tracker track cut into pieces 3 (1..end3) and 4
    (start4..100), the tracker's own continuation (tracker_link); the facts name the piece
    that shows the occluder at the hidden one's gap end, 50 (occluder_at/3)."""
    return SCENE + (
        track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
        + track_facts(2, 50, 100, (350, 200, 390, 300), (600, 200, 620, 300), v_start=(125, 0))
        + track_facts(3, 1, end3, (330, 190, 380, 310), (330, 190, 380, 310), v_start=(0, 0), v_end=(0, 0))
        + track_facts(4, start4, 100, (330, 190, 380, 310), (330, 190, 380, 310), v_start=(0, 0), v_end=(0, 0))
        + f"box(3,40,330,190,380,310). box({seen_in},50,330,190,380,310).\n"
        + "link_candidate(1,2). link_candidate(3,4). tracker_link(3,4). occluder_candidate(1,2,3).\n"
        + f"occluder_at(3,50,{seen_in}).\n")


def test_occluder_cut_where_it_meets_the_hidden_one_still_occludes(fx):
    # vxp cut the occluder's track at frame 45 (where the two met); the occluder is seen at 40
    # in piece 3 and at 50 in piece 4
    cut = _cut_occluder(45, 46, 4)
    fx.assert_optimal(cut, contains=["occludes(1,2,3,40,50)", "continues(3,4)"])
    # where the facts see no piece of the occluder at the gap's end, it hides nothing
    fx.assert_optimal(cut.replace("occluder_at(3,50,4).", ""), excludes=["occludes(1,2,3,40,50)"])
    # and an occluder whose later piece is noise occludes nobody
    fx.assert_optimal(cut + ":- not noise(4).\n", excludes=["occludes(1,2,3,40,50)"])


def test_occluder_unseen_at_the_gaps_end_stands_where_the_tracker_carried_it(fx):
    # the occluder's track is cut where the tracker only predicted it (48..52): at the hidden
    # one's gap end (50) piece 3, which ended at 47, stands for it (facts.occluder_gaps), at
    # the box the facts interpolated there
    cut = _cut_occluder(47, 53, 3)
    fx.assert_optimal(cut, contains=["occludes(1,2,3,40,50)"])
    fx.assert_optimal(cut.replace("occluder_at(3,50,3).", ""), excludes=["occludes(1,2,3,40,50)"])


def test_gap_while_overlapping_another_track_is_occlusion_not_missing_detection(fx):
    fx.assert_optimal(OCCLUSION, contains=["occludes(1,2,3,40,50)", "same_object(1,2)"],
                      excludes=["missing_det(1,2,40,50)"])


def test_occlusion_needs_overlap_with_the_occluder(fx):
    # the occluder box is far from both ends of the gap: occludes is impossible
    facts = OCCLUSION.replace("box(3,40,330,190,380,310). box(3,50,330,190,380,310).",
                              "box(3,40,10,10,40,60). box(3,50,10,10,40,60).")
    fx.assert_optimal(facts, contains=["missing_det(1,2,40,50)"], excludes=["occludes(1,2,3,40,50)"])


FRAGMENTS = SCENE + (
    track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
    + track_facts(2, 46, 100, (330, 200, 370, 300), (600, 200, 620, 300), v_start=(125, 0))
    + "link_candidate(1,2).\n")


def test_fragments_with_consistent_velocity_are_the_same_object(fx):
    fx.assert_optimal(FRAGMENTS, contains=["same_object(1,2)", "missing_det(1,2,40,46)"])


def test_fragments_that_do_not_move_on_together_are_not_linked(fx):
    # 2 starts far behind where 1 was headed, walking back: two people
    back = FRAGMENTS.replace("box(2,46,330,200,370,300)", "box(2,46,30,200,70,300)").replace(
        "velocity(2,start,125,0)", "velocity(2,start,-125,0)")
    fx.assert_optimal(back, contains=["vanishes(1,40)", "appears(2,46)"], excludes=["same_object(1,2)"])
    # a start velocity against the one 1 ended with makes the link far dearer
    def motion(facts):
        return next(int(l.rsplit(",", 1)[1][:-2]) for l in complete(facts).splitlines()
                    if l.startswith("link_motion(1,2,"))
    assert motion(FRAGMENTS.replace("velocity(2,start,125,0)", "velocity(2,start,-1500,0)")) > \
        motion(FRAGMENTS) + 50


def test_link_overlapping_in_time_is_never_chosen(fx):
    # track 2 starts before track 1 ends: a candidate given anyway must not be used
    facts = SCENE + (
        track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
        + track_facts(2, 35, 100, (290, 200, 330, 300), (600, 200, 620, 300), v_start=(125, 0))
        + "link_candidate(1,2).\n")
    for m in fx.optimal(facts):
        assert "same_object(1,2)" not in m and not any(a.startswith("missing_det") for a in m), m


def test_occlusion_gap_frames_are_cheaper_than_detector_misses(fx):
    # the same link: its cost is lower when explained by occlusion
    occ = fx.optimal(OCCLUSION)
    miss = Fixture(fx.modules, fx.constants).optimal(OCCLUSION.replace("occluder_candidate(1,2,3).", ""))
    assert occ and miss
    from vxp.abduction import solve
    c_occ = solve(fx.modules, complete(OCCLUSION), fx.constants).best.cost[0]
    c_miss = solve(fx.modules, complete(OCCLUSION.replace("occluder_candidate(1,2,3).", "")),
                   fx.constants).best.cost[0]
    assert c_occ < c_miss, (c_occ, c_miss)


def test_all_optimal_models_are_enumerated(fx):
    # a box in the top-left corner touches two borders: two equally good explanations
    facts = SCENE + track_facts(1, 1, 40, (300, 200, 340, 300), (-5, -5, 30, 60))
    models = fx.assert_optimal(facts, count=2)
    assert {a for m in models for a in m} >= {"exits(left,1,40)", "exits(top,1,40)"}


def test_eleven_track_scene_is_explained_as_built(fx):
    from pathlib import Path
    facts = (Path(__file__).parent / "fixtures/scene11.lp").read_text()
    models = fx.assert_optimal(facts, count=4, contains=[
        "occludes(1,2,4,80,96)", "missing_det(2,3,150,156)", "missing_det(5,6,89,100)",
        "missing_det(6,7,140,146)", "enters(right,5,20)", "noise(8)", "noise(9)",
        "same_object(1,2)", "same_object(2,3)", "same_object(5,6)", "same_object(6,7)"],
        excludes=["same_object(1,6)", "same_object(5,2)", "noise(4)"])
    # the four optimal models differ only in the corner borders of tracks 10 and 11
    assert {a for m in models for a in m if a.startswith(("enters(left,10", "enters(top,10",
            "exits(right,11", "exits(bottom,11"))} == {
        "enters(left,10,120)", "enters(top,10,120)", "exits(right,11,70)", "exits(bottom,11,70)"}


# Track 1 (frames 1..100) was not detected in frames 41..49 (the tracker bridged the gap);
# track 3 stands where track 1 was at both ends of the gap.
INNER = SCENE + (
    track_facts(1, 1, 100, (100, 200, 140, 300), (600, 200, 620, 300), n=91)
    + "inner_gap(1,40,50). box(1,40,300,200,340,300). box(1,50,350,200,390,300).\n"
    + track_facts(3, 1, 100, (330, 190, 380, 310), (330, 190, 380, 310))
    + "box(3,40,330,190,380,310). box(3,50,330,190,380,310). occluder_at(3,50,3).\n")


def test_gap_inside_a_track_is_explained_by_occlusion_when_the_occluder_covers_it():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    fx.assert_optimal(INNER + "gap_occluder(1,40,3,80).\n", contains=["occludes(1,1,3,40,50)"],
                      excludes=["missing_det(1,1,40,50)", "same_object(1,1)"], count=1)


def test_gap_inside_a_track_is_a_missed_detection_when_the_occluder_covers_too_little():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    fx.assert_optimal(INNER + "gap_occluder(1,40,3,30).\n", contains=["missing_det(1,1,40,50)"],
                      excludes=["occludes(1,1,3,40,50)"], count=1)
    fx.assert_optimal(INNER, contains=["missing_det(1,1,40,50)"], count=1)


def _inner(t2: int) -> str:
    """INNER with its gap from frame 40 to t2, the occluder covering 80 % of it."""
    return (INNER.replace("inner_gap(1,40,50)", f"inner_gap(1,40,{t2})")
            .replace("box(1,50,", f"box(1,{t2},").replace("box(3,50,", f"box(3,{t2},")
            .replace("occluder_at(3,50,3)", f"occluder_at(3,{t2},3)")) + "gap_occluder(1,40,3,80).\n"


def test_the_gap_rates_make_one_unseen_frame_a_miss_and_several_an_occlusion(fx):
    # misses with nobody in front are rare but short, occlusions beside others frequent and
    # long (vxp.evidence.Rates, the defaults here): one unseen frame beside an occluder is a
    # miss, which claims nothing about the other object; from three frames on it is hidden
    fx.assert_optimal(_inner(42), contains=["missing_det(1,1,40,42)"],
                      excludes=["occludes(1,1,3,40,42)"], count=1)
    fx.assert_optimal(_inner(44), contains=["occludes(1,1,3,40,44)"], excludes=["missing_det(1,1,40,44)"])
    fx.assert_optimal(_inner(50), contains=["occludes(1,1,3,40,50)"], excludes=["missing_det(1,1,40,50)"])
    # where the sequence's own occlusions are rarer than its misses, the gap is a miss
    rare = "gap_rate(person,detector,30,1). gap_rate(person,occlusion,90,0).\n"
    fx.assert_optimal(_inner(50) + rare, contains=["missing_det(1,1,40,50)"])


def test_gap_inside_a_track_costs_never_tip_noise(fx):
    # a short, unsure track is noise with or without a gap the tracker bridged inside it: the
    # gap's cause is ranked below every other cost (tie_break/1)
    facts = SCENE + track_facts(1, 40, 46, (300, 200, 340, 300), (302, 200, 342, 300), n=5, conf=300)
    gap = "inner_gap(1,41,44). box(1,41,300,200,340,300). box(1,44,301,200,341,300).\n"
    fx.assert_optimal(facts + gap, contains=["noise(1)"], excludes=["missing_det(1,1,41,44)"])
    long = SCENE + track_facts(1, 10, 90, (300, 200, 340, 300), (302, 200, 342, 300), n=78, conf=900)
    fx.assert_optimal(long + gap.replace("41", "50").replace("44", "54"),
                      contains=["missing_det(1,1,50,54)", "appears(1,10)"], excludes=["noise(1)"])


def test_link_occlusion_needs_the_occluder_to_cover_enough_when_asked():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    fx.assert_optimal(OCCLUSION + "occluder_cover(1,2,3,90).\n", contains=["occludes(1,2,3,40,50)"])
    fx.assert_optimal(OCCLUSION + "occluder_cover(1,2,3,20).\n", contains=["missing_det(1,2,40,50)"],
                      excludes=["occludes(1,2,3,40,50)"])


# Track 2 is made of leftover detections (track_unsure/1); as confident detections it would be kept.
UNSURE = track_facts(2, 43, 70, (310, 200, 350, 300), (440, 200, 480, 300), conf=800,
                     v_start=(125, 0), v_end=(125, 0)) + "track_unsure(2).\n"


def test_unsure_track_alone_is_noise(fx):
    fx.assert_optimal(SCENE + UNSURE, contains=["noise(2)"])
    # the same track from confident detections is kept
    fx.assert_optimal(SCENE + UNSURE.replace("track_unsure(2).", ""), excludes=["noise(2)"])


def test_unsure_track_continuing_a_confident_one_is_noise_not_its_continuation(fx):
    # beliefs/leftovers: a leftover tracklet is noise, never a confident track's continuation,
    # however well it fits
    facts = (SCENE + track_facts(1, 1, 40, (100, 200, 140, 300), (295, 200, 335, 300), v_end=(125, 0))
             + UNSURE + "link_candidate(1,2).\n")
    fx.assert_optimal(facts, contains=["noise(2)", "vanishes(1,40)"], excludes=["same_object(1,2)"])


def test_leftover_tracklet_is_never_an_object_of_its_own(fx):
    long = SCENE + track_facts(2, 5, 95, (10, 200, 50, 300), (600, 200, 640, 300), n=91, conf=900,
                               v_start=(125, 0), v_end=(125, 0)) + "track_unsure(2).\n"
    fx.assert_optimal(long, contains=["noise(2)"])
    fx.assert_optimal(long.replace("track_unsure(2).", ""), excludes=["noise(2)"])


# ----------------------------------------------- the evidence of a track's detections (costs/evidence)

def test_a_track_is_noise_exactly_when_its_evidence_is_below_the_causes_of_its_ends():
    # a mid-video track must appear and vanish: with the default hazards that costs 11.6 nats
    track = SCENE + track_facts(1, 10, 60, (300, 200, 340, 300), (302, 200, 342, 300))
    fx = Fixture.domain("pedestrians", tuned=False)
    fx.assert_optimal(track + "evidence(1,100).\n", contains=["noise(1)"])
    fx.assert_optimal(track + "evidence(1,130).\n", contains=["appears(1,10)", "vanishes(1,60)"],
                      excludes=["noise(1)"])
    # evidence against it: keeping it costs that too
    fx.assert_optimal(SCENE + track_facts(1, 1, 100, (300, 200, 340, 300), (302, 200, 342, 300))
                      + "evidence(1,-10).\n", contains=["noise(1)"])


# ------------------------------------------------- tracks cut where they meet (beliefs/continues)

# Two people cross at frame 50; the tracker swapped them there: its track 1 (moving right)
# continues as 2 (moving left), and 3 (moving left) as 4 (moving right).
CROSSING = SCENE + (
    track_facts(1, 10, 49, (100, 200, 140, 300), (290, 200, 330, 300), v_end=(125, 0))
    + track_facts(2, 50, 90, (300, 200, 340, 300), (100, 200, 140, 300), v_start=(-125, 0))
    + track_facts(3, 10, 49, (500, 200, 540, 300), (310, 200, 350, 300), v_end=(-125, 0))
    + track_facts(4, 50, 90, (295, 200, 335, 300), (500, 200, 540, 300), v_start=(125, 0))
    + "tracker_link(1,2). tracker_link(3,4).\n"
    + "link_candidate(1,2). link_candidate(3,4). link_candidate(1,4). link_candidate(3,2).\n")


def test_constant_velocity_undoes_a_swap_where_tracks_met(fx):
    fx.assert_optimal(CROSSING, contains=["continues(1,4)", "continues(3,2)", "same_object(1,4)",
                                          "identity_switch(1,2,4)", "identity_switch(3,4,2)"],
                      excludes=["same_object(1,2)", "missing_det(1,4,49,50)"])


def test_without_motion_evidence_the_tracker_link_stands(fx):
    facts = CROSSING.replace("velocity(1,end,125,0).", "").replace("velocity(3,end,-125,0).", "")
    fx.assert_optimal(facts, contains=["continues(1,2)", "continues(3,4)"],
                      excludes=["identity_switch(1,2,4)"])


def test_an_undone_identity_switch_reads_as_one_in_the_narrative(fx):
    import clingo

    from vxp.explanation import Explanation

    [m] = fx.optimal(CROSSING)
    e = Explanation.from_model([clingo.parse_term(a) for a in m], [], objects=[], optimal_models=1,
                               proven_optimal=True, models_capped=False, cost=[0], timing={},
                               tracks=[{"id": 1, "end": 49}, {"id": 3, "end": 49}])
    assert {"type": "identity_switch", "trk1": 1, "trk2": 2, "trk3": 4} in e.beliefs
    assert any("the tracker continued track 1 by track 2" in s and "track 4" in s
               for s in e.narrative())


# --------------------------------------------- leftover detections in a gap (beliefs/seen_in_gap)

# 1 walks right and is lost at 40, 2 takes over at 60; 3 is a short leftover tracklet (weak
# detections) on their path at 48..50
GAP_SIGHTING = SCENE + (
    track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
    + track_facts(2, 60, 100, (400, 200, 440, 300), (600, 200, 620, 300), v_start=(125, 0))
    + track_facts(3, 48, 50, (340, 200, 380, 300), (350, 200, 390, 300), conf=100)
    + "track_unsure(3). link_candidate(1,2). gap_detection(1,2,3).\n")


def test_leftover_tracklet_in_a_linked_gap_is_the_hidden_object_not_noise():
    fx = Fixture.domain("pedestrians", tuned=False)
    assert {"leftovers.lp", "seen_in_gap.lp"} <= {m.name for m in fx.modules}
    facts = GAP_SIGHTING
    fx.assert_optimal(facts, contains=["same_object(1,2)", "seen_in_gap(3,1,2)"],
                      excludes=["noise(3)"])
    # without the gap's evidence the leftover is a false detection
    fx.assert_optimal(facts.replace("gap_detection(1,2,3).", ""), contains=["noise(3)"])
    # lying on the path makes the leftover's weak detections at most free, never a reward
    fits = [l for l in complete(facts).splitlines() if l.startswith("sighting_fit(1,2,3,")]
    evidence = [l for l in complete(facts).splitlines() if l.startswith("evidence(3,")]
    assert fits and 0 < int(fits[0].rsplit(",", 1)[1][:-2]) <= -int(evidence[0].split(",")[1][:-2])


def test_a_sighting_reads_as_one_in_the_narrative():
    import clingo

    from vxp.explanation import Explanation

    e = Explanation.from_model([clingo.parse_term("seen_in_gap(3,1,2)"),
                                clingo.parse_term("same_object(1,2)")], [],
                               objects=[{"id": 1, "tracks": [1, 3, 2], "start": 1, "end": 100}],
                               optimal_models=1, proven_optimal=True, models_capped=False, cost=[0],
                               timing={}, tracks=[{"id": 3, "start": 48, "end": 50}])
    assert any("track 3 (weak detections) shows object 1" in s for s in e.narrative())


def test_leaving_heading_in_is_no_exit(fx):
    # 1 ends at the right border moving left (into the image); 2, from 45 at the border, goes
    # on its way: 1 did not leave, it was missed until 2 took over (exits are hazards of
    # tracks heading out: vxp.evidence.cell)
    inward = SCENE + (
        track_facts(1, 1, 40, (300, 200, 340, 300), (620, 200, 660, 300), v_end=(-200, 0))
        + track_facts(2, 45, 100, (590, 200, 630, 300), (300, 200, 340, 300), v_start=(-200, 0))
        + "link_candidate(1,2).\n")
    fx.assert_optimal(inward, contains=["same_object(1,2)"], excludes=["exits(right,1,40)"])
    # moving out, it did leave, and 2 entered
    out = inward.replace("velocity(1,end,-200,0)", "velocity(1,end,200,0)").replace(
        "velocity(2,start,-200,0)", "velocity(2,start,-200,0)")
    costs = {l for l in complete(out).splitlines() if l.startswith("end_prior(1,exits")}
    assert costs and all(int(c.rsplit(",", 1)[1][:-2]) < 40 for c in costs), costs


def test_two_tracks_never_hide_each_other_at_once():
    # track 1's gap 40..50 may be hidden by 3, and 3's gap 42..48 by 1: both lost where they
    # cross. With events/occludes_depth (the movies domain's) one of them was missed instead.
    both = (INNER + "gap_occluder(1,40,3,80).\n").replace("track_len(3,100).", "track_len(3,93).") + (
        "inner_gap(3,42,48). box(3,42,330,190,380,310). box(3,48,330,190,380,310). "
        "box(1,42,310,200,350,300). box(1,48,340,200,380,300). gap_occluder(3,42,1,60). "
        "occluder_at(1,48,1).\n")
    # (without events/occludes_ground, which would rule out 1 hiding 3 by 3's lower foot)
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50).without("events/occludes_ground")
    fx.assert_optimal(both, contains=["occludes(1,1,3,40,50)", "occludes(3,3,1,42,48)"])
    depth = fx.with_modules("events/occludes_depth")
    for m in depth.assert_optimal(both, contains=["occludes(1,1,3,40,50)"]):
        assert "occludes(3,3,1,42,48)" not in m and "missing_det(3,3,42,48)" in m, sorted(m)
    assert "occludes_depth.lp" in {m.name for m in Fixture.domain("movies").modules}


def test_an_occluder_stands_in_front_on_the_ground_plane():
    # with events/occludes_ground (the domain's), track 3 hides 1's gap only while its box
    # reaches lower in the image (nearer the camera); raised 30 px above 1's foot it stands
    # behind, and the gap is a missed detection
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    facts = INNER + "gap_occluder(1,40,3,80).\n"
    fx.assert_optimal(facts, contains=["occludes(1,1,3,40,50)"], count=1)
    behind = facts.replace("330,190,380,310", "330,150,380,270")
    fx.assert_optimal(behind, contains=["missing_det(1,1,40,50)"], excludes=["occludes(1,1,3,40,50)"],
                      count=1)
    fx.without("events/occludes_ground").assert_optimal(behind, contains=["occludes(1,1,3,40,50)"])
    # a foot a few pixels higher (ground_margin: 5 % of the hidden height) still counts as level
    level = facts.replace("330,190,380,310", "330,187,380,297")
    fx.assert_optimal(level, contains=["occludes(1,1,3,40,50)"], count=1)
    for d in ("pedestrians", "movies"):
        assert "occludes_ground.lp" in {m.name for m in Fixture.domain(d).modules}


def test_a_short_fragment_on_the_path_is_linked_not_dropped():
    # 1 walks right at 125 px/s, 2 is a four-frame fragment of it, 3 goes on: the chain runs
    # through it, each link cheap
    x = lambda t: 100 + 5 * (t - 1)
    box = lambda t: (x(t), 300, x(t) + 80, 500)
    facts = ("frame_size(1280,720). video(1,200). frame_rate(25).\n"
             + track_facts(1, 1, 40, box(1), box(40), v_start=(125, 0), v_end=(125, 0))
             + track_facts(2, 44, 47, box(44), box(47), conf=700)
             + track_facts(3, 51, 200, box(51), box(200), v_start=(125, 0), v_end=(125, 0))
             + "link_candidate(1,2). link_candidate(2,3). link_candidate(1,3).\n")
    Fixture.domain("pedestrians", tuned=False).assert_optimal(
        facts, contains=["missing_det(1,2,40,44)", "missing_det(2,3,47,51)"], excludes=["noise(2)"])


# Occlusion in turn (events/occludes_in_turn): 1 walks right and is lost at 40 beside person
# 3; it comes out at 50 beside person 4, where 3 no longer reaches; both stand nearer the
# camera (their boxes end lower) and together cover the gap (occluder_pair/5, from the facts).
IN_TURN = SCENE + (
    track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
    + track_facts(2, 50, 100, (350, 200, 390, 300), (600, 200, 640, 300), v_start=(125, 0))
    + track_facts(3, 1, 100, (290, 190, 345, 310), (290, 190, 345, 310), v_start=(0, 0), v_end=(0, 0))
    + track_facts(4, 1, 100, (345, 190, 400, 310), (345, 190, 400, 310), v_start=(0, 0), v_end=(0, 0))
    + "box(3,40,290,190,345,310). box(4,50,345,190,400,310).\n"
    + "link_candidate(1,2). occluder_pair(1,2,3,4,70).\n")


def test_an_object_hidden_by_one_person_then_another_is_occluded_in_turn():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    fx.assert_optimal(IN_TURN, contains=["occluded_in_turn(1,2,3,4,40,50)", "occludes(1,2,3,40,50)",
                                         "same_object(1,2)"], excludes=["missing_det(1,2,40,50)"])
    # without the module no single occluder meets both ends: the detector missed it
    fx.without("events/occludes_in_turn").assert_optimal(
        IN_TURN, contains=["missing_det(1,2,40,50)"], excludes=["occludes(1,2,3,40,50)"])
    # the two must cover enough of it together
    fx.assert_optimal(IN_TURN.replace("occluder_pair(1,2,3,4,70)", "occluder_pair(1,2,3,4,30)"),
                      contains=["missing_det(1,2,40,50)"], excludes=["occluded_in_turn(1,2,3,4,40,50)"])
    # and both be real people
    fx.assert_optimal(IN_TURN + ":- not noise(4).\n", excludes=["occluded_in_turn(1,2,3,4,40,50)"])


def test_an_occlusion_in_turn_reads_as_one_in_the_narrative():
    import clingo

    from vxp.explanation import Explanation

    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    [m] = fx.optimal(IN_TURN)
    e = Explanation.from_model([clingo.parse_term(a) for a in m], [], objects=[], optimal_models=1,
                               proven_optimal=True, models_capped=False, cost=[0], timing={},
                               tracks=[{"id": k, "end": 100} for k in (1, 2, 3, 4)])
    assert {"type": "occluded_in_turn", "trk1": 1, "trk2": 2, "trk3": 3, "trk4": 4, "t1": 40,
            "t2": 50} in e.events
    told = e.narrative()
    assert any("is occluded by" in s and "from frame 40 to 50" in s for s in told), told
    assert any("comes out from behind" in s and "track 4" in s and "went behind" in s for s in told), told


def test_an_occlusion_in_turn_is_checked_on_the_ground_plane_as_any_other():
    # person 4 stands behind (its box ends 40 px higher than the hidden one's): no occluder
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    behind = IN_TURN.replace("box(4,50,345,190,400,310)", "box(4,50,345,150,400,260)")
    fx.assert_optimal(behind, contains=["missing_det(1,2,40,50)"],
                      excludes=["occluded_in_turn(1,2,3,4,40,50)"])


def test_one_occluder_that_explains_the_gap_is_preferred_to_two():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    # 3 also meets the hidden box at 50 (seen there, covering enough): it alone hid it
    one = IN_TURN + ("box(3,50,290,190,355,310). occluder_candidate(1,2,3). occluder_at(3,50,3). "
                     "occluder_cover(1,2,3,80).\n")
    fx.assert_optimal(one, contains=["occludes(1,2,3,40,50)"], excludes=["occluded_in_turn(1,2,3,4,40,50)"],
                      count=1)


def test_a_gap_inside_a_track_can_be_occluded_in_turn():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    inner = SCENE + (
        track_facts(1, 1, 100, (100, 200, 140, 300), (600, 200, 640, 300), v_start=(125, 0), v_end=(125, 0))
        + "inner_gap(1,40,50). box(1,40,300,200,340,300). box(1,50,350,200,390,300).\n"
        + track_facts(3, 1, 100, (290, 190, 345, 310), (290, 190, 345, 310))
        + track_facts(4, 1, 100, (345, 190, 400, 310), (345, 190, 400, 310))
        + "box(3,40,290,190,345,310). box(4,50,345,190,400,310).\n")
    fx.assert_optimal(inner + "gap_occluder_pair(1,40,3,4,70).\n",
                      contains=["occluded_in_turn(1,1,3,4,40,50)", "occludes(1,1,3,40,50)"],
                      excludes=["missing_det(1,1,40,50)"], count=1)
    fx.assert_optimal(inner, contains=["missing_det(1,1,40,50)"], count=1)


# An occluder the tracker swapped with the hidden walker (events/occludes_crossed): 1 walks
# right and is lost at 40 beside person 2, who stands; the tracker continued 1 by 3 and 2 by
# 4, so its chains cross, and the facts give the occluder of 1 -> 4 as 2, then 3
# (occluder_crossed/7).
CROSSED = SCENE + (
    track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), v_end=(125, 0))
    + track_facts(4, 50, 100, (350, 200, 390, 300), (600, 200, 640, 300), v_start=(125, 0))
    + track_facts(2, 1, 45, (330, 190, 380, 310), (330, 190, 380, 310), v_start=(0, 0), v_end=(0, 0))
    + track_facts(3, 46, 100, (330, 190, 380, 310), (330, 190, 380, 310), v_start=(0, 0), v_end=(0, 0))
    + "box(2,40,330,190,380,310). box(3,50,330,190,380,310).\n"
    + "tracker_link(1,3). tracker_link(2,4). link_candidate(1,3). link_candidate(2,4).\n"
    + "link_candidate(1,4). link_candidate(2,3). occluder_crossed(1,4,2,3,2,3,100).\n")


def test_an_occluder_the_tracker_swapped_with_the_hidden_walker_hides_it():
    fx = Fixture.domain("pedestrians", tuned=False, occlusion_cover=50)
    fx.assert_optimal(CROSSED, contains=["occludes(1,4,2,40,50)", "occluded_crossed(1,4,2,3,40,50)",
                                         "same_object(1,4)", "same_object(2,3)", "identity_switch(1,3,4)"],
                      excludes=["missing_det(1,4,40,50)"])
    # without the module the gap has no occluder: the detector missed it
    fx.without("events/occludes_crossed").assert_optimal(
        CROSSED, contains=["missing_det(1,4,40,50)", "same_object(1,4)"], excludes=["occludes(1,4,2,40,50)"])
    # the occluder must be one object across the swap ...
    apart = ":- same_object(2,3). :- same_object(1,3). :- same_object(2,4).\n"
    fx.assert_optimal(CROSSED + apart, contains=["missing_det(1,4,40,50)"], excludes=["occludes(1,4,2,40,50)"])
    # ... cover enough of the hidden box, and be real at both ends
    fx.assert_optimal(CROSSED.replace("3,100)", "3,30)"), excludes=["occludes(1,4,2,40,50)"])
    fx.assert_optimal(CROSSED + ":- not noise(3).\n", excludes=["occludes(1,4,2,40,50)"])
