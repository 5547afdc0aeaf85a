"""Observation I/O: good files read, every bad input a one-line error with file and line."""

import numpy as np
import pytest

from helpers import EXAMPLE, make_seq, vxp
from vxp.errors import VxpError
from vxp.observations import (
    Boxes,
    read_detections,
    read_groundtruth,
    read_seqinfo,
    read_sequence,
    write_results,
)

GOOD = ["1,-1,10,20,30,60,0.9,-1,-1,-1", "2,-1,12,20,30,60,0.8,-1,-1,-1"]


def test_reads_bundled_example():
    seq = read_sequence(EXAMPLE)
    assert seq.info.width == 640 and seq.info.height == 480 and seq.info.length == 71
    assert len(seq.dets) == 322 and seq.gt is not None and len(seq.gt) > 0
    assert seq.dets.frame.min() == 1 and np.all(np.diff(seq.dets.frame) >= 0)


def test_seven_column_detections(tmp_path):
    d = make_seq(tmp_path, ["1,-1,10,20,30,60,0.9", "2,-1,12,20,30,60,0.8"])
    seq = read_sequence(d)
    assert len(seq.dets) == 2 and seq.dets.box[1, 0] == 12


def test_class_column_when_every_row_has_a_positive_integer(tmp_path):
    p = tmp_path / "d.txt"
    p.write_text("1,-1,10,20,30,60,0.9,1,-1,-1\n1,-1,15,25,10,10,0.8,2,-1,-1\n")
    assert read_detections(p).cls.tolist() == [1, 2]
    p.write_text("1,-1,10,20,30,60,0.9,-3.7,-7.1,0\n")  # MOT15 world coordinates: main class
    assert read_detections(p).cls.tolist() == [1]


def test_gt_mot15_and_mot16_forms(tmp_path):
    p = tmp_path / "gt15.txt"
    p.write_text("1,1,10,20,30,60,1,-1,-1,-1\n")
    g = read_groundtruth(p)
    assert g.extra["mot15"].all() and g.cls.tolist() == [1]
    p = tmp_path / "gt16.txt"
    p.write_text("1,1,10,20,30,60,1,1,0.8\n1,2,50,20,30,60,0,7,1.0\n")
    g = read_groundtruth(p)
    assert not g.extra["mot15"].any() and g.cls.tolist() == [1, 7]
    assert g.extra["consider"].tolist() == [1, 0]


def test_empty_det_file_is_valid(tmp_path):
    d = make_seq(tmp_path, [])
    assert len(read_sequence(d).dets) == 0


def test_missing_seqinfo_is_inferred_with_a_warning(tmp_path, caplog):
    d = make_seq(tmp_path, GOOD, seqinfo=False)
    seq = read_sequence(d)
    assert seq.info.inferred and seq.info.width == 42 and seq.info.height == 80 and seq.info.length == 2
    assert "no seqinfo.ini" in caplog.text


BAD = [
    (["1,-1,10,20,30,60,0.9,-1,-1,-1", "2,-1,abc,20,30,60,0.8,-1,-1,-1"], 2, "'abc' is not a number"),
    (["1,-1,10,20,30,60,0.9,-1,-1,-1", "2,-1,10,20,30"], 2, "5 columns"),
    (["1,-1,10,20,30,60,nan,-1,-1,-1"], 1, "not a finite number"),
    (["1,-1,10,20,30,inf,0.5,-1,-1,-1"], 1, "not a finite number"),
    (["1,-1,10,20,0,60,0.9,-1,-1,-1"], 1, "must be > 0"),
    (["1,-1,10,20,30,-5,0.9,-1,-1,-1"], 1, "must be > 0"),
    (["0,-1,10,20,30,60,0.9,-1,-1,-1"], 1, "not a positive integer"),
    (["1.5,-1,10,20,30,60,0.9,-1,-1,-1"], 1, "not a positive integer"),
]


@pytest.mark.parametrize("lines,lineno,message", BAD)
def test_bad_detections_name_file_and_line(tmp_path, lines, lineno, message):
    d = make_seq(tmp_path, lines)
    with pytest.raises(VxpError) as e:
        read_sequence(d)
    assert e.value.line == lineno and message in str(e.value)
    assert str(e.value).startswith(str(d / "det" / "det.txt") + f":{lineno}: ")


def test_undecodable_bytes(tmp_path):
    d = make_seq(tmp_path, GOOD)
    with open(d / "det" / "det.txt", "ab") as fh:
        fh.write(b"\xff\xfe\x00garbage\n")
    with pytest.raises(VxpError) as e:
        read_sequence(d)
    assert e.value.line == 3 and "undecodable" in str(e.value)


def test_missing_det_file(tmp_path):
    d = make_seq(tmp_path, GOOD)
    with pytest.raises(VxpError) as e:
        read_sequence(d, det="det/other.txt")
    assert "file not found" in str(e.value) and "other.txt" in str(e.value)


@pytest.mark.parametrize("text,line,message", [
    ("[Sequence]\nimWidth=640\nimHeight=abc\nseqLength=10\n", 3, "imHeight='abc' is not a number"),
    ("[Sequence]\nimWidth=640\nimHeight=480\n", None, "missing field seqLength"),
    ("[Sequence]\nimWidth=640\nthis line is junk\n", 3, "expected 'key=value'"),
    ("[Sequence]\nimWidth=-3\nimHeight=480\nseqLength=10\n", 2, "not a positive integer"),
    ("[Sequence\nimWidth=640\n", 1, "malformed section header"),
])
def test_malformed_seqinfo(tmp_path, text, line, message):
    p = tmp_path / "seqinfo.ini"
    p.write_text(text)
    with pytest.raises(VxpError) as e:
        read_seqinfo(p)
    assert e.value.line == line and message in str(e.value)


def test_out_of_order_frames_are_sorted_with_a_warning(tmp_path, caplog):
    d = make_seq(tmp_path, ["2,-1,12,20,30,60,0.8", "1,-1,10,20,30,60,0.9"])
    seq = read_sequence(d)
    assert seq.dets.frame.tolist() == [1, 2] and seq.dets.line.tolist() == [2, 1]
    assert "out of order" in caplog.text


def test_duplicated_rows_warn(tmp_path, caplog):
    d = make_seq(tmp_path, [GOOD[0], GOOD[0]])
    assert len(read_sequence(d).dets) == 2
    assert "duplicated" in caplog.text


def test_write_results_roundtrip_and_atomic(tmp_path):
    b = Boxes(np.array([2, 1]), np.array([5, 3]), np.array([[1.0, 2, 3, 4], [5, 6, 7, 8]]),
              np.array([0.5, 1.0]), np.array([1, 1]), np.array([-1, -1]))
    out = tmp_path / "r.txt"
    write_results(out, b)
    back = read_detections(out)
    assert back.frame.tolist() == [1, 2] and back.ids.tolist() == [3, 5]
    assert not list(tmp_path.glob(".r.txt.*"))  # no temporary left behind


def test_cli_bad_input_exits_2_without_traceback_or_output(tmp_path):
    d = make_seq(tmp_path, ["1,-1,10,20,30,60,0.9", "2,-1,x,20,30,60,0.8"])
    out = tmp_path / "out.txt"
    r = vxp("track", d, "--out", out)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and "det.txt:2:" in lines[0] and "'x' is not a number" in lines[0]
    assert not out.exists()
