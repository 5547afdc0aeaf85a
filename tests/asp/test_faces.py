"""Faces domain: belongs_to(Face,Person) as a part-whole belief."""

import pytest

from vxp.testing import Fixture, track_facts

SCENE = "frame_size(1280,720). video(1,100). frame_rate(25). sample_step(5).\n"


@pytest.fixture(scope="module")
def fx():
    return Fixture.domain("faces", tuned=False)


def person(tid, x, start=1, end=100):
    return track_facts(tid, start, end, (x, 200, x + 100, 500), (x, 200, x + 100, 500))


def face(tid, x, start=1, end=100, y=220):
    return track_facts(tid, start, end, (x, y, x + 40, y + 50), (x, y, x + 40, y + 50), cls="face")


def samples(pairs, start=5, end=100):
    out = []
    for a, b, boxes in pairs:
        out.append(f"co_visible({a},{b}).")
        for t in range(start, end + 1, 5):
            for trk, (x1, y1, x2, y2) in ((a, boxes[0]), (b, boxes[1])):
                out.append(f"sample({trk},{t}). box({trk},{t},{x1},{y1},{x2},{y2}).")
    return "\n".join(out) + "\n"


def test_face_inside_upper_part_belongs_to_the_person(fx):
    facts = SCENE + person(1, 300) + face(2, 330) + samples([(1, 2, ((300, 200, 400, 500), (330, 220, 370, 270)))])
    fx.assert_optimal(facts, contains=["belongs_to(2,1)"], excludes=["missing_person(2)", "noise(2)"])


def test_face_fitting_two_overlapping_persons_picks_the_consistent_one(fx):
    # persons 1 and 3 overlap; the face lies in the upper part of 1 at every sample, but leaves
    # person 3's box in the second half of the scene
    lines = [SCENE, person(1, 300), person(3, 340), face(2, 345)]
    lines.append(samples([(1, 2, ((300, 200, 400, 500), (345, 220, 385, 270)))]))
    lines.append("co_visible(2,3).\n")
    for t in range(5, 101, 5):
        lines.append(f"sample(3,{t}). box(3,{t},340,200,440,500). ")
    # the face moves left in the second half: still inside person 1, not inside person 3
    facts = "".join(lines)
    facts = facts.replace("box(2,55,345,220,385,270).", "box(2,55,305,220,345,270).")
    for t in range(55, 101, 5):
        facts = facts.replace(f"box(2,{t},345,220,385,270).", f"box(2,{t},305,220,345,270).")
    fx.assert_optimal(facts, contains=["belongs_to(2,1)"], excludes=["belongs_to(2,3)"])


def test_face_with_no_person_is_explained_otherwise(fx):
    facts = SCENE + face(2, 330)
    [m] = fx.assert_optimal(facts, count=1, excludes=["belongs_to(2,1)"])
    assert "missing_person(2)" in m or "noise(2)" in m, m


def test_face_links_two_person_fragments(fx):
    # person fragments 1 (frames 1-45) and 3 (frames 56-100) carry the same face track 2
    facts = SCENE + person(1, 300, 1, 45) + person(3, 300, 56, 100) + face(2, 330)
    facts += "link_candidate(1,3).\n"
    facts += samples([(1, 2, ((300, 200, 400, 500), (330, 220, 370, 270)))], 5, 45)
    facts += samples([(2, 3, ((330, 220, 370, 270), (300, 200, 400, 500)))], 60, 100)
    models = fx.assert_optimal(facts, contains=["belongs_to(2,1)", "belongs_to(2,3)", "same_object(1,3)"])
    assert all("missing_det(1,3,45,56)" in m for m in models)


def test_person_evidence_links_two_face_fragments(fx):
    # face fragments 2 (frames 1-45) and 3 (frames 56-100) whose motion makes their link a
    # little dearer than leaving them apart; carried by one person track 1 they are linked
    frags = (track_facts(2, 1, 45, (330, 220, 370, 270), (330, 220, 370, 270), cls="face", v_end=(0, 0))
             + track_facts(3, 56, 100, (330, 220, 370, 270), (330, 220, 370, 270), cls="face",
                           v_start=(420, 0)) + "link_candidate(2,3). link_motion(2,3,20).\n")
    fx.assert_optimal(SCENE + frags, excludes=["same_object(2,3)"])
    facts = SCENE + frags + person(1, 300)
    facts += samples([(1, 2, ((300, 200, 400, 500), (330, 220, 370, 270)))], 5, 45)
    facts += samples([(1, 3, ((300, 200, 400, 500), (330, 220, 370, 270)))], 60, 100)
    fx.assert_optimal(facts, contains=["belongs_to(2,1)", "belongs_to(3,1)", "same_object(2,3)"])


def test_of_two_faces_fitting_one_person_the_one_seen_there_longer_is_its_face(fx):
    # faces 2 (frames 1-100) and 4 (frames 40-60), both real by their evidence, sit in
    # person 1's head region; a person shows one face at a time, so one of them is another,
    # unseen person's: the one person 1 holds for less of the time
    facts = SCENE + person(1, 300) + face(2, 330) + face(4, 335, 40, 60)
    facts += "evidence(2,600). evidence(4,400).\n"
    facts += samples([(1, 2, ((300, 200, 400, 500), (330, 220, 370, 270)))])
    facts += samples([(1, 4, ((300, 200, 400, 500), (335, 220, 375, 270)))], 40, 60)
    for m in fx.assert_optimal(facts):
        assert "belongs_to(2,1)" in m and "belongs_to(4,1)" not in m, m


def test_of_two_persons_a_face_fits_it_goes_to_the_one_it_is_seen_in_longer(fx):
    # person 3 (frames 90-100: a short second track on person 1, as a detector firing twice
    # leaves) holds face 2 as well as person 1 does, but for 3 sampled frames against 20
    facts = SCENE + person(1, 300) + person(3, 305, 90, 100) + face(2, 330)
    facts += "evidence(1,600). evidence(2,600). evidence(3,600).\n"  # all real
    facts += samples([(1, 2, ((300, 200, 400, 500), (330, 220, 370, 270)))])
    facts += samples([(3, 2, ((305, 200, 405, 500), (330, 220, 370, 270)))], 90, 100)
    for m in fx.assert_optimal(facts):
        assert "belongs_to(2,1)" in m and "belongs_to(2,3)" not in m, m
