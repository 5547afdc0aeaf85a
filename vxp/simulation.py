"""``vxp simulate``: scenes whose true events are known, to measure explanations themselves.

The world: people (boxes) walk with piecewise constant velocity plus noise; most enter and
leave through the left and right borders, some are in view from the start; a depth order
(the lower a box's bottom edge, the nearer the person) decides who hides whom, and a person
counts as occluded when nearer boxes cover more than ``occlusion`` of it; some people walk in
groups (same velocity, side by side). In the faces domain every person carries a face box in
the upper part of their box, seen by a detector of its own.

The detector misses visible people at ``miss_rate`` (more often when partly covered, always
when occluded beyond the threshold), jitters boxes by ``jitter`` times their height, lowers
confidence with occlusion, and adds short, low-confidence false positives (``fp_rate`` of the
true detections). Everything is drawn from one seeded generator: a seed gives one scene.

Output, a MOTChallenge folder: ``seqinfo.ini``, ``det/det.txt`` (class in column 8),
``gt/gt.txt`` (MOT15 form), ``gt/false_positives.txt`` (the false detections, ids from
100001, so that a scorer can tell them apart) and ``gt/events.json``: the true events and
beliefs as atoms in the explanation's syntax, over ground-truth object ids (an occlusion's
atom names the person who hid the object longest in the gap, its ``occluders`` everyone who
hid it there).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vxp.errors import VxpError
from vxp.files import atomic_write
from vxp.observations import CLASS_IDS

FP_ID0 = 100001


@dataclass
class SimConfig:
    domain: str = "pedestrians"
    seed: int = 0
    frames: int = 600
    objects: int = 20
    width: int = 1280
    height: int = 720
    fps: int = 25
    miss_rate: float = 0.10
    fp_rate: float = 0.05
    jitter: float = 0.03
    occlusion: float = 0.5  #: covered share beyond which a person is occluded
    group_share: float = 0.2  #: share of people who walk with a partner
    speed: float = 0.8  #: mean walking speed, box heights per second
    #: a harder world (``--hard``), each part as in real footage: misses in runs (a detector
    #: that loses someone tends to for a while) at the same rate, false detections that
    #: persist on one spot or duplicate a true box, perspective (height by foot row), walks
    #: that stop, turn back and drift across, a panning camera, and faces seen without their
    #: person's box plus false faces
    hard: bool = False


@dataclass
class Person:
    id: int
    frames: np.ndarray  # frames the person is in the world (may be outside the image)
    boxes: np.ndarray  # (n, 4) ltwh
    group: int = 0


def _walk(rng, cfg: SimConfig, pid: int, t0: int, h: float, y_bottom: float, from_left: bool,
          inside: bool, cam: np.ndarray, x0: float | None = None,
          vx: float | None = None) -> Person:
    """One person's path in the world: piecewise constant velocity with small noise, from
    just outside the camera's view (``cam``: its offset per frame, ``_camera``) until out of
    it, so that everyone enters and exits through the image's border."""
    W = cfg.width
    w = 0.4 * h
    if vx is None:
        vx = (1 if from_left else -1) * cfg.speed * h / cfg.fps * rng.uniform(0.6, 1.4)
    if x0 is None:
        x0 = rng.uniform(0.1 * W, 0.9 * W - w) if inside else (-w + 1 if from_left else W - 1)
        x0 += cam[t0]
    frames, boxes = [], []
    x, y, v, vy = x0, y_bottom - h, vx, 0.0
    t = t0
    while t <= cfg.frames:
        frames.append(t)
        boxes.append((x, y, w, h))
        if rng.random() < 1.5 / cfg.fps / 2:  # a change of pace about every 2 s
            v = np.sign(v) * abs(v) * rng.uniform(0.7, 1.3)
            vy = rng.normal(0, 0.05 * h / cfg.fps)
            if cfg.hard:
                u = rng.random()
                if u < 0.15:  # stops for a while
                    stop = int(rng.integers(cfg.fps, 3 * cfg.fps))
                    for _ in range(stop):
                        t += 1
                        if t > cfg.frames:
                            break
                        frames.append(t)
                        boxes.append((x, y, w, h))
                elif u < 0.25:  # turns back
                    v = -v
                elif u < 0.4:  # drifts across the street
                    vy = rng.normal(0, 0.3 * h / cfg.fps)
        x += v + rng.normal(0, 0.01 * h)
        y = float(np.clip(y + vy, 0.05 * cfg.height, cfg.height - h))
        if cfg.hard:  # perspective: as tall as the foot row says
            foot = y + h
            h = height_at(cfg, foot)
            w, y = 0.4 * h, foot - h
        t += 1
        if t <= cfg.frames and (x - cam[t] > W + 2 or x - cam[t] + w < -2):
            break
    return Person(pid, np.array(frames), np.array(boxes, float))


