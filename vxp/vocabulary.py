"""What each shown atom means to people, declared where the encoding defines it.

An event or belief module documents its predicate in a ``%*!`` block; three tagged lines
there say how vxp shows it, so that a new module needs no Python to be told, drawn and
plotted::

    %*! leaves_through_door(Trk,T)
    The object of Trk leaves the scene through the door at frame T.
    @kind event
    @say {Trk} leaves through the door at frame {T}
    @label leaves by the door
    *%

``@kind`` is ``event`` or ``belief``; ``@say`` is the narrative's sentence, ``@label`` the
text drawn on the frames; ``{Name}`` stands for the argument of that name in the signature,
``{who:Name}`` for the object a track argument belongs to, ``{obj:Name}`` for an object
argument. A label is drawn on the object of the first argument named ``Trk...`` or ``O...``
and stays up from ``T1`` to ``T2`` (or for a second around ``T``). The records of an
explanation without a class in ``vxp.schema`` name their fields after the signature,
lower-cased (``trk``, ``t``).
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

_BLOCK = re.compile(r"%\*!\s*([a-z_][A-Za-z0-9_']*)\s*(?:\((.*?)\))?\s*\n(.*?)\*%", re.S)
_TAG = re.compile(r"^\s*@(kind|say|label)\s+(.*?)\s*$", re.M)


@dataclass
class Word:
    """How one shown predicate is shown."""

    name: str
    args: list[str] = field(default_factory=list)  #: as in the signature: Trk, T1, Border
    kind: str = "event"
    say: str | None = None
    label: str | None = None

    @property
    def fields(self) -> list[str]:
        return [a.lower() for a in self.args]

    def to_dict(self) -> dict:
        return asdict(self)


def read(modules: list[str | Path]) -> dict[str, Word]:
    """The vocabulary the modules declare: ``name/arity`` -> :class:`Word` (blocks with at
    least one tag; the first module to declare a predicate wins)."""
    out: dict[str, Word] = {}
    for m in modules:
        try:
            text = Path(m).read_text(encoding="utf-8")
        except OSError:
            continue
        for name, args, doc in _BLOCK.findall(text):
            tags = dict(_TAG.findall(doc))
            if not tags:
                continue
            names = [a.strip() for a in args.split(",")] if args.strip() else []
            key = f"{name}/{len(names)}"
            out.setdefault(key, Word(name, names, tags.get("kind", "event"), tags.get("say"),
                                     tags.get("label")))
    return out


def from_dict(d: dict) -> dict[str, Word]:
    """The vocabulary as an explanation's JSON carries it; the built-in encodings' for an
    explanation that carries none (made before vocabularies, or by hand)."""
    return {k: Word(**v) for k, v in d.items()} if d else builtin()


@lru_cache(maxsize=1)
def builtin() -> dict[str, Word]:
    """The vocabulary of every built-in encoding module."""
    from vxp.domains import ENCODINGS

    return read(sorted(ENCODINGS.rglob("*.lp")))


@lru_cache(maxsize=32)
def of_modules(modules: tuple) -> dict[str, Word]:
    """:func:`read`, once per set of modules."""
    return read(list(modules))


def values(word: Word, record: dict) -> dict[str, object]:
    """The record's values by the signature's argument names (by position)."""
    vals = [v for k, v in record.items() if k != "type"]
    return dict(zip(word.args, vals))


def fill(template: str, word: Word, record: dict, who, obj) -> str:
    """``template`` with each ``{Name}``, ``{who:Name}``, ``{obj:Name}`` replaced by the
    record's value, as is, as the object of that track (``who``), or as an object (``obj``)."""
    named = values(word, record)

    def one(m: re.Match) -> str:
        role, name = m.group(1), m.group(2)
        v = named.get(name)
        if v is None:
            return m.group(0)
        if role == "who" and isinstance(v, int):
            return who(v)
        if role == "obj" and isinstance(v, int):
            return obj(v)
        return str(v)
    return re.sub(r"\{(?:(who|obj):)?([A-Za-z_][A-Za-z0-9_']*)\}", one, template)


def frames(word: Word, record: dict) -> tuple[int, int] | None:
    """The frames an atom speaks of: (T1, T2), or (T, T)."""
    named = values(word, record)
    t1, t2, t = named.get("T1"), named.get("T2"), named.get("T")
    if isinstance(t1, int) and isinstance(t2, int):
        return t1, t2
    if isinstance(t, int):
        return t, t
    return None


def subject(word: Word, record: dict, obj_of: dict[int, int]) -> int | None:
    """The object an atom is about: its first object argument, or its first track's object."""
    named = values(word, record)
    for a in word.args:
        v = named.get(a)
        if isinstance(v, int) and re.fullmatch(r"O\d*", a):
            return v
        if isinstance(v, int) and a.startswith("Trk"):
            return obj_of.get(v, v)
    return None
