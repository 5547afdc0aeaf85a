"""How windows hand their decisions on (issue 7): committed hypotheses as facts in a fresh
Control per window (``window.commit: facts``, vxp's default) against multi-shot solving on one
Control (``window.commit: multishot``, :class:`vxp.abduction.MultiShotSolver`).

Each engine runs in its own process (so that peak memory is its own) on
1. Venice-2 with the domain's windows (300/150) and with short windows (100/60);
2. a simulated 4000-frame scene (133 objects), where the number of windows grows.
Reported: abduction time (all windows), the median solve time of the first and of the last
quarter of the windows (does a window get slower as the Control accumulates?), peak RSS, and
MOTA/IDF1 against the ground truth (equal up to ties between equally optimal models).

    python benchmarks/bench_commit.py   # writes benchmarks/results/commit.json
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from common import MOT15, RESULTS, need

from vxp.api import solve_sequence
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.scoring import evaluate
from vxp.simulation import SimConfig, simulate, write_scene


def one(seq_dir: str, commit: str, length: int, overlap: int) -> dict:
    d = get_domain("pedestrians")
    seq = read_sequence(seq_dir)
    run = solve_sequence(seq, d, window_overrides={"length": length, "overlap": overlap,
                                                   "commit": commit})
    w = [x["solve"] for x in run.explanation.windows]
    q = max(len(w) // 4, 1)
    _, comb = evaluate([(Path(seq_dir).name, seq.gt, run.corrected, seq.info.length)])
    return {"commit": commit, "windows": len(w), "abduction_s": run.timing["solve"],
            "first_quarter_window_s": statistics.median(w[:q]),
            "last_quarter_window_s": statistics.median(w[-q:]),
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "MOTA": comb["MOTA"], "IDF1": comb["IDF1"]}


def main() -> None:
    if len(sys.argv) == 6 and sys.argv[1] == "--one":
        print(json.dumps(one(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]))))
        return
    need(MOT15)
    tmp = Path(tempfile.mkdtemp())
    cfg = SimConfig(seed=7, frames=4000, objects=133)
    sim = write_scene(simulate(cfg), cfg, tmp / "sim4000")
    cases = [("Venice-2", MOT15 / "Venice-2", 300, 150), ("Venice-2", MOT15 / "Venice-2", 100, 60),
             ("sim4000", sim, 300, 150)]
    out = []
    for name, path, length, overlap in cases:
        for commit in ("facts", "multishot"):
            runs = [json.loads(subprocess.run(
                [sys.executable, __file__, "--one", str(path), commit, str(length), str(overlap)],
                check=True, capture_output=True, text=True).stdout) for _ in range(3)]
            best = min(runs, key=lambda r: r["abduction_s"])  # best of 3
            row = {"sequence": name, "window": [length, overlap], **best}
            out.append(row)
            print(json.dumps(row), file=sys.stderr)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "commit.json").write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
