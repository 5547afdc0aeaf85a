"""Stage 5: the explanation, read back from the chosen optimal model.

Shown atoms keep clingo's spelling (``"occludes(4,9,2,118,131)"``); atoms with a schema class
in :mod:`vxp.schema` are also given as structured records. :meth:`Explanation.narrative`
tells it in time order for people.
"""

from __future__ import annotations

import json
import re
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


@dataclass(frozen=True)
class Sentence:
    """One told event or belief: the frames it spans (``None`` where it has none), the object
    (or lone track) it is about, its type, its text and the record it tells."""

    first: int | None
    last: int | None
    subject: int | None
    type: str
    text: str
    record: dict = field(hash=False, compare=False, repr=False)


def _merge_runs(told: list[Sentence], vocab: dict[str, Word], who, obj) -> list[Sentence]:
    """Runs of one type about one subject that share a frame (a gap, a one-frame sighting,
    the gap going on: T2 of one at or after T1 of the next) as one sentence from the first
    T1 to the last T2."""
    out: list[Sentence] = []
    last_of: dict[tuple, int] = {}  # (type, subject) -> index in out of its latest sentence
    for s in told:
        k = (s.type, s.subject)
        i = last_of.get(k)
        w = vocab.get(f"{s.type}/{len(s.record) - 1}")
        prev = out[i] if i is not None else None
        if (i is not None and prev is not None and w is not None and s.subject is not None and s.first is not None
                and prev.last is not None and prev.first != prev.last and s.first <= prev.last
                and "T1" in w.args and "T2" in w.args):
            keys = [f for f in s.record if f != "type"]
            rec = dict(s.record)
            rec[keys[w.args.index("T1")]] = prev.first
            rec[keys[w.args.index("T2")]] = max(prev.last, s.last or prev.last)
            out[i] = Sentence(prev.first, max(prev.last, s.last or prev.last), s.subject, s.type,
                              vocabulary.fill(w.say or "", w, rec, who, obj), rec)
            continue
        last_of[k] = len(out)
        out.append(s)
    return out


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

    def sentences(self) -> list["Sentence"]:
        """Every event and belief told once, in time order: objects by short name (``object
        6``; their tracks are listed once, by :meth:`stories`), runs of the same event of one
        object that touch (a gap, a weak sighting, the gap going on) told as one, the false
        detections as one sentence at the end."""
        obj_of = {t: o["id"] for o in self.objects for t in o["tracks"]}
        info = {t["id"]: t for t in self.tracks}

        def who(trk: int) -> str:
            o = obj_of.get(trk)
            return f"track {trk}" if o is None else f"object {o}"

        def obj(o: int) -> str:
            return f"object {o}"

        vocab = vocabulary.from_dict(self.vocabulary)
        told: list[Sentence] = []
        for r in self.events + [b for b in self.beliefs if b["type"] != "noise"]:
            w = vocab.get(f"{r['type']}/{len(r) - 1}")
            if w is not None and not w.say:
                continue
            if w is None:  # a shown atom no module documents: told as it is
                args = ", ".join(f"{a}={v}" for a, v in r.items() if a != "type")
                told.append(Sentence(None, None, None, r["type"], f"{r['type']}: {args}", r))
                continue
            span = vocabulary.frames(w, r)
            if span is None:  # a belief about tracks: when the last of them has begun
                starts = [info[v]["start"] for a, v in vocabulary.values(w, r).items()
                          if a not in ("T", "T1", "T2") and isinstance(v, int)
                          and "start" in info.get(v, {})]
                span = (max(starts), max(starts)) if starts else None
            told.append(Sentence(span[0] if span else None, span[1] if span else None,
                                 vocabulary.subject(w, r, obj_of), r["type"],
                                 vocabulary.fill(w.say or "", w, r, who, obj), r))
        told.sort(key=lambda s: (s.first is None, s.first or 0, s.last or 0))
        told = _merge_runs(told, vocab, who, obj)
        noise = [r["trk"] for r in self.beliefs if r["type"] == "noise"]
        if noise:
            n_det = sum(int(info.get(t, {}).get("observed", 0) or 0) for t in noise)
            dets = f" ({n_det} detection{'' if n_det == 1 else 's'})" if n_det else ""
            shown = ", ".join(map(str, noise[:12])) + (f" and {len(noise) - 12} more"
                                                       if len(noise) > 12 else "")
            text = (f"track {shown}{dets} is a false detection" if len(noise) == 1 else
                    f"{len(noise)} tracks{dets} are false detections: {shown}")
            told.append(Sentence(None, None, None, "noise", text, {"type": "noise"}))
        return told

    def narrative(self) -> list[str]:
        """One sentence per event or belief, in time order (:meth:`sentences`)."""
        return [s.text for s in self.sentences()]

    def stories(self, told: list["Sentence"] | None = None) -> list[tuple[dict, list["Sentence"]]]:
        """Per object, in order of first sight: the object and what is told of it, in time
        order (every sentence about it or naming it); ``told``: :meth:`sentences`, if made."""
        told = self.sentences() if told is None else told
        out = []
        for o in sorted(self.objects, key=lambda o: (o["start"], o["id"])):
            name = re.compile(rf"\bobject {o['id']}\b")
            out.append((o, [s for s in told if s.subject == o["id"] or name.search(s.text)]))
        return out

    def cost_text(self) -> str:
        """The optimum's cost in words: the first level is the explanation's negative log
        probability (1/10 nat units, relative to explaining nothing), the others tie-breaks."""
        if not self.cost:
            return "none"
        main, *rest = self.cost
        text = f"{main / 10:.1f} nats (-log P of the explanation, up to a constant)"
        return text + (f"; tie-breaks {', '.join(map(str, rest))}" if rest else "")

    def object_lines(self) -> list[str]:
        """The objects that join several tracks, once each: ``object 6: tracks 6, 7, 8,
        frames 2-71``."""
        return [f"object {o['id']}: tracks {', '.join(map(str, o['tracks']))}, frames "
                f"{o['start']}-{o['end']}" for o in sorted(self.objects, key=lambda o: o["id"])
                if len(o["tracks"]) > 1]

    def summary(self) -> str:
        c = self.counts()
        rows = [("events and beliefs", ", ".join(f"{k} {v}" for k, v in c.items()) or "none"),
                ("objects", str(len(self.objects))),
                ("optimal models", f"{self.optimal_models}{' (capped)' if self.models_capped else ''}"
                                   f"{'' if self.proven_optimal else ' (not proven optimal)'}"),
                ("cost", self.cost_text()),
                ("timing", ", ".join(f"{k} {v:.3f}s" for k, v in self.timing.items() if v is not None))]
        w = max(len(k) for k, _ in rows)
        return "\n".join(f"{k.ljust(w)}  {v}" for k, v in rows)
