"""Each domain's bundled default scene: events and timing (median of 5 runs), and where
the scene has hand-checked true events (``gt/events.json``), precision and recall of the
explanation against them (``vxp bench events``).

    python benchmarks/bench_domains.py   # writes benchmarks/results/domains.json
"""

from __future__ import annotations

import json
import statistics
import tempfile
from pathlib import Path

from common import RESULTS, write_json
from vxp.api import default_example, solve_sequence
from vxp.benchmarking import score_events
from vxp.domains import get_domain
from vxp.observations import read_sequence


def main() -> None:
    out = {}
    for name in ("pedestrians", "movies", "faces"):
        d = get_domain(name)
        seq = read_sequence(default_example(d), with_gt=False)
        runs = [solve_sequence(seq, d) for _ in range(5)]
        e = runs[0].explanation
        out[name] = {"scene": seq.name, "frames": seq.info.length, "detections": len(seq.dets),
                     "tracklets": len(runs[0].tracklets), "objects": len(e.objects),
                     "events": e.counts(), "optimal_models": e.optimal_models,
                     "total_s": statistics.median(r.timing["total"] for r in runs),
                     "solve_s": statistics.median(r.timing["solve"] for r in runs)}
        if (default_example(d) / "gt" / "events.json").is_file():
            with tempfile.TemporaryDirectory() as tmp:
                expl = Path(tmp) / "expl.json"
                expl.write_text(json.dumps(e.to_dict()))
                out[name]["truth"] = score_events(default_example(d), expl)
        print(name, out[name])
    write_json(RESULTS / "domains.json", out)


if __name__ == "__main__":
    main()
