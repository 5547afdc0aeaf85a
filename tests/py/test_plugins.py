"""A user's own event is one .lp file: the narrative, the rendered frames, the timeline, the
report and the events benchmark all show it, told as its module says (vxp.vocabulary)."""

import json
import shutil

from helpers import ROOT, vxp

LINGERS = """\
%*! lingers(Trk,T1,T2)
The object of Trk is seen from frame T1 to T2, for at least a second.
@kind event
@say {who:Trk} lingers from frame {T1} to {T2}
@label lingers
*%
lingers(Trk,T1,T2) :- track(Trk), not noise(Trk), not track_unsure(Trk),
    track_start(Trk,T1), track_end(Trk,T2), frame_rate(F), T2 - T1 >= F.
#defined noise/1.
#defined track_unsure/1.
#show lingers/3.
"""


def test_a_new_event_in_a_domain_of_ones_own_shows_in_every_output(tmp_path):
    from vxp.render import labels

    dom = tmp_path / "doms" / "mine"
    shutil.copytree(ROOT / "domains" / "pedestrians", dom)
    (dom / "lingers.lp").write_text(LINGERS)
    y = (dom / "domain.yaml").read_text().replace("../../examples", str(ROOT / "examples"))
    (dom / "domain.yaml").write_text(y.replace("modules:\n", "modules:\n  - lingers.lp\n", 1))
    seq = ROOT / "examples" / "TUD-Campus"
    flags = ["--domain", "mine", "--domain-path", tmp_path / "doms"]
    r = vxp("solve", seq, *flags, "--out", tmp_path / "r.txt", "--explanation", tmp_path / "e.json")
    assert r.returncode == 0, r.stderr
    # the narrative
    assert " lingers from frame " in r.stdout and "lingers: " not in r.stdout, r.stdout
    e = json.loads((tmp_path / "e.json").read_text())
    lingering = [x for x in e["events"] if x["type"] == "lingers"]
    assert lingering and set(lingering[0]) == {"type", "trk", "t1", "t2"}
    # the labels drawn on the frames
    assert any(text == "lingers" for lab in labels(e, 25).values() for _, text in lab)
    # the timeline's legend
    r = vxp("plot", "timeline", tmp_path / "e.json", "--out", tmp_path / "t.svg")
    assert r.returncode == 0 and ">lingers<" in (tmp_path / "t.svg").read_text(), r.stderr
    # the report
    r = vxp("report", "--seq", seq, "--tracks", tmp_path / "r.txt", "--explanation",
            tmp_path / "e.json", "--out", tmp_path / "report.html")
    assert r.returncode == 0 and " lingers from frame " in (tmp_path / "report.html").read_text()
    # the events benchmark, on a simulated scene: counted, though the truth has none
    assert vxp("simulate", "--seed", "3", "--frames", "120", "--objects", "6",
               "--out", tmp_path / "sim").returncode == 0
    assert vxp("solve", tmp_path / "sim", *flags, "--explanation", tmp_path / "s.json").returncode == 0
    r = vxp("bench", "events", tmp_path / "sim", tmp_path / "s.json", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["lingers"]["predicted"] > 0, r.stdout
