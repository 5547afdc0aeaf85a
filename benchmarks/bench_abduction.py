"""Abduction core figures (issue 3).

1. The 11-track fixture scene (tests/asp/fixtures/scene11.lp): time to the first model, to the
   proven optimum and to the last optimal model, and the number of optimal models (median of
   20 runs). The paper: 457 optimal models of its 11-track scene in 0.973 s, first after 0.04 s.
2. Venice-2 (MOT15, ACF): `vxp track` vs `vxp solve` on IDF1 and IDSW, the event types present
   in the explanation, and grounding + solving time.

    python benchmarks/bench_abduction.py     # writes benchmarks/results/abduction.json
"""

from __future__ import annotations

import json
import statistics
import sys

from common import MOT15, RESULTS, ROOT
from vxp.abduction import SolverConfig, solve
from vxp.api import solve_sequence, track_only, tracker_config
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.scoring import evaluate


def scene11() -> dict:
    d = get_domain("pedestrians")
    facts = (ROOT / "tests/asp/fixtures/scene11.lp").read_text()
    runs = []
    for _ in range(20):
        r = solve(d.modules, facts, d.constants, SolverConfig(max_models=0))
        runs.append(r)
    med = lambda k: statistics.median(r.timing[k] for r in runs)  # noqa: E731
    return {"tracks": 11, "optimal_models": runs[0].optimal_models,
            "first_model_s": med("first_model"), "optimum_s": med("optimum"),
            "all_optimal_s": med("total"), "ground_s": med("ground"), "runs": len(runs)}


def venice(det: str = "det/det.txt") -> dict | None:
    if not (MOT15 / "Venice-2").exists():
        return None
    d = get_domain("pedestrians")
    seq = read_sequence(MOT15 / "Venice-2", det)
    tracked = track_only(seq, tracker_config(d))
    run = solve_sequence(seq, d)
    per, _ = evaluate([("track", seq.gt, tracked, seq.info.length),
                       ("solve", seq.gt, run.corrected, seq.info.length)])
    t, s = per[0].values, per[1].values
    return {"track": {k: t[k] for k in ("MOTA", "IDF1", "IDSW", "HOTA")},
            "solve": {k: s[k] for k in ("MOTA", "IDF1", "IDSW", "HOTA")},
            "events": run.explanation.counts(),
            "ground_plus_solve_s": run.timing["solve"],
            "optimal_models": run.explanation.optimal_models, "capped": run.explanation.models_capped}


def main() -> None:
    out = {"scene11": scene11(), "venice2": venice()}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "abduction.json").write_text(json.dumps(out, indent=1))
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
