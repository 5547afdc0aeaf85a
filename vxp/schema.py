"""The fact schema: clorm ``Predicate`` classes for every input fact and every shown atom.

These classes are the contract between Python and the encodings. Observation facts are
generated in bulk as text (see :mod:`vxp.facts`; the notes in ``asp-engineering.md`` measured
clorm object creation as the bottleneck for 100k facts), but the text must unify with these
classes, which the tests check.
"""

from __future__ import annotations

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


class TrackerJump(Predicate):
    trk1 = IntegerField
    trk2 = IntegerField

    class Meta:
        name = "tracker_jump"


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


INPUTS = (Window, FrameRate, Track, TrackClass, TrackStart, TrackEnd, TrackLen, TrackConf, TrackConfirmed, TrackUnsure, GapDetection,
          Evidence, StartPrior, EndPrior, LinkMotion, GapRate, SightingFit, BorderBand, Box, Velocity, Height,
          LinkCandidate, TrackerLink, TrackerJump, OccluderCandidate, OccluderCover, OccluderAt, InnerGap, GapOccluder,
          OccluderPair, GapOccluderPair, OccluderCrossed,
          CoVisible, Sample, SampleVelocity, SampleStep, FrameSize, Video)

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
           (Enters, Exits, Occludes, OccludedInTurn, OccludedCrossed, MissingDet, Appears, Vanishes, SameObject, Continues,
            IdentitySwitch, SeenInGap, Noise,
            PassingBehind, MovingTogether, BelongsTo, MissingPerson)}
