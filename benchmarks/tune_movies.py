"""Choose how long two people must move together before it is `moving_together`.

One constant of `complex/moving_together.lp` is free: `together_min_seconds`, the shortest
interval (seconds) that counts; strangers who pass at one speed are side by side only briefly,
a group for longer. Procedure (rerunnable, seeded): the simulated movies scenes of dev seeds
101-112 (600 frames, 20 people), in the default and the harder world; each value of the grid
is scored by moving_together F1 (as `vxp bench events` reports it), the mean over both worlds'
seeds; the best is the domain's. The report seeds (301-310, `bench_sim.py`) are never used
here. The hand-checked pets09-movie scene (7 frames a second, the simulated ones 25) is
scored at every value as a check on real footage.

    python benchmarks/tune_movies.py   # writes benchmarks/results/tune_movies.json
"""

from __future__ import annotations

import json
import statistics
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from common import RESULTS, write_json

GRID = (1, 2, 3, 4)
SEEDS = tuple(range(101, 113))


def _scene(args) -> None:
    seed, hard, tmp = args
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(domain="movies", seed=seed, frames=600, objects=20, hard=hard)
    write_scene(simulate(cfg), cfg, Path(tmp) / f"s{seed}{'h' if hard else ''}")


def _score(args) -> dict:
    scene, value = args
    import logging

    logging.disable(logging.WARNING)
    from vxp.api import solve_sequence
    from vxp.benchmarking import score_events
    from vxp.domains import get_domain
    from vxp.observations import read_sequence

    d = get_domain("movies")
    d.constants["together_min_seconds"] = value
    run = solve_sequence(read_sequence(scene, with_gt=False), d)
    with tempfile.TemporaryDirectory() as tmp:
        e = Path(tmp) / "expl.json"
        e.write_text(run.explanation.to_json())
        mt = score_events(scene, e)["moving_together"]
    return {"f1": round(mt["f1"], 3), "false_groups": round(mt["predicted"] * (1 - mt["precision"]))}


def main() -> None:
    from vxp.api import default_example
    from vxp.domains import get_domain

    pets = default_example(get_domain("movies"))
    points = []
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(2) as pool:
        jobs = [(s, h, tmp) for h in (False, True) for s in SEEDS]
        list(pool.map(_scene, jobs))
        scenes = [Path(tmp) / f"s{s}{'h' if h else ''}" for s, h, _ in jobs]
        for v in GRID:
            rows = list(pool.map(_score, [(p, v) for p in scenes]))
            default, hard = rows[:len(SEEDS)], rows[len(SEEDS):]
            point = {"together_min_seconds": v,
                     "default": statistics.mean(r["f1"] for r in default),
                     "hard": statistics.mean(r["f1"] for r in hard),
                     "seeds_without_false_groups": {"default": sum(r["false_groups"] == 0 for r in default),
                                                    "hard": sum(r["false_groups"] == 0 for r in hard)},
                     "pets09_movie": _score((pets, v))}
            point["objective"] = round((point["default"] + point["hard"]) / 2, 3)
            points.append(point)
            print(point, file=sys.stderr)
    best = max(points, key=lambda p: p["objective"])
    out = {"objective": f"mean moving_together F1, simulated movies seeds {SEEDS[0]}-{SEEDS[-1]}, "
                        "default and harder world", "points": points, "best": best}
    write_json(RESULTS / "tune_movies.json", out)
    print(json.dumps(best))


if __name__ == "__main__":
    main()
