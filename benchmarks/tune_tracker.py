"""Choose the tracker's five free parameters by a grid search with leave-one-sequence-out
cross-validation on the nine development sequences (14 runs: the five MOT15 sequences with
ACF and Faster R-CNN detections, the four MOT17 ones).

Objective on a set of runs: combined MOTA + IDF1 + HOTA (TrackEval). For each sequence the
best point on the other eight (both detector runs of a sequence held out together) is scored
on it: the cross-validated figure; the point best on all nine is what the domain keeps.
Thresholds act on P(true | score) from each sequence's confidence mixture
(``vxp.confidence``), so the same numbers mean the same for every detector.

    python benchmarks/tune_tracker.py [--jobs 2]   # writes benchmarks/results/tune_tracker.json
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from common import DATA, RESULTS, RUNS, cross_validate, need, run_key, write_json

GRID = {
    "min_conf": [0.5, 0.6, 0.7, 0.8, 0.9],
    "low_conf": [0.0, 0.1],
    "hits_to_confirm": [2, 3, 4],
    "max_lost": [30, 60],
    "gate": [0.8, 0.9],
}


def one_run(run) -> list[dict]:
    """Every grid point's raw TrackEval results on one run (the sequence read once)."""
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import track_only, tracker_config
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw

    seq = read_sequence(DATA / run[0], run[1])
    base = get_domain("pedestrians").tracker
    out = []
    for values in itertools.product(*GRID.values()):
        cfg = tracker_config(None, {**base, **dict(zip(GRID, values))})
        out.append(evaluate_raw(run_key(run), seq.gt, track_only(seq, cfg), seq.info.length))
    return out


def main() -> None:
    from vxp.scoring import combine

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "tune_tracker.json"))
    args = ap.parse_args()
    need(DATA / "mot15")
    need(DATA / "mot17")
    points = [dict(zip(GRID, v)) for v in itertools.product(*GRID.values())]
    t0 = time.time()
    with ProcessPoolExecutor(args.jobs) as pool:
        per_run = dict(zip([run_key(r) for r in RUNS], pool.map(one_run, RUNS)))
    print(f"{len(points)} points x {len(RUNS)} runs in {time.time() - t0:.0f} s", file=sys.stderr)
    table = [(p, {k: per_run[k][n] for k in per_run}) for n, p in enumerate(points)]

    def objective(raws: dict) -> float:
        c = combine(raws).values
        return c["MOTA"] + c["IDF1"] + c["HOTA"]

    def scores(raws: dict) -> dict:
        v = combine(raws).values
        return {k: round(float(v[k]), 2) for k in ("MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW")}

    folds, held, best, raws = cross_validate(table, lambda r, keys: objective({k: r[k] for k in keys}))
    report = {"grid": GRID, "objective": "MOTA + IDF1 + HOTA, combined",
              "seconds": round(time.time() - t0),
              "cross_validated": {"combined": scores(held), "chosen": folds,
                                  "runs": {k: scores({k: v}) for k, v in held.items()}},
              "in_sample": {"params": best, "combined": scores(raws),
                            "runs": {k: scores({k: v}) for k, v in raws.items()}}}
    write_json(args.out, report)
    print(json.dumps({k: report[k]["combined"] for k in ("cross_validated", "in_sample")}))
    print("chosen on all nine:", best)


if __name__ == "__main__":
    main()
