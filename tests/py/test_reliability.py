"""Reliability: nothing lost, solver limits, atomic outputs, large values."""

import json
import subprocess
import sys

import pytest

from helpers import EXAMPLE, make_seq, vxp
from vxp.api import solve_sequence
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.simulation import SimConfig, simulate, write_scene


def accounted(run, seq, kept: float):
    """Every detection accounted for, and (so that "everything is noise" cannot pass) at least
    the share ``kept`` of them in the corrected tracks."""
    acc = run.explanation.accounting
    assert acc["in_tracks"] >= kept * acc["detections"], acc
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
    accounted(solve_sequence(seq, get_domain("pedestrians")), seq, 0.4)


def test_nothing_lost_on_simulated_data(tmp_path):
    cfg = SimConfig(seed=4, frames=200, objects=10)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    seq = read_sequence(tmp_path / "s")
    accounted(solve_sequence(seq, get_domain("pedestrians")), seq, 0.8)
    cfg = SimConfig(domain="faces", seed=4, frames=100, objects=4)
    write_scene(simulate(cfg), cfg, tmp_path / "f")
    seq = read_sequence(tmp_path / "f")
    accounted(solve_sequence(seq, get_domain("faces")), seq, 0.6)


@pytest.mark.slow
def test_conflict_budget_gives_best_model_marked_unproven(tmp_path):
    # a deterministic budget (not the clock) stops the search: the same on any machine
    cfg = SimConfig(seed=1, frames=300, objects=60)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    r = vxp("solve", tmp_path / "s", "--window", "0", "--conflicts", "1",
            "--explanation", tmp_path / "e.json")
    assert r.returncode == 0, r.stderr
    e = json.loads((tmp_path / "e.json").read_text())
    assert e["proven_optimal"] is False and e["optimal_models"] == 0
    assert e["search"] == {"stopped_by": "conflicts", "time_guard": False, "windows_unproven": 1}
    assert "conflict budget" in r.stderr and "not proven optimal" in r.stderr


def _busy(n=2, seconds=120):
    """n processes that keep the cores busy (a loaded CI machine)."""
    code = f"import time\nt=time.time()\nwhile time.time()-t<{seconds}: pass"
    return [subprocess.Popen([sys.executable, "-c", code]) for _ in range(n)]


def _without_timing(e: dict) -> dict:
    e = dict(e)
    e.pop("timing")
    e["windows"] = [{k: v for k, v in w.items() if k not in ("ground", "solve")}
                    for w in e["windows"]]
    return e


@pytest.mark.slow
def test_results_are_identical_on_a_busy_machine(tmp_path):
    # the crowded scene whose windows need the second search stage: the stages are decided
    # by conflict counts, so the cores' load cannot change what is found
    cfg = SimConfig(seed=2, frames=400, objects=40)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    outs = []
    for busy in (False, True):
        procs = _busy() if busy else []
        try:
            r = vxp("solve", tmp_path / "s", "--out", tmp_path / f"r{busy}.txt",
                    "--explanation", tmp_path / f"e{busy}.json")
        finally:
            for p in procs:
                p.kill()
        assert r.returncode == 0, r.stderr
        outs.append(((tmp_path / f"r{busy}.txt").read_bytes(),
                     _without_timing(json.loads((tmp_path / f"e{busy}.json").read_text()))))
    assert outs[0][0] == outs[1][0]
    assert outs[0][1] == outs[1][1]


def test_interrupted_write_keeps_the_previous_result(tmp_path):
    out = tmp_path / "r.txt"
    assert vxp("solve", "--out", out).returncode == 0
    before = out.read_text()
    bad = make_seq(tmp_path, ["1,-1,10,20,30,60,0.9", "2,-1,x,20,30,60,0.8"])
    assert vxp("solve", bad, "--out", out).returncode == 2
    assert out.read_text() == before
    assert not list(tmp_path.glob(".r.txt.*"))


def test_large_coordinates_and_frame_numbers(tmp_path):
    from vxp.observations import MAX_FRAME, MAX_PIXELS

    top = MAX_FRAME - 40
    rows = [f"{f},-1,{MAX_PIXELS - 9000 + 3 * (f - top):.1f},{MAX_PIXELS - 10000:.1f},4000,9000,50"
            for f in range(top, top + 30)]
    d = make_seq(tmp_path, rows, width=MAX_PIXELS, height=MAX_PIXELS, length=MAX_FRAME)
    r = vxp("solve", d, "--out", tmp_path / "r.txt", "--explanation", tmp_path / "e.json")
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "r.txt").read_text().splitlines()
    assert len(lines) == 30 and lines[0].startswith(f"{top},")
    e = json.loads((tmp_path / "e.json").read_text())
    # one stretch of frames with detections: one window, not MAX_FRAME / 150 of them
    assert len(e["windows"]) <= 1
    # a track entering from the right border at its first frame, every frame kept
    assert [r["type"] for r in e["events"] if r["type"] in ("enters", "appears")]


