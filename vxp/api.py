"""The library API: the pipeline end to end, for notebooks and the CLI.

    seq = read_sequence("data/Venice-2")
    run = solve_sequence(seq, get_domain("pedestrians"))
    run.explanation.narrative(); run.corrected  # Boxes in MOTChallenge terms
"""

from __future__ import annotations

import time
from collections.abc import Set
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from clorm import unify

from vxp import schema
from vxp.abduction import SolverConfig
from vxp.confidence import p_true
from vxp.correction import correct, weave_sightings
from vxp.cuts import split_tracklets
from vxp.domains import Domain
from vxp.errors import VxpError, warn
from vxp.evidence import Camera, EvidenceConfig, SequenceModel, camera_of, estimate, true_share
from vxp.explanation import Explanation
from vxp.facts import FactConfig, Facts, fresh_shares, make_facts
from vxp.observations import Boxes, Sequence
from vxp.smoothing import smooth_where_still
from vxp.tracking import Tracker, TrackerConfig, Tracklet, tracklets_from_ids, tracklets_to_boxes
from vxp.vocabulary import of_modules


def tracker_config(domain: Domain | None, overrides: dict | None = None) -> TrackerConfig:
    d = dict(domain.tracker) if domain else {}
    d.update({k: v for k, v in (overrides or {}).items() if v is not None})
    try:
        return TrackerConfig.from_dict(d)
    except ValueError as e:  # a wrong word from a CLI flag (the YAML was checked on load)
        raise VxpError(f"tracker setting {e}") from None


def track_sequence(seq: Sequence, config: TrackerConfig) -> list[Tracklet]:
    """Σ_trk on one sequence."""
    return Tracker(config).run(seq.dets)


@dataclass
class Run:
    """Everything one solve produced, stage by stage."""

    sequence: Sequence
    domain: Domain
    tracklets: list[Tracklet]
    facts: Facts | None  # None when solved window by window
    explanation: Explanation
    corrected: Boxes
    symbols: list = field(default_factory=list)  # the chosen model's shown atoms
    timing: dict = field(default_factory=dict)


def _accounting(seq: Sequence, tracklets: list[Tracklet], noise: set[int], cfg: TrackerConfig,
                score: np.ndarray, classes, covered: Set[int] = frozenset()) -> dict:
    """Where every input detection went: kept, noise, seen in a gap the corrected track
    covers with its own boxes (``covered``), filtered or unmatched (``score``: what the
    tracker's thresholds saw)."""
    n = len(seq.dets)
    used = np.zeros(n, bool)
    in_noise = np.zeros(n, bool)
    in_covered = np.zeros(n, bool)
    for t in tracklets:
        d = t.det_index[t.det_index >= 0]
        (in_noise if t.id in noise else in_covered if t.id in covered else used)[d] = True
    other = ~np.isin(seq.dets.cls, list(classes))
    below = (score < cfg.min_conf) & ~used & ~in_noise & ~in_covered & ~other
    rest = ~(used | in_noise | in_covered | below | other)
    return {"detections": n, "in_tracks": int(used.sum()), "noise": int(in_noise.sum()),
            "seen_in_covered_gap": int(in_covered.sum()),
            "filtered_below_threshold": int(below.sum()),
            "filtered_other_class": int(other.sum()),
            "unassociated": int(rest.sum()),
            # the detections the corrected tracks do not show, named by their line in the file
            "lines": {"noise": seq.dets.line[in_noise].tolist(),
                      "seen_in_covered_gap": seq.dets.line[in_covered].tolist(),
                      "filtered_below_threshold": seq.dets.line[below].tolist(),
                      "filtered_other_class": seq.dets.line[other].tolist(),
                      "unassociated": seq.dets.line[rest].tolist()}}


