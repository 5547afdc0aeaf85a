"""``vxp bench mot``: the paper's Table 2, without and with abduction, on MOTChallenge data.

For each sequence: Σ_trk alone (``vxp track``) and the full pipeline (``vxp solve``), scored
with TrackEval (MOTA, MOTP, IDF1, HOTA, ...) and with the Table 2 columns of
:func:`vxp.scoring.table2`; the time of each stage; and an error analysis of the explanation
against the ground truth (links right and wrong, links missed, noise right and wrong).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from vxp import vocabulary
from vxp.api import solve_sequence, track_only, tracker_config
from vxp.domains import Domain
from vxp.errors import VxpError
from vxp.files import atomic_write
from vxp.geometry import iou_matrix
from vxp.observations import CLASS_IDS, Boxes, read_detections, read_groundtruth, read_sequence
from vxp.scoring import combine, evaluate_raw, table2
from vxp.tracking import Tracklet

COLUMNS = [("MOTA", "MOTA"), ("MOTP", "MOTP"), ("FP", "FP"), ("FN", "misses"),
           ("mismatches", "mismatches"), ("nonrecoverable", "non-rec."), ("recoverable", "rec."),
           ("track_precision", "track prec."), ("track_recall", "track rec."), ("IDF1", "IDF1"),
           ("HOTA", "HOTA")]

DEFINITIONS = """\
* **mismatches**: TrackEval's ID switches (IDSW).
* **recoverable** mismatch: at the switch, the target's previous track has no box in that frame
  (it ended or is in a gap), so joining the two tracks would repair it; **non-recoverable**:
  the previous track is still present (identities swapped between live tracks).
* **track precision**: share of predicted tracks with at least half of their boxes matched
  (CLEAR MOT matching, IoU >= 0.5) to one and the same target.
* **track recall**: share of targets matched by one predicted track in at least half of the
  target's frames.
"""


def track_to_gt(tracklets: list[Tracklet], gt, min_iou: float = 0.5) -> dict[int, int]:
    """Each tracklet's ground-truth identity: the one its observed boxes overlap most often."""
    return _owners([{"id": t.id, "boxes": [[int(f), *b] for f, b, o in
                                           zip(t.frames, t.boxes, t.observed) if o]}
                    for t in tracklets], gt, min_iou)


def targets(gt):
    """The ground truth's targets: rows that count (consider != 0; in MOT16/17 also class 1)."""
    keep = gt.extra.get("consider", np.ones(len(gt))) != 0
    if len(gt) and not bool(gt.extra.get("mot15", np.ones(1, bool)).all()):
        keep &= gt.cls == 1
    return gt.subset(keep)


def error_analysis(run, gt) -> dict:
    """Links and noise beliefs of the explanation judged against the ground truth, and what
    abduction took from the evidence (do no harm): the detections matching a target
    (IoU >= 0.5) in tracks called noise, and the links joining two targets' tracks with the
    frames they fill."""
    gt = targets(gt)
    owner = track_to_gt(run.tracklets, gt)
    links = [(r["trk1"], r["trk2"]) for r in run.explanation.beliefs if r["type"] == "same_object"]
    noise = {r["trk"] for r in run.explanation.beliefs if r["type"] == "noise"}
    right = sum(1 for a, b in links if a in owner and owner.get(a) == owner.get(b))
    wrong = sum(1 for a, b in links if owner.get(a) != owner.get(b) or a not in owner)
    # missed: consecutive kept fragments of one target left in different objects (a
    # leftover seen in a gap is part of the link or track whose gap it is, not a fragment)
    sightings = {r["trk"] for r in run.explanation.beliefs if r["type"] == "seen_in_gap"}
    object_of = {t: o["id"] for o in run.explanation.objects for t in o["tracks"]}
    by_gt: dict[int, list[Tracklet]] = {}
    for t in run.tracklets:
        if t.id in owner and t.id not in noise and t.id not in sightings:
            by_gt.setdefault(owner[t.id], []).append(t)
    missed = 0
    for ts in by_gt.values():
        ts.sort(key=lambda t: t.start)
        for a, b in zip(ts, ts[1:]):
            if b.start > a.end and object_of.get(a.id, -a.id) != object_of.get(b.id, -b.id):
                missed += 1
    index = _GroundTruth(gt)
    by_id = {t.id: t for t in run.tracklets}
    noise_boxes = sum(1 for t in noise if t in by_id
                      for f, b in zip(by_id[t].frames[by_id[t].observed], by_id[t].boxes[by_id[t].observed])
                      if index.at(int(f), b) is not None)
    joined = [(a, b) for a, b in links if a in owner and b in owner and owner[a] != owner[b]]
    return {"links": len(links), "links_right": right, "links_wrong": wrong, "links_missed": missed,
            "noise": len(noise), "noise_right": sum(1 for t in noise if t not in owner),
            "noise_wrong": sum(1 for t in noise if t in owner),
            "harm_noise_target_boxes": int(noise_boxes),
            "harm_links_joining_targets": len(joined),
            "harm_frames_filled_by_them": int(sum(max(by_id[b].start - by_id[a].end - 1, 0)
                                                  for a, b in joined))}


