"""The front door for notebooks: ``import vxp; vxp.solve(...)``, as vxp's docstring shows."""

import subprocess
import sys

import pytest

import vxp
from helpers import EXAMPLE, ROOT


def test_solve_score_and_track_as_the_docstring_shows(monkeypatch):
    monkeypatch.chdir(ROOT)  # the docstring's paths are relative to a checkout
    code = vxp.__doc__.split("::", 1)[1].split("The stages load", 1)[0]
    scope: dict = {}
    exec(compile("\n".join(line[4:] for line in code.splitlines()), "vxp.__doc__", "exec"), scope)
    run, boxes = scope["run"], scope["boxes"]
    assert run.explanation.counts() and run.explanation.narrative()
    s = vxp.score(run)
    assert {"MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW"} <= set(s) and -100 < s["MOTA"] <= 100
    assert len(boxes) and set(boxes.ids) and len(run.corrected)
    with pytest.raises(TypeError, match="unknown override 'trackre'"):
        vxp.solve(EXAMPLE, trackre={"max_lost": 3})
    fewer = vxp.solve(EXAMPLE, tracker={"max_lost": 1})
    assert fewer.explanation.atoms != run.explanation.atoms


def test_import_vxp_loads_no_stage():
    r = subprocess.run([sys.executable, "-c", "import sys, vxp; print(sorted(m for m in sys.modules "
                        "if m.startswith(('vxp.', 'clingo', 'numpy', 'scipy', 'filterpy'))))"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stdout + r.stderr
