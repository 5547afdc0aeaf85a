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
block: the first also fills the estimates), on the clock and in this process's CPU time
(which other work on the machine moves less), with the windows' mean size (tracks, ground
rules), which says whether the work itself grew.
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
    blocks, t, c, seen = [], time.perf_counter(), time.process_time(), 0
    for f in range(1, seq.info.length + 1):
        a, z = np.searchsorted(at, f), np.searchsorted(at, f, side="right")
        ox.push(f, seq.dets.subset(order[a:z]))
        if f % 1000 == 0:
            now, cpu = time.perf_counter(), time.process_time()
            # the windows solved in the block: their size says whether the work grew (the
            # clock also moves with what else the machine does)
            ws = ox.committer.infos[seen:]
            seen = len(ox.committer.infos)
            # seconds per 1000 frames are milliseconds per frame
            blocks.append({"frames": [f - 999, f], "ms_per_frame": round(now - t, 3),
                           "cpu_ms_per_frame": round(cpu - c, 3),
                           "tracks_per_window": round(float(np.mean([w["tracks"] for w in ws])), 1)
                           if ws else 0.0,
                           "rules_per_window": round(float(np.mean([w["rules"] or 0 for w in ws])))
                           if ws else 0})
            t, c = now, cpu
            print(blocks[-1], flush=True)
    # the first block fills the scene (no one is there at frame 1): the second is "early"
    e, z = blocks[1], blocks[-1]
    write_json(out, {"frames": frames, "blocks": blocks, "early_ms_per_frame": e["ms_per_frame"],
                     "late_ms_per_frame": z["ms_per_frame"],
                     "ratio": round(z["ms_per_frame"] / e["ms_per_frame"], 3),
                     "early_cpu_ms_per_frame": e["cpu_ms_per_frame"],
                     "late_cpu_ms_per_frame": z["cpu_ms_per_frame"],
                     "cpu_ratio": round(z["cpu_ms_per_frame"] / e["cpu_ms_per_frame"], 3),
                     "rules_ratio": round(z["rules_per_window"] / max(e["rules_per_window"], 1), 3)})
    print(f"online latency: {e['ms_per_frame']:.1f} ms/frame at frames 1001-2000, "
          f"{z['ms_per_frame']:.1f} at the last 1000 (x{z['ms_per_frame'] / e['ms_per_frame']:.2f}); "
          f"CPU {e['cpu_ms_per_frame']:.1f} -> {z['cpu_ms_per_frame']:.1f}; rules a window "
          f"{e['rules_per_window']} -> {z['rules_per_window']}")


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
