"""``vxp batch``: explain every sequence under a folder, in parallel, resumably.

Each sequence gets ``OUT/SEQ.txt`` (corrected tracks), ``OUT/SEQ.json`` (the explanation) and
``OUT/SEQ.done.json`` (a fingerprint of its inputs: detections, seqinfo, the domain's YAML and
encodings, vxp's version). A sequence whose fingerprint matches is skipped, so an interrupted
batch resumes where it stopped; ``OUT/summary.json`` lists every sequence.

Executors: local processes (``concurrent.futures``), or a Dask distributed cluster
(``--executor dask --scheduler ADDRESS``, the optional extra ``vxp[distributed]``).
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import threading
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from vxp import __version__
from vxp.errors import VxpError
from vxp.files import atomic_write, write_together


def sequences(root: str | Path, det: str) -> list[Path]:
    root = Path(root)
    if not root.is_dir():
        raise VxpError("not a folder of sequences", root)
    found = sorted(p for p in root.iterdir() if (p / det).is_file())
    if not found:
        raise VxpError(f"no sequence folders with {det}", root)
    return found


def fingerprint(seq_dir: Path, det: str, domain) -> str:
    h = hashlib.sha256(__version__.encode())
    for p in [seq_dir / det, seq_dir / "seqinfo.ini", domain.folder / "domain.yaml", *domain.modules]:
        h.update(str(p.name).encode())
        if p.is_file():
            h.update(p.read_bytes())
    return h.hexdigest()


def explain_one(seq_dir: str | Path, domain_name: str, domain_paths: list[str], det: str,
                out: str | Path) -> dict:
    """Solve one sequence and write its outputs (runs in a worker process or on a Dask worker)."""
    from vxp.api import solve_sequence
    from vxp.domains import get_domain
    from vxp.observations import format_results, read_sequence

    seq_dir, out = Path(seq_dir), Path(out)
    name = seq_dir.name
    t0 = time.perf_counter()
    try:
        domain = get_domain(domain_name, domain_paths)
        fp = fingerprint(seq_dir, det, domain)
        done = out / f"{name}.done.json"
        if done.is_file():
            try:
                prev = json.loads(done.read_text())
            except ValueError:
                prev = {}
            if prev.get("fingerprint") == fp and (out / f"{name}.txt").is_file():
                return {**prev, "status": "skipped"}
        seq = read_sequence(seq_dir, det, with_gt=False)
        run = solve_sequence(seq, domain)
        write_together({out / f"{name}.txt": format_results(run.corrected),
                        out / f"{name}.json": run.explanation.to_json()})
        rec = {"sequence": name, "status": "done", "fingerprint": fp, "frames": seq.info.length,
               "tracklets": len(run.tracklets), "objects": len(run.explanation.objects),
               "events": run.explanation.counts(), "seconds": time.perf_counter() - t0}
        with atomic_write(done) as fh:
            json.dump(rec, fh, indent=1)
        return rec
    except VxpError as e:
        return {"sequence": name, "status": "failed", "error": str(e),
                "seconds": time.perf_counter() - t0}
    except Exception as e:  # a bug in one sequence must not lose the others' results
        return {"sequence": name, "status": "failed", "error": f"{type(e).__name__}: {e}",
                "traceback": traceback.format_exc(), "seconds": time.perf_counter() - t0}


def die_with_parent(parent: int) -> None:
    """A worker's initializer: end the worker when the batch that started it ends, even by
    SIGKILL (which runs no clean-up of the parent's): Linux's parent-death signal where there
    is one, else a thread that watches the parent's pid."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(1, signal.SIGKILL, 0, 0, 0) == 0:  # PR_SET_PDEATHSIG
            if os.getppid() != parent:  # the parent died before the signal was set
                os._exit(1)
            return
    except (OSError, AttributeError):
        pass

    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def run_batch(root: str | Path, domain_name: str, out: str | Path, jobs: int = 1,
              det: str = "det/det.txt", domain_paths: list[str] | None = None,
              executor: str = "process", scheduler: str | None = None, progress=None) -> dict:
    from vxp.domains import get_domain

    get_domain(domain_name, domain_paths)  # fail early on an unknown or invalid domain
    # longest first (by detections), so that parallel workers finish together
    seqs = sorted(sequences(root, det), key=lambda p: -(p / det).stat().st_size)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    args = [(str(s), domain_name, list(domain_paths or []), det, str(out)) for s in seqs]
    t0 = time.perf_counter()
    results = []
    if executor == "dask":
        try:
            from dask.distributed import Client
        except ImportError:
            raise VxpError("--executor dask needs the optional extra: pip install 'vxp[distributed]'") from None
        if not scheduler:
            raise VxpError("--executor dask needs --scheduler ADDRESS (e.g. tcp://127.0.0.1:8786)")
        try:
            client = Client(scheduler, timeout=10)
        except OSError as e:
            raise VxpError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
        with client:
            submitted = [client.submit(explain_one, *a, pure=False) for a in args]
            for f in submitted:
                results.append(f.result())
                if progress:
                    progress(len(results), len(args))
    elif executor == "process":
        import vxp.api  # noqa: F401  (loaded once here, so that forked workers start warm)

        if jobs <= 1:
            for a in args:
                results.append(explain_one(*a))
                if progress:
                    progress(len(results), len(args))
        else:
            with ProcessPoolExecutor(max_workers=jobs, initializer=die_with_parent,
                                     initargs=(os.getpid(),)) as pool:
                futures = {pool.submit(explain_one, *a): k for k, a in enumerate(args)}
                got = {}
                for done in as_completed(futures):  # shown as each finishes, kept in order
                    got[futures[done]] = done.result()
                    if progress:
                        progress(len(got), len(args))
                results = [got[k] for k in range(len(args))]
    else:
        raise VxpError(f"unknown executor {executor!r} (process or dask)")
    summary = {"root": str(root), "domain": domain_name, "det": det, "jobs": jobs,
               "executor": executor, "seconds": time.perf_counter() - t0, "sequences": results,
               "done": sum(r["status"] == "done" for r in results),
               "skipped": sum(r["status"] == "skipped" for r in results),
               "failed": sum(r["status"] == "failed" for r in results)}
    with atomic_write(out / "summary.json") as fh:
        json.dump(summary, fh, indent=1)
    return summary
