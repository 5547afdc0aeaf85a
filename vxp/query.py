"""Questions over the explanation: commonsense question answering (the paper's QA).

A question is an atom pattern (``passing_behind(O1,O2,T1,T2)``), a ground atom
(``noise(3)``: a yes/no question), a conjunction with comparisons and aggregates
(``occludes(A,B,C,T1,T2), T2-T1 > 10``) or a rule whose head is the answer
(``late(T) :- exits(_,T,F), F > 500.``, or ``busy :- 5 < #count{T: noise(T)}.``). It is
added to the solved program as a rule for a fresh answer predicate, and the answers are
collected over every enumerated optimal model: each answer says in how many of them it holds.

A question is a query, not a program: directives (``#include``, ``#script``, ``#external``,
``#show``, ``#minimize`` ...) and several statements are refused with a clear error, so a
question can neither read files nor run code nor change what is optimal.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from vxp.abduction import SolverConfig, solve
from vxp.errors import VxpError, warn

_VAR = re.compile(r"(?<![\w\"])([A-Z][A-Za-z0-9_']*)")
_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')
_COMMENT = re.compile(r"%[^\n]*")
_DIRECTIVE = re.compile(r"#\s*([a-z]+)")
#: what may appear in a question: aggregates and the arithmetic functions
_ALLOWED = {"count", "sum", "sum+", "min", "max", "inf", "sup", "true", "false"}
_HEAD = re.compile(r"\s*([a-z_][A-Za-z0-9_']*)\s*(\((.*)\))?\s*$", re.S)


@dataclass
class Answers:
    columns: list[str]
    rows: list[tuple[list[str], int]]  # values, number of optimal models it holds in
    models: int

    @property
    def yes_no(self) -> bool:
        return self.columns == ["holds"]

    def table(self) -> str:
        if self.yes_no:  # a ground atom, or a rule without variables in its head
            n = self.rows[0][1] if self.rows else 0
            return f"yes, in {n}/{self.models} optimal explanations" if n else "no"
        head = self.columns + ["holds in"]
        body = [vals + [f"{n}/{self.models}"] for vals, n in self.rows]
        if not body:
            return "no answers"
        w = [max(len(str(r[i])) for r in [head] + body) for i in range(len(head))]
        return "\n".join("  ".join(str(c).ljust(w[i]) for i, c in enumerate(r)) for r in [head] + body)


def _split_args(text: str) -> list[str]:
    """Top-level comma-separated arguments (nested terms kept whole)."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def check_question(question: str) -> str:
    """The question without its final full stop, or a VxpError saying why it is no question."""
    q = question.strip()
    if q.endswith("."):
        q = q[:-1].rstrip()
    if not q:
        raise VxpError("empty question")
    bare = _COMMENT.sub("", _STRING.sub('""', q))
    for name in _DIRECTIVE.findall(bare):
        if name not in _ALLOWED:
            raise VxpError(f"a question cannot hold #{name}: ask with an atom, a conjunction or "
                           "a rule (directives such as #include, #script, #show, #minimize are "
                           "not questions)")
    if re.search(r"\.\s*\S", bare.replace("..", "")):
        raise VxpError("a question is one atom, conjunction or rule, not several statements")
    if re.search(r":~|\{[^}]*\}\s*:-|^\s*:-", bare):
        raise VxpError("a question cannot be a weak constraint, a choice or an integrity "
                       "constraint: ask with an atom, a conjunction or a rule")
    return q


def to_rule(question: str) -> tuple[str, str, list[str]]:
    """The question as (rule text, answer predicate, column names; ["holds"] for yes/no)."""
    q = check_question(question)
    if ":-" in q:
        head, _, body = q.partition(":-")
        m = _HEAD.match(head)
        if not m:
            raise VxpError(f"question rule head {head.strip()!r} is not an atom")
        args = _split_args(m.group(3)) if m.group(3) else []
        # a fresh name, so that the answer never clashes with the encodings' predicates
        pred = f"vxp_answer_{m.group(1)}"
        return f"{pred}{'(' + ','.join(args) + ')' if args else ''} :- {body}.", pred, \
            args or ["holds"]
    variables = []
    for v in _VAR.findall(_STRING.sub("", q)):
        if v not in variables and not v.startswith("_"):
            variables.append(v)
    head = "vxp_answer" + (f"({','.join(variables)})" if variables else "")
    return f"{head} :- {q}.", "vxp_answer", variables or ["holds"]