def height_at(cfg: SimConfig, foot: float) -> float:
    """A person's box height at a foot row (``--hard``): a camera over a ground plane, people
    near the horizon (45 % down) small, at the bottom edge 38 % of the image tall."""
    r = (foot / cfg.height - 0.45) / 0.55
    return float(np.clip(0.06 + 0.32 * r, 0.06, 0.38) * cfg.height)


def _visible(b: np.ndarray, W: int, H: int) -> np.ndarray:
    return (b[:, 0] < W) & (b[:, 0] + b[:, 2] > 0) & (b[:, 1] < H) & (b[:, 1] + b[:, 3] > 0)


def _coverage(box: np.ndarray, covers: np.ndarray, samples: int = 12) -> float:
    """Share of ``box`` under the union of ``covers`` (grid sampling)."""
    if len(covers) == 0:
        return 0.0
    xs = box[0] + (np.arange(samples) + 0.5) / samples * box[2]
    ys = box[1] + (np.arange(samples) + 0.5) / samples * box[3]
    gx, gy = np.meshgrid(xs, ys)
    hit = np.zeros(gx.shape, bool)
    for c in covers:
        hit |= (gx >= c[0]) & (gx <= c[0] + c[2]) & (gy >= c[1]) & (gy <= c[1] + c[3])
    return float(hit.mean())


def _people(rng, cfg: SimConfig, cam: np.ndarray) -> list[Person]:
    """Everyone who walks through the scene, some in pairs (``cam``: the camera's offset per
    frame)."""
    H = cfg.height
    people: list[Person] = []
    pid = 1
    # about a quarter of the people one 600-frame stretch holds are in view from the start
    n_inside = max(1, round(cfg.objects * min(1.0, 600 / cfg.frames) / 4)) if cfg.objects else 0
    group = 1
    while pid <= cfg.objects:
        inside = pid <= n_inside
        t0 = 1 if inside else int(rng.integers(1, max(2, int(cfg.frames * 0.8))))
        h = float(rng.uniform(0.18, 0.33) * H)
        yb = float(rng.uniform(0.55 * H, 0.98 * H))
        if cfg.hard:
            h = height_at(cfg, yb) * float(rng.uniform(0.9, 1.1))
        left = bool(rng.random() < 0.5)
        p = _walk(rng, cfg, pid, t0, h, yb, left, inside, cam)
        people.append(p)
        pid += 1
        if pid <= cfg.objects and rng.random() < cfg.group_share:
            # a partner beside them, same pace: they move together
            v = (p.boxes[1, 0] - p.boxes[0, 0]) if len(p.boxes) > 1 else 0.0
            q = _walk(rng, cfg, pid, t0, h * rng.uniform(0.92, 1.08), yb + rng.uniform(-0.03, 0.03) * H,
                      left, inside, cam, x0=p.boxes[0, 0] + (0.55 if left else -0.55) * h, vx=v)
            q = _partner(cfg, p, q, left, h, cam)
            p.group = q.group = group
            group += 1
            people.append(q)
            pid += 1
    return people


def _partner(cfg: SimConfig, p: Person, q: Person, left: bool, h: float,
             cam: np.ndarray) -> Person:
    """The partner ``q`` of ``p`` walks half a step behind it, copying its steps (stops and
    turns too) at its own size and foot row, from outside the image as ``p`` enters, and on
    until out of view itself: it enters and exits through the border as everyone does.
    (``q``'s own walk is drawn only to keep the random numbers everyone else draws.)"""
    W = cfg.width
    ratio = q.boxes[0, 3] / p.boxes[0, 3]
    dy = (q.boxes[0, 1] + q.boxes[0, 3]) - (p.boxes[0, 1] + p.boxes[0, 3])
    dx = (-0.55 if left else 0.55) * h
    xs = list(p.boxes[:, 0] + dx)
    feet = list(p.boxes[:, 1] + p.boxes[:, 3] + dy)
    hs = list(ratio * p.boxes[:, 3])
    frames = list(p.frames)
    step = xs[-1] - xs[-2] if len(xs) > 1 else 0.0
    while (step and frames[-1] < cfg.frames and -2 < xs[-1] - cam[frames[-1]] + 0.4 * hs[-1]
           and xs[-1] - cam[frames[-1]] < W + 2):
        frames.append(frames[-1] + 1)
        xs.append(xs[-1] + step)
        feet.append(feet[-1])
        hs.append(hs[-1])
    hq = np.array(hs)
    boxes = np.c_[np.array(xs), np.array(feet) - hq, 0.4 * hq, hq]
    return Person(q.id, np.array(frames), boxes)


