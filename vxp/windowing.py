"""Windowed (incremental) abduction: long videos in overlapping time windows.

Window k explains the track starts and ends inside ``[a_k, b_k + G]``, G the longest gap a
link may bridge (``FactConfig.longest_gap``; ``window/2``; the lookahead beyond ``b_k`` makes
hypotheses near the end pay for all they explain). Its facts are the tracklets near that
range (G either side, so every link a decided side may take is seen) and the hypotheses
committed by earlier windows that touch them (``committed/1``, ``committed_explains/3``,
``committed_links/3``, see ``core/hypotheses.lp``). After solving, every happening hypothesis
whose earliest explained side lies before the next window's start is committed; the rest is
decided again by the next window, which sees more of the video.

A fresh ``Control`` per window keeps grounding and memory bounded by the window, not the
video. One window covering the video is exactly the global program (plus the trace ``#show``s).
With more than one window (and online), each window's search stops at its first optimal model,
the one it commits: the other optimal models of a window are no alternative explanations of
the video, so they are not enumerated, and the explanation says "1 optimal model (capped)".

Merging relies on the interface convention of ``encodings/README.md``: a hypothesis term is
spelled like the atom the module shows for it (``enters(left,3,17)``), so the explanation is
the committed hypotheses, ``same_object`` from their links, and the other shown atoms (complex
events, part-whole beliefs) of each window, taken from the window that committed the tracks
they mention.
"""

from __future__ import annotations

import bisect
import time
from dataclasses import dataclass, field, replace
from typing import Any

import clingo
import numpy as np

from vxp.abduction import SolverConfig, SolveResult, require_model, solve
from vxp.evidence import SequenceModel
from vxp.facts import FactConfig, make_facts
from vxp.observations import SeqInfo
from vxp.schema import signatures_used
from vxp.settings import Settings
from vxp.tracking import Tracklet, not_duplicates

TRACE = """
#show happens/1.
#show explains(E,S,T) : happens(E), explains(E,S,T).
#show links(E,A,B) : happens(E), links(E,A,B).
"""


#: the trace's atoms (not the explanation's)
_TRACED = ("happens(", "explains(", "links(")


@dataclass
class WindowConfig(Settings):
    """Window sizes (domain YAML ``window:``), in frames; length 0 means one global window.
    A window builds facts over its length and three longest gaps more (the lookahead and
    the partners of both ends) and commits ``length - overlap`` frames: a longer window
    repeats less work, a shorter one keeps each problem smaller."""

    length: int = 300
    overlap: int = 100



@dataclass
class Hypothesis:
    term: clingo.Symbol
    explains: list[tuple[clingo.Symbol, int]] = field(default_factory=list)  # (side, track)
    links: list[tuple[int, int]] = field(default_factory=list)
    #: the term is also a shown atom (enters/3 ...): the explanation lists it, as one global
    #: window would; a hypothesis that only derives what is shown (occludes_in_turn/6 derives
    #: occludes/5 and occluded_in_turn/6) is not listed
    shown: bool = False


@dataclass
class WindowedResult:
    atoms: list[clingo.Symbol]
    windows: list[dict]
    proven_optimal: bool
    optimal_models: int
    capped: bool
    cost: list[int]
    timing: dict
    #: one window (the global program): the other optimal models' shown atoms and its facts
    #: (more than one window: none)
    alternatives: list[list[str]] = field(default_factory=list)
    facts: Any = None


def windows(first: int, last: int, cfg: WindowConfig) -> list[tuple[int, int]]:
    if cfg.length <= 0 or last - first + 1 <= cfg.length:
        return [(first, last)]
    step = max(cfg.length - cfg.overlap, 1)
    out, a = [], first
    while True:
        b = min(a + cfg.length - 1, last)
        out.append((a, b))
        if b >= last:
            return out
        a += step


