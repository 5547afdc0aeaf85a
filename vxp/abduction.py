"""Stage 4: Σ_abd, abduction with clingo.

Assembles a domain's encoding modules with the observation facts, grounds, optimises and
enumerates the optimal models (optN semantics: only models with proven optimality are
counted, up to a cap). A time limit cancels the search and keeps the best model so far,
flagged as not proven optimal. An unsatisfiable program is diagnosed: the persistence
constraint is relaxed (``#program relax``) to name the starts and ends nothing could explain.
"""

from __future__ import annotations

import logging
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clingo

try:
    import resource
except ImportError:  # not on Windows: no memory budget there
    resource = None  # type: ignore[assignment]

from vxp.errors import VxpError
from vxp.settings import Settings


@dataclass
class SolverConfig(Settings):
    """Solver settings (domain YAML ``solver:``).

    The search is decided by deterministic budgets (clasp's conflict counts), so the same
    input gives the same explanation on an idle and on a busy machine; the wall-clock limit
    is only a guard, and when it fires the result says so (``SolveResult.stopped_by``)."""

    #: cap on enumerated optimal models (0: all) of a video solved in one window; a window of
    #: a longer one stops at its first (``vxp.windowing``)
    max_models: int = 20
    #: conflicts of plain core-guided search (clasp ``usc``); unfinished, it goes on
    #: stratified (``usc,stratify``: cores of the heaviest costs first), which is dearer on
    #: easy problems and faster on a window full of leftovers (Venice-2's first window:
    #: proven in 2.3k conflicts, 0.9 s, going on after 300 plain ones; 22k, 3.9 s, after 1000)
    plain_conflicts: int = 300
    #: conflicts of the stratified stage; unfinished, its cores are then also shrunk
    #: (``--opt-usc-shrink=min``), many times faster on crowded windows (a MOT17-13 window:
    #: unproven after 59k conflicts plain, proven in 4.6k shrunk)
    stratified_conflicts: int = 20000
    #: conflicts of the whole search (all stages); then the best model so far, unproven
    conflicts: int = 400000
    time_limit: float = 600.0  #: seconds: a last guard against a runaway search
    #: megabytes grounding may add to the process; beyond, a clear error instead of a
    #: machine brought to its knees (0: no limit)
    memory_mb: int = 8000


@dataclass
class Model:
    atoms: list[str]
    symbols: list[clingo.Symbol]
    cost: list[int]
    number: int


@dataclass
class SolveResult:
    """What the solver found: the optimal models (up to the cap) and how long it took."""

    models: list[Model]
    optimal_models: int
    proven_optimal: bool
    capped: bool
    satisfiable: bool
    timing: dict[str, float | None]
    stats: dict = field(default_factory=dict)
    unexplained: list[tuple[int, str]] = field(default_factory=list)
    #: why the search ended: "exhausted" (all optimal models found), "models" (the cap),
    #: "conflicts" (the deterministic budget) or "time" (the wall-clock guard fired)
    stopped_by: str = "exhausted"
    messages: list[str] = field(default_factory=list)  #: clingo's notes while grounding

    @property
    def best(self) -> Model | None:
        return self.models[0] if self.models else None


class _Log:
    """Collects clingo's messages so that errors can name file and line."""

    def __init__(self):
        self.messages: list[str] = []
        self.notes: list[str] = []  # every message, infos too (undefined atoms)

    def __call__(self, code, message):
        self.notes.append(message.strip())
        if code in (clingo.MessageCode.RuntimeError, clingo.MessageCode.OperationUndefined) \
                or "error" in message:
            self.messages.append(message.strip())


def _control(args: list[str], log: _Log) -> clingo.Control:
    try:
        return clingo.Control(args, logger=log, message_limit=100)
    except RuntimeError as e:
        raise VxpError(f"bad clingo option: {e}") from None


def _load(ctl: clingo.Control, modules: list[Path], facts: str, log: _Log) -> None:
    try:
        for m in modules:
            ctl.load(str(m))
        ctl.add("base", [], facts)
    except RuntimeError:
        raise VxpError(_whole(log, "syntax error in an encoding") + " (clingo)") from None


@contextmanager
def _memory_budget(mb: int):
    """Let what runs inside add at most ``mb`` megabytes of address space to the process
    (``RLIMIT_AS``, restored after): clingo's allocations beyond raise MemoryError."""
    if mb <= 0 or resource is None:
        yield
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    try:
        with open("/proc/self/statm") as fh:
            size = int(fh.read().split()[0]) * resource.getpagesize()
    except OSError:
        yield
        return
    limit = size + mb * 2**20
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    if soft != resource.RLIM_INFINITY:
        limit = min(limit, soft)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def _ground(ctl: clingo.Control, parts, log: _Log, memory_mb: int = 0, what: str = "") -> None:
    try:
        with _memory_budget(memory_mb):
            ctl.ground(parts)
    except MemoryError:
        raise VxpError(f"grounding {what or 'the encodings'} needed more than the memory budget of "
                       f"{memory_mb} MB (solver.memory_mb): an encoding grounds too large for "
                       "these facts (a rule joining too much, or a bound missing)") from None
    except RuntimeError:
        raise VxpError(_whole(log, "grounding failed") + " (clingo, while grounding)") from None


