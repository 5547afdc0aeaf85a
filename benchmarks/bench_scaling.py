"""Long videos and many videos (issue 7): time against frames and objects, windowed against
global, batch speed-up. Run on an otherwise idle machine.

1. Venice-2 end to end (read, track, abduce, interpolate, write), wall time, best of 3.
2. Venice-2 doubled (its detections repeated, shifted by 600 frames): time ratio.
3. Simulated scenes of 1k, 2k, 4k, 8k frames, made of independent 1000-frame scenes of 33
   objects one after the other (equally crowded at every length): time per frame.
4. Simulated scenes with 10, 20, 40, 80, 160 objects (600 frames): total and per-window solve.
5. Windowed against global abduction on the five MOT15 sequences: MOTA and IDF1.
6. vxp batch over the five sequences with --jobs 1 and --jobs 2.
7. A crowd: a simulated 1000-frame scene of 80 objects, end to end against `vxp track` on it
   (best of 3 each), and whether every window is proven optimal.

    python benchmarks/bench_scaling.py   # writes benchmarks/results/scaling.json and scaling.png
    python benchmarks/bench_scaling.py batch   # only these parts (venice, frames, objects,
                                               # windowed, batch, crowd); the others kept from
                                               # the file
"""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import MOT15, RESULTS, SEQS, need
from vxp.api import solve_sequence
from vxp.domains import get_domain
from vxp.observations import read_sequence, write_results
from vxp.scoring import evaluate
from vxp.simulation import SimConfig, simulate, write_scene


def end_to_end(seq_dir: Path, domain, window=None) -> tuple[float, object]:
    best, run = float("inf"), None
    for _ in range(3):
        t0 = time.perf_counter()
        seq = read_sequence(seq_dir)
        run = solve_sequence(seq, domain, window_overrides=window)
        with tempfile.TemporaryDirectory() as d:
            write_results(Path(d) / "r.txt", run.corrected)
        best = min(best, time.perf_counter() - t0)
    return best, run


