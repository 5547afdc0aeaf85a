"""Choose abduction's free parameters by a grid search with leave-one-sequence-out
cross-validation on the nine development sequences (14 sequence x detector runs: the five
MOT15 sequences with ACF and Faster R-CNN detections, the four MOT17 ones).

Every grid point solves every run once; then, for each sequence, the point that scores best
on the other eight (both detector runs of a sequence are held out together) is scored on it.
The cross-validated figure is those held-out runs combined (TrackEval); the in-sample figure
is the point best on all nine, which is what the domain keeps. Objective on a set of runs:
combined MOTA + IDF1 + HOTA, less, for every run, each point by which its MOTA or IDF1 falls
more than 0.5 below the tracker alone's (do no harm).

    python benchmarks/tune_cv.py [--jobs 2]   # writes benchmarks/results/tune_cv.json
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import pickle
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from common import DATA, RESULTS, RUNS, cross_validate, need, write_json
from common import run_key as key

#: abduction's free parameters (domain YAML section.key) and the values tried
GRID = {
    "evidence.detection_weight": [0.3, 0.7],
    "evidence.tracker_weight": [0.0, 4.0],
    "facts.split_gaps": [0, 3],
    "facts.split_encounters": [0.0, 0.3],
    "facts.max_links_per_track": [4, 8],
}
CACHE = RESULTS / "cache" / "tune_cv"


def apply(domain, params: dict):
    for k, v in params.items():
        section, name = k.split(".")
        getattr(domain, section)[name] = v
    return domain


def solve_run(args):
    """One run at one grid point (None: the tracker alone): its raw TrackEval results."""
    run, params = args
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence, track_only, tracker_config
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw

    seq = read_sequence(DATA / run[0], run[1])
    d = get_domain("pedestrians")
    rows = track_only(seq, tracker_config(d)) if params is None else \
        solve_sequence(seq, apply(d, params)).corrected
    return evaluate_raw(key(run), seq.gt, rows, seq.info.length)


def cached(pool, params: dict | None) -> dict:
    """Every run's raw results at ``params`` (cached on disk by the point and vxp's code)."""
    name = "track" if params is None else "_".join(f"{k}={v}" for k, v in sorted(params.items()))
    path = CACHE / f"{name}.pkl"
    if path.is_file():
        return pickle.loads(path.read_bytes())
    raws = dict(zip([key(r) for r in RUNS], pool.map(solve_run, [(r, params) for r in RUNS])))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(pickle.dumps(raws))
    return raws


def scores(raws: dict) -> dict:
    from vxp.scoring import combine

    v = combine(raws).values
    return {k: round(float(v[k]), 2) for k in ("MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW")}


def objective(raws: dict, track: dict) -> float:
    from vxp.scoring import combine

    c = combine(raws).values
    harm = 0.0
    for k, r in raws.items():
        s, t = combine({k: r}).values, combine({k: track[k]}).values
        harm += sum(max(0.0, t[m] - s[m] - 0.5) for m in ("MOTA", "IDF1"))
    return c["MOTA"] + c["IDF1"] + c["HOTA"] - harm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "tune_cv.json"))
    ap.add_argument("--fresh", action="store_true", help="ignore the cache of earlier runs")
    args = ap.parse_args()
    need(DATA / "mot15")
    need(DATA / "mot17")
    if args.fresh and CACHE.exists():
        for p in CACHE.iterdir():
            p.unlink()
    names = list(GRID)
    points = [dict(zip(names, v)) for v in itertools.product(*GRID.values())]
    t0 = time.time()
    with ProcessPoolExecutor(args.jobs) as pool:
        track = cached(pool, None)
        table = []
        for n, p in enumerate(points, 1):
            table.append((p, cached(pool, p)))
            print(f"[{n}/{len(points)}] {p}: {scores(table[-1][1])} ({time.time() - t0:.0f} s)",
                  file=sys.stderr, flush=True)
    folds, held, best, raws = cross_validate(
        table, lambda r, keys: objective({k: r[k] for k in keys}, {k: track[k] for k in keys}))
    report = {
        "grid": GRID, "runs": [key(r) for r in RUNS], "seconds": round(time.time() - t0),
        "track": {"combined": scores(track), "runs": {k: scores({k: v}) for k, v in track.items()}},
        "cross_validated": {"combined": scores(held), "runs": {k: scores({k: v}) for k, v in held.items()},
                            "chosen": folds},
        "in_sample": {"params": best, "combined": scores(raws),
                      "runs": {k: scores({k: v}) for k, v in raws.items()}},
        "points": [{"params": p, "combined": scores(r), "objective": round(objective(r, track), 2)}
                   for p, r in table],
    }
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    write_json(args.out, report)
    print(json.dumps({k: report[k]["combined"] for k in ("track", "cross_validated", "in_sample")}))
    print("chosen on all nine:", best)


if __name__ == "__main__":
    main()
