"""The plugin interface: a new event is one .lp file (fixtures/leaves_through_door.lp, the
worked example of encodings/README.md), no Python change."""

from pathlib import Path

from vxp.testing import Fixture, track_facts

HERE = Path(__file__).parent
SCENE = "frame_size(640,480). video(1,100). frame_rate(25).\n"
TRACK = track_facts(1, 1, 40, (100, 200, 140, 300), (300, 200, 340, 300), conf=900)


def test_new_event_module_explains_the_end_of_a_track():
    fx = Fixture.domain("pedestrians", tuned=False).with_modules(HERE / "fixtures/leaves_through_door.lp")
    fx.assert_optimal(SCENE + TRACK + "door(320,180,360,320).",
                      contains=["leaves_through_door(1,40)"], excludes=["vanishes(1,40)", "noise(1)"])


def test_new_event_needs_its_precondition():
    fx = Fixture.domain("pedestrians", tuned=False).with_modules(HERE / "fixtures/leaves_through_door.lp")
    fx.assert_optimal(SCENE + TRACK + "door(500,180,560,320).",
                      contains=["vanishes(1,40)"], excludes=["leaves_through_door(1,40)"])


def test_without_the_module_the_track_vanishes():
    Fixture.domain("pedestrians", tuned=False).assert_optimal(SCENE + TRACK + "door(320,180,360,320).",
                                                 contains=["vanishes(1,40)"])
