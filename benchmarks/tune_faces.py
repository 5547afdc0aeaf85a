"""Choose the faces domain's abduction tracker by grid search on simulated scenes (the only
faces data with ground truth for `belongs_to`).

Procedure (rerunnable, seeded): `vxp simulate --domain faces` scenes of 8 objects, 300 frames,
seeds 101-104 for the search; each grid point (abduction_tracker.hits_to_confirm x min_conf)
is scored by the mean frame-weighted `belongs_to` accuracy (as `vxp bench events` reports it);
the best point is then scored on seeds 14 (the events benchmark's scene) and 105-107, which
the search never saw.

    python benchmarks/tune_faces.py   # writes benchmarks/results/tune_faces.json
"""

from __future__ import annotations

import copy
import itertools
import json
import statistics
import sys
import tempfile
from pathlib import Path

from common import RESULTS
from vxp.api import solve_sequence
from vxp.benchmarking import score_events
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.simulation import SimConfig, simulate, write_scene

GRID = {"hits_to_confirm": [1, 2, 3], "min_conf": [0.1, 0.3, 0.5]}
SEARCH, HELD_OUT = (101, 102, 103, 104), (14, 105, 106, 107)


def accuracy(tmp: Path, seed: int, abduction_tracker: dict) -> float:
    cfg = SimConfig(domain="faces", seed=seed, frames=300, objects=8)
    p = tmp / f"faces-{seed}"
    if not p.exists():
        write_scene(simulate(cfg), cfg, p)
    d = copy.deepcopy(get_domain("faces"))
    d.abduction_tracker.update(abduction_tracker)
    run = solve_sequence(read_sequence(p), d)
    e = p / "expl.json"
    e.write_text(run.explanation.to_json())
    return score_events(p, e)["belongs_to"]["accuracy"]


def main() -> None:
    tmp = Path(tempfile.mkdtemp())
    base = dict(get_domain("faces").abduction_tracker)
    points = []
    for values in itertools.product(*GRID.values()):
        at = {**base, **dict(zip(GRID, values))}
        accs = [accuracy(tmp, s, at) for s in SEARCH]
        points.append({"abduction_tracker": at, "search_mean": statistics.mean(accs)})
        print(points[-1], file=sys.stderr)
    best = max(points, key=lambda p: p["search_mean"])
    held = {s: accuracy(tmp, s, best["abduction_tracker"]) for s in HELD_OUT}
    out = {"objective": "mean belongs_to accuracy, simulated faces seeds " + str(SEARCH),
           "points": points, "best": best, "held_out": held,
           "held_out_mean": statistics.mean(held.values())}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "tune_faces.json").write_text(json.dumps(out, indent=1))
    print(json.dumps({"best": best, "held_out": held}, indent=1))


if __name__ == "__main__":
    main()
