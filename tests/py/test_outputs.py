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