def plan(tracklets: list[Tracklet], first: int, last: int, cfg: WindowConfig,
         reach: int) -> list[tuple[int, int]]:
    """The windows over the frames that hold tracklets: the video's stretches with tracks
    (merged where they lie at most ``reach`` frames apart, the longest link), each cut into
    ``cfg``'s windows. Empty stretches get none, so the work follows the detections, not the
    frame numbers (one detection at frame 10^9 is one window, not millions)."""
    if cfg.length <= 0:
        return [(first, last)]
    spans: list[list[int]] = []
    for a, b in sorted((max(t.start, first), min(t.end, last)) for t in tracklets):
        if spans and a <= spans[-1][1] + reach:
            spans[-1][1] = max(spans[-1][1], b)
        else:
            spans.append([a, b])
    if not spans:
        return [(first, last)]
    out = [w for a, b in spans for w in windows(a, b, cfg)]
    # the video's ends belong to its first and last window, as one window spans them all
    out[0] = (first, out[0][1])
    out[-1] = (out[-1][0], last)
    return out


def _side_time(tr: dict[int, Tracklet], side: clingo.Symbol, trk: int) -> int:
    """The frame of a start, an end, or an inner gap (``gap(T1)``) of a track."""
    if side.name == "gap":
        return side.arguments[0].number
    return tr[trk].start if side.name == "start" else tr[trk].end


def _committed_gaps(hyps: list[Hypothesis], ids: set[int]) -> set[tuple[int, int]]:
    """The inner gaps (track, first frame) that committed hypotheses explain, of tracks in
    ``ids``: a later window describes them although it no longer decides them, or the complex
    events over them (passing_behind over a committed occludes) would be dropped there."""
    return {(t, s.arguments[0].number) for h in hyps for s, t in h.explains
            if s.name == "gap" and t in ids}


def _committed_facts(hyps: list[Hypothesis], ids: set[int]) -> str:
    out = []
    for h in hyps:
        if not any(t in ids for _, t in h.explains) and not any(a in ids or b in ids for a, b in h.links):
            continue
        e = str(h.term)
        out.append(f"committed({e}).")
        out += [f"committed_explains({e},{s},{t})." for s, t in h.explains]
        out += [f"committed_links({e},{a},{b})." for a, b in h.links]
    return "\n".join(out)


