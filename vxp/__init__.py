"""vxp: explainable visual perception.

The pipeline, one module a stage:

    observations -> tracking -> cuts -> evidence -> facts -> abduction -> explanation
    -> correction -> scoring

``vxp.api`` ties the stages together; the functions here are its front door for notebooks::

    import vxp

    run = vxp.solve("examples/TUD-Campus")          # the pedestrians domain by default
    print("\\n".join(run.explanation.narrative()[:3]))
    print(run.explanation.counts())                 # {'enters': ..., 'noise': ..., ...}
    print(vxp.score(run))                           # MOTA, IDF1, HOTA, ... (needs gt/gt.txt)
    boxes = vxp.track("examples/TUD-Campus")        # the tracker alone

The stages load on first use, so that ``import vxp`` and the CLI's ``--help`` stay quick.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

__version__ = "0.1.0"

if TYPE_CHECKING:
    from vxp.api import Run
    from vxp.observations import Boxes


def solve(seq: str | Path, domain: str = "pedestrians", det: str = "det/det.txt",
          **overrides) -> Run:
    """Track, abduce the explanation and correct the sequence folder ``seq`` (MOTChallenge
    layout) with the named domain; ``overrides``: ``tracker=``, ``solver=``, ``window=``
    (dicts of those settings) and ``constants=`` (the encodings' constants)."""
    from vxp.api import solve_sequence
    from vxp.domains import get_domain
    from vxp.observations import read_sequence

    unknown = set(overrides) - {"tracker", "solver", "window", "constants"}
    if unknown:
        raise TypeError(f"unknown override {sorted(unknown)[0]!r} (tracker, solver, window, "
                        "constants)")
    return solve_sequence(read_sequence(seq, det), get_domain(domain),
                          tracker_overrides=overrides.get("tracker"),
                          solver_overrides=overrides.get("solver"),
                          constants=overrides.get("constants"),
                          window_overrides=overrides.get("window"))


def track(seq: str | Path, domain: str = "pedestrians", det: str = "det/det.txt") -> Boxes:
    """The domain's tracker alone on ``seq``: result rows (what ``vxp track`` writes)."""
    from vxp.api import track_only, tracker_config
    from vxp.domains import get_domain
    from vxp.observations import read_sequence

    d = get_domain(domain)
    return track_only(read_sequence(seq, det, with_gt=False), tracker_config(d))


def score(run: Run) -> dict[str, float]:
    """TrackEval's combined scores (MOTA, IDF1, HOTA, FP, FN, IDSW, ...) of a run's corrected
    tracks against its sequence's ground truth."""
    from vxp.errors import VxpError
    from vxp.scoring import evaluate

    seq = run.sequence
    if seq.gt is None:
        raise VxpError("no ground truth (gt/gt.txt) to score against", seq.path)
    _, combined = evaluate([(seq.info.name, seq.gt, run.corrected, seq.info.length)])
    return dict(combined.values)


__all__ = ["__version__", "score", "solve", "track"]