def run_mot(data_root: str | Path, domain: Domain, det: str = "det/det.txt",
            sequences: list[str] | None = None, progress=None) -> dict:
    """Every sequence without and with abduction; ``progress(done, total, name, entry)``
    after each (``entry``: its figures, as in the report)."""
    root = Path(data_root)
    if not root.is_dir():
        raise VxpError("not a folder of sequences", root)
    names = sequences or sorted(p.name for p in root.iterdir() if (p / "gt" / "gt.txt").is_file())
    if not names:
        raise VxpError("no sequence folders with gt/gt.txt", root)
    raws: dict[str, dict] = {"without": {}, "with": {}}
    report: dict = {"det": det, "domain": domain.name, "sequences": {}}
    tcfg = tracker_config(domain)
    for name in names:
        t0 = time.perf_counter()
        seq = read_sequence(root / name, det)
        t_read = time.perf_counter() - t0
        t1 = time.perf_counter()
        base = track_only(seq, tcfg)
        t_track = time.perf_counter() - t1
        run = solve_sequence(seq, domain)
        assert seq.gt is not None  # names are the sequences with gt/gt.txt
        entry = {"frames": seq.info.length, "timing": {"read": t_read, "track_only": t_track,
                                                      **run.timing}}
        for key, rows in (("without", base), ("with", run.corrected)):
            raw = evaluate_raw(name, seq.gt, rows, seq.info.length)
            raws[key][name] = raw
            scores = combine({name: raw}).values
            entry[key] = {**scores, **table2(seq.gt, rows, seq.info.length)}
        entry["events"] = run.explanation.counts()
        entry["errors"] = error_analysis(run, seq.gt)
        report["sequences"][name] = entry
        if progress:
            progress(len(report["sequences"]), len(names), name, entry)
    comb = {}
    for key in ("without", "with"):
        c = combine(raws[key]).values
        t2 = {k: sum(report["sequences"][n][key][k] for n in names)
              for k in ("mismatches", "recoverable", "nonrecoverable", "tracks", "correct_tracks",
                        "targets", "found_targets")}
        t2["track_precision"] = 100 * t2["correct_tracks"] / max(t2["tracks"], 1)
        t2["track_recall"] = 100 * t2["found_targets"] / max(t2["targets"], 1)
        comb[key] = {**c, **t2}
    report["combined"] = comb
    report["errors"] = {k: sum(report["sequences"][n]["errors"][k] for n in names)
                        for k in report["sequences"][names[0]]["errors"]}
    return report


def _fmt(v) -> str:
    return f"{v:.1f}" if isinstance(v, float) else str(v)


