"""Peers side by side: ByteTrack, OC-SORT and BoT-SORT (motion only) from roboflow's
``trackers`` package (Apache-2.0; the optional extra ``vxp[peers]``) on the same detections
as vxp, each tuned the way vxp's tracker is: a small grid of its own thresholds, chosen by
leave-one-sequence-out cross-validation on the nine dev sequences, gaps of at most
``INTERPOLATE`` frames filled linearly (as vxp's results are). Their thresholds act on
P(true | score) from each sequence's confidence mixture (``vxp.confidence``), the scale
vxp's own tracker reads, since ACF's scores are unbounded. Writes
``benchmarks/results/peers.json``; ``--over-bytetrack`` also explains and corrects
ByteTrack's output with ``vxp solve --tracks`` (``benchmarks/results/peers.json`` gets its
scores too).

    pip install -e '.[peers]'
    python benchmarks/bench_peers.py [--jobs 2] [--over-bytetrack]
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from common import DATA, RESULTS, RUNS, cross_validate, need, run_key, write_json

#: gaps (frames) in a peer's tracks filled linearly, as is usual for MOTChallenge entries
INTERPOLATE = 20
GRIDS = {
    "bytetrack": {"track_activation_threshold": [0.5, 0.7], "lost_track_buffer": [30, 60],
                  "minimum_iou_threshold": [0.1, 0.2]},
    "ocsort": {"high_conf_det_threshold": [0.5, 0.6], "lost_track_buffer": [30, 60],
               "minimum_iou_threshold": [0.2, 0.3]},
    "botsort": {"track_activation_threshold": [0.5, 0.7], "lost_track_buffer": [30, 60],
                "high_conf_det_threshold": [0.5, 0.6]},
}


def make(name: str, params: dict, fps: float):
    from trackers import ByteTrackTracker, OCSORTTracker
    from trackers.core.botsort.tracker import BoTSORTTracker

    if name == "bytetrack":
        return ByteTrackTracker(frame_rate=fps, **params)
    if name == "ocsort":
        return OCSORTTracker(frame_rate=fps, **params)
    return BoTSORTTracker(frame_rate=fps, enable_cmc=False, **params)  # motion only


def interpolate(frame: np.ndarray, ids: np.ndarray, box: np.ndarray, longest: int):
    """Each id's gaps of at most ``longest`` frames filled with boxes on the line between."""
    fr, ii, bb = [frame], [ids], [box]
    for i in np.unique(ids):
        m = np.flatnonzero(ids == i)
        m = m[np.argsort(frame[m])]
        for a, b in zip(m, m[1:]):
            n = int(frame[b] - frame[a] - 1)
            if 0 < n <= longest:
                w = (np.arange(1, n + 1) / (n + 1))[:, None]
                fr.append(np.arange(frame[a] + 1, frame[b]))
                ii.append(np.full(n, i))
                bb.append((1 - w) * box[a] + w * box[b])
    return np.concatenate(fr), np.concatenate(ii), np.concatenate(bb)


def track_run(args):
    """One peer at one grid point on one run: the result rows (frame, id, ltwh)."""
    import logging

    import supervision as sv

    logging.disable(logging.WARNING)
    from vxp.confidence import p_true
    from vxp.observations import read_sequence

    name, params, run = args
    seq = read_sequence(DATA / run[0], run[1])
    d = seq.dets
    p = p_true(d)
    tracker = make(name, params, seq.info.fps)
    rows = []
    order = np.argsort(d.frame, kind="stable")
    cuts = np.searchsorted(d.frame[order], np.arange(1, seq.info.length + 2))
    for f in range(1, seq.info.length + 1):
        idx = order[cuts[f - 1]:cuts[f]]
        xyxy = np.c_[d.box[idx, :2], d.box[idx, :2] + d.box[idx, 2:]].reshape(-1, 4)
        out = tracker.update(sv.Detections(xyxy=xyxy.astype(np.float32),
                                           confidence=p[idx].astype(np.float32)))
        keep = out.tracker_id >= 0 if out.tracker_id is not None else np.zeros(0, bool)
        for b, i in zip(out.xyxy[keep], out.tracker_id[keep]):
            rows.append((f, int(i), b[0], b[1], b[2] - b[0], b[3] - b[1]))
    return rows


def score(run, rows):
    from vxp.observations import Boxes, read_sequence
    from vxp.scoring import evaluate_raw

    seq = read_sequence(DATA / run[0], run[1])
    if rows:
        a = np.array(rows, float)
        f, i, b = interpolate(a[:, 0].astype(int), a[:, 1].astype(int), a[:, 2:6], INTERPOLATE)
    else:
        f, i, b = np.zeros(0, int), np.zeros(0, int), np.zeros((0, 4))
    res = Boxes(f.astype(np.int64), i.astype(np.int64), b, np.ones(len(f)),
                np.ones(len(f), np.int64), np.full(len(f), -1))
    return evaluate_raw(run_key(run), seq.gt, res, seq.info.length), res


