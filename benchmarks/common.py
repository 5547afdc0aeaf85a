"""Shared helpers for the benchmarks: where the data is, how to skip without it."""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("VXP_DATA", ROOT.parent / "shared" / "data"))
MOT15 = DATA / "mot15"
SEQS = ["Venice-2", "TUD-Campus", "TUD-Stadtmitte", "PETS09-S2L1", "KITTI-13"]
RESULTS = ROOT / "benchmarks" / "results"
#: the development runs: (sequence folder under DATA, detection file): the five MOT15
#: sequences with ACF and Faster R-CNN detections, the four MOT17 ones with theirs
RUNS = ([(f"mot15/{s}", d) for s in SEQS for d in ("det/det.txt", "det_frcnn/det.txt")]
        + [(f"mot17/{s}", "det/det.txt") for s in ("MOT17-02", "MOT17-04", "MOT17-11", "MOT17-13")])


def write_json(path: str | Path, report: dict) -> None:
    """A results file, replaced whole or not at all (vxp's own atomic write)."""
    import json

    from vxp.files import atomic_write

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(path) as fh:
        json.dump(report, fh, indent=1)


def run_key(run) -> str:
    return f"{run[0]}:{run[1]}"


def cross_validate(table: list, score) -> tuple[dict, dict, object, dict]:
    """The tuning protocol, once for every tuner: leave one sequence out (both detector runs
    of a sequence together). ``table``: [(point, {run key: raw})]; ``score(raws, keys)``: the
    objective of a point's raws over those runs. Returns the point chosen for each held-out
    sequence, the held-out runs' raws under it, and the point best on all runs with its raws."""
    folds, held = {}, {}
    for s in sorted({r[0] for r in RUNS}):
        train = [run_key(r) for r in RUNS if r[0] != s]
        best, raws = max(table, key=lambda pr: score(pr[1], train))
        folds[s] = best
        held.update({run_key(r): raws[run_key(r)] for r in RUNS if r[0] == s})
    every = [run_key(r) for r in RUNS]
    best, raws = max(table, key=lambda pr: score(pr[1], every))
    return folds, held, best, raws


def need(path: Path) -> None:
    """Exit 0 with a note when a data folder is absent (benchmarks skip cleanly)."""
    if not path.exists():
        print(f"skipped: {path} not found (set VXP_DATA to the shared data folder)")
        sys.exit(0)


def domain_variant(name: str, modules=(), without=(), facts: dict | None = None):
    """A built-in domain with encoding modules added (``"beliefs/seen_at_end"``) or left out,
    and fact settings changed: the variants the benchmarks compare with the domain as it is."""
    from vxp.domains import ENCODINGS, get_domain

    d = get_domain(name)
    drop = {ENCODINGS / f"{m}.lp" for m in without}
    d.modules = [m for m in d.modules if m not in drop] + [ENCODINGS / f"{m}.lp" for m in modules]
    d.facts.update(facts or {})
    return d