def doubled(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    lines = (src / "det" / "det.txt").read_text().splitlines()
    n = 600
    more = []
    for l in lines:
        p = l.split(",")
        p[0] = str(int(float(p[0])) + n)
        more.append(",".join(p))
    (dst / "det" / "det.txt").write_text("\n".join(lines + more) + "\n")
    ini = (src / "seqinfo.ini").read_text().replace("seqLength=600", f"seqLength={2 * n}")
    (dst / "seqinfo.ini").write_text(ini)
    shutil.rmtree(dst / "gt", ignore_errors=True)
    return dst


def tiled(n: int, dst: Path, block: int = 1000, same: bool = False) -> Path:
    """A simulated scene of n frames made of independent 1000-frame scenes (33 objects each,
    seeds 7, 8, ..., or seed 7 each time with ``same``) one after the other: equally crowded
    at every length, which one long simulation is not (its first frames hold fewer people)."""
    rows = []
    for i in range(n // block):
        cfg = SimConfig(seed=7 if same else 7 + i, frames=block, objects=33)
        rows += [(f + i * block, *rest) for f, *rest in simulate(cfg)["det"]]
    cfg = SimConfig(seed=7, frames=n, objects=33 * n // block)
    return write_scene({"det": rows, "gt": [], "fp": [], "faces": [], "events": []}, cfg, dst)


PARTS = ("venice", "frames", "objects", "windowed", "batch", "crowd")


def main(parts: list[str]) -> None:
    need(MOT15)
    bad = set(parts) - set(PARTS)
    if bad:
        sys.exit(f"unknown part(s) {sorted(bad)}; choose from {PARTS}")
    d = get_domain("pedestrians")
    out: dict = {}
    if parts and (RESULTS / "scaling.json").is_file():
        out = json.loads((RESULTS / "scaling.json").read_text())
    parts = parts or list(PARTS)
    tmp = Path(tempfile.mkdtemp())
    if "venice" in parts:
        venice(d, tmp, out)
    frames = out.get("frames", [])
    if "frames" in parts:
        frames = frames_part(d, tmp, out)
    objects = out.get("objects", [])
    if "objects" in parts:
        objects = objects_part(d, tmp, out)
    if "windowed" in parts:
        windowed(d, out)
    if "batch" in parts:
        batch_part(tmp, out)
    if "crowd" in parts:
        crowd(d, tmp, out)
    finish(out, frames, objects, tmp)


def venice(d, tmp: Path, out: dict) -> None:
    t1, run = end_to_end(MOT15 / "Venice-2", d)
    t2, run2 = end_to_end(doubled(MOT15 / "Venice-2", tmp / "Venice-2x2"), d)
    # per window: the windows over the seam at frame 600 (everyone vanishes and reappears)
    out["venice"] = {"seconds": t1, "doubled_seconds": t2, "ratio": t2 / t1,
                     "windows": len(run.explanation.windows),
                     "window_solve_s": [w["solve"] for w in run.explanation.windows],
                     "doubled_window_solve_s": {f"{w['window'][0]}-{w['window'][1]}": w["solve"]
                                                for w in run2.explanation.windows}}
    print(f"Venice-2 {t1:.2f}s, doubled {t2:.2f}s (x{t2 / t1:.2f})", file=sys.stderr)


def frames_part(d, tmp: Path, out: dict) -> list:
    frames = []
    for n in (1000, 2000, 4000, 8000):
        p = tiled(n, tmp / f"sim{n}")
        t, r = end_to_end(p, d)
        frames.append({"frames": n, "objects": 33 * n // 1000, "seconds": t, "per_frame_ms": 1000 * t / n,
                       "windows": len(r.explanation.windows),
                       "max_window_rules": max((w["rules"] or 0) for w in r.explanation.windows),
                       "detections_per_frame": len(r.sequence.dets.frame) / n,
                       "track_ms_per_frame": 1000 * r.timing["track"] / n,
                       "median_window_solve_s": statistics.median(w["solve"] for w in r.explanation.windows)})
        print(frames[-1], file=sys.stderr)
    out["frames"] = frames
    return frames


def objects_part(d, tmp: Path, out: dict) -> list:
    objects = []
    for k in (10, 20, 40, 80, 160):
        cfg = SimConfig(seed=8, frames=600, objects=k)
        p = write_scene(simulate(cfg), cfg, tmp / f"obj{k}")
        t, r = end_to_end(p, d)
        ws = r.explanation.windows
        objects.append({"objects": k, "seconds": t, "windows": len(ws),
                        "max_window_solve_s": max(w["solve"] for w in ws) if ws else r.timing["solve"],
                        "proven_optimal": r.explanation.proven_optimal})
        print(objects[-1], file=sys.stderr)
    out["objects"] = objects
    return objects


def crowd(d, tmp: Path, out: dict, objects: int = 80, frames: int = 1000) -> None:
    from vxp.api import track_only, tracker_config

    cfg = SimConfig(seed=8, frames=frames, objects=objects)
    p = write_scene(simulate(cfg), cfg, tmp / "crowd")
    t_solve, r = end_to_end(p, d)
    t_track = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        seq = read_sequence(p)
        rows = track_only(seq, tracker_config(d))
        with tempfile.TemporaryDirectory() as dd:
            write_results(Path(dd) / "r.txt", rows)
        t_track = min(t_track, time.perf_counter() - t0)
    ws = r.explanation.windows
    out["crowd"] = {"objects": objects, "frames": frames, "solve_s": t_solve, "track_s": t_track,
                    "ratio": t_solve / t_track, "windows": len(ws),
                    "windows_proven_optimal": sum(1 for w in ws if w["proven_optimal"]),
                    "max_window_solve_s": max(w["solve"] for w in ws) if ws else r.timing["solve"]}
    print(out["crowd"], file=sys.stderr)


def windowed(d, out: dict) -> None:
    rows_g, rows_w = [], []
    for s in SEQS:
        seq = read_sequence(MOT15 / s)
        rows_g.append((s, seq.gt, solve_sequence(seq, d, window_overrides={"length": 0}).corrected,
                       seq.info.length))
        rows_w.append((s, seq.gt, solve_sequence(seq, d).corrected, seq.info.length))
    _, cg = evaluate(rows_g)
    _, cw = evaluate(rows_w)
    out["windowed_vs_global"] = {"global": {k: cg[k] for k in ("MOTA", "IDF1", "IDSW")},
                                 "windowed": {k: cw[k] for k in ("MOTA", "IDF1", "IDSW")}}
    print(out["windowed_vs_global"], file=sys.stderr)


def batch_part(tmp: Path, out: dict) -> None:
    batch = {}
    for jobs in (1, 2):  # the batch's own time (summary.json, best of 3), without CLI start-up
        times = []
        for rep in range(3):
            o = tmp / f"batch{jobs}-{rep}"
            subprocess.run([sys.executable, "-m", "vxp", "-q", "batch", str(MOT15), "--out", str(o),
                            "--jobs", str(jobs)], check=True, capture_output=True)
            times.append(json.loads((o / "summary.json").read_text())["seconds"])
        batch[jobs] = min(times)
    out["batch"] = {"jobs1_s": batch[1], "jobs2_s": batch[2], "speedup": batch[1] / batch[2]}
    print(out["batch"], file=sys.stderr)


def finish(out: dict, frames: list, objects: list, tmp: Path) -> None:
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "scaling.json").write_text(json.dumps(out, indent=1))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
        ax[0].plot([f["frames"] for f in frames], [f["seconds"] for f in frames], "o-")
        ax[0].set_xlabel("frames (20 objects per 600 frames)")
        ax[0].set_ylabel("end-to-end seconds")
        ax[1].plot([o["objects"] for o in objects], [o["seconds"] for o in objects], "o-", label="total")
        ax[1].plot([o["objects"] for o in objects], [o["max_window_solve_s"] for o in objects], "s--",
                   label="slowest window solve")
        ax[1].set_xlabel("objects (600 frames)")
        ax[1].legend()
        for a in ax:
            a.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(RESULTS / "scaling.png", dpi=110)
    except ImportError:
        pass
    shutil.rmtree(tmp, ignore_errors=True)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main(sys.argv[1:])
