"""Windowed abduction: one covering window is the global program; windows agree closely."""


import numpy as np
import pytest

from helpers import EXAMPLE
from vxp.abduction import SolverConfig, solve
from vxp.api import solve_sequence, track_for_abduction
from vxp.confidence import rank_confidence
from vxp.domains import get_domain
from vxp.facts import FactConfig, make_facts
from vxp.observations import read_sequence
from vxp.scoring import evaluate
from vxp.windowing import WindowConfig, solve_windowed, windows


def test_windows_cover_the_video_with_overlap():
    w = windows(1, 1000, WindowConfig(300, 100))
    assert w[0] == (1, 300) and w[-1][1] == 1000
    assert all(b2 > a2 and a2 <= b1 - 99 for (a1, b1), (a2, b2) in zip(w, w[1:]))
    assert windows(1, 200, WindowConfig(300, 100)) == [(1, 200)]
    assert windows(1, 5000, WindowConfig(0, 0)) == [(1, 5000)]


def test_one_window_over_the_video_is_exactly_the_global_explanation():
    d = get_domain("pedestrians")
    seq = read_sequence(EXAMPLE)
    tl = track_for_abduction(seq, d)
    ranks = rank_confidence(seq.dets.conf, seq.dets.cls)
    fcfg = FactConfig.from_dict(d.facts)
    facts = make_facts(tl, seq.info, fcfg, ranks, d.class_ids)
    glob = solve(d.modules, facts.text, d.constants, SolverConfig(max_models=1))
    win = solve_windowed(tl, seq.info, d.modules, d.constants, fcfg, SolverConfig(max_models=1),
                         WindowConfig(length=10_000, overlap=0), ranks, d.class_ids)
    assert len(win.windows) == 1
    assert sorted(str(s) for s in win.atoms) == glob.best.atoms


def test_small_windows_keep_identities_consistent_and_scores_close():
    d = get_domain("pedestrians")
    d.facts["max_gap"] = 20  # windows must overlap by at least the longest link
    seq = read_sequence(EXAMPLE)
    g = solve_sequence(seq, d, window_overrides={"length": 0})
    w = solve_sequence(seq, d, window_overrides={"length": 30, "overlap": 20})
    assert len(w.explanation.windows) > 2
    # the windows' committed links form chains: a track has at most one successor/predecessor
    links = [(r["trk1"], r["trk2"]) for r in w.explanation.beliefs if r["type"] == "same_object"]
    assert len({a for a, _ in links}) == len(links) and len({b for _, b in links}) == len(links)
    # every needed start and end is explained once: objects' tracks never overlap in time
    spans = {t.id: (t.start, t.end) for t in w.tracklets}
    for o in w.explanation.objects:
        ts = [spans[t] for t in o["tracks"]]
        assert all(a[1] < b[0] for a, b in zip(ts, ts[1:]))
    per, _ = evaluate([("g", seq.gt, g.corrected, seq.info.length),
                       ("w", seq.gt, w.corrected, seq.info.length)])
    assert abs(per[0]["MOTA"] - per[1]["MOTA"]) <= 3 and abs(per[0]["IDF1"] - per[1]["IDF1"]) <= 5


def test_windows_commit_their_first_optimal_model_without_enumerating_the_rest(monkeypatch):
    import vxp.windowing as windowing

    d = get_domain("pedestrians")
    d.facts["max_gap"] = 20
    seq = read_sequence(EXAMPLE)
    caps = []
    real = windowing.solve

    def spy(modules, facts, constants, cfg, clingo_args):
        caps.append(cfg.max_models)
        return real(modules, facts, constants, cfg, clingo_args)

    monkeypatch.setattr(windowing, "solve", spy)
    w = solve_sequence(seq, d, window_overrides={"length": 30, "overlap": 20})
    assert len(w.explanation.windows) > 2 and set(caps) == {1}
    assert w.explanation.optimal_models == 1 and w.explanation.proven_optimal
    # the same search enumerating every optimal model commits the same first one
    caps.clear()

    def spy_all(modules, facts, constants, cfg, clingo_args):
        from dataclasses import replace
        caps.append(0)
        return real(modules, facts, constants, replace(cfg, max_models=0), clingo_args)

    monkeypatch.setattr(windowing, "solve", spy_all)
    every = solve_sequence(seq, d, window_overrides={"length": 30, "overlap": 20})
    assert caps and np.array_equal(every.corrected.box, w.corrected.box)
    assert sorted(every.explanation.atoms) == sorted(w.explanation.atoms)


