"""Stage 0: detections from video pixels, for users who start from a video.

Detectors that ship inside opencv-python 4.x and need no download (``DETECTORS``, chosen per
domain by ``detectors:`` in its YAML): the HOG people detector
(``cv2.HOGDescriptor_getDefaultPeopleDetector``) and OpenCV's Haar cascades
(``cv2.data.haarcascades``): frontal and profile faces (the profile cascade sees faces turned
one way; it is also run on the mirrored frame), upper bodies. Any object with a
``detect(frame, index)`` method returning ``(left, top, width, height, confidence,
class_id)`` tuples can stand in for them (see
:class:`Detector`); :class:`TextDetector` reads one YOLO-style text file per frame.

Confidences: HOG's SVM margin and the cascade's level weight, both unbounded; vxp's tracker
thresholds on per-sequence ranks, so their scale does not matter.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator, Protocol

import numpy as np

from vxp.errors import VxpError
from vxp.files import atomic_write
from vxp.observations import CLASS_IDS

Detection = tuple[float, float, float, float, float, int]


class Detector(Protocol):
    """What vxp needs of a detector: boxes for one BGR frame (``index`` is 1-based)."""

    def detect(self, frame: np.ndarray, index: int) -> list[Detection]: ...


def nms(boxes: list[Detection], iou: float = 0.4) -> list[Detection]:
    """Non-maximum suppression per class (OpenCV's ``dnn.NMSBoxes``)."""
    import cv2

    out: list = []
    for c in sorted({b[5] for b in boxes}):
        sel = [b for b in boxes if b[5] == c]
        scores = np.array([b[4] for b in sel], float)
        # NMSBoxes wants a non-negative score threshold and drops scores not above it: shift
        # all scores above 0 (HOG margins can be < 0), so that no box is lost to the threshold
        keep = cv2.dnn.NMSBoxes([list(map(float, b[:4])) for b in sel],
                                (scores - scores.min() + 1.0).tolist(), 0.0, iou)
        out.extend(sel[int(i)] for i in np.array(keep).reshape(-1))
    return out


@dataclass
class HogPeople:
    """OpenCV's HOG + linear SVM people detector.

    Its 64x128 window holds a person about 96 px tall; ``upscale`` enlarges the frame first so
    that smaller people are found: at the default 1.75, people from about 55 px (PETS09's
    smallest), and no larger an image than that needs (the pyramid's cost grows with its
    area). HOG boxes carry padding around the person: ``shrink_w`` / ``shrink_h`` keep that
    fraction of the box width and height (centred horizontally, ``top_offset`` of the height
    cut from the top). ``scale`` is the pyramid's step: the largest that loses at most one
    point of recall against OpenCV's usual 1.05 (``benchmarks/bench_detect.py``, ``pyramid``),
    since the pyramid's cost grows as 1 / (1 - 1 / scale^2).
    """

    upscale: float = 1.75
    win_stride: int = 8
    scale: float = 1.07
    # median ratios of ground-truth to HOG boxes on PETS09-S2L1 frames 1-150
    # (benchmarks/bench_video.py recomputes them)
    shrink_w: float = 0.50
    shrink_h: float = 0.76
    top_offset: float = 0.10
    min_weight: float = 0.0

    def __post_init__(self):
        import cv2

        self._hog = cv2.HOGDescriptor()
        self._hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())

    # sent to detection workers as settings; OpenCV's objects are made again there
    def __getstate__(self):
        return {k: v for k, v in self.__dict__.items() if k != "_hog"}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.__post_init__()

    #: HOG's detection window (width, height): a smaller image crashes OpenCV's detector
    WINDOW = (64, 128)

    def detect(self, frame: np.ndarray, index: int) -> list[Detection]:
        import cv2

        h, w = frame.shape[:2]
        if w * self.upscale < self.WINDOW[0] or h * self.upscale < self.WINDOW[1]:
            raise VxpError(f"frame {index} is {w}x{h} pixels: at upscale {self.upscale:g} it is "
                           f"smaller than HOG's {self.WINDOW[0]}x{self.WINDOW[1]} window "
                           "(raise --upscale)")
        # grey: HOG takes each pixel's strongest gradient over the colour channels, and one
        # channel costs 15 % less CPU (PETS09 frames: recall 0.86 at IoU 0.5 either way)
        img = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY) if frame.ndim == 3 else frame
        if self.upscale != 1:
            img = cv2.resize(img, None, fx=self.upscale, fy=self.upscale)
        rects, weights = self._hog.detectMultiScale(img, winStride=(self.win_stride,) * 2,
                                                    padding=(8, 8), scale=self.scale)
        out = []
        for (x, y, w, h), wt in zip(np.asarray(rects).reshape(-1, 4), np.asarray(weights).reshape(-1)):
            if wt < self.min_weight:
                continue
            x, y, w, h = (v / self.upscale for v in (x, y, w, h))
            nw, nh = w * self.shrink_w, h * self.shrink_h
            out.append((x + (w - nw) / 2, y + h * self.top_offset, nw, nh, float(wt), CLASS_IDS["person"]))
        return out


