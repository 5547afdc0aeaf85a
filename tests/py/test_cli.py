"""The CLI end to end on the bundled example: help, version, track, eval, solve, domains."""

import json
import shutil
import sys

import pytest

from helpers import EXAMPLE, make_seq, vxp
from vxp import __version__


def test_help_and_version():
    r = vxp("--help")
    assert r.returncode == 0 and "track" in r.stdout and "solve" in r.stdout and "eval" in r.stdout
    r = vxp("--version")
    assert r.returncode == 0 and __version__ in r.stdout


def test_track_then_eval(tmp_path):
    res = tmp_path / "res"
    r = vxp("track", EXAMPLE, "--out", res / "TUD-Campus.txt")
    assert r.returncode == 0, r.stderr
    lines = (res / "TUD-Campus.txt").read_text().splitlines()
    assert lines and all(len(l.split(",")) == 10 for l in lines)
    r = vxp("eval", EXAMPLE.parent, res, "--json")
    assert r.returncode == 0, r.stderr
    scores = json.loads(r.stdout)["sequences"]["TUD-Campus"]
    assert 0 < scores["MOTA"] <= 100 and 0 < scores["IDF1"] <= 100
    r = vxp("eval", EXAMPLE.parent, res)
    assert "MOTA" in r.stdout and "TUD-Campus" in r.stdout


def test_track_overrides_from_cli(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    assert vxp("track", EXAMPLE, "--out", a).returncode == 0
    assert vxp("track", EXAMPLE, "--out", b, "--confidence", "rank", "--min-conf", "0.95").returncode == 0
    assert len(b.read_text().splitlines()) < len(a.read_text().splitlines())


def test_solve_bundled_example_writes_tracks_and_explanation(tmp_path):
    out, expl = tmp_path / "r.txt", tmp_path / "e.json"
    r = vxp("solve", "--domain", "pedestrians", "--out", out, "--explanation", expl)
    assert r.returncode == 0, r.stderr
    assert "TUD-Campus" in r.stdout and "optimal models" in r.stdout
    e = json.loads(expl.read_text())
    for key in ("atoms", "optimal_models", "proven_optimal", "cost", "timing", "events", "beliefs"):
        assert key in e
    assert e["proven_optimal"] is True and e["optimal_models"] >= 1
    assert all(isinstance(c, int) for c in e["cost"])
    assert {"ground", "first_model", "optimum", "total"} <= set(e["timing"])
    assert out.read_text().strip()


def test_solve_json_format_and_clingo_passthrough():
    r = vxp("solve", "--format", "json", "--", "--seed=3")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["atoms"]
    r = vxp("solve", "--", "--no-such-clingo-option")
    assert r.returncode == 2 and "Traceback" not in r.stderr


@pytest.mark.slow
def test_solve_explains_another_trackers_output(tmp_path):
    # vxp's own online tracker stands in for another one: its result file is the input
    tracks, out, expl = tmp_path / "t.txt", tmp_path / "r.txt", tmp_path / "e.json"
    assert vxp("track", EXAMPLE, "--out", tracks).returncode == 0
    r = vxp("solve", EXAMPLE, "--tracks", tracks, "--out", out, "--explanation", expl)
    assert r.returncode == 0, r.stderr
    e = json.loads(expl.read_text())
    # the explanation's tracks are the given tracks' pieces: each holds one given id's boxes
    given = {}
    for line in tracks.read_text().splitlines():
        f, i, x, y, w, h = line.split(",")[:6]
        given[(int(f), round(float(x), 1), round(float(y), 1))] = int(i)
    for t in e["tracks"]:
        ids = {given[(b[0], round(b[1], 1), round(b[2], 1))] for b in t["boxes"]}
        assert len(ids) == 1
    assert e["accounting"]["detections"] == len(given)
    assert out.read_text().strip()
    # a box without its object, an object twice in a frame: the file and line, no traceback
    bad = tmp_path / "bad.txt"
    bad.write_text("1,4,10,20,30,60,1,-1,-1,-1\n2,-1,10,20,30,60,1,-1,-1,-1\n")
    r = vxp("solve", EXAMPLE, "--tracks", bad, "--out", tmp_path / "x.txt")
    assert r.returncode == 2 and "bad.txt:2" in r.stderr and "id -1" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "x.txt").exists()
    bad.write_text("1,4,10,20,30,60,1,-1,-1,-1\n1,4,50,20,30,60,1,-1,-1,-1\n")
    r = vxp("solve", EXAMPLE, "--tracks", bad)
    assert r.returncode == 2 and "bad.txt:2" in r.stderr and "second box in frame 1" in r.stderr
    # tracks beyond the sequence's length extend it, as detections do
    far = tmp_path / "far.txt"
    far.write_text("100,4,10,20,30,60,1,-1,-1,-1\n")
    r = vxp("solve", EXAMPLE, "--tracks", far)
    assert r.returncode == 0 and "beyond seqLength" in r.stderr


