"""Outputs are whole or absent: atomic files, files replaced together, one error path."""

import errno
import os

import numpy as np
import pytest

import vxp.files as F
from vxp.errors import VxpError


def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "r.txt"
    out.write_text("old\n")
    with pytest.raises(RuntimeError):
        with F.atomic_write(out) as fh:
            fh.write("half of the new")  # a plain open() would have truncated "old" here
            raise RuntimeError("killed mid-write")
    assert out.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.txt"]


def test_a_full_disk_is_one_clear_error_and_nothing_changes(tmp_path, monkeypatch):
    out, expl = tmp_path / "r.txt", tmp_path / "e.json"
    out.write_text("old results\n")
    expl.write_text("old explanation\n")

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(F.os, "fsync", full)
    with pytest.raises(VxpError) as e:
        F.write_together({out: "new results\n", expl: "new explanation\n"})
    assert str(e.value) == f"cannot write {out}: No space left on device"
    assert out.read_text() == "old results\n" and expl.read_text() == "old explanation\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.json", "r.txt"]


def test_files_replaced_together_are_never_left_mixed(tmp_path, monkeypatch):
    out, expl = tmp_path / "r.txt", tmp_path / "e.json"
    out.write_text("old results\n")
    expl.write_text("old explanation\n")
    real = os.replace
    calls = []

    def dies_after_the_first_rename(a, b):
        calls.append(b)
        if len([c for c in calls if not str(c).endswith(F.JOURNAL)]) == 2:
            raise KeyboardInterrupt  # as SIGKILL between the two renames, for this test
        return real(a, b)

    monkeypatch.setattr(F.os, "replace", dies_after_the_first_rename)
    with pytest.raises(KeyboardInterrupt):
        F.write_together({out: "new results\n", expl: "new explanation\n"})
    monkeypatch.setattr(F.os, "replace", real)
    assert out.read_text() == "new results\n" and expl.read_text() == "old explanation\n"
    # the next vxp that writes in the folder finishes the renames the journal names
    with F.atomic_write(tmp_path / "other.txt") as fh:
        fh.write("x")
    assert out.read_text() == "new results\n" and expl.read_text() == "new explanation\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.json", "other.txt", "r.txt"]


def test_temporaries_of_dead_runs_are_removed_and_live_ones_kept(tmp_path):
    dead = os.fork()
    if dead == 0:
        os._exit(0)
    os.waitpid(dead, 0)
    stale = tmp_path / f".r.txt.{dead}.abc123.tmp"
    live = tmp_path / f".r.txt.{os.getppid()}.def456.tmp"
    stale.write_text("left by a killed run")
    live.write_text("another run's, still writing")
    with F.atomic_write(tmp_path / "r.txt") as fh:
        fh.write("new")
    assert not stale.exists() and live.exists()


@pytest.mark.parametrize("where, reason", [
    (lambda t: t / "adir", "a directory is in the way"),
    (lambda t: t / "afile" / "r.txt", "afile is a file, not a folder"),
    (lambda t: "/proc/vxp-test/r.txt", "cannot write /proc/vxp-test/r.txt"),
])
def test_paths_that_cannot_hold_a_file_are_one_clear_error(tmp_path, where, reason):
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("x")
    before = sorted(os.listdir(tmp_path))
    with pytest.raises(VxpError) as e:
        with F.atomic_write(where(tmp_path)) as fh:
            fh.write("x")
    assert str(e.value).startswith("cannot write ") and reason in str(e.value)
    assert sorted(os.listdir(tmp_path)) == before


def test_a_truncated_video_is_an_error_not_a_success(tmp_path, monkeypatch):
    from vxp import render

    pics = ((i, np.full((48, 64, 3), 10 * i, np.uint8)) for i in range(1, 11))
    monkeypatch.setattr(render, "_count_frames", lambda p: 3)  # as a full disk leaves it
    with pytest.raises(VxpError) as e:
        render.write_video(tmp_path / "v.mp4", pics, 10.0)
    assert "holds 3 of its 10 frames" in str(e.value)
    assert not list(tmp_path.iterdir())


