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
