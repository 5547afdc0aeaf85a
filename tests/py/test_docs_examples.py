"""Every `vxp query` example in the README answers something on the bundled scene."""

import re

from helpers import ROOT, vxp


def test_the_readmes_query_examples_answer_on_the_bundled_scene():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    asked = re.findall(r"^vxp query '(.+?)'", text, re.M)
    assert len(asked) >= 3
    for q in asked:
        r = vxp("query", q)
        assert r.returncode == 0, r.stderr
        out = r.stdout.strip()
        assert out and out != "no" and out != "no answers", (q, out)
