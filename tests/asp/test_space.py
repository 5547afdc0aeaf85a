"""Σ_space: RCC8 on integer rectangles is jointly exhaustive and pairwise disjoint, and agrees
with a Python oracle on every pair of a grid of rectangles."""

import itertools

from vxp.abduction import solve
from vxp.domains import ENCODINGS

SPACE = [ENCODINGS / "space/rcc8.lp"]


def oracle(a, b):
    ax1, ay1, ax2, ay2 = a
    bx1, by1, bx2, by2 = b
    if ax2 < bx1 or bx2 < ax1 or ay2 < by1 or by2 < ay1:
        return "dc"
    if not (ax1 < bx2 and bx1 < ax2 and ay1 < by2 and by1 < ay2):
        return "ec"
    if a == b:
        return "eq"
    a_in_b = bx1 <= ax1 and ax2 <= bx2 and by1 <= ay1 and ay2 <= by2
    b_in_a = ax1 <= bx1 and bx2 <= ax2 and ay1 <= by1 and by2 <= ay2
    if a_in_b:
        strict = bx1 < ax1 and ax2 < bx2 and by1 < ay1 and ay2 < by2
        return "ntpp" if strict else "tpp"
    if b_in_a:
        strict = ax1 < bx1 and bx2 < ax2 and ay1 < by1 and by2 < ay2
        return "ntppi" if strict else "tppi"
    return "po"


def rects(n):
    iv = [(a, b) for a in range(n) for b in range(n) if a < b]
    return [(x1, y1, x2, y2) for (x1, x2) in iv for (y1, y2) in iv]


def test_rcc8_matches_oracle_on_grid():
    rs = rects(4)  # 36 rectangles, 1296 ordered pairs, all eight relations occur
    facts = [f"region(r{i},{x1},{y1},{x2},{y2})." for i, (x1, y1, x2, y2) in enumerate(rs)]
    facts += [f"rcc_query(r{i},r{j})." for i, j in itertools.product(range(len(rs)), repeat=2)]
    facts.append("#show rcc8/3.")
    res = solve(SPACE, "\n".join(facts))
    got = {}
    for s in res.best.symbols:
        key = (s.arguments[0].name, s.arguments[1].name)
        assert key not in got, f"two relations for {key}: {got[key]} and {s.arguments[2].name}"
        got[key] = s.arguments[2].name
    assert len(got) == len(rs) ** 2, "some pair has no relation (not jointly exhaustive)"
    seen = set()
    for i, j in itertools.product(range(len(rs)), repeat=2):
        want = oracle(rs[i], rs[j])
        seen.add(want)
        assert got[(f"r{i}", f"r{j}")] == want, f"{rs[i]} vs {rs[j]}: {got[(f'r{i}', f'r{j}')]} != {want}"
    assert seen == {"dc", "ec", "po", "eq", "tpp", "ntpp", "tppi", "ntppi"}


def test_only_queried_pairs_are_related():
    facts = "region(a,0,0,2,2). region(b,1,1,3,3). region(c,5,5,6,6). rcc_query(a,b). #show rcc8/3."
    res = solve(SPACE, facts)
    assert res.best.atoms == ["rcc8(a,b,po)"]


def test_borders_and_orientation():
    mods = SPACE + [ENCODINGS / "space/borders.lp", ENCODINGS / "space/orientation.lp"]
    facts = """frame_size(1000,500). border_band(21,11).
    box(1,5,0,100,40,200). box(2,5,990,100,1040,200). box(3,5,400,100,440,200).
    border_query(1,5). border_query(2,5). border_query(3,5).
    box(4,5,420,100,460,200). orient_query(at(3,5),at(4,5)). orient_query(at(1,5),at(2,5)).
    #show at_border/3. #show left_of/2. #show near/2."""
    atoms = set(solve(mods, facts).best.atoms)
    assert "at_border(1,5,left)" in atoms and "at_border(2,5,right)" in atoms
    assert not any(a.startswith("at_border(3,") for a in atoms)
    assert "left_of(at(3,5),at(4,5))" in atoms and "near(at(3,5),at(4,5))" in atoms
    assert "near(at(1,5),at(2,5))" not in atoms
