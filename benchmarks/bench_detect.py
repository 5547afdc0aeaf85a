"""Detection speed: OpenCV's HOG people detector (`vxp detect`, upscale 2) on the first 60
frames of PETS09's vtest.avi (768x576) with one process and with two (`--jobs 2`), frames
per second and whether the detections are identical.

    python benchmarks/bench_detect.py   # writes benchmarks/results/detect.json
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from common import DATA, RESULTS, need

FRAMES = 60


def main() -> None:
    from vxp.detection import detect_video, detectors_for

    video = DATA / "video" / "vtest.avi"
    need(video)
    out: dict = {"video": "video/vtest.avi", "frames": FRAMES, "cpus": os.cpu_count(), "runs": {}}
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
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "detect.json").write_text(json.dumps(out, indent=1))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