def test_online_mode_commits_within_the_delay_and_stays_close():
    from vxp.api import solve_online, tracker_config
    from vxp.windowing import OnlineExplainer

    d = get_domain("pedestrians")
    seq = read_sequence(EXAMPLE)
    step = 5

    floor = tracker_config(d, d.abduction_tracker).max_lost + 1
    assert OnlineExplainer(d, seq.info, 2, step).delay == floor  # at least max_lost + 1
    delay = max(20, floor)
    assert OnlineExplainer(d, seq.info, delay, step).delay == delay
    finals = []
    run = solve_online(seq, d, delay=delay, step=step, on_final=lambda f, hyps: finals.append((f, hyps)))
    assert run.explanation.windows and finals
    # latency against the stream's own tracklets (its confidence scale is fitted on what it
    # has seen, so they differ from the offline ones); cut pieces keep their ids as it grows
    spans = {t.id: (t.start, t.end) for t in run.tracklets}
    lat = [frame - min(side.arguments[0].number if side.name == "gap" else
                       spans[t][0 if side.name == "start" else 1] for side, t in h.explains)
           for frame, hyps in finals for h in hyps]
    assert max(lat) <= delay + step  # final no later than delay + step frames after the fact
    g = solve_sequence(seq, d, window_overrides={"length": 0})
    per, _ = evaluate([("g", seq.gt, g.corrected, seq.info.length),
                       ("o", seq.gt, run.corrected, seq.info.length)])
    assert abs(per[0]["MOTA"] - per[1]["MOTA"]) <= 5 and abs(per[0]["IDF1"] - per[1]["IDF1"]) <= 8


def test_online_facts_confidence_stays_on_the_facts_scale_whatever_the_tracker_scale():
    from vxp.windowing import OnlineExplainer

    d = get_domain("pedestrians")
    d.tracker.update(confidence="raw", min_conf=0.0)
    d.abduction_tracker.update(confidence="raw", min_conf=0.0)
    seq = read_sequence(EXAMPLE)
    ox = OnlineExplainer(d, seq.info, 20, 10)
    for f in range(1, 31):
        ox.push(f, seq.dets.subset(seq.dets.frame == f))
    ranks, scores = np.asarray(ox.ranks), np.asarray(ox.scores)
    assert len(ranks) == int((seq.dets.frame <= 30).sum())
    assert ranks.min() > 0 and ranks.max() <= 1  # ranks (or mixture scores), never raw ACF
    assert np.allclose(scores, seq.dets.conf[np.argsort(seq.dets.frame, kind="stable")][:len(scores)])


def test_complex_events_over_committed_hypotheses_survive_later_windows(tmp_path):
    # a passing_behind whose occlusion one window commits is derived again by the next window
    # (which sees both objects but no longer decides the gap): windows give the global events
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(domain="movies", seed=13, frames=480, objects=10)
    seq = read_sequence(write_scene(simulate(cfg), cfg, tmp_path / "movie"))
    d = get_domain("movies")

    def complex_events(window):
        expl = solve_sequence(seq, d, window_overrides=window).explanation
        return len(expl.windows or []), sorted((r["type"], r["t1"], r["t2"]) for r in expl.events
                                               if r["type"] in ("passing_behind", "moving_together"))

    _, glob = complex_events({"length": 0})
    assert any(k == "passing_behind" for k, _, _ in glob)
    n, windowed = complex_events({"length": 300, "overlap": 150})  # three windows
    assert n > 2 and windowed == glob


@pytest.mark.slow
def test_an_occlusion_in_turn_across_a_window_seam_is_kept_whole(tmp_path):
    # a simulated crowd given the truth's association: its occlusion in turn (67-78) lies in
    # the overlap of the first two 100-frame windows (1-100, 51-150); one window commits it
    # and the next derives occludes/5 and occluded_in_turn/6 from it again: the same as one
    # global window
    from vxp.api import with_tracks
    from vxp.benchmarking import scene_truth, truth_tracks
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(seed=31, frames=300, objects=20)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    d = get_domain("pedestrians")
    seq, given = with_tracks(read_sequence(tmp_path / "s"), d,
                             truth_tracks(read_sequence(tmp_path / "s").dets, scene_truth(tmp_path / "s")))

    def in_turn(window: dict) -> tuple[list, set]:
        ev = solve_sequence(seq, d, tracklets=given, window_overrides=window).explanation.events
        occ = {(e["trk1"], e["trk2"], e["trk3"], e["t1"], e["t2"]) for e in ev if e["type"] == "occludes"}
        return [e for e in ev if e["type"] == "occluded_in_turn"], occ

    whole, _ = in_turn({"length": 1000})
    assert whole, "the scene should hold an occlusion in turn"
    windowed, occ = in_turn({"length": 100, "overlap": 50})
    assert windowed == whole
    assert all((e["trk1"], e["trk2"], e["trk3"], e["t1"], e["t2"]) in occ for e in windowed)