class Committer:
    """The state windowed abduction carries from window to window: committed hypotheses and
    the other shown atoms still standing. :meth:`window` solves one window."""

    def __init__(self, info: SeqInfo, modules, constants: dict, fcfg: FactConfig,
                 scfg: SolverConfig, conf_rank=None, class_names=None, clingo_args=None,
                 prior: list[tuple[int, int]] | None = None, first: int = 1,
                 model: SequenceModel | None = None):
        self.info, self.modules, self.constants, self.model = info, modules, constants, model
        self.fcfg, self.scfg, self.conf_rank, self.class_names = fcfg, scfg, conf_rank, class_names
        self.clingo_args, self.prior, self.first = clingo_args, prior, first
        self.uses = signatures_used(tuple(modules), TRACE)
        self.committed: list[Hypothesis] = []
        self.by_track: dict[int, list[int]] = {}  # track -> its committed hypotheses (indices)
        self.done_terms: set[str] = set()
        self.pending: dict[str, tuple[clingo.Symbol, set[int]]] = {}
        self.infos: list[dict] = []
        self.proven, self.capped, self.cost = True, False, 0
        self.n_models: int | None = None
        self.last: tuple | None = None  # the latest window's (result, best model, facts)

    def window(self, tracklets: list[Tracklet], a: int, b: int, last: int, nxt: int,
               by_id: dict[int, Tracklet]) -> list[Hypothesis]:
        """Explain starts and ends in [a, b + longest_gap] of a video that ends at ``last``;
        commit what lies before ``nxt``. Returns the newly committed hypotheses."""
        fcfg = self.fcfg
        # receding horizon: explain up to the longest link beyond the window too (so that a hypothesis
        # near the window's end pays for both the sides it explains), commit only the front
        horizon = min(b + fcfg.longest_gap, last)
        lo, hi = a - fcfg.longest_gap, horizon + fcfg.longest_gap
        sub = [t for t in tracklets if t.end >= lo and t.start <= hi]
        ids = {t.id for t in sub}
        facts = make_facts(sub, self.info, fcfg, self.conf_rank, self.class_names, self.first, last,
                           window=(a, horizon), extra=_committed_facts(self._touching(ids), ids),
                           prior=self.prior, decided_gaps=_committed_gaps(self._touching(ids), ids),
                           model=self.model, uses=self.uses)
        res: SolveResult = solve(self.modules, facts.text + TRACE, self.constants, self.scfg,
                                 self.clingo_args)
        best = require_model(res, f" for frames {a}-{b}")
        hyps: dict[str, Hypothesis] = {}
        shown = []
        for s in best.symbols:
            if s.name == "happens" and len(s.arguments) == 1:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0]))
            elif s.name == "explains" and len(s.arguments) == 3:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0])).explains.append(
                    (s.arguments[1], s.arguments[2].number))
            elif s.name == "links" and len(s.arguments) == 3:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0])).links.append(
                    (s.arguments[1].number, s.arguments[2].number))
            else:
                shown.append(s)
        new = []
        shown_keys = {str(s) for s in shown}
        for key, h in hyps.items():
            if key in self.done_terms:
                continue
            times = [_side_time(by_id, side, trk) for side, trk in h.explains if trk in by_id]
            if not times or min(times) < nxt:
                h.shown = key in shown_keys
                self.committed.append(h)
                for t in {t for _, t in h.explains} | {x for pair in h.links for x in pair}:
                    self.by_track.setdefault(t, []).append(len(self.committed) - 1)
                self.done_terms.add(key)
                new.append(h)
        # other shown atoms (complex events, part-whole beliefs): an atom of the previous
        # window stands unless this window saw all the tracks it names and dropped it
        derived = {str(s): s for s in shown if str(s) not in hyps and s.name != "same_object"}
        for key, (sym, tracks) in list(self.pending.items()):
            if key not in derived and tracks <= ids:
                del self.pending[key]
        for key, sym in derived.items():
            self.pending[key] = (sym, {x.number for x in sym.arguments
                                       if x.type == clingo.SymbolType.Number and x.number in by_id})
        self.proven &= res.proven_optimal
        self.n_models = res.optimal_models if self.n_models is None else min(self.n_models, res.optimal_models)
        self.capped |= res.capped
        self.cost += best.cost[0] if best.cost else 0
        self.last = (res, best, facts)
        self.infos.append({"window": [a, b], "tracks": len(sub), "committed": len(new),
                           "ground": res.timing["ground"], "solve": res.timing["total"],
                           "rules": res.stats.get("rules"), "conflicts": res.stats.get("conflicts"),
                           "proven_optimal": res.proven_optimal, "stopped_by": res.stopped_by})
        return new

    def _touching(self, ids: set[int]) -> list[Hypothesis]:
        """The committed hypotheses that name a track of ``ids``, in the order committed."""
        return [self.committed[k] for k in sorted({k for t in ids for k in self.by_track.get(t, [])})]

    def result(self, total: float) -> WindowedResult:
        atoms = [h.term for h in self.committed if h.shown]
        atoms += [clingo.Function("same_object", [clingo.Number(x), clingo.Number(y)])
                  for h in self.committed for x, y in h.links]
        known = {str(x) for x in atoms}
        atoms += [sym for key, (sym, _) in self.pending.items() if key not in known]
        out = WindowedResult(sorted(set(atoms)), self.infos, self.proven, self.n_models or 0,
                             self.capped, [self.cost],
                             {"ground": sum(w["ground"] for w in self.infos), "first_model": None,
                              "optimum": None, "last_model": None, "total": total})
        if len(self.infos) == 1 and self.last is not None:
            # one window is the global program: its whole cost, timing and alternatives
            res, best, facts = self.last
            out.cost, out.facts = list(best.cost), facts
            out.timing = {**res.timing, "total": total}
            out.alternatives = [[a for a in m.atoms if not a.startswith(_TRACED)]
                                for m in res.models[1:]]
        return out


