"""Questions over the explanation: commonsense question answering (the paper's QA).

A question is an atom pattern (``passing_behind(O1,O2,T1,T2)``), a conjunction with
comparisons (``occludes(A,B,C,T1,T2), T2-T1 > 10``) or a rule whose head is the answer
(``late(T) :- exits(_,T,F), F > 500.``). It is added to the solved program as a rule for a
fresh answer predicate, and the answers are collected over every enumerated optimal model:
each answer says in how many of them it holds.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from vxp.abduction import SolverConfig, solve
from vxp.errors import VxpError

_VAR = re.compile(r"(?<![\w\"])([A-Z][A-Za-z0-9_']*)")
_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')


@dataclass
class Answers:
    columns: list[str]
    rows: list[tuple[list[str], int]]  # values, number of optimal models it holds in
    models: int

    def table(self) -> str:
        head = self.columns + ["holds in"]
        body = [vals + [f"{n}/{self.models}"] for vals, n in self.rows]
        if not body:
            return "no answers"
        w = [max(len(str(r[i])) for r in [head] + body) for i in range(len(head))]
        return "\n".join("  ".join(str(c).ljust(w[i]) for i, c in enumerate(r)) for r in [head] + body)


def to_rule(question: str) -> tuple[str, str, list[str]]:
    """The question as (rule text, answer predicate, column names)."""
    q = question.strip().rstrip(".")
    if not q:
        raise VxpError("empty question")
    if ":-" in q:
        head, _, _body = q.partition(":-")
        m = re.match(r"\s*([a-z_][A-Za-z0-9_]*)\s*(\((.*)\))?\s*$", head)
        if not m:
            raise VxpError(f"question rule head {head.strip()!r} is not an atom")
        args = [a.strip() for a in m.group(3).split(",")] if m.group(3) else []
        return q + ".", m.group(1), args or ["holds"]
    variables = []
    for v in _VAR.findall(_STRING.sub("", q)):
        if v not in variables and not v.startswith("_"):
            variables.append(v)
    head = "vxp_answer" + (f"({','.join(variables)})" if variables else "")
    return f"{head} :- {q}.", "vxp_answer", variables or ["holds"]


def ask(modules: list[Path], facts: str, question: str, constants: dict[str, int] | None = None,
        config: SolverConfig | None = None) -> Answers:
    rule, pred, cols = to_rule(question)
    program = f"{facts}\n{rule}\n#show {pred}/{len(cols) if cols != ['holds'] else 0}.\n"
    try:
        res = solve(modules, program, constants, config or SolverConfig(max_models=20))
    except VxpError as e:
        raise VxpError(f"cannot use the question {question!r}: {e.message}") from None
    counts: dict[tuple, int] = {}
    for m in res.models:
        for s in m.symbols:
            if s.name == pred:
                key = tuple(str(a) for a in s.arguments)
                counts[key] = counts.get(key, 0) + 1
    rows = sorted(([list(k), n] for k, n in counts.items()),
                  key=lambda r: [int(x) if x.lstrip("-").isdigit() else x for x in r[0]])
    return Answers(cols, [(r[0], r[1]) for r in rows], len(res.models))