def test_two_renders_to_one_video_use_their_own_temporaries(tmp_path):
    from vxp import render

    a = F.temp_path(tmp_path / "v.mp4", ".mp4")
    b = F.temp_path(tmp_path / "v.mp4", ".mp4")
    assert a != b and a.name.startswith(f".v.mp4.{os.getpid()}.")
    pics = [(i, np.full((48, 64, 3), 10 * i, np.uint8)) for i in range(1, 11)]
    render.write_video(tmp_path / "v.mp4", iter(pics), 10.0)
    assert render._count_frames(tmp_path / "v.mp4") == 10


def test_without_pyav_an_mp4_is_written_by_opencv_with_a_warning(tmp_path, monkeypatch, caplog):
    import sys

    from vxp import render

    monkeypatch.setitem(sys.modules, "av", None)  # import av fails
    pics = [(i, np.full((48, 64, 3), 10 * i, np.uint8)) for i in range(1, 6)]
    render.write_video(tmp_path / "v.mp4", iter(pics), 10.0)
    assert render._count_frames(tmp_path / "v.mp4") == 5
    assert "browsers do not play" in caplog.text and ".webm" in caplog.text


def test_an_odd_sized_frame_is_cut_to_even_sides_for_h264(tmp_path):
    pytest.importorskip("av")
    import cv2

    from vxp import render

    pics = [(i, np.full((49, 65, 3), 10 * i, np.uint8)) for i in range(1, 6)]
    render.write_video(tmp_path / "v.mp4", iter(pics), 10.0)
    cap = cv2.VideoCapture(str(tmp_path / "v.mp4"))
    ok, img = cap.read()
    assert ok and img.shape[:2] == (48, 64)
    assert int(cap.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little") in (b"h264", b"avc1")


def _explanation(events, beliefs=(), objects=(), tracks=()):
    import clingo

    from vxp.explanation import Explanation

    return Explanation.from_model([clingo.parse_term(a) for a in (*events, *beliefs)], [],
                                  objects=list(objects), optimal_models=1, proven_optimal=True,
                                  models_capped=False, cost=[12, 3], timing={}, tracks=list(tracks))


def test_the_narrative_names_objects_shortly_in_time_order_and_joins_touching_gaps():
    e = _explanation(["missing_det(1,3,22,24)", "missing_det(3,2,24,28)", "enters(left,1,5)",
                      "missing_det(2,2,40,44)", "exits(right,2,60)"],
                     ["same_object(1,3)", "same_object(3,2)", "noise(9)", "noise(8)"],
                     objects=[{"id": 1, "tracks": [1, 3, 2], "start": 5, "end": 60}],
                     tracks=[{"id": 1, "start": 5, "end": 22}, {"id": 3, "start": 24, "end": 24},
                             {"id": 2, "start": 28, "end": 60}, {"id": 9, "start": 3, "end": 4,
                                                                 "observed": 2},
                             {"id": 8, "start": 7, "end": 7, "observed": 1}])
    told = e.narrative()
    assert told[0] == "object 1 enters from the left at frame 5"
    assert "object 1 is missed by the detector from frame 22 to 28" in told  # 22-24 and 24-28 joined
    assert "object 1 is missed by the detector from frame 40 to 44" in told  # not touching: apart
    assert told[-1] == "2 tracks (3 detections) are false detections: 8, 9"
    assert not any("tracks 1, 3, 2" in s for s in told)  # the object's tracks are told once:
    assert e.object_lines() == ["object 1: tracks 1, 3, 2, frames 5-60"]
    starts = [s.first for s in e.sentences() if s.first is not None]
    assert starts == sorted(starts)
    [(o, story)] = e.stories()
    assert o["id"] == 1 and len(story) == len([s for s in e.sentences() if s.subject == 1])
    assert e.cost_text().startswith("1.2 nats")