def solve_sequence(seq: Sequence, domain: Domain, tracker_overrides: dict | None = None,
                   solver_overrides: dict | None = None, clingo_args: list[str] | None = None,
                   constants: dict[str, int] | None = None, window_overrides: dict | None = None,
                   progress=None, tracklets: list[Tracklet] | None = None) -> Run:
    """Track, generate facts, abduce (globally or window by window), and correct a sequence.

    ``tracklets``: Σ_trk's output made elsewhere (another tracker, or the truth of a simulated
    scene: :func:`with_tracks`) to abduce over instead of the domain's
    abduction tracker's; their ``det_index`` must point into ``seq.dets``. They are cut as the
    tracker's are (``FactConfig.cuts``: ``facts.split_gaps``, ``split_encounters``)."""
    from vxp.windowing import WindowConfig, solve_windowed

    timing = {}
    t0 = time.perf_counter()
    tcfg = tracker_config(domain, {**domain.abduction_tracker, **(tracker_overrides or {})})
    fcfg = FactConfig.from_dict(domain.facts)
    thresholds = Tracker(tcfg).scores(seq.dets)  # fitted once, for tracking and accounting
    if tracklets is None:
        tracklets = track_for_abduction(seq, domain, tracker_overrides, thresholds)
    ranks = p_true(seq.dets, true_share(tracklets, seq.dets), tracklets)
    model = sequence_model(seq, domain, tracklets, fcfg)
    tracklets, prior = split_tracklets(tracklets, **fcfg.cuts)
    scfg = SolverConfig.from_dict({**domain.solver, **(solver_overrides or {})})
    consts = {**domain.constants, **(constants or {})}
    wcfg = WindowConfig.from_dict({**domain.window, **(window_overrides or {})})
    timing["track"] = time.perf_counter() - t0
    # one orchestration: a sequence is explained window by window, a short one in a single
    # window, which is the global program (its alternatives and facts kept)
    w = solve_windowed(tracklets, seq.info, domain.modules, consts, fcfg, scfg, wcfg, ranks,
                       domain.class_ids, clingo_args, progress=progress, prior=prior, model=model)
    symbols, others, cost, facts = w.atoms, w.alternatives, w.cost, w.facts
    info: dict = {"optimal_models": w.optimal_models, "proven_optimal": w.proven_optimal,
                  "models_capped": w.capped, "windows": w.windows if len(w.windows) > 1 else [],
                  "stopped_by": [x["stopped_by"] for x in w.windows]}
    st = w.timing
    timing["solve"] = st["total"]
    timing["total"] = time.perf_counter() - t0
    info["estimates"] = model.report()
    return _finish(seq, domain, tracklets, facts, symbols, others, cost, info, st, timing, ranks,
                   (tcfg, thresholds), model.camera if tcfg.smooth else None)


def _finish(seq, domain, tracklets, facts, symbols, others, cost, info, st, timing, ranks,
            thresholds: tuple[TrackerConfig, np.ndarray] | None, camera: Camera | None = None,
            lag: int | None = None) -> Run:
    """MT_VXP and the explanation from the chosen model's atoms (shared by all solve modes);
    ``thresholds``: the tracker's settings and the scores its thresholds saw (for the
    accounting of every detection); ``camera``: the sequence's, where the corrected boxes are
    to be smoothed (None: as they are), each from the detections up to ``lag`` frames after
    it (None: its whole run)."""
    t2 = time.perf_counter()
    # the beliefs that shape the corrected tracks, read through the schema's classes
    # Any: clorm's stubs type a field of an instance as its field class, not its value
    fb: Any = unify([schema.SameObject, schema.Noise, schema.SeenInGap], symbols)
    links = sorted((a.trk1, a.trk2) for a in fb.query(schema.SameObject).all())
    noise = {a.trk for a in fb.query(schema.Noise).all()}
    seen = sorted((a.trk, a.trk1, a.trk2) for a in fb.query(schema.SeenInGap).all())
    woven, hidden = weave_sightings(tracklets, links, seen)
    corrected, objects = correct(tracklets, woven, noise | hidden)
    if camera is not None:
        corrected, smoothed = smooth_where_still(corrected, ~corrected.extra["interpolated"], camera,
                                                 lag)
        info.setdefault("estimates", {})["box_noise"] = smoothed
    timing["correct"] = time.perf_counter() - t2
    timing["total"] = timing.get("total", 0.0) + timing["correct"]
    tracks = [{"id": t.id, "class": domain.class_ids.get(t.cls, str(t.cls)), "start": t.start,
               "end": t.end, "observed": int(t.observed.sum()),
               "conf": int(round(1000 * float(ranks[t.det_index[t.observed]].mean())))
               if t.observed.any() else 0,
               # observed boxes, so that tools (vxp bench events, render) can place the track
               "boxes": [[int(f), *(round(float(v), 1) for v in b)]
                         for f, b in zip(t.frames[t.observed], t.boxes[t.observed])]}
              for t in tracklets]
    expl = Explanation.from_model(
        symbols, others, vocabulary=of_modules(tuple(domain.modules)),
        objects=[{"id": o.id, "tracks": o.tracks, "start": o.start, "end": o.end} for o in objects],
        optimal_models=info["optimal_models"], proven_optimal=info["proven_optimal"],
        models_capped=info["models_capped"], cost=cost,
        timing={"ground": st["ground"], "first_model": st["first_model"], "optimum": st["optimum"],
                "last_model": st["last_model"], **timing},
        # where every detection went (not for a stream: it has no table of all detections)
        tracks=tracks, accounting=_accounting(seq, tracklets, noise, *thresholds, domain.class_ids,
                                              hidden)
        if thresholds else {},
        windows=info.get("windows", []), search=_search_summary(info["stopped_by"]),
        estimates=info.get("estimates", {}),
        sequence=seq.name, domain=domain.name)
    return Run(seq, domain, tracklets, facts, expl, corrected, list(symbols), timing)


