"""Domains as plugins: discovery, validation errors, the scaffold, queries, unsat diagnosis."""

import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from helpers import EXAMPLE, ROOT, vxp
from vxp.domains import discover, get_domain, load_domain
from vxp.errors import VxpError

PED = ROOT / "domains" / "pedestrians"


def copy_domain(tmp_path, name="mine"):
    d = tmp_path / "doms" / name
    shutil.copytree(PED, d)
    # the example path is relative to the built-in folder; point it at the bundled scene
    y = (d / "domain.yaml").read_text().replace("../../examples", str(ROOT / "examples"))
    (d / "domain.yaml").write_text(y)
    return d


def test_builtin_domains_load():
    for name in ("pedestrians", "movies", "faces"):
        d = get_domain(name)
        assert d.description and d.modules and d.origin == "built-in"
        assert all(m.is_file() for m in d.modules)


def test_effective_constants_are_the_encodings_defaults_under_the_domains(tmp_path):
    d = get_domain("pedestrians")
    c = d.effective_constants()
    assert c["occlusion_cover"] == 50 == d.constants["occlusion_cover"]  # the YAML's
    assert "fit_share" not in d.constants and c.get("together_min_seconds") is None
    assert get_domain("faces").effective_constants()["fit_share"] == 80  # belongs_to.lp's default
    mine = copy_domain(tmp_path)
    (mine / "stops.lp").write_text("#const cost_stops = 7.\n#const stop_kind = slow.\n")
    y = (mine / "domain.yaml").read_text().replace("modules:\n", "modules:\n  - stops.lp\n", 1)
    (mine / "domain.yaml").write_text(y)
    c = load_domain(mine).effective_constants()
    assert c["cost_stops"] == 7 and c["stop_kind"] == "slow"


def test_domain_path_and_environment_variable(tmp_path, monkeypatch):
    copy_domain(tmp_path)
    assert discover([str(tmp_path / "doms")])["mine"][1] == "--domain-path"
    monkeypatch.setenv("VXP_DOMAIN_PATH", str(tmp_path / "doms"))
    assert discover()["mine"][1] == "VXP_DOMAIN_PATH"


def test_entry_point_domains(tmp_path):
    pkg = tmp_path / "site" / "extra_domains"
    shutil.copytree(PED, pkg / "streets")
    y = (pkg / "streets" / "domain.yaml").read_text().replace("../../examples", str(ROOT / "examples"))
    (pkg / "streets" / "domain.yaml").write_text(y)
    (pkg / "__init__.py").write_text("")
    dist = tmp_path / "site" / "extra_domains-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: extra-domains\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[vxp.domains]\nstreets = extra_domains\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path / "site"), str(ROOT)]))
    r = vxp("domains", env=env)
    assert r.returncode == 0 and "streets" in r.stdout and "entry point" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("edit,message", [
    (lambda y: y + "colour: red\n", "unknown key 'colour'"),
    (lambda y: y.replace("  - events/exits\n", "  - events/exits_nowhere\n"),
     "module 'events/exits_nowhere' not found"),
    (lambda y: re.sub(r"occlusion_cover: \d+", "occlusion_cover: half", y), "'constants.occlusion_cover'"),
    (lambda y: re.sub(r"max_lost: \d+", "max_lost: lots", y), "'tracker.max_lost'"),
    (lambda y: re.sub(r"max_lost: \d+", "max_lsot: 30", y), "unknown key 'tracker.max_lsot'"),
    # the settings mixin's own CHOICES is no setting
    (lambda y: y.replace("  max_lost:", "  CHOICES: {}\n  max_lost:", 1), "unknown key 'tracker.CHOICES'"),
    (lambda y: re.sub(r"max_models: \d+", "max_models: [1]", y), "'solver.max_models'"),
    (lambda y: re.sub(r"detection_weight: [\d.]+", "detection_weight: .nan", y),
     "'evidence.detection_weight': nan is not a finite number"),
    (lambda y: re.sub(r"length: \d+", "length: long", y), "'window.length'"),
    (lambda y: y.replace("confidence: mixture", "confidence: ranked", 1),
     "'tracker.confidence: 'ranked', expected one of"),
    (lambda y: y.replace("classes: [person]", "classes: person"), "key 'classes'"),
    (lambda y: y + "  bad: [\n", "invalid YAML"),
])
def test_validation_errors_name_file_and_key(tmp_path, edit, message):
    d = copy_domain(tmp_path)
    (d / "domain.yaml").write_text(edit((d / "domain.yaml").read_text()))
    with pytest.raises(VxpError) as e:
        load_domain(d)
    assert message in str(e.value) and str(d / "domain.yaml") in str(e.value)


def test_cli_tracker_flag_with_a_wrong_word_exits_2():
    r = vxp("track", ROOT / "examples" / "TUD-Campus", "--out", "/dev/null", "--cost", "manhattan")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "cost: 'manhattan', expected one of 'iou', 'centre'" in r.stderr


def test_cli_validation_error_exits_2(tmp_path):
    d = copy_domain(tmp_path)
    (d / "domain.yaml").write_text((d / "domain.yaml").read_text() + "colour: red\n")
    r = vxp("solve", "--domain-path", tmp_path / "doms", "--domain", "mine")
    assert r.returncode == 2 and "unknown key 'colour'" in r.stderr and "Traceback" not in r.stderr


