"""The nine dev sequences (14 runs) with the pedestrians domain as it is: ``vxp track`` and
``vxp solve`` side by side per run, combined and per detector group (TrackEval), with what
abduction took from the evidence (``vxp.benchmarking.error_analysis``: detections matching a
target in tracks called noise, links joining two targets and the frames they fill) and the
time of each. The domain's parameters were chosen on these runs (benchmarks/tune_cv.py):
these are in-sample figures; the cross-validated ones are in tune_cv.json.

    python benchmarks/bench_mot.py [--jobs 2]   # writes benchmarks/results/mot.json
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

from common import DATA, RESULTS, RUNS, need, run_key, write_json


def one(run):
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence, track_only, tracker_config
    from vxp.benchmarking import error_analysis
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw

    d = get_domain("pedestrians")
    seq = read_sequence(DATA / run[0], run[1])
    t0 = time.perf_counter()
    rows = track_only(seq, tracker_config(d))
    t1 = time.perf_counter()
    out = solve_sequence(seq, d)
    t2 = time.perf_counter()
    return (run_key(run), evaluate_raw(run_key(run), seq.gt, rows, seq.info.length),
            evaluate_raw(run_key(run), seq.gt, out.corrected, seq.info.length),
            {"track_s": round(t1 - t0, 2), "solve_s": round(t2 - t1, 2),
             "frames": seq.info.length, "events": out.explanation.counts(),
             "search": out.explanation.search, **error_analysis(out, seq.gt)})


def scores(raws: dict) -> dict:
    from vxp.scoring import combine

    v = combine(raws).values
    return {k: round(float(v[k]), 2) for k in ("MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "mot.json"))
    args = ap.parse_args()
    need(DATA / "mot15")
    need(DATA / "mot17")
    with ProcessPoolExecutor(args.jobs) as pool:
        res = list(pool.map(one, RUNS))
    track = {k: t for k, t, _, _ in res}
    solve = {k: s for k, _, s, _ in res}
    groups = {"MOT15 ACF": [k for k in track if k.startswith("mot15") and k.endswith(":det/det.txt")],
              "MOT15 Faster R-CNN": [k for k in track if "det_frcnn" in k],
              "MOT17": [k for k in track if k.startswith("mot17")]}
    report = {
        "combined": {"track": scores(track), "solve": scores(solve)},
        "groups": {g: {"track": scores({k: track[k] for k in ks}),
                       "solve": scores({k: solve[k] for k in ks})} for g, ks in groups.items()},
        "runs": {k: {"track": scores({k: track[k]}), "solve": scores({k: solve[k]}), **info}
                 for k, _, _, info in res},
    }
    write_json(args.out, report)
    print(json.dumps(report["combined"]))


if __name__ == "__main__":
    main()