#: how a search may end, from the best to the worst (Explanation.search reports the worst)
STOPS = ("exhausted", "models", "conflicts", "time")


def _search_summary(stops: list[str]) -> dict:
    worst = max(stops, key=STOPS.index) if stops else "exhausted"
    return {"stopped_by": worst, "time_guard": "time" in stops,
            "windows_unproven": sum(s in ("conflicts", "time") for s in stops)}


def solve_online(seq: Sequence, domain: Domain, delay: int | None = None, step: int = 10,
                 on_final=None) -> Run:
    """Explain a sequence as if it arrived frame by frame (``OnlineExplainer``); ``on_final``
    is called with (frame, hypotheses) whenever hypotheses become final."""
    from vxp.windowing import OnlineExplainer

    t0 = time.perf_counter()
    ox = OnlineExplainer(domain, seq.info, delay, step)
    order = np.argsort(seq.dets.frame, kind="stable")
    frames = seq.dets.frame[order]
    for f in range(1, seq.info.length + 1):
        a, z = np.searchsorted(frames, f), np.searchsorted(frames, f, side="right")
        new = ox.push(f, seq.dets.subset(order[a:z]))
        if new and on_final:
            on_final(f, new)
    tracklets, w = ox.finish()
    info = {"optimal_models": w.optimal_models, "proven_optimal": w.proven_optimal,
            "models_capped": w.capped, "windows": w.windows,
            "stopped_by": [x["stopped_by"] for x in w.windows]}
    timing = {"solve": w.timing["total"], "total": time.perf_counter() - t0}
    # ranks as the stream had them when each detection arrived; no accounting of the stream.
    # Each box is smoothed from the detections up to the delay after it, after which the
    # stream's decisions are final anyway; the noise variances are the whole stream's.
    camera = ox.model.camera if ox.tracker.cfg.smooth and ox.model is not None else None
    return _finish(seq, domain, tracklets, None, w.atoms, [], w.cost, info, w.timing, timing,
                   np.asarray(ox.ranks), None, camera, ox.delay)


def sequence_model(seq: Sequence, domain: Domain, tracklets: list[Tracklet],
                   fcfg: FactConfig | None = None) -> SequenceModel:
    """The sequence's estimates the costs are made of (``vxp.evidence``), from the tracker's
    tracklets before any cut."""
    fcfg = fcfg or FactConfig.from_dict(domain.facts)
    n = seq.info.length
    return estimate(tracklets, seq.dets, 1, n, seq.info.width, seq.info.height,
                    EvidenceConfig.from_dict(domain.evidence),
                    links=lambda ts, m: fresh_shares(ts, fcfg, 1, n, m))


def track_for_abduction(seq: Sequence, domain: Domain, tracker_overrides: dict | None = None,
                        scores: np.ndarray | None = None):
    """Σ_trk as abduction wants it: the domain's ``abduction_tracker`` settings, tentative
    tracklets kept, for the encodings to judge (``scores``: the thresholds' scale, if known)."""
    tcfg = tracker_config(domain, {**domain.abduction_tracker, **(tracker_overrides or {})})
    tcfg.keep_tentative = True
    return Tracker(tcfg).run(seq.dets, list(domain.class_ids), scores)


def prepare_facts(seq: Sequence, domain: Domain, tracker_overrides: dict | None = None,
                  tracked: list[Tracklet] | None = None):
    """Σ_trk (or its ``tracked`` tracklets, made already) and the facts, as
    ``solve_sequence`` makes them (for queries and tools), but all of them: a question may
    read input facts the domain's modules do not."""
    fcfg = FactConfig.from_dict(domain.facts)
    if tracked is None:
        tracked = track_for_abduction(seq, domain, tracker_overrides)
    model = sequence_model(seq, domain, tracked, fcfg)
    tracklets, prior = split_tracklets(tracked, **fcfg.cuts)
    facts = make_facts(tracklets, seq.info, fcfg, p_true(seq.dets, true_share(tracked, seq.dets), tracked),
                       domain.class_ids,
                       prior=prior, model=model)
    return tracklets, facts


