"""The pedestrians domain's optional parts on MOT15: the domain as it is, with each option the
domain leaves off, and without its latest module (why, in domains/pedestrians/domain.yaml and
the README).

    python benchmarks/bench_options.py   # writes benchmarks/results/options.json
"""

from __future__ import annotations

import json
import time

from common import MOT15, RESULTS, SEQS, domain_variant, need

from vxp.api import solve_sequence
from vxp.observations import read_sequence
from vxp.scoring import combine, evaluate_raw

VARIANTS = {
    "as the domain": {},
    "+ facts.sighting_links": {"facts": {"sighting_links": True}},
    "+ beliefs/seen_at_end": {"modules": ["beliefs/seen_at_end"]},
    "without costs/heading": {"without": ["costs/heading"]},
}


def main() -> None:
    need(MOT15)
    seqs = {s: read_sequence(MOT15 / s) for s in SEQS}
    out = {}
    for name, v in VARIANTS.items():
        d = domain_variant("pedestrians", v.get("modules", ()), v.get("without", ()), v.get("facts"))
        raws, solve, total = {}, 0.0, 0.0
        for s, q in seqs.items():
            t0 = time.perf_counter()
            run = solve_sequence(q, d)
            total += time.perf_counter() - t0
            solve += run.timing["solve"]
            raws[s] = evaluate_raw(s, q.gt, run.corrected, q.info.length)
        c = combine(raws).values
        out[name] = {"MOTA": c["MOTA"], "IDF1": c["IDF1"], "IDSW": c["IDSW"], "solve_s": solve,
                     "total_s": total,
                     "per_sequence": {s: {k: combine({s: r}).values[k] for k in ("MOTA", "IDF1", "IDSW")}
                                      for s, r in raws.items()}}
        print(f"{name}: MOTA {c['MOTA']:.2f} IDF1 {c['IDF1']:.2f} IDSW {c['IDSW']} "
              f"solve {solve:.2f} s total {total:.2f} s", flush=True)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "options.json").write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
