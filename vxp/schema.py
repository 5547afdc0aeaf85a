"""The fact schema: clorm ``Predicate`` classes for every input fact and every shown atom.

These classes are the contract between Python and the encodings. Observation facts are
written through them (:func:`writer`: the name, arity and field types come from here) but as
text, not as clorm objects: ``asp-engineering.md`` measured object creation as the bottleneck
for 100k facts. :func:`signatures_used` tells which of them a program reads, so that
:mod:`vxp.facts` computes a block of facts only for encodings that use it.
"""

from __future__ import annotations

import functools
import operator
import re
from collections.abc import Callable, Iterable
from pathlib import Path

import clingo
import clingo.ast
from clorm import ConstantField, IntegerField, Predicate

# ----------------------------------------------------------------------------- inputs


class Track(Predicate):
    trk = IntegerField

    class Meta:
        name = "track"


class TrackClass(Predicate):
    trk = IntegerField
    cls = ConstantField

    class Meta:
        name = "track_class"


class TrackStart(Predicate):
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "track_start"


class TrackEnd(Predicate):
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "track_end"


class TrackLen(Predicate):
    trk = IntegerField
    n = IntegerField

    class Meta:
        name = "track_len"


class TrackConf(Predicate):
    trk = IntegerField
    c = IntegerField

    class Meta:
        name = "track_conf"


class Box(Predicate):
    trk = IntegerField
    t = IntegerField
    x1 = IntegerField
    y1 = IntegerField
    x2 = IntegerField
    y2 = IntegerField

    class Meta:
        name = "box"


class Velocity(Predicate):
    trk = IntegerField
    side = ConstantField
    vx = IntegerField
    vy = IntegerField

    class Meta:
        name = "velocity"


class Height(Predicate):
    trk = IntegerField
    side = ConstantField
    h = IntegerField

    class Meta:
        name = "height"


