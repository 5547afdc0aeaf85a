"""Stage 4: Σ_abd, abduction with clingo.

Assembles a domain's encoding modules with the observation facts, grounds, optimises and
enumerates the optimal models (optN semantics: only models with proven optimality are
counted, up to a cap). A time limit cancels the search and keeps the best model so far,
flagged as not proven optimal. An unsatisfiable program is diagnosed: the persistence
constraint is relaxed (``#program relax``) to name the starts and ends nothing could explain.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import clingo
import clingo.ast

from vxp.errors import VxpError
from vxp.settings import Settings


@dataclass
class SolverConfig(Settings):
    """Solver settings (domain YAML ``solver:``)."""

    time_limit: float = 60.0  #: seconds; then the best model so far is used
    max_models: int = 20  #: cap on enumerated optimal models (0: all)
    threads: int = 1  #: clingo parallel mode (1: deterministic)
    #: clasp's optimisation strategy; core-guided "usc" proved the optimum of the bundled
    #: TUD-Campus scene in 0.01 s where branch-and-bound ("bb") took 5.2 s
    opt_strategy: str = "usc"
    #: share of the time limit the core-guided search may spend without finding any model;
    #: then it gives way to branch-and-bound, which finds models at once (not proven optimal)
    core_share: float = 0.5
    #: seconds of plain core-guided search before its cores are shrunk (clasp's
    #: --opt-usc-shrink): on windows dumped from crowded scenes, shrinking added 0.2-0.5 s to
    #: easy ones and proved hard ones many times faster (10.9 s -> 0.7 s staged, on the doubled
    #: Venice-2's seam window); "" never shrinks
    shrink: str = "min"
    shrink_after: float = 0.5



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
    timing: dict[str, float]
    stats: dict = field(default_factory=dict)
    unexplained: list[tuple[int, str]] = field(default_factory=list)

    @property
    def best(self) -> Model | None:
        return self.models[0] if self.models else None


class _Log:
    """Collects clingo's messages so that errors can name file and line."""

    def __init__(self):
        self.messages: list[str] = []

    def __call__(self, code, message):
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
        msg = log.messages[0].splitlines()[0] if log.messages else "syntax error in an encoding"
        raise VxpError(msg.replace(": error: ", ": ", 1) + " (clingo)") from None


def _ground(ctl: clingo.Control, parts, log: _Log) -> None:
    try:
        ctl.ground(parts)
    except RuntimeError:
        msg = log.messages[0].splitlines()[0] if log.messages else "grounding failed"
        raise VxpError(msg.replace(": error: ", ": ", 1) + " (clingo, while grounding)") from None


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


def _args(cfg: SolverConfig, constants, clingo_args) -> tuple[SolverConfig, list[str]]:
    """clingo's command line for vxp's search; the user's clingo options win over vxp's."""
    user = list(clingo_args or [])
    given = {a.split("=", 1)[0] for a in user if a.startswith("--")}
    for a in user:
        if a.startswith("--opt-strategy="):
            cfg = SolverConfig(**{**cfg.__dict__, "opt_strategy": a.split("=", 1)[1]})
        if a.startswith("--opt-usc-shrink="):  # the user's shrinking, from the start
            cfg = SolverConfig(**{**cfg.__dict__, "shrink": a.split("=", 1)[1], "shrink_after": 0})
    args = [a for a in ("--opt-mode=optN", f"--parallel-mode={cfg.threads}",
                        f"--opt-strategy={cfg.opt_strategy}") if a.split("=", 1)[0] not in given]
    if not any(a.lstrip("-").isdigit() or a.startswith(("-n", "--models")) for a in user):
        args.append("0")
    return cfg, args + _const_args(constants) + user