def test_empty_and_one_frame_sequences(tmp_path):
    empty = make_seq(tmp_path, [], name="empty")
    r = vxp("solve", empty, "--out", tmp_path / "e.txt")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "e.txt").read_text() == ""
    # nothing to explain is explained optimally (no time-limit warning)
    assert "not proven optimal" not in r.stderr + r.stdout
    one = make_seq(tmp_path, ["1,-1,10,20,30,60,50,-1,-1,-1"], length=1, name="one")
    r = vxp("solve", one, "--out", tmp_path / "o.txt")
    assert r.returncode == 0, r.stderr
    r = vxp("track", one, "--out", tmp_path / "t.txt")
    assert r.returncode == 0, r.stderr


def test_unknown_domain_lists_known_ones(tmp_path):
    r = vxp("solve", "--domain", "nope")
    assert r.returncode == 2 and "pedestrians" in r.stderr and "Traceback" not in r.stderr


def test_domains_lists_builtin():
    r = vxp("domains")
    assert r.returncode == 0 and "pedestrians" in r.stdout and "built-in" in r.stdout


def test_runs_from_another_folder(tmp_path):
    shutil.copytree(EXAMPLE, tmp_path / "seq")
    r = vxp("solve", "seq", "--out", "r.txt", cwd=tmp_path)
    assert r.returncode == 0, r.stderr


def test_progress_goes_to_a_terminals_stderr_only_and_not_under_quiet(monkeypatch):
    import argparse
    import io

    from vxp.cli import _bar

    class Tty(io.StringIO):
        def isatty(self):
            return True

    err = Tty()
    monkeypatch.setattr(sys, "stderr", err)
    show = _bar(argparse.Namespace(quiet=False), "window", lambda f: f" (frame {f}/90)")
    for k in (1, 2, 3):
        show(k, 3, 30 * k)
    assert "3/3" in err.getvalue() and "frame 90/90" in err.getvalue()
    assert _bar(argparse.Namespace(quiet=True), "window") is None
    monkeypatch.setattr(sys, "stderr", io.StringIO())  # not a terminal: no bar at all
    assert _bar(argparse.Namespace(quiet=False), "window") is None


def test_settings_that_cannot_be_right_are_refused_and_track_says_what_it_wrote(tmp_path):
    r = vxp("solve", "--window", "60", "--overlap", "70", "--out", tmp_path / "a.txt")
    assert r.returncode == 2 and "overlap 70 must be shorter than the window length 60" in r.stderr
    r = vxp("solve", "--const", "ocluson_cover=40", "--out", tmp_path / "a.txt")
    assert r.returncode == 2 and "#const ocluson_cover" in r.stderr
    assert vxp("solve", "--const", "occlusion_cover=40", "--out", tmp_path / "a.txt").returncode == 0
    r = vxp("query", "noise(T)", "--", "--bogus")
    assert r.returncode == 2 and "--bogus" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "b.txt").exists()
    r = vxp("track", EXAMPLE, "--out", tmp_path / "t.txt")
    assert r.returncode == 0 and f"wrote {tmp_path / 't.txt'}" in r.stdout and "tracks" in r.stdout
    assert vxp("-q", "track", EXAMPLE, "--out", tmp_path / "t.txt").stdout == ""