def _false_detections(rng, cfg: SimConfig, n_true: int, det_rows: list, fp_rows: list,
                      fp_id: int) -> None:
    """Short, low-confidence tracks of nothing (``fp_rate`` of the true detections); with
    ``hard``, half of them persistent on one spot."""
    W, H = cfg.width, cfg.height
    n_fp = int(round(cfg.fp_rate * n_true))
    made = 0
    while made < n_fp:
        f0 = int(rng.integers(1, cfg.frames + 1))
        # --hard: half of them persist on one spot (a sign, a pillar) for up to 2 s
        persistent = cfg.hard and rng.random() < 0.5
        length = int(rng.integers(10, 2 * cfg.fps)) if persistent else int(rng.integers(1, 4))
        h = float(rng.uniform(0.12, 0.3) * H)
        x, y = rng.uniform(0, W - 0.4 * h), rng.uniform(0, H - h)
        for f in range(f0, min(f0 + length, cfg.frames + 1)):
            box = np.array([x, y, 0.4 * h, h]) + rng.normal(0, 0.02 * h, 4)
            box[2:] = np.maximum(box[2:], 4)
            conf = float(np.clip(rng.normal(0.5 if persistent else 0.35, 0.12), 0.01, 0.9))
            det_rows.append((f, *box, conf, CLASS_IDS["person"]))
            fp_rows.append((f, fp_id, *box))
            made += 1
        fp_id += 1


def simulate(cfg: SimConfig) -> dict:
    """Simulate a scene; returns people, detections, events (see :func:`write_scene`)."""
    if cfg.domain not in ("pedestrians", "movies", "faces"):
        raise VxpError(f"unknown simulation domain {cfg.domain!r} (pedestrians, movies, faces)")
    if cfg.frames < 1 or cfg.objects < 0:
        raise VxpError("--frames must be >= 1 and --objects >= 0")
    rng = np.random.default_rng(cfg.seed)
    W, H = cfg.width, cfg.height
    cam = _camera(cfg)
    people = _people(rng, cfg, cam)
    for p in people:  # into the image's coordinates
        p.boxes[:, 0] -= cam[np.clip(p.frames, 0, cfg.frames + 1)]
    # per frame: visible people, depth order, coverage
    gt_rows: list = []
    det_rows: list = []
    fp_rows: list = []
    face_rows: list = []
    missing_until: dict[int, int] = {}  # --hard: a run of misses goes on until this frame
    duplicates: dict[int, tuple[int, int]] = {}  # --hard: person -> (last frame, false id)
    fp_id = FP_ID0
    seen: dict[int, list[int]] = {p.id: [] for p in people}  # frames detected
    vis: dict[int, list[int]] = {p.id: [] for p in people}
    occluded_by: dict[tuple[int, int], int] = {}
    by_frame: dict[int, list[tuple[Person, np.ndarray]]] = {}
    for p in people:
        for f, b in zip(p.frames, p.boxes):
            by_frame.setdefault(int(f), []).append((p, b))
    n_true = 0
    for f in range(1, cfg.frames + 1):
        here = [(p, b) for p, b in by_frame.get(f, []) if _visible(b[None], W, H)[0]]
        here.sort(key=lambda pb: pb[1][1] + pb[1][3])  # far (small bottom y) first
        for i, (p, b) in enumerate(here):
            vis[p.id].append(f)
            gt_rows.append((f, p.id, *b))
            nearer = [q for q, c in here[i + 1:]]
            covers = np.array([c for _, c in here[i + 1:]]).reshape(-1, 4)
            cov = _coverage(b, covers)
            if cov > cfg.occlusion:
                # occluded: by the nearer person covering most of it
                best = max(((q, _coverage(b, c[None])) for q, c in zip(nearer, covers)), key=lambda x: x[1])
                occluded_by[(p.id, f)] = best[0].id
                continue
            if cfg.hard:
                missed = _missed_in_runs(rng, cfg, p.id, f, cov, missing_until)
                if cfg.domain == "faces":
                    _face(rng, cfg, f, p, b, face_rows, det_rows)  # seen with or without its person
                if missed:
                    continue
            elif rng.random() < cfg.miss_rate * (1 + 2 * cov):
                continue
            j = rng.normal(0, cfg.jitter * b[3], 4)
            db = b + j
            db[2:] = np.maximum(db[2:], 4)
            conf = float(np.clip(rng.normal(0.85, 0.08) - 0.5 * cov, 0.05, 1.0))
            det_rows.append((f, *db, conf, CLASS_IDS["person"]))
            seen[p.id].append(f)
            n_true += 1
            if cfg.hard:
                fp_id = _duplicate(rng, f, p.id, db, det_rows, fp_rows, fp_id, duplicates)
            if cfg.domain == "faces" and not cfg.hard:
                _face(rng, cfg, f, p, b, face_rows, det_rows, false_faces=False)  # with its person
    _false_detections(rng, cfg, n_true, det_rows, fp_rows, fp_id)
    events = _events(cfg, people, seen, vis, occluded_by, fp_rows)
    return {"people": people, "gt": gt_rows, "det": sorted(det_rows, key=lambda r: r[0]),
            "fp": fp_rows, "faces": face_rows, "events": events}