_MARKER = "% vxp: the question\n"


def _program(facts: str, question: str) -> tuple[str, str, list[str]]:
    rule, pred, cols = to_rule(question)
    arity = 0 if cols == ["holds"] else len(cols)
    return f"{facts}\n{_MARKER}{rule}\n#show {pred}/{arity}.\n", pred, cols


def _warn_undefined(program: str, messages: list[str], what: str) -> None:
    """clingo's notes on the question itself: predicates nothing defines."""
    qline = program[:program.index(_MARKER)].count("\n") + 2
    for msg in messages:
        if f":{qline}:" in msg and "atom does not occur" in msg:
            atom = msg.rsplit(":", 1)[-1].strip()
            warn(f"the question uses {atom}, which {what} (misspelt?)")
            break


def _answers(models: list[list], pred: str, cols: list[str]) -> Answers:
    counts: dict[tuple, int] = {}
    for symbols in models:
        for s in symbols:
            if s.name == pred:
                key = tuple(str(a) for a in s.arguments)
                counts[key] = counts.get(key, 0) + 1
    rows = sorted(((list(k), n) for k, n in counts.items()),
                  key=lambda r: [int(x) if x.lstrip("-").isdigit() else x for x in r[0]])
    return Answers(cols, rows, len(models))


def ask(modules: list[Path], facts: str, question: str, constants: dict[str, int] | None = None,
        config: SolverConfig | None = None) -> Answers:
    program, pred, cols = _program(facts, question)
    try:
        res = solve(modules, program, constants, config or SolverConfig(max_models=20))
    except VxpError as e:
        raise VxpError(f"cannot use the question {question!r}: {e.message}") from None
    _warn_undefined(program, res.messages, "no encoding or fact defines")
    return _answers([m.symbols for m in res.models], pred, cols)


def explained_models(expl: dict) -> list[set[str]]:
    """The shown atoms of each optimal model a saved explanation holds: the chosen one and
    its ``alternatives`` (each given by what it adds and removes)."""
    base = set(expl.get("atoms") or [])
    return [base] + [(base - set(a.get("removed", []))) | set(a.get("added", []))
                     for a in expl.get("alternatives") or []]


def ask_explanation(expl: dict, question: str) -> Answers:
    """Answer over a saved explanation (``vxp solve --explanation E.json``): over exactly the
    explanation ``solve`` chose and the optimal alternatives it kept, windows and all, with
    no solving; the question sees the shown atoms (events and beliefs), not the input facts."""
    return ask_over("", expl, question, "the explanation holds no atom of")


def ask_over(facts: str, expl: dict, question: str,
             what: str = "neither the explanation nor the input facts hold") -> Answers:
    """Answer over the shown atoms of an explanation's optimal models (the chosen one and
    the alternatives it kept), each with ``facts`` (the sequence's input facts, or none)
    beside them: the question is evaluated, not solved for."""
    models = []
    messages: list[str] = []
    program, pred, cols = "", "", ["holds"]
    for atoms in explained_models(expl):
        program, pred, cols = _program(facts + "".join(f"{a}.\n" for a in sorted(atoms)), question)
        try:
            res = solve([], program, None, SolverConfig(max_models=1))
        except VxpError as e:
            raise VxpError(f"cannot use the question {question!r}: {e.message}") from None
        models.append(res.models[0].symbols if res.models else [])
        messages = res.messages
    _warn_undefined(program, messages, what)
    return _answers(models, pred, cols)