@dataclass
class HaarCascade:
    """One of OpenCV's Haar cascades; confidence is the cascade's level weight. ``mirror``:
    also run on the mirrored frame (a cascade trained on faces turned one way finds the
    others there); boxes found both ways are merged by the per-class NMS."""

    scale: float = 1.1
    min_neighbors: int = 4
    min_size: int = 20
    cascade: str = "haarcascade_frontalface_default.xml"
    class_id: int = CLASS_IDS["face"]
    mirror: bool = False

    def __post_init__(self):
        import cv2

        path = Path(cv2.data.haarcascades) / self.cascade
        self._cascade = cv2.CascadeClassifier(str(path))
        if self._cascade.empty():
            raise VxpError("cannot load OpenCV's cascade", path)

    def __getstate__(self):
        return {k: v for k, v in self.__dict__.items() if k != "_cascade"}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.__post_init__()

    def detect(self, frame: np.ndarray, index: int) -> list[Detection]:
        import cv2

        h, w = frame.shape[:2]
        if min(w, h) < self.min_size:
            raise VxpError(f"frame {index} is {w}x{h} pixels: smaller than the cascade's "
                           f"{self.min_size}x{self.min_size} window")
        gray = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
        out = []
        for flipped in (False, True) if self.mirror else (False,):
            img = np.ascontiguousarray(gray[:, ::-1]) if flipped else gray
            rects, _, weights = self._cascade.detectMultiScale3(
                img, scaleFactor=self.scale, minNeighbors=self.min_neighbors,
                minSize=(self.min_size, self.min_size), outputRejectLevels=True)
            for (x, y, bw, bh), wt in zip(np.asarray(rects).reshape(-1, 4), np.asarray(weights).reshape(-1)):
                x = w - x - bw if flipped else x
                out.append((float(x), float(y), float(bw), float(bh), float(wt), self.class_id))
        return out


#: the frontal-face cascade, as the faces domain has always used it
HaarFaces = HaarCascade

#: the built-in detectors by name (a domain's ``detectors:``), each made for an upscale
DETECTORS: dict[str, Callable[[float], Detector]] = {
    "hog_people": lambda upscale: HogPeople(upscale=upscale),
    "frontal_face": lambda upscale: HaarCascade(),
    "profile_face": lambda upscale: HaarCascade(cascade="haarcascade_profileface.xml", mirror=True),
    "upper_body": lambda upscale: HaarCascade(cascade="haarcascade_upperbody.xml",
                                              class_id=CLASS_IDS["person"]),
}
#: what each class is detected with when a domain names no detectors
DEFAULT_DETECTORS = {"person": ["hog_people"], "face": ["frontal_face"]}


@dataclass
class TextDetector:
    """Detections from one text file per frame, YOLO-style: ``class cx cy w h [conf]`` with
    coordinates relative to the image size, in ``folder/<stem><frame:06d>.txt``."""

    folder: Path
    stem: str = ""

    def detect(self, frame: np.ndarray, index: int) -> list[Detection]:
        path = Path(self.folder) / f"{self.stem}{index:06d}.txt"
        if not path.exists():
            return []
        H, W = frame.shape[:2]
        out = []
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            parts = line.split()
            if not parts:
                continue
            try:
                c, cx, cy, w, h = int(parts[0]), *map(float, parts[1:5])
                conf = float(parts[5]) if len(parts) > 5 else 1.0
            except (ValueError, IndexError):
                raise VxpError("expected 'class cx cy w h [conf]'", path, n) from None
            out.append(((cx - w / 2) * W, (cy - h / 2) * H, w * W, h * H, conf, c + 1))
        return out


def detectors_for(classes: list[str], upscale: float = HogPeople.upscale,
                  names: list[str] | None = None) -> list[Detector]:
    """The built-in detectors ``names`` (``DETECTORS``), or, without names, the default ones
    for the given class names."""
    if names is None:
        names = []
        for c in classes:
            c = c.strip()
            if c not in DEFAULT_DETECTORS:
                raise VxpError(f"unknown class {c!r} for the built-in detectors (person, face)")
            names += DEFAULT_DETECTORS[c]
    for n in names:
        if n not in DETECTORS:
            raise VxpError(f"unknown detector {n!r} (built in: {', '.join(DETECTORS)})")
    return [DETECTORS[n](upscale) for n in dict.fromkeys(names)]