#: --hard: share of true detections with a duplicate box beside them and the mean length of
#: a run of them; mean length of a run of misses; share of false face detections
DUPLICATE_RATE = 0.03
DUPLICATE_RUN = 5.0
MISS_RUN = 6.0
FALSE_FACES = 0.05
#: --hard: the smallest face a detector finds, px (``detection.HaarCascade.min_size``)
FACE_MIN_PX = 20


def _duplicate(rng, f: int, pid: int, db: np.ndarray, det_rows: list, fp_rows: list, fp_id: int,
               duplicates: dict[int, tuple[int, int]]) -> int:
    """A second, weaker box beside a true detection (a detector firing twice on one person),
    in runs of mean ``DUPLICATE_RUN`` frames, ``DUPLICATE_RATE`` of true detections in all:
    one false object a run (``duplicates``: person -> (last frame, its id)). Returns the next
    free false-detection id."""
    last, did = duplicates.get(pid, (-2, 0))
    going_on = last == f - 1
    if not (rng.random() < 1 - 1 / DUPLICATE_RUN if going_on else
            rng.random() < DUPLICATE_RATE / DUPLICATE_RUN):
        return fp_id
    if not going_on:
        did, fp_id = fp_id, fp_id + 1
    duplicates[pid] = (f, did)
    dup = db + np.array([0.35 * db[2] * (1 if did % 2 else -1), 0.05 * db[3], 0.0, 0.0])
    det_rows.append((f, *dup, float(np.clip(rng.normal(0.5, 0.12), 0.05, 0.95)), CLASS_IDS["person"]))
    fp_rows.append((f, did, *dup))
    return fp_id


def _camera(cfg: SimConfig) -> np.ndarray:
    """The camera's horizontal offset at each frame (0 .. frames + 1): still, or with
    ``hard`` panning slowly back and forth (its velocity a bounded random walk), drawn from a
    generator of its own so that it does not shift anyone's draws."""
    offset = np.zeros(cfg.frames + 2)
    if not cfg.hard:
        return offset
    rng = np.random.default_rng([cfg.seed, 1])
    v, x = 0.0, 0.0
    for f in range(1, cfg.frames + 2):
        v = float(np.clip(v + rng.normal(0, 0.05), -2.0, 2.0))
        x += v
        offset[f] = x
    return offset


def _missed_in_runs(rng, cfg: SimConfig, pid: int, f: int, cov: float,
                    missing_until: dict[int, int]) -> bool:
    """Misses in runs of mean ``MISS_RUN`` frames, as often overall as the independent ones
    (``miss_rate``, more when partly covered)."""
    if f <= missing_until.get(pid, 0):
        return True
    rate = min(cfg.miss_rate * (1 + 2 * cov), 0.9)
    if rng.random() < rate / (MISS_RUN * (1 - rate)):
        missing_until[pid] = f + int(rng.geometric(1 / MISS_RUN)) - 1
        return True
    return False