def test_values_beyond_clingos_integers_are_rejected(tmp_path):
    from vxp.observations import MAX_FRAME

    for row, want in ((f"{MAX_FRAME + 1},-1,10,20,30,60,0.9", "beyond the largest frame"),
                      ("3000000000,-1,10,20,30,60,0.9", "beyond the largest frame"),
                      ("1,-1,10,20,1e308,60,0.9", "box width 1e+308 is beyond"),
                      ("1,-1,10,20,30,60,1e308", "confidence 1e+308 is beyond")):
        d = make_seq(tmp_path / str(abs(hash(row))), [row], length=10)
        r = vxp("solve", d, "--out", tmp_path / "r.txt")
        assert r.returncode == 2 and want in r.stderr and "det.txt:1:" in r.stderr, r.stderr
        assert "Traceback" not in r.stderr and not (tmp_path / "r.txt").exists()
    d = make_seq(tmp_path / "w", ["1,-1,10,20,30,60,0.9"], width=10**10)
    r = vxp("solve", d)
    assert r.returncode == 2 and "seqinfo.ini:6: imWidth=10000000000 is beyond" in r.stderr, r.stderr


def test_video_that_cannot_be_opened(tmp_path):
    import pytest

    from vxp.detection import frames
    from vxp.errors import VxpError

    p = tmp_path / "v.mp4"
    p.write_bytes(b"not a video at all")
    with pytest.raises(VxpError) as e:
        list(frames(p))
    assert "v.mp4" in str(e.value)


def test_staged_core_search_reaches_the_same_optimum(tmp_path):
    # plain cores only, stratified or shrunk cores from the start, and the staged default
    # must agree on the optimum; the user's --opt-usc-shrink replaces the staging
    from vxp.abduction import SolverConfig, solve
    from vxp.api import prepare_facts

    cfg = SimConfig(seed=3, frames=150, objects=25)
    write_scene(simulate(cfg), cfg, tmp_path / "s")
    d = get_domain("pedestrians")
    _, facts = prepare_facts(read_sequence(tmp_path / "s"), d)
    costs = set()
    for plain, strat, user in ((5000, 20000, []), (10**9, 0, []), (0, 10**9, []), (0, 0, []),
                               (0, 0, ["--opt-usc-shrink=bin"])):
        res = solve(d.modules, facts.text, d.constants,
                    SolverConfig(plain_conflicts=plain, stratified_conflicts=strat,
                                 conflicts=10**6), user)
        assert res.proven_optimal and res.stopped_by in ("exhausted", "models")
        costs.add(tuple(res.best.cost))
    assert len(costs) == 1


def _children(pid: int) -> list[int]:
    import os

    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as fh:
                    if int(fh.read().rsplit(")", 1)[1].split()[1]) == pid:
                        out.append(int(d))
            except (OSError, ValueError, IndexError):
                pass
    return out


def test_ctrl_c_stops_a_solve_cleanly(tmp_path):
    import os
    import shutil
    import signal
    import time

    # a scene far too big to explain in one window soon, on any machine; interrupted once the
    # child has spent 3 s of CPU (past its imports: reading, tracking, facts or solving, all
    # of which must stop alike). SIGINT back to its default in the child: a shell that ran
    # the tests in the background may have it ignored, and Python then keeps it ignored
    cfg = SimConfig(seed=5, frames=300, objects=40)
    s = write_scene(simulate(cfg), cfg, tmp_path / "s")
    rows = (s / "det" / "det.txt").read_text().splitlines()
    tiles = 10  # the scene ten times over, 3000 frames, one window
    (s / "det" / "det.txt").write_text("".join(
        f"{int(r.split(',')[0]) + k * cfg.frames},{r.split(',', 1)[1]}\n" for k in range(tiles) for r in rows))
    ini = (s / "seqinfo.ini").read_text().replace(f"seqLength={cfg.frames}", f"seqLength={tiles * cfg.frames}")
    (s / "seqinfo.ini").write_text(ini)
    shutil.rmtree(s / "gt", ignore_errors=True)  # its truth is of one tile
    p = subprocess.Popen([sys.executable, "-m", "vxp", "solve", str(tmp_path / "s"), "--window", "0",
                          "--conflicts", "100000000", "--out", str(tmp_path / "r.txt")],
                         stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    tick = os.sysconf("SC_CLK_TCK")
    while p.poll() is None:
        with open(f"/proc/{p.pid}/stat") as fh:
            utime, stime = (int(x) for x in fh.read().rsplit(")", 1)[1].split()[11:13])
        if (utime + stime) / tick >= 3.0:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130 and "interrupted" in err and "Traceback" not in err, err
    assert not (tmp_path / "r.txt").exists()


@pytest.mark.slow
def test_batch_workers_end_with_their_parent_even_when_it_is_killed(tmp_path):
    import os
    import signal
    import time

    for k in range(4):
        cfg = SimConfig(seed=40 + k, frames=400, objects=30)
        write_scene(simulate(cfg), cfg, tmp_path / "data" / f"s{k}")
    p = subprocess.Popen([sys.executable, "-m", "vxp", "batch", str(tmp_path / "data"), "--out",
                          str(tmp_path / "out"), "--jobs", "2"], stderr=subprocess.DEVNULL)
    workers: list[int] = []
    for _ in range(300):  # until the pool's workers run (the pool spawns them at once)
        time.sleep(0.1)
        workers = [c for c in _children(p.pid) if c != p.pid]
        if len(workers) >= 2:
            break
    assert workers, "the batch started no workers"
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    for _ in range(200):
        alive = [w for w in workers if os.path.exists(f"/proc/{w}") and
                 open(f"/proc/{w}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
        if not alive:
            break
        time.sleep(0.1)
    assert not alive, f"workers {alive} outlived their killed parent"