@pytest.mark.slow
def test_an_occlusion_across_the_trackers_swap_is_the_same_in_windows(tmp_path):
    # in seed 24's scene one person passes behind another at frames 408-425, where the
    # tracker swaps the two (events/occludes_crossed); it lies in the overlap of two
    # 100-frame windows
    from dataclasses import replace

    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(seed=24, frames=600, objects=20)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    seq, d = read_sequence(tmp_path / "s"), get_domain("pedestrians")
    # weights under which this scene's best explanation holds the crossed occlusion (the
    # test is of windowing, not of the domain's weights, which choose otherwise here)
    d = replace(d, evidence={**d.evidence, "detection_weight": 0.5, "tracker_weight": 2.0})

    def crossed(window: dict) -> list:
        ev = solve_sequence(seq, d, window_overrides=window).explanation.events
        occ = {(e["trk1"], e["trk2"], e["trk3"], e["t1"], e["t2"]) for e in ev if e["type"] == "occludes"}
        out = [e for e in ev if e["type"] == "occluded_crossed"]
        assert all((e["trk1"], e["trk2"], e["trk3"], e["t1"], e["t2"]) in occ for e in out)
        return out

    whole = crossed({"length": 1000})
    assert whole, "the scene should hold an occlusion across a swap"
    assert crossed({"length": 100, "overlap": 50}) == whole


def test_query_answers_over_the_windows_solve_uses(tmp_path):
    # a scene solve explains in several windows: query answers over that very explanation,
    # and a question may read the input facts beside its atoms
    from vxp.api import query_sequence
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(seed=5, frames=700, objects=12)
    seq = read_sequence(write_scene(simulate(cfg), cfg, tmp_path / "sim"), "det/det.txt", with_gt=False)
    d = get_domain("pedestrians")
    run = solve_sequence(seq, d)
    assert len(run.explanation.windows) > 1
    exits = sorted(a for a in run.explanation.atoms if a.startswith("exits("))
    ans = query_sequence(seq, d, "exits(B,T,F)")
    assert sorted(f"exits({','.join(v)})" for v, _ in ans.rows) == exits and ans.models == 1
    kept = {int(t) for (t,), _ in query_sequence(seq, d, "long(T) :- track_len(T,N), N > 100, "
                                                          "not noise(T).").rows}
    noise = {r["trk"] for r in run.explanation.beliefs if r["type"] == "noise"}
    assert kept and not kept & noise


def test_online_joins_weak_detections_before_and_after_a_track_as_the_offline_tracker():
    # a walker detected weakly in frames 1-6 (a track is only born at a confident one), then
    # confidently, missed at 27 and weakly from 28 on (a lost track takes no weak one); a
    # weak stranger far away: online, as offline (vxp.tracking.extend_ends), the walker's
    # weak detections join its track, once they can no longer go on and none is final yet
    from vxp.observations import Boxes, SeqInfo
    from vxp.windowing import OnlineExplainer

    rows = [(f, 10 + 5 * (f - 1), 100, 40, 100, 0.2 if f <= 6 or f >= 28 else 0.9)
            for f in range(1, 36) if f != 27]
    rows += [(f, 500 - 5 * (f - 1), 300, 40, 100, 0.2) for f in range(3, 12)]
    a = np.array(sorted(rows), float)
    dets = Boxes(a[:, 0].astype(int), np.full(len(a), -1), a[:, 1:5], a[:, 5],
                 np.ones(len(a), int), np.arange(1, len(a) + 1))
    d = get_domain("pedestrians")
    d.tracker.update(confidence="raw", min_conf=0.5, low_conf=0.0, hits_to_confirm=2, max_lost=5)
    assert d.abduction_tracker["leftovers"]
    ox = OnlineExplainer(d, SeqInfo("walk", 800, 600, 60), delay=20, step=5)
    for f in range(1, 61):
        ox.push(f, dets.subset(dets.frame == f))
    tl, _ = ox.finish()
    walker = [t for t in tl if t.boxes[0, 1] < 200]
    assert all(not t.unsure for t in walker)
    assert min(t.start for t in walker) == 1 and max(t.end for t in walker) == 35
    # one track cut at its gap by the cuts (facts.split_gaps) at most: the pieces' ids are
    # those of one track
    from vxp.cuts import PIECES

    assert len({t.id // PIECES for t in walker}) == 1
    seen = sorted(int(r) for t in walker for r in t.det_index[t.observed])
    assert seen == sorted(int(k) for k in np.flatnonzero(a[:, 2] == 100))  # every row once
    [stranger] = [t for t in tl if t.boxes[0, 1] >= 200]
    assert stranger.unsure and (stranger.start, stranger.end) == (3, 11)
    # a track a final hypothesis names already keeps its pieces: nothing joins before it
    # (the walker's confident track is the third made, after its weak start and the stranger)
    ox = OnlineExplainer(d, SeqInfo("walk", 800, 600, 60), delay=20, step=5)
    ox.final_tracks.add(3)
    for f in range(1, 61):
        ox.push(f, dets.subset(dets.frame == f))
    tl, _ = ox.finish()
    walker = [t for t in tl if t.boxes[0, 1] < 200]
    assert [(t.start, t.unsure) for t in walker if t.start < 7] == [(1, True)]
    assert max(t.end for t in walker if not t.unsure) == 35  # joined after it, as before
