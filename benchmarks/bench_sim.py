"""Explanations of simulated scenes never used for tuning: `vxp solve` on ten seeds of the
default pedestrian scene (600 frames, 20 people, 10 % misses, 5 % false responses), then
`vxp bench events`: precision, recall and F1 of enters, exits, occludes, missing_det and
noise per seed and on average, beside MOTA / IDF1 with and without abduction. No parameter
of vxp was chosen on simulated scenes. ``--hard``: the harder world (``SimConfig.hard``:
misses in runs, persistent and duplicate false detections, perspective, stops and turns, a
panning camera), written to results/sim_hard.json.

    python benchmarks/bench_sim.py [--seeds 301-310] [--jobs 2] [--hard]   # writes results/sim.json
"""

from __future__ import annotations

import argparse
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from common import RESULTS, write_json

TYPES = ("enters", "exits", "occludes", "missing_det", "noise")
#: what each domain adds to the primitive events
EXTRA = {"pedestrians": (), "movies": ("passing_behind", "moving_together"),
         "faces": ("belongs_to",)}


def one(args) -> dict:
    seed, tmp, hard, domain = args
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence, track_only, tracker_config
    from vxp.benchmarking import score_events
    from vxp.domains import get_domain
    from vxp.observations import read_sequence
    from vxp.scoring import evaluate
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(domain=domain, seed=seed, frames=600, objects=20, hard=hard)
    p = Path(tmp) / f"s{seed}"
    scene = simulate(cfg)
    write_scene(scene, cfg, p)
    seq = read_sequence(p)
    d = get_domain(domain)
    run = solve_sequence(seq, d)
    (p / "expl.json").write_text(run.explanation.to_json())
    ev = score_events(p, p / "expl.json")
    # people only: the truth of gt.txt is people's (faces are judged by belongs_to)
    solved, tracked = run.corrected, track_only(seq, tracker_config(d))
    _, s = evaluate([("s", seq.gt, solved.subset(solved.cls == 1), seq.info.length)])
    _, t = evaluate([("t", seq.gt, tracked.subset(tracked.cls == 1), seq.info.length)])
    return {"seed": seed, "solve": {"MOTA": round(s["MOTA"], 2), "IDF1": round(s["IDF1"], 2)},
            "track": {"MOTA": round(t["MOTA"], 2), "IDF1": round(t["IDF1"], 2)},
            "events": {k: {m: round(float(v[m]), 3) for m in ("precision", "recall", "f1", "accuracy")
                           if m in v}
                       for k, v in ev.items() if k in TYPES + EXTRA[domain]},
            # groups the explanation finds that the truth has not
            "false_groups": round(ev["moving_together"]["predicted"] * (1 - ev["moving_together"]["precision"]))
            if "moving_together" in ev else 0,
            "seconds": round(run.timing["total"], 2)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="301-310", help="a range a-b or a comma list")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--hard", action="store_true", help="the harder world")
    ap.add_argument("--domain", default="pedestrians", choices=sorted(EXTRA))
    ap.add_argument("--out", default=None, help="default results/sim[_DOMAIN][_hard].json")
    args = ap.parse_args()
    name = "sim" + ("" if args.domain == "pedestrians" else f"_{args.domain}") + ("_hard" if args.hard else "")
    args.out = args.out or str(RESULTS / f"{name}.json")
    if "-" in args.seeds:
        a, b = map(int, args.seeds.split("-"))
        seeds = list(range(a, b + 1))
    else:
        seeds = [int(x) for x in args.seeds.split(",")]
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(one, [(s, tmp, args.hard, args.domain) for s in seeds]))
    types = TYPES + EXTRA[args.domain]
    mean = {k: round(sum(r["events"][k]["f1"] for r in rows if k in r["events"]) /
                     max(sum(k in r["events"] for r in rows), 1), 3) for k in types}
    if args.domain == "faces":
        acc = [r["events"]["belongs_to"]["accuracy"] for r in rows if "belongs_to" in r["events"]]
        mean["belongs_to_accuracy_min"] = round(min(acc), 3) if acc else None
        mean["belongs_to_accuracy_mean"] = round(sum(acc) / len(acc), 3) if acc else None
    if args.domain == "movies":
        mean["seeds_without_false_groups"] = sum(r["false_groups"] == 0 for r in rows)
    report = {"seeds": seeds, "domain": args.domain, "hard": args.hard, "mean_f1": mean,
              "mean": {w: {m: round(sum(r[w][m] for r in rows) / len(rows), 2) for m in ("MOTA", "IDF1")}
                       for w in ("solve", "track")},
              "scenes": rows}
    write_json(args.out, report)
    print(json.dumps({"mean_f1": mean, "mean": report["mean"]}))


if __name__ == "__main__":
    main()