def test_one_grammar_json_on_every_command_and_the_sequence_positional(tmp_path):
    # every command that reports takes --json (before or after the command) and then prints
    # JSON only, naming what it wrote; the sequence folder is positional everywhere
    r = vxp("solve", "--out", tmp_path / "r.txt", "--explanation", tmp_path / "e.json", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["objects"], r.stderr
    cases = {
        "track": ["track", EXAMPLE, "--out", tmp_path / "t.txt"],
        "render": ["render", EXAMPLE, "--tracks", tmp_path / "r.txt", "--out", tmp_path / "pngs"],
        "report": ["report", EXAMPLE, "--tracks", tmp_path / "r.txt", "--explanation",
                   tmp_path / "e.json", "--out", tmp_path / "rep.html"],
        "plot": ["plot", "timeline", tmp_path / "e.json", "--out", tmp_path / "t.svg"],
        "simulate": ["simulate", "--frames", "30", "--objects", "2", "--out", tmp_path / "sim"],
        "new-domain": ["new-domain", "mine", "--path", tmp_path / "doms"],
    }
    for name, args in cases.items():
        for where in ("after", "before"):
            if name == "new-domain":
                args = ["new-domain", f"mine_{where}", "--path", tmp_path / "doms"]
            r = vxp(*(args + ["--json"] if where == "after" else ["--json"] + args))
            assert r.returncode == 0, (name, r.stderr)
            out = json.loads(r.stdout)  # nothing else on stdout
            assert out["wrote"] and all(p for p in out["wrote"]), name
    r = vxp("domains", "--json")
    assert {"pedestrians", "movies", "faces"} <= {d["name"] for d in json.loads(r.stdout)["domains"]}
    r = vxp("domains", "--show", "faces", "--json")
    assert "belongs_to" in " ".join(json.loads(r.stdout)["modules"])
    r = vxp("render", EXAMPLE, "--seq", tmp_path, "--tracks", tmp_path / "r.txt", "--out", tmp_path / "x")
    assert r.returncode == 2 and "two sequence folders" in r.stderr
    # eval takes --seqs as bench mot does
    (tmp_path / "res").mkdir()
    shutil.copy(tmp_path / "t.txt", tmp_path / "res" / "TUD-Campus.txt")
    r = vxp("eval", EXAMPLE.parent, tmp_path / "res", "--seqs", "TUD-Campus", "--json")
    assert r.returncode == 0 and "TUD-Campus" in json.loads(r.stdout)["sequences"], r.stderr


def test_a_misspelt_predicate_in_an_encoding_is_warned_with_its_line(tmp_path):
    r = vxp("new-domain", "lingers", "--path", tmp_path)
    lp = tmp_path / "lingers" / "lingers_event.lp"
    text = lp.read_text()
    assert "velocity(Trk,end,VX,VY)" in text
    lp.write_text(text.replace("velocity(Trk,end,VX,VY)", "velocty(Trk,end,VX,VY)"))
    r = vxp("solve", "--domain-path", tmp_path, "--domain", "lingers", "-q")
    assert r.returncode == 0 and "velocty" not in r.stderr  # -q: errors only
    r = vxp("solve", "--domain-path", tmp_path, "--domain", "lingers")
    assert r.returncode == 0, r.stderr
    line = [l for l in r.stderr.splitlines() if "velocty" in l]
    assert len(line) == 1 and "lingers_event.lp:" in line[0] and "does not occur in any rule head" in line[0]
    r = vxp("solve", "--domain", "movies")  # the built-in encodings draw no such note
    assert r.returncode == 0 and "(clingo)" not in r.stderr, r.stderr


def test_bench_mot_shows_each_sequence_as_it_finishes(tmp_path):
    r = vxp("bench", "mot", EXAMPLE.parent, "--seqs", "TUD-Campus", "--out", tmp_path / "b", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out["combined"]) == {"without", "with"} and out["wrote"]
    assert any(l.startswith("TUD-Campus: MOTA ") and " -> " in l for l in r.stderr.splitlines())
    r = vxp("bench", "mot", EXAMPLE.parent, "--seqs", "TUD-Campus", "--out", tmp_path / "b", "-q")
    assert r.returncode == 0 and "TUD-Campus: MOTA" not in r.stderr


def test_a_reader_that_goes_away_is_no_error(tmp_path):
    import subprocess

    r = vxp("simulate", "--frames", "300", "--objects", "8", "--out", tmp_path / "sim")
    assert r.returncode == 0, r.stderr
    # the explanation as JSON is more than a pipe holds, so the writer meets the closed end
    p = subprocess.Popen([sys.executable, "-m", "vxp", "solve", tmp_path / "sim", "--json"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.readline()
    p.stdout.close()  # as `| head -1` does
    err = p.stderr.read().decode()
    assert p.wait() == 0 and "error" not in err and "Traceback" not in err, err
