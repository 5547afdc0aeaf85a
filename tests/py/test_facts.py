"""Facts about gaps: the tracker's bridged gaps become inner_gap/3, and the tracks that may
hide them gap_occluder/4 with the share of the hidden box they cover."""

import re

import numpy as np

from vxp.facts import FactConfig, inner_gaps, make_facts
from vxp.observations import SeqInfo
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
