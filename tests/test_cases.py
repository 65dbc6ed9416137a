"""The paper's case table (section 3) and intermediate headings (section 4.2).

Expected values are written out here from the paper (and PAPER-NOTES.md
section 2-3), never derived from phfast's own tables: quadrants are
half-open, Q1 = [0, pi/2), Q2 = [pi/2, pi), Q3 = [pi, 3pi/2),
Q4 = [3pi/2, 2pi), headings normalised to [0, 2pi) first.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from conftest import angle_diff

from phfast import CaseInfo, Pose, classify, intermediate_heading, quadrant
from phfast.cases import SAFE_CASES

PI = math.pi
TAU = 2 * math.pi

# Mid-quadrant headings (degrees) and the quadrant boundaries.
MID = {1: 45.0, 2: 135.0, 3: 225.0, 4: 315.0}

# (start quadrant, goal quadrant) -> (letter, inverted, safe): the paper's table.
TABLE = {
    (1, 2): ("a", False, True),
    (2, 1): ("a", True, True),
    (1, 3): ("b", False, True),
    (3, 1): ("b", True, True),
    (1, 4): ("c", False, False),
    (4, 1): ("c", True, False),
    (2, 3): ("d", False, False),
    (3, 2): ("d", True, False),
    (2, 4): ("e", False, True),
    (4, 2): ("e", True, True),
    (3, 4): ("f", False, True),
    (4, 3): ("f", True, True),
    (1, 1): ("g", False, False),
    (2, 2): ("h", False, False),
    (3, 3): ("i", False, False),
    (4, 4): ("j", False, False),
}

# Section 4.2: (letter, inverted) -> sign of the +-pi/2 added to theta_s.
TURN = {
    ("g", False): +1,
    ("i", False): +1,
    ("h", False): -1,
    ("j", False): -1,
    ("c", False): +1,
    ("c", True): -1,
    ("d", False): -1,
    ("d", True): +1,
}

START_XY = (14.0, 6.0)
GOAL_XY = (17.0, 40.0)


def _pair(hs: float, hf: float, start_xy=START_XY, goal_xy=GOAL_XY) -> tuple[Pose, Pose]:
    return Pose(start_xy[0], start_xy[1], hs), Pose(goal_xy[0], goal_xy[1], hf)


# ---------------------------------------------------------------------------
# quadrant()
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "heading, expected",
    [
        # interior
        (math.radians(1), 1),
        (math.radians(45), 1),
        (math.radians(89.999), 1),
        (math.radians(90.001), 2),
        (math.radians(135), 2),
        (math.radians(179.999), 2),
        (math.radians(180.001), 3),
        (math.radians(225), 3),
        (math.radians(269.999), 3),
        (math.radians(270.001), 4),
        (math.radians(315), 4),
        (math.radians(359.999), 4),
        # boundaries: half-open bins, each boundary belongs to the bin it opens
        (0.0, 1),
        (-0.0, 1),
        (PI / 2, 2),
        (math.radians(90), 2),
        (PI, 3),
        (math.radians(180), 3),
        (3 * PI / 2, 4),
        (math.radians(270), 4),
        (PI + PI / 2, 4),
        (TAU, 1),
        (2 * TAU, 1),
        (-TAU, 1),
        (5 * PI / 2, 2),
        # negative angles
        (-PI, 3),
        (-PI / 2, 4),
        (-3 * PI / 2, 2),
        (-1e-9, 4),
        (-0.1, 4),
        (-math.radians(45), 4),
        (-math.radians(135), 3),
        (-math.radians(225), 2),
        (-math.radians(315), 1),
        (-math.radians(100), 3),
        (-7.0, 4),  # -7 + 2pi = -0.7168..., + 2pi again -> 5.566 in Q4
        # large angles
        (7.0, 1),  # 7 - 2pi = 0.7168
        (100 * TAU + 1.0, 1),
        (-100 * TAU - 1.0, 4),
    ],
)
def test_quadrant_values(heading, expected):
    assert quadrant(heading) == expected


def test_quadrant_returns_int_in_range():
    for h in np.linspace(-3 * TAU, 3 * TAU, 2001):
        q = quadrant(float(h))
        assert isinstance(q, int) and 1 <= q <= 4


def test_quadrant_half_open_next_to_boundaries():
    """Just below a boundary is the previous bin, at it is the next bin."""
    for k, b in enumerate((0.0, PI / 2, PI, 3 * PI / 2)):
        assert quadrant(b) == k + 1
        below = math.nextafter(b, -math.inf) if b > 0 else -1e-12
        assert quadrant(below) == (k if k > 0 else 4)
        assert quadrant(math.nextafter(b, math.inf)) == k + 1
    assert quadrant(math.nextafter(TAU, 0.0)) == 4


@given(st.floats(-50.0, 50.0, allow_nan=False), st.integers(-5, 5))
def test_quadrant_periodic(h, k):
    """Adding whole turns does not change the quadrant (away from float
    rounding at the boundaries)."""
    r = h % TAU
    assume(min(abs(r - b) for b in (0.0, PI / 2, PI, 3 * PI / 2, TAU)) > 1e-9)
    assert quadrant(h) == quadrant(h + k * TAU)
    # and it is the bin of the normalised angle
    assert quadrant(h) == int(r // (PI / 2)) + 1


def test_plus_and_minus_pi_same_case():
    assert quadrant(PI) == quadrant(-PI) == 3
    for other in (0.0, math.radians(45), PI / 2, math.radians(135), PI, math.radians(200), 3 * PI / 2, math.radians(300)):
        for mode in ("paper", "chord"):
            a = classify(*_pair(PI, other), mode=mode)
            b = classify(*_pair(-PI, other), mode=mode)
            assert (a.letter, a.inverted, a.safe) == (b.letter, b.inverted, b.safe)
            a = classify(*_pair(other, PI), mode=mode)
            b = classify(*_pair(other, -PI), mode=mode)
            assert (a.letter, a.inverted, a.safe) == (b.letter, b.inverted, b.safe)
            h1 = intermediate_heading(*_pair(PI, other), mode=mode)
            h2 = intermediate_heading(*_pair(-PI, other), mode=mode)
            assert (h1 is None) == (h2 is None)
            if h1 is not None:
                assert angle_diff(h1, h2) < 1e-12


# ---------------------------------------------------------------------------
# classify(): paper mode
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("qs, qf", sorted(TABLE), ids=[f"Q{a}Q{b}" for a, b in sorted(TABLE)])
def test_classify_paper_every_case(qs, qf):
    letter, inverted, safe = TABLE[(qs, qf)]
    start, goal = _pair(math.radians(MID[qs]), math.radians(MID[qf]))
    info = classify(start, goal)  # paper is the default
    assert isinstance(info, CaseInfo)
    assert info.letter == letter
    assert info.inverted == inverted
    assert info.safe == safe
    assert info.start_quadrant == qs
    assert info.goal_quadrant == qf
    assert info.mode == "paper"
    assert classify(start, goal, "paper") == info
    assert (letter in SAFE_CASES) == safe
    assert "case " + letter in str(info)


@pytest.mark.parametrize("qs, qf", sorted(TABLE), ids=[f"Q{a}Q{b}" for a, b in sorted(TABLE)])
def test_classify_paper_independent_of_positions(qs, qf):
    """The paper's rule reads only the headings (world frame)."""
    letter, inverted, safe = TABLE[(qs, qf)]
    rng = np.random.default_rng(qs * 10 + qf)
    for _ in range(20):
        p0, p1 = rng.uniform(-100, 100, 2), rng.uniform(-100, 100, 2)
        hs = math.radians(MID[qs] + rng.uniform(-44, 44))
        hf = math.radians(MID[qf] + rng.uniform(-44, 44))
        info = classify(Pose(p0[0], p0[1], hs), Pose(p1[0], p1[1], hf), "paper")
        assert (info.letter, info.inverted, info.safe) == (letter, inverted, safe)


