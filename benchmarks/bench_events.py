"""Explanation accuracy on simulated scenes (issue 5): `vxp solve` then `vxp bench events`,
sweeping noise levels (miss and false-positive rates) and scene sizes (10..160 objects); on
the default scenes also with options, and with the tracker's association replaced by the
truth's (vxp.benchmarking.truth_tracks), which tells the encodings' errors from Σ_trk's.

    python benchmarks/bench_events.py   # writes benchmarks/results/events.json, events.md, events.png
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from common import RESULTS, domain_variant
from vxp.api import solve_sequence, track_only, tracker_config, with_tracks
from vxp.benchmarking import FALSE, MISSED, scene_truth, score_events_and_errors, truth_tracks
from vxp.observations import read_sequence
from vxp.scoring import evaluate
from vxp.simulation import SimConfig, simulate, write_scene

TYPES = ("enters", "exits", "occludes", "missing_det", "noise", "passing_behind", "moving_together",
         "belongs_to")


def one(tmp: Path, cfg: SimConfig, tracker: dict | None = None, label: str = "",
        modules: tuple[str, ...] = (), facts: dict | None = None, without: tuple[str, ...] = (),
        truth_association: bool = False) -> dict:
    p = tmp / f"{cfg.domain}-{cfg.objects}-{cfg.miss_rate}-{cfg.fp_rate}-{cfg.seed}"
    if not p.exists():
        write_scene(simulate(cfg), cfg, p)
    seq = read_sequence(p)
    domain = domain_variant(cfg.domain, modules, without, facts)
    given = None
    if truth_association:  # Σ_trk replaced by the oracle: its tracks explained as given
        seq, given = with_tracks(seq, domain, truth_tracks(seq.dets, scene_truth(p)))
    run = solve_sequence(seq, domain, tracker_overrides=tracker, tracklets=given)
    e = p / "expl.json"
    e.write_text(run.explanation.to_json())
    _, c = evaluate([("s", seq.gt, run.corrected, seq.info.length)]) if cfg.domain != "faces" else (None, None)
    # the domain's tracker alone (vxp track), on the scenes of the noise and size sweeps
    alone = None
    if cfg.domain == "pedestrians" and not label:
        _, alone = evaluate([("s", seq.gt, track_only(seq, tracker_config(domain)), seq.info.length)])
    ev, errors = score_events_and_errors(p, e)
    row = {"domain": cfg.domain + label, "objects": cfg.objects, "miss_rate": cfg.miss_rate, "fp_rate": cfg.fp_rate,
           "MOTA": c["MOTA"] if c else None, "IDF1": c["IDF1"] if c else None,
           "events": ev, "seconds": run.timing["total"],
           "track_MOTA": alone["MOTA"] if alone else None, "track_IDF1": alone["IDF1"] if alone else None}
    if "occludes" in ev:
        row["occludes_errors"] = errors
    return row


def main() -> None:
    tmp = Path(tempfile.mkdtemp())
    rows = []
    for miss, fp in ((0.05, 0.02), (0.10, 0.05), (0.20, 0.10)):
        rows.append(one(tmp, SimConfig(seed=11, frames=600, objects=20, miss_rate=miss, fp_rate=fp)))
        print(rows[-1]["MOTA"], {k: round(v["f1"], 2) for k, v in rows[-1]["events"].items()}, file=sys.stderr)
    for k in (10, 40, 80, 160):
        rows.append(one(tmp, SimConfig(seed=12, frames=600, objects=k)))
        print(k, rows[-1]["MOTA"], file=sys.stderr)
    rows.append(one(tmp, SimConfig(domain="movies", seed=13, frames=600, objects=10)))
    rows.append(one(tmp, SimConfig(domain="faces", seed=14, frames=300, objects=8)))
    # the scenes the movies settings (refill_gaps, together_min_seconds) were chosen on, and
    # the faces scenes benchmarks/tune_faces.py held out (it searched seeds 101-104)
    for seed in (101, 102, 103, 104):
        rows.append(one(tmp, SimConfig(domain="movies", seed=seed, frames=600, objects=10),
                        label=f" (seed {seed}, chosen on)"))
    for seed in (105, 106, 107):
        rows.append(one(tmp, SimConfig(domain="faces", seed=seed, frames=300, objects=8),
                        label=f" (seed {seed}, held out)"))
    # what the leftovers and the confidence threshold do: the default scene of seeds 11, 21,
    # 31 with the domain as it is (leftover detections tracked and explained: noise, or a
    # hidden object's sightings), without the leftovers, and with every detection given to
    # the confident tracking (abduction min_conf 0)
    for seed in (11, 21, 31):
        sim = SimConfig(seed=seed, frames=600, objects=20)
        rows.append(one(tmp, sim, None, f" (seed {seed}, as the domain)"))
        rows.append(one(tmp, sim, {"leftovers": False}, f" (seed {seed}, no leftovers)"))
        rows.append(one(tmp, sim, {"min_conf": 0.0, "leftovers": False},
                        f" (seed {seed}, abduction min_conf 0)"))
        # the explanations apart from the tracker's association errors: abduction over
        # tracklets that give every detection to the object it shows (an upper bound of what
        # the encodings make of these detections)
        rows.append(one(tmp, sim, None, f" (seed {seed}, association from the truth)",
                        truth_association=True))
        # occluders the tracker swapped with the hidden person (the truth's association never
        # swaps, so only the tracker's)
        rows.append(one(tmp, sim, None, f" (seed {seed}, without events/occludes_crossed)",
                        without=("events/occludes_crossed",)))
        # occlusions by two people in turn, with the tracker's association and with the truth's
        for truth in (False, True):
            rows.append(one(tmp, sim, None, f" (seed {seed}, {'association from the truth, ' if truth else ''}"
                            "without events/occludes_in_turn)", without=("events/occludes_in_turn",),
                            truth_association=truth))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "events.json").write_text(json.dumps(rows, indent=1))
    head = "| domain | objects | miss | FP | MOTA | IDF1 | " + " | ".join(TYPES) + " | vxp track MOTA / IDF1 |"
    lines = [head, "|" + "---|" * (7 + len(TYPES))]
    for r in rows:
        f1 = [f"{r['events'][t]['f1']:.2f}" if t in r["events"] else "" for t in TYPES]
        if "belongs_to" in r["events"]:
            f1[-1] = f"acc {r['events']['belongs_to']['accuracy']:.2f}"
        m = f"{r['MOTA']:.1f}" if r["MOTA"] is not None else ""
        i = f"{r['IDF1']:.1f}" if r["IDF1"] is not None else ""
        alone = f"{r['track_MOTA']:.1f} / {r['track_IDF1']:.1f}" if r.get("track_MOTA") is not None else ""
        lines.append(f"| {r['domain']} | {r['objects']} | {r['miss_rate']} | {r['fp_rate']} | {m} | {i} | "
                     + " | ".join(f1) + f" | {alone} |")
    # what became of the missed and false occlusions, on the rows of the default seeds
    err = [r for r in rows if r["domain"].endswith(("as the domain)", "association from the truth)"))]
    elines = ["| scene | " + " | ".join(f"missed: {k}" for k in MISSED) + " | "
              + " | ".join(f"false: {k}" for k in FALSE) + " |", "|" + "---|" * (1 + len(MISSED) + len(FALSE))]
    for r in err:
        e_ = r.get("occludes_errors", {"missed": {}, "false": {}})
        elines.append(f"| {r['domain']} | " + " | ".join(str(e_["missed"].get(k, 0)) for k in MISSED) + " | "
                      + " | ".join(str(e_["false"].get(k, 0)) for k in FALSE) + " |")
    (RESULTS / "events.md").write_text("F1 per event type (frames within 5), vxp solve on simulated scenes\n\n"
                                       + "\n".join(lines) + "\n\n"
                                       "Occlusions missed and false (`vxp.benchmarking.occlusion_errors`: each "
                                       "counted under the first reason that applies)\n\n" + "\n".join(elines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        size = [r for r in rows if r["domain"] == "pedestrians" and r["miss_rate"] == 0.10 and r["fp_rate"] == 0.05]
        size.sort(key=lambda r: r["objects"])
        fig, ax = plt.subplots(figsize=(7, 3.6))
        for t in ("enters", "exits", "occludes", "missing_det", "noise"):
            ax.plot([r["objects"] for r in size], [r["events"].get(t, {}).get("f1", 0) for r in size], "o-", label=t)
        ax.plot([r["objects"] for r in size], [r["MOTA"] / 100 for r in size], "k--", label="MOTA/100")
        ax.set_xscale("log")
        ax.set_xlabel("objects (600 frames)")
        ax.set_ylabel("F1")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(RESULTS / "events.png", dpi=110)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
