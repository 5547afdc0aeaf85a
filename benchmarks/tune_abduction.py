"""Choose the pedestrians domain's cost constants and link gating by search, scored by
leave-one-sequence-out cross-validation on the MOT15 sequences.

Procedure (rerunnable, seeded):
1. random search: N points drawn from SPACE (constants) x FACTS (link gating), tracker fixed
   to the domain's (tuned by tune_tracker.py);
2. coordinate descent from the best point: each parameter in turn moved up and down a step,
   kept when the objective improves; two passes.
Each evaluation runs the pipeline as deployed (windowed abduction) on the five sequences, with
a 3 s limit per window: a point not solved to proven optimality in time loses, so the chosen
constants also keep the solver fast.
Objective: MOTA + IDF1 - IDSW_WEIGHT x IDSW of the five sequences combined (TrackEval), minus
REGRESSION_PENALTY per point by which a sequence's MOTA or IDF1 falls below tracking alone
(`vxp track`, the domain's tracker), an identity switch more than tracking alone counting
IDSW_WEIGHT points: abduction should do no harm on any sequence. For each held-out sequence
the best point on the other four is reported with its held-out scores.

    python benchmarks/tune_abduction.py [N] [DET]   # writes benchmarks/results/tune_abduction*.json
"""

from __future__ import annotations

import copy
import json
import random
import sys
import time

from common import MOT15, RESULTS, SEQS, need

from vxp.api import solve_sequence, track_only, tracker_config
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.scoring import combine, evaluate_raw

SPACE = {  # constant: (low, high, step)
    "cost_appears": (10, 150, 10),
    "cost_vanishes": (10, 150, 10),
    "cost_enters": (0, 40, 5),
    "cost_exits": (0, 40, 5),
    "cost_missing_det": (0, 40, 5),
    "cost_occludes": (0, 40, 5),
    "gap_detector": (0, 10, 1),
    "gap_occlusion": (0, 10, 1),
    "cost_velocity": (0, 60, 5),
    "cost_size": (0, 100, 10),
    "cost_position": (0, 60, 5),
    "cost_untracked": (0, 60, 5),
    "noise_per_frame": (1, 15, 1),
    "noise_len_cap": (5, 100, 5),
    "noise_conf_floor": (0, 1000, 100),
    "keep_conf": (0, 1000, 100),
    "keep_per_frame": (0, 20, 2),
    "border_margin": (5, 60, 5),
    "cost_unsure_alone": (0, 300, 20),
    "noise_confirmed": (0, 200, 20),
    "cost_scale_keep": (0, 30, 5),
    "scale_tolerance": (100, 400, 50),
    "cost_scale_noise": (0, 10, 1),
    "velocity_min_gap": (1, 10, 1),
}
FACTS = {  # structure: link gating (facts:) and the tracklets abduction starts from
    "facts.max_gap": [30, 60, 100],
    "facts.link_gate": [1.0, 1.5, 2.5],
    "abduction_tracker.confidence": ["rank", "mixture"],
    "abduction_tracker.min_conf": [0.3, 0.4, 0.5, 0.7, 0.9, 0.95],
    "abduction_tracker.max_lost": [15, 30, 60],
    "abduction_tracker.hits_to_confirm": [2, 3, 4],
    "abduction_tracker.low_conf": [0.0, 0.1],
    "facts.split_gaps": [0, 2, 3, 5, 8],
    "facts.split_encounters": [0.0, 0.3, 0.4],
    "abduction_tracker.leftovers": [False, True],
    "abduction_tracker.low_lost": [0, 5, 15],
}
#: per point lost for each point of MOTA or IDF1 a sequence falls below tracking alone
#: (issue 6 asks abduction to help on every sequence, not only on the sum)
REGRESSION_PENALTY = 2.0
#: an identity switch costs half a point (MOTA alone barely counts them, and they are what
#: linking fragments is for); one more than tracking alone on a sequence costs that again
IDSW_WEIGHT = 0.5


def ordered(c: dict) -> dict:
    """The paper's prior, kept by the search: an occlusion explains a gap more cheaply than a
    detector miss (no dearer per event, cheaper per unseen frame), so the explanation's causes
    stay meaningful while the objective only scores tracks."""
    c = dict(c)
    c["cost_occludes"] = min(c["cost_occludes"], c["cost_missing_det"])
    c["gap_detector"] = max(c["gap_detector"], 1)
    c["gap_occlusion"] = min(c["gap_occlusion"], c["gap_detector"] - 1)
    return c


