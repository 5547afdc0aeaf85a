"""Video in (issue 8): PETS09-S2L1 scored from pixels (vtest.avi is that video, frame for
frame), and the faces and movies domains run on the other clips, with frames to look at.

1. Calibrate the HOG box (width, height, top offset) on frames 1-150: median ratios of matched
   ground-truth to raw HOG boxes (frames upscaled as HOG's default, since people there are
   50-150 px tall).
2. Detect in all 795 frames with the calibrated detector, then `vxp track` and `vxp solve`,
   scored with TrackEval against mot15/PETS09-S2L1/gt/gt.txt.
3. `vxp solve --video` for faces on short_hamilton_clip.mp4 and movies on Megamind.avi;
   rendered frames in benchmarks/results/video_*/ to check by eye.

    python benchmarks/bench_video.py   # writes benchmarks/results/video.json
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from common import DATA, MOT15, RESULTS, need
from vxp.api import sequence_from_video, solve_sequence, track_only, tracker_config
from vxp.detection import HogPeople, detect_video, frames
from vxp.domains import get_domain
from vxp.geometry import iou_matrix
from vxp.observations import Sequence, read_detections, read_groundtruth, read_seqinfo
from vxp.render import render
from vxp.scoring import evaluate


def calibrate(video: Path, gt, n: int = 150) -> dict:
    raw = HogPeople(shrink_w=1.0, shrink_h=1.0, top_offset=0.0)
    guess = HogPeople()
    pairs = []
    for i, img in frames(video):
        if i > n:
            break
        d = np.array([b[:4] for b in raw.detect(img, i)]).reshape(-1, 4)
        g = gt.box[gt.frame == i]
        if not len(d) or not len(g):
            continue
        nw, nh = d[:, 2] * guess.shrink_w, d[:, 3] * guess.shrink_h
        c = np.c_[d[:, 0] + (d[:, 2] - nw) / 2, d[:, 1] + d[:, 3] * guess.top_offset, nw, nh]
        iou = iou_matrix(c, g)
        r, k = linear_sum_assignment(-iou)
        pairs += [(d[a], g[b]) for a, b in zip(r, k) if iou[a, b] > 0.3]
    D, G = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    return {"pairs": len(pairs), "shrink_w": float(np.median(G[:, 2] / D[:, 2])),
            "shrink_h": float(np.median(G[:, 3] / D[:, 3])),
            "top_offset": float(np.median((G[:, 1] - D[:, 1]) / D[:, 3]))}


def main() -> None:
    video = DATA / "video" / "vtest.avi"
    need(video)
    need(MOT15 / "PETS09-S2L1")
    out: dict = {}
    gt = read_groundtruth(MOT15 / "PETS09-S2L1" / "gt" / "gt.txt")
    cal_path = RESULTS / "cache" / "calibration.json"
    if cal_path.is_file():
        cal = json.loads(cal_path.read_text())
    else:
        cal = calibrate(video, gt)
        cal_path.parent.mkdir(parents=True, exist_ok=True)
        cal_path.write_text(json.dumps(cal))
    out["calibration"] = cal
    print(cal, file=sys.stderr)
    tmp = RESULTS / "cache"  # detections are slow (HOG at 2x): kept for reruns, not committed
    tmp.mkdir(parents=True, exist_ok=True)
    det = tmp / "vtest.det.txt"
    hog = HogPeople(shrink_w=cal["shrink_w"], shrink_h=cal["shrink_h"], top_offset=cal["top_offset"])
    if not det.is_file():
        detect_video(video, [hog], det)
    info = read_seqinfo(MOT15 / "PETS09-S2L1" / "seqinfo.ini")
    seq = Sequence(path=None, info=info, dets=read_detections(det), gt=gt, det_path=det)
    d = get_domain("pedestrians")
    base = track_only(seq, tracker_config(d))
    run = solve_sequence(seq, d)
    per, _ = evaluate([("track", gt, base, info.length), ("solve", gt, run.corrected, info.length)])
    out["pets_from_pixels"] = {"detections": len(seq.dets),
                               "track": {k: per[0][k] for k in ("MOTA", "IDF1", "IDSW", "HOTA")},
                               "solve": {k: per[1][k] for k in ("MOTA", "IDF1", "IDSW", "HOTA")}}
    print(out["pets_from_pixels"], file=sys.stderr)
    for name, clip, dom in (("faces", "short_hamilton_clip.mp4", "faces"), ("movies", "Megamind.avi", "movies")):
        v = DATA / "video" / clip
        if not v.exists():
            continue
        dd = get_domain(dom)
        s = sequence_from_video(v, dd, tmp / f"{clip}.det.txt")
        r = solve_sequence(s, dd)
        folder = RESULTS / f"video_{name}"
        key = sorted({e.get("t", e.get("t1")) for e in r.explanation.events if e.get("t", e.get("t1"))})[:6]
        key = key or [1, s.info.length // 2]
        render(r.corrected, folder, (s.info.width, s.info.height), s.info.length, v,
               r.explanation.to_dict(), s.info.fps, frames_only=key)
        out[name] = {"clip": clip, "detections": len(s.dets), "objects": len(r.explanation.objects),
                     "events": r.explanation.counts(), "frames_rendered": key}
        print(name, out[name], file=sys.stderr)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "video.json").write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
