"""Render, plot and report on a tiny synthetic video made in the test."""

import shutil
import subprocess

import numpy as np
import pytest

from helpers import vxp


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    import cv2

    d = tmp_path_factory.mktemp("video")
    video = d / "tiny.mp4"
    w = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), 10, (320, 240))
    rows = []
    for f in range(1, 41):
        img = np.full((240, 320, 3), 90, np.uint8)
        x = 10 + 5 * f
        cv2.rectangle(img, (x, 80), (x + 30, 160), (0, 0, 255), -1)
        w.write(img)
        if not 18 <= f <= 22:  # a gap the abduction bridges
            rows.append(f"{f},-1,{x},80,30,80,{60 + f % 7},-1,-1,-1")
    w.release()
    seq = d / "seq"
    (seq / "det").mkdir(parents=True)
    (seq / "det" / "det.txt").write_text("\n".join(rows) + "\n")
    (seq / "seqinfo.ini").write_text("[Sequence]\nname=tiny\nframeRate=10\nseqLength=40\nimWidth=320\nimHeight=240\n")
    r = vxp("solve", seq, "--out", d / "r.txt", "--explanation", d / "e.json", "--max-lost", "2")
    assert r.returncode == 0, r.stderr
    return d, video, seq


def test_render_video_and_pngs(scene):
    import cv2

    d, video, seq = scene
    r = vxp("render", "--video", video, "--tracks", d / "r.txt", "--explanation", d / "e.json",
            "--out", d / "out.mp4")
    assert r.returncode == 0, r.stderr
    cap = cv2.VideoCapture(str(d / "out.mp4"))
    assert (d / "out.mp4").stat().st_mode & 0o044  # an ordinary file, not mkstemp's 0600
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 40
    r = vxp("render", "--seq", seq, "--tracks", d / "r.txt", "--before", d / "r.txt", "--out", d / "pngs")
    assert r.returncode == 0, r.stderr
    pngs = sorted((d / "pngs").glob("*.png"))
    assert len(pngs) == 40 and cv2.imread(str(pngs[0])).shape == (240, 640, 3)  # side by side


def test_interpolated_boxes_are_drawn_dashed(scene):
    from vxp.observations import read_detections
    from vxp.render import draw

    d, _, _ = scene
    tracks = read_detections(d / "r.txt")
    i = int(np.flatnonzero((tracks.frame == 20))[0])
    assert tracks.conf[i] == 0  # the gap frame is interpolated
    img = draw(np.zeros((240, 320, 3), np.uint8), tracks, np.array([i]), [])
    x, y, w, h = tracks.box[i].astype(int)
    top = img[y, x:x + w].any(axis=1)
    assert 0.2 < top.mean() < 0.9  # a dashed edge: some pixels drawn, some not


def test_timeline_plot(scene):
    d, _, _ = scene
    r = vxp("plot", "timeline", d / "e.json", "--out", d / "tl.png")
    assert r.returncode == 0, r.stderr
    assert (d / "tl.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_report_is_self_contained(scene):
    d, video, seq = scene
    # frames from the video, scores from the sequence's ground truth: both at once
    (seq / "gt").mkdir(exist_ok=True)
    (seq / "gt" / "gt.txt").write_text("".join(f"{f},1,{10 + 5 * f},80,30,80,1,1,1\n" for f in range(1, 41)))
    r = vxp("report", "--video", video, "--seq", seq, "--tracks", d / "r.txt", "--explanation",
            d / "e.json", "--out", d / "report.html")
    assert r.returncode == 0, r.stderr
    assert "with scores" in r.stdout
    page = (d / "report.html").read_text()
    assert "Scores against the ground truth" in page and "Each object's story" in page
    assert "data:image/jpeg;base64," in page and "data:image/png;base64," in page  # frames, timeline
    assert "missed by the detector" in page and "{" not in page.split("<pre>")[0].split("</style>")[1]
    # what an object's story tells is not told again among the other findings
    stories = page.split("Each object's story")[1].split("How sure")[0]
    gap = [li for li in stories.split("<li>") if "missed by the detector" in li][0].split("</li>")[0]
    assert stories.count(gap) == 1
    assert "http://" not in page and "https://" not in page and "src='/" not in page
    assert len(page) < 2_000_000


def test_report_refuses_inputs_of_different_sequences(scene, tmp_path):
    import json

    d, video, seq = scene
    e = json.loads((d / "e.json").read_text())
    e["sequence"] = "another"
    (tmp_path / "e.json").write_text(json.dumps(e))
    r = vxp("report", "--seq", seq, "--tracks", d / "r.txt", "--explanation", tmp_path / "e.json",
            "--out", tmp_path / "report.html")
    assert r.returncode == 2 and "'another'" in r.stderr and "'tiny'" in r.stderr
    assert not (tmp_path / "report.html").exists()
    (tmp_path / "far.txt").write_text("900,1,10,10,20,40,1,-1,-1,-1\n")
    r = vxp("report", "--video", video, "--tracks", tmp_path / "far.txt", "--explanation", d / "e.json",
            "--out", tmp_path / "report.html")
    assert r.returncode == 2 and "reach frame 900" in r.stderr and "Traceback" not in r.stderr


def test_key_frames_spread_over_the_video_and_prefer_rare_events():
    from vxp.explanation import Sentence
    from vxp.report import key_frames

    told = [Sentence(f, f + 4, 1, "missing_det", f"gap at {f}", {}) for f in range(1, 1000, 7)]
    told.append(Sentence(500, 500, 2, "exits", "exits at 500", {}))
    shots = key_frames(told, 1000, k=10)
    frames = [s.frame for s in shots]
    assert len(shots) == 10 and frames == sorted(frames)
    assert frames[0] < 100 and frames[-1] > 900  # the whole video, not its first events
    assert any(s.frame == 500 and s.captions[0] == "exits at 500" for s in shots)  # rarest first
    assert key_frames([], 100) == []


def _chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _browser(args, tmp_path, timeout=120):
    return subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                           "--no-first-run", "--disable-background-networking",
                           "--disable-component-update", "--disable-sync",
                           f"--user-data-dir={tmp_path / 'prof'}", *args],
                          capture_output=True, text=True, timeout=timeout)


