"""Limits (issue 9): a 100 MB detection file read in bounded memory (peak RSS of a fresh
process), and the property-based tests with 2000 examples each.

    python benchmarks/bench_limits.py   # writes benchmarks/results/limits.json
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import RESULTS, ROOT

READ = """
import resource, sys, time
from vxp.observations import read_detections
t = time.perf_counter()
b = read_detections(sys.argv[1])
print(len(b), time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def main() -> None:
    out = {}
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "big.txt"
        line = "{f},-1,{x:.2f},{y:.2f},41.37,97.25,{c:.4f},-1,-1,-1\n"
        with open(p, "w") as fh:
            f, size = 1, 0
            while size < 100 * 2**20:
                chunk = "".join(line.format(f=f, x=(f * 7) % 1800, y=(f * 3) % 900, c=(f % 100) / 3)
                                for f in range(f, f + 100_000))
                fh.write(chunk)
                size += len(chunk)
                f += 100_000
        r = subprocess.run([sys.executable, "-c", READ, str(p)], capture_output=True, text=True, check=True)
        rows, secs, rss_kb = r.stdout.split()
        base = subprocess.run([sys.executable, "-c", "import resource, vxp.observations;"
                               "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"],
                              capture_output=True, text=True, check=True).stdout.strip()
        out["read_100MB"] = {"bytes": p.stat().st_size, "rows": int(rows), "seconds": float(secs),
                             "peak_rss_MB": int(rss_kb) / 1024, "baseline_rss_MB": int(base) / 1024,
                             "array_MB": int(rows) * (10 * 8 + 8) / 2**20}
    print(out["read_100MB"], file=sys.stderr)
    t0 = time.perf_counter()
    env = dict(os.environ, VXP_PROPERTY_EXAMPLES="2000")
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        str(ROOT / "tests/py/test_properties.py")], capture_output=True, text=True, env=env)
    out["properties_2000"] = {"passed": r.returncode == 0, "seconds": time.perf_counter() - t0,
                              "summary": r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""}
    print(out["properties_2000"], file=sys.stderr)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "limits.json").write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
