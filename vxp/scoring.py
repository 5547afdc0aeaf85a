"""Stage 7: scores, with TrackEval's metric classes (HOTA, CLEAR, Identity).

TrackEval's dataset classes want its own folder layout; vxp already holds the boxes in
memory, so this module builds TrackEval's per-sequence ``data`` dict itself and applies the
official MOTChallenge preprocessing (the devkit's rule, as in TrackEval's
``MotChallenge2DBox.get_preprocessed_seq_data``):

* MOT16/17 ground truth (9 columns): targets are rows with consider=1 and class=1;
  predictions matched (Hungarian, IoU >= 0.5) to a distractor (classes 2, 7, 8, 12) are removed.
* MOT15 ground truth (10 columns): every row with consider != 0 is a target; nothing removed.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from vxp.geometry import iou_matrix
from vxp.observations import Boxes

DISTRACTOR_CLASSES = (2, 7, 8, 12)

#: Metrics reported per sequence and combined, in table order.
COLUMNS = ("HOTA", "MOTA", "MOTP", "IDF1", "IDSW", "FP", "FN", "MT", "ML", "Frag")


@dataclass
class Scores:
    """Scores of one sequence (or the combination of several)."""

    name: str
    values: dict

    def __getitem__(self, key: str):
        return self.values[key]


def _metrics():
    # TrackEval prints its config on construction; keep stdout clean for --json.
    from trackeval.metrics import CLEAR, HOTA, Identity

    with contextlib.redirect_stdout(io.StringIO()):
        return [HOTA(), CLEAR({"THRESHOLD": 0.5, "PRINT_CONFIG": False}),
                Identity({"THRESHOLD": 0.5, "PRINT_CONFIG": False})]


def _per_frame(b: Boxes, n: int):
    order = np.argsort(b.frame, kind="stable")
    frame = b.frame[order]
    cuts = np.searchsorted(frame, np.arange(1, n + 2))
    return order, cuts


def build_data(gt: Boxes, pred: Boxes, num_frames: int, name: str = "seq") -> dict:
    """TrackEval's preprocessed ``data`` dict for one sequence."""
    n = int(max(num_frames, gt.frame.max() if len(gt) else 0, pred.frame.max() if len(pred) else 0))
    mot15 = bool(gt.extra.get("mot15", np.ones(1, bool)).all()) if len(gt) else True
    consider = gt.extra.get("consider", np.ones(len(gt)))
    go, gc = _per_frame(gt, n)
    po, pc = _per_frame(pred, n)
    data: dict[str, Any] = {k: [] for k in ("gt_ids", "tracker_ids", "gt_dets", "tracker_dets", "similarity_scores")}
    eps = np.finfo("float").eps
    for t in range(n):
        gi, pi = go[gc[t]:gc[t + 1]], po[pc[t]:pc[t + 1]]
        gbox, pbox = gt.box[gi], pred.box[pi]
        sim = iou_matrix(gbox, pbox) if len(gi) and len(pi) else np.zeros((len(gi), len(pi)))
        keep_p = np.ones(len(pi), bool)
        if not mot15 and len(gi) and len(pi):
            m = sim.copy()
            m[m < 0.5 - eps] = 0
            r, c = linear_sum_assignment(-m)
            ok = m[r, c] > eps
            r, c = r[ok], c[ok]
            keep_p[c[np.isin(gt.cls[gi][r], DISTRACTOR_CLASSES)]] = False
        keep_g = consider[gi] != 0
        if not mot15:
            keep_g &= gt.cls[gi] == 1
        data["gt_ids"].append(gt.ids[gi][keep_g])
        data["gt_dets"].append(gbox[keep_g])
        data["tracker_ids"].append(pred.ids[pi][keep_p])
        data["tracker_dets"].append(pbox[keep_p])
        data["similarity_scores"].append(sim[keep_g][:, keep_p])
    for key in ("gt_ids", "tracker_ids"):  # TrackEval wants ids 0..k-1
        allids = np.unique(np.concatenate(data[key])) if n else np.zeros(0, int)
        data[key] = [np.searchsorted(allids, ids).astype(int) for ids in data[key]]
        data["num_" + key] = len(allids)
    data["num_gt_dets"] = int(sum(len(x) for x in data["gt_ids"]))
    data["num_tracker_dets"] = int(sum(len(x) for x in data["tracker_ids"]))
    data["num_timesteps"] = n
    data["seq"] = name
    return data


def _summarise(name: str, res: dict) -> Scores:
    hota, clear, ident = res["HOTA"], res["CLEAR"], res["Identity"]
    v = {
        "HOTA": 100 * float(np.mean(hota["HOTA"])),
        "MOTA": 100 * float(clear["MOTA"]),
        "MOTP": 100 * float(clear["MOTP"]),
        "IDF1": 100 * float(ident["IDF1"]),
        "IDSW": int(clear["IDSW"]),
        "FP": int(clear["CLR_FP"]),
        "FN": int(clear["CLR_FN"]),
        "TP": int(clear["CLR_TP"]),
        "MT": int(clear["MT"]),
        "ML": int(clear["ML"]),
        "Frag": int(clear["Frag"]),
        "DetA": 100 * float(np.mean(hota["DetA"])),
        "AssA": 100 * float(np.mean(hota["AssA"])),
    }
    return Scores(name, v)