def test_classify_paper_scenario_is_g():
    start = Pose.from_degrees(14, 6, 60)
    goal = Pose.from_degrees(17, 40, 60)
    info = classify(start, goal)
    assert info.letter == "g" and not info.safe and not info.inverted


@pytest.mark.parametrize(
    "hs, hf, expected",
    [
        # boundary headings, half-open bins
        (0.0, PI / 2, ("a", False)),
        (PI / 2, 0.0, ("a", True)),
        (0.0, PI, ("b", False)),
        (0.0, 3 * PI / 2, ("c", False)),
        (3 * PI / 2, 0.0, ("c", True)),
        (PI / 2, PI, ("d", False)),
        (PI, PI / 2, ("d", True)),
        (PI / 2, 3 * PI / 2, ("e", False)),
        (PI, 3 * PI / 2, ("f", False)),
        (0.0, 0.0, ("g", False)),
        (TAU, 0.0, ("g", False)),
        (PI / 2, PI / 2, ("h", False)),
        (PI, -PI, ("i", False)),
        (3 * PI / 2, -PI / 2, ("j", False)),
        (-PI / 2, math.radians(300), ("j", False)),
        (-1e-9, 1e-9, ("c", True)),
    ],
)
def test_classify_paper_boundaries(hs, hf, expected):
    info = classify(*_pair(hs, hf))
    assert (info.letter, info.inverted) == expected
    assert info.safe == (expected[0] in "abef")


