"""Hypothesis properties that drive the core against the exact oracle and
against the naive index (ctest python:properties). Each has a negative
control that breaks its precondition and must be caught. A failure of the
index property is written as a case file that `octoguard reproduce` replays.

Budgets: HYPOTHESIS_EXAMPLES (default 150) examples per property; the
example database lives under OCTOGUARD_HYPOTHESIS_DB (the build tree)."""
import functools
import os
import subprocess
import tempfile

import pytest
from hypothesis import HealthCheck, Phase, event, given, settings
from hypothesis import strategies as st
from hypothesis.database import DirectoryBasedExampleDatabase

import octoguard as og

pytestmark = pytest.mark.skipif(not og.HAS_ORACLE, reason="this build has no exact oracle")
EXAMPLES = int(os.environ.get("HYPOTHESIS_EXAMPLES", "150"))
DB = os.environ.get("OCTOGUARD_HYPOTHESIS_DB")
CLI = os.environ.get("OCTOGUARD", "")
CASE_DIR = os.environ.get("OCTOGUARD_CASE_DIR")  # campaigns: a failing X1 example is written here as a case file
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

class Tally:
    """Counts a negative control's examples until the first failure and
    prints it for the evidence bundle ("negative control NAME: falsified
    after N examples"; pytest -s shows it)."""

    def __init__(self, name):
        self.name, self.n, self.first = name, 0, None

    def __call__(self, fn):
        @functools.wraps(fn)  # Hypothesis reads the signature
        def counted(*a, **k):
            self.n += 1
            try:
                return fn(*a, **k)
            except AssertionError:
                if self.first is None:
                    self.first = self.n
                raise
        return counted

    def report(self):
        print("\nnegative control %s: %s after %d examples" % (
            self.name, "falsified" if self.first else "NOT falsified", self.first or self.n))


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
    tally = Tally("hypothesis:P1 (the core asked with a threshold 5 cm smaller)")

    @settings(BASE, phases=[Phase.generate, Phase.shrink], database=None, derandomize=True)
    @given(primitive(), primitive(), st.floats(0.0, 0.5))
    @tally
    def broken(a, b, t):
        conservative(a, b, t, shrink=0.05)
    with pytest.raises(AssertionError, match="oracle within"):
        broken()
    tally.report()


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
    case = None
    if CASE_DIR:  # the last run of a failure is Hypothesis's shrunk example: its case file is the one kept
        os.makedirs(CASE_DIR, exist_ok=True)
        case = os.path.join(CASE_DIR, "hypothesis-X1-%d.case.json" % os.getpid())
    same_as_naive(w, margin=margin, case_path=case)  # box memberships (the default margin) and exact shapes


def test_negative_planted_diagonal_skip_is_caught_and_reproduces(tmp_path):
    """The planted bug (UpdateNbr skips diagonal neighbours) must be found,
    written as a case file, and replayed by octoguard reproduce to a divergence."""
    case = str(tmp_path / "hypothesis-x1.case.json")
    tally = Tally("hypothesis:X1 (the planted bug: diagonal neighbours skipped)")

    # Derandomized (the same examples on every run and machine) and with room
    # to search: a negative control must not depend on the draw's luck.
    @settings(BASE, max_examples=max(EXAMPLES, 2000), database=None, derandomize=True, phases=[Phase.generate])
    @given(world())
    @tally
    def broken(w):
        same_as_naive(w, planted=True, case_path=case, margin="off")  # the neighbour walk the bug lives in
    with pytest.raises(AssertionError, match="octree"):
        broken()
    tally.report()
    assert os.path.exists(case)
    c = og.read_case(case)
    div = c.replay()
    assert div is not None, "the written case does not diverge"
    # Hypothesis's own shrinking is off (it re-runs the index per candidate);
    # octoguard's shrinker makes the case small and keeps the divergence.
    assert repr(c) == "<octoguard.Case X1: %d primitives, %d cycles>" % (c.primitives, c.cycles)
    small = c.shrink()
    assert small.replay() is not None and small.primitives <= c.primitives and small.cycles <= c.cycles
    if CLI:
        r = subprocess.run([CLI, "reproduce", case], capture_output=True, text=True)
        assert r.returncode == 1 and "first divergence at cycle %d" % div["cycle"] in r.stdout, r.stdout + r.stderr