def evaluate_raw(name: str, gt: Boxes, pred: Boxes, num_frames: int) -> dict:
    """TrackEval's per-sequence results, by metric name (combine them with :func:`combine`)."""
    data = build_data(gt, pred, num_frames, name)
    with contextlib.redirect_stdout(io.StringIO()):
        return {m.get_name(): m.eval_sequence(data) for m in _metrics()}


def combine(raws: dict[str, dict]) -> Scores:
    """Combined scores of several sequences' raw results (TrackEval's own combination)."""
    with contextlib.redirect_stdout(io.StringIO()):
        combined = {m.get_name(): m.combine_sequences({k: r[m.get_name()] for k, r in raws.items()})
                    for m in _metrics()}
    return _summarise("COMBINED", combined)


def evaluate(sequences: list[tuple[str, Boxes, Boxes, int]]) -> tuple[list[Scores], Scores]:
    """Score ``(name, gt, pred, num_frames)`` tuples; returns per-sequence and combined scores."""
    raw = {name: evaluate_raw(name, gt, pred, n) for name, gt, pred, n in sequences}
    return [_summarise(k, r) for k, r in raw.items()], combine(raw)


def format_table(rows: list[Scores]) -> str:
    """A plain-text table of the scores."""
    head = ["sequence", *COLUMNS]
    lines = [head]
    for s in rows:
        vals = [s.name] + [f"{s[c]:.1f}" if isinstance(s[c], float) else str(s[c]) for c in COLUMNS]
        lines.append(vals)
    widths = [max(len(r[i]) for r in lines) for i in range(len(head))]
    return "\n".join("  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in
                               enumerate(zip(r, widths))) for r in lines)


# ------------------------------------------------------------------ the paper's Table 2 columns
#
# The paper reports recoverable and non-recoverable mismatches and track precision and recall
# without defining them. vxp's definitions, on the CLEAR MOT matching (IoU >= 0.5):
#
# * an ID switch (as TrackEval counts it: a target matched to another track id than at its
#   previous match) is *recoverable* when the previous track has no box in the frame of the
#   switch (it ended, or is in a gap): joining the two tracks would repair it, which is what
#   linking hypotheses can do. It is *non-recoverable* when the previous track is still present
#   in that frame (identities swapped or stolen between live tracks): only splitting tracks
#   could repair it.
# * a predicted track is *correct* when at least half of its boxes are matched to one and the
#   same target; track precision = correct tracks / predicted tracks.
# * a target is *found* when one predicted track is matched to it in at least half of the
#   target's frames; track recall = found targets / targets.


def clear_matches(data: dict, threshold: float = 0.5):
    """Per frame, the (target, track) pairs of the CLEAR MOT matching.

    The matching loop is TrackEval's ``CLEAR.eval_sequence`` (prefer the previous frame's
    track, then IoU), restated because TrackEval does not return the pairs; a test checks that
    the ID switches counted from these pairs equal TrackEval's IDSW."""
    eps = np.finfo("float").eps
    prev_step = np.full(data["num_gt_ids"], np.nan)
    out = []
    for t in range(data["num_timesteps"]):
        g, p = data["gt_ids"][t], data["tracker_ids"][t]
        if len(g) == 0 or len(p) == 0:
            prev_step[:] = np.nan
            out.append((np.zeros(0, int), np.zeros(0, int)))
            continue
        sim = data["similarity_scores"][t]
        score = 1000 * (p[None, :] == prev_step[g[:, None]]) + sim
        score[sim < threshold - eps] = 0
        r, c = linear_sum_assignment(-score)
        ok = score[r, c] > eps
        mg, mp = g[r[ok]], p[c[ok]]
        prev_step[:] = np.nan
        prev_step[mg] = mp
        out.append((mg, mp))
    return out


def table2(gt: Boxes, pred: Boxes, num_frames: int) -> dict:
    """Mismatch kinds and track precision/recall (definitions above) for one sequence."""
    data = build_data(gt, pred, num_frames)
    matches = clear_matches(data)
    last = np.full(data["num_gt_ids"], -1)
    recoverable = nonrecoverable = 0
    n_gt, n_pr = data["num_gt_ids"], data["num_tracker_ids"]
    pair = np.zeros((n_gt, n_pr), np.int64)
    for t, (mg, mp) in enumerate(matches):
        present = set(data["tracker_ids"][t].tolist())
        for g_, p_ in zip(mg, mp):
            if last[g_] >= 0 and last[g_] != p_:
                if last[g_] in present:
                    nonrecoverable += 1
                else:
                    recoverable += 1
            last[g_] = p_
        np.add.at(pair, (mg, mp), 1)
    gt_len = np.bincount(np.concatenate(data["gt_ids"]) if num_frames else np.zeros(0, int),
                         minlength=n_gt)
    pr_len = np.bincount(np.concatenate(data["tracker_ids"]) if num_frames else np.zeros(0, int),
                         minlength=n_pr)
    correct = int((pair.max(axis=0, initial=0) * 2 >= pr_len).sum()) if n_pr else 0
    found = int((pair.max(axis=1, initial=0) * 2 >= gt_len).sum()) if n_gt else 0
    return {"mismatches": recoverable + nonrecoverable, "recoverable": recoverable,
            "nonrecoverable": nonrecoverable, "tracks": n_pr, "correct_tracks": correct,
            "targets": n_gt, "found_targets": found,
            "track_precision": 100 * correct / n_pr if n_pr else 0.0,
            "track_recall": 100 * found / n_gt if n_gt else 0.0}
