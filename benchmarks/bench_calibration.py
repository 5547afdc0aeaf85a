"""Are abduction's probabilities right? The estimates of each dev run set against its truth.

The costs are log-probabilities estimated per sequence without ground truth (``vxp.evidence``);
this benchmark uses the ground truth only to check them, on the 14 dev runs:

* ``detections``: a reliability table of P(true | score), as the solve uses it
  (``vxp.confidence.p_true``, the latent classes of the tracker's tracks): detections binned
  by their estimate, each bin's mean estimate beside the share that match a target (one to
  one per frame, IoU >= 0.5, as ``bench_oracle``) and the share that match any ground-truth
  row (MOT17's distractors too, which scoring ignores); ``ece``: the mean gap between
  estimate and target share, weighted by the bins' sizes.
* ``groups``: the same estimate and target share for the detections in the tracker's
  confirmed tracks and for the rest (tentative tracks, leftovers, detections no track took),
  and the latent classes' share of detections in real tracks (``share``) beside the share of
  all detections that match a target: whether the estimate is right overall but wrong in
  where it puts the real detections.
* ``tracks``: abduction's tracklets binned by their evidence (``evidence/2``, nats for "a real
  object" over "false detections"): how many, their observed boxes, the share of those boxes
  that match a target, and the share of the tracklets the solve calls noise. Calibrated
  evidence would put the target share near 0 in the lowest bins and near 1 in the highest.

    python benchmarks/bench_calibration.py   # writes benchmarks/results/calibration.json
"""

from __future__ import annotations

import re
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from bench_oracle import matched_ids

from common import DATA, RESULTS, RUNS, need, run_key, write_json

#: P(true) bins of the reliability table
P_EDGES = (0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0001)
#: evidence bins (nats) of the track table
EV_EDGES = (-np.inf, -10.0, -3.0, 0.0, 3.0, 10.0, np.inf)


def _any_gt(seq) -> np.ndarray:
    """Each detection: does it overlap some ground-truth row of its frame by IoU >= 0.5."""
    from vxp.geometry import iou_matrix

    dets, gt = seq.dets, seq.gt
    out = np.zeros(len(dets), bool)
    for f in np.unique(dets.frame):
        d, g = np.flatnonzero(dets.frame == f), np.flatnonzero(gt.frame == f)
        if len(g):
            out[d] = iou_matrix(dets.box[d].astype(float), gt.box[g].astype(float)).max(1) >= 0.5
    return out


def one(run):
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import prepare_facts, solve_sequence, track_for_abduction
    from vxp.confidence import p_true
    from vxp.domains import get_domain
    from vxp.evidence import true_share
    from vxp.observations import read_sequence

    seq = read_sequence(DATA / run[0], run[1])
    domain = get_domain("pedestrians")
    target = matched_ids(seq) >= 0
    anything = _any_gt(seq)
    tracked = track_for_abduction(seq, domain)
    est = p_true(seq.dets, true_share(tracked, seq.dets), tracked)
    detections = []
    for lo, hi in zip(P_EDGES, P_EDGES[1:]):
        s = (est >= lo) & (est < hi)
        if s.any():
            detections.append({"p": [lo, min(hi, 1.0)], "n": int(s.sum()),
                               "estimate": round(float(est[s].mean()), 3),
                               "target": round(float(target[s].mean()), 3),
                               "any_gt": round(float(anything[s].mean()), 3)})
    ece = sum(b["n"] * abs(b["estimate"] - b["target"]) for b in detections) / max(len(est), 1)
    confirmed = np.zeros(len(est), bool)
    for t in tracked:
        if t.confirmed and not t.unsure:
            k = t.det_index[t.observed]
            confirmed[k[k >= 0]] = True
    groups = {name: {"n": int(s.sum()), "estimate": round(float(est[s].mean()), 3) if s.any() else None,
                     "target": round(float(target[s].mean()), 3) if s.any() else None}
              for name, s in (("all", np.ones(len(est), bool)), ("confirmed", confirmed),
                              ("other", ~confirmed))}

    tracklets, facts = prepare_facts(seq, domain)
    evidence = {int(t): int(w) / 10 for t, w in re.findall(r"\bevidence\((\d+),(-?\d+)\)", facts.text)}
    noise = {b["trk"] for b in solve_sequence(seq, domain).explanation.beliefs
             if b["type"] == "noise"}
    rows = []
    for t in tracklets:
        k = t.det_index[t.observed]
        rows.append((evidence.get(t.id, 0.0), len(k), int(target[k].sum()), t.id in noise))
    ev = np.array([r[0] for r in rows])
    tracks = []
    for lo, hi in zip(EV_EDGES, EV_EDGES[1:]):
        s = [r for r, e in zip(rows, ev) if lo <= e < hi]
        if s:
            boxes = sum(r[1] for r in s)
            tracks.append({"nats": [None if np.isinf(lo) else lo, None if np.isinf(hi) else hi],
                           "tracklets": len(s), "boxes": boxes,
                           "target": round(sum(r[2] for r in s) / max(boxes, 1), 3),
                           "noise": round(sum(r[3] for r in s) / len(s), 3)})
    return run_key(run), {"ece": round(float(ece), 3), "detections": detections, "groups": groups,
                          "tracks": tracks}


def main() -> None:
    need(DATA)
    with ProcessPoolExecutor(2) as pool:
        runs = dict(pool.map(one, RUNS))
    write_json(RESULTS / "calibration.json", {"p_edges": list(P_EDGES), "runs": runs})
    for k, r in runs.items():
        low = [b for b in r["detections"] if b["p"][1] <= 0.5]
        n = sum(b["n"] for b in low)
        e = sum(b["n"] * b["estimate"] for b in low) / max(n, 1)
        m = sum(b["n"] * b["target"] for b in low) / max(n, 1)
        print(f"{k:40s} ece {r['ece']:.3f}  P(true) < 0.5: {n:5d} detections, "
              f"estimate {e:.2f}, targets {m:.2f}; outside confirmed tracks: estimate "
              f"{r['groups']['other']['estimate']}, targets {r['groups']['other']['target']}")


if __name__ == "__main__":
    main()