@given(
    st.floats(-3 * TAU, 3 * TAU, allow_nan=False),
    st.floats(-3 * TAU, 3 * TAU, allow_nan=False),
)
def test_paper_safe_iff_cos_product_negative(hs, hf):
    assume(abs(math.cos(hs)) > 1e-9 and abs(math.cos(hf)) > 1e-9)
    info = classify(*_pair(hs, hf), mode="paper")
    assert info.safe == (math.cos(hs) * math.cos(hf) < 0)


def test_paper_safe_iff_cos_product_negative_grid():
    degs = [d for d in np.arange(-360.0, 720.0, 2.5) if (d % 180.0) != 90.0]
    for ds in degs[::3]:
        for df in degs:
            hs, hf = math.radians(ds), math.radians(df)
            assert classify(*_pair(hs, hf)).safe == (math.cos(hs) * math.cos(hf) < 0), (ds, df)


def test_cos_rule_differs_exactly_at_the_boundary_headings():
    """The cosine form of the rule is the table's away from 90 and 270 deg;
    at those headings the half-open bins decide (90 deg is Q2, 270 deg is
    Q4), where the cosine is 0 up to rounding and its sign decides nothing.
    On the 5-degree grid the two differ on 280 of the 5184 pairs, all of
    them with a boundary heading."""
    degs = np.arange(0.0, 360.0, 5.0)
    differ = []
    for ds in degs:
        for df in degs:
            hs, hf = math.radians(ds), math.radians(df)
            table = classify(*_pair(hs, hf)).safe
            cosine = math.cos(hs) * math.cos(hf) < 0
            if table != cosine:
                differ.append((ds, df))
                assert ds in (90.0, 270.0) or df in (90.0, 270.0)
    assert len(differ) == 280
    assert (60.0, 90.0) in differ and classify(*_pair(math.radians(60), math.radians(90))).letter == "a"


@pytest.mark.parametrize("ds, df, letter", [(0, 0, "g"), (0, 90, "a"), (90, 180, "d"), (180, 270, "f"), (270, 0, "c"),
                                            (90, 90, "h"), (180, 180, "i"), (270, 270, "j"), (0, 180, "b"), (90, 270, "e")])
def test_boundary_headings_classified_by_the_bin_they_open(ds, df, letter):
    info = classify(*_pair(math.radians(ds), math.radians(df)))
    assert info.letter == letter
    assert info.safe == (letter in "abef")


# ---------------------------------------------------------------------------
# classify(): chord mode
# ---------------------------------------------------------------------------
CHORD_ANGLES = [0.0, 30.0, 84.96, 90.0, 135.0, 180.0, 200.0, 270.0, 333.0, -60.0]


@pytest.mark.parametrize("phi_deg", CHORD_ANGLES)
@pytest.mark.parametrize("qs, qf", sorted(TABLE), ids=[f"Q{a}Q{b}" for a, b in sorted(TABLE)])
def test_classify_chord_every_case(qs, qf, phi_deg):
    """In chord mode the quadrants are read in the frame whose +y axis is
    the chord: a world heading h has chord-frame heading h + pi/2 - phi."""
    letter, inverted, safe = TABLE[(qs, qf)]
    phi = math.radians(phi_deg)
    chord = 25.0
    s_xy = (3.0, -7.0)
    g_xy = (s_xy[0] + chord * math.cos(phi), s_xy[1] + chord * math.sin(phi))
    # world headings whose chord-frame headings are the mid-quadrant ones
    hs = math.radians(MID[qs]) - (PI / 2 - phi)
    hf = math.radians(MID[qf]) - (PI / 2 - phi)
    info = classify(*_pair(hs, hf, s_xy, g_xy), mode="chord")
    assert (info.letter, info.inverted, info.safe) == (letter, inverted, safe)
    assert (info.start_quadrant, info.goal_quadrant) == (qs, qf)
    assert info.mode == "chord"


