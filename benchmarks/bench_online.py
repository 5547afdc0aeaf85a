"""Online against offline on the nine dev sequences (14 runs): ``vxp solve --online`` (the
stream explained as it arrives, decisions final after the default delay) beside ``vxp solve``
and ``vxp track``, per run and combined (TrackEval), with the time of each and the latency
of the online explainer's steps early and late in the stream. The domain's parameters were
chosen offline on these runs (benchmarks/tune_cv.py).

    python benchmarks/bench_online.py [--jobs 2]   # writes benchmarks/results/online.json
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

from bench_mot import scores
from common import DATA, RESULTS, RUNS, need, run_key, write_json


def one(run):
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_online, solve_sequence, track_only, tracker_config
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw

    d = get_domain("pedestrians")
    seq = read_sequence(DATA / run[0], run[1])
    k = run_key(run)
    t0 = time.perf_counter()
    rows = track_only(seq, tracker_config(d))
    t1 = time.perf_counter()
    off = solve_sequence(seq, d)
    t2 = time.perf_counter()
    on = solve_online(seq, d)
    t3 = time.perf_counter()
    n = seq.info.length
    return (k, {name: evaluate_raw(k, seq.gt, r, n) for name, r in
                (("track", rows), ("solve", off.corrected), ("online", on.corrected))},
            {"frames": n, "track_s": round(t1 - t0, 2), "solve_s": round(t2 - t1, 2),
             "online_s": round(t3 - t2, 2), "online_ms_per_frame": round(1000 * (t3 - t2) / max(n, 1), 1)})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "online.json"))
    args = ap.parse_args()
    need(DATA / "mot15")
    need(DATA / "mot17")
    with ProcessPoolExecutor(args.jobs) as pool:
        res = list(pool.map(one, RUNS))
    names = ("track", "solve", "online")
    report = {
        "combined": {m: scores({k: raw[m] for k, raw, _ in res}) for m in names},
        "runs": {k: {**{m: scores({k: raw[m]}) for m in names}, **info} for k, raw, info in res},
    }
    write_json(args.out, report)
    print(json.dumps(report["combined"]))


if __name__ == "__main__":
    main()
