"""The same results on an idle and on a busy machine: ``bench_mot.py`` run twice, once alone
and once beside a busy loop on every core, and its results files compared field by field
(all but the seconds). The solver's stages are decided by conflict budgets, not the clock
(``vxp.abduction``), so nothing but the timings may differ.

    python benchmarks/bench_determinism.py     # writes benchmarks/results/determinism.json
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import DATA, RESULTS, need, write_json

HERE = Path(__file__).resolve().parent
#: fields that hold seconds: allowed to differ
TIMES = {"track_s", "solve_s"}


def _strip(x):
    if isinstance(x, dict):
        return {k: _strip(v) for k, v in x.items() if k not in TIMES}
    if isinstance(x, list):
        return [_strip(v) for v in x]
    return x


def _diff(a, b, where="") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in _diff(a.get(k), b.get(k), f"{where}/{k}")]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def _run(out: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, str(HERE / "bench_mot.py"), "--out", str(out)], check=True,
                   capture_output=True)
    return round(time.perf_counter() - t0, 1)


def main() -> None:
    need(DATA / "mot15")
    need(DATA / "mot17")
    with tempfile.TemporaryDirectory() as tmp:
        idle, busy = Path(tmp) / "idle.json", Path(tmp) / "busy.json"
        t_idle = _run(idle)
        burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                   for _ in range(os.cpu_count() or 2)]
        try:
            t_busy = _run(busy)
        finally:
            for p in burners:
                p.kill()
                p.wait()
        a, b = (_strip(json.loads(p.read_text())) for p in (idle, busy))
    diffs = _diff(a, b)
    report = {"identical": not diffs, "differences": diffs[:50], "seconds_idle": t_idle,
              "seconds_busy": t_busy, "busy_loops": os.cpu_count() or 2}
    write_json(RESULTS / "determinism.json", report)
    print(json.dumps(report))


if __name__ == "__main__":
    main()
