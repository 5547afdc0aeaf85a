"""Explaining another tracker's output (`vxp solve --tracks`) on MOT15: the tracks of vxp's
own online tracker (`vxp track`, the domain's tracker settings) stand in for another
tracker's, and abduction explains and corrects them instead of tracking the detections
itself. Scored against tracking alone and against the domain's pipeline (which tracks the
detections with its abduction tracker: low threshold, leftovers kept for the encodings).

    python benchmarks/bench_given_tracks.py   # writes benchmarks/results/given_tracks.json
"""

from __future__ import annotations

import json

from common import MOT15, RESULTS, SEQS, need
from vxp.api import solve_sequence, track_only, tracker_config, with_tracks
from vxp.domains import get_domain
from vxp.observations import read_sequence
from vxp.scoring import combine, evaluate_raw

METRICS = ("MOTA", "IDF1", "IDSW", "FP", "FN")


def main() -> None:
    need(MOT15)
    domain = get_domain("pedestrians")
    raws: dict[str, dict] = {"tracking alone": {}, "abduction over those tracks": {},
                             "the domain's pipeline": {}}
    for s in SEQS:
        q = read_sequence(MOT15 / s)
        tracks = track_only(q, tracker_config(domain))
        given, tracklets = with_tracks(q, domain, tracks)
        over = solve_sequence(given, domain, tracklets=tracklets)
        own = solve_sequence(q, domain)
        for name, boxes in (("tracking alone", tracks), ("abduction over those tracks", over.corrected),
                            ("the domain's pipeline", own.corrected)):
            raws[name][s] = evaluate_raw(s, q.gt, boxes, q.info.length)
    out = {name: {"combined": {m: combine(r).values[m] for m in METRICS},
                  "per_sequence": {s: {m: combine({s: v}).values[m] for m in METRICS}
                                   for s, v in r.items()}}
           for name, r in raws.items()}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "given_tracks.json").write_text(json.dumps(out, indent=1))
    for name, v in out.items():
        c = v["combined"]
        print(f"{name}: MOTA {c['MOTA']:.1f} IDF1 {c['IDF1']:.1f} IDSW {c['IDSW']} FP {c['FP']} FN {c['FN']}")


if __name__ == "__main__":
    main()