def markdown(report: dict) -> str:
    head = "| sequence | | " + " | ".join(label for _, label in COLUMNS) + " | time (s) |"
    lines = [f"# vxp bench mot: {report['domain']} domain, detections `{report['det']}`", "",
             "Without (Σ_trk alone) and with abduction (the full pipeline), scored with TrackEval.",
             "", head, "|" + "---|" * (len(COLUMNS) + 3)]
    rows = list(report["sequences"].items()) + [("COMBINED", report["combined"])]
    for name, e in rows:
        for key in ("without", "with"):
            t = ""
            if "timing" in e:
                t = f'{e["timing"]["track_only"] if key == "without" else e["timing"]["total"]:.3f}'
            lines.append(f"| {name if key == 'without' else ''} | {key} | "
                         + " | ".join(_fmt(e[key][k]) for k, _ in COLUMNS) + f" | {t} |")
    lines += ["", "## Definitions", "", DEFINITIONS, "## Time per stage (s)", "",
              "| sequence | frames | read | track only | track + facts | solve | correct | total |",
              "|---|---|---|---|---|---|---|---|"]
    for name, e in report["sequences"].items():
        tm = e["timing"]
        lines.append(f"| {name} | {e['frames']} | " + " | ".join(
            f"{tm.get(k, 0.0):.3f}" for k in ("read", "track_only", "track_and_facts", "solve",
                                            "correct", "total")) + " |")
    er = report["errors"]
    lines += ["", "## What the explanation still gets wrong", "",
              "Each tracklet is given the ground-truth identity its observed boxes match most "
              "(IoU >= 0.5, at least half of them); then:", "",
              f"* links (`same_object`): {er['links']}, of which right {er['links_right']}, "
              f"wrong {er['links_wrong']} (tracks of different targets, or of no target joined);",
              f"* links missed: {er['links_missed']} (consecutive kept fragments of one target "
              "left apart);",
              f"* `noise`: {er['noise']} tracks, of which right {er['noise_right']} (no target) "
              f"and wrong {er['noise_wrong']} (a real target's track dropped).", "",
              "| sequence | events | links right / wrong / missed | noise right / wrong |",
              "|---|---|---|---|"]
    for name, e in report["sequences"].items():
        ev = ", ".join(f"{k} {v}" for k, v in e["events"].items())
        x = e["errors"]
        lines.append(f"| {name} | {ev} | {x['links_right']} / {x['links_wrong']} / {x['links_missed']}"
                     f" | {x['noise_right']} / {x['noise_wrong']} |")
    return "\n".join(lines) + "\n"