def test_report_in_headless_chromium(scene, tmp_path):
    import cv2

    if not _chromium():
        pytest.skip("chromium is not installed")
    d, video, seq = scene
    vxp("report", "--video", video, "--tracks", d / "r.txt", "--explanation", d / "e.json",
        "--out", d / "report.html")
    shot = tmp_path / "shot.png"
    r = _browser([f"--screenshot={shot}", "--window-size=1100,1400", (d / "report.html").as_uri()], tmp_path)
    assert shot.is_file(), r.stderr[-2000:]
    img = cv2.imread(str(shot))
    # the key frames (the scene's grey background, 90) were decoded and drawn on the page
    grey = (np.abs(img.astype(int) - 90).max(axis=2) < 6).mean()
    assert grey > 0.02, grey


@pytest.mark.parametrize("suffix", [".webm", ".mp4"])
def test_rendered_video_plays_in_a_browser(scene, tmp_path, suffix):
    if not _chromium():
        pytest.skip("chromium is not installed")
    if suffix == ".mp4":
        pytest.importorskip("av")  # H.264 comes with the video extra
    d, video, seq = scene
    out = tmp_path / f"v{suffix}"
    r = vxp("render", "--video", video, "--tracks", d / "r.txt", "--explanation", d / "e.json", "--out", out)
    assert r.returncode == 0, r.stderr
    (tmp_path / "play.html").write_text(
        f"<video id=v src='{out.name}'></video><p id=o>none</p><script>const v=document.getElementById('v');"
        "v.onloadeddata=()=>{document.getElementById('o').textContent='played '+v.videoWidth};"
        "v.onerror=()=>{document.getElementById('o').textContent='error '+v.error.code};</script>")
    r = _browser(["--allow-file-access-from-files", "--virtual-time-budget=10000", "--dump-dom",
                  (tmp_path / "play.html").as_uri()], tmp_path)
    assert "played 320" in r.stdout, r.stdout[-500:]


def test_labels_stay_inside_the_frame_and_clear_of_each_other():
    from vxp.render import _Placer

    p = _Placer(320, 240)
    spots = [p.place(120, 20, (280, 200, 318, 238)) for _ in range(3)]  # a box at the corner
    for x, y in spots:
        assert 0 <= x <= 320 - 120 and 0 <= y <= 240 - 20
    rects = [(x, y, x + 120, y + 20) for x, y in spots]
    for i, a in enumerate(rects):
        for b in rects[i + 1:]:
            assert min(a[2], b[2]) <= max(a[0], b[0]) or min(a[3], b[3]) <= max(a[1], b[1])


@pytest.mark.slow
def test_solve_from_video_caches_detections(scene, tmp_path):
    d, video, _ = scene
    r = vxp("solve", "--video", video, "--out", tmp_path / "r.txt", "--format", "json")
    assert r.returncode == 0, r.stderr
    cache = tmp_path / "r.txt.det.txt"
    assert cache.is_file()
    mtime = cache.stat().st_mtime
    r = vxp("solve", "--video", video, "--out", tmp_path / "r.txt")
    assert r.returncode == 0 and cache.stat().st_mtime == mtime  # reused


