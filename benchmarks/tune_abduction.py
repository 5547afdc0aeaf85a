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

With several detection files (``det/det.txt,det_frcnn/det.txt``) every point is run on each
and the objectives are summed: one parameter set that must serve both detectors.

With ``--sim SEEDS`` the explanations are scored too: simulated pedestrian scenes of those
seeds (`vxp simulate` defaults: 20 objects, 600 frames, 10 % misses, 5 % false positives;
seeds apart from the benchmark's 11, 21, 31 and 12) add SIM_WEIGHT x 100 x the mean event F1
of enters, exits, occludes, missing_det and noise (`vxp bench events`), so that the costs
that make MOT15's tracks also have to give the right reasons on scenes whose truth is known.
``--refine`` skips the random search: coordinate descent from the domain's current point;
``--params a,b`` descends on those parameters only (a parameter added to the search later);
``--scan`` first tries every value of their grids one at a time (a descent from a value
whose neighbours score alike stops there). Each point is run once.

    python benchmarks/tune_abduction.py [N] [DET[,DET...]] [--sim 101,102,103] [--refine] [--params P,...] [--scan]
    # writes benchmarks/results/tune_abduction*.json
"""

from __future__ import annotations

import argparse
import copy
import json
import random
import sys
import tempfile
import time
from pathlib import Path

from common import MOT15, RESULTS, SEQS, need

from vxp.api import solve_sequence, track_only, tracker_config
from vxp.benchmarking import score_events
from vxp.domains import get_domain
from vxp.facts import FactConfig
from vxp.observations import read_sequence
from vxp.scoring import combine, evaluate_raw
from vxp.simulation import SimConfig, simulate, write_scene

SPACE = {  # constant: (low, high, step)
    "cost_appears": (10, 150, 10),
    "cost_vanishes": (10, 150, 10),
    "cost_enters": (0, 40, 5),
    "cost_exits": (0, 40, 5),
    "cost_missing_det": (0, 40, 5),
    # step 1: the onset cost of an occlusion trades against the gap costs' difference per
    # unseen frame (gap_detector - gap_occlusion, about 1), so the values that matter are small
    "cost_occludes": (0, 40, 1),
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
    "noise_confirmed": (0, 200, 20),
    "cost_scale_keep": (0, 30, 5),
    "scale_tolerance": (100, 400, 50),
    "cost_scale_noise": (0, 10, 1),
    "velocity_min_gap": (1, 10, 1),
    "cost_heading": (0, 40, 5),
    "ground_margin": (0, 20, 5),  # added later (events/occludes_ground), tune with --params
    "cost_in_turn": (0, 10, 1),  # added later (events/occludes_in_turn), tune with --params
    "velocity_slack": (0, 400, 50),  # added later (costs/motion), tune with --params
    "keep_cover": (0, 400, 50),  # added later (costs/noise, facts.track_cover), tune with --params
    # added later: the share of the hidden box an occluder must cover (events/occludes); the
    # simulator's definition is 50, but the facts estimate it from one tracked occluder's
    # jittered boxes against the interpolated hidden box
    "occlusion_cover": (30, 60, 5),
}
FACTS = {  # structure: link gating (facts:) and the tracklets abduction starts from
    "facts.max_gap": [30, 45, 60, 100],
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
    # added later (tune with --params): a track observed fewer frames has no velocity fact,
    # so its links pay no velocity change measured on a few jittered boxes
    "facts.min_velocity_frames": [3, 4, 5, 6, 8],
    # added later: the occluder may be unseen itself for this many frames the tracker bridged
    "facts.occluder_gaps": [0, 5, 10, 15],
    # added later: the abduction tracker's gate (1 - IoU) and its filling of bridged gaps
    # with the detections left on their interpolated path (0: off)
    "abduction_tracker.gate": [0.7, 0.8, 0.9],
    "abduction_tracker.refill_gaps": [0.0, 0.3, 0.5],
    # added later: occluder pairs for events/occludes_in_turn (off: no
    # occlusion in turn is ever a candidate)
    "facts.occluder_pairs": [False, True],
    # added later: tentative tracks compete for detections in the first round at this extra
    # cost (None: ByteTrack's order, they get what the confirmed tracks leave)
    "abduction_tracker.tentative_penalty": [None, 0.0, 0.1, 0.2, 0.3],
    # added later: the scale of track_conf/2 (per-sequence ranks; or the detector's upper
    # mode's probability, which does not call the lowest tenth unsure whatever it holds)
    "facts.confidence": ["rank", "mixture"],
    # added later: links across gaps longer than max_gap where an occluder meets the hidden
    # path at every frame (values up to max_gap: none)
    "facts.occluded_max_gap": [0, 60, 90, 120],
    # added later: an occluder whose tracker track was continued by the hidden object's own
    # later track is the occluder up to there, held at its last box this many frames
    "facts.occluder_handover": [0, 1, 3, 5],
    # added later: cut a track where its boxes jump off the path its motion predicts, by
    # less than this IoU, and stay there (0: never)
    "facts.split_jumps": [0.0, 0.2, 0.25, 0.3, 0.35, 0.4],
}
#: per point lost for each point of MOTA or IDF1 a sequence falls below tracking alone
#: (issue 6 asks abduction to help on every sequence, not only on the sum)
REGRESSION_PENALTY = 2.0
#: an identity switch costs half a point (MOTA alone barely counts them, and they are what
#: linking fragments is for); one more than tracking alone on a sequence costs that again
IDSW_WEIGHT = 0.5
#: weight of the simulated scenes' mean event F1 (x 100): 0.01 of mean F1 is worth as much as
#: one point of MOTA on the five sequences
SIM_WEIGHT = 1.0
SIM_TYPES = ("enters", "exits", "occludes", "missing_det", "noise")


def ordered(c: dict) -> dict:
    """The paper's prior, kept by the search: "missing detections caused by an occlusion are
    more likely to be longer (and therefore have a lower cost), than missing detections caused
    by the detector": an occluded frame is cheaper than a missed one, so the explanation's
    causes stay meaningful while the objective only scores tracks. The onset of an occlusion
    may cost more than a detector's miss (an earlier version of this search forbade it): a
    one-frame gap beside another person is a miss far more often than an occlusion (the
    tuning scenes 101-103: 9 of 97 occlusions hide their object one frame, 1045 of 1147
    misses do)."""
    c = dict(c)
    c["gap_detector"] = max(c["gap_detector"], 1)
    c["gap_occlusion"] = min(c["gap_occlusion"], c["gap_detector"] - 1)
    return c


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n_random", nargs="?", type=int, default=80)
    ap.add_argument("dets", nargs="?", default="det/det.txt")
    ap.add_argument("--sim", default="", help="seeds of simulated scenes scored for events")
    ap.add_argument("--refine", action="store_true", help="no random search")
    ap.add_argument("--params", default="", help="descend on these parameters only (comma list)")
    ap.add_argument("--time-limit", type=float, default=3.0,
                    help="seconds a window may take to prove optimal; a point that needs more loses "
                         "(so chosen constants keep solving fast; raise it on a slower machine, where "
                         "the current point itself may not make 3 s)")
    ap.add_argument("--start", action="append", default=[], metavar="KEY=VALUE",
                    help="start from the domain's point with this parameter changed (repeatable)")
    ap.add_argument("--scan", action="store_true",
                    help="with --params: first try every value of their grids, one at a time")
    args = ap.parse_args()
    need(MOT15)
    n_random = 0 if args.refine else args.n_random
    only = set(filter(None, args.params.split(",")))
    dets = args.dets.split(",")
    rng = random.Random(2018)
    base = get_domain("pedestrians")
    seqs = {(det, s): read_sequence(MOT15 / s, det) for det in dets for s in SEQS}
    tmp = Path(tempfile.mkdtemp())
    sims = {}
    for seed in [int(x) for x in args.sim.split(",") if x]:
        cfg = SimConfig(seed=seed, frames=600, objects=20)
        sims[seed] = write_scene(simulate(cfg), cfg, tmp / f"sim-{seed}")
    evaluated: list[tuple[dict, tuple, dict]] = []  # (constants, structure key, raw per sequence)
    events: dict[tuple, dict] = {}  # point -> seed -> F1 per type

    scores: dict[tuple, float] = {}  # point -> objective: a point is run once

    def run(consts: dict, fkey: tuple) -> float:
        if point_key(consts, fkey) not in scores:
            scores[point_key(consts, fkey)] = evaluate(consts, fkey)
        return scores[point_key(consts, fkey)]

    def evaluate(consts: dict, fkey: tuple) -> float:
        d = copy.deepcopy(base)
        for k, v in zip(FACTS, fkey):
            section, name = k.split(".")
            getattr(d, section)[name] = v
        d.constants.update(consts)
        d.solver.update(time_limit=args.time_limit, max_models=1)
        raws = {}
        for key, q in seqs.items():
            run_ = solve_sequence(q, d)  # as deployed: windowed, committed decisions
            if not run_.explanation.proven_optimal:  # too hard in time: this point loses
                print(f"not solved in time on {key}: {consts} {fkey}", file=sys.stderr)
                return -1e9
            raws[key] = evaluate_raw(key[1], q.gt, run_.corrected, q.info.length)
        f1 = {}
        for seed, path in sims.items():
            run_ = solve_sequence(read_sequence(path), d)
            (path / "expl.json").write_text(run_.explanation.to_json())
            ev = score_events(path, path / "expl.json")
            f1[seed] = {t: ev[t]["f1"] if t in ev else 0.0 for t in SIM_TYPES}
        evaluated.append((dict(consts), fkey, raws))
        events[point_key(consts, fkey)] = f1
        score = objective(raws) + sim_objective(f1)
        print(f"[{len(evaluated)}] {score:.2f} (sim {sim_objective(f1):.2f})", file=sys.stderr, flush=True)
        return score

    alone = {}
    for key, q in seqs.items():
        alone[key] = combine({key[1]: evaluate_raw(key[1], q.gt, track_only(q, tracker_config(base)),
                                                   q.info.length)})

    def objective(raws: dict) -> float:
        total = 0.0
        for det in {k[0] for k in raws}:
            c = combine({k[1]: r for k, r in raws.items() if k[0] == det})
            worse = 0.0
            for k, r in raws.items():
                if k[0] != det:
                    continue
                c_s = combine({k[1]: r})
                worse += sum(max(0.0, alone[k][m] - c_s[m]) for m in ("MOTA", "IDF1"))
                worse += IDSW_WEIGHT * max(0, c_s["IDSW"] - alone[k]["IDSW"])
            total += c["MOTA"] + c["IDF1"] - IDSW_WEIGHT * c["IDSW"] - REGRESSION_PENALTY * worse
        return total

    def sim_objective(f1: dict) -> float:
        if not f1:
            return 0.0
        return SIM_WEIGHT * 100 * sum(sum(v.values()) / len(v) for v in f1.values()) / len(f1)

    t0 = time.time()
    # the constants the domain solves with: its own over its encodings' #const defaults
    # (a constant in no loaded module starts at the low end of its range)
    const = base.effective_constants()
    start = ordered({k: const.get(k, lo) for k, (lo, _, _) in SPACE.items()})
    # the structure the domain runs with: its settings over the defaults (the abduction
    # tracker's over the tracker's), not only what its YAML spells out
    effective = {"facts": FactConfig.from_dict(base.facts),
                 "abduction_tracker": tracker_config(base, base.abduction_tracker)}
    fstart = tuple(getattr(effective[k.split(".")[0]], k.split(".")[1]) for k in FACTS)
    for item in args.start:  # search from another point: KEY=VALUE, a value of KEY's grid
        k, _, v = item.partition("=")
        grid = [g for g in FACTS.get(k, []) if str(g) == v]
        if k in SPACE:
            start = ordered({**start, k: int(v)})
        elif grid:
            i = list(FACTS).index(k)
            fstart = fstart[:i] + (grid[0],) + fstart[i + 1:]
        else:
            ap.error(f"--start {item}: not a parameter of the space, or not a value of its grid")
    best = (run(start, fstart), start, fstart)
    for _ in range(n_random):
        c = ordered({k: rng.randrange(lo, hi + 1, st) for k, (lo, hi, st) in SPACE.items()})
        f = tuple(rng.choice(v) for v in FACTS.values())
        score = run(c, f)
        if score > best[0]:
            best = (score, c, f)
            print(f"random: {score:.2f} {c} {f}", file=sys.stderr)
    if args.scan:  # each parameter's whole grid from the start: descent stops on a plateau
        for k in sorted(only):
            if k in SPACE:
                lo, hi, st = SPACE[k]
                points = [(v, ordered({**best[1], k: v}), best[2]) for v in range(lo, hi + 1, st)]
            else:
                i = list(FACTS).index(k)
                points = [(v, best[1], best[2][:i] + (v,) + best[2][i + 1:]) for v in FACTS[k]]
            for v, c, f in points:
                score = run(c, f)
                if score > best[0]:
                    best = (score, c, f)
                    print(f"scan: {score:.2f} {k}={v}", file=sys.stderr)
    for _ in range(2):  # coordinate descent
        for k, (lo, hi, st) in SPACE.items():
            if only and k not in only:
                continue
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
            if only and k not in only:
                continue
            for v in vals:
                f = list(best[2])
                f[i] = v
                if tuple(f) == best[2]:
                    continue
                score = run(best[1], tuple(f))
                if score > best[0]:
                    best = (score, best[1], tuple(f))
                    print(f"descent: {score:.2f} {k}={v}", file=sys.stderr)
    elapsed = time.time() - t0

    def per_det(raws: dict) -> dict:
        return {det: {"combined": combine({k[1]: r for k, r in raws.items() if k[0] == det}).values,
                      "per_sequence": {k[1]: combine({k[1]: r}).values for k, r in raws.items()
                                       if k[0] == det}} for det in dets}

    folds = {}
    for held in SEQS:
        c, f, raws = max(evaluated, key=lambda e: objective({k: v for k, v in e[2].items() if k[1] != held})
                         + sim_objective(events[point_key(e[0], e[1])]))
        folds[held] = {"constants": c, "facts": dict(zip(FACTS, f)),
                       "held_out": {det: combine({held: raws[(det, held)]}).values for det in dets}}
    c, f, raws = next(e for e in evaluated if e[0] == best[1] and e[1] == best[2])
    out = {"det": dets, "objective": f"per detection file: MOTA + IDF1 - {IDSW_WEIGHT} IDSW, combined, - "
                                     f"{REGRESSION_PENALTY} x per-sequence points below tracking alone (an "
                                     f"extra IDSW: {IDSW_WEIGHT}); summed over the detection files",
           "evaluations": len(evaluated), "seconds": elapsed,
           "time_limit": args.time_limit, "sim_seeds": sorted(sims), "sim_objective": f"{SIM_WEIGHT} x 100 x mean F1 of {', '.join(SIM_TYPES)}",
           "best": {"constants": c, "facts": dict(zip(FACTS, f)), **per_det(raws),
                    "events": events[point_key(c, f)]},
           "started_from": args.start,
           "start": {**per_det(evaluated[0][2]), "events": events[point_key(evaluated[0][0], evaluated[0][1])]},
           "cross_validation": folds}
    RESULTS.mkdir(exist_ok=True)
    name = "tune_abduction" + ("" if dets == ["det/det.txt"] else
                               "_" + "+".join(d.split("/")[0] for d in dets)) + ("_sim" if sims else "") + \
        ("_" + "+".join(sorted(only)) if only else "") + ("_scan" if args.scan else "") + \
        "".join("_from_" + x.replace("=", "-") for x in args.start) + ".json"
    (RESULTS / name).write_text(json.dumps(out, indent=1))
    print(json.dumps({"constants": c, "facts": dict(zip(FACTS, f))}))
    for det in dets:
        cb = out["best"][det]["combined"]
        print(f"{det}: MOTA {cb['MOTA']:.1f} IDF1 {cb['IDF1']:.1f} IDSW {cb['IDSW']}")
    print(f"after {len(evaluated)} evaluations")


def point_key(consts: dict, fkey: tuple) -> tuple:
    return tuple(sorted(consts.items())), fkey


if __name__ == "__main__":
    main()