def test_chord_mode_equals_paper_mode_when_chord_is_plus_y():
    for ds in range(0, 360, 5):
        for df in range(0, 360, 15):
            s, g = Pose.from_degrees(2.0, 1.0, ds), Pose.from_degrees(2.0, 31.0, df)
            a, b = classify(s, g, "paper"), classify(s, g, "chord")
            assert (a.letter, a.inverted, a.safe) == (b.letter, b.inverted, b.safe), (ds, df)


def test_chord_mode_is_rotation_invariant():
    """Rotating the whole scene leaves the chord-frame case unchanged."""
    s0, g0 = Pose.from_degrees(14, 6, 60), Pose.from_degrees(17, 40, 60)
    base = classify(s0, g0, "chord")
    for rot_deg in range(0, 360, 15):
        r = math.radians(rot_deg)
        c, sn = math.cos(r), math.sin(r)
        s = Pose(c * s0.x - sn * s0.y, sn * s0.x + c * s0.y, s0.heading + r)
        g = Pose(c * g0.x - sn * g0.y, sn * g0.x + c * g0.y, g0.heading + r)
        info = classify(s, g, "chord")
        assert (info.letter, info.inverted, info.safe) == (base.letter, base.inverted, base.safe), rot_deg


@given(
    st.floats(-TAU, TAU, allow_nan=False),
    st.floats(-TAU, TAU, allow_nan=False),
    st.floats(-PI, PI, allow_nan=False),
    st.floats(0.5, 100.0),
    st.floats(-50, 50),
    st.floats(-50, 50),
)
def test_chord_safe_iff_sin_product_negative(hs, hf, phi, chord, x0, y0):
    start = Pose(x0, y0, hs)
    goal = Pose(x0 + chord * math.cos(phi), y0 + chord * math.sin(phi), hf)
    phi_true = math.atan2(goal.y - start.y, goal.x - start.x)
    # away from the boundaries (where the chord-frame heading is 0 or pi)
    assume(abs(math.sin(hs - phi_true)) > 1e-6 and abs(math.sin(hf - phi_true)) > 1e-6)
    info = classify(start, goal, "chord")
    assert info.safe == (math.sin(hs - phi_true) * math.sin(hf - phi_true) < 0)


def test_classify_bad_mode():
    s, g = _pair(0.3, 0.4)
    with pytest.raises(ValueError, match="mode"):
        classify(s, g, "world")
    with pytest.raises(ValueError, match="mode"):
        intermediate_heading(s, g, "world")


# ---------------------------------------------------------------------------
# intermediate_heading(): section 4.2
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("qs, qf", sorted(TABLE), ids=[f"Q{a}Q{b}" for a, b in sorted(TABLE)])
def test_intermediate_heading_paper(qs, qf):
    letter, inverted, safe = TABLE[(qs, qf)]
    for off in (-40.0, -10.0, 0.0, 17.0, 44.0):
        hs = math.radians(MID[qs] + off)
        hf = math.radians(MID[qf] - off / 2)
        start, goal = _pair(hs, hf)
        h = intermediate_heading(start, goal)
        assert h == intermediate_heading(start, goal, "paper")
        if safe:
            assert h is None
            continue
        sign = TURN[(letter, inverted)]
        assert h is not None
        assert 0.0 <= h < TAU
        assert angle_diff(h, hs + sign * PI / 2) < 1e-12, (letter, inverted, off)


@pytest.mark.parametrize(
    "letter, inverted, sign",
    [("g", False, +1), ("i", False, +1), ("h", False, -1), ("j", False, -1),
     ("c", False, +1), ("c", True, -1), ("d", False, -1), ("d", True, +1)],
)
def test_intermediate_heading_rule_table(letter, inverted, sign):
    """The explicit list of section 4.2, case by case."""
    (qs, qf), = [k for k, v in TABLE.items() if v[:2] == (letter, inverted)]
    hs = math.radians(MID[qs] + 7.0)
    start, goal = _pair(hs, math.radians(MID[qf] - 3.0))
    info = classify(start, goal)
    assert (info.letter, info.inverted) == (letter, inverted)
    assert angle_diff(intermediate_heading(start, goal), hs + sign * PI / 2) < 1e-12


