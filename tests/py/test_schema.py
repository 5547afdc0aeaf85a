"""The generated observation facts unify with the clorm schema: the schema is the contract."""

import clingo
from clorm import FactBase, unify

from helpers import EXAMPLE
from vxp import schema
from vxp.api import prepare_facts
from vxp.domains import get_domain
from vxp.observations import read_sequence


def _symbols(text):
    ctl = clingo.Control()
    ctl.add("base", [], text)
    ctl.ground([("base", [])])
    return [a.symbol for a in ctl.symbolic_atoms]


def test_generated_facts_unify_with_the_input_schema():
    for name in ("pedestrians", "movies"):
        domain = get_domain(name)
        _, facts = prepare_facts(read_sequence(EXAMPLE), domain)
        syms = _symbols(facts.text)
        fb = unify(list(schema.INPUTS), syms)
        assert isinstance(fb, FactBase)
        assert len(fb) == len(syms), "some generated facts match no schema class"
        assert fb.query(schema.Track).count() == facts.n_tracks


def test_every_shown_atom_of_a_solve_has_a_schema_class():
    from vxp.api import solve_sequence

    run = solve_sequence(read_sequence(EXAMPLE), get_domain("movies"))
    for s in run.symbols:
        assert (s.name, len(s.arguments)) in schema.OUTPUTS, s
    fb = unify(list(schema.OUTPUTS.values()), run.symbols)
    assert len(fb) == len(run.symbols)


def test_facts_are_written_through_the_schema_and_refuse_what_it_does_not_allow():
    import numpy as np
    import pytest

    assert schema.writer(schema.Box)(1, np.int64(5), 0, 0, 10, 20) == "box(1,5,0,0,10,20)."
    assert schema.writer(schema.Velocity)(3, "start", -4, 0) == "velocity(3,start,-4,0)."
    for p, args in ((schema.Box, (1, 5.5, 0, 0, 10, 20)),  # "%d" would truncate it
                    (schema.Track, (1, 2)),  # arity
                    (schema.Velocity, (3, "Start", 1, 1)),  # not an ASP constant
                    (schema.TrackClass, (3, 7))):
        with pytest.raises(TypeError):
            schema.writer(p)(*args)


def test_signatures_used_reads_bodies_heads_conditions_and_shows_but_not_defined():
    used = schema.signatures_used(text="#defined only_declared/2. a(X) :- b(X), not c(X,1). "
                                       "n(N) :- N = #count{ T : track(T) }. #show d/3.")
    assert {("a", 1), ("b", 1), ("c", 2), ("track", 1), ("d", 3)} <= used
    assert ("only_declared", 2) not in used


def test_a_block_of_facts_is_computed_only_for_the_modules_that_read_it():
    # movies read co-visible pairs (complex events); pedestrians do not and get none
    seq = read_sequence(EXAMPLE)
    from vxp.api import solve_sequence

    for name, wanted in (("movies", True), ("pedestrians", False)):
        d = get_domain(name)
        used = schema.signatures_used(tuple(d.modules))
        assert (("co_visible", 2) in used) == wanted
    # and what is not written changes no answer: the pedestrian solve with every fact written
    from vxp import facts as facts_module

    d = get_domain("pedestrians")
    lean = solve_sequence(seq, d)
    real = facts_module.make_facts

    def everything(*a, **k):
        k["uses"] = None
        return real(*a, **k)

    import vxp.api

    vxp.api.make_facts = everything
    try:
        full = solve_sequence(seq, d)
    finally:
        vxp.api.make_facts = real
    assert sorted(map(str, lean.symbols)) == sorted(map(str, full.symbols))
