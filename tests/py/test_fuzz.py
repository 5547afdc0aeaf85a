"""The attack corpus: odd and hostile input against every command, one table.

Every case runs the CLI (in-process: ``vxp.cli.main``) in a folder of its own and asserts the
exit code, the message, that no traceback is printed, that no file changed (for an error) and,
for valid input, that the result is not emptied: its rows stay within a tenth of the
untouched input's.
"""

from __future__ import annotations

import hashlib
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import cv2
import numpy as np
import pytest

from helpers import EXAMPLE
from vxp.cli import main


def tree(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def scene(t: Path, edit=None, ini=None) -> Path:
    """A copy of the bundled TUD-Campus scene, its detection lines passed through ``edit``
    (a function of the list of lines) and its seqinfo.ini lines through ``ini``."""
    d = t / "seq"
    shutil.copytree(EXAMPLE, d)
    det = d / "det" / "det.txt"
    if edit:
        det.write_bytes(b"".join(edit(det.read_bytes().splitlines(keepends=True))))
    if ini:
        p = d / "seqinfo.ini"
        p.write_text("".join(ini(p.read_text().splitlines(keepends=True))))
    return d


def set_col(k: int, col: int, value: str):
    def edit(lines):
        parts = lines[k].decode().rstrip("\n").split(",")
        parts[col] = value
        lines[k] = (",".join(parts) + "\n").encode()
        return lines
    return edit


def ini_key(key: str, value: str):
    return lambda lines: [f"{key}={value}\n" if l.startswith(key + "=") else l for l in lines]


def video(t: Path, w: int, h: int, n: int = 5) -> Path:
    p = t / "small.avi"
    wr = cv2.VideoWriter(str(p), cv2.VideoWriter_fourcc(*"MJPG"), 10, (w, h))
    for i in range(n):
        wr.write(np.full((h, w, 3), 20 * i, np.uint8))
    wr.release()
    return p


def domain_with(t: Path, text: str) -> Path:
    d = t / "doms" / "mine"
    d.mkdir(parents=True)
    (d / "domain.yaml").write_text(f"description: x\nclasses: [person]\nmodules: [core/observations,"
                                   f" core/hypotheses, events/enters]\n{text}")
    return t / "doms"


@dataclass
class Case:
    name: str
    argv: Callable[[Path], list]
    code: int
    says: str = ""  # a part of stderr (errors) or of stdout+stderr
    kept: str | None = None  # valid input: this output's rows stay within 10 % of the reference
    creates: tuple = field(default_factory=tuple)  # files an exit-0 case may add


OUT = "out/r.txt"
CASES = [
    # confidences: outliers are reported, never empty a result; absurd values are rejected
    Case("outlier confidence 300", lambda t: ["solve", scene(t, set_col(5, 6, "300")), "--out", t / OUT],
         0, "outlying confidence", kept=OUT),
    Case("outlier confidence 1e5, track", lambda t: ["track", scene(t, set_col(5, 6, "1e5")), "--out", t / OUT],
         0, "outlying confidence", kept=OUT),
    Case("confidence 1e308", lambda t: ["solve", scene(t, set_col(3, 6, "1e308")), "--out", t / OUT],
         2, "det.txt:4: column 7: confidence 1e+308 is beyond"),
    Case("confidence nan", lambda t: ["solve", scene(t, set_col(3, 6, "nan")), "--out", t / OUT],
         2, "det.txt:4: column 7: 'nan' is not a finite number"),
    Case("--min-conf nan", lambda t: ["track", scene(t), "--out", t / OUT, "--min-conf", "nan"],
         2, "is not a finite number"),
    Case("min_conf: .nan in a domain", lambda t: ["solve", scene(t), "--domain", "mine", "--domain-path",
                                                  domain_with(t, "tracker:\n  min_conf: .nan\n")],
         2, "tracker.min_conf': nan is not a finite number"),
    # boxes and frames beyond what clingo's 32-bit integers hold
    Case("box width 1e308", lambda t: ["solve", scene(t, set_col(2, 4, "1e308")), "--out", t / OUT],
         2, "det.txt:3: column 5: box width 1e+308 is beyond"),
    Case("frame 3e9", lambda t: ["solve", scene(t, set_col(0, 0, "3000000000")), "--out", t / OUT],
         2, "det.txt:1: column 1: frame 3e+09 is beyond the largest frame"),
    Case("imWidth 1e10", lambda t: ["solve", scene(t, ini=ini_key("imWidth", "10000000000")), "--out", t / OUT],
         2, "imWidth=10000000000 is beyond"),
    Case("seqLength 1e9: windows only where detections are",
         lambda t: ["solve", scene(t, ini=ini_key("seqLength", "1000000000")), "--out", t / OUT],
         0, kept=OUT),
    # odd lines
    Case("a comment line", lambda t: ["solve", scene(t, lambda l: [b"# made by a detector\n"] + l),
                                      "--out", t / OUT], 0, "1 comment line(s)", kept=OUT),
    Case("undecodable bytes", lambda t: ["solve", scene(t, lambda l: l[:2] + [b"\xff\xfe,1\n"] + l[2:]),
                                         "--out", t / OUT], 2, "det.txt:3: undecodable bytes"),
    Case("a column missing", lambda t: ["track", scene(t, lambda l: l[:4] + [b"5,-1,1,2,3\n"] + l[4:]),
                                        "--out", t / OUT], 2, "det.txt:5: 5 columns"),
    # outputs that cannot be written
    Case("output is a directory", lambda t: ["solve", scene(t), "--out", t / "out"], 2,
         "cannot write", creates=()),
    Case("output under a file", lambda t: ["track", scene(t), "--out", t / "seq" / "seqinfo.ini" / "r.txt"],
         2, "is a file, not a folder"),
    Case("output under /proc", lambda t: ["solve", scene(t), "--out", "/proc/vxp/r.txt"], 2,
         "cannot write /proc/vxp/r.txt"),
    Case("explanation under /proc", lambda t: ["solve", scene(t), "--out", t / OUT, "--explanation",
                                               "/proc/vxp/e.json"], 2, "cannot write /proc/vxp/e.json"),
    Case("timeline as .xyz", lambda t: ["plot", "timeline", t / "e.json", "--out", t / "t.xyz"], 2,
         "cannot write a timeline as .xyz"),
    Case("report as .pdf", lambda t: ["report", scene(t), "--tracks", t / "r0.txt", "--explanation",
                                      t / "e.json", "--out", t / "r.pdf"], 2, "name it .html"),
    Case("render to .mkv", lambda t: ["render", "--seq", scene(t), "--tracks", t / "r0.txt", "--out",
                                      t / "v.mkv"], 2, "cannot render to .mkv"),
    # questions
    Case("query: a ground atom", lambda t: ["query", "noise(1000)"], 0, "no"),
    Case("query: a rule without variables", lambda t: ["query", "some :- noise(_)."], 0, "yes, in"),
    Case("query: #show", lambda t: ["query", "#show noise/1."], 2, "cannot hold #show"),
    Case("query: #minimize", lambda t: ["query", "#minimize{1:noise(X)}."], 2, "cannot hold #minimize"),
    Case("query: #include", lambda t: ["query", '#include "/etc/passwd".'], 2, "cannot hold #include"),
    Case("query: #script", lambda t: ["query", "#script (python) import os #end."], 2, "cannot hold #script"),
    Case("query: #external", lambda t: ["query", "#external e."], 2, "cannot hold #external"),
    Case("query: two statements", lambda t: ["query", "noise(1). noise(2)"], 2, "not several statements"),
    Case("query: an unsafe variable", lambda t: ["query", "x(X) :- noise(Y)."], 2, "'X' is unsafe"),
    Case("query: an undefined predicate", lambda t: ["query", "bogus(X)"], 0, "no encoding or fact defines"),
    # constants
    Case("--const with a bad name", lambda t: ["solve", "--const", "Bad=3"], 2, "not a clingo identifier"),
    Case("--const beyond 32 bits", lambda t: ["solve", "--const", "cost_enters=3000000000"], 2,
         "beyond clingo's 32-bit integers"),
    Case("a domain constant with a bad name",
         lambda t: ["solve", scene(t), "--domain", "mine", "--domain-path",
                    domain_with(t, "constants:\n  'x y': 3\n")], 2, "'x y' is not a clingo identifier"),
    # detectors on frames too small for their window
    Case("detect on 64x48 frames", lambda t: ["detect", video(t, 64, 48), "--out", t / "d.txt"], 2,
         "smaller than HOG's 64x128 window"),
    Case("detect --upscale 0.1", lambda t: ["detect", video(t, 320, 240), "--upscale", "0.1", "--out",
                                            t / "d.txt"], 2, "at upscale 0.1"),
    Case("detect --upscale 0", lambda t: ["detect", video(t, 320, 240), "--upscale", "0", "--out",
                                          t / "d.txt"], 2, "is not > 0"),
    # budgets
    Case("--conflicts 0", lambda t: ["solve", "--conflicts", "0"], 2, "is not > 0"),
    Case("--time-limit inf", lambda t: ["solve", "--time-limit", "inf"], 2, "is not a finite number"),
]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The untouched scene's outputs, for the cases that must not empty a result."""
    t = tmp_path_factory.mktemp("ref")
    assert main(["solve", str(EXAMPLE), "--out", str(t / "solve.txt"), "--explanation",
                 str(t / "e.json"), "-q"]) == 0
    assert main(["track", str(EXAMPLE), "--out", str(t / "track.txt")]) == 0
    return t


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_attack(case, tmp_path, reference, capsys):
    shutil.copy(reference / "e.json", tmp_path / "e.json")
    shutil.copy(reference / "solve.txt", tmp_path / "r0.txt")
    (tmp_path / "out").mkdir()
    argv = [str(a) for a in case.argv(tmp_path)]
    capsys.readouterr()
    before = tree(tmp_path)
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's usage errors
        code = e.code
    out, err = capsys.readouterr()
    assert code == case.code, err
    assert "Traceback" not in err
    assert case.says in (err if code else out + err), err
    if code:
        assert tree(tmp_path) == before  # an error changes no file
    if case.kept:
        ref = reference / ("track.txt" if argv[0] == "track" else "solve.txt")
        n_ref = len(ref.read_text().splitlines())
        n = len((tmp_path / case.kept).read_text().splitlines())
        assert n_ref > 0 and abs(n - n_ref) <= 0.1 * n_ref, (n, n_ref)
