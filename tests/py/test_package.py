"""A built wheel carries encodings/, domains/ and examples/, and vxp runs from it anywhere."""

import os
import subprocess
import sys
import zipfile

import pytest

from helpers import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out),
                        str(ROOT)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail("building the wheel failed:\n" + r.stderr[-3000:])
    [whl] = out.glob("vxp-*.whl")
    return whl


def test_wheel_contains_encodings_and_domains(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert "vxp/encodings/core/hypotheses.lp" in names
    assert "vxp/domains/pedestrians/domain.yaml" in names
    assert "vxp/examples/TUD-Campus/det/det.txt" in names
    assert "vxp/templates/report.html.j2" in names  # the report's template


def test_installed_wheel_runs_from_another_folder(wheel, tmp_path):
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                        str(target), str(wheel)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    env = dict(os.environ, PYTHONPATH=str(target))
    work = tmp_path / "elsewhere"
    work.mkdir()
    r = subprocess.run([sys.executable, "-c", "import vxp.domains as d; print(d.ENCODINGS)"],
                       capture_output=True, text=True, cwd=work, env=env)
    assert r.returncode == 0 and str(target) in r.stdout, r.stdout + r.stderr
    r = subprocess.run([sys.executable, "-m", "vxp", "solve", "--out", "r.txt"], capture_output=True,
                       text=True, cwd=work, env=env)
    assert r.returncode == 0, r.stderr
    assert (work / "r.txt").read_text().strip()


def test_docs_are_generated_from_their_sources():
    # docs/encodings.md from the encodings' %*! blocks, docs/figures.md and the README's
    # table from benchmarks/results: a change to either without `python docs/make.py` fails
    import subprocess
    import sys

    r = subprocess.run([sys.executable, str(ROOT / "docs" / "make.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_stages_import_one_way_with_no_cycle_even_through_lazy_imports():
    import ast

    graph: dict[str, set[str]] = {}
    for f in (ROOT / "vxp").glob("*.py"):
        deps = set()
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("vxp."):
                deps.add(node.module.split(".")[1])
            elif isinstance(node, ast.ImportFrom) and node.module == "vxp":
                deps.update(a.name for a in node.names if (ROOT / "vxp" / f"{a.name}.py").is_file())
            elif isinstance(node, ast.Import):
                deps.update(a.name.split(".")[1] for a in node.names if a.name.startswith("vxp."))
        graph[f.stem] = deps - {f.stem, "__main__"}
    done: set[str] = set()

    def visit(m: str, path: tuple) -> None:
        assert m not in path, "import cycle: " + " -> ".join(path[path.index(m):] + (m,))
        if m in done:
            return
        for n in graph.get(m, ()):
            visit(n, path + (m,))
        done.add(m)

    for m in graph:
        visit(m, ())
