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

from vxp import schema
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
        """All optimal models (shown atoms) of the modules plus ``facts``, completed with the
        cost facts a fixture leaves out (:func:`complete`)."""
        res = solve(self.modules, complete(facts), self.constants,
                    SolverConfig(max_models=max_models))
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
    """Facts for one fixture track: boxes are (x1, y1, x2, y2) at its first and last frame.
    Written through the schema's classes, as vxp.facts writes a sequence's (names, arities
    and integer fields checked)."""
    w = schema.writer
    n = end - start + 1 if n is None else n
    out = [w(schema.Track)(tid), w(schema.TrackClass)(tid, cls), w(schema.TrackStart)(tid, start),
           w(schema.TrackEnd)(tid, end), w(schema.TrackLen)(tid, n), w(schema.TrackConf)(tid, conf),
           w(schema.Box)(tid, start, *box_start), w(schema.Box)(tid, end, *box_end),
           w(schema.Height)(tid, "start", box_start[3] - box_start[1]),
           w(schema.Height)(tid, "end", box_end[3] - box_end[1])]
    for side, v in (("start", v_start), ("end", v_end)):
        if v is not None:
            out.append(w(schema.Velocity)(tid, side, v[0], v[1]))
    return " ".join(out) + "\n"


def _atoms(facts: str) -> dict[str, list[list]]:
    """Each predicate name's argument lists (numbers as ints, the rest as text)."""
    import clingo

    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    atoms: dict[str, list[list]] = {}
    for a in ctl.symbolic_atoms:
        s = a.symbol
        if s.type == clingo.SymbolType.Function and s.name:
            atoms.setdefault(s.name, []).append([x.number if x.type == clingo.SymbolType.Number
                                                 else str(x) for x in s.arguments])
    return atoms


def _two_box_tracks(atoms: dict, one: dict) -> dict:
    """Each track with a start and an end box as a tracklet of those two boxes."""
    import numpy as np

    from vxp.observations import CLASS_IDS
    from vxp.tracking import Tracklet

    boxes = {(r[0], r[1]): r[2:] for r in atoms.get("box", [])}
    made = {}
    for (t,) in atoms.get("track", []):
        if t not in one["track_start"] or t not in one["track_end"]:
            continue
        a, z = one["track_start"][t][0], one["track_end"][t][0]
        b0, b1 = boxes.get((t, a)), boxes.get((t, z))
        if b0 is None or b1 is None:
            continue
        ltwh = np.array([[b[0], b[1], b[2] - b[0], b[3] - b[1]] for b in (b0, b1)], float)
        cls = CLASS_IDS.get(one["track_class"].get(t, ["person"])[0], 1)
        made[t] = Tracklet(t, np.array([a, z]), ltwh, np.ones(2), np.array([True, True]),
                           np.array([0, 1]), cls)
    return made


def _sighting_fits(out: list[str], atoms: dict, one: dict, made: dict, model) -> None:
    import numpy as np

    from vxp.evidence import sighting_fit
    from vxp.geometry import interpolate_boxes
    from vxp.tracking import Tracklet

    fits = {(r[0], r[1], r[2]) for r in atoms.get("sighting_fit", [])}
    for a, b, u in atoms.get("gap_detection", []):
        if (a, b, u) in fits or not {a, b, u} <= set(made):
            continue
        ta, tb, tu = made[a], made[b], made[u]
        t1, t2 = ta.end, (tb.start if a != b else next(r[2] for r in atoms.get("inner_gap", [])
                                                       if r[0] == a))
        path = interpolate_boxes(ta.boxes[-1] if a != b else ta.boxes[0], tb.boxes[0], t2 - t1 - 1)
        p = one["track_conf"].get(u, [700])[0] / 1000
        n = int(tu.frames[-1] - tu.frames[0] + 1)
        full = Tracklet(u, np.arange(tu.start, tu.start + n), np.repeat(tu.boxes[:1], n, 0),
                        np.ones(n), np.ones(n, bool), np.arange(n), tu.cls)
        fit = sighting_fit(full, path, t1, min(tu.start - t1, t2 - tu.start), np.full(n, p), model)
        out.append(schema.writer(schema.SightingFit)(a, b, u, fit))


def complete(facts: str, model=None) -> str:
    """``facts`` with the cost facts that vxp's Python side would give and a fixture leaves
    out, derived as ``vxp.facts`` derives them but with the default estimates of
    :class:`vxp.evidence.SequenceModel` (no sequence to estimate from): ``border_band/2``,
    ``gap_rate/4``, and for each track without them ``evidence/2`` (from ``track_conf`` and
    ``track_len``), ``start_prior/3``, ``end_prior/3``, ``link_motion/3`` for each
    ``link_candidate`` and ``sighting_fit/4`` for each ``gap_detection`` without one. A
    fixture that states any of these keeps its own."""
    import numpy as np

    from vxp.evidence import Rates, SequenceModel, gap_rates, link_motion, nats, prior_costs, track_evidence
    from vxp.tracking import Tracklet

    w = schema.writer
    atoms = _atoms(facts)
    have = set(atoms)
    size = atoms.get("frame_size", [[640, 480]])[0]
    fps = atoms.get("frame_rate", [[25]])[0][0]
    model = model or SequenceModel(int(size[0]), int(size[1]))
    out = [facts]
    if "border_band" not in have:
        out.append(w(schema.BorderBand)(*model.band()))
    classes = {c for _, c in atoms.get("track_class", [])} or {"person"}
    if "gap_rate" not in have:
        for c in sorted(classes):
            for cause, (on, per) in gap_rates(Rates()).items():
                out.append(w(schema.GapRate)(c, cause, on, per))
    one = {name: {r[0]: r[1:] for r in atoms.get(name, [])} for name in
           ("track_start", "track_end", "track_len", "track_conf", "track_class", "evidence")}
    vel = {(r[0], r[1]): np.array(r[2:], float) / fps for r in atoms.get("velocity", [])}
    priors = {(r[0], side) for side in ("start", "end") for r in atoms.get(f"{side}_prior", [])}
    made = _two_box_tracks(atoms, one)
    for t, tr in made.items():
        if t not in one["evidence"]:
            n = one["track_len"].get(t, [tr.end - tr.start + 1])[0]
            p = one["track_conf"].get(t, [700])[0] / 1000
            full = Tracklet(t, np.arange(n), np.repeat(tr.boxes[:1], n, 0), np.ones(n),
                            np.ones(n, bool), np.arange(n), tr.cls)
            out.append(w(schema.Evidence)(t, nats(track_evidence(full, np.full(n, p), model))))
        for side, pred in (("start", schema.StartPrior), ("end", schema.EndPrior)):
            if (t, side) not in priors:
                for cause, c in prior_costs(tr, side, model, vel.get((t, side))).items():
                    out.append(w(pred)(t, cause, c))
    given = {(r[0], r[1]) for r in atoms.get("link_motion", [])}
    tracked = {(r[0], r[1]) for r in atoms.get("tracker_link", [])}
    for i, j in atoms.get("link_candidate", []):
        if (i, j) not in given and i in made and j in made:
            c = link_motion(made[i], made[j], vel.get((i, "end")), model,
                            tracker_link=(i, j) in tracked, vb=vel.get((j, "start")))
            out.append(w(schema.LinkMotion)(i, j, c))
    _sighting_fits(out, atoms, one, made, model)
    return "\n".join(out) + "\n"
