"""How windows hand their decisions on (issue 7): committed hypotheses as facts in a fresh
Control per window (what vxp does) — and what multi-shot solving could at most save.

Multi-shot solving would keep one Control and add each window as a program part; the
encodings would be parsed once instead of once a window. Everything else (grounding the
window's facts, solving) a window needs either way, and clingo re-solves all parts grounded so
far with their #minimize statements, which only adds. So the parse-and-load time of the
modules, measured here per window against the whole window time on Venice-2, bounds what
multi-shot could save.

    python benchmarks/bench_commit.py   # writes benchmarks/results/commit.json
"""

from __future__ import annotations

import json
import statistics
import time

import clingo

from common import MOT15, RESULTS, need

from vxp.api import solve_sequence
from vxp.domains import get_domain
from vxp.observations import read_sequence


def main() -> None:
    need(MOT15)
    d = get_domain("pedestrians")
    seq = read_sequence(MOT15 / "Venice-2")
    run = solve_sequence(seq, d, window_overrides={"length": 100, "overlap": 60})
    windows = run.explanation.windows
    per_window = statistics.median(w["solve"] for w in windows)
    loads = []
    for _ in range(20):
        t0 = time.perf_counter()
        ctl = clingo.Control(["--opt-mode=optN"])
        for m in d.modules:
            ctl.load(str(m))
        loads.append(time.perf_counter() - t0)
    load = statistics.median(loads)
    out = {"windows": len(windows), "median_window_s": per_window, "control_and_load_s": load,
           "share": load / per_window}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "commit.json").write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