def write_report(report: dict, out_dir: str | Path) -> list[Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_write(out / "report.json") as fh:
        json.dump(report, fh, indent=1)
    with atomic_write(out / "report.md") as fh:
        fh.write(markdown(report))
    paths = [out / "report.json", out / "report.md"]
    try:
        paths.append(bar_chart(report, out / "mota_idf1.png"))
    except ImportError:  # matplotlib is optional
        pass
    return paths


def bar_chart(report: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(report["sequences"]) + ["COMBINED"]
    get = lambda n, k, m: (report["combined"] if n == "COMBINED" else report["sequences"][n])[k][m]  # noqa: E731
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    x = np.arange(len(names))
    for ax, metric in zip(axes, ("MOTA", "IDF1")):
        ax.bar(x - 0.2, [get(n, "without", metric) for n in names], 0.4, label="without abduction")
        ax.bar(x + 0.2, [get(n, "with", metric) for n in names], 0.4, label="with abduction")
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_title(metric)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"vxp bench mot ({report['det']})", fontsize=10)
    fig.tight_layout()
    with atomic_write(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)
    return path


# ------------------------------------------------------------------------- vxp bench events

#: frames by which a predicted event's start and end may differ from the true ones
EVENT_TOLERANCE = 5
#: durative events (intervals of behaviour, not instants or gaps) match when their frame
#: intervals overlap by this temporal IoU instead: a tolerance of a few frames at both ends of
#: a 200-frame walk would judge its ends, not the event
DURATIVE = {"moving_together": 0.5}


class _GroundTruth:
    """Ground-truth boxes by frame, for asking whom a box shows."""

    def __init__(self, gt, min_iou: float = 0.5):
        self.gt, self.min_iou = gt, min_iou
        self.order = np.argsort(gt.frame, kind="stable")
        self.frames = gt.frame[self.order]

    def at(self, frame: int, box) -> int | None:
        """The ground-truth id whose box at ``frame`` overlaps ``box`` most (IoU >= min_iou)."""
        a, b = np.searchsorted(self.frames, frame), np.searchsorted(self.frames, frame, side="right")
        if b <= a:
            return None
        idx = self.order[a:b]
        iou = iou_matrix(np.array([box], float), self.gt.box[idx])[0]
        k = int(np.argmax(iou))
        return int(self.gt.ids[idx[k]]) if iou[k] >= self.min_iou else None


def _owners(tracks: list[dict], gt, min_iou: float = 0.5) -> dict[int, int]:
    """Track id -> ground-truth id by majority overlap of its observed boxes."""
    index = _GroundTruth(gt, min_iou)
    out = {}
    for t in tracks:
        votes: dict[int, int] = {}
        for fr, *box in t.get("boxes", []):
            g = index.at(fr, box)
            if g is not None:
                votes[g] = votes.get(g, 0) + 1
        if votes and 2 * max(votes.values()) >= len(t.get("boxes", [])):
            out[t["id"]] = max(votes, key=lambda g: votes[g])
    return out


def _object_owner(objects: dict[int, list[int]], by_id: dict[int, dict], owner: dict[int, int],
                  obj: int, t1: int, t2: int) -> int | None:
    """Ground-truth id of an explanation object (``objects``: its tracks) during frames t1..t2:
    the owner of most of its tracks' observed boxes there (the tracks touching the interval,
    one vote at least each). An object of several tracks may follow different people at
    different times (an identity error); what a complex event says of it is about the person
    it follows then, not about the one its first track happened to follow."""
    votes: dict[int, int] = {}
    for tid in objects.get(obj, [obj]):
        t = by_id.get(tid)
        if t is None or tid not in owner or t["end"] < t1 or t["start"] > t2:
            continue
        n = sum(1 for b in t.get("boxes", []) if t1 <= b[0] <= t2)
        votes[owner[tid]] = votes.get(owner[tid], 0) + max(n, 1)
    return max(votes, key=lambda g: votes[g]) if votes else owner.get(obj)


def predicted_events(expl: dict, owner: dict[int, int], face_owner: dict[int, int]) -> list[dict]:
    """The explanation's events and beliefs over ground-truth ids (None where unmapped); the
    events of face tracks are left out (the truth lists people's)."""
    g = owner.get
    objects = {o["id"]: o["tracks"] for o in expl.get("objects", [])}
    by_id = {t["id"]: t for t in expl["tracks"]}
    in_turn = {(r["trk1"], r["trk2"], r["trk3"], r["t1"], r["t2"]): r["trk4"]
               for r in expl["events"] if r["type"] == "occluded_in_turn"}
    vocab = vocabulary.from_dict(expl.get("vocabulary", {}))

    def of_face(r: dict) -> bool:
        # the truth lists the events of people: those of face tracks are not scored
        return any(by_id.get(r.get(f), {}).get("class") == "face" for f in ("trk", "trk1"))

    out = []
    for r in expl["events"] + expl["beliefs"]:
        k = r["type"]
        if k != "belongs_to" and of_face(r):
            continue
        if k in ("enters", "exits"):
            out.append({"type": k, "objects": [g(r["trk"])], "frames": [r["t"], r["t"]]})
        elif k == "occludes":
            same = g(r["trk1"]) == g(r["trk2"])
            e = {"type": k, "objects": [g(r["trk1"]) if same else None, g(r["trk3"])],
                 "frames": [r["t1"], r["t2"]]}
            second = in_turn.get((r["trk1"], r["trk2"], r["trk3"], r["t1"], r["t2"]))
            if second is not None:  # hidden by two (occluded_in_turn): either may be named
                e["occluders"] = [g(r["trk3"]), g(second)]
            out.append(e)
        elif k == "missing_det":
            same = g(r["trk1"]) == g(r["trk2"])
            out.append({"type": k, "objects": [g(r["trk1"]) if same else None],
                        "frames": [r["t1"], r["t2"]]})
        elif k == "noise":
            out.append({"type": k, "objects": [g(r["trk"])], "frames": None})
        elif k in ("passing_behind", "moving_together"):
            objs = [_object_owner(objects, by_id, owner, r[o], r["t1"], r["t2"]) for o in ("o1", "o2")]
            if k == "moving_together" and None not in objs:
                objs.sort()
            out.append({"type": k, "objects": objs, "frames": [r["t1"], r["t2"]]})
        elif k == "belongs_to":
            out.append({"type": k, "objects": [face_owner.get(r["face"]), g(r["person"])],
                        "frames": None})
        elif (w := vocab.get(f"{k}/{len(r) - 1}")) is not None and w.kind == "event" and \
                k not in ("occluded_in_turn", "occluded_crossed", "appears", "vanishes"):
            # a module's own event (vxp.vocabulary): its tracks' owners, its frames
            named = vocabulary.values(w, r)
            objs = [g(v) for a, v in named.items() if a.startswith("Trk") and isinstance(v, int)]
            out.append({"type": k, "objects": objs, "frames": vocabulary.frames(w, r)})
    return out


def _same_objects(p: dict, t: dict) -> bool:
    """A predicted event names the true event's objects; an occlusion's occluder may be any
    of the people who hid the object during the gap (``occluders``: it passed from behind one
    to behind another, or several hid it together), else the one the atom names."""
    if t["type"] == "occludes":
        named = set(p.get("occluders", p["objects"][1:]))
        return p["objects"][0] == t["objects"][0] and bool(named & set(t.get("occluders", t["objects"][1:])))
    return p["objects"] == t["objects"]


def _unnamed(p: dict) -> bool:
    """Whether a prediction names someone who is no person (a track mapped to nobody); an
    occlusion by two needs the hidden one and one of its occluders."""
    if "occluders" in p:
        return p["objects"][0] is None or all(o is None for o in p["occluders"])
    return None in p["objects"]


def _pairs(pred: list[dict], true: list[dict], tol: int) -> list[tuple[int, int]]:
    """Greedy one-to-one matching by objects and frames: (prediction, true event) indices."""
    used = [False] * len(true)
    out = []
    for j, p in enumerate(pred):
        if _unnamed(p):
            continue
        best: int | None = None
        gap = 0.0
        for i, t in enumerate(true):
            if used[i] or not _same_objects(p, t):
                continue
            d: float
            if p["frames"] is None or t.get("frames") is None:
                d = 0
            elif p["type"] in DURATIVE:
                (a1, b1), (a2, b2) = p["frames"], t["frames"]
                inter = min(b1, b2) - max(a1, a2) + 1
                iou = max(inter, 0) / (max(b1, b2) - min(a1, a2) + 1)
                if iou < DURATIVE[p["type"]]:
                    continue
                d = 1 - iou
            else:
                d = max(abs(p["frames"][0] - t["frames"][0]), abs(p["frames"][1] - t["frames"][1]))
                if d > tol:
                    continue
            if best is None or d < gap:
                best, gap = i, d
        if best is not None:
            used[best] = True
            out.append((j, best))
    return out


def _match(pred: list[dict], true: list[dict], tol: int) -> int:
    """The number of one-to-one matches (``_pairs``)."""
    return len(_pairs(pred, true, tol))


def scene_truth(sim_dir: str | Path) -> Boxes:
    """A simulated scene's true boxes: its people (``gt/gt.txt``) and its false positives
    (``gt/false_positives.txt``, ids from 100001), so that a track of either can be named."""
    sim = Path(sim_dir)
    gt = read_groundtruth(sim / "gt" / "gt.txt")
    fp_path = sim / "gt" / "false_positives.txt"
    if not fp_path.is_file():
        return gt
    fp = read_groundtruth(fp_path)
    return Boxes(np.r_[gt.frame, fp.frame], np.r_[gt.ids, fp.ids], np.r_[gt.box, fp.box],
                 np.r_[gt.conf, fp.conf], np.r_[gt.cls, fp.cls], np.r_[gt.line, fp.line])


def truth_tracks(dets: Boxes, truth: Boxes, min_iou: float = 0.5) -> Boxes:
    """Σ_trk as an oracle would do it: the detections, each given the id of the true object
    (or false positive) whose box it overlaps most in its frame (one to one, IoU >=
    ``min_iou``; -1 for none). Explained as another tracker's output (``api.with_tracks``),
    they measure the explanations apart from the tracker's association errors."""
    owner = np.full(len(dets), -1)
    t_order = np.argsort(truth.frame, kind="stable")
    t_frames = truth.frame[t_order]
    for f in np.unique(dets.frame):
        di = np.flatnonzero(dets.frame == f)
        ti = t_order[np.searchsorted(t_frames, f):np.searchsorted(t_frames, f, side="right")]
        if not len(ti):
            continue
        iou = iou_matrix(dets.box[di], truth.box[ti])
        rows, cols = linear_sum_assignment(-iou)
        ok = iou[rows, cols] >= min_iou
        owner[di[rows[ok]]] = truth.ids[ti[cols[ok]]]
    return replace(dets, ids=owner)


@dataclass
class _Judged:
    """A simulated scene's truth and an explanation of it, read once for every measure: the
    explanation's person and face tracks mapped to ground-truth ids, its events and beliefs
    over those ids (``pred``)."""

    true: list[dict]
    expl: dict
    gt: Boxes
    persons: list[dict]
    faces: list[dict]
    owner: dict[int, int]
    face_owner: dict[int, int]
    pred: list[dict]
    #: the types the truth lists completely (a hand-checked annotation may list only some);
    #: None: all (a simulated scene's)
    types: list[str] | None = None
    #: the scene's person detections (``det/det.txt``), where it has faces: whether a face's
    #: person was seen at all
    person_dets: Boxes | None = None


def _judge(sim_dir: str | Path, expl_path: str | Path) -> _Judged:
    """Read a simulated scene and an explanation of it (errors name the file)."""
    sim = Path(sim_dir)
    ev_path = sim / "gt" / "events.json"
    try:
        doc = json.loads(ev_path.read_text(encoding="utf-8"))
        true, types = doc["events"], doc.get("types")
    except FileNotFoundError:
        raise VxpError("no gt/events.json: not a simulated scene (vxp simulate writes one)", ev_path) from None
    except (ValueError, KeyError, TypeError) as e:
        raise VxpError(f"not an events file: {e}", ev_path) from None
    if types is not None and not (isinstance(types, list) and all(isinstance(t, str) for t in types)):
        raise VxpError("'types' must be a list of event type names", ev_path)
    try:
        expl = json.loads(Path(expl_path).read_text(encoding="utf-8"))
        expl["events"], expl["beliefs"], expl["tracks"]
    except FileNotFoundError:
        raise VxpError("file not found", expl_path) from None
    except (ValueError, KeyError, TypeError) as e:
        raise VxpError(f"not an explanation JSON (vxp solve --explanation): {e}", expl_path) from None
    gt = scene_truth(sim)
    persons = [t for t in expl["tracks"] if t.get("class", "person") != "face"]
    faces = [t for t in expl["tracks"] if t.get("class") == "face"]
    owner = _owners(persons, gt)
    face_owner = {}
    if faces and (sim / "gt" / "faces.txt").is_file():
        face_owner = _owners(faces, read_groundtruth(sim / "gt" / "faces.txt"))
    person_dets = None
    if face_owner and (sim / "det" / "det.txt").is_file():
        dets = read_detections(sim / "det" / "det.txt")
        person_dets = dets.subset(dets.cls == CLASS_IDS["person"])
    return _Judged(true, expl, gt, persons, faces, owner, face_owner,
                   predicted_events(expl, owner, face_owner), types, person_dets)


def score_events(sim_dir: str | Path, expl_path: str | Path, tol: int = EVENT_TOLERANCE) -> dict:
    """Precision, recall and F1 per event and belief type of an explanation of a scene with
    true events (``gt/events.json``: a simulated scene's, or a hand-checked annotation, which
    names in ``types`` the types it lists completely; only those are scored)."""
    return _scores(_judge(sim_dir, expl_path), tol)


def occlusion_errors(sim_dir: str | Path, expl_path: str | Path, tol: int = EVENT_TOLERANCE) -> dict:
    """What became of the true occlusions the explanation misses, and what the false ones are,
    matched as ``score_events`` matches them: ``{"missed": {reason: n}, "false": {reason: n},
    "cases": [...]}`` with the reasons of ``MISSED`` and ``FALSE``, each event counted under
    the first that applies; ``cases`` lists each (side, reason, the person by ground-truth id,
    the occluders, frames, and for a false one the explanation's tracks). Over the
    explanation's own events and beliefs, with its tracks named by the people they show
    (``_owners``): "joins two people" is an identity error of the explanation (the
    tracks before and after the gap show different people), "noise" a track of the hidden
    person near the gap called noise, "a track ends or starts" an entry, exit, appearance or
    vanishing of it near the gap instead."""
    return _occlusion_errors(_judge(sim_dir, expl_path), tol)


def score_events_and_errors(sim_dir: str | Path, expl_path: str | Path,
                            tol: int = EVENT_TOLERANCE) -> tuple[dict, dict]:
    """``score_events`` and ``occlusion_errors`` from one reading of the scene and explanation
    (mapping the tracks to the truth is the costly part)."""
    j = _judge(sim_dir, expl_path)
    return _scores(j, tol), _occlusion_errors(j, tol)


def _scores(j: _Judged, tol: int) -> dict:
    true, expl, gt, persons, faces = j.true, j.expl, j.gt, j.persons, j.faces
    owner, face_owner, pred = j.owner, j.face_owner, j.pred
    out = {}
    for k in sorted({e["type"] for e in true} | {e["type"] for e in pred}):
        if k == "belongs_to" or (j.types is not None and k not in j.types):
            continue
        p = [e for e in pred if e["type"] == k]
        t = [e for e in true if e["type"] == k]
        hits = _match(p, t, tol)
        prec = hits / len(p) if p else 0.0
        rec = hits / len(t) if t else 0.0
        f1 = 2 * prec * rec / (prec + rec) if prec + rec else 0.0
        out[k] = {"precision": prec, "recall": rec, "f1": f1, "predicted": len(p), "true": len(t)}
    if faces:
        # belongs_to accuracy: the share of face detections (in tracks that map to a true face)
        # whose track is given the right person; weighted by frames, so that one-frame face
        # fragments called noise weigh what they show. The person is judged in each frame by
        # whom the person track's box shows then (its owner where it has no box): a person
        # track that switches people is a tracking error, not a face given to the wrong one.
        # A face may belong to several person tracks, fragments of one object: in each frame
        # the one with a box then shows its person (else the one nearest in time). A face said
        # to have a person the detector never saw (missing_person) is right in the frames
        # where no person detection shows its person
        by_face: dict[int, list[int]] = {}
        for r in expl["beliefs"]:
            if r["type"] == "belongs_to":
                by_face.setdefault(r["face"], []).append(r["person"])
        unseen = {r["face"] for r in expl["beliefs"] if r["type"] == "missing_person"}
        seen_people = _GroundTruth(j.person_dets) if j.person_dets is not None else None
        truth = {(int(f), int(i)): b for f, i, b in zip(gt.frame, gt.ids, gt.box)}
        judged = [f for f in faces if f["id"] in face_owner]
        person_boxes = {t["id"]: {b[0]: b[1:] for b in t.get("boxes", [])} for t in persons}
        index = _GroundTruth(gt)
        total = sum(len(f.get("boxes", [])) for f in judged)
        right = 0
        for f in judged:
            given = by_face.get(f["id"], [])
            for b in f.get("boxes", []):
                who = None
                seen = [p for p in given if b[0] in person_boxes.get(p, {})]
                if seen:
                    who = index.at(b[0], person_boxes[seen[0]][b[0]])
                elif given:
                    near = min(given, key=lambda p: min((abs(g - b[0]) for g in person_boxes.get(p, {})),
                                                        default=math.inf))
                    who = owner.get(near)
                elif f["id"] in unseen and seen_people is not None:
                    body = truth.get((int(b[0]), face_owner[f["id"]]))
                    right += body is None or seen_people.at(b[0], body) is None
                    continue
                right += who is not None and who == face_owner[f["id"]]
        acc = right / total if total else 0.0
        p = [e for e in pred if e["type"] == "belongs_to"]
        t = [e for e in true if e["type"] == "belongs_to"]
        hits = _match(p, t, tol)
        prec = hits / len(p) if p else 0.0
        rec = hits / len(t) if t else 0.0
        out["belongs_to"] = {"precision": prec, "recall": rec,
                             "f1": 2 * prec * rec / (prec + rec) if prec + rec else 0.0,
                             "accuracy": acc, "face_tracks": len(judged)}
    return out


#: why a true occlusion was missed, first that applies (``occlusion_errors``)
MISSED = ("another occluder", "joins two people", "frames off", "a detector miss", "noise",
          "a track ends or starts", "other")
#: why a predicted occlusion is false, first that applies
FALSE = ("a track of no person", "joins two people", "occluder of no person", "hidden by itself",
         "a detector miss in the truth", "another occluder in the truth", "frames off",
         "no gap in the truth")


def _near(x: int, y: int, a: int, b: int, tol: int) -> bool:
    return abs(x - a) <= tol and abs(y - b) <= tol


def _why_missed(t: dict, occ: list, expl: dict, g, span: dict, tol: int) -> str:
    """Why a true occlusion t has no occlusion of the explanation: the first that applies."""
    (h, o), (a, b) = t["objects"], t["frames"]
    mine = [r for r in occ if h in (g(r["trk1"]), g(r["trk2"]))]
    if any(g(r["trk1"]) == g(r["trk2"]) and g(r["trk3"]) not in t.get("occluders", [o])
           and _near(r["t1"], r["t2"], a, b, tol) for r in mine):
        return "another occluder"
    if any(g(r["trk1"]) != g(r["trk2"]) and _near(r["t1"], r["t2"], a, b, tol) for r in mine):
        return "joins two people"
    if any(r["t1"] <= b and r["t2"] >= a for r in mine):
        return "frames off"
    if any(r["type"] == "missing_det" and h in (g(r["trk1"]), g(r["trk2"]))
           and _near(r["t1"], r["t2"], a, b, tol) for r in expl["events"]):
        return "a detector miss"
    if any(r["type"] == "noise" and g(r["trk"]) == h and r["trk"] in span
           and span[r["trk"]][0] <= b + tol and span[r["trk"]][1] >= a - tol
           for r in expl["beliefs"]):
        return "noise"
    if any(r["type"] in ("enters", "exits", "appears", "vanishes") and g(r["trk"]) == h
           and a - tol <= r["t"] <= b + tol for r in expl["events"]):
        return "a track ends or starts"
    return "other"


def _why_false(r: dict, true: list, g, tol: int) -> str:
    """Why an occlusion r of the explanation matches no true one: the first that applies."""
    h1, h2, o = g(r["trk1"]), g(r["trk2"]), g(r["trk3"])
    here = [t for t in true if t["objects"][0] == h1 and t["type"] in ("occludes", "missing_det")]
    if h1 is None or h2 is None:
        return "a track of no person"
    if h1 != h2:
        return "joins two people"
    if o is None:
        return "occluder of no person"
    if o == h1:
        return "hidden by itself"
    if any(t["type"] == "missing_det" and _near(t["frames"][0], t["frames"][1], r["t1"], r["t2"], tol) for t in here):
        return "a detector miss in the truth"
    if any(t["type"] == "occludes" and _near(t["frames"][0], t["frames"][1], r["t1"], r["t2"], tol) for t in here):
        return "another occluder in the truth"
    if any(t["frames"][0] <= r["t2"] and t["frames"][1] >= r["t1"] for t in here):
        return "frames off"
    return "no gap in the truth"


def _occlusion_errors(j: _Judged, tol: int) -> dict:
    # the reasons, first that applies: see occlusion_errors
    true, expl, g = j.true, j.expl, j.owner.get
    occ = [r for r in expl["events"] if r["type"] == "occludes"]
    pred = [e for e in j.pred if e["type"] == "occludes"]  # in the order of occ
    t_occ = [e for e in true if e["type"] == "occludes"]
    pairs = _pairs(pred, t_occ, tol)
    hit_p, hit_t = {k for k, _ in pairs}, {i for _, i in pairs}
    span = {t["id"]: (t["boxes"][0][0], t["boxes"][-1][0]) for t in expl["tracks"] if t.get("boxes")}

    missed = dict.fromkeys(MISSED, 0)
    cases: list[dict] = []
    for i, t in enumerate(t_occ):
        if i in hit_t:
            continue
        why = _why_missed(t, occ, expl, g, span, tol)
        missed[why] += 1
        cases.append({"side": "missed", "reason": why, "person": t["objects"][0],
                      "occluders": t.get("occluders", [t["objects"][1]]), "frames": t["frames"]})
    false = dict.fromkeys(FALSE, 0)
    for k, r in enumerate(occ):
        if k in hit_p:
            continue
        why = _why_false(r, true, g, tol)
        h1, h2, o = g(r["trk1"]), g(r["trk2"]), g(r["trk3"])
        false[why] += 1
        cases.append({"side": "false", "reason": why, "person": h1 if h1 == h2 else [h1, h2],
                      "occluders": pred[k].get("occluders", [o]), "frames": [r["t1"], r["t2"]],
                      "tracks": [r["trk1"], r["trk2"], r["trk3"]]})
    return {"missed": missed, "false": false, "cases": cases}
