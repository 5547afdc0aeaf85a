"""Choose the pedestrians tracker parameters by a grid search with leave-one-sequence-out
cross-validation on the MOT15 sequences (ACF detections).

Objective: MOTA + IDF1 over the training sequences combined (TrackEval). For each fold the best
grid point on four sequences is scored on the fifth (held-out figures); the parameter set
written to the results is the best on all five. Thresholds are on a per-sequence scale, so
the same numbers mean the same for ACF (unbounded) and Faster R-CNN (0..1) scores: confidence
ranks, or the probability of the detector's upper mode (``confidence: mixture``); the grid
tries both.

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
from vxp.scoring import combine, evaluate_raw
from vxp.tracking import TrackerConfig

GRID = {
    "confidence": ["rank", "mixture"],
    "min_conf": [0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95],
    "low_conf": [0.0, 0.1],
    "hits_to_confirm": [2, 3, 4],
    "max_lost": [30, 60],
    "gate": [0.8, 0.9],
}


def main() -> None:
    need(MOT15)
    det = sys.argv[1] if len(sys.argv) > 1 else "det/det.txt"
    seqs = {s: read_sequence(MOT15 / s, det) for s in SEQS}
    keys = list(GRID)
    table = []  # (params, {seq: raw TrackEval results})
    t0 = time.time()
    for values in itertools.product(*GRID.values()):
        params = dict(zip(keys, values))
        cfg = TrackerConfig(**params)
        table.append((params, {s: evaluate_raw(s, q.gt, track_only(q, cfg), q.info.length)
                               for s, q in seqs.items()}))
    print(f"{len(table)} grid points in {time.time() - t0:.0f} s", file=sys.stderr)

    def objective(raws: dict) -> float:
        c = combine(raws)
        return c["MOTA"] + c["IDF1"]

    folds = {}
    for held in SEQS:
        params, raws = max(table, key=lambda r: objective({k: v for k, v in r[1].items() if k != held}))
        folds[held] = {"params": params, "held_out": combine({held: raws[held]}).values}
    params, raws = max(table, key=lambda r: objective(r[1]))
    comb = combine(raws).values
    out = {"det": det, "objective": "MOTA + IDF1, combined", "grid": GRID,
           "best": {"params": params, "combined": comb,
                    "per_sequence": {k: combine({k: v}).values for k, v in raws.items()}},
           "cross_validation": folds}
    RESULTS.mkdir(exist_ok=True)
    name = "tune_tracker.json" if det == "det/det.txt" else "tune_tracker_" + det.split("/")[0] + ".json"
    (RESULTS / name).write_text(json.dumps(out, indent=1))
    print(json.dumps(out["best"]["params"]), f"MOTA {comb['MOTA']:.1f} IDF1 {comb['IDF1']:.1f}")


if __name__ == "__main__":
    main()
