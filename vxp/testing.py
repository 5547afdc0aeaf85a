"""Helpers for unit-testing encodings with fixture facts (vxp's own tests use them too).

    from vxp.testing import Fixture
    fx = Fixture.domain("pedestrians")            # the domain's modules and constants
    models = fx.optimal('''track(1). ...''')       # every optimal model, as sets of atoms
    fx.assert_optimal(facts, contains=["exits(right,1,40)"], excludes=["noise(1)"])

Failure messages print the optimal model(s), so a failing test shows what the encodings did.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from vxp.abduction import SolverConfig, solve
from vxp.domains import ENCODINGS, Domain, get_domain, load_domain


def _module(name: str | Path) -> Path:
    return Path(name) if str(name).endswith(".lp") else ENCODINGS / f"{name}.lp"


@dataclass
class Fixture:
    """A set of encoding modules and constants to solve fixture facts against."""

    modules: list[Path]
    constants: dict[str, int] = field(default_factory=dict)

    @classmethod
    def domain(cls, name_or_folder: str | Path, tuned: bool = True, **constants: int) -> "Fixture":
        """A domain's modules with its constants, or (``tuned=False``) with the encodings' own
        ``#const`` defaults: behaviour tests that should not move when a domain is re-tuned."""
        p = Path(name_or_folder)
        d: Domain = load_domain(p) if (p / "domain.yaml").is_file() else get_domain(str(name_or_folder))
        return cls(list(d.modules), {**(d.constants if tuned else {}), **constants})

    @classmethod
    def of(cls, *names: str, **constants: int) -> "Fixture":
        """Built-in modules by name (``"space/rcc8"``) or paths to ``.lp`` files."""
        return cls([_module(n) for n in names], constants)

    def with_modules(self, *names: str | Path) -> "Fixture":
        """These modules too: built-in names (``"beliefs/seen_in_gap"``) or ``.lp`` paths."""
        return Fixture(self.modules + [_module(n) for n in names], dict(self.constants))

    def without(self, *names: str | Path) -> "Fixture":
        """These modules left out (to test an alternative to one of the domain's)."""
        drop = {_module(n).resolve() for n in names}
        return Fixture([m for m in self.modules if Path(m).resolve() not in drop], dict(self.constants))

    def optimal(self, facts: str, max_models: int = 0) -> list[frozenset[str]]:
        """All optimal models (shown atoms) of the modules plus ``facts``."""
        res = solve(self.modules, facts, self.constants, SolverConfig(max_models=max_models,
                                                                       time_limit=60))
        if not res.satisfiable:
            return []
        return [frozenset(m.atoms) for m in res.models]

    def assert_optimal(self, facts: str, contains=(), excludes=(), every: bool = True,
                       count: int | None = None) -> list[frozenset[str]]:
        """Assert on the optimal models: each (or, with ``every=False``, some) model holds
        every atom of ``contains`` and none of ``excludes``."""
        models = self.optimal(facts)
        shown = "\n".join("  model %d: %s" % (i + 1, " ".join(sorted(m))) for i, m in
                          enumerate(models)) or "  (unsatisfiable)"
        if count is not None and len(models) != count:
            raise AssertionError(f"expected {count} optimal models, got {len(models)}:\n{shown}")
        if not models:
            raise AssertionError("no optimal model: the program is unsatisfiable")

        def ok(m):
            return all(a in m for a in contains) and not any(a in m for a in excludes)

        good = [ok(m) for m in models]
        if (every and not all(good)) or (not every and not any(good)):
            raise AssertionError(f"expected {'every' if every else 'some'} optimal model to contain "
                                 f"{sorted(contains)} and none of {sorted(excludes)}:\n{shown}")
        return models


def track_facts(tid: int, start: int, end: int, box_start, box_end, n: int | None = None,
                conf: int = 700, cls: str = "person", v_start=None, v_end=None) -> str:
    """Facts for one fixture track: boxes are (x1, y1, x2, y2) at its first and last frame."""
    n = end - start + 1 if n is None else n
    out = [f"track({tid}).", f"track_class({tid},{cls}).", f"track_start({tid},{start}).",
           f"track_end({tid},{end}).", f"track_len({tid},{n}).", f"track_conf({tid},{conf}).",
           "box(%d,%d,%d,%d,%d,%d)." % (tid, start, *box_start),
           "box(%d,%d,%d,%d,%d,%d)." % (tid, end, *box_end),
           f"height({tid},start,{box_start[3] - box_start[1]}).",
           f"height({tid},end,{box_end[3] - box_end[1]})."]
    for side, v in (("start", v_start), ("end", v_end)):
        if v is not None:
            out.append(f"velocity({tid},{side},{v[0]},{v[1]}).")
    return " ".join(out) + "\n"