def _face(rng, cfg: SimConfig, f: int, p: Person, b: np.ndarray, face_rows: list,
          det_rows: list, false_faces: bool = True) -> None:
    """A person's face in the upper part of its box and its detection; with ``false_faces``
    (--hard, where a face is detected with or without its person's box) now and then a
    false face somewhere. There, as with the face cascade vxp ships, no face shorter than
    ``FACE_MIN_PX`` is found (the draws are made all the same, so that no one else's change)."""
    fb = np.array([b[0] + 0.3 * b[2], b[1] + 0.04 * b[3], 0.4 * b[2], 0.14 * b[3]])
    face_rows.append((f, p.id, *fb))
    seen = not false_faces or fb[3] >= FACE_MIN_PX
    if rng.random() > cfg.miss_rate * 1.5:
        fj = fb + rng.normal(0, cfg.jitter * fb[3], 4)
        fj[2:] = np.maximum(fj[2:], 3)
        conf = float(np.clip(rng.normal(0.8, 0.1), 0.05, 1))
        if seen:
            det_rows.append((f, *fj, conf, CLASS_IDS["face"]))
    if false_faces and rng.random() < FALSE_FACES:
        x, y = rng.uniform(0, cfg.width - fb[2]), rng.uniform(0, cfg.height - fb[3])
        conf = float(np.clip(rng.normal(0.45, 0.15), 0.05, 0.95))
        if seen:
            det_rows.append((f, x, y, fb[2], fb[3], conf, CLASS_IDS["face"]))


def _border(b: np.ndarray, W: int, H: int) -> str:
    cx = b[0] + b[2] / 2
    return "left" if cx < W / 2 else "right"


def _gap_events(p, t1: int, t2: int, box_of: dict, occluded_by: dict) -> list[dict]:
    """The true cause of a gap between two detections of person p: an occlusion if someone
    hid it in the gap (and a passing behind if it crossed its occluder), else a miss."""
    occ = [occluded_by.get((p.id, f)) for f in range(t1 + 1, t2)]
    occ = [o for o in occ if o is not None]
    if not occ:
        return [{"atom": f"missing_det({p.id},{p.id},{t1},{t2})", "type": "missing_det",
                 "objects": [p.id], "frames": [t1, t2]}]
    # the atom names the person who hid it longest; a gap where it passed from behind one
    # person to behind another (or two hid it together) lists them all (occluders), and an
    # explanation naming any of them is right
    by = sorted(set(occ), key=lambda o: (-occ.count(o), o))
    o = by[0]
    ev = [{"atom": f"occludes({p.id},{p.id},{o},{t1},{t2})", "type": "occludes",
           "objects": [p.id, o], "frames": [t1, t2], "occluders": by}]
    a, b_ = box_of[p.id][t1], box_of[p.id][t2]
    oa, ob = box_of[o].get(t1), box_of[o].get(t2)
    if oa is not None and ob is not None:
        s1 = np.sign((a[0] + a[2] / 2) - (oa[0] + oa[2] / 2))
        s2 = np.sign((b_[0] + b_[2] / 2) - (ob[0] + ob[2] / 2))
        if s1 != s2 and s1 != 0 and s2 != 0:
            ev.append({"atom": f"passing_behind({p.id},{o},{t1},{t2})",
                       "type": "passing_behind", "objects": [p.id, o], "frames": [t1, t2]})
    return ev


def _together(cfg, people, vis) -> list[dict]:
    """Groups of two moving together while both are in view."""
    groups: dict[int, list] = {}
    for p in people:
        if p.group:
            groups.setdefault(p.group, []).append(p)
    ev = []
    for g in groups.values():
        if len(g) != 2:
            continue
        a, b = sorted(g, key=lambda p: p.id)
        both = sorted(set(vis[a.id]) & set(vis[b.id]))
        if len(both) >= cfg.fps:
            ev.append({"atom": f"moving_together({a.id},{b.id},{both[0]},{both[-1]})",
                       "type": "moving_together", "objects": [a.id, b.id],
                       "frames": [both[0], both[-1]]})
    return ev


