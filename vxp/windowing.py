"""Windowed (incremental) abduction: long videos in overlapping time windows.

Window k explains the track starts and ends inside ``[a_k, b_k + max_gap]`` (``window/2``; the
lookahead beyond ``b_k`` makes hypotheses near the end pay for all they explain). Its facts are
the tracklets near that range (``max_gap`` either side, so every link a decided side may take
is seen) and the hypotheses committed by earlier windows that touch them (``committed/1``,
``committed_explains/3``, ``committed_links/3``, see ``core/hypotheses.lp``). After solving,
every happening hypothesis whose earliest explained side lies before the next window's start
is committed; the rest is decided again by the next window, which sees more of the video.

A fresh ``Control`` per window keeps grounding and memory bounded by the window, not the
video. One window covering the video is exactly the global program (plus the trace ``#show``s).

Merging relies on the interface convention of ``encodings/README.md``: a hypothesis term is
spelled like the atom the module shows for it (``enters(left,3,17)``), so the explanation is
the committed hypotheses, ``same_object`` from their links, and the other shown atoms (complex
events, part-whole beliefs) of each window, taken from the window that committed the tracks
they mention.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, fields

import clingo

from vxp.abduction import SolveResult, SolverConfig, solve
from vxp.facts import FactConfig, make_facts
from vxp.observations import SeqInfo
from vxp.tracking import Tracklet

TRACE = """
#show happens/1.
#show explains(E,S,T) : happens(E), explains(E,S,T).
#show links(E,A,B) : happens(E), links(E,A,B).
"""


@dataclass
class WindowConfig:
    """Window sizes (domain YAML ``window:``), in frames; length 0 means one global window."""

    length: int = 300
    overlap: int = 100

    @classmethod
    def from_dict(cls, d: dict) -> "WindowConfig":
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise KeyError(sorted(unknown)[0])
        return cls(**d)


@dataclass
class Hypothesis:
    term: clingo.Symbol
    explains: list[tuple[str, int]] = field(default_factory=list)
    links: list[tuple[int, int]] = field(default_factory=list)


@dataclass
class WindowedResult:
    atoms: list[clingo.Symbol]
    windows: list[dict]
    proven_optimal: bool
    optimal_models: int
    capped: bool
    cost: list[int]
    timing: dict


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


def _side_time(tr: dict[int, Tracklet], side: str, trk: int) -> int:
    t = tr[trk]
    return t.start if side == "start" else t.end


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


def solve_windowed(tracklets: list[Tracklet], info: SeqInfo, modules, constants: dict,
                   fcfg: FactConfig, scfg: SolverConfig, wcfg: WindowConfig,
                   conf_rank=None, class_names=None, clingo_args=None,
                   first: int = 1, last: int | None = None, progress=None,
                   prior: list[tuple[int, int]] | None = None) -> WindowedResult:
    """Explain the tracklets window by window; see the module docstring."""
    last = info.length if last is None else last
    by_id = {t.id: t for t in tracklets}
    spans = windows(first, last, wcfg)
    if len(spans) > 1 and wcfg.overlap < fcfg.max_gap:
        from vxp.errors import warn

        warn(f"window overlap {wcfg.overlap} is shorter than the longest link (max_gap "
             f"{fcfg.max_gap}): links across window ends may be missed")
    committed: list[Hypothesis] = []
    done_terms: set[str] = set()
    pending: dict[str, tuple[clingo.Symbol, set[int]]] = {}
    infos = []
    proven, n_models, capped, cost = True, None, False, 0
    t0 = time.perf_counter()
    for k, (a, b) in enumerate(spans):
        nxt = spans[k + 1][0] if k + 1 < len(spans) else last + 1
        # receding horizon: explain up to max_gap beyond the window too (so that a hypothesis
        # near the window's end pays for both the sides it explains), commit only the front
        horizon = min(b + fcfg.max_gap, last)
        lo, hi = a - fcfg.max_gap, horizon + fcfg.max_gap
        sub = [t for t in tracklets if t.end >= lo and t.start <= hi]
        ids = {t.id for t in sub}
        facts = make_facts(sub, info, fcfg, conf_rank, class_names, first, last,
                           window=(a, horizon), extra=_committed_facts(committed, ids), prior=prior)
        res: SolveResult = solve(modules, facts.text + TRACE, constants, scfg, clingo_args)
        if not res.satisfiable:
            return _unsat(res, a, b)
        if res.best is None:
            from vxp.errors import VxpError

            raise VxpError(f"the solver found no explanation of frames {a}-{b} within its time "
                           f"limit of {scfg.time_limit:g}s; raise --time-limit")
        hyps: dict[str, Hypothesis] = {}
        shown = []
        for s in res.best.symbols:
            if s.name == "happens" and len(s.arguments) == 1:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0]))
            elif s.name == "explains" and len(s.arguments) == 3:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0])).explains.append(
                    (s.arguments[1].name, s.arguments[2].number))
            elif s.name == "links" and len(s.arguments) == 3:
                hyps.setdefault(str(s.arguments[0]), Hypothesis(s.arguments[0])).links.append(
                    (s.arguments[1].number, s.arguments[2].number))
            else:
                shown.append(s)
        new = 0
        for key, h in hyps.items():
            if key in done_terms:
                continue
            times = [_side_time(by_id, side, trk) for side, trk in h.explains if trk in by_id]
            if not times or min(times) < nxt:
                committed.append(h)
                done_terms.add(key)
                new += 1
        # other shown atoms (complex events, part-whole beliefs): an atom of the previous
        # window stands unless this window saw all the tracks it names and dropped it
        derived = {str(s): s for s in shown if str(s) not in hyps and s.name != "same_object"}
        for key, (sym, tracks) in list(pending.items()):
            if key not in derived and tracks <= ids:
                del pending[key]
        for key, sym in derived.items():
            pending[key] = (sym, {x.number for x in sym.arguments
                                  if x.type == clingo.SymbolType.Number and x.number in by_id})
        proven &= res.proven_optimal
        n_models = res.optimal_models if n_models is None else min(n_models, res.optimal_models)
        capped |= res.capped
        cost += res.best.cost[0] if res.best.cost else 0
        infos.append({"window": [a, b], "tracks": len(sub), "committed": new,
                      "ground": res.timing["ground"], "solve": res.timing["total"],
                      "rules": res.stats.get("rules"), "proven_optimal": res.proven_optimal})
        if progress:
            progress(k + 1, len(spans), b)
    atoms = [h.term for h in committed]
    atoms += [clingo.Function("same_object", [clingo.Number(x), clingo.Number(y)])
              for h in committed for x, y in h.links]
    known = {str(x) for x in atoms}
    atoms += [sym for key, (sym, _) in pending.items() if key not in known]
    atoms = sorted(set(atoms))
    total = time.perf_counter() - t0
    return WindowedResult(atoms, infos, proven, n_models or 0, capped, [cost],
                          {"ground": sum(w["ground"] for w in infos), "first_model": None,
                           "optimum": None, "last_model": None, "total": total})


def _unsat(res: SolveResult, a: int, b: int):
    from vxp.errors import VxpError

    where = ", ".join(f"{s} of track {t}" for t, s in res.unexplained[:20])
    raise VxpError(f"no explanation exists for the window of frames {a}-{b}"
                   + (f"; nothing can explain the {where}" if where else ""))