def solve_windowed(tracklets: list[Tracklet], info: SeqInfo, modules, constants: dict,
                   fcfg: FactConfig, scfg: SolverConfig, wcfg: WindowConfig,
                   conf_rank=None, class_names=None, clingo_args=None,
                   first: int = 1, last: int | None = None, progress=None,
                   prior: list[tuple[int, int]] | None = None, model=None) -> WindowedResult:
    """Explain the tracklets window by window; see the module docstring."""
    last = info.length if last is None else last
    by_id = {t.id: t for t in tracklets}
    spans = plan(tracklets, first, last, wcfg, fcfg.longest_gap)
    if len(spans) > 1 and wcfg.overlap < fcfg.longest_gap:
        from vxp.errors import warn

        warn(f"window overlap {wcfg.overlap} is shorter than the longest link (max_gap, "
             f"occluded_max_gap: {fcfg.longest_gap}): links across window ends may be missed")
    if len(spans) > 1:
        scfg = replace(scfg, max_models=1)
    c = Committer(info, modules, constants, fcfg, scfg, conf_rank, class_names, clingo_args, prior,
                  first, model)
    t0 = time.perf_counter()
    for k, (a, b) in enumerate(spans):
        nxt = spans[k + 1][0] if k + 1 < len(spans) else last + 1
        c.window(tracklets, a, b, last, nxt, by_id)
        if progress:
            progress(k + 1, len(spans), b)
    return c.result(time.perf_counter() - t0)


#: frames of the stream's past the online estimates are made from (two minutes at 25 fps):
#: a long stream's estimates cost the same at every step, and follow a scene that changes
ESTIMATE_FRAMES = 3000


