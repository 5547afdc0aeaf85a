"""Each built-in detector's precision and recall on hand-checked boxes: the eight sampled
frames of the Hamilton clip annotated in ``examples/hamilton-faces/truth.json`` (every person
and face a viewer sees; blurred or cut-off people are regions to ignore).

A detection is right where it overlaps an unmatched true box of its class by IoU >= 0.3
(the hand boxes are good to about 10 pixels, and a person's extent in a close-up is a
judgement), matched greedily by overlap; a detection mostly (half its area) inside an
ignore region counts neither way.

    python benchmarks/bench_detectors.py     # writes benchmarks/results/detectors.json
"""

from __future__ import annotations

import json
import time

import numpy as np

from common import DATA, RESULTS, ROOT, need, write_json

TRUTH = ROOT / "examples" / "hamilton-faces" / "truth.json"
MIN_IOU = 0.3
#: single detectors, then the combinations a domain may name
RUNS = {"hog_people": ["hog_people"], "upper_body": ["upper_body"],
        "frontal_face": ["frontal_face"], "profile_face": ["profile_face"],
        "faces domain (hog_people, frontal_face)": ["hog_people", "frontal_face"],
        "with profiles (hog_people, frontal_face, profile_face)":
            ["hog_people", "frontal_face", "profile_face"]}


def _iou(a, b) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def _inside(box, region) -> float:
    ix = max(0.0, min(box[2], region[2]) - max(box[0], region[0]))
    iy = max(0.0, min(box[3], region[3]) - max(box[1], region[1]))
    return ix * iy / max((box[2] - box[0]) * (box[3] - box[1]), 1e-9)


def score(found: dict[int, list], truth: dict, cls: int, key: str) -> dict:
    tp = fp = fn = 0
    for f, fr in truth["frames"].items():
        true = list(fr.get(key, {}).values())
        ignore = fr.get("ignore", [])
        dets = sorted((d for d in found.get(int(f), []) if d[5] == cls), key=lambda d: -d[4])
        boxes = [(d[0], d[1], d[0] + d[2], d[1] + d[3]) for d in dets]
        pairs = sorted(((_iou(b, t), i, j) for i, b in enumerate(boxes) for j, t in enumerate(true)),
                       reverse=True)
        used_d, used_t = set(), set()
        for v, i, j in pairs:
            if v >= MIN_IOU and i not in used_d and j not in used_t:
                used_d.add(i)
                used_t.add(j)
        tp += len(used_t)
        fn += len(true) - len(used_t)
        fp += sum(1 for i, b in enumerate(boxes) if i not in used_d
                  and not any(_inside(b, r) >= 0.5 for r in ignore))
    return {"tp": tp, "fp": fp, "fn": fn,
            "precision": round(tp / (tp + fp), 3) if tp + fp else None,
            "recall": round(tp / (tp + fn), 3) if tp + fn else None}


def main() -> None:
    import cv2

    from vxp.detection import detect_frame, detectors_for
    from vxp.observations import CLASS_IDS

    truth = json.loads(TRUTH.read_text())
    video = DATA / truth["video"]
    need(video)
    want = {int(f) for f in truth["frames"]}
    frames: dict[int, np.ndarray] = {}
    cap = cv2.VideoCapture(str(video))
    i = 0
    while len(frames) < len(want):
        ok, img = cap.read()
        if not ok:
            break
        i += 1
        if i in want:
            frames[i] = img
    cap.release()
    report: dict = {"frames": sorted(frames), "min_iou": MIN_IOU, "detectors": {}}
    for name, names in RUNS.items():
        dets = detectors_for([], upscale=1.5, names=names)
        t0 = time.perf_counter()
        found = {k: detect_frame(dets, 0.4, k, img) for k, img in frames.items()}
        report["detectors"][name] = {
            "person": score(found, truth, CLASS_IDS["person"], "persons"),
            "face": score(found, truth, CLASS_IDS["face"], "faces"),
            "seconds_per_frame": round((time.perf_counter() - t0) / len(frames), 3)}
    write_json(RESULTS / "detectors.json", report)
    print(json.dumps(report["detectors"], indent=1))


if __name__ == "__main__":
    main()