# --- P5 / M-buffer: the derived buffer's completeness over motion within the speed bound ---
#
# A primitive moves in a straight line at `speed` toward the first of 1-4
# random boxes, sampled every cycle T by an index whose buffer is derived
# from the speed bound V (docs/safety-buffer.md: V (latency + T + stop issue
# + braking)). At the first imminent pair the stop takes effect after the
# latency, the stop's issue and the braking, the primitive moving on at full
# speed until then (conservative). The property: the unextended shapes never
# touch before the stop. The distance along a straight motion is convex in
# time, so a ternary search brackets its minimum; the exact oracle deciding
# "apart by more than speed x bracket" at that instant proves it.

V, T, LATENCY, STOP_ISSUE, BRAKING = 0.5, 0.02, 0.01, 0.004, 0.016
BUFFER = V * (LATENCY + T + STOP_ISSUE + BRAKING)
unit = st.floats(-1.0, 1.0, allow_nan=False)


def rotation(q):
    import numpy as np
    w, x, y, z = np.array(q) / max(1e-9, float(np.linalg.norm(q)))
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@st.composite
def approach(draw):
    small = st.tuples(*[st.floats(-0.25, 0.25)] * 3)
    r = draw(st.floats(0.0, 0.3))
    if draw(st.booleans()):
        start = ("sphere", draw(small), None, r)
    else:
        start = ("capsule", draw(small), draw(small), r)
    boxes = []
    for _ in range(draw(st.integers(1, 4))):
        q = draw(st.tuples(unit, unit, unit, unit))
        half = [abs(h) + 0.05 for h in draw(st.tuples(*[st.floats(-0.4, 0.4)] * 3))]
        boxes.append(og.box(draw(point), half, 0.0, rotation(q) if sum(c * c for c in q) > 1e-6 else None))
    return start, boxes


def moved(start, d):
    kind, a, b, r = start
    a = [p + x for p, x in zip(a, d)]
    return og.sphere(a, r) if kind == "sphere" else og.capsule(a, [p + x for p, x in zip(b, d)], r)


def buffer_complete(start, boxes, speed):
    """Motion at `speed` against a buffer derived from the bound V."""
    from hypothesis import assume
    import numpy as np
    p0 = moved(start, (0, 0, 0))
    assume(all(not og.oracle_within(p0, b, BUFFER + V * T) for b in boxes))  # clear by a buffer and a step
    ix = og.Index([-4, -4, -4], 8.0, 1.0 / 64, buffer_m=BUFFER)  # minimum edge >= V T
    mover = ix.add(p0, True)
    for b in boxes:
        ix.add(b)
    centre = 0.5 * (p0.a + p0.b)
    direction = boxes[0].a - centre
    assume(np.linalg.norm(direction) > 1e-6)
    direction = direction / np.linalg.norm(direction)

    def at(t):
        return moved(start, speed * t * direction)
    stop = None
    for k in range(1, 400):
        if ix.step({mover: at(k * T)}):
            stop = k * T + LATENCY + STOP_ISSUE + BRAKING
            break
    assume(stop is not None)
    if len(boxes) > 1:
        event("several boxes")
    closest = float("inf")
    for b in boxes:
        lo, hi = 0.0, stop
        for _ in range(200):
            if hi - lo <= 1e-15:
                break
            m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
            if og.core_distance(at(m1), b) <= og.core_distance(at(m2), b):
                hi = m2
            else:
                lo = m1
        t_min = 0.5 * (lo + hi)
        closest = min(closest, og.core_distance(at(t_min), b))
        assert not og.oracle_within(at(t_min), b, speed * (hi - lo) + 1e-12), \
            "touched box at t = %.6f s before the stop at %.6f s" % (t_min, stop)
        assert not og.oracle_within(at(stop), b, 0.0), "touching at the stop"
    if closest < 0.004:
        event("closest approach under 4 mm (buffer 15 mm)")


@BASE
@given(approach())
def test_buffer_complete_within_the_speed_bound(w):
    buffer_complete(*w, speed=V)


def test_negative_motion_beyond_the_speed_bound_is_caught():
    """The precondition broken: motion at 3 V against the buffer derived from V."""
    tally = Tally("hypothesis:P5 (motion at 3 times the speed bound)")

    @settings(BASE, max_examples=max(EXAMPLES, 500), phases=[Phase.generate, Phase.shrink], database=None,
              derandomize=True)
    @given(approach())
    @tally
    def broken(w):
        buffer_complete(*w, speed=3 * V)
    with pytest.raises(AssertionError, match="touch"):
        broken()
    tally.report()