def main() -> None:
    need(MOT15)
    n_random = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    det = sys.argv[2] if len(sys.argv) > 2 else "det/det.txt"
    rng = random.Random(2018)
    base = get_domain("pedestrians")
    seqs = {s: read_sequence(MOT15 / s, det) for s in SEQS}
    evaluated: list[tuple[dict, tuple, dict]] = []  # (constants, structure key, raw per sequence)

    def run(consts: dict, fkey: tuple) -> float:
        d = copy.deepcopy(base)
        for k, v in zip(FACTS, fkey):
            section, name = k.split(".")
            getattr(d, section)[name] = v
        d.constants.update(consts)
        d.solver.update(time_limit=3, max_models=1)
        raws = {}
        for s, q in seqs.items():
            run_ = solve_sequence(q, d)  # as deployed: windowed, committed decisions
            if not run_.explanation.proven_optimal:  # too hard in time: this point loses
                print(f"not solved in time on {s}: {consts} {fkey}", file=sys.stderr)
                return -1e9
            raws[s] = evaluate_raw(s, q.gt, run_.corrected, q.info.length)
        evaluated.append((dict(consts), fkey, raws))
        return objective(raws)

    alone = {}
    for s, q in seqs.items():
        alone[s] = combine({s: evaluate_raw(s, q.gt, track_only(q, tracker_config(base)), q.info.length)})

    def objective(raws: dict) -> float:
        c = combine(raws)
        worse = 0.0
        for s, r in raws.items():
            c_s = combine({s: r})
            worse += sum(max(0.0, alone[s][m] - c_s[m]) for m in ("MOTA", "IDF1"))
            worse += IDSW_WEIGHT * max(0, c_s["IDSW"] - alone[s]["IDSW"])
        return c["MOTA"] + c["IDF1"] - IDSW_WEIGHT * c["IDSW"] - REGRESSION_PENALTY * worse

    t0 = time.time()
    start = ordered({k: base.constants[k] for k in SPACE})
    fstart = tuple(getattr(base, k.split(".")[0]).get(k.split(".")[1], v[0]) for k, v in FACTS.items())
    best = (run(start, fstart), start, fstart)
    for _ in range(n_random):
        c = ordered({k: rng.randrange(lo, hi + 1, st) for k, (lo, hi, st) in SPACE.items()})
        f = tuple(rng.choice(v) for v in FACTS.values())
        score = run(c, f)
        if score > best[0]:
            best = (score, c, f)
            print(f"random: {score:.2f} {c} {f}", file=sys.stderr)
    for _ in range(2):  # coordinate descent
        for k, (lo, hi, st) in SPACE.items():
            for d in (-st, st, -2 * st, 2 * st):
                c = dict(best[1])
                c[k] = min(hi, max(lo, c[k] + d))
                c = ordered(c)
                if c == best[1]:
                    continue
                score = run(c, best[2])
                if score > best[0]:
                    best = (score, c, best[2])
                    print(f"descent: {score:.2f} {k}={c[k]}", file=sys.stderr)
                    break
        for i, (k, vals) in enumerate(FACTS.items()):
            for v in vals:
                f = list(best[2])
                f[i] = v
                if tuple(f) == best[2]:
                    continue
                score = run(best[1], tuple(f))
                if score > best[0]:
                    best = (score, best[1], tuple(f))
    elapsed = time.time() - t0

    folds = {}
    for held in SEQS:
        c, f, raws = max(evaluated, key=lambda e: objective({k: v for k, v in e[2].items() if k != held}))
        folds[held] = {"constants": c, "facts": dict(zip(FACTS, f)),
                       "held_out": combine({held: raws[held]}).values}
    c, f, raws = next(e for e in evaluated if e[0] == best[1] and e[1] == best[2])
    out = {"det": det, "objective": f"MOTA + IDF1 - {IDSW_WEIGHT} IDSW, combined, - {REGRESSION_PENALTY} x "
                                    f"per-sequence points below tracking alone (an extra IDSW: "
                                    f"{IDSW_WEIGHT})", "evaluations": len(evaluated),
           "seconds": elapsed, "best": {"constants": c, "facts": dict(zip(FACTS, f)),
                                        "combined": combine(raws).values,
                                        "per_sequence": {k: combine({k: v}).values for k, v in raws.items()}},
           "start": {"combined": combine(evaluated[0][2]).values},
           "cross_validation": folds}
    RESULTS.mkdir(exist_ok=True)
    name = "tune_abduction.json" if det == "det/det.txt" else f"tune_abduction_{det.split('/')[0]}.json"
    (RESULTS / name).write_text(json.dumps(out, indent=1))
    cb = out["best"]["combined"]
    print(json.dumps({"constants": c, "facts": dict(zip(FACTS, f))}))
    print(f"MOTA {cb['MOTA']:.1f} IDF1 {cb['IDF1']:.1f} IDSW {cb['IDSW']} after {len(evaluated)} evaluations")


if __name__ == "__main__":
    main()
