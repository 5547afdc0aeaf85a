"""The ``vxp`` command line: a thin layer over :mod:`vxp.api`.

Input problems are one line on stderr (``file:line: what is wrong``) and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from pathlib import Path

from vxp import __version__
from vxp.errors import VxpError

log = logging.getLogger("vxp")

def _finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return v


def _positive_float(text: str) -> float:
    v = _finite_float(text)
    if v <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not > 0")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not > 0")
    return v


TRACKER_FLAGS = {  # CLI overrides of the domain's tracker parameters
    "min_conf": (float, "minimum confidence that starts and continues tracks"),
    "low_conf": (float, "detections from here to --min-conf only continue tracks"),
    "confidence": (str, "threshold scale: raw, or rank (per-sequence rank in 0..1)"),
    "cost": (str, "assignment cost: iou or centre"),
    "gate": (float, "maximum assignment cost"),
    "hits_to_confirm": (int, "matched frames before a track is confirmed"),
    "max_lost": (int, "frames a lost track survives"),
}


def _add_tracker_flags(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("tracker (override the domain's tracker: section)")
    for name, (typ, help_) in TRACKER_FLAGS.items():
        g.add_argument("--" + name.replace("_", "-"), dest=name,
                       type=_finite_float if typ is float else typ, help=help_)


def _tracker_overrides(args) -> dict:
    return {k: getattr(args, k) for k in TRACKER_FLAGS if getattr(args, k) is not None}


def _add_domain_flags(p: argparse.ArgumentParser, default: str | None = "pedestrians") -> None:
    p.add_argument("--domain", default=default, help=f"domain to use (default: {default})")
    p.add_argument("--domain-path", action="append", default=[], metavar="DIR",
                   help="extra folder holding domains (repeatable; also VXP_DOMAIN_PATH)")


def cmd_track(args) -> int:
    from vxp.api import track_only, tracker_config
    from vxp.domains import get_domain
    from vxp.observations import read_sequence, write_results

    domain = get_domain(args.domain, args.domain_path)
    seq = read_sequence(args.seq, args.det, with_gt=False)
    cfg = tracker_config(domain, _tracker_overrides(args))
    rows = track_only(seq, cfg)
    write_results(args.out, rows)
    n = len(set(rows.ids.tolist()))
    if not args.quiet or args.json:
        _done(args, f"{seq.name}: {len(rows)} boxes in {n} tracks; wrote {args.out}",
              sequence=seq.name, boxes=len(rows), tracks=n, wrote=[args.out])
    return 0


def cmd_eval(args) -> int:
    from vxp.observations import read_detections, read_sequence
    from vxp.scoring import evaluate, format_table

    root, res = Path(args.data_root), Path(args.results)
    names = (args.seqs or []) + (args.only or []) or sorted(p.stem for p in res.glob("*.txt"))
    if not names:
        raise VxpError("no result files (SEQ.txt) found", res)
    rows = []
    for name in names:
        seq = read_sequence(root / name, args.det, with_gt=True) if (root / name).is_dir() else None
        if seq is None:
            raise VxpError(f"no sequence folder {name} under the data root", root)
        if seq.gt is None:
            raise VxpError("no ground truth (gt/gt.txt)", root / name)
        pred = read_detections(res / f"{name}.txt")
        rows.append((name, seq.gt, pred, seq.info.length))
    per, combined = evaluate(rows)
    if args.json:
        print(json.dumps({"sequences": {s.name: s.values for s in per}, "combined": combined.values},
                         indent=1))
    else:
        print(format_table(per + ([combined] if len(per) > 1 else [])))
    return 0


def cmd_solve(args) -> int:
    from vxp.api import default_example, solve_sequence
    from vxp.domains import get_domain
    from vxp.files import write_together
    from vxp.observations import format_results, read_sequence

    domain = get_domain(args.domain, args.domain_path)
    if args.video:
        from vxp.api import sequence_from_video

        base = Path(args.out) if args.out else Path(Path(args.video).name)
        cache = base.with_name(base.name + ".det.txt")
        seq = sequence_from_video(args.video, domain, cache, progress=_frame_progress(args),
                                  jobs=args.jobs)
        log.info("detections cached in %s", cache)
    else:
        seq_dir = Path(args.seq) if args.seq else default_example(domain)
        seq = read_sequence(seq_dir, args.det, with_gt=False)
    solver = {}
    if args.time_limit is not None:
        solver["time_limit"] = args.time_limit
    if args.conflicts is not None:
        solver["conflicts"] = args.conflicts
    if args.max_models is not None:
        solver["max_models"] = args.max_models
    consts = _known_constants(domain, dict(_const(c) for c in args.const))
    window = {k: v for k, v in (("length", args.window), ("overlap", args.overlap)) if v is not None}
    _check_window(domain, window)
    given = None
    if args.tracks:
        if args.online or args.video:
            raise VxpError("--tracks explains a finished tracker output: not with --online or --video")
        from vxp.api import with_tracks
        from vxp.observations import read_tracks

        seq, given = with_tracks(seq, domain, read_tracks(args.tracks), args.tracks)
    if args.online:
        from vxp.api import solve_online

        def final(frame, hyps):
            if not args.json:
                print(f"frame {frame}: final: " + ", ".join(str(h.term) for h in hyps), flush=True)

        run = solve_online(seq, domain, args.delay, args.step, on_final=final)
    else:
        run = solve_sequence(seq, domain, _tracker_overrides(args), solver, args.clingo_args, consts,
                             window, progress=_progress(args, seq.info.length), tracklets=given)
    expl = run.explanation
    if not expl.proven_optimal:
        why = ("the wall-clock guard (--time-limit) fired: on another machine the result may "
               "differ" if expl.search.get("time_guard") else "at its conflict budget (--conflicts)")
        log.warning("solver stopped %s; the explanation is the best found, not proven optimal", why)
    parts: dict[str | os.PathLike, str | bytes] = {}
    if args.out:
        parts[args.out] = format_results(run.corrected)
    if args.explanation:
        parts[args.explanation] = expl.to_json()
    write_together(parts)  # results and explanation replaced together or not at all
    if args.json:
        print(expl.to_json())
    else:
        _print_explanation(f"{seq.name}: domain {domain.name}, {len(run.tracklets)} tracklets, "
                           f"{len(expl.objects)} objects", expl)
    return 0


def _print_explanation(title: str, expl) -> None:
    print(title)
    for line in expl.narrative():
        print("  " + line)
    if expl.object_lines():
        print()
        for line in expl.object_lines():
            print("  " + line)
    print()
    print(expl.summary())


def _bar(args, what: str, extra=lambda *rest: ""):
    """A tqdm bar on stderr (done/total, rate, ETA) when stderr is a terminal and not -q, else
    None; the callback takes (done, total, *rest), ``extra`` turns ``rest`` into the bar's
    postfix. Never on stdout, so that --json output stays clean."""
    if args.quiet or not sys.stderr.isatty():
        return None
    import time

    from tqdm import tqdm

    bars: list = []
    t0 = time.time()

    def show(done: int, total: int, *rest) -> None:
        if not bars:  # made at the first report, when the total is known
            bars.append(tqdm(total=total, unit=what, file=sys.stderr, dynamic_ncols=True))
            bars[0].start_t = t0  # rates and ETA from when the work began
        bar = bars[0]
        bar.total = total
        text = extra(*rest).strip(" ()")
        if text:
            bar.set_postfix_str(text, refresh=False)
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return show


def _progress(args, frames: int):
    """Windowed runs: windows done, and the frame reached."""
    return _bar(args, "window", lambda frame: f" (frame {frame}/{frames})")


def _known_constants(domain, consts: dict[str, int]) -> dict[str, int]:
    """--const settings, each of a constant some loaded module declares (a misspelt one would
    otherwise change nothing, silently)."""
    if consts:
        known = domain.effective_constants()
        for name in consts:
            if name not in known:
                raise VxpError(f"--const {name}: no module of domain '{domain.name}' declares "
                               f"#const {name} (vxp domains --show {domain.name} lists them)")
    return consts


def _check_window(domain, window: dict) -> None:
    """Windows that overlap by their whole length never move on: refused."""
    from vxp.windowing import WindowConfig

    w = WindowConfig.from_dict({**domain.window, **window})
    length, overlap = w.length, w.overlap
    if length and overlap >= length:
        raise VxpError(f"window overlap {overlap} must be shorter than the window length {length} "
                       "(--overlap, --window; --window 0: one window)")


def _const(text: str) -> tuple[str, int]:
    from vxp.domains import check_constant

    name, _, value = text.partition("=")
    try:
        out = name.strip(), int(value)
    except ValueError:
        raise VxpError(f"--const {text!r}: expected NAME=INTEGER") from None
    check_constant(*out)
    return out


def cmd_domains(args) -> int:
    from vxp.domains import discover, get_domain, load_domain

    if args.show:
        d = get_domain(args.show, args.domain_path)
        consts = d.effective_constants()  # reads the modules: fails before anything is printed
        if args.json:
            _done(args, "", name=d.name, origin=d.origin, folder=str(d.folder),
                  description=d.description, modules=list(d.modules), constants=consts,
                  **{k: getattr(d, k) for k in ("tracker", "abduction_tracker", "facts", "solver",
                                                 "window") if getattr(d, k)})
            return 0
        print(f"{d.name} ({d.origin}, {d.folder}): {d.description}")
        print("modules:")
        for m in d.modules:
            print(f"  {m}")
        # every constant the modules declare, as the domain solves with it
        print("constants (* set by the domain, else the encoding's #const default):")
        for k, v in sorted(consts.items()):
            print(f"  {k} = {v}{' *' if k in d.constants else ''}")
        for section in ("tracker", "abduction_tracker", "facts", "solver", "window"):
            if getattr(d, section):
                print(f"{section}: " + ", ".join(f"{k}={v}" for k, v in getattr(d, section).items()))
        return 0
    found = []
    for name, (folder, origin) in sorted(discover(args.domain_path).items()):
        try:
            d = load_domain(folder, origin)
            desc = d.description
        except VxpError as e:
            desc = f"(invalid: {e})"
        found.append({"name": name, "origin": origin, "folder": str(folder), "description": desc})
    _done(args, "\n".join(f"{d['name']:14s} {d['origin']:16s} {d['description']}" for d in found),
          domains=found)
    return 0


def cmd_query(args) -> int:
    from vxp.api import default_example, query_sequence
    from vxp.domains import get_domain
    from vxp.observations import read_sequence

    if args.explanation:
        from vxp.query import ask_explanation

        if args.seq:
            raise VxpError("give a sequence or --explanation, not both")
        expl = _load_json(args.explanation)
        if not isinstance(expl, dict) or not isinstance(expl.get("atoms"), list):
            raise VxpError("not an explanation (vxp solve --explanation writes one): no list "
                           "of atoms", args.explanation)
        ans = ask_explanation(expl, args.question)
    else:
        domain = get_domain(args.domain, args.domain_path)
        seq = read_sequence(Path(args.seq) if args.seq else default_example(domain), args.det,
                            with_gt=False)
        ans = query_sequence(seq, domain, args.question, _tracker_overrides(args))
    if args.json:
        print(json.dumps({"columns": ans.columns, "models": ans.models,
                          "answers": [{"values": v, "holds_in": n} for v, n in ans.rows]}, indent=1))
    else:
        print(ans.table())
    return 0


def cmd_new_domain(args) -> int:
    from vxp.scaffold import new_domain

    folder = new_domain(args.name, args.path)
    files = ["domain.yaml", f"{args.name}_event.lp", f"tests/test_{args.name}.py"]
    _done(args, f"created {folder}: {', '.join(files)}\n"
                f"try: vxp solve --domain-path {args.path} --domain {args.name}\n"
                f"     python -m pytest {folder / 'tests'}",
          wrote=[str(folder / f) for f in files])
    return 0


def cmd_bench_mot(args) -> int:
    from vxp.benchmarking import run_mot, write_report
    from vxp.domains import get_domain

    domain = get_domain(args.domain, args.domain_path)
    bar = _bar(args, "sequence", lambda name="", entry=None: f" ({name})")

    def each(done: int, total: int, name: str, entry: dict) -> None:
        # each sequence's figures as it finishes (stderr: stdout stays the summary or JSON)
        if not args.quiet:
            w, s = entry["without"], entry["with"]
            line = (f"{name}: MOTA {w['MOTA']:.1f} -> {s['MOTA']:.1f}, IDF1 {w['IDF1']:.1f} -> "
                    f"{s['IDF1']:.1f}")
            if bar is not None:
                from tqdm import tqdm

                tqdm.write(line, file=sys.stderr)
            else:
                print(line, file=sys.stderr, flush=True)
        if bar is not None:
            bar(done, total, name, entry)

    report = run_mot(args.data_root, domain, args.det, args.seqs or None, progress=each)
    paths = write_report(report, args.out)
    c = report["combined"]
    _done(args, f"combined without: MOTA {c['without']['MOTA']:.1f} IDF1 {c['without']['IDF1']:.1f} "
                f"IDSW {c['without']['IDSW']}; with: MOTA {c['with']['MOTA']:.1f} "
                f"IDF1 {c['with']['IDF1']:.1f} IDSW {c['with']['IDSW']}\n"
                "wrote " + ", ".join(str(p) for p in paths),
          combined=c, wrote=[str(p) for p in paths])
    return 0


def cmd_batch(args) -> int:
    from vxp.batch import run_batch

    s = run_batch(args.data_root, args.domain, args.out, args.jobs, args.det, args.domain_path,
                  args.executor, args.scheduler, _bar(args, "sequence"))
    lines = []
    for r in s["sequences"]:
        extra = r.get("error", ", ".join(f"{k} {v}" for k, v in r.get("events", {}).items()))
        lines.append(f"{r['sequence']:20s} {r['status']:8s} {r.get('seconds', 0):7.2f}s  {extra}")
    summary = Path(args.out) / "summary.json"
    lines.append(f"{s['done']} done, {s['skipped']} skipped, {s['failed']} failed in "
                 f"{s['seconds']:.2f}s; wrote {summary}")
    _done(args, "\n".join(lines), **s, wrote=[str(summary)])
    return 1 if s["failed"] else 0


def cmd_simulate(args) -> int:
    from vxp.simulation import SimConfig, simulate, write_scene

    cfg = SimConfig(domain=args.domain, seed=args.seed, frames=args.frames, objects=args.objects,
                    miss_rate=args.miss_rate, fp_rate=args.fp_rate, jitter=args.jitter, hard=args.hard)
    scene = simulate(cfg)
    out = write_scene(scene, cfg, args.out)
    n: dict[str, int] = {}
    for e in scene["events"]:
        n[e["type"]] = n.get(e["type"], 0) + 1
    people = len({r[1] for r in scene["gt"]})
    _done(args, f"wrote {out}: {len(scene['det'])} detections, {people} people; "
          + ", ".join(f"{k} {v}" for k, v in sorted(n.items())),
          wrote=[str(out)], detections=len(scene["det"]), people=people, events=dict(sorted(n.items())))
    return 0


def cmd_bench_events(args) -> int:
    from vxp.benchmarking import score_events, score_events_and_errors

    if args.errors:
        res, errors = score_events_and_errors(args.sim_dir, args.explanation, args.tolerance)
    else:
        res, errors = score_events(args.sim_dir, args.explanation, args.tolerance), None
    if args.json:
        print(json.dumps({**res, "occludes_errors": errors} if errors else res, indent=1))
        return 0
    print(f"{'type':16s} {'precision':>9s} {'recall':>7s} {'F1':>6s} {'pred':>5s} {'true':>5s}  "
          f"(frames within {args.tolerance})")
    for k, v in res.items():
        extra = f"  accuracy {v['accuracy']:.3f}" if "accuracy" in v else ""
        print(f"{k:16s} {v['precision']:9.3f} {v['recall']:7.3f} {v['f1']:6.3f} "
              f"{v.get('predicted', ''):>5} {v.get('true', ''):>5}{extra}")
    for side in ("missed", "false") if errors else ():
        print(f"occludes {side}: "
              + (", ".join(f"{k} {n}" for k, n in (errors or {})[side].items() if n) or "none"))
    for c in (errors or {}).get("cases", ()):
        who = c["person"] if not isinstance(c["person"], list) else "->".join(map(str, c["person"]))
        by = " or ".join(str(o) for o in c["occluders"])
        trk = f" (tracks {c['tracks'][0]}, {c['tracks'][1]} by {c['tracks'][2]})" if "tracks" in c else ""
        print(f"  {c['side']:6s} person {who} hidden by {by}, frames {c['frames'][0]}-{c['frames'][1]}"
              f"{trk}: {c['reason']}")
    return 0


def _add_seq(p: argparse.ArgumentParser, why: str) -> None:
    """The sequence folder, positional as in track, solve and query (``--seq`` too)."""
    p.add_argument("seq_dir", nargs="?", metavar="SEQ_DIR", help=f"sequence folder: {why}")
    p.add_argument("--seq", metavar="SEQ_DIR", help="the same as SEQ_DIR")


def _canvas(args):
    """Frame size, number of frames and fps from --video or the sequence folder."""
    if getattr(args, "seq_dir", None):
        if args.seq and Path(args.seq) != Path(args.seq_dir):
            raise VxpError(f"two sequence folders: {args.seq_dir} and --seq {args.seq}")
        args.seq = args.seq_dir
    if getattr(args, "video", None):
        from vxp.detection import video_info

        w, h, n, fps = video_info(args.video)
        return (w, h), n, fps
    if getattr(args, "seq", None):
        from vxp.observations import read_seqinfo

        ini = Path(args.seq) / "seqinfo.ini"
        if ini.is_file():
            i = read_seqinfo(ini)
            return (i.width, i.height), i.length, i.fps
    raise VxpError("give a sequence folder (with seqinfo.ini) or --video VIDEO")


def _load_json(path):
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise VxpError("file not found", path) from None
    except ValueError as e:
        raise VxpError(f"not JSON: {e}", path) from None


def cmd_render(args) -> int:
    from vxp.observations import read_detections
    from vxp.render import render

    size, n, fps = _canvas(args)
    tracks = read_detections(args.tracks)
    before = read_detections(args.before) if args.before else None
    expl = _load_json(args.explanation) if args.explanation else None
    bar = _bar(args, "frame")
    out = render(tracks, args.out, size, n, args.video, expl, fps, before,
                 progress=(lambda i, total: bar(i, total) if i % 10 == 0 or i == total else None)
                 if bar else None)
    _done(args, f"wrote {out}", wrote=[str(out)])
    return 0


def cmd_plot(args) -> int:
    from vxp.render import timeline

    out = timeline(_load_json(args.explanation), args.out)
    _done(args, f"wrote {out}", wrote=[str(out)])
    return 0


def cmd_report(args) -> int:
    from vxp.observations import read_detections, read_groundtruth, read_seqinfo
    from vxp.report import check_inputs, report

    size, n, fps = _canvas(args)
    tracks = read_detections(args.tracks)
    expl = _load_json(args.explanation)
    name = None
    if args.seq and (Path(args.seq) / "seqinfo.ini").is_file():
        name = read_seqinfo(Path(args.seq) / "seqinfo.ini").name
    check_inputs(expl, tracks, n, name, args.explanation)
    scores = None
    gt = Path(args.seq) / "gt" / "gt.txt" if args.seq else None
    if gt is not None and gt.is_file():
        from vxp.scoring import evaluate

        _, c = evaluate([("s", read_groundtruth(gt), tracks, n)])
        scores = {k: c[k] for k in ("HOTA", "MOTA", "MOTP", "IDF1", "IDSW", "FP", "FN")}
    out = report(expl, tracks, args.out, size, n, args.video, scores, fps)
    _done(args, f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB{', with scores' if scores else ''})",
          wrote=[str(out)], bytes=out.stat().st_size, scores=scores)
    return 0


def cmd_detect(args) -> int:
    from vxp.detection import detect_video, detectors_for

    names = args.detectors.split(",") if args.detectors else None
    detectors = (detectors_for(args.classes.split(","), args.upscale, names) if args.upscale
                 else detectors_for(args.classes.split(","), names=names))
    n = detect_video(args.video, detectors, args.out,
                     progress=_frame_progress(args), jobs=args.jobs)
    _done(args, f"wrote {n} detections to {args.out}", wrote=[args.out], detections=n)
    return 0


def _frame_progress(args):
    """Detection: frames done (redrawn every 10 frames)."""
    from vxp.detection import video_info

    bar = _bar(args, "frame")
    if bar is None:
        return None
    total = video_info(args.video)[2]
    return lambda i: bar(i, total) if i % 10 == 0 or i == total else None


def _help(p: argparse.ArgumentParser) -> int:
    p.print_help()
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="vxp", description="Explainable visual perception: tracking "
                                "by detection, then abduction of events and beliefs with ASP.")
    p.add_argument("--version", action="version", version=f"vxp {__version__}")
    p.add_argument("-q", "--quiet", action="store_true", help="only errors on stderr")
    p.add_argument("-v", "--verbose", action="store_true", help="more detail on stderr")
    p.add_argument("--json", action="store_true", help="print what the command did as JSON on stdout")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    t = sub.add_parser("track", help="track detections (Σ_trk) and write MOTChallenge results")
    t.add_argument("seq", metavar="SEQ_DIR", help="MOTChallenge sequence folder")
    t.add_argument("--out", required=True, metavar="RESULT.txt")
    t.add_argument("--det", default="det/det.txt", metavar="REL_PATH",
                   help="detections, relative to SEQ_DIR (default det/det.txt)")
    _add_domain_flags(t)
    _add_tracker_flags(t)
    t.set_defaults(func=cmd_track)

    s = sub.add_parser("solve", help="track, abduce the explanation (Σ_abd), write corrected tracks")
    s.add_argument("seq", metavar="SEQ_DIR", nargs="?",
                   help="MOTChallenge sequence folder (default: the domain's bundled example)")
    s.add_argument("--det", default="det/det.txt", metavar="REL_PATH")
    s.add_argument("--video", metavar="VIDEO", help="detect in a video first (detections cached "
                   "next to --out as RESULT.txt.det.txt)")
    s.add_argument("--jobs", type=_positive_int, default=1,
                   help="with --video: processes detecting in parallel (default 1)")
    s.add_argument("--tracks", metavar="TRACKS.txt",
                   help="explain and correct another tracker's output (MOTChallenge results: "
                   "frame,id,left,top,width,height,conf,...) instead of tracking the detections")
    s.add_argument("--out", metavar="RESULT.txt", help="corrected tracks (MOTChallenge format)")
    s.add_argument("--explanation", metavar="EXPL.json", help="the explanation as JSON")
    s.add_argument("--format", choices=("text", "json"), default="text",
                   help=argparse.SUPPRESS)  # before --json was every command's: kept working
    s.add_argument("--conflicts", type=_positive_int, metavar="N",
                   help="the solver's deterministic budget (clasp conflicts per solve); then "
                   "the best model so far, marked not proven optimal")
    s.add_argument("--time-limit", type=_positive_float, metavar="SECONDS",
                   help="wall-clock guard on each solve (results then depend on the machine: "
                   "the explanation says so)")
    s.add_argument("--max-models", type=int,
                   help="cap on enumerated optimal models (0: all) of a video solved in one "
                   "window; windows of a longer one each commit their first")
    s.add_argument("--const", action="append", default=[], metavar="NAME=INT",
                   help="override an encoding constant (repeatable)")
    s.add_argument("--window", type=int, metavar="FRAMES",
                   help="windowed abduction: window length (0: one global window)")
    s.add_argument("--overlap", type=int, metavar="FRAMES", help="overlap of consecutive windows")
    s.add_argument("--online", action="store_true",
                   help="explain the frames as they arrive; hypotheses become final after --delay")
    s.add_argument("--delay", type=int, metavar="FRAMES",
                   help="online: frames after which a decision is final (default: window overlap, "
                   "at least the tracker's max_lost + 1)")
    s.add_argument("--step", type=_positive_int, default=10, metavar="FRAMES", help="online: frames between solves")
    _add_domain_flags(s)
    _add_tracker_flags(s)
    s.set_defaults(func=cmd_solve)

    e = sub.add_parser("eval", help="score results with TrackEval (HOTA, CLEAR MOT, IDF1)")
    e.add_argument("data_root", metavar="DATA_ROOT", help="folder of sequence folders with gt/gt.txt")
    e.add_argument("results", metavar="RESULTS_DIR", help="folder of SEQ.txt result files")
    e.add_argument("seqs", metavar="SEQ", nargs="*", help="sequences (default: every SEQ.txt)")
    e.add_argument("--seqs", dest="only", nargs="*", metavar="SEQ", help="the same, as in bench mot")
    e.add_argument("--json", action="store_true", help="print JSON")
    e.add_argument("--det", default="det/det.txt", help=argparse.SUPPRESS)
    e.set_defaults(func=cmd_eval)

    q = sub.add_parser("query", help="ask an ASP question over the optimal explanations")
    q.add_argument("seq", metavar="SEQ_DIR", nargs="?", help="sequence (default: the domain's example)")
    q.add_argument("question", help="atom pattern, conjunction or rule, e.g. 'occludes(A,B,C,T1,T2)'")
    q.add_argument("--det", default="det/det.txt", metavar="REL_PATH")
    q.add_argument("--explanation", metavar="E.json",
                   help="answer over a saved explanation (vxp solve --explanation): the one solve "
                   "chose, windows and all, and its optimal alternatives; no solving")
    q.add_argument("--json", action="store_true")
    _add_domain_flags(q)
    _add_tracker_flags(q)
    q.set_defaults(func=cmd_query)

    n = sub.add_parser("new-domain", help="scaffold a domain: YAML, one encoding, one fixture test")
    n.add_argument("name")
    n.add_argument("--path", required=True, metavar="DIR", help="folder to create the domain in")
    n.set_defaults(func=cmd_new_domain)

    b = sub.add_parser("bench", help="benchmarks: mot (Table 2 without and with abduction)")
    bsub = b.add_subparsers(dest="bench", metavar="BENCH")
    bm = bsub.add_parser("mot", help="every sequence without and with abduction; report.md/json")
    bm.add_argument("data_root", metavar="DATA_ROOT")
    bm.add_argument("--det", default="det/det.txt", metavar="REL_PATH")
    bm.add_argument("--out", required=True, metavar="REPORT_DIR")
    bm.add_argument("--seqs", nargs="*", metavar="SEQ", help="only these sequences")
    _add_domain_flags(bm)
    bm.set_defaults(func=cmd_bench_mot)
    be = bsub.add_parser("events", help="precision/recall/F1 of an explanation against a scene's "
                                        "true events (a simulated scene's, or hand-checked: "
                                        "examples/pets09-movie)")
    be.add_argument("sim_dir", metavar="SIM_DIR")
    be.add_argument("explanation", metavar="EXPL.json")
    be.add_argument("--tolerance", type=int, default=5, help="frames (default 5)")
    be.add_argument("--json", action="store_true")
    be.add_argument("--errors", action="store_true",
                    help="also say what became of the missed and false occlusions, "
                         "counted by reason and listed one by one "
                         "(with --json: key occludes_errors)")
    be.set_defaults(func=cmd_bench_events)
    b.set_defaults(func=lambda a: _help(b))

    de = sub.add_parser("detect", help="detect people (HOG) and faces (Haar) in a video")
    de.add_argument("video", metavar="VIDEO")
    de.add_argument("--classes", default="person", help="person, face or person,face")
    de.add_argument("--detectors", metavar="NAME,...", help="built-in detectors instead of the "
                    "classes' defaults: hog_people, upper_body, frontal_face, profile_face")
    de.add_argument("--upscale", type=_positive_float,
                    help="enlarge frames for HOG (default: HOG's own, from people 55 px tall)")
    de.add_argument("--jobs", type=_positive_int, default=1, help="processes detecting in parallel (default 1)")
    de.add_argument("--out", required=True, metavar="det.txt")
    de.set_defaults(func=cmd_detect)

    re_ = sub.add_parser("render", help="draw tracks and explanation labels into a video or PNGs")
    _add_seq(re_, "no --video: a blank canvas of the sequence's size")
    re_.add_argument("--video", metavar="VIDEO", help="the frames to draw on")
    re_.add_argument("--tracks", required=True, metavar="RESULT.txt")
    re_.add_argument("--explanation", metavar="EXPL.json")
    re_.add_argument("--before", metavar="TRACKER.txt", help="side by side: the tracker's own tracks")
    re_.add_argument("--out", required=True, metavar="OUT.webm|OUT.mp4|OUT.avi|DIR",
                     help="the suffix names the format; no suffix: a folder of PNGs")
    re_.set_defaults(func=cmd_render)

    pl = sub.add_parser("plot", help="plots: timeline")
    plsub = pl.add_subparsers(dest="plot", metavar="PLOT")
    pt = plsub.add_parser("timeline", help="one row per object: tracks, gaps by cause, events")
    pt.add_argument("explanation", metavar="EXPL.json")
    pt.add_argument("--out", required=True, metavar="timeline.png")
    pt.set_defaults(func=cmd_plot)
    pl.set_defaults(func=lambda a: _help(pl))

    rp = sub.add_parser("report", help="one self-contained HTML page: scores, key frames, timeline, "
                        "each object's story")
    _add_seq(rp, "its ground truth, when it has one, scores the tracks (with or without --video)")
    rp.add_argument("--video", metavar="VIDEO", help="the frames (else a blank canvas of the sequence's size)")
    rp.add_argument("--tracks", required=True, metavar="RESULT.txt")
    rp.add_argument("--explanation", required=True, metavar="EXPL.json")
    rp.add_argument("--out", required=True, metavar="report.html")
    rp.set_defaults(func=cmd_report)

    si = sub.add_parser("simulate", help="a simulated scene with ground-truth events")
    si.add_argument("--domain", choices=("pedestrians", "movies", "faces"), default="pedestrians")
    si.add_argument("--seed", type=int, default=0)
    si.add_argument("--frames", type=_positive_int, default=600)
    si.add_argument("--objects", type=_positive_int, default=20)
    si.add_argument("--miss-rate", type=_finite_float, default=0.10)
    si.add_argument("--hard", action="store_true", help="a harder world: misses in runs, persistent "
                    "and duplicate false detections, perspective, stops and turns, a panning camera, "
                    "faces seen without their person")
    si.add_argument("--fp-rate", type=_finite_float, default=0.05)
    si.add_argument("--jitter", type=_finite_float, default=0.03)
    si.add_argument("--out", required=True, metavar="SEQ_DIR")
    si.set_defaults(func=cmd_simulate)

    ba = sub.add_parser("batch", help="explain every sequence under DATA_ROOT, in parallel, resumably")
    ba.add_argument("data_root", metavar="DATA_ROOT")
    ba.add_argument("--out", required=True, metavar="OUT_DIR")
    ba.add_argument("--det", default="det/det.txt", metavar="REL_PATH")
    ba.add_argument("--jobs", type=_positive_int, default=1, help="parallel processes (default 1)")
    ba.add_argument("--executor", choices=("process", "dask"), default="process")
    ba.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address (with --executor dask)")
    _add_domain_flags(ba)
    ba.set_defaults(func=cmd_batch)

    d = sub.add_parser("domains", help="list the domains found, with description and origin")
    d.add_argument("--domain-path", action="append", default=[], metavar="DIR")
    d.add_argument("--show", metavar="NAME", help="one domain's modules, the constants it solves "
                   "with (its own and its encodings' defaults) and its settings")
    d.set_defaults(func=cmd_domains)
    _global_flags_everywhere(p)
    return p


def _global_flags_everywhere(p: argparse.ArgumentParser) -> None:
    """-q, -v and --json after the command too (``vxp solve -q --json``), as before it."""
    todo = [p]
    while todo:
        for action in todo.pop()._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sp in action.choices.values():
                    sp.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                                    help="only errors on stderr")
                    sp.add_argument("-v", "--verbose", action="store_true",
                                    default=argparse.SUPPRESS, help="more detail on stderr")
                    if "--json" not in sp._option_string_actions:
                        sp.add_argument("--json", action="store_true", default=argparse.SUPPRESS,
                                        help="print what the command did as JSON on stdout")
                    todo.append(sp)


def _done(args, text: str, **data) -> None:
    """What a command did: ``text`` for people, or ``data`` as JSON under --json."""
    if getattr(args, "json", False):
        print(json.dumps(data, indent=1, default=str))
    elif text:
        print(text)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    clingo_args: list[str] = []
    if "--" in argv:  # everything after -- goes to clingo
        i = argv.index("--")
        argv, clingo_args = argv[:i], argv[i + 1:]
    parser = build_parser()
    args = parser.parse_args(argv)
    args.clingo_args = clingo_args
    if getattr(args, "format", None) == "json":
        args.json = True
    if clingo_args and args.command != "solve":
        print(f"vxp: error: options after -- go to clingo, which 'vxp {args.command}' does not "
              f"run with them: {' '.join(clingo_args)}", file=sys.stderr)
        return 2
    logging.basicConfig(format="vxp: %(levelname)s: %(message)s", stream=sys.stderr, force=True,
                        level=logging.ERROR if args.quiet else
                        logging.DEBUG if args.verbose else logging.WARNING)
    for noisy in ("matplotlib", "PIL"):
        logging.getLogger(noisy).setLevel(logging.WARNING)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return args.func(args)
    except VxpError as e:
        print(f"vxp: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vxp: interrupted", file=sys.stderr)
        return 130
    except MemoryError:
        print("vxp: error: out of memory (see solver.memory_mb for grounding's budget)",
              file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (vxp query ... | head): not an error
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0
    except OSError as e:  # a write or read the stages did not name themselves
        where = f"{e.filename}: " if getattr(e, "filename", None) else ""
        print(f"vxp: error: {where}{e.strerror or e}", file=sys.stderr)
        return 2
