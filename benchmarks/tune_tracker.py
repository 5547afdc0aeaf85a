"""Choose the pedestrians tracker parameters by a grid search with leave-one-sequence-out
cross-validation on the MOT15 sequences (ACF detections).

Objective: MOTA + IDF1 over the training sequences combined (TrackEval). For each fold the best
grid point on four sequences is scored on the fifth (held-out figures); the parameter set
written to the results is the best on all five. Thresholds are on per-sequence confidence
ranks, so the same numbers mean the same for ACF (unbounded) and Faster R-CNN (0..1) scores.

    python benchmarks/tune_tracker.py            # writes benchmarks/results/tune_tracker.json
"""

from __future__ import annotations

import itertools
import json
import sys
import time

from common import MOT15, RESULTS, SEQS, need

from vxp.api import track_only
from vxp.observations import read_sequence
from vxp.scoring import evaluate
from vxp.tracking import TrackerConfig

GRID = {
    "min_conf": [0.2, 0.3, 0.4, 0.5],
    "low_conf": [0.0, 0.1],
    "hits_to_confirm": [2, 3],
    "max_lost": [15, 30, 60],
    "gate": [0.7, 0.8],
    "write_bridged": [True, False],
}


def main() -> None:
    need(MOT15)
    det = sys.argv[1] if len(sys.argv) > 1 else "det/det.txt"
    seqs = {s: read_sequence(MOT15 / s, det) for s in SEQS}
    keys = list(GRID)
    table = []
    t0 = time.time()
    for values in itertools.product(*GRID.values()):
        params = dict(zip(keys, values))
        cfg = TrackerConfig(confidence="rank", **params)
        rows = [(s, q.gt, track_only(q, cfg), q.info.length) for s, q in seqs.items()]
        per, _ = evaluate(rows)
        table.append((params, rows, {p.name: p.values for p in per}))
    print(f"{len(table)} grid points in {time.time() - t0:.0f} s", file=sys.stderr)

    def score(rows) -> tuple[float, dict]:
        _, comb = evaluate(rows)
        return comb["MOTA"] + comb["IDF1"], comb.values

    folds = {}
    for held in SEQS:
        best = max(table, key=lambda r: score([x for x in r[1] if x[0] != held])[0])
        folds[held] = {"params": best[0], "held_out": best[2][held]}
    best = max(table, key=lambda r: score(r[1])[0])
    _, comb = score(best[1])
    out = {"det": det, "objective": "MOTA + IDF1, combined", "grid": GRID,
           "best": {"params": best[0], "combined": comb, "per_sequence": best[2]},
           "cross_validation": folds}
    RESULTS.mkdir(exist_ok=True)
    name = "tune_tracker.json" if det == "det/det.txt" else "tune_tracker_" + det.split("/")[0] + ".json"
    (RESULTS / name).write_text(json.dumps(out, indent=1))
    print(json.dumps(out["best"]["params"]), f"MOTA {comb['MOTA']:.1f} IDF1 {comb['IDF1']:.1f}")


if __name__ == "__main__":
    main()
