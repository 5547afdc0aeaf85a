"""Σ_trk figures (issue 2): `vxp track` with the pedestrians domain's parameters on the five
MOT15 sequences, scored combined with TrackEval, and the tracker's throughput (frames/s of
tracking alone, one process, best of 3).

    python benchmarks/bench_tracker.py [DET_REL_PATH]   # writes benchmarks/results/tracker*.json
"""

from __future__ import annotations

import json
import sys
import time

from common import MOT15, RESULTS, SEQS, need
from vxp.api import track_only, tracker_config
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.scoring import evaluate


def main() -> None:
    need(MOT15)
    det = sys.argv[1] if len(sys.argv) > 1 else "det/det.txt"
    cfg = tracker_config(get_domain("pedestrians"))
    seqs = [read_sequence(MOT15 / s, det) for s in SEQS]
    frames = sum(q.info.length for q in seqs)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        rows = [track_only(q, cfg) for q in seqs]
        best = min(best, time.perf_counter() - t0)
    per, comb = evaluate([(q.name, q.gt, r, q.info.length) for q, r in zip(seqs, rows)])
    keys = ("MOTA", "IDF1", "IDSW", "HOTA", "FP", "FN", "MOTP")
    out = {"det": det, "params": cfg.__dict__, "frames": frames, "seconds": best,
           "frames_per_second": frames / best,
           "combined": {k: comb[k] for k in keys},
           "per_sequence": {p.name: {k: p[k] for k in keys} for p in per}}
    RESULTS.mkdir(exist_ok=True)
    name = "tracker.json" if det == "det/det.txt" else f"tracker_{det.split('/')[0]}.json"
    (RESULTS / name).write_text(json.dumps(out, indent=1))
    print(f"{det}: MOTA {comb['MOTA']:.1f} IDF1 {comb['IDF1']:.1f} IDSW {comb['IDSW']} "
          f"at {frames / best:.0f} frames/s")


if __name__ == "__main__":
    main()
