"""Reliability: nothing lost, solver limits, atomic outputs, large values."""

import json


from helpers import EXAMPLE, make_seq, vxp
from vxp.api import solve_sequence
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.simulation import SimConfig, simulate, write_scene


def accounted(run, seq):
    acc = run.explanation.accounting
    parts = ("in_tracks", "noise", "seen_in_covered_gap", "filtered_below_threshold",
             "filtered_other_class", "unassociated")
    assert sum(acc[k] for k in parts) == acc["detections"] == len(seq.dets)
    assert acc["unassociated"] == 0
    named = sorted(sum((acc["lines"][k] for k in acc["lines"]), []))
    kept = run.corrected.extra["interpolated"]
    # every detection is either shown in a corrected track or named with its line
    assert int((~kept).sum()) == acc["in_tracks"]
    assert len(named) + acc["in_tracks"] == len(seq.dets)
    assert set(named) <= set(seq.dets.line.tolist())


def test_nothing_lost_on_real_data():
    seq = read_sequence(EXAMPLE)
    accounted(solve_sequence(seq, get_domain("pedestrians")), seq)


def test_nothing_lost_on_simulated_data(tmp_path):
    cfg = SimConfig(seed=4, frames=200, objects=10)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    seq = read_sequence(tmp_path / "s")
    accounted(solve_sequence(seq, get_domain("pedestrians")), seq)
    cfg = SimConfig(domain="faces", seed=4, frames=100, objects=4)
    write_scene(simulate(cfg), cfg, tmp_path / "f")
    seq = read_sequence(tmp_path / "f")
    accounted(solve_sequence(seq, get_domain("faces")), seq)


def test_time_limit_gives_best_model_marked_unproven(tmp_path):
    cfg = SimConfig(seed=1, frames=300, objects=60)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    r = vxp("solve", tmp_path / "s", "--window", "0", "--time-limit", "0.1",
            "--explanation", tmp_path / "e.json", "--", "--opt-strategy=bb")
    assert r.returncode == 0, r.stderr
    e = json.loads((tmp_path / "e.json").read_text())
    assert e["proven_optimal"] is False and e["optimal_models"] == 0
    assert "not proven optimal" in r.stderr


def test_interrupted_write_keeps_the_previous_result(tmp_path):
    out = tmp_path / "r.txt"
    assert vxp("solve", "--out", out).returncode == 0
    before = out.read_text()
    bad = make_seq(tmp_path, ["1,-1,10,20,30,60,0.9", "2,-1,x,20,30,60,0.8"])
    assert vxp("solve", bad, "--out", out).returncode == 2
    assert out.read_text() == before
    assert not list(tmp_path.glob(".r.txt.*"))


def test_large_coordinates_and_frame_numbers(tmp_path):
    rows = [f"{f},-1,{200000 + 3 * f:.1f},{100000:.1f},4000,9000,50,-1,-1,-1"
            for f in range(100_000_000, 100_000_030)]
    d = make_seq(tmp_path, rows, width=1_000_000, height=1_000_000, length=100_000_100)
    r = vxp("solve", d, "--out", tmp_path / "r.txt", "--window", "0")
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "r.txt").read_text().splitlines()
    assert len(lines) == 30 and lines[0].startswith("100000000,")


def test_video_that_cannot_be_opened(tmp_path):
    from vxp.detection import frames
    import pytest
    from vxp.errors import VxpError

    p = tmp_path / "v.mp4"
    p.write_bytes(b"not a video at all")
    with pytest.raises(VxpError) as e:
        list(frames(p))
    assert "v.mp4" in str(e.value)


def test_staged_core_search_reaches_the_same_optimum(tmp_path):
    # plain cores, shrunk cores from the start, and the staged default must agree on the
    # optimum; the user's --opt-usc-shrink replaces the staging
    from vxp.abduction import SolverConfig, _args, solve
    from vxp.api import prepare_facts

    cfg = SimConfig(seed=3, frames=150, objects=25)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    d = get_domain("pedestrians")
    _, facts = prepare_facts(read_sequence(tmp_path / "s"), d)
    costs = set()
    for shrink, after in (("", 0.5), ("min", 0.0), ("min", 0.001), ("bin", 0.0)):
        res = solve(d.modules, facts.text, d.constants, SolverConfig(shrink=shrink, shrink_after=after))
        assert res.proven_optimal
        costs.add(tuple(res.best.cost))
    assert len(costs) == 1
    c, args = _args(SolverConfig(), {}, ["--opt-usc-shrink=inv"])
    assert (c.shrink, c.shrink_after) == ("inv", 0) and "--opt-usc-shrink=inv" in args