class LinkCandidate(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "link_candidate"


class TrackerLink(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "tracker_link"


class OccluderCandidate(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField

    class Meta:
        name = "occluder_candidate"


class OccluderAt(Predicate):
    trk3 = IntegerField
    t = IntegerField
    trk4 = IntegerField

    class Meta:
        name = "occluder_at"


class TrackConfirmed(Predicate):
    trk = IntegerField

    class Meta:
        name = "track_confirmed"


class TrackUnsure(Predicate):
    trk = IntegerField

    class Meta:
        name = "track_unsure"


class GapDetection(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField

    class Meta:
        name = "gap_detection"


class OccluderCover(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    percent = IntegerField

    class Meta:
        name = "occluder_cover"


class InnerGap(Predicate):
    trk = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "inner_gap"


class GapOccluder(Predicate):
    trk = IntegerField
    t1 = IntegerField
    trk3 = IntegerField
    percent = IntegerField

    class Meta:
        name = "gap_occluder"


class OccluderPair(Predicate):
    """Two occluders of a link's gap: Trk3 meets the hidden box at Trk1's end, Trk4 (another
    object) at Trk2's start; together they cover ``percent`` of it at most
    (events/occludes_in_turn)."""
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    trk4 = IntegerField
    percent = IntegerField

    class Meta:
        name = "occluder_pair"


class GapOccluderPair(Predicate):
    """Two occluders of the gap the tracker bridged inside a track, as ``OccluderPair``."""
    trk = IntegerField
    t1 = IntegerField
    trk3 = IntegerField
    trk4 = IntegerField
    percent = IntegerField

    class Meta:
        name = "gap_occluder_pair"


class OccluderCrossed(Predicate):
    """An occluder the tracker swapped with the hidden object of a link's gap: Trk3 at Trk1's
    end, Trk4 at Trk2's start, across the link P -> X (events/occludes_crossed)."""
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    trk4 = IntegerField
    p = IntegerField
    x = IntegerField
    percent = IntegerField

    class Meta:
        name = "occluder_crossed"


class SampleVelocity(Predicate):
    trk = IntegerField
    t = IntegerField
    vx = IntegerField
    vy = IntegerField

    class Meta:
        name = "sample_velocity"


class CoVisible(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "co_visible"


class Sample(Predicate):
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "sample"


class SampleStep(Predicate):
    k = IntegerField

    class Meta:
        name = "sample_step"


class FrameSize(Predicate):
    w = IntegerField
    h = IntegerField

    class Meta:
        name = "frame_size"


class Video(Predicate):
    t0 = IntegerField
    t1 = IntegerField

    class Meta:
        name = "video"


class FrameRate(Predicate):
    fps = IntegerField

    class Meta:
        name = "frame_rate"


class Window(Predicate):
    a = IntegerField
    b = IntegerField

    class Meta:
        name = "window"


class Evidence(Predicate):
    trk = IntegerField
    w = IntegerField

    class Meta:
        name = "evidence"


class StartPrior(Predicate):
    trk = IntegerField
    cause = ConstantField
    w = IntegerField

    class Meta:
        name = "start_prior"


class EndPrior(Predicate):
    trk = IntegerField
    cause = ConstantField
    w = IntegerField

    class Meta:
        name = "end_prior"


class LinkMotion(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    w = IntegerField

    class Meta:
        name = "link_motion"


class GapRate(Predicate):
    cls = ConstantField
    cause = ConstantField
    onset = IntegerField
    per_frame = IntegerField

    class Meta:
        name = "gap_rate"


class SightingFit(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    w = IntegerField

    class Meta:
        name = "sighting_fit"


class BorderBand(Predicate):
    mx = IntegerField
    my = IntegerField

    class Meta:
        name = "border_band"


INPUTS = (Window, FrameRate, Track, TrackClass, TrackStart, TrackEnd, TrackLen, TrackConf,
          TrackConfirmed, TrackUnsure, GapDetection, Evidence, StartPrior, EndPrior, LinkMotion,
          GapRate, SightingFit, BorderBand, Box, Velocity, Height, LinkCandidate, TrackerLink,
          OccluderCandidate, OccluderCover, OccluderAt, InnerGap, GapOccluder,
          OccluderPair, GapOccluderPair, OccluderCrossed, CoVisible, Sample, SampleVelocity,
          SampleStep, FrameSize, Video)

_CONSTANT = re.compile(r"_*[a-z][A-Za-z0-9_']*")


@functools.cache
def _constant(v: str) -> str:
    if not isinstance(v, str) or not _CONSTANT.fullmatch(v):
        raise TypeError(f"{v!r} is not an ASP constant")
    return v


@functools.cache
def writer(p: type[Predicate]) -> Callable[..., str]:
    """The text of ``p``'s facts: ``writer(Box)(1, 5, 0, 0, 10, 20)`` is
    ``"box(1,5,0,0,10,20)."``. Integer fields go through ``operator.index`` (a float is a
    bug, not a fact: ``"%d"`` would truncate it silently), constant fields must be ASP
    constants, and the arity must match."""
    name, n = p.meta.name, p.meta.arity
    const = tuple(isinstance(f.defn, ConstantField) for f in p.meta)
    if not all(isinstance(f.defn, (ConstantField, IntegerField)) for f in p.meta):
        raise TypeError(f"{name}/{n}: only integer and constant fields are written as text")
    fmt = f"{name}({','.join(['%s'] * n)})." if n else f"{name}."

    def write(*args) -> str:
        if len(args) != n:
            raise TypeError(f"{name}/{n} given {len(args)} arguments")
        return fmt % tuple(_constant(a) if c else operator.index(a) for a, c in zip(args, const))

    def write_integers(*args) -> str:  # most facts: no constant to check
        if len(args) != n:
            raise TypeError(f"{name}/{n} given {len(args)} arguments")
        return fmt % tuple(map(operator.index, args))

    if not any(const):
        write = write_integers

    write.__name__ = f"write_{name}"
    return write


def signatures(preds: Iterable[type[Predicate]]) -> frozenset[tuple[str, int]]:
    """(name, arity) of each class."""
    return frozenset((p.meta.name, p.meta.arity) for p in preds)


class _Uses(clingo.ast.Transformer):
    def __init__(self) -> None:
        self.found: set[tuple[str, int]] = set()

    def visit_SymbolicAtom(self, node):  # noqa: N802 (clingo's visitor naming)
        t = node.symbol
        if t.ast_type == clingo.ast.ASTType.Function:
            self.found.add((t.name, len(t.arguments)))
        elif t.ast_type == clingo.ast.ASTType.SymbolicTerm and \
                t.symbol.type == clingo.SymbolType.Function:
            self.found.add((t.symbol.name, len(t.symbol.arguments)))
        return node

    def visit_ShowSignature(self, node):  # noqa: N802
        self.found.add((node.name, node.arity))
        return node


@functools.cache
def signatures_used(files: tuple[Path, ...] = (), text: str = "") -> frozenset[tuple[str, int]] | None:
    """Every (name, arity) an atom of the program has (in a head, a body or a condition) or
    that it shows; ``#defined`` alone is no use. Like clinguin's ``UsesSignatureTransformer``:
    a block of input facts no module reads need not be computed. None if the program does
    not parse: then every fact is written, and solving reports the error with its place."""
    v = _Uses()

    def visit(stm) -> None:
        v(stm)

    def quiet(code, message) -> None:
        pass

    try:
        if files:
            clingo.ast.parse_files([str(f) for f in files], visit, logger=quiet)
        if text:
            clingo.ast.parse_string(text, visit, logger=quiet)
    except (RuntimeError, OSError):
        return None
    return frozenset(v.found)


# ---------------------------------------------------------------------------- outputs


class Enters(Predicate):
    border = ConstantField
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "enters"


class Exits(Predicate):
    border = ConstantField
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "exits"


class Occludes(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "occludes"


class OccludedInTurn(Predicate):
    """The object of trk1/trk2, hidden from t1 to t2, went behind trk3's object and came out
    from behind trk4's (occludes(trk1,trk2,trk3,t1,t2) holds too)."""
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    trk4 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "occluded_in_turn"


class OccludedCrossed(Predicate):
    """The object of trk1/trk2, hidden from t1 to t2, by the occluder seen as trk3 at t1 and
    trk4 at t2, which the tracker swapped with it (occludes(trk1,trk2,trk3,t1,t2) holds too;
    events/occludes_crossed)."""
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField
    trk4 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "occluded_crossed"


class MissingDet(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "missing_det"


class Appears(Predicate):
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "appears"


class Vanishes(Predicate):
    trk = IntegerField
    t = IntegerField

    class Meta:
        name = "vanishes"


class SameObject(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "same_object"


class Continues(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "continues"


class SeenInGap(Predicate):
    trk = IntegerField
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "seen_in_gap"


class IdentitySwitch(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField
    trk3 = IntegerField

    class Meta:
        name = "identity_switch"


class Noise(Predicate):
    trk = IntegerField

    class Meta:
        name = "noise"


class PassingBehind(Predicate):
    o1 = IntegerField
    o2 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "passing_behind"


class MovingTogether(Predicate):
    o1 = IntegerField
    o2 = IntegerField
    t1 = IntegerField
    t2 = IntegerField

    class Meta:
        name = "moving_together"


class BelongsTo(Predicate):
    face = IntegerField
    person = IntegerField

    class Meta:
        name = "belongs_to"


class MissingPerson(Predicate):
    face = IntegerField

    class Meta:
        name = "missing_person"


#: Shown atoms vxp knows the meaning of, by (name, arity).
OUTPUTS = {(p.meta.name, p.meta.arity): p for p in
           (Enters, Exits, Occludes, OccludedInTurn, OccludedCrossed, MissingDet, Appears, Vanishes,
            SameObject, Continues, IdentitySwitch, SeenInGap, Noise, PassingBehind, MovingTogether,
            BelongsTo, MissingPerson)}