class OnlineExplainer:
    """Explanations of a live stream, final after a bounded delay.

    Detections arrive frame by frame (:meth:`push`); the tracker runs online; every ``step``
    frames the window ending at the newest frame is explained, with the video taken to end
    there (tracks alive now need no end yet), and every hypothesis whose earliest side is
    older than ``delay`` frames is committed: final, and returned. A track's end is only
    final once it is ``max_lost`` frames old (the tracker could still continue it), so the
    delay is at least that. :meth:`finish` explains the rest when the stream ends.

    Confidence ranks are taken among the detections seen so far (the stream has no future).
    """

    def __init__(self, domain, info: SeqInfo, delay: int | None = None, step: int = 10,
                 clingo_args=None):
        from vxp.tracking import ClassState, Tracker, TrackerConfig

        self.domain, self.info, self.step = domain, info, max(step, 1)
        # the abduction tracker, as vxp.api's track_for_abduction makes it (checked on load)
        tcfg = TrackerConfig.from_dict({**domain.tracker, **{k: v for k, v in domain.abduction_tracker.items()
                                                             if v is not None}})
        tcfg.keep_tentative = True
        self.tracker = Tracker(tcfg)
        self.fcfg = FactConfig.from_dict(domain.facts)
        self.wcfg = WindowConfig.from_dict(domain.window)
        self.delay = max(delay if delay is not None else self.wcfg.overlap, tcfg.max_lost + 1)
        self.scfg = replace(SolverConfig.from_dict(domain.solver), max_models=1)
        self.states = {c: ClassState(self.tracker, c) for c in domain.class_ids}
        # the detections the tracks leave, tracked among themselves frame by frame, as the
        # offline tracker does after its pass (TrackerConfig.leftovers)
        self.left = ({c: ClassState(self.tracker.for_leftovers(), c) for c in domain.class_ids}
                     if tcfg.leftovers else {})
        #: leftover tracks joined to a confirmed track (extend_ends, as offline): track id ->
        #: the ids of it and of the leftovers joined, in time order
        self.chains: dict[int, list[int]] = {}
        self.in_chain: set[int] = set()
        self.retired: dict[int, list[int]] = {}  # chains the windows reach no more
        self.final_tracks: set[int] = set()  # tracks a final hypothesis explains or links
        self.members: dict[int, Tracklet] = {}  # each chain's tracks, as last seen
        self.next_id = 1
        #: (frame, x, y, w, h, conf, cls, line, the tracker's score, P(true | score) when it
        #: arrived) of each detection so far
        self.rows: list[tuple] = []
        self.table = np.zeros((0, 10))  # the rows as an array (``_boxes``), grown as they come
        self.ints = np.zeros((0, 4), np.int64)  # and their integer columns
        self.table_rows = 0
        self.seen: dict[int, list[float]] = {}  # confidences seen so far, per class
        self.ordered: dict[int, list[float]] = {}  # and sorted (for ranks)
        self.model: SequenceModel | None = None  # the sequence's estimates
        self.modelled = 0  # from how many tracks
        self.refined = np.zeros(0)  # P(true | score) of the detections at the last estimate
        self.estimated_at = 0  # the frame of the last estimate
        self.mixture: dict[int, tuple[int, Any]] = {}  # class -> (scores fitted on, model)
        self.frame = 0
        self.done = False  # the stream has ended (finish): every encounter is over
        self.boundary = 1
        self.committer = Committer(info, domain.modules, {**domain.constants}, self.fcfg, self.scfg,
                                   None, domain.class_ids, clingo_args)
        self.t0 = time.perf_counter()

    def _score(self, cls: int, conf: float, rank: float, mode: str) -> float:
        """One arriving detection's confidence on a scale (``mode``): raw, its rank so far, or
        its score under the mixture fitted on its class so far (refitted as the class grows
        by a quarter, so fitting stays linear overall), ``rank`` while no two modes show
        (as ``mixture_confidence`` offline: 1 for the tracker's thresholds)."""
        if mode == "raw":
            return conf
        if mode == "mixture":
            from vxp.confidence import ConfidenceMixture

            seen = self.seen[cls]
            n, model = self.mixture.get(cls, (0, None))
            if len(seen) >= max(ConfidenceMixture.MIN_SCORES, 1.25 * n):
                model = ConfidenceMixture.fit(np.sort(np.array(seen)))
                self.mixture[cls] = (len(seen), model)
            if model is not None:
                return float(model.score(np.array([conf]))[0])
        return rank

    @property
    def scores(self) -> np.ndarray:
        """The tracker's score of each detection so far (what its thresholds saw)."""
        self._boxes()
        return self.table[:len(self.rows), 8]

    @property
    def ranks(self) -> np.ndarray:
        """P(true | score) of each detection so far, as the stream had it when it arrived."""
        self._boxes()
        return self.table[:len(self.rows), 9]

    def _boxes(self):
        """The detections so far as a table: the rows that arrived since the last call are
        appended to arrays that double as they fill, and the table is views of them
        (rebuilding or converting every row at every frame made a stream's cost grow with
        its length)."""
        from vxp.observations import Boxes

        n, have = len(self.rows), self.table_rows
        if n > len(self.table):
            size = max(2 * len(self.table), n, 64)
            grown = np.zeros((size, 10))
            grown[:have] = self.table[:have]
            ints = np.full((size, 4), -1, np.int64)  # frame, id (-1), class, line
            ints[:have] = self.ints[:have]
            self.table, self.ints = grown, ints
        if n > have:
            new = np.array(self.rows[have:n], float).reshape(-1, 10)
            self.table[have:n] = new
            self.ints[have:n, 0] = new[:, 0]
            self.ints[have:n, 2:] = new[:, 6:8]
            self.table_rows = n
        a, i = self.table[:n], self.ints[:n]
        return Boxes(i[:, 0], i[:, 1], a[:, 1:5], a[:, 5], i[:, 2], i[:, 3])

    def push(self, frame: int, dets) -> list[Hypothesis]:
        """One frame's detections (a Boxes table of that frame); returns newly final hypotheses."""
        start = len(self.rows)
        mode = self.tracker.cfg.confidence
        for k in range(len(dets)):
            c, k_cls = float(dets.conf[k]), int(dets.cls[k])
            self.seen.setdefault(k_cls, []).append(c)
            if mode == "rank":
                # rank among its class seen so far, ties high, as rank_confidence does
                # offline (insertion into a sorted list: a memmove, fast at any length met)
                order = self.ordered.setdefault(k_cls, [])
                bisect.insort_right(order, c)
                rank = bisect.bisect_right(order, c) / len(order)
            else:
                rank = 1.0
            seen_as = self._score(k_cls, c, rank, mode)
            self.rows.append((frame, *dets.box[k], c, int(dets.cls[k]), int(dets.line[k]), seen_as,
                              self._score(k_cls, c, 0.5, "mixture")))
        self.frame = frame
        if len(self.rows) > start:
            table = self._boxes()
            score = self.scores
            low = self.tracker.lowest_score()  # the tracker's own rule
            for c, st in self.states.items():
                mine = np.arange(start, len(self.rows))
                mine = mine[table.cls[mine] == c]
                idx = mine[score[mine] >= low]
                if len(idx):
                    self.next_id = st.step(frame, idx, table, score, self.next_id)
                if c in self.left:
                    used = np.array(st.used_in(frame), np.int64)
                    rest = not_duplicates(table, np.setdiff1d(mine, used), used)
                    if len(rest):
                        self.next_id = self.left[c].step(frame, rest, table, score, self.next_id)
        if frame % self.step == 0:
            return self._explain(final=False)
        return []

    def _tracklets(self, whole: bool = False) -> list[Tracklet]:
        """The tracker's tracklets so far (``whole``; else those the next window can need),
        cut as the offline pipeline cuts them (with ids that stay stable as the stream
        grows); the tracker's own links become the prior."""
        from vxp.cuts import split_tracklets

        def tracks(since=None):
            return sorted(self._tracks(since), key=lambda t: t.id)

        if whole:
            tl = tracks()
        else:
            # the window looks no further back than the longest link: older tracks matter
            # only where they overlap a recent one (a cut where they met), so the work per
            # step does not grow with the stream
            recent = tracks(self.boundary - self.fcfg.longest_gap)
            tl = tracks(min((t.start for t in recent), default=self.frame))
        tl = self._join_ends(tl, whole)
        tl, self.committer.prior = split_tracklets(tl, **self.fcfg.cuts, stable_ids=True,
                                                   until=None if self.done else self.frame)
        return tl

    def _join_ends(self, tl: list[Tracklet], whole: bool = False) -> list[Tracklet]:
        """Join leftover tracks to the confirmed tracks they lead into or follow on from, as
        the offline tracker does (``vxp.tracking.extend_ends``), once and for good: only
        leftovers none of whose frames is final yet, never after a track that may still go
        on or whose end is final. A joined chain is one tracklet from then on, with the id
        of its first member: no final hypothesis names the ids that go (a track whose start
        is not final yet, a leftover with no final frame), and those of the pieces that
        stay do not change (a chain only grows at its start by leftovers that are over).
        Chains the window no longer reaches are set aside (``whole``: every chain), so that
        the work per step does not grow with the stream."""
        from vxp.tracking import extend_ends

        if not self.left:
            return tl
        cfg = self.tracker.cfg
        by_id = {t.id: t for t in tl}
        if not whole:
            for key in [k for k, ids in self.chains.items() if not any(i in by_id for i in ids)]:
                self.retired[key] = self.chains.pop(key)
        for ids in self.chains.values():
            for i in ids:
                if i in by_id:
                    self.members[i] = by_id[i]
        # tracks that may still go on (one not stepped since it was lost too long is over)
        live = {t.id for st in (*self.states.values(), *self.left.values()) for t in st.live
                if self.frame - t.frames[-1] <= cfg.max_lost}
        chains = {**self.retired, **self.chains} if whole else dict(self.chains)
        for t in tl:
            if not t.unsure and t.confirmed and t.id not in self.in_chain:
                chains[t.id] = [t.id]
        tracks, key_of, no_after = self._chained(chains, by_id, live)
        free = [t for t in tl if t.unsure and t.id not in self.in_chain and t.start >= self.boundary
                and t.id not in self.final_tracks]
        # nothing joins before a track whose pieces a final hypothesis names (their ids would
        # change), nor before a leftover that may go on
        no_before = {id(t) for t in tracks if chains[key_of[id(t)]][0] in self.final_tracks}
        no_after |= {id(u) for u in free if u.id in live}
        record: list = []
        extend_ends(tracks, free, self.tracker._cost, cfg.low_gate, cfg.max_lost, no_after, record,
                    no_before)
        for t, u, before in record:
            key = key_of[id(t)]
            ids = self.chains.setdefault(key, self.retired.pop(key, []) or list(chains[key]))
            if before:
                ids.insert(0, u.id)
            else:
                ids.append(u.id)
            self.in_chain.update(ids)
            self.members.update({i: by_id[i] for i in ids if i in by_id})
        out = [t for t in tl if t.id not in self.in_chain]
        for t in tracks:
            ids = self.chains.get(key_of[id(t)]) or self.retired.get(key_of[id(t)], [])
            if ids:  # (a track joined to nothing is in out as it is)
                out.append(replace(t, id=ids[0], unsure=False, confirmed=True))
        return sorted(out, key=lambda t: t.id)

    def _chained(self, chains: dict[int, list[int]], by_id: dict[int, Tracklet], live: set[int]):
        """Each chain the window reaches as one tracklet (a copy); the chain each is of (by
        ``id()``), and those nothing may join after (``extend_ends``' ``no_after``)."""
        from vxp.tracking import join_into

        tracks, key_of, no_after = [], {}, set()
        for key, ids in chains.items():
            if not any(i in by_id for i in ids):
                continue
            parts = [self.members[i] if i in self.members else by_id[i] for i in ids]
            t = replace(parts[0])
            for u in parts[1:]:
                join_into(t, t, u)
            tracks.append(t)
            key_of[id(t)] = key
            if ids[-1] in live or t.end < self.boundary:
                no_after.add(id(t))
        return tracks, key_of, no_after

    def _tracks(self, since: int | None = None) -> list[Tracklet]:
        """The tracks of every class so far (``since``: those ending then or later), those
        of the detections the tracks left marked ``unsure``."""
        out = [t for st in self.states.values() for t in st.tracklets(since)]
        for st in self.left.values():
            for t in st.tracklets(since):
                t.unsure = True
                out.append(t)
        return out

    def _estimate(self) -> None:
        """The sequence's estimates (vxp.evidence) from the last ``ESTIMATE_FRAMES`` of the
        stream, made again as the tracker's tracks grow by a quarter or half that many frames
        have passed (each estimate then costs the same however long the stream), and once
        more when the stream ends."""
        from dataclasses import replace

        from vxp.confidence import p_true
        from vxp.evidence import EvidenceConfig, estimate
        from vxp.facts import fresh_shares

        count = sum(st.count() for st in self.states.values())
        # once the stream has ended (finish), what is left is decided on estimates from
        # all of its last frames
        if (self.model is not None and not self.done and count < 1.25 * self.modelled
                and self.frame - self.estimated_at < ESTIMATE_FRAMES // 2):
            return
        n = self.frame
        lo = max(n - ESTIMATE_FRAMES + 1, 1)
        tl = self._tracks(lo)
        boxes = self._boxes()
        k0 = int(np.searchsorted(boxes.frame, lo))  # rows arrive in frame order
        recent = boxes.subset(slice(k0, None))
        # the tracks seen since, their detections counted from there
        tracks = [replace(t, det_index=np.where(t.det_index >= k0, t.det_index - k0, -1))
                  for t in tl]
        self.model = estimate(tracks, recent, lo, n, self.info.width, self.info.height,
                              EvidenceConfig.from_dict(self.domain.evidence),
                              links=lambda ts, m: fresh_shares(ts, self.fcfg, lo, n, m))
        self.modelled, self.estimated_at = count, n
        self.committer.model = self.model
        # P(true | score) of those detections under the latent classes of those tracks (as
        # offline); older ones keep theirs, newer ones the mixture's until the next estimate
        before = np.r_[self.refined[:k0], self.ranks[len(self.refined):k0]]
        self.refined = np.r_[before, p_true(recent, None, tracks)]

    def _explain(self, final: bool) -> list[Hypothesis]:
        tl = self._tracklets()
        if not tl:
            return []
        last = self.frame
        # decide from the first frame not yet final: windows stay delay + step frames long
        a = self.boundary
        self._estimate()
        ranks = self.ranks
        self.committer.conf_rank = np.r_[self.refined, ranks[len(self.refined):]]
        nxt = last + 1 if final else max(last - self.delay + 1, a)
        new = self.committer.window(tl, a, last, last, nxt, {t.id: t for t in tl})
        self.boundary = nxt
        from vxp.cuts import PIECES

        # the tracks a final hypothesis explains or links: a join must leave their pieces be
        # (a link whose gap straddles the boundary is final with its older side)
        self.final_tracks.update(x // PIECES for h in new
                                 for x in [t for _, t in h.explains] + [y for ab in h.links for y in ab])
        return new

    def finish(self) -> tuple[list[Tracklet], WindowedResult]:
        """Explain what is left; the tracklets and the whole explanation."""
        self.done = True
        self._explain(final=True)
        return self._tracklets(whole=True), self.committer.result(time.perf_counter() - self.t0)
