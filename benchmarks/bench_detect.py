"""Detection speed: OpenCV's HOG people detector (`vxp detect`, its default upscale) on the first 60
frames of PETS09's vtest.avi (768x576) with one process and with two (`--jobs 2`), frames
per second and whether the detections are identical; then `vxp solve --video vtest.avi
--jobs 2` end to end on all 795 frames (detection, tracking, abduction, the tracks written),
its frames per second and its accuracy against the PETS09-S2L1 ground truth (TrackEval).

``pyramid``: the detector's recall and precision (IoU >= 0.5, one to one per frame) against
that ground truth on every 5th frame, and its seconds per frame, for each pyramid step in
``STEPS``: ``HogPeople.scale`` is the largest step that loses at most one point of recall
against OpenCV's usual 1.05 (what the pyramid's cost buys).

    python benchmarks/bench_detect.py   # writes benchmarks/results/detect.json
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from common import DATA, RESULTS, need, write_json

FRAMES = 60
#: pyramid steps compared (OpenCV's usual 1.05 first)
STEPS = (1.05, 1.06, 1.07, 1.08, 1.1)


def main() -> None:
    from vxp.detection import HogPeople, detect_video, detectors_for

    video = DATA / "video" / "vtest.avi"
    need(video)
    out: dict = {"video": "video/vtest.avi", "frames": FRAMES, "cpus": os.cpu_count(),
                 "upscale": HogPeople.upscale, "runs": {}}
    texts = {}
    with tempfile.TemporaryDirectory() as tmp:
        for jobs in (1, 2):
            det = Path(tmp) / f"det{jobs}.txt"
            t0 = time.perf_counter()
            n = detect_video(video, detectors_for(["person"]), det, max_frames=FRAMES, jobs=jobs)
            dt = time.perf_counter() - t0
            texts[jobs] = det.read_text()
            out["runs"][str(jobs)] = {"detections": n, "seconds": round(dt, 2),
                                      "frames_per_s": round(FRAMES / dt, 2)}
    out["identical"] = texts[1] == texts[2]
    out["pyramid"] = pyramid(video)
    out["end_to_end"] = end_to_end(video)
    write_json(RESULTS / "detect.json", out)
    print(json.dumps(out))


def pyramid(video: Path, every: int = 5) -> dict:
    """Recall, precision and seconds per frame of HOG at each step of ``STEPS``."""
    import numpy as np
    from scipy.optimize import linear_sum_assignment

    from vxp.detection import HogPeople, frames
    from vxp.geometry import iou_matrix
    from vxp.observations import read_groundtruth

    gt_path = DATA / "mot15" / "PETS09-S2L1" / "gt" / "gt.txt"
    if not gt_path.is_file():
        return {}
    gt = read_groundtruth(gt_path)
    imgs = [(i, img) for i, img in frames(video) if i % every == 0]
    out = {}
    for step in STEPS:
        hog = HogPeople(scale=step)
        tp = fp = fn = 0
        t0 = time.perf_counter()
        for i, img in imgs:
            d = np.array([b[:4] for b in hog.detect(img, i)]).reshape(-1, 4)
            g = gt.box[gt.frame == i]
            m = 0
            if len(d) and len(g):
                iou = iou_matrix(d, g)
                r, k = linear_sum_assignment(-iou)
                m = int((iou[r, k] >= 0.5).sum())
            tp, fp, fn = tp + m, fp + len(d) - m, fn + len(g) - m
        out[str(step)] = {"frames": len(imgs), "recall": round(tp / max(tp + fn, 1), 4),
                          "precision": round(tp / max(tp + fp, 1), 4),
                          "seconds_per_frame": round((time.perf_counter() - t0) / len(imgs), 3)}
        print(step, out[str(step)], file=sys.stderr)
    return out


def end_to_end(video: Path) -> dict:
    """``vxp solve --video`` as a user runs it, timed from outside, scored on PETS09-S2L1."""
    import subprocess

    from vxp.detection import video_info
    from vxp.observations import read_groundtruth, read_tracks
    from vxp.scoring import evaluate

    gt_path = DATA / "mot15" / "PETS09-S2L1" / "gt" / "gt.txt"
    n = video_info(video)[2]
    with tempfile.TemporaryDirectory() as tmp:
        res = Path(tmp) / "vtest.txt"
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "vxp", "solve", "--video", str(video), "--jobs", "2",
                        "--out", str(res)], check=True, stdout=subprocess.DEVNULL)
        dt = time.perf_counter() - t0
        out = {"frames": n, "jobs": 2, "seconds": round(dt, 1), "frames_per_s": round(n / dt, 2)}
        if gt_path.is_file():
            per, _ = evaluate([("PETS09-S2L1", read_groundtruth(gt_path), read_tracks(res), n)])
            out.update({k: round(float(per[0][k]), 2) for k in ("MOTA", "IDF1", "HOTA")})
    print(out, file=sys.stderr)
    return out


if __name__ == "__main__":
    main()
