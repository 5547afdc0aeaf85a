"""The encodings' convention: every predicate a module defines is documented where it is
defined, in a `%*! pred(...) ... *%` block (the interface predicates of core/hypotheses.lp,
which modules add rules to, are documented there once)."""

import re

from vxp.domains import ENCODINGS

# predicates every module adds rules for; documented in core/ (and encodings/README.md)
INTERFACE = {"candidate", "explains", "links", "kind", "cost", "gap", "weight", "tie_break",
             "rcc_query", "orient_query", "border_query", "region", "happens", "needs"}


def test_every_defined_predicate_has_a_doc_block():
    files = sorted(ENCODINGS.rglob("*.lp"))
    assert files
    text = {f: f.read_text(encoding="utf-8") for f in files}
    documented = {m for t in text.values() for m in re.findall(r"%\*!\s*([a-z_][a-z0-9_]*)", t)}
    missing = []
    for f, t in text.items():
        # rule heads at the start of a line: name(...) :- or name(...). or { name(...) }
        body = re.sub(r"%\*!.*?\*%", "", t, flags=re.S)
        body = re.sub(r"%[^\n]*", "", body)
        for name in re.findall(r"(?m)^\{?\s*([a-z_][a-z0-9_]*)\s*[(.]", body):
            if name not in documented and name not in INTERFACE:
                missing.append(f"{f.relative_to(ENCODINGS)}: {name}")
    assert not missing, "undocumented predicates:\n" + "\n".join(sorted(set(missing)))
