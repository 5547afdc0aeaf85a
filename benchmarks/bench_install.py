"""What a user installs and waits for: the size of a fresh install of vxp (no extras), the
largest packages in it, and how long the CLI takes to answer --help and to start work.

A fresh virtual environment in a temporary folder gets ``pip install .`` (from the package
index this machine uses); startup is timed as the best of five runs (the machine's load
only ever adds).

    python benchmarks/bench_install.py     # writes benchmarks/results/install.json
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import RESULTS, ROOT, write_json


def _size(p: Path) -> int:
    return sum(f.stat().st_size for f in p.rglob("*") if f.is_file() and not f.is_symlink())


def _best(cmd: list[str], runs: int = 5) -> float:
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        times.append(time.perf_counter() - t0)
    return round(min(times), 3)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        env = Path(tmp) / "env"
        subprocess.run([sys.executable, "-m", "venv", str(env)], check=True)
        py = env / "bin" / "python"
        subprocess.run([str(py), "-m", "pip", "install", "-q", str(ROOT)], check=True)
        site = next(env.glob("lib/python*/site-packages"))
        sizes: dict[str, int] = {}
        for p in site.iterdir():
            if p.name.endswith((".dist-info", ".pth")) or p.name in ("__pycache__", "_distutils_hack"):
                continue
            name = p.name.split(".")[0] if p.is_file() else p.name.removesuffix(".libs")
            sizes[name] = sizes.get(name, 0) + (_size(p) if p.is_dir() else p.stat().st_size)
        total = _size(site)
        vxp = str(env / "bin" / "vxp")
        example = str(ROOT / "examples" / "TUD-Campus")
        report = {
            "install_mb": round(total / 2**20, 1),
            "largest_mb": {k: round(v / 2**20, 1) for k, v in
                           sorted(sizes.items(), key=lambda kv: -kv[1])[:10]},
            "help_seconds": _best([vxp, "--help"]),
            # the imports a command pays before it works (every stage of solve)
            "start_work_seconds": _best([str(py), "-c", "import vxp.cli, vxp.api"]),
            "track_example_seconds": _best([vxp, "track", example, "--out", str(Path(tmp) / "t.txt")]),
        }
    write_json(RESULTS / "install.json", report)
    print(report)


if __name__ == "__main__":
    main()
