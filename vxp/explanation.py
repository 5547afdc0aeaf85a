"""Stage 5: the explanation, read back from the chosen optimal model.

Shown atoms keep clingo's spelling (``"occludes(4,9,2,118,131)"``); atoms with a schema class
in :mod:`vxp.schema` are also given as structured records. :meth:`Explanation.narrative`
tells it in time order for people.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

import clingo

from vxp import schema, vocabulary
from vxp.vocabulary import Word

BELIEF_TYPES = ("same_object", "continues", "identity_switch", "seen_in_gap",
                "noise", "belongs_to", "missing_person")


def _value(sym: clingo.Symbol):
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    return str(sym)


def record(sym: clingo.Symbol, vocab: dict[str, Word] | None = None) -> dict:
    """A shown atom as a record: ``{"type": name, field: value, ...}``: fields named by its
    schema class, else by the signature its module documents, else arg1, arg2..."""
    cls = schema.OUTPUTS.get((sym.name, len(sym.arguments)))
    word = (vocab or {}).get(f"{sym.name}/{len(sym.arguments)}")
    if cls is not None:
        names = [f.name for f in cls.meta]
    elif word is not None:
        names = word.fields
    else:
        names = [f"arg{i + 1}" for i in range(len(sym.arguments))]
    rec = {"type": sym.name}
    rec.update({n: _value(a) for n, a in zip(names, sym.arguments)})
    return rec


def _frames(rec: dict) -> tuple[int, int] | None:
    if "t1" in rec:
        return rec["t1"], rec["t2"]
    if "t" in rec:
        return rec["t"], rec["t"]
    return None


@dataclass
class Explanation:
    """The explanation of one video: the optimal model's atoms and what they mean."""

    atoms: list[str]
    events: list[dict]
    beliefs: list[dict]
    objects: list[dict]
    optimal_models: int
    proven_optimal: bool
    models_capped: bool
    cost: list[int]
    timing: dict
    alternatives: list[dict] = field(default_factory=list)
    tracks: list[dict] = field(default_factory=list)
    accounting: dict = field(default_factory=dict)
    windows: list[dict] = field(default_factory=list)
    #: how each shown predicate is told and drawn, as its module declares it
    #: (``vxp.vocabulary``): "name/arity" -> kind, args, say, label
    vocabulary: dict = field(default_factory=dict)
    #: how the search ended: ``stopped_by`` (the worst over the windows: "exhausted",
    #: "models", "conflicts" or "time") and ``time_guard`` (the wall-clock guard fired: the
    #: result may differ on a faster or slower machine)
    search: dict = field(default_factory=dict)
    #: what the costs were made of, estimated from this sequence (vxp.evidence), per class
    estimates: dict = field(default_factory=dict)
    sequence: str = ""
    domain: str = ""

    @classmethod
    def from_model(cls, symbols: list[clingo.Symbol], others: list[list[str]],
                   vocabulary: dict[str, Word] | None = None, **kw) -> "Explanation":
        vocab = vocabulary or {}
        atoms = sorted(str(s) for s in symbols)
        recs = [(s, record(s, vocab)) for s in sorted(symbols)]

        def belief(s, r) -> bool:
            w = vocab.get(f"{s.name}/{len(s.arguments)}")
            return w.kind == "belief" if w is not None else r["type"] in BELIEF_TYPES

        events = [r for s, r in recs if not belief(s, r)]
        beliefs = [r for s, r in recs if belief(s, r)]
        events.sort(key=lambda r: ((_frames(r) or (0, 0))[0], r["type"]))
        base = set(atoms)
        alts = [{"added": sorted(set(o) - base), "removed": sorted(base - set(o))} for o in others]
        return cls(atoms=atoms, events=events, beliefs=beliefs, alternatives=alts,
                   vocabulary={k: w.to_dict() for k, w in vocab.items()}, **kw)

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for r in self.events + self.beliefs:
            out[r["type"]] = out.get(r["type"], 0) + 1
        return dict(sorted(out.items()))

    def to_dict(self) -> dict:
        return asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1)

    # ------------------------------------------------------------------ for people

    def narrative(self) -> list[str]:
        """One sentence per event or belief, in time order."""
        obj_of = {t: o["id"] for o in self.objects for t in o["tracks"]}
        info = {t["id"]: t for t in self.tracks}

        def who(trk: int) -> str:
            o = obj_of.get(trk)
            if o is None:
                return f"track {trk}"
            tracks = next(x["tracks"] for x in self.objects if x["id"] == o)
            if len(tracks) > 1:
                return f"object {o} (tracks {', '.join(map(str, tracks))})"
            return f"object {o} (track {trk})"

        def obj(o: int) -> str:
            tracks = next((x["tracks"] for x in self.objects if x["id"] == o), [o])
            return f"object {o} (track{'s' if len(tracks) > 1 else ''} {', '.join(map(str, tracks))})"

        vocab = vocabulary.from_dict(self.vocabulary)

        def word(r: dict):
            arity = len(r) - 1
            return vocab.get(f"{r['type']}/{arity}")

        lines = []
        for r in self.events + [b for b in self.beliefs if b["type"] != "noise"]:
            w = word(r)
            if w is not None and w.say:
                lines.append(vocabulary.fill(w.say, w, r, who, obj))
            elif w is None:  # a shown atom no module documents: told as it is
                args = ", ".join(f"{a}={v}" for a, v in r.items() if a != "type")
                lines.append(f"{r['type']}: {args}")
        noise = [r["trk"] for r in self.beliefs if r["type"] == "noise"]
        if noise:
            def desc(t):
                i = info.get(t, {})
                n, c = i.get("observed", "?"), i.get("conf")
                sure = f", P(true) {c / 1000:.2f}" if isinstance(c, (int, float)) else ""
                return f"{t} ({n} frame{'' if n == 1 else 's'}{sure})"
            shown = ", ".join(desc(t) for t in noise[:12])
            more = f" and {len(noise) - 12} more" if len(noise) > 12 else ""
            what = "track" if len(noise) == 1 else f"{len(noise)} tracks"
            verb = "is a false detection" if len(noise) == 1 else "are false detections"
            lines.append(f"{what} {shown}{more} {verb}")
        return lines

    def summary(self) -> str:
        c = self.counts()
        rows = [("events and beliefs", ", ".join(f"{k} {v}" for k, v in c.items()) or "none"),
                ("objects", str(len(self.objects))),
                ("optimal models", f"{self.optimal_models}{' (capped)' if self.models_capped else ''}"
                                   f"{'' if self.proven_optimal else ' (not proven optimal)'}"),
                ("cost", str(self.cost)),
                ("timing", ", ".join(f"{k} {v:.3f}s" for k, v in self.timing.items() if v is not None))]
        w = max(len(k) for k, _ in rows)
        return "\n".join(f"{k.ljust(w)}  {v}" for k, v in rows)