def _search(ctl: clingo.Control, cfg: SolverConfig, t0: float, t_ground: float) -> SolveResult:
    """Optimise and enumerate on a grounded Control (time limit, cap, bb fallback)."""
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

    # Stages on one Control (grounding and learnt nogoods are kept): plain core-guided search,
    # then with core shrinking, then branch-and-bound if still no model. A stage only gives
    # way while it has found nothing, so no enumerated model is lost.
    limit = cfg.time_limit
    core = cfg.opt_strategy.startswith("usc")
    if not core:
        stages = [(None, limit)]
    elif cfg.shrink and cfg.shrink_after <= 0:
        stages = [(cfg.shrink, limit * cfg.core_share)]
    elif cfg.shrink and cfg.shrink_after < limit * cfg.core_share:
        stages = [("no", cfg.shrink_after), (cfg.shrink, limit * cfg.core_share)]
    else:
        stages = [("no", limit * cfg.core_share)]
    solver = ctl.configuration.solver
    found = False
    ts = time.perf_counter()  # the limit counts search time, not grounding
    for shrink, until in stages:
        if shrink:
            solver.opt_usc_shrink = shrink
        with ctl.solve(on_model=on_model, async_=True) as handle:
            finished = handle.wait(max(until - (time.perf_counter() - ts), 0.0))
            if not finished and (models or best_so_far):  # a model: use the rest of the limit
                finished = handle.wait(max(limit - (time.perf_counter() - ts), 0.0))
            if not finished:
                handle.cancel()
            res = handle.get()
        found = finished or bool(models or best_so_far)
        if found:
            break
    if core:
        solver.opt_usc_shrink = "no"
    switched = not found and stages[-1][1] < limit
    if switched:  # hard instance for cores: branch-and-bound for the rest of the time
        strategy = solver.opt_strategy
        solver.opt_strategy = "bb"
        with ctl.solve(on_model=on_model, async_=True) as handle:
            if not handle.wait(max(limit - (time.perf_counter() - ts), 0.1)):
                handle.cancel()
            res = handle.get()
        solver.opt_strategy = strategy
    t_total = time.perf_counter() - t0
    capped = bool(cfg.max_models) and len(models) >= cfg.max_models
    stats = ctl.statistics
    proven = bool(models)
    if not models and best_so_far:
        models = best_so_far
    timing = {"ground": t_ground, "first_model": seen_first[0] if seen_first else None,
              "optimum": t_opt[0] if t_opt else None,
              "last_model": (t_total if not capped else None), "total": t_total}
    if switched:
        from vxp.errors import warn

        warn(f"core-guided optimisation found no model in {limit * cfg.core_share:.1f}s; switched to "
             "branch-and-bound" + ("" if proven else " (best model found is not proven optimal)"))
    return SolveResult(models=models, optimal_models=len(models) if proven else 0,
                       proven_optimal=proven, capped=capped,
                       satisfiable=bool(models) or not res.unsatisfiable, timing=timing,
                       stats={"rules": int(stats["problem"]["lpStep"]["rules"]),
                              "atoms": int(stats["problem"]["lpStep"]["atoms"]),
                              "choices": int(stats["solving"]["solvers"]["choices"]),
                              "conflicts": int(stats["solving"]["solvers"]["conflicts"])})


def solve(modules: list[Path], facts: str, constants: dict[str, int] | None = None,
          config: SolverConfig | None = None, clingo_args: list[str] | None = None) -> SolveResult:
    """Ground and solve; enumerate optimal models up to ``config.max_models``."""
    cfg, args = _args(config or SolverConfig(), constants, clingo_args)
    log = _Log()
    t0 = time.perf_counter()
    ctl = _control(args, log)
    _load(ctl, modules, facts, log)
    _ground(ctl, [("base", [])], log)
    out = _search(ctl, cfg, t0, time.perf_counter() - t0)
    if not out.satisfiable:
        out.unexplained = diagnose(modules, facts, constants, clingo_args)
    return out


class _Windowed(clingo.ast.Transformer):
    """Gives every atom of an encoding the window number ``w`` as its first argument."""

    def visit_SymbolicAtom(self, atom):
        return clingo.ast.SymbolicAtom(self._term(atom.symbol))

    def _term(self, sym):
        T = clingo.ast.ASTType
        if sym.ast_type == T.Function and sym.name:
            return clingo.ast.Function(sym.location, sym.name, [_W(sym.location), *sym.arguments],
                                       sym.external)
        if sym.ast_type == T.Pool:  # p(a;b) is parsed as the pool p(a);p(b)
            return clingo.ast.Pool(sym.location, [self._term(x) for x in sym.arguments])
        if sym.ast_type == T.UnaryOperation:  # classical negation -p(X)
            return clingo.ast.UnaryOperation(sym.location, sym.operator_type,
                                             self._term(sym.argument))
        raise VxpError(f"{sym.location.begin.filename}:{sym.location.begin.line}: atom {sym} "
                       "cannot be given a window argument for multi-shot solving")


def _W(loc):
    return clingo.ast.Function(loc, "w", [], False)


def _active(loc):
    return clingo.ast.Literal(loc, clingo.ast.Sign.NoSign, clingo.ast.SymbolicAtom(
        clingo.ast.Function(loc, "active", [_W(loc)], False)))


_FACT_START = re.compile(r"(^|\. )([a-z_]\w*)(\(|\.)", re.M)