def frames(video: str | Path) -> Iterator[tuple[int, np.ndarray]]:
    """(1-based index, BGR frame) for every frame of a video file."""
    import cv2

    if not Path(video).is_file():
        raise VxpError("video file not found", video)
    cap = cv2.VideoCapture(str(video))
    if not cap.isOpened():
        raise VxpError("cannot open the video (not a video file, or a codec OpenCV lacks)", video)
    i = 0
    try:
        while True:
            ok, frame = cap.read()
            if not ok:
                break
            i += 1
            yield i, frame
    finally:
        cap.release()
    if i == 0:
        raise VxpError("the video holds no readable frame", video)


def video_info(video: str | Path) -> tuple[int, int, int, float]:
    """(width, height, frames, fps) of a video."""
    import cv2

    cap = cv2.VideoCapture(str(video))
    if not cap.isOpened():
        raise VxpError("cannot open the video", video)
    try:
        return (int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT)),
                int(cap.get(cv2.CAP_PROP_FRAME_COUNT)), float(cap.get(cv2.CAP_PROP_FPS)) or 25.0)
    finally:
        cap.release()


_WORKER: dict = {}


def _start_worker(detectors: list[Detector], nms_iou: float) -> None:
    import cv2

    cv2.setNumThreads(1)  # one process a core: OpenCV's own threads would only compete
    _WORKER.update(detectors=detectors, nms_iou=nms_iou)


def _order(d: Detection) -> tuple:
    return (d[5], -d[4], d[0], d[1], d[2], d[3])


def detect_frame(detectors: list[Detector], nms_iou: float, i: int, frame: np.ndarray) -> list[Detection]:
    """Every detector's boxes on one frame (``i``, 1-based), with per-class NMS, in a fixed
    order (class, confidence, position): OpenCV's threads return HOG's boxes in the order
    they finish, which would make the file, and NMS among equal scores, depend on the
    machine's load and on ``--jobs``."""
    found = sorted((d for det in detectors for d in det.detect(frame, i)), key=_order)
    return sorted(nms(found, nms_iou), key=_order)


def _detect_in_worker(i: int, frame: np.ndarray) -> tuple[int, list[Detection]]:
    return i, detect_frame(_WORKER["detectors"], _WORKER["nms_iou"], i, frame)


def _numbered(video, max_frames):
    for i, frame in frames(video):
        if max_frames and i > max_frames:
            return
        yield i, frame


def detect_video(video: str | Path, detectors: list[Detector], out: str | Path,
                 nms_iou: float = 0.4, progress=None, max_frames: int | None = None,
                 jobs: int = 1) -> int:
    """Run the detectors on every frame and write a MOTChallenge det file (class in column 8);
    ``jobs`` processes detect frames in parallel (the frames are read here, in order, and at
    most a few per process are in flight), with the same detections as one."""
    from concurrent.futures.process import BrokenProcessPool

    found: dict[int, list[Detection]] = {}
    if jobs <= 1:
        for i, frame in _numbered(video, max_frames):
            found[i] = detect_frame(detectors, nms_iou, i, frame)
            if progress:
                progress(i)
    else:
        try:
            _detect_parallel(video, max_frames, jobs, detectors, nms_iou, found, progress)
        except BrokenProcessPool:
            raise VxpError("a detection worker died (out of memory?); try --jobs 1", video) from None
    rows = [f"{i},-1,{x:.1f},{y:.1f},{w:.1f},{h:.1f},{conf:.4f},{c},-1,-1\n"
            for i in sorted(found) for x, y, w, h, conf, c in found[i]]
    with atomic_write(out) as fh:
        fh.writelines(rows)
    return len(rows)


def _detect_parallel(video, max_frames, jobs, detectors, nms_iou, found, progress) -> None:
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    # spawned, not forked: a child forked after OpenCV started its threads can wait for a
    # lock no thread of its own will release (measured: both workers idle for good)
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_start_worker, initargs=(detectors, nms_iou)) as pool:
        pending: set = set()
        for i, frame in _numbered(video, max_frames):
            pending.add(pool.submit(_detect_in_worker, i, frame))
            if len(pending) >= 3 * jobs:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    k, dets = f.result()
                    found[k] = dets
                if progress:
                    progress(len(found))
        for f in pending:
            k, dets = f.result()
            found[k] = dets
        if progress:
            progress(len(found))
