"""Movies domain: complex events over objects (passing_behind, moving_together)."""

import pytest

from vxp.testing import Fixture, track_facts

SCENE = "frame_size(1280,720). video(1,200). frame_rate(25).\n"


@pytest.fixture(scope="module")
def fx():
    return Fixture.domain("movies", tuned=False)


def behind(end_x1, start_x1):
    # track 1 walks right, hides behind standing track 3 at x 600..700, track 2 reappears
    return SCENE + (
        track_facts(1, 1, 80, (100, 300, 180, 500), (end_x1, 300, end_x1 + 80, 500), v_end=(150, 0))
        + track_facts(2, 100, 200, (start_x1, 300, start_x1 + 80, 500), (900, 300, 980, 500),
                      v_start=(150, 0))
        + track_facts(3, 1, 200, (600, 280, 700, 520), (600, 280, 700, 520), v_start=(0, 0), v_end=(0, 0))
        + "box(3,80,600,280,700,520). box(3,100,600,280,700,520).\n"
        + "link_candidate(1,2). occluder_candidate(1,2,3). occluder_at(3,100,3).\n")


def test_passing_behind_when_sides_change(fx):
    fx.assert_optimal(behind(560, 660), contains=["occludes(1,2,3,80,100)", "passing_behind(1,3,80,100)"])


def test_no_passing_behind_when_the_object_comes_back_on_the_same_side(fx):
    facts = behind(560, 570).replace("velocity(2,start,150,0)", "velocity(2,start,0,0)")
    fx.assert_optimal(facts, contains=["occludes(1,2,3,80,100)"], excludes=["passing_behind(1,3,80,100)"])


def test_passing_behind_an_occluder_the_tracker_cut_in_two(fx):
    # the standing occluder is tracks 3 (1-90) and 4 (91-200), which the tracker ran on
    # without a gap (vxp cut its track where the two people met): the sides are judged
    # against piece 4 at frame 100, where the facts see it (occluder_at/3)
    facts = behind(560, 660).replace(
        "track_end(3,200).", "track_end(3,90).").replace("box(3,200,", "box(3,90,").replace(
        "box(3,100,600,280,700,520).", "").replace("occluder_at(3,100,3).", "occluder_at(3,100,4).") + (
        track_facts(4, 91, 200, (600, 280, 700, 520), (600, 280, 700, 520), v_start=(0, 0), v_end=(0, 0))
        + "box(4,100,600,280,700,520). tracker_link(3,4). link_candidate(3,4).\n")
    fx.assert_optimal(facts, contains=["occludes(1,2,3,80,100)", "passing_behind(1,3,80,100)"])


def test_sides_judged_where_the_two_are_apart_within_a_second(fx):
    # track 2 is seen again at frame 100 while still half behind the occluder (its centre
    # left of the occluder's: no change of sides at the gap's ends); a sampled frame later
    # (105, within a second at 25 fps) it is beside it on the right, where track 1 was beside
    # it on the left at 75: it passed behind
    before = "sample(1,75). sample(3,75). box(1,75,500,300,580,500). box(3,75,600,280,700,520).\n"
    facts = behind(560, 600) + before + ("sample(2,105). sample(3,105). box(2,105,720,300,800,500). "
                                         "box(3,105,600,280,700,520).\n")
    fx.assert_optimal(facts, contains=["passing_behind(1,3,80,100)"])
    # without that frame the gap's ends decide, and they show no change
    fx.assert_optimal(behind(560, 600), excludes=["passing_behind(1,3,80,100)"])
    # beside it only two seconds later: too late to say it is the same passing
    late = behind(560, 600) + before + ("sample(2,150). sample(3,150). box(2,150,720,300,800,500). "
                               "box(3,150,600,280,700,520).\n")
    fx.assert_optimal(late, excludes=["passing_behind(1,3,80,100)"])


def together(dx_b, vb, dy_b=0):
    lines = [SCENE, "sample_step(5). co_visible(1,2).\n",
             track_facts(1, 1, 200, (100, 300, 180, 500), (100 + 199 * 4, 300, 180 + 199 * 4, 500)),
             track_facts(2, 1, 200, (100 + dx_b, 300 + dy_b, 180 + dx_b, 500 + dy_b),
                         (100 + dx_b + 199 * vb, 300 + dy_b, 180 + dx_b + 199 * vb, 500 + dy_b))]
    for t in range(5, 201, 5):
        xa, xb = 100 + (t - 1) * 4, 100 + dx_b + (t - 1) * vb
        lines.append(f"sample(1,{t}). box(1,{t},{xa},300,{xa + 80},500). "
                     f"sample(2,{t}). box(2,{t},{xb},{300 + dy_b},{xb + 80},{500 + dy_b}). "
                     f"sample_velocity(1,{t},{4 * 25},0). sample_velocity(2,{t},{vb * 25},0).\n")
    return "".join(lines)


def test_two_people_walking_side_by_side_move_together(fx):
    [m] = fx.assert_optimal(together(90, 4), count=1)
    got = [a for a in m if a.startswith("moving_together(1,2,")]
    assert got == ["moving_together(1,2,5,200)"], sorted(m)


