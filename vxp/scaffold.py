"""``vxp new-domain``: a new domain folder that runs and passes its test at once."""

from __future__ import annotations

import re
from pathlib import Path

from vxp.domains import BUILTIN_DOMAINS, EXAMPLES
from vxp.errors import VxpError

EVENT = '''% {name}: a domain-local event, registered through the hypothesis interface
% (encodings/README.md). Replace it with your own.

#const cost_stops = 5.

%*! stops(Trk,T)
The object of Trk stands still when its detections end at frame T (its end velocity is below
stop_speed % of its height per second): a standing person the detector stops seeing.
*%
#const stop_speed = 10.
candidate(stops(Trk,T)) :- needs(Trk,end), track_end(Trk,T), velocity(Trk,end,VX,VY),
    height(Trk,end,H), 100*(|VX|+|VY|) < stop_speed*H.
explains(stops(Trk,T),end,Trk) :- candidate(stops(Trk,T)).
kind(stops(Trk,T),stops) :- candidate(stops(Trk,T)).
weight(stops,cost_stops).
stops(Trk,T) :- happens(stops(Trk,T)).
#show stops/2.
'''

TEST = '''"""Fixture test of the {name} domain: run with python -m pytest {folder}."""

from pathlib import Path

from vxp.testing import Fixture, track_facts

DOMAIN = Path(__file__).resolve().parents[1]
SCENE = "frame_size(640,480). video(1,100). frame_rate(25).\\n"


def test_a_track_that_ends_standing_still_stops():
    fx = Fixture.domain(DOMAIN)
    facts = SCENE + track_facts(1, 1, 40, (300, 200, 340, 300), (300, 200, 340, 300), v_end=(0, 0))
    fx.assert_optimal(facts, contains=["stops(1,40)"], excludes=["vanishes(1,40)", "noise(1)"])
'''


def new_domain(name: str, path: str | Path) -> Path:
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise VxpError(f"domain name {name!r}: use lower-case letters, digits and _")
    folder = Path(path) / name
    if folder.exists():
        raise VxpError("already exists; choose another name or folder", folder)
    base = (BUILTIN_DOMAINS / "pedestrians" / "domain.yaml").read_text(encoding="utf-8")
    lines = []
    for line in base.splitlines():
        if line.startswith("description:"):
            line = f"description: {name} - a new vxp domain (edit this line)"
        if line.startswith("example:"):  # the bundled scene, until the domain has its own
            line = f"example: {(EXAMPLES / 'TUD-Campus').resolve()}"
        lines.append(line)
        if line.strip() == "- beliefs/noise":
            lines.append(f"  - {name}_event.lp")
    folder.mkdir(parents=True)
    (folder / "tests").mkdir()
    (folder / "domain.yaml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / f"{name}_event.lp").write_text(EVENT.format(name=name), encoding="utf-8")
    (folder / "tests" / f"test_{name}.py").write_text(TEST.format(name=name, folder=folder),
                                                      encoding="utf-8")
    return folder
