"""Online against offline on the nine dev sequences (14 runs): ``vxp solve --online`` (the
stream explained as it arrives, decisions final after the default delay) beside ``vxp solve``
and ``vxp track``, per run and combined (TrackEval), with the time of each and the latency
of the online explainer's steps early and late in the stream. The domain's parameters were
chosen offline on these runs (benchmarks/tune_cv.py).

    python benchmarks/bench_online.py [--jobs 2]   # writes benchmarks/results/online.json
    python benchmarks/bench_online.py --latency 20000   # latency over a long stream only
                                                        # (online_latency.json)

The latency run streams a simulated scene of that many frames (one 1000-frame scene of 33
people, seed 7, over and over, so that every stretch holds the same work) and times each
block of 1000 frames: per-frame latency late in the stream against early (the second
block: the first also fills the estimates).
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


def latency(frames: int, out: str) -> None:
    import tempfile
    from pathlib import Path

    import numpy as np
    from bench_scaling import tiled

    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.windowing import OnlineExplainer

    with tempfile.TemporaryDirectory() as tmp:
        seq = read_sequence(tiled(frames, Path(tmp) / "stream", same=True))
    ox = OnlineExplainer(get_domain("pedestrians"), seq.info)
    order = np.argsort(seq.dets.frame, kind="stable")
    at = seq.dets.frame[order]
    blocks, t = [], time.perf_counter()
    for f in range(1, seq.info.length + 1):
        a, z = np.searchsorted(at, f), np.searchsorted(at, f, side="right")
        ox.push(f, seq.dets.subset(order[a:z]))
        if f % 1000 == 0:
            now = time.perf_counter()
            # seconds per 1000 frames are milliseconds per frame
            blocks.append({"frames": [f - 999, f], "ms_per_frame": round(now - t, 3)})
            t = now
            print(blocks[-1], flush=True)
    # the first block fills the scene (no one is there at frame 1): the second is "early"
    early, late = blocks[1]["ms_per_frame"], blocks[-1]["ms_per_frame"]
    write_json(out, {"frames": frames, "blocks": blocks, "early_ms_per_frame": early,
                     "late_ms_per_frame": late, "ratio": round(late / early, 3)})
    print(f"online latency: {early:.1f} ms/frame at frames 1001-2000, {late:.1f} at the last "
          f"1000 (x{late / early:.2f})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "online.json"))
    ap.add_argument("--latency", type=int, default=0, metavar="FRAMES",
                    help="only the latency over a simulated stream of FRAMES frames")
    args = ap.parse_args()
    if args.latency:
        latency(max(args.latency, 3000), str(RESULTS / "online_latency.json"))
        return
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