def _whole(log: _Log, default: str) -> str:
    """clingo's error messages, whole (notes such as "'X' is unsafe" included)."""
    if not log.messages:
        return default
    text = "\n".join(log.messages).replace(": error: ", ": ", 1)
    return "\n  ".join(line.strip() for line in text.splitlines() if line.strip())


RELAX = """
#program relax.
relaxed.
%*! violated(Trk,Side)
Diagnosis only: the start or end of Trk that no hypothesis explains.
*%
violated(Trk,S) :- needs(Trk,S), not 1 { happens(E) : explains(E,S,Trk) } 1.
:~ violated(Trk,S). [1@100,Trk,S]
#show violated/2.
"""


def _args(cfg: SolverConfig, constants, clingo_args) -> list[str]:
    """clingo's command line for vxp's search; the user's clingo options win over vxp's."""
    user = list(clingo_args or [])
    given = {a.split("=", 1)[0] for a in user if a.startswith("--")}
    args = [a for a in ("--opt-mode=optN", "--opt-strategy=usc", "--parallel-mode=1")
            if a.split("=", 1)[0] not in given]
    if not any(a.lstrip("-").isdigit() or a.startswith(("-n", "--models")) for a in user):
        args.append("0")
    return args + _const_args(constants) + user


#: conflicts of the last stage, branch-and-bound, run only when no stage found any model
FALLBACK_CONFLICTS = 20000
#: seconds between checks of the wall-clock guard and of Ctrl-C while clasp searches
POLL = 0.1


def _run(ctl: clingo.Control, on_model, budget: int, deadline: float):
    """One solve call within ``budget`` conflicts, polled so that Ctrl-C and the wall-clock
    guard (``deadline``, a perf_counter time) are honoured within ``POLL`` seconds; returns
    (clingo's result, whether the guard fired)."""
    solve_conf: Any = ctl.configuration.solve  # clingo's stubs: str | Configuration | None
    solve_conf.solve_limit = str(max(budget, 1))
    timed_out = False
    with ctl.solve(on_model=on_model, async_=True) as handle:
        while not handle.wait(POLL):
            if time.perf_counter() > deadline:
                handle.cancel()
                timed_out = True
                break
        res = handle.get()
    return res, timed_out


def _stages(cfg: SolverConfig, staged: bool) -> list[tuple[str | None, str | None, int]]:
    """The search's stages (strategy, shrink, conflicts), each going on from the last's
    learnt nogoods; one stage as the user's options say where they choose (``staged``
    False)."""
    if not staged:
        return [(None, None, cfg.conflicts)]
    plain = min(cfg.plain_conflicts, cfg.conflicts)
    strat = min(cfg.stratified_conflicts, cfg.conflicts - plain)
    stages = [(None, "no", plain), ("usc,stratify", "no", strat),
              ("usc,stratify", "min", cfg.conflicts - plain - strat)]
    return [s for s in stages if s[2] > 0]


def _search(ctl: clingo.Control, cfg: SolverConfig, t0: float, t_ground: float) -> SolveResult:
    """Optimise and enumerate on a grounded Control, in stages decided by conflict budgets.

    Stage 1 is plain core-guided search; if it ends its budget without a proven optimum,
    stage 2 stratifies it and stage 3 also shrinks the cores (learnt nogoods are kept on the
    Control) for the rest of ``cfg.conflicts``. A stage ends with the optimum proven, the model cap, its budget or the
    wall-clock guard; only the last depends on the machine's speed, and it is reported."""
    models: list[Model] = []
    seen_first: list[float] = []
    t_opt: list[float] = []
    best_so_far: list[Model] = []

    def on_model(m: clingo.Model) -> bool:
        now = time.perf_counter() - t0
        if not seen_first:
            seen_first.append(now)
        syms = list(m.symbols(shown=True))
        model = Model(sorted(str(s) for s in syms), syms, list(m.cost), m.number)
        # a model of a program with nothing to minimise (no tracks: an empty video or window)
        # is optimal, although clasp does not say so
        if m.optimality_proven or not m.cost:
            if not t_opt:
                t_opt.append(now)
            models.append(model)
            if cfg.max_models and len(models) >= cfg.max_models:
                return False
        else:
            best_so_far[:] = [model]
        return True

    conf: Any = ctl.configuration  # clingo's stubs type its groups as str | Configuration | None
    user_shrink = str(conf.solver.opt_usc_shrink) not in ("", "no", "0")
    core = str(conf.solver.opt_strategy).startswith("usc")
    stages = _stages(cfg, core and not user_shrink and "stratify" not in str(conf.solver.opt_strategy))
    stopped_by = "conflicts"
    used = 0
    res = None
    for strategy, shrink, budget in stages:
        if strategy is not None:
            conf.solver.opt_strategy = strategy
        if shrink is not None:
            conf.solver.opt_usc_shrink = shrink
        models.clear()  # a stage enumerates afresh; only the last stage's models count
        res, timed_out = _run(ctl, on_model, budget, t0 + cfg.time_limit)
        used += int(ctl.statistics["solving"]["solvers"]["conflicts"])
        if timed_out:
            stopped_by = "time"
            break
        if res.exhausted:
            stopped_by = "exhausted"
            break
        if models and cfg.max_models and len(models) >= cfg.max_models:
            stopped_by = "models"
            break
        if models:  # the optimum is proven, its enumeration ran out of budget
            break
    if not models and not best_so_far and stopped_by == "conflicts" and core:
        # no model at all within the budget: branch-and-bound finds one at once (unproven),
        # so a hard problem still gets the best explanation its budget allows
        conf.solver.opt_strategy = "bb"
        res, timed_out = _run(ctl, on_model, max(cfg.conflicts, FALLBACK_CONFLICTS),
                              t0 + cfg.time_limit)
        used += int(ctl.statistics["solving"]["solvers"]["conflicts"])
        stopped_by = "time" if timed_out else "exhausted" if res.exhausted else stopped_by
    t_total = time.perf_counter() - t0
    capped = stopped_by != "exhausted" and bool(models)
    stats = ctl.statistics
    proven = bool(models)
    if not models and best_so_far:
        models = best_so_far
    timing = {"ground": t_ground, "first_model": seen_first[0] if seen_first else None,
              "optimum": t_opt[0] if t_opt else None,
              "last_model": (t_total if not capped else None), "total": t_total}
    return SolveResult(models=models, optimal_models=len(models) if proven else 0,
                       proven_optimal=proven, capped=capped,
                       satisfiable=bool(models) or not (res and res.unsatisfiable),
                       timing=timing, stopped_by=stopped_by,
                       stats={"rules": int(stats["problem"]["lpStep"]["rules"]),
                              "atoms": int(stats["problem"]["lpStep"]["atoms"]),
                              "choices": int(stats["solving"]["solvers"]["choices"]),
                              "conflicts": used})