def query_sequence(seq: Sequence, domain: Domain, question: str, tracker_overrides: dict | None = None,
                   constants: dict[str, int] | None = None):
    """Answer an ASP question over the sequence's optimal explanations: the ones ``vxp
    solve`` finds. A sequence solve explains in one window is solved with the question
    beside the domain's modules (every optimal model counts); one it explains window by
    window is solved so (``solve_sequence``) and the question asked over that explanation's
    shown atoms with the sequence's input facts beside them (``vxp.query.ask_over``), so that
    solve and query never answer over different explanations."""
    from vxp.query import ask, ask_over
    from vxp.windowing import WindowConfig, plan

    consts = {**domain.constants, **(constants or {})}
    tracked = track_for_abduction(seq, domain, tracker_overrides)  # once, for both
    tracklets, facts = prepare_facts(seq, domain, tracker_overrides, tracked)
    fcfg = FactConfig.from_dict(domain.facts)
    if len(plan(tracklets, 1, seq.info.length, WindowConfig.from_dict(domain.window),
                fcfg.longest_gap)) > 1:
        run = solve_sequence(seq, domain, tracker_overrides, constants=constants, tracklets=tracked)
        return ask_over(facts.text, run.explanation.to_dict(), question)
    return ask(domain.modules, facts.text, question, consts, SolverConfig.from_dict(domain.solver))


def with_tracks(seq: Sequence, domain: Domain, tracks: Boxes,
                path: str | Path | None = None) -> tuple[Sequence, list[Tracklet]]:
    """``seq`` with another tracker's output (:func:`vxp.observations.read_tracks`, from
    ``path``) in place of its detections, and that output as tracklets (bridged over at most
    the abduction tracker's ``max_lost`` frames), for ``solve_sequence(seq, domain,
    tracklets=...)``: vxp explains and corrects the given tracks instead of its own. Tracks
    beyond the sequence's length extend it, as detections do (with a warning)."""
    info = seq.info
    if len(tracks) and tracks.frame.max() > info.length:
        if not info.inferred:
            warn(f"tracks reach frame {tracks.frame.max()}, beyond seqLength={info.length}; "
                 "extending the sequence", path)
        info = replace(info, length=int(tracks.frame.max()))
    max_gap = tracker_config(domain, domain.abduction_tracker).max_lost
    return (replace(seq, info=info, dets=tracks, det_path=Path(path) if path else None),
            tracklets_from_ids(tracks, tracks.ids, max_gap))


def track_only(seq: Sequence, config: TrackerConfig) -> Boxes:
    """Result rows of the tracker alone (confirmed tracks, observed and bridged frames),
    smoothed as ``config.smooth`` says."""
    tracklets = track_sequence(seq, config)
    rows = tracklets_to_boxes(tracklets, observed_only=not config.write_bridged)
    if config.smooth and tracklets:
        measured = np.concatenate([t.observed if config.write_bridged else t.observed[t.observed]
                                   for t in tracklets])
        cam = camera_of(tracklets, seq.dets, 1, seq.info.length)
        rows, _ = smooth_where_still(rows, measured, cam)
    return rows



def sequence_from_video(video: str | Path, domain: Domain, cache: str | Path,
                        progress=None, jobs: int = 1) -> Sequence:
    """Detections for a video (the built-in detectors for the domain's classes), cached in
    ``cache``: an existing cache newer than the video is reused."""
    from vxp.detection import detect_video, detectors_for, video_info
    from vxp.observations import SeqInfo, read_detections

    video, cache = Path(video), Path(cache)
    w, h, n, fps = video_info(video)
    if not (cache.is_file() and cache.stat().st_mtime >= video.stat().st_mtime):
        detect_video(video, detectors_for(domain.classes, names=domain.detectors), cache,
                     progress=progress, jobs=jobs)
    dets = read_detections(cache)
    info = SeqInfo(name=video.stem, width=w, height=h, length=max(n, int(dets.frame.max()) if len(dets) else n),
                   fps=fps)
    return Sequence(path=None, info=info, dets=dets, det_path=cache)


def default_example(domain: Domain) -> Path:
    if domain.example is None:
        raise VxpError(f"domain '{domain.name}' ships no example scene; give a SEQ_DIR")
    return domain.example