def test_encoding_syntax_error_names_file_and_line(tmp_path):
    d = copy_domain(tmp_path)
    (d / "broken.lp").write_text("% fine\nfoo(X) :- bar(X)\n")
    y = (d / "domain.yaml").read_text().replace("  - beliefs/noise\n", "  - beliefs/noise\n  - broken.lp\n")
    (d / "domain.yaml").write_text(y)
    r = vxp("solve", "--domain-path", tmp_path / "doms", "--domain", "mine")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "broken.lp:" in r.stderr and "syntax error" in r.stderr


def test_unsatisfiable_program_names_what_cannot_be_explained(tmp_path):
    d = copy_domain(tmp_path)
    (d / "strict.lp").write_text(":- happens(appears(T,F)).\n:- happens(vanishes(T,F)).\n"
                                 ":- happens(noise(T)).\n")
    y = (d / "domain.yaml").read_text().replace("  - beliefs/noise\n", "  - beliefs/noise\n  - strict.lp\n")
    (d / "domain.yaml").write_text(y)
    r = vxp("solve", "--domain-path", tmp_path / "doms", "--domain", "mine")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "nothing can explain the" in r.stderr and "of track" in r.stderr
    assert "UNSATISFIABLE" not in r.stderr


def test_new_domain_scaffold_runs_and_its_test_passes(tmp_path):
    r = vxp("new-domain", "shop", "--path", tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "shop" / "domain.yaml").is_file()
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        str(tmp_path / "shop" / "tests")], capture_output=True, text=True)
    assert r.returncode == 0 and "1 passed" in r.stdout, r.stdout + r.stderr
    r = vxp("solve", "--domain-path", tmp_path, "--domain", "shop")
    assert r.returncode == 0, r.stderr
    assert vxp("new-domain", "shop", "--path", tmp_path).returncode == 2


def test_query_answers_over_optimal_models():
    r = vxp("query", "occludes(A,B,C,T1,T2)", "--json")
    assert r.returncode == 0, r.stderr
    a = json.loads(r.stdout)
    assert a["columns"] == ["A", "B", "C", "T1", "T2"] and a["models"] >= 1
    expl = json.loads(vxp("solve", "--format", "json").stdout)
    want = sorted(x for x in expl["atoms"] if x.startswith("occludes("))
    got = sorted("occludes(%s)" % ",".join(v["values"]) for v in a["answers"] if v["holds_in"] == a["models"])
    assert got == want
    r = vxp("query", "long(T) :- track_len(T,N), N > 20, not noise(T).")
    assert r.returncode == 0 and "holds in" in r.stdout
    r = vxp("query", "occludes(A,B")
    assert r.returncode == 2 and "question" in r.stderr and "Traceback" not in r.stderr


def test_query_over_a_saved_explanation_answers_over_what_solve_chose(tmp_path):
    e = tmp_path / "e.json"
    assert vxp("solve", "--explanation", e, "--out", tmp_path / "r.txt").returncode == 0
    expl = json.loads(e.read_text())
    r = vxp("query", "--explanation", e, "noise(T)", "--json")
    assert r.returncode == 0, r.stderr
    a = json.loads(r.stdout)
    assert a["models"] == 1 + len(expl["alternatives"])
    chosen = sorted(int(x[6:-1]) for x in expl["atoms"] if x.startswith("noise("))
    assert chosen and set(chosen) <= {int(v["values"][0]) for v in a["answers"]}
    assert all(0 < v["holds_in"] <= a["models"] for v in a["answers"])
    # a rule over the shown atoms; a predicate the explanation does not hold is said so
    r = vxp("query", "--explanation", e, "many :- 3 < #count{T: noise(T)}.")
    assert r.returncode == 0 and r.stdout.startswith("yes" if len(chosen) > 3 else "no")
    r = vxp("query", "--explanation", e, "track_len(T,N)")
    assert r.returncode == 0 and "no answers" in r.stdout and "holds no atom of" in r.stderr
    # not an explanation, or a sequence as well: clear errors
    (tmp_path / "x.json").write_text("[1, 2]")
    r = vxp("query", "--explanation", tmp_path / "x.json", "noise(T)")
    assert r.returncode == 2 and "x.json" in r.stderr and "not an explanation" in r.stderr
    r = vxp("query", str(EXAMPLE), "noise(T)", "--explanation", e)
    assert r.returncode == 2 and "not both" in r.stderr


def test_domains_show_lists_modules_and_the_constants_a_domain_solves_with(tmp_path):
    r = vxp("domains", "--show", "pedestrians")
    assert r.returncode == 0, r.stderr
    assert "events/occludes_in_turn.lp" in r.stdout
    assert "  occlusion_cover = 50 *" in r.stdout and "  cost_in_turn = 1 *" in r.stdout
    # an encoding that does not parse: the file and line, exit 2, nothing on stdout
    mine = copy_domain(tmp_path)
    (mine / "bad.lp").write_text("ok.\nbroken( :- .\n")
    y = (mine / "domain.yaml").read_text().replace("modules:\n", "modules:\n  - bad.lp\n", 1)
    (mine / "domain.yaml").write_text(y)
    r = vxp("domains", "--domain-path", tmp_path / "doms", "--show", "mine")
    assert r.returncode == 2 and r.stdout == ""
    assert "bad.lp:2:" in r.stderr and "Traceback" not in r.stderr
