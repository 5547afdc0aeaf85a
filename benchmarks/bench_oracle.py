"""How much any explanation of these detections could gain: the dev runs' ceiling.

Abduction may drop detections (noise), join tracks (same_object) and draw the boxes of a gap
between them; it never adds a box the detector did not see outside a gap. So the best it can
do on a run is the *oracle* below, which uses the ground truth: every detection matching a
target (IoU >= 0.5, one to one per frame) kept under that target's identity, every other one
dropped, and each target's gaps up to ``facts.max_gap`` frames drawn linearly, as corrected
tracks draw them. Its score against ``vxp track`` and ``vxp solve`` (benchmarks/results/
mot.json) says how much headroom the detections leave, per run and combined (TrackEval).
"Perfect links, no gaps drawn" is reported too: what drawing the gaps is worth. And where
``vxp solve`` falls short of it (``shortfall``): the target boxes in the oracle's gaps that
its corrected tracks miss, by why (both detections around the gap left out, one of them, both
kept but in different objects: a link missed, or in one object with the gap not drawn), and
the target's detections it leaves out altogether.

    python benchmarks/bench_oracle.py   # writes benchmarks/results/oracle.json
"""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from common import DATA, RESULTS, RUNS, need, run_key, write_json


def matched_ids(seq) -> np.ndarray:
    """Each detection's target id (one to one per frame, IoU >= 0.5, Hungarian), else -1."""
    from scipy.optimize import linear_sum_assignment

    from vxp.benchmarking import targets
    from vxp.geometry import iou_matrix

    gt, dets = targets(seq.gt), seq.dets
    ids = np.full(len(dets), -1, np.int64)
    for f in np.unique(dets.frame):
        d = np.flatnonzero(dets.frame == f)
        g = np.flatnonzero(gt.frame == f)
        if not len(g):
            continue
        iou = iou_matrix(dets.box[d].astype(float), gt.box[g].astype(float))
        r, c = linear_sum_assignment(-iou)
        ok = iou[r, c] >= 0.5
        ids[d[r[ok]]] = gt.ids[g[c[ok]]]
    return ids


def shortfall(seq, ids: np.ndarray, run, max_gap: int) -> dict:
    """Where ``run`` (a solve) misses what the oracle has (see the module's doc); of the
    target detections it leaves out, how many the tracker had left (its leftover tracklets)."""
    from vxp.benchmarking import _GroundTruth, targets

    # whose box a result row shows, asked of the corrected tracks as of the truth
    gt, dets, cover = targets(seq.gt), seq.dets, _GroundTruth(run.corrected).at
    left = [k for k in np.flatnonzero(ids >= 0) if cover(int(dets.frame[k]), dets.box[k]) is None]
    leftover = np.zeros(len(dets), bool)
    for t in run.tracklets:
        if t.unsure:
            leftover[t.det_index[t.observed]] = True
    out = {"gap_boxes_filled": 0, "gap_both_ends_left_out": 0, "gap_one_end_left_out": 0,
           "gap_link_missed": 0, "gap_not_drawn": 0, "detections_left_out": len(left),
           "left_out_in_leftovers": int(leftover[left].sum()) if left else 0}
    for g in np.unique(ids[ids >= 0]):
        rows = np.flatnonzero(ids == g)
        rows = rows[np.argsort(dets.frame[rows], kind="stable")]
        mine = gt.ids == g
        gf, gb = gt.frame[mine], gt.box[mine]
        for ra, rb in zip(rows, rows[1:]):
            a, b = int(dets.frame[ra]), int(dets.frame[rb])
            if not 1 <= b - a - 1 <= max_gap:
                continue
            inside = (gf > a) & (gf < b)
            if not inside.any():
                continue
            ca, cb = cover(a, dets.box[ra]), cover(b, dets.box[rb])
            for f, box in zip(gf[inside], gb[inside]):
                if cover(int(f), box) is not None:
                    key = "gap_boxes_filled"
                elif ca is None and cb is None:
                    key = "gap_both_ends_left_out"
                elif ca is None or cb is None:
                    key = "gap_one_end_left_out"
                else:
                    key = "gap_not_drawn" if ca == cb else "gap_link_missed"
                out[key] += 1
    return out


def one(run):
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate_raw
    from vxp.tracking import tracklets_from_ids, tracklets_to_boxes

    seq = read_sequence(DATA / run[0], run[1])
    ids = matched_ids(seq)
    domain = get_domain("pedestrians")
    max_gap = int(domain.facts["max_gap"])
    out = {}
    for name, gap in (("oracle", max_gap), ("oracle_no_gaps", 0)):
        tl = tracklets_from_ids(seq.dets, ids, gap)
        out[name] = evaluate_raw(run_key(run), seq.gt, tracklets_to_boxes(tl), seq.info.length)
    out["shortfall"] = shortfall(seq, ids, solve_sequence(seq, domain), max_gap)
    return run_key(run), out


def main() -> None:
    need(DATA)
    from vxp.scoring import combine

    with ProcessPoolExecutor(2) as pool:
        results = dict(pool.map(one, RUNS))
    mot = json.loads((RESULTS / "mot.json").read_text())
    keys = ("MOTA", "IDF1", "HOTA", "FP", "FN", "IDSW")
    report: dict = {"combined": {}, "runs": {}}
    for name in ("oracle", "oracle_no_gaps"):
        c = combine({k: r[name] for k, r in results.items()}).values
        report["combined"][name] = {k: round(float(c[k]), 2) for k in keys}
    for which in ("track", "solve"):
        report["combined"][which] = {k: mot["combined"][which][k] for k in keys}
    for k, r in results.items():
        row = {}
        for name in ("oracle", "oracle_no_gaps"):
            v = combine({k: r[name]}).values
            row[name] = {m: round(float(v[m]), 2) for m in keys}
        for which in ("track", "solve"):
            row[which] = {m: mot["runs"][k][which][m] for m in keys}
        row["shortfall"] = r["shortfall"]
        report["runs"][k] = row
    c = report["combined"]
    report["headroom"] = {m: round(c["oracle"][m] - c["track"][m], 2) for m in ("MOTA", "IDF1", "HOTA")}
    report["gained"] = {m: round(c["solve"][m] - c["track"][m], 2) for m in ("MOTA", "IDF1", "HOTA")}
    report["shortfall"] = {key: sum(r["shortfall"][key] for r in results.values())
                           for key in next(iter(results.values()))["shortfall"]}
    write_json(RESULTS / "oracle.json", report)
    print("combined (MOTA / IDF1 / HOTA):")
    for name in ("track", "solve", "oracle_no_gaps", "oracle"):
        v = c[name]
        print(f"  {name:15s} {v['MOTA']:6.2f} {v['IDF1']:6.2f} {v['HOTA']:6.2f}")
    print("headroom over track", report["headroom"], "gained by solve", report["gained"])
    print("solve's shortfall, all runs:", report["shortfall"])
    for k, row in report["runs"].items():
        print(f"  {k:40s} track {row['track']['MOTA']:6.2f} {row['track']['IDF1']:6.2f}"
              f"  solve {row['solve']['MOTA']:6.2f} {row['solve']['IDF1']:6.2f}"
              f"  oracle {row['oracle']['MOTA']:6.2f} {row['oracle']['IDF1']:6.2f}")


if __name__ == "__main__":
    main()
