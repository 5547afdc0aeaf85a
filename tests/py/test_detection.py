"""The built-in detectors: chosen by name (a domain's ``detectors:``), one-sided cascades run
both ways."""

import numpy as np
import pytest

from vxp.detection import DETECTORS, HaarCascade, HogPeople, detectors_for
from vxp.errors import VxpError


def test_detectors_by_name_and_the_classes_defaults():
    assert {"hog_people", "upper_body", "frontal_face", "profile_face"} <= set(DETECTORS)
    made = detectors_for(["person", "face"])
    assert [type(d) for d in made] == [HogPeople, HaarCascade]
    profile, upper = detectors_for([], names=["profile_face", "upper_body"])
    assert profile.mirror and "profile" in profile.cascade and profile.class_id == 2
    assert upper.class_id == 1 and "upperbody" in upper.cascade
    with pytest.raises(VxpError, match="unknown detector 'yolo'"):
        detectors_for([], names=["yolo"])


def test_a_mirrored_cascade_finds_the_other_side_too():
    # a stand-in cascade that "finds" whatever is in the left 40 columns of what it is shown
    class Left:
        def detectMultiScale3(self, img, **kw):  # noqa: N802 (OpenCV's name)
            found = img[:, :40].max() > 0
            return (np.array([[0, 10, 40, 40]]) if found else np.zeros((0, 4)),
                    None, np.array([1.0]) if found else np.zeros(0))

    frame = np.zeros((100, 200, 3), np.uint8)
    frame[:, 160:] = 255  # something at the right edge only
    c = HaarCascade(mirror=False)
    c._cascade = Left()
    assert c.detect(frame, 1) == []
    c.mirror = True
    [(x, y, w, h, conf, cls)] = c.detect(frame, 1)
    assert (x, y, w, h) == (160.0, 10.0, 40.0, 40.0) and cls == 2  # mapped back to the right


def test_a_domain_names_its_detectors_and_an_unknown_one_is_refused(tmp_path):
    from vxp.domains import load_domain

    d = tmp_path / "mine"
    d.mkdir()
    yaml = "description: x\nclasses: [person, face]\nmodules: [core/observations]\n"
    (d / "domain.yaml").write_text(yaml + "detectors: [hog_people, profile_face]\n")
    assert load_domain(d).detectors == ["hog_people", "profile_face"]
    (d / "domain.yaml").write_text(yaml + "detectors: [hog_people, yolo]\n")
    with pytest.raises(VxpError, match="unknown detector 'yolo'") as e:
        load_domain(d)
    assert "domain.yaml" in str(e.value)


def test_the_hand_checked_truth_of_the_bundled_faces_scene_is_well_formed():
    import json

    from helpers import ROOT

    t = json.loads((ROOT / "examples" / "hamilton-faces" / "truth.json").read_text())
    assert len(t["frames"]) == 8
    for f, fr in t["frames"].items():
        assert 1 <= int(f) <= 275
        for kind in ("persons", "faces"):
            for name, (x1, y1, x2, y2) in fr[kind].items():
                assert 0 <= x1 < x2 <= 640 and 0 <= y1 < y2 <= 360, (f, name)
        assert set(fr["faces"]) <= set(fr["persons"])  # a face names a person of its frame
        for name, (x1, y1, x2, y2) in fr["faces"].items():
            px1, py1, px2, py2 = fr["persons"][name]
            assert px1 <= x1 and x2 <= px2 + 10 and py1 <= y1 + 10  # the face is its person's


def test_a_frames_detections_come_in_one_order_whatever_order_the_detector_gives():
    # OpenCV's threads hand HOG's boxes back in the order they finish
    from vxp.detection import detect_frame

    boxes = [(10.0, 10.0, 40.0, 90.0, 0.5, 1), (200.0, 20.0, 40.0, 90.0, 0.5, 1),
             (100.0, 15.0, 40.0, 90.0, 0.9, 1), (300.0, 5.0, 30.0, 30.0, 0.7, 2)]

    class Fixed:
        def __init__(self, order):
            self.order = order

        def detect(self, frame, i):
            return [boxes[k] for k in self.order]

    frame = np.zeros((100, 400, 3), np.uint8)
    runs = {tuple(detect_frame([Fixed(o)], 0.4, 1, frame))
            for o in ([0, 1, 2, 3], [3, 2, 1, 0], [1, 3, 0, 2])}
    assert len(runs) == 1
    [got] = runs
    assert [b[4] for b in got] == [0.9, 0.5, 0.5, 0.7] and got[1][0] < got[2][0]
