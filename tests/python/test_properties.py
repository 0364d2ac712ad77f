"""Hypothesis properties that drive the core against the exact oracle and
against the naive index (ctest python:properties). Each has a negative
control that breaks its precondition and must be caught. A failure of the
index property is written as a case file that `octoguard reproduce` replays.

Budgets: HYPOTHESIS_EXAMPLES (default 150) examples per property; the
example database lives under OCTOGUARD_HYPOTHESIS_DB (the build tree)."""
import os
import subprocess
import tempfile

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from hypothesis.database import DirectoryBasedExampleDatabase

import octoguard as og

pytestmark = pytest.mark.skipif(not og.HAS_ORACLE, reason="this build has no exact oracle")
EXAMPLES = int(os.environ.get("HYPOTHESIS_EXAMPLES", "150"))
DB = os.environ.get("OCTOGUARD_HYPOTHESIS_DB")
CLI = os.environ.get("OCTOGUARD", "")
BASE = settings(max_examples=EXAMPLES, deadline=None, derandomize=DB is None,
                database=DirectoryBasedExampleDatabase(DB) if DB else None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

coord = st.floats(-1.0, 1.0, allow_nan=False, width=64)
radius = st.floats(0.0, 0.3, allow_nan=False)
point = st.tuples(coord, coord, coord)


@st.composite
def primitive(draw):
    kind = draw(st.sampled_from(["sphere", "capsule", "box"]))
    if kind == "sphere":
        return og.sphere(draw(point), draw(radius))
    if kind == "capsule":
        return og.capsule(draw(point), draw(point), draw(radius))
    half = draw(st.tuples(*[st.floats(0.0, 0.5)] * 3))
    return og.box(draw(point), half, draw(st.floats(0.0, 0.1)))


# --- P1/G6: the conservative predicate --------------------------------------------

def conservative(a, b, t, shrink=0.0):
    """The exact oracle says within t => the core may say within t (shrink: the
    negative control asks the core with a smaller threshold)."""
    if og.oracle_within(a, b, t):
        assert og.may_be_within(a, b, t - shrink), "oracle within %g, core apart" % t


@BASE
@given(primitive(), primitive(), st.floats(0.0, 0.5))
def test_conservative_predicate(a, b, t):
    conservative(a, b, t)


def test_negative_conservative_predicate_with_a_smaller_threshold_is_caught():
    @settings(BASE, phases=[Phase.generate, Phase.shrink], database=None, derandomize=True)
    @given(primitive(), primitive(), st.floats(0.0, 0.5))
    def broken(a, b, t):
        conservative(a, b, t, shrink=0.05)
    with pytest.raises(AssertionError, match="oracle within"):
        broken()


# --- X1: the octree against the naive index under random operation sequences ------

EDGE, MIN_EDGE = 2.0, 1.0 / 8
step_coord = st.floats(-MIN_EDGE * 0.95 / 3 ** 0.5, MIN_EDGE * 0.95 / 3 ** 0.5, allow_nan=False)  # within the guard


# A lattice of small statics, one per minimum-edge cell around the centre, so
# that the octree is split down to the minimum edge there (N = 1) and every
# move crosses leaves; movers start among them and move within the guard.
LATTICE = [((i + 0.5) * MIN_EDGE, (j + 0.5) * MIN_EDGE, (k + 0.5) * MIN_EDGE)
           for i in range(-2, 2) for j in range(-2, 2) for k in range(-2, 2)]
inner = st.floats(-1.5 * MIN_EDGE, 1.5 * MIN_EDGE, allow_nan=False)


@st.composite
def world(draw):
    statics = [(c, 0.05) for c in LATTICE]  # nearly filling their leaves
    movers = draw(st.lists(st.tuples(st.tuples(inner, inner, inner), st.floats(0.001, 0.01)), min_size=1, max_size=3))
    cycles = draw(st.integers(1, 8))
    moves = draw(st.lists(st.lists(st.tuples(step_coord, step_coord, step_coord), min_size=len(movers),
                                   max_size=len(movers)), min_size=cycles, max_size=cycles))
    return statics, movers, moves


def build(strategy, statics, movers, planted=False, margin=None):
    # margin: None the default optimizations, 0.0 exact-shape memberships, "off" every optimization off.
    ix = og.Index([-1, -1, -1], EDGE, MIN_EDGE, buffer_m=0.002, strategy=strategy, split_threshold=1,
                  planted_skip_diagonal_neighbours=planted, fat_margin_edges=None if margin in (None, "off") else margin,
                  optimizations_off=margin == "off")
    for c, r in statics:
        ix.add(og.sphere(c, r))
    ids = [ix.add(og.sphere(c, r), True) for c, r in movers]
    return ix, ids


def same_as_naive(w, planted=False, case_path=None, margin=None):
    statics, movers, moves = w
    octree, ids = build("octree", statics, movers, planted, margin)
    naive, _ = build("naive", statics, movers)
    pos = [list(c) for c, _ in movers]
    for cycle, step in enumerate(moves):
        shapes = {}
        for k, d in enumerate(step):
            pos[k] = [min(0.9, max(-0.9, p + dx)) for p, dx in zip(pos[k], d)]
            shapes[ids[k]] = og.sphere(pos[k], movers[k][1])
        got, want = octree.step(shapes), naive.step(shapes)
        if [(a, b) for a, b, _ in got] != [(a, b) for a, b, _ in want]:
            if case_path:
                octree.write_case(case_path, "X1")
            raise AssertionError("cycle %d: octree %s, naive %s" % (cycle, got, want))


@BASE
@given(world(), st.sampled_from([None, 0.0, "off"]))
def test_octree_equals_naive(w, margin):
    same_as_naive(w, margin=margin)  # box memberships (the default margin) and exact shapes


def test_negative_planted_diagonal_skip_is_caught_and_reproduces(tmp_path):
    """The planted bug (UpdateNbr skips diagonal neighbours) must be found,
    written as a case file, and replayed by octoguard reproduce to a divergence."""
    case = str(tmp_path / "hypothesis-x1.case.json")

    # Derandomized (the same examples on every run and machine) and with room
    # to search: a negative control must not depend on the draw's luck.
    @settings(BASE, max_examples=max(EXAMPLES, 2000), database=None, derandomize=True)
    @given(world())
    def broken(w):
        same_as_naive(w, planted=True, case_path=case, margin="off")  # the neighbour walk the bug lives in
    with pytest.raises(AssertionError, match="octree"):
        broken()
    assert os.path.exists(case)
    c = og.read_case(case)
    div = c.replay()
    assert div is not None, "the written case does not diverge"
    if CLI:
        r = subprocess.run([CLI, "reproduce", case], capture_output=True, text=True)
        assert r.returncode == 1 and "first divergence at cycle %d" % div["cycle"] in r.stdout, r.stdout + r.stderr