def solve(modules: list[Path], facts: str, constants: dict[str, int] | None = None,
          config: SolverConfig | None = None, clingo_args: list[str] | None = None) -> SolveResult:
    """Ground and solve; enumerate optimal models up to ``config.max_models``."""
    cfg = config or SolverConfig()
    args = _args(cfg, constants, clingo_args)
    log = _Log()
    t0 = time.perf_counter()
    ctl = _control(args, log)
    _load(ctl, modules, facts, log)
    _ground(ctl, [("base", [])], log, cfg.memory_mb,
            f"{len(modules)} modules ({', '.join(Path(m).stem for m in modules[-3:])}, ...) "
            f"with {facts.count(chr(10))} lines of facts")
    out = _search(ctl, cfg, t0, time.perf_counter() - t0)
    out.messages = log.notes
    _warn_encoding_notes(log.notes, modules)
    if not out.satisfiable:
        out.unexplained = diagnose(modules, facts, constants, clingo_args)
    return out


_warned: set[str] = set()


def _warn_encoding_notes(notes: list[str], modules: list[Path]) -> None:
    """clingo's notes on the encodings themselves (an atom no rule defines: a misspelt
    predicate; a variable that is global where it looks local), whole, as warnings: once
    per note and process (windows solve the same encodings many times)."""
    files = {str(m) for m in modules}
    for n in notes:
        if n.split(":", 1)[0] in files and n not in _warned:
            _warned.add(n)
            logging.getLogger("vxp").warning("%s (clingo)", n.replace("\n", " "))


def require_model(res: SolveResult, where: str = "") -> Model:
    """The best model, or the one-line reason why there is none (``where``: e.g. a window)."""
    if not res.satisfiable:
        what = ", ".join(f"{s} of track {t}" for t, s in res.unexplained[:20])
        raise VxpError(f"no explanation exists{where}: the encodings forbid every explanation"
                       + (f"; nothing can explain the {what}" if what else
                          " (even with persistence relaxed)"))
    if res.best is None:
        why = ("the wall-clock guard (solver.time_limit)" if res.stopped_by == "time" else
               "its conflict budget (solver.conflicts)")
        raise VxpError(f"the solver found no explanation{where} within {why}; raise it "
                       "(--conflicts, --time-limit)")
    return res.best


def _const_args(constants: dict[str, int] | None) -> list[str]:
    return [a for k, v in (constants or {}).items() for a in ("-c", f"{k}={v}")]


def diagnose(modules: list[Path], facts: str, constants: dict[str, int] | None,
             clingo_args: list[str] | None = None) -> list[tuple[int, str]]:
    """Which starts and ends cannot be explained: solve again with persistence relaxed."""
    log = _Log()
    ctl = _control(_const_args(constants) + list(clingo_args or []), log)
    _load(ctl, modules, facts + RELAX, log)
    _ground(ctl, [("base", []), ("relax", [])], log)
    found: list[tuple[int, str]] = []

    def on_model(m):
        found[:] = [(s.arguments[0].number, str(s.arguments[1])) for s in m.symbols(shown=True)
                    if s.name == "violated" and len(s.arguments) == 2]

    _run(ctl, on_model, SolverConfig.conflicts, time.perf_counter() + SolverConfig.time_limit)
    return sorted(found)