def test_strangers_at_one_speed_but_at_different_depths_do_not(fx):
    # beside each other in the image and as fast, but one's feet a quarter of a height and
    # more lower: nearer the camera, not at the other's side
    [m] = fx.assert_optimal(together(90, 4, dy_b=40), count=1)
    assert any(a.startswith("moving_together(1,2,") for a in m), sorted(m)  # 40 px: one depth
    for m in fx.optimal(together(90, 4, dy_b=80)):
        assert not any(a.startswith("moving_together") for a in m), m


def test_people_walking_in_opposite_directions_do_not(fx):
    fx.assert_optimal(together(700, -4), excludes=[a for a in ["moving_together(1,2,5,200)"]])
    for m in fx.optimal(together(700, -4)):
        assert not any(a.startswith("moving_together") for a in m), m


def test_strangers_at_one_speed_and_depth_more_than_a_height_apart_do_not():
    # side by side means within a box height (L1 between centres), however far `near`
    # reaches for passing_behind: 180 px of a 200 px height is together, 250 px is two
    # strangers who happen to walk as fast
    fx = Fixture.domain("movies", tuned=False, near_factor=150)
    [m] = fx.assert_optimal(together(180, 4), count=1)
    assert any(a.startswith("moving_together(1,2,") for a in m), sorted(m)
    for m in fx.optimal(together(250, 4)):
        assert not any(a.startswith("moving_together") for a in m), m


def test_two_boxes_on_one_person_are_no_pair(fx):
    # a detector firing twice on one walker: a second box 30 px beside the first (of an 80 px
    # width) moves as it does, but the two are one person, not two side by side
    [m] = fx.assert_optimal(together(30, 4), count=1)
    assert not any(a.startswith("moving_together") for a in m), sorted(m)
    [m] = fx.assert_optimal(together(60, 4), count=1)
    assert any(a.startswith("moving_together(1,2,") for a in m), sorted(m)


def stop_and_go(stop=(60, 140)):
    """Two people side by side who walk, stand still together from frame stop[0] to stop[1],
    and walk on."""

    def x(t):
        return 100 + 4 * (min(t, stop[0]) - 1) + 4 * max(t - stop[1], 0)

    def v(t):
        return 0 if stop[0] < t <= stop[1] else 100

    lines = [SCENE, "sample_step(5). co_visible(1,2).\n",
             track_facts(1, 1, 200, (x(1), 300, x(1) + 80, 500), (x(200), 300, x(200) + 80, 500)),
             track_facts(2, 1, 200, (x(1) + 90, 300, x(1) + 170, 500), (x(200) + 90, 300, x(200) + 170, 500))]
    for t in range(5, 201, 5):
        lines.append(f"sample(1,{t}). box(1,{t},{x(t)},300,{x(t) + 80},500). "
                     f"sample(2,{t}). box(2,{t},{x(t) + 90},300,{x(t) + 170},500). "
                     f"sample_velocity(1,{t},{v(t)},0). sample_velocity(2,{t},{v(t)},0).\n")
    return "".join(lines)


def test_a_pair_that_stops_together_stays_one_pair(fx):
    # standing still for over three seconds (more than together_bridge samples), side by
    # side throughout: one interval, not two
    [m] = fx.assert_optimal(stop_and_go(), count=1)
    got = [a for a in m if a.startswith("moving_together(1,2,")]
    assert got == ["moving_together(1,2,5,200)"], sorted(m)


def test_a_pair_is_together_only_for_long_enough():
    # the two walk side by side for under two seconds (frames 5-50 at 25 frames a second), then
    # the second leaves the scene: together if a second will do, not if three are needed
    lines = [SCENE, "sample_step(5). co_visible(1,2).\n",
             track_facts(1, 1, 200, (100, 300, 180, 500), (100 + 199 * 4, 300, 180 + 199 * 4, 500)),
             track_facts(2, 1, 50, (190, 300, 270, 500), (190 + 49 * 4, 300, 270 + 49 * 4, 500))]
    for t in range(5, 201, 5):
        xa, xb = 100 + (t - 1) * 4, 190 + (t - 1) * 4
        lines.append(f"sample(1,{t}). box(1,{t},{xa},300,{xa + 80},500). sample_velocity(1,{t},100,0).\n")
        if t <= 50:
            lines.append(f"sample(2,{t}). box(2,{t},{xb},300,{xb + 80},500). sample_velocity(2,{t},100,0).\n")
    facts = "".join(lines)
    [m] = Fixture.domain("movies", tuned=False, together_min_seconds=1).assert_optimal(facts, count=1)
    assert [a for a in m if a.startswith("moving_together(")] == ["moving_together(1,2,5,50)"], sorted(m)
    [m] = Fixture.domain("movies", tuned=False, together_min_seconds=3).assert_optimal(facts, count=1)
    assert not any(a.startswith("moving_together(") for a in m), sorted(m)