def test_detect_cli_and_unreadable_video(scene, tmp_path):
    d, video, _ = scene
    r = vxp("detect", video, "--classes", "person,face", "--upscale", "1", "--out", tmp_path / "det.txt")
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "bad.mp4"
    bad.write_bytes(b"nope")
    r = vxp("detect", bad, "--out", tmp_path / "x.txt")
    assert r.returncode == 2 and "bad.mp4" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "x.txt").exists()


def test_text_detector_reads_yolo_style_files(tmp_path):
    import cv2

    from vxp.detection import TextDetector, detect_video
    from vxp.errors import VxpError

    video = tmp_path / "v.mp4"
    w = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), 10, (200, 100))
    for _ in range(3):
        w.write(np.zeros((100, 200, 3), np.uint8))
    w.release()
    labels = tmp_path / "labels"
    labels.mkdir()
    (labels / "v_000002.txt").write_text("0 0.5 0.5 0.2 0.4 0.9\n1 0.25 0.25 0.1 0.1\n")
    out = tmp_path / "det.txt"
    assert detect_video(video, [TextDetector(labels, stem="v_")], out) == 2
    rows = [l.split(",") for l in out.read_text().splitlines()]
    assert rows[0][:6] == ["2", "-1", "80.0", "30.0", "40.0", "40.0"] and rows[0][7] == "1"
    assert rows[1][6] == "1.0000" and rows[1][7] == "2"  # no confidence: 1; class 1 -> face (2)
    (labels / "v_000003.txt").write_text("0 0.5 x\n")
    with pytest.raises(VxpError) as e:
        detect_video(video, [TextDetector(labels, stem="v_")], out)
    assert e.value.line == 1 and "v_000003.txt" in str(e.value)


def test_an_occlusion_in_turn_is_labelled_with_both_occluders():
    from vxp.render import labels

    expl = {"objects": [{"id": 1, "tracks": [7, 8]}, {"id": 2, "tracks": [9]}, {"id": 3, "tracks": [12]}],
            "events": [{"type": "occludes", "trk1": 7, "trk2": 8, "trk3": 9, "t1": 10, "t2": 20},
                       {"type": "occluded_in_turn", "trk1": 7, "trk2": 8, "trk3": 9, "trk4": 12,
                        "t1": 10, "t2": 20}]}
    assert labels(expl, 25)[15] == [(1, "occluded by 2"), (1, "then by 3")]


def test_detection_in_parallel_gives_what_one_process_gives(tmp_path, scene):
    import cv2

    from vxp.detection import TextDetector, detect_video
    from vxp.errors import VxpError

    video = tmp_path / "v.mp4"
    w = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), 10, (200, 100))
    for _ in range(25):
        w.write(np.zeros((100, 200, 3), np.uint8))
    w.release()
    labels = tmp_path / "labels"
    labels.mkdir()
    for f in range(1, 26, 2):
        (labels / f"v_{f:06d}.txt").write_text(f"0 0.5 0.5 0.2 0.4 0.{f % 9 + 1}\n1 0.25 0.25 0.1 0.1\n")
    one, two = tmp_path / "one.txt", tmp_path / "two.txt"
    assert detect_video(video, [TextDetector(labels, stem="v_")], one) == 26
    assert detect_video(video, [TextDetector(labels, stem="v_")], two, jobs=2) == 26
    assert one.read_text() == two.read_text()
    # an error in a worker is the same clear error, with its file and line
    (labels / "v_000004.txt").write_text("0 0.5 x\n")
    with pytest.raises(VxpError) as e:
        detect_video(video, [TextDetector(labels, stem="v_")], two, jobs=2)
    assert e.value.line == 1 and "v_000004.txt" in str(e.value)
    # the CLI with --jobs (its workers are spawned and must not run the CLI again)
    r = vxp("detect", scene[1], "--upscale", "1", "--jobs", "2", "--out", tmp_path / "cli.txt")
    assert r.returncode == 0 and "wrote" in r.stdout, r.stderr


def test_render_reports_progress_frame_by_frame(scene, tmp_path):
    from vxp.observations import read_detections
    from vxp.render import render

    d, video, seq = scene
    seen = []
    render(read_detections(d / "r.txt"), tmp_path / "p", (320, 240), 40,
           progress=lambda i, n: seen.append((i, n)))
    assert seen == [(i, 40) for i in range(1, 41)]