class MultiShotSolver:
    """Windowed abduction on one Control (multi-shot solving), the alternative to a fresh
    Control per window that issue 7 asks to measure (``benchmarks/bench_commit.py``).

    The encodings are parsed once into a part ``window(w)`` whose every atom carries the
    window number, so the windows' atoms never clash; each window adds its facts (committed
    decisions included) as a part of their own, grounds both for its number, and solves with
    the external ``active(w)`` true; then ``active(w)`` is released, which switches the
    window's choices, constraints and weak constraints off for good. vxp does not use it by
    default: it was slower (see the benchmark and README).
    """

    def __init__(self, modules: list[Path], constants: dict[str, int] | None = None,
                 config: SolverConfig | None = None, clingo_args: list[str] | None = None,
                 extra: str = ""):
        self.cfg, args = _args(config or SolverConfig(), constants, clingo_args)
        self.modules, self.constants, self.clingo_args = modules, constants, clingo_args
        self.log = _Log()
        self.ctl = _control(args, self.log)
        self.k = 0
        tr = _Windowed()
        with clingo.ast.ProgramBuilder(self.ctl) as b:
            def add(st):
                T, loc = clingo.ast.ASTType, st.location
                if st.ast_type == T.Program:
                    st = clingo.ast.Program(loc, "window", [clingo.ast.Id(loc, "w")])
                elif st.ast_type == T.Rule:
                    st = tr(st)
                    if st.head.ast_type != T.Literal or st.head.atom.ast_type == T.BooleanConstant:
                        st.body = [*st.body, _active(loc)]  # choices and constraints
                elif st.ast_type == T.Minimize:
                    st = tr(st)
                    st.terms = [*st.terms, _W(loc)]
                    st.body = [*st.body, _active(loc)]
                elif st.ast_type == T.ShowSignature:
                    if not st.name:
                        b.add(st)
                        return
                    # #show p/n. becomes #show p(X1..Xn) : p(w,X1..Xn), active(w).
                    xs = [clingo.ast.Variable(loc, f"X{i}") for i in range(st.arity)]
                    atom = clingo.ast.Literal(loc, clingo.ast.Sign.NoSign, clingo.ast.SymbolicAtom(
                        clingo.ast.Function(loc, st.name, [_W(loc), *xs], False)))
                    st = clingo.ast.ShowTerm(loc, clingo.ast.Function(loc, st.name, xs, False),
                                             [atom, _active(loc)])
                elif st.ast_type == T.ShowTerm:
                    st = tr(st)
                    st.body = [*st.body, _active(loc)]
                elif st.ast_type == T.Defined:
                    st = clingo.ast.Defined(loc, st.name, st.arity + 1, st.positive)
                b.add(st)

            clingo.ast.parse_files([str(m) for m in modules], add)
            clingo.ast.parse_string("#program window(w). #external active(w). #show.\n" + extra, add)

    def solve(self, facts: str) -> SolveResult:
        """One window: its facts (vxp's own fact text, one or more facts a line), grounded and
        solved on the Control."""
        self.k += 1
        k = self.k
        t0 = time.perf_counter()
        part = f"data{k}"
        # p(a,b). -> p(k,a,b).   q. -> q(k).
        text = _FACT_START.sub(lambda m: f"{m[1]}{m[2]}({k}," if m[3] == "(" else
                               f"{m[1]}{m[2]}({k}).", facts)
        try:
            self.ctl.add(part, [], text)
        except RuntimeError:
            raise VxpError("bad facts for multi-shot solving (clingo)") from None
        _ground(self.ctl, [("window", [clingo.Number(k)]), (part, [])], self.log)
        active = clingo.Function("active", [clingo.Number(k)])
        self.ctl.assign_external(active, True)
        out = _search(self.ctl, self.cfg, t0, time.perf_counter() - t0)
        self.ctl.release_external(active)
        if not out.satisfiable:
            out.unexplained = diagnose(self.modules, facts, self.constants, self.clingo_args)
        return out


def require_model(res: SolveResult, time_limit: float, where: str = "") -> Model:
    """The best model, or the one-line reason why there is none (``where``: e.g. a window)."""
    if not res.satisfiable:
        what = ", ".join(f"{s} of track {t}" for t, s in res.unexplained[:20])
        raise VxpError(f"no explanation exists{where}: the encodings forbid every explanation"
                       + (f"; nothing can explain the {what}" if what else
                          " (even with persistence relaxed)"))
    if res.best is None:
        raise VxpError(f"the solver found no explanation{where} within its time limit of "
                       f"{time_limit:g}s; raise --time-limit")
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

    with ctl.solve(on_model=on_model, async_=True) as h:
        if not h.wait(30):
            h.cancel()
        h.get()
    return sorted(found)