def _events(cfg, people, seen, vis, occluded_by, fp_rows) -> list[dict]:
    """The true events, in the explanation's atom syntax over ground-truth ids."""
    W, H = cfg.width, cfg.height
    ev = []
    box_of = {p.id: dict(zip(p.frames.tolist(), p.boxes)) for p in people}
    for p in people:
        s = seen[p.id]
        if not s:
            continue
        first, last = s[0], s[-1]
        if first > 1 and _at_border(box_of[p.id][first], W, H):
            b = _border(box_of[p.id][first], W, H)
            ev.append({"atom": f"enters({b},{p.id},{first})", "type": "enters", "objects": [p.id],
                       "frames": [first, first], "border": b})
        if last < cfg.frames and _at_border(box_of[p.id][last], W, H):
            b = _border(box_of[p.id][last], W, H)
            ev.append({"atom": f"exits({b},{p.id},{last})", "type": "exits", "objects": [p.id],
                       "frames": [last, last], "border": b})
        in_view = set(vis[p.id])
        for t1, t2 in zip(s, s[1:]):
            if t2 - t1 <= 1:
                continue
            if all(f in in_view for f in range(t1 + 1, t2)):
                ev.extend(_gap_events(p, t1, t2, box_of, occluded_by))
                continue
            # out of the image in between (the camera panned away and back): it left and came
            # back through the border, no gap
            for t, kind in ((t1, "exits"), (t2, "enters")):
                if _at_border(box_of[p.id][t], W, H):
                    b = _border(box_of[p.id][t], W, H)
                    ev.append({"atom": f"{kind}({b},{p.id},{t})", "type": kind, "objects": [p.id],
                               "frames": [t, t], "border": b})
    ev.extend(_together(cfg, people, vis))
    for fid in sorted({r[1] for r in fp_rows}):
        fr = [r[0] for r in fp_rows if r[1] == fid]
        ev.append({"atom": f"noise({fid})", "type": "noise", "objects": [fid], "frames": [min(fr), max(fr)]})
    if cfg.domain == "faces":
        for p in people:
            if seen[p.id]:
                ev.append({"atom": f"belongs_to({p.id},{p.id})", "type": "belongs_to",
                           "objects": [p.id, p.id], "frames": [seen[p.id][0], seen[p.id][-1]],
                           "face_of": p.id})
    ev.sort(key=lambda e: (e["frames"][0], e["type"]))
    return ev


def _at_border(b: np.ndarray, W: int, H: int, margin: float = 0.02) -> bool:
    return b[0] <= margin * W or b[0] + b[2] >= (1 - margin) * W


def write_scene(scene: dict, cfg: SimConfig, out: str | Path) -> Path:
    out = Path(out)
    (out / "det").mkdir(parents=True, exist_ok=True)
    (out / "gt").mkdir(parents=True, exist_ok=True)
    with atomic_write(out / "seqinfo.ini") as fh:
        fh.write(f"[Sequence]\nname={out.name}\nimDir=img1\nframeRate={cfg.fps}\n"
                 f"seqLength={cfg.frames}\nimWidth={cfg.width}\nimHeight={cfg.height}\nimExt=.jpg\n")
    with atomic_write(out / "det" / "det.txt") as fh:
        for f, x, y, w, h, c, k in scene["det"]:
            fh.write(f"{f},-1,{x:.1f},{y:.1f},{w:.1f},{h:.1f},{c:.3f},{k},-1,-1\n")
    with atomic_write(out / "gt" / "gt.txt") as fh:
        for f, i, x, y, w, h in sorted(scene["gt"]):
            fh.write(f"{f},{i},{x:.1f},{y:.1f},{w:.1f},{h:.1f},1,-1,-1,-1\n")
    with atomic_write(out / "gt" / "false_positives.txt") as fh:
        for f, i, x, y, w, h in sorted(scene["fp"]):
            fh.write(f"{f},{i},{x:.1f},{y:.1f},{w:.1f},{h:.1f},1,-1,-1,-1\n")
    if scene["faces"]:
        with atomic_write(out / "gt" / "faces.txt") as fh:  # face of person i has id i
            for f, i, x, y, w, h in sorted(scene["faces"]):
                fh.write(f"{f},{i},{x:.1f},{y:.1f},{w:.1f},{h:.1f},1,-1,-1,-1\n")
    with atomic_write(out / "gt" / "events.json") as fh:
        json.dump({"config": cfg.__dict__, "atoms": [e["atom"] for e in scene["events"]],
                   "events": scene["events"]}, fh, indent=1)
    return out
