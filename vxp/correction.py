"""Stage 6: MT_VXP, corrected tracks grounded in the explanation.

``same_object`` chains become one identity, the frames between two linked tracks are filled
by linear interpolation (or pass through the weak sightings ``seen_in_gap`` found there), and
tracks believed to be ``noise`` are dropped.
"""

from __future__ import annotations

from collections.abc import Set
from dataclasses import dataclass

import numpy as np

from vxp.geometry import interpolate_boxes
from vxp.observations import Boxes
from vxp.tracking import Tracklet, chains


@dataclass
class CorrectedObject:
    """One object of the explanation: its chain of tracks, in time order."""

    id: int
    tracks: list[int]
    start: int
    end: int


def objects_from_links(track_ids: list[int], links: list[tuple[int, int]],
                       noise: set[int], starts: dict[int, int],
                       sightings: Set[int] = frozenset()) -> list[CorrectedObject]:
    """Maximal same_object chains over non-noise tracks, in order of their first frame.

    An object's id is the id of its first track that is not a sighting (a leftover tracklet
    seen before the object's tracks start): stable, and the same one the encodings use
    (``object_of/2`` in ``beliefs/objects.lp``)."""
    found = chains([t for t in track_ids if t not in noise], links)
    found.sort(key=lambda c: (starts[c[0]], c[0]))
    return [CorrectedObject(next((t for t in c if t not in sightings), c[0]), c, starts[c[0]], 0)
            for c in found]


def weave_sightings(tracklets: list[Tracklet], links: list[tuple[int, int]],
                    sightings: list[tuple[int, int, int]]) -> tuple[list[tuple[int, int]], set[int]]:
    """Links with the leftover tracklets seen in their gaps (``seen_in_gap(L,A,B)``) put in
    between, so that the object passes through their boxes; and the sightings inside a track's
    own bridged gap (A = B), which the track already covers: those are left out.

    Returns the new links and the tracklets to leave out of the output."""
    by_id = {t.id: t for t in tracklets}
    inside: dict[tuple[int, int], list[int]] = {}
    hidden = set()
    for u, a, b in sightings:
        if a == b:
            hidden.add(u)
        else:
            inside.setdefault((a, b), []).append(u)
    out: list = []
    for a, b in links:
        chain = [a]
        for u in sorted(inside.get((a, b), []), key=lambda u: by_id[u].start):
            if by_id[u].start > by_id[chain[-1]].end:  # sightings that overlap are left out
                chain.append(u)
            else:
                hidden.add(u)
        chain.append(b)
        out.extend(zip(chain, chain[1:]))
    return out, hidden


def correct(tracklets: list[Tracklet], links: list[tuple[int, int]], noise: set[int],
            sightings: Set[int] = frozenset()) -> tuple[Boxes, list[CorrectedObject]]:
    """Corrected result rows (ids = object ids) and the objects.

    ``Boxes.extra['interpolated']`` marks boxes that no detection supports (filled gaps and
    the tracker's own bridged frames); ``extra['track']`` names the source track (0 in gaps).
    """
    by_id = {t.id: t for t in tracklets}
    objects = objects_from_links([t.id for t in tracklets], links, noise,
                                 {t.id: t.start for t in tracklets}, sightings)
    frames, ids, boxes, conf, interp, src, cls = [], [], [], [], [], [], []
    for obj in objects:
        prev: Tracklet | None = None
        for tid in obj.tracks:
            t = by_id[tid]
            if prev is not None:
                gap = np.arange(prev.end + 1, t.start)
                if len(gap):
                    boxes.append(interpolate_boxes(prev.boxes[-1], t.boxes[0], len(gap)))
                    frames.append(gap)
                    conf.append(np.zeros(len(gap)))
                    interp.append(np.ones(len(gap), bool))
                    src.append(np.zeros(len(gap), np.int64))
                    ids.append(np.full(len(gap), obj.id))
                    cls.append(np.full(len(gap), t.cls))
            frames.append(t.frames)
            boxes.append(t.boxes)
            conf.append(t.conf)
            interp.append(~t.observed)
            src.append(np.full(len(t), tid))
            ids.append(np.full(len(t), obj.id))
            cls.append(np.full(len(t), t.cls))
            prev = t
        if prev is not None:  # an object has at least one track
            obj.end = prev.end
    if not frames:
        b = Boxes.empty()
        b.extra = {"interpolated": np.zeros(0, bool), "track": np.zeros(0, np.int64)}
        return b, objects
    f = np.concatenate(frames).astype(np.int64)
    out = Boxes(f, np.concatenate(ids).astype(np.int64), np.concatenate(boxes).reshape(-1, 4),
                np.concatenate(conf), np.concatenate(cls).astype(np.int64), np.full(len(f), -1, np.int64),
                extra={"interpolated": np.concatenate(interp), "track": np.concatenate(src)})
    return out, objects