@pytest.mark.parametrize("phi_deg", CHORD_ANGLES)
@pytest.mark.parametrize("qs, qf", sorted(TABLE), ids=[f"Q{a}Q{b}" for a, b in sorted(TABLE)])
def test_intermediate_heading_chord(qs, qf, phi_deg):
    """In chord mode the case is read in the chord frame, and the turn of
    +-pi/2 is the same in every frame (returned in the world frame)."""
    letter, inverted, safe = TABLE[(qs, qf)]
    phi = math.radians(phi_deg)
    s_xy = (0.0, 0.0)
    g_xy = (20 * math.cos(phi), 20 * math.sin(phi))
    hs = math.radians(MID[qs] + 11.0) - (PI / 2 - phi)
    hf = math.radians(MID[qf] - 5.0) - (PI / 2 - phi)
    h = intermediate_heading(*_pair(hs, hf, s_xy, g_xy), mode="chord")
    if safe:
        assert h is None
    else:
        assert 0.0 <= h < TAU
        assert angle_diff(h, hs + TURN[(letter, inverted)] * PI / 2) < 1e-12


# ---------------------------------------------------------------------------
# THE KEY PROPERTY: each half of an unsafe case is a safe case
# ---------------------------------------------------------------------------
def _boundary_grid() -> list[float]:
    """Dense headings in [-2pi, 4pi): every 2.5 degrees, the exact quadrant
    boundaries as floats (computed several ways), and their neighbours."""
    hs: set[float] = set()
    for d in np.arange(-360.0, 720.0, 2.5):
        hs.add(math.radians(float(d)))
    for k in range(-4, 9):
        for b in (k * PI / 2, k * (PI / 2), math.radians(90.0 * k)):
            hs.update({b, math.nextafter(b, math.inf), math.nextafter(b, -math.inf), b + 1e-9, b - 1e-9})
    hs.update({PI + PI / 2, 3 * PI / 2, TAU - PI / 2, -PI / 2, -PI, PI, TAU, 0.0})
    return sorted(hs)


GRID = _boundary_grid()


def test_key_property_unsafe_halves_are_safe_dense_grid():
    unsafe_seen: set[tuple[str, bool]] = set()
    failures = []
    goal_grid = GRID[::3] + [0.0, PI / 2, PI, 3 * PI / 2, TAU, -PI, -PI / 2]
    for hs in GRID:
        start = Pose(14.0, 6.0, hs)
        for hf in goal_grid:
            goal = Pose(17.0, 40.0, hf)
            info = classify(start, goal, "paper")
            h = intermediate_heading(start, goal, "paper")
            if info.safe:
                assert h is None
                continue
            unsafe_seen.add((info.letter, info.inverted))
            assert h is not None
            mid = Pose(15.5, 23.0, h)
            first = classify(start, mid, "paper")
            second = classify(mid, goal, "paper")
            if not (first.safe and second.safe and first.letter in "abef" and second.letter in "abef"):
                failures.append((hs, hf, str(info), str(first), str(second)))
    assert not failures, failures[:10]
    assert unsafe_seen == set(TURN)


@pytest.mark.parametrize("qs, qf", sorted(k for k, v in TABLE.items() if not v[2]))
def test_key_property_exact_boundaries(qs, qf):
    """Both headings exactly on the opening boundary of their quadrant, and
    just below the closing one."""
    lo = {1: 0.0, 2: PI / 2, 3: PI, 4: 3 * PI / 2}
    for hs in (lo[qs], math.nextafter(lo[qs] + PI / 2, -math.inf), lo[qs] + PI / 4):
        for hf in (lo[qf], math.nextafter(lo[qf] + PI / 2, -math.inf), lo[qf] + PI / 4):
            start, goal = Pose(0.0, 0.0, hs), Pose(3.0, 30.0, hf)
            info = classify(start, goal)
            assert (info.start_quadrant, info.goal_quadrant) == (qs, qf)
            h = intermediate_heading(start, goal)
            mid = Pose(1.0, 15.0, h)
            a, b = classify(start, mid), classify(mid, goal)
            assert a.safe and a.letter in "abef", (hs, hf, str(info), str(a))
            assert b.safe and b.letter in "abef", (hs, hf, str(info), str(b))


@given(st.floats(-3 * TAU, 3 * TAU, allow_nan=False), st.floats(-3 * TAU, 3 * TAU, allow_nan=False))
def test_key_property_random(hs, hf):
    start, goal = Pose(0.0, 0.0, hs), Pose(-4.0, 50.0, hf)
    info = classify(start, goal)
    h = intermediate_heading(start, goal)
    assert (h is None) == info.safe
    if h is None:
        return
    mid = Pose(-2.0, 25.0, h)
    assert classify(start, mid).letter in "abef"
    assert classify(mid, goal).letter in "abef"
