"""Property-based tests (hypothesis): random detection files, valid and corrupted, through
track and solve. Set VXP_PROPERTY_EXAMPLES for a longer run (the benchmark uses 2000)."""

import os

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vxp.api import solve_sequence, track_only, tracker_config
from vxp.domains import get_domain
from vxp.errors import VxpError
from vxp.observations import read_sequence

N = int(os.environ.get("VXP_PROPERTY_EXAMPLES", "100"))
SETTINGS = settings(max_examples=N, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
W, H, FRAMES = 640, 480, 40


@st.composite
def det_rows(draw):
    """A few walkers (with misses) plus clutter, as MOTChallenge rows."""
    rows = []
    for _ in range(draw(st.integers(0, 5))):
        f0 = draw(st.integers(1, FRAMES))
        n = draw(st.integers(1, FRAMES))
        x, y = draw(st.floats(-50, W)), draw(st.floats(0, H - 60))
        vx = draw(st.floats(-15, 15))
        h = draw(st.floats(30, 200))
        miss = draw(st.floats(0, 0.5))
        conf = draw(st.floats(-5, 100))
        for k in range(n):
            f = f0 + k
            if f > FRAMES or draw(st.floats(0, 1)) < miss:
                continue
            rows.append(f"{f},-1,{x + vx * k:.2f},{y:.2f},{0.4 * h:.2f},{h:.2f},{conf:.3f},-1,-1,-1")
    for _ in range(draw(st.integers(0, 10))):
        rows.append(f"{draw(st.integers(1, FRAMES))},-1,{draw(st.floats(0, W)):.1f},"
                    f"{draw(st.floats(0, H)):.1f},{draw(st.floats(1, 100)):.1f},"
                    f"{draw(st.floats(1, 200)):.1f},{draw(st.floats(-1, 1)):.3f},-1,-1,-1")
    if rows and draw(st.booleans()):  # an outlying confidence, far beyond the others
        k = draw(st.integers(0, len(rows) - 1))
        parts = rows[k].split(",")
        parts[6] = str(draw(st.sampled_from([300.0, 1e5, -1e5, 999999.0])))
        rows[k] = ",".join(parts)
    if draw(st.booleans()):  # a comment line somewhere
        rows.insert(draw(st.integers(0, len(rows))), "# written by some detector")
    return rows


def write(tmp_path, rows, name="s"):
    d = tmp_path / name
    (d / "det").mkdir(parents=True, exist_ok=True)
    (d / "det" / "det.txt").write_bytes("".join(r + "\n" for r in rows).encode("utf-8",
                                                                             "surrogateescape"))
    (d / "seqinfo.ini").write_text(f"[Sequence]\nname=s\nframeRate=10\nseqLength={FRAMES}\n"
                                   f"imWidth={W}\nimHeight={H}\n")
    return d


DOMAIN = get_domain("pedestrians")


def check_invariants(run, seq):
    spans = {t.id: (t.start, t.end) for t in run.tracklets}
    by_id = {t.id: t for t in run.tracklets}
    for o in run.explanation.objects:  # tracks of one object never overlap in time
        ts = [spans[t] for t in o["tracks"]]
        assert all(a[1] < b[0] for a, b in zip(ts, ts[1:])), o
    c = run.corrected  # interpolated boxes lie between their anchors
    for oid in np.unique(c.ids):
        m = c.ids == oid
        f, b, interp = c.frame[m], c.box[m], c.extra["interpolated"][m]
        order = np.argsort(f)
        f, b, interp = f[order], b[order], interp[order]
        assert np.all(np.diff(f) == 1)
        for i in np.flatnonzero(interp):
            lo, hi = np.flatnonzero(~interp[:i]), np.flatnonzero(~interp[i:])
            if len(lo) and len(hi):
                a, z = b[lo[-1]], b[i + hi[0]]
                assert np.all(b[i] >= np.minimum(a, z) - 1e-6) and np.all(b[i] <= np.maximum(a, z) + 1e-6)
    from vxp.evidence import BORDER_PER_MILLE

    margin = BORDER_PER_MILLE / 1000
    for r in run.explanation.events:  # shown events' preconditions hold on the input boxes
        if r["type"] in ("enters", "exits"):
            t = by_id[r["trk"]]
            x, y, w, h = t.boxes[0] if r["type"] == "enters" else t.boxes[-1]
            near = {"left": x <= margin * W + 1, "right": x + w >= W - margin * W - 1,
                    "top": y <= margin * H + 1, "bottom": y + h >= H - margin * H - 1}
            assert near[r["border"]], r
        if r["type"] == "occludes":
            a, b, occ = by_id[r["trk1"]], by_id[r["trk2"]], by_id[r["trk3"]]
            assert occ.start <= r["t1"] and occ.end >= r["t2"]
            if a.id == b.id:  # a gap inside the track: seen at both ends, only predicted between
                i, j = r["t1"] - a.start, r["t2"] - a.start
                assert a.observed[i] and a.observed[j] and not a.observed[i + 1:j].any(), r
            else:
                assert a.end == r["t1"] and b.start == r["t2"], r
            for trk, fr in ((a, r["t1"]), (b, r["t2"])):
                bx, ob = trk.boxes[fr - trk.start], occ.boxes[fr - occ.start]
                assert bx[0] < ob[0] + ob[2] + 1 and ob[0] < bx[0] + bx[2] + 1, r


@SETTINGS
@given(rows=det_rows())
def test_valid_files_track_and_solve_and_invariants_hold(tmp_path_factory, rows):
    d = write(tmp_path_factory.mktemp("p"), rows)
    seq = read_sequence(d)
    assert len(seq.dets) == sum(not r.startswith("#") for r in rows)
    track_only(seq, tracker_config(DOMAIN))
    run = solve_sequence(seq, DOMAIN)
    acc = run.explanation.accounting  # nothing lost
    assert acc["in_tracks"] + acc["noise"] + acc["seen_in_covered_gap"] + \
        acc["filtered_below_threshold"] + acc["filtered_other_class"] == acc["detections"] == len(seq.dets)
    assert acc["unassociated"] == 0
    check_invariants(run, seq)


#: "\udcff" is written as the raw byte 0xff (not UTF-8); "3e9" a frame beyond clingo's integers
CORRUPTIONS = st.sampled_from(["abc", "", "nan", "inf", "-0", "1e400", "0", "-5", "\udcff", "1,2",
                               "1e308", "3e9", "#"])


@SETTINGS
@given(rows=det_rows(), where=st.integers(0, 10_000), col=st.integers(0, 9), bad=CORRUPTIONS)
def test_corrupted_files_give_a_clear_error_or_a_result(tmp_path_factory, rows, where, col, bad):
    rows = list(rows) or ["1,-1,10,10,20,40,5,-1,-1,-1"]
    data = [k for k, r in enumerate(rows) if not r.startswith("#")] or [0]
    if rows[data[0]].startswith("#"):
        rows[data[0]] = "1,-1,10,10,20,40,5,-1,-1,-1"
    i = data[where % len(data)]
    parts = rows[i].split(",")
    parts[col] = bad
    rows[i] = ",".join(parts)
    d = write(tmp_path_factory.mktemp("c"), rows)
    try:
        seq = read_sequence(d)
    except VxpError as e:
        assert e.path and e.path.endswith("det.txt") and e.line is not None, str(e)
        return
    run = solve_sequence(seq, DOMAIN)
    check_invariants(run, seq)