def evaluate_point(args):
    name, params, run = args
    raw, _ = score(run, track_run((name, params, run)))
    return raw


def summary(raws: dict) -> dict:
    from vxp.scoring import combine

    v = combine(raws).values
    return {k: round(float(v[k]), 2) for k in ("MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW")}


def objective(raws: dict) -> float:
    from vxp.scoring import combine

    v = combine(raws).values
    return v["MOTA"] + v["IDF1"] + v["HOTA"]


def groups(keys) -> dict:
    """Combined scores per detector group (MOT15 ACF, MOT15 Faster R-CNN, MOT17)."""
    return {"MOT15 ACF": [k for k in keys if k.startswith("mot15") and k.endswith(":det/det.txt")],
            "MOT15 Faster R-CNN": [k for k in keys if "det_frcnn" in k],
            "MOT17": [k for k in keys if k.startswith("mot17")]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(RESULTS / "peers.json"))
    ap.add_argument("--over-bytetrack", action="store_true",
                    help="also explain and correct ByteTrack's output with vxp solve --tracks")
    args = ap.parse_args()
    need(DATA / "mot15")
    need(DATA / "mot17")
    try:
        import trackers  # noqa: F401
    except ImportError:
        print("skipped: the 'trackers' package is not installed (pip install -e '.[peers]')")
        return
    t0 = time.time()
    report: dict = {"interpolate": INTERPOLATE, "grids": GRIDS, "peers": {}}
    keys = [run_key(r) for r in RUNS]
    with ProcessPoolExecutor(args.jobs) as pool:
        for name, grid in GRIDS.items():
            points = [dict(zip(grid, v)) for v in itertools.product(*grid.values())]
            jobs = [(name, p, r) for p in points for r in RUNS]
            raws = list(pool.map(evaluate_point, jobs))
            table = [(p, {k: raws[n * len(RUNS) + m] for m, k in enumerate(keys)})
                     for n, p in enumerate(points)]
            chosen, held, best, rr = cross_validate(
                table, lambda r, keys: objective({k: r[k] for k in keys}))
            report["peers"][name] = {
                "cross_validated": {"combined": summary(held), "chosen": chosen,
                                    "groups": {g: summary({k: held[k] for k in ks})
                                               for g, ks in groups(keys).items()},
                                    "runs": {k: summary({k: v}) for k, v in held.items()}},
                "in_sample": {"params": best, "combined": summary(rr)}}
            print(name, report["peers"][name]["cross_validated"]["combined"], file=sys.stderr,
                  flush=True)
            if name == "bytetrack" and args.over_bytetrack:
                report["vxp_over_bytetrack"] = over_bytetrack(best)
    report["seconds"] = round(time.time() - t0)
    write_json(args.out, report)
    print(json.dumps({k: v["cross_validated"]["combined"] for k, v in report["peers"].items()}))


def over_bytetrack(params: dict) -> dict:
    """vxp solve --tracks over ByteTrack's output (its in-sample point) on every run; and
    ByteTrack's output with its boxes smoothed as vxp smooths its own (``vxp.smoothing``),
    so that what abduction adds shows apart from what the smoothing does."""
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence, with_tracks
    from vxp.domains import get_domain
    from vxp.evidence import camera_of
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw
    from vxp.smoothing import smooth_where_still

    d = get_domain("pedestrians")
    raws_bt, raws_sm, raws_vxp = {}, {}, {}
    for run in RUNS:
        rows = track_run(("bytetrack", params, run))
        raw, res = score(run, rows)
        raws_bt[run_key(run)] = raw
        seq = read_sequence(DATA / run[0], run[1])
        given_seq, tl = with_tracks(seq, d, res)
        # score() puts ByteTrack's own rows first, the interpolated ones after
        measured = np.arange(len(res)) < len(rows)
        smoothed, _ = smooth_where_still(res, measured, camera_of(tl, seq.dets, 1, seq.info.length))
        raws_sm[run_key(run)] = evaluate_raw(run_key(run), seq.gt, smoothed, seq.info.length)
        out = solve_sequence(given_seq, d, tracklets=tl)
        raws_vxp[run_key(run)] = evaluate_raw(run_key(run), seq.gt, out.corrected, seq.info.length)
    return {"bytetrack": summary(raws_bt), "bytetrack_smoothed": summary(raws_sm),
            "vxp_solve_tracks": summary(raws_vxp),
            "runs": {k: {"bytetrack": summary({k: raws_bt[k]}), "smoothed": summary({k: raws_sm[k]}),
                         "vxp": summary({k: raws_vxp[k]})} for k in raws_bt}}


if __name__ == "__main__":
    main()
