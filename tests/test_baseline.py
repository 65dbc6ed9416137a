"""The fair baseline (``plan_curvature``, ``free_length``) against brute force.

The solver minimises bending energy or length over the tangent magnitudes
``k0 = a * chord``, ``k1 = b * chord`` (``a, b`` in ``k_range``) and the four
Hermite branches, subject to clearance >= d_safe and max |kappa| <=
kappa_max (and a length cap). The reference here is a brute-force grid of
300 x 300 log-spaced factors per branch (360 000 curves per scene), built
directly with the core's batch API and judged by the same tolerance rule as
:mod:`phfast.planning.verify` (clearance > 0 and >= d_safe - 1e-9 *
max(1, length); kappa <= kappa_max * (1 + 1e-12)).

Every feasible solver result is then re-verified INDEPENDENTLY of phfast's
clearance and curvature routines: dense sampling of ``point(t)`` (>= 20 001
parameters, refined around the closest samples), our own signed distance to
circles, rectangles and polygons (cross-checked with shapely when
installed), curvature from ``derivative(t, 1)`` / ``derivative(t, 2)`` and,
as a cross-check of those, from 7-point finite differences of the points,
and the end poses from the control points.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from conftest import angle_diff, fd_curvature

import phfast
from phfast import Circle, PHQuintic, PlanResult, Polygon, Pose, Rectangle, plan_curvature
from phfast import _core
from phfast.planning import free_length

try:  # shapely is optional: a cross-check of our own distance
    import shapely
    from shapely.geometry import Polygon as ShPolygon
except ImportError:  # pragma: no cover
    shapely = None

K_RANGE = (0.05, 12.0)
BRUTE_N = 300  # factors per axis and branch
OBJ_SLACK = 1.01  # solver objective <= brute * OBJ_SLACK
CLEAR_RTOL = 1e-9  # verify.py's rule, re-stated here (not imported)
KAPPA_RTOL = 1e-12
SAMPLE_CLEAR_TOL = 1e-7  # independent re-verification (m)
SAMPLE_KAPPA_REL = 1e-6
N_SAMPLES = 20_001
POSE_TOL = 1e-9

PAPER_START = Pose.from_degrees(14, 6, 60)
PAPER_GOAL = Pose.from_degrees(17, 40, 60)
PAPER_OBST = Rectangle((15.5, 23), 8, 3)


# ---------------------------------------------------------------------------
# Brute force
# ---------------------------------------------------------------------------
def _pose_row(p: Pose) -> np.ndarray:
    return np.array([p.x, p.y, p.heading], dtype=float)


def _brute_grid(start: Pose, goal: Pose, n: int, k_range=K_RANGE):
    chord = start.distance_to(goal)
    f = np.geomspace(k_range[0], k_range[1], n)
    fa, fb = (a.ravel() for a in np.meshgrid(f, f, indexing="ij"))
    starts = np.tile(_pose_row(start), (n * n, 1))
    goals = np.tile(_pose_row(goal), (n * n, 1))
    return chord, fa, fb, starts, goals


def brute_force(start: Pose, goal: Pose, obstacles, kappa_max, d_safe, objective="energy",
                cap=math.inf, n=BRUTE_N, k_range=K_RANGE):
    """The optimum of the baseline's problem over an n x n log grid per
    branch: ``(value, branch, a, b)`` (a, b = factors of the chord) or None
    when no cell is feasible. Curvature first, clearance only where the
    curvature bound and the length cap hold, energy only on feasible cells."""
    chord, fa, fb, starts, goals = _brute_grid(start, goal, n, k_range)
    best = None
    for branch in range(4):
        batch = _core.poses_batch(starts, goals, chord * fa, chord * fb, select=branch)
        length = batch.length
        ok = length <= cap
        if kappa_max is not None:
            ok &= batch.max_curvature <= kappa_max * (1 + KAPPA_RTOL)
        idx = np.flatnonzero(ok)
        if idx.size and obstacles:
            clear = _core.min_clearance(batch.take(idx), list(obstacles))[0]  # exact, no cutoff
            scale = np.maximum(1.0, length[idx])
            idx = idx[(clear > 0.0) & (clear >= d_safe - CLEAR_RTOL * scale)]
        if not idx.size:
            continue
        value = batch.take(idx).bending_energy if objective == "energy" else length[idx]
        j = int(np.argmin(value))
        if best is None or value[j] < best[0]:
            best = (float(value[j]), branch, float(fa[idx[j]]), float(fb[idx[j]]))
    return best


@functools.lru_cache(maxsize=None)
def brute_free_length(start: Pose, goal: Pose, kappa_max) -> float:
    found = brute_force(start, goal, (), kappa_max, 0.0, "length")
    return math.inf if found is None else found[0]


# ---------------------------------------------------------------------------
# Independent geometry and curvature
# ---------------------------------------------------------------------------
def rect_corners(r: Rectangle) -> np.ndarray:
    """Corners from the rectangle's parameters (not from the core)."""
    c, s = math.cos(r.angle), math.sin(r.angle)
    hw, hh = r.width / 2, r.height / 2
    local = np.array([(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)])
    return local @ np.array([[c, -s], [s, c]]).T + np.asarray(r.center)


def polygon_signed_distance(vertices: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Signed distance from points (N, 2) to a simple polygon: distance to
    the boundary, negative inside (even-odd crossing test)."""
    v = np.asarray(vertices, dtype=float)
    a, b = v, np.roll(v, -1, axis=0)
    px, py = pts[:, 0:1], pts[:, 1:2]  # (N, 1)
    ex, ey = (b - a)[:, 0], (b - a)[:, 1]  # (E,)
    t = ((px - a[:, 0]) * ex + (py - a[:, 1]) * ey) / (ex * ex + ey * ey)
    t = np.clip(t, 0.0, 1.0)
    dist = np.hypot(px - (a[:, 0] + t * ex), py - (a[:, 1] + t * ey)).min(axis=1)
    ay, by = a[:, 1], b[:, 1]
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xcross = a[:, 0] + (py - ay) * (b[:, 0] - a[:, 0]) / (by - ay)
    inside = (np.count_nonzero(straddle & (px < xcross), axis=1) % 2) == 1
    return np.where(inside, -dist, dist)


def own_signed_distance(obstacle, pts: np.ndarray) -> np.ndarray:
    """Signed distance (m) from points (N, 2) to an obstacle, negative inside."""
    pts = np.asarray(pts, dtype=float)
    if isinstance(obstacle, Circle):
        return np.hypot(pts[:, 0] - obstacle.center[0], pts[:, 1] - obstacle.center[1]) - obstacle.radius
    if isinstance(obstacle, Rectangle):
        return polygon_signed_distance(rect_corners(obstacle), pts) - obstacle.rounding
    if isinstance(obstacle, Polygon):
        return polygon_signed_distance(np.asarray(obstacle.vertices), pts) - obstacle.rounding
    raise TypeError(f"no reference distance for {type(obstacle).__name__}")


def sampled_clearance(seg: PHQuintic, obstacle) -> float:
    """Dense sampling of the parameter, then a dense second pass around each
    of the few lowest local minima of the samples."""
    ts = np.linspace(0.0, 1.0, N_SAMPLES)
    d = own_signed_distance(obstacle, seg.point(ts))
    best = float(d.min())
    interior = np.flatnonzero((d[1:-1] <= d[:-2]) & (d[1:-1] <= d[2:])) + 1
    cands = np.concatenate([interior, [0, len(ts) - 1]])
    for i in cands[np.argsort(d[cands])][:8]:
        lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, len(ts) - 1)]
        best = min(best, float(own_signed_distance(obstacle, seg.point(np.linspace(lo, hi, 2001))).min()))
    return best


def curvature_from_derivatives(seg: PHQuintic, ts: np.ndarray) -> np.ndarray:
    """kappa = cross(r', r'') / |r'|^3 from ``derivative(t, 1)``, ``(t, 2)``."""
    d1 = np.asarray(seg.derivative(ts, 1))
    d2 = np.asarray(seg.derivative(ts, 2))
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    return cross / np.hypot(d1[:, 0], d1[:, 1]) ** 3


def curvature_fd(seg: PHQuintic, ts: np.ndarray, h: float = 0.01) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(kappa, r', r'') by 7-point finite differences of ``point``."""
    return fd_curvature(seg, ts, h)


def verify_single_quintic(r: PlanResult, start: Pose, goal: Pose, obstacles, kappa_max, d_safe) -> dict:
    """Independent re-verification of a result claimed feasible."""
    assert r.feasible and r.reason is None
    assert r.path is not None and len(r.path.segments) == 1
    seg = r.path.segments[0]
    cps = np.asarray(seg.control_points, dtype=float)
    # End poses: from the control points and from point / derivative.
    assert np.hypot(*(cps[0] - np.array(start.position))) <= POSE_TOL * max(1.0, start.distance_to(goal))
    assert np.hypot(*(cps[5] - np.array(goal.position))) <= POSE_TOL * max(1.0, start.distance_to(goal))
    assert angle_diff(math.atan2(*(cps[1] - cps[0])[::-1]), start.heading) <= POSE_TOL
    assert angle_diff(math.atan2(*(cps[5] - cps[4])[::-1]), goal.heading) <= POSE_TOL
    ends = np.asarray(seg.point(np.array([0.0, 1.0])))
    assert np.allclose(ends, [start.position, goal.position], atol=1e-9 * max(1.0, r.path.length))
    tang = np.asarray(seg.derivative(np.array([0.0, 1.0]), 1))
    assert angle_diff(math.atan2(tang[0, 1], tang[0, 0]), start.heading) <= POSE_TOL
    assert angle_diff(math.atan2(tang[1, 1], tang[1, 0]), goal.heading) <= POSE_TOL
    # Clearance.
    clear = min((sampled_clearance(seg, o) for o in obstacles), default=math.inf)
    assert clear >= d_safe - SAMPLE_CLEAR_TOL, f"sampled clearance {clear} < d_safe {d_safe}"
    if obstacles:
        assert clear > 0.0
    # Curvature from the derivatives, cross-checked by finite differences.
    ts = np.linspace(0.0, 1.0, N_SAMPLES)
    k_der = curvature_from_derivatives(seg, ts)
    k_fd, d1_fd, d2_fd = curvature_fd(seg, ts)
    d1 = np.asarray(seg.derivative(ts, 1))
    d2 = np.asarray(seg.derivative(ts, 2))
    assert np.max(np.abs(d1 - d1_fd)) <= 1e-6 * np.max(np.abs(d1))
    assert np.max(np.abs(d2 - d2_fd)) <= 1e-5 * np.max(np.abs(d2)) + 1e-9 * np.max(np.abs(d1))
    kmax = float(np.max(np.abs(k_der)))
    assert float(np.max(np.abs(k_fd))) == pytest.approx(kmax, rel=1e-5, abs=1e-12)
    if kappa_max is not None:
        assert kmax <= kappa_max * (1 + SAMPLE_KAPPA_REL), f"sampled |kappa| {kmax} > kappa_max {kappa_max}"
    # The reported metrics agree with the path (sampled max <= exact max).
    assert kmax <= r.max_curvature * (1 + SAMPLE_KAPPA_REL) + 1e-12
    poly = float(np.sum(np.hypot(*np.diff(seg.point(ts), axis=0).T)))
    assert poly == pytest.approx(r.length, rel=1e-6)
    return {"clearance": clear, "kappa": kmax}


def test_own_signed_distance():
    pts = np.array([(15.5, 23.0), (15.5, 24.0), (20.5, 23.0), (15.5, 25.5), (19.5, 24.5), (14.0, 6.0)])
    assert np.allclose(own_signed_distance(PAPER_OBST, pts), [-1.5, -0.5, 1.0, 1.0, 0.0, 15.5])
    assert np.allclose(own_signed_distance(Circle((0, 0), 2), np.array([(0, 0), (1, 0), (3, 0)])), [-2, -1, 1])
    sq = Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    assert np.allclose(own_signed_distance(sq, np.array([(1, 1), (3, 1), (3, 3), (1, 0.25)])),
                       [-1, 1, math.sqrt(2), -0.25])
    # Our rectangle corners agree with the core's.
    r = Rectangle((3, 4), 5, 2, angle=0.7)
    mine = {tuple(np.round(p, 9)) for p in rect_corners(r)}
    core = {tuple(np.round(p, 9)) for p in np.asarray(r.vertices)}
    assert mine == core


def test_own_distance_agrees_with_shapely():
    if shapely is None:
        pytest.skip("shapely not installed")
    rng = np.random.default_rng(11)
    pts = rng.uniform(-10, 40, (3000, 2))
    shapes = [PAPER_OBST, Rectangle((3, 4), 5, 2, angle=0.7), _star_polygon(rng, (10, 12), 6.0, 7)]
    for o in shapes:
        verts = rect_corners(o) if isinstance(o, Rectangle) else np.asarray(o.vertices)
        poly = ShPolygon(verts)
        ref = shapely.distance(poly.exterior, shapely.points(pts))
        ref = np.where(shapely.contains(poly, shapely.points(pts)), -ref, ref)
        assert np.max(np.abs(own_signed_distance(o, pts) - ref)) < 1e-12
        # and with the core's (unsigned) distance
        core = np.array([o.distance_to(p) for p in pts[:300]])
        assert np.max(np.abs(np.maximum(own_signed_distance(o, pts[:300]), 0.0) - core)) < 1e-9


def test_own_curvature_matches_core():
    for c in (PHQuintic.from_poses(PAPER_START, PAPER_GOAL), PHQuintic.from_poses((0, 0, 0.3), (5, -1, 2.5), 8.0, 3.0)):
        ts = np.linspace(0, 1, N_SAMPLES)
        k = np.max(np.abs(curvature_from_derivatives(c, ts)))
        assert k == pytest.approx(c.max_curvature, rel=1e-6)
        assert np.max(np.abs(curvature_fd(c, ts)[0])) == pytest.approx(k, rel=1e-7)


# ---------------------------------------------------------------------------
# Scenes
# ---------------------------------------------------------------------------
def _star_polygon(rng, center, size, n) -> Polygon:
    """A simple (star-shaped, possibly non-convex) polygon of radius ~size."""
    ang = 2 * math.pi * (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / n + rng.uniform(0, 2 * math.pi)
    rad = size * rng.uniform(0.45, 1.0, n)
    return Polygon([(center[0] + r * math.cos(a), center[1] + r * math.sin(a)) for a, r in zip(ang, rad)])


def _unconstrained_curve(start: Pose, goal: Pose, kappa_max, objective: str, ratio) -> PHQuintic | None:
    """A coarse brute-force optimum without obstacles (40 x 40 per branch):
    where an obstacle must go to matter."""
    n = 40
    cap = math.inf
    if ratio is not None:
        free = brute_force(start, goal, (), kappa_max, 0.0, "length", n=n)
        if free is None:
            return None
        cap = ratio * free[0]
    found = brute_force(start, goal, (), kappa_max, 0.0, objective, cap, n=n)
    if found is None:
        return None
    chord = start.distance_to(goal)
    return PHQuintic.from_poses(start, goal, found[2] * chord, found[3] * chord, select=found[1])


def _random_scene(rng, i: int, objective: str, ratio, on_curve: bool) -> dict:
    """Random poses (chord 10-100 m, any headings), kappa_max and d_safe
    relative to the chord, one obstacle (circle, rectangle, polygon by
    ``i % 3``) placed either near the chord or across the unconstrained
    optimum curve (so that it binds), never over an end."""
    chord = float(rng.uniform(10, 100))
    phi = float(rng.uniform(-math.pi, math.pi))
    x0, y0 = (float(v) for v in rng.uniform(-50, 50, 2))
    start = Pose(x0, y0, float(rng.uniform(0, 2 * math.pi)))
    goal = Pose(x0 + chord * math.cos(phi), y0 + chord * math.sin(phi), float(rng.uniform(0, 2 * math.pi)))
    kappa_max = float(rng.choice([2.0, 4.0, 8.0, 16.0])) / chord
    d_safe = float(rng.choice([0.0, 0.02, 0.05])) * chord
    curve = _unconstrained_curve(start, goal, kappa_max, objective, ratio) if on_curve else None
    for _ in range(100):
        size = float(rng.uniform(0.04, 0.15)) * chord
        if curve is not None:
            t = float(rng.uniform(0.25, 0.75))
            cx, cy = (float(v) for v in np.asarray(curve.point(t)) + rng.uniform(-0.5, 0.5, 2) * size)
        else:
            frac = float(rng.uniform(0.3, 0.7))
            lateral = float(rng.uniform(-0.12, 0.12)) * chord
            cx = x0 + frac * chord * math.cos(phi) - lateral * math.sin(phi)
            cy = y0 + frac * chord * math.sin(phi) + lateral * math.cos(phi)
        kind = i % 3
        if kind == 0:
            obs = Circle((cx, cy), size)
        elif kind == 1:
            height = float(rng.uniform(0.3, 1.0)) * size
            obs = Rectangle((cx, cy), 2 * size, height, angle=float(rng.uniform(0, math.pi)))
        else:
            obs = _star_polygon(rng, (cx, cy), size, int(rng.integers(5, 9)))
        if min(obs.distance_to(start.position), obs.distance_to(goal.position)) > d_safe + 0.05 * chord:
            break
    scene = dict(start=start, goal=goal, obstacles=[obs], kappa_max=kappa_max, d_safe=d_safe, objective=objective)
    if ratio is not None:
        scene["max_length_ratio"] = ratio
    return scene


def _scenes() -> dict[str, dict]:
    scenes: dict[str, dict] = {}
    paper = dict(start=PAPER_START, goal=PAPER_GOAL, obstacles=[PAPER_OBST], d_safe=1.0)
    for k in (0.2, 0.35, 0.5):
        scenes[f"paper-k{k}-energy"] = dict(paper, kappa_max=k, objective="energy")
    scenes["paper-k0.35-length"] = dict(paper, kappa_max=0.35, objective="length")
    scenes["paper-k0.5-length-cap"] = dict(paper, kappa_max=0.5, objective="length", max_length_ratio=1.25)
    scenes["paper-k0.35-energy-cap"] = dict(paper, kappa_max=0.35, objective="energy", max_length_ratio=1.25)
    scenes["paper-k0.1-energy"] = dict(paper, kappa_max=0.1, objective="energy")
    scenes["paper-k0.1-length-cap"] = dict(paper, kappa_max=0.1, objective="length", max_length_ratio=1.25)
    rng = np.random.default_rng(20240611)
    for i in range(24):
        objective, ratio, on_curve = ("energy", "length")[i % 2], (None, 1.25)[(i // 2) % 2], i < 12
        s = _random_scene(rng, i, objective, ratio, on_curve)
        scenes[f"random{i:02d}-{type(s['obstacles'][0]).__name__}-{objective}" + ("-cap" if ratio else "")
               + ("-oncurve" if on_curve else "-nearchord")] = s
    # Constructed infeasible scenes: a wall across the chord too close to
    # the ends for the curvature bound, and an end pose boxed in.
    scenes["wall-infeasible"] = dict(
        start=Pose(0, 0, 0.0), goal=Pose(30, 0, 0.0), obstacles=[Rectangle((15, 0), 2, 40)],
        kappa_max=0.1, d_safe=1.0, objective="length")
    # A scene where the length cap is the active constraint (found by an
    # earlier version of the generator above).
    scenes["lengthcap-stall-energy"] = dict(
        start=Pose(-18.084846235881923, 28.563372159147605, 0.1130639126273555),
        goal=Pose(-33.888023486241195, 13.785688880044919, 5.84533469019052),
        obstacles=[Rectangle((-24.142130405942627, 24.24002045632275), 5.086207685410492, 2.0270663269316245,
                             angle=2.9586323142228816)],
        kappa_max=0.18487629881565285, d_safe=1.0818044350802782, objective="energy", max_length_ratio=1.25)
    scenes["tight-circle-infeasible"] = dict(
        start=Pose(0, 0, math.pi / 2), goal=Pose(20, 0, -math.pi / 2), obstacles=[Circle((10, 0), 9.0)],
        kappa_max=0.08, d_safe=0.5, objective="energy")
    return scenes


SCENES = _scenes()


@functools.lru_cache(maxsize=None)
def scene_outcome(name: str):
    """(solver result, brute optimum or None, length cap) of a scene."""
    s = SCENES[name]
    ratio = s.get("max_length_ratio")
    cap = math.inf
    if ratio is not None:
        cap = ratio * free_length(s["start"], s["goal"], s["kappa_max"])
    r = plan_curvature(s["start"], s["goal"], s["obstacles"], s["kappa_max"], s["d_safe"],
                       objective=s["objective"], max_length_ratio=ratio)
    brute = brute_force(s["start"], s["goal"], s["obstacles"], s["kappa_max"], s["d_safe"], s["objective"], cap)
    return r, brute, cap


def _value(r: PlanResult, objective: str) -> float:
    return r.bending_energy if objective == "energy" else r.length


# Scenes where the solver's objective is known to exceed brute force by more
# than OBJ_SLACK: none since the solver's finer passes and window search (the
# four scenes a fixed-direction pattern search stalled on are kept in SCENES:
# paper-k0.35-energy-cap, random07-Rectangle-length-cap-oncurve,
# random11-Polygon-length-cap-oncurve, lengthcap-stall-energy).
OBJECTIVE_KNOWN_FAILURES: dict[str, str] = {}


def _scene_params(known=None):
    known = known or {}
    return [pytest.param(n, marks=(pytest.mark.xfail(strict=True, reason=known[n]),) if n in known else (), id=n)
            for n in SCENES]


def test_scene_set_covers_the_brief():
    assert len(SCENES) >= 24
    assert set(OBJECTIVE_KNOWN_FAILURES) <= set(SCENES)
    outcomes = {n: scene_outcome(n) for n in SCENES}
    infeasible = [n for n, (_, b, _) in outcomes.items() if b is None]
    feasible = [n for n, (_, b, _) in outcomes.items() if b is not None]
    capped = [n for n, s in SCENES.items() if s.get("max_length_ratio") and outcomes[n][1] is not None]
    assert len(infeasible) >= 4, infeasible
    assert len(feasible) >= 16, feasible
    assert len(capped) >= 4, capped
    # The constraints matter: obstacles that bind (the optimum with them is
    # worse than the solver's without them) and caps that bind (the uncapped
    # solver's curve is longer than the cap).
    binding, cap_binding = [], []
    for n, (_, b, cap) in outcomes.items():
        if b is None:
            continue
        s = SCENES[n]
        free = plan_curvature(s["start"], s["goal"], (), s["kappa_max"], 0.0, objective=s["objective"],
                              max_length_ratio=s.get("max_length_ratio"))
        if not free.feasible or b[0] > _value(free, s["objective"]) * 1.01:
            binding.append(n)
        if math.isfinite(cap):
            un = plan_curvature(s["start"], s["goal"], s["obstacles"], s["kappa_max"], s["d_safe"],
                                objective=s["objective"])
            if un.length > cap:
                cap_binding.append(n)
    assert len(binding) >= 12, binding
    assert len(cap_binding) >= 4, cap_binding
    assert {s["objective"] for s in SCENES.values()} == {"energy", "length"}
    kinds = {type(o).__name__ for s in SCENES.values() for o in s["obstacles"]}
    assert kinds == {"Circle", "Rectangle", "Polygon"}
    assert {s["kappa_max"] for s in SCENES.values() if s["start"] == PAPER_START} >= {0.2, 0.35, 0.5}
    assert len({round(s["d_safe"], 9) for s in SCENES.values()}) >= 3
    chords = [s["start"].distance_to(s["goal"]) for n, s in SCENES.items() if n.startswith("random")]
    assert min(chords) >= 10 and max(chords) <= 100


@pytest.mark.parametrize("name", _scene_params())
def test_feasibility_agrees_with_brute_force(name):
    s = SCENES[name]
    r, brute, cap = scene_outcome(name)
    assert isinstance(r, PlanResult) and r.method == "curvature"
    if brute is not None:
        assert r.feasible, f"brute force found {brute} but the solver says: {r.reason}"
        # the brute optimum itself re-verifies independently (the reference is sound)
        chord = s["start"].distance_to(s["goal"])
        c = PHQuintic.from_poses(s["start"], s["goal"], brute[2] * chord, brute[3] * chord, select=brute[1])
        fake = PlanResult(phfast.PHPath([c]), True, None, "brute", r.case, length=c.length,
                          max_curvature=c.max_curvature)
        verify_single_quintic(fake, s["start"], s["goal"], s["obstacles"], s["kappa_max"], s["d_safe"])
        assert c.length <= cap
    if r.feasible:
        verify_single_quintic(r, s["start"], s["goal"], s["obstacles"], s["kappa_max"], s["d_safe"])
        assert r.length <= cap * (1 + 1e-9)
    else:
        assert isinstance(r.reason, str) and r.reason.strip()
        assert "no intermediate pose" not in r.reason


@pytest.mark.parametrize("name", _scene_params(OBJECTIVE_KNOWN_FAILURES))
def test_objective_within_one_percent_of_brute_force(name):
    s = SCENES[name]
    r, brute, _ = scene_outcome(name)
    if brute is None:  # nothing to compare (feasibility: the test above)
        return
    assert r.feasible
    value = r.bending_energy if s["objective"] == "energy" else r.length
    assert value <= brute[0] * OBJ_SLACK, f"solver {value} > brute {brute[0]} x {OBJ_SLACK} (brute {brute})"


def _least_clearing_kappa(s, cap) -> float:
    """Brute force: the least max curvature of a clearing curve within the cap."""
    chord, fa, fb, starts, goals = _brute_grid(s["start"], s["goal"], BRUTE_N)
    best = math.inf
    for branch in range(4):
        batch = _core.poses_batch(starts, goals, chord * fa, chord * fb, select=branch)
        idx = np.flatnonzero(batch.length <= cap)
        if not idx.size:
            continue
        clear = _core.min_clearance(batch.take(idx), list(s["obstacles"]))[0]
        ok = idx[(clear > 0) & (clear >= s["d_safe"] - CLEAR_RTOL * np.maximum(1.0, batch.length[idx]))]
        if ok.size:
            best = min(best, float(batch.max_curvature[ok].min()))
    return best


@pytest.mark.parametrize("name", [n for n in SCENES if "infeasible" in n or n in ("paper-k0.1-length-cap",)])
def test_infeasible_explanation_agrees_with_brute_force(name):
    """'the least-bent ... that clears ... has max curvature X': brute force
    finds no clearing curve bent less than X (up to 1 %), and X > kappa_max."""
    import re

    s = SCENES[name]
    r, brute, cap = scene_outcome(name)
    assert brute is None and not r.feasible
    least = _least_clearing_kappa(s, cap)
    m = re.search(r"has max curvature ([0-9.eE+-]+) 1/m > kappa_max", r.reason)
    if m is None:
        assert "keeps d_safe" in r.reason, r.reason
        assert least == math.inf
        return
    claimed = float(m.group(1))
    assert claimed > s["kappa_max"]
    assert least >= claimed * (1 - 0.01), (least, claimed)
    assert r.path is not None and r.max_curvature == pytest.approx(claimed, rel=1e-3)


# ---------------------------------------------------------------------------
# free_length
# ---------------------------------------------------------------------------
def _free_pairs():
    rng = np.random.default_rng(99)
    pairs = [(PAPER_START, PAPER_GOAL, k) for k in (0.1, 0.2, 0.35, 0.5, None)]
    for _ in range(5):
        chord = float(rng.uniform(10, 100))
        phi = float(rng.uniform(-math.pi, math.pi))
        s = Pose(float(rng.uniform(-20, 20)), float(rng.uniform(-20, 20)), float(rng.uniform(0, 2 * math.pi)))
        g = Pose(s.x + chord * math.cos(phi), s.y + chord * math.sin(phi), float(rng.uniform(0, 2 * math.pi)))
        pairs.append((s, g, float(rng.choice([4.0, 8.0, 16.0])) / chord))
    return pairs


FREE_PAIRS = _free_pairs()


@pytest.mark.parametrize("start, goal, kappa_max", FREE_PAIRS, ids=[f"pair{i}" for i in range(len(FREE_PAIRS))])
def test_free_length_is_the_brute_force_shortest(start, goal, kappa_max):
    fl = free_length(start, goal, kappa_max)
    ref = brute_free_length(start, goal, kappa_max)
    chord = start.distance_to(goal)
    assert math.isfinite(ref), "scene meant to be flyable"
    assert math.isfinite(fl)
    assert fl >= chord * (1 - 1e-12)
    assert abs(fl - ref) <= 0.01 * ref, (fl, ref)
    # the curve behind it re-verifies (no obstacles: curvature and end poses)
    r = plan_curvature(start, goal, (), kappa_max, 0.0, objective="length")
    assert r.length == pytest.approx(fl, rel=1e-12)
    verify_single_quintic(r, start, goal, (), kappa_max, 0.0)


def test_free_length_never_shorter_than_the_chord():
    rng = np.random.default_rng(5)
    for _ in range(20):
        s = Pose(*(float(v) for v in rng.uniform(-10, 10, 2)), float(rng.uniform(0, 7)))
        g = Pose(*(float(v) for v in rng.uniform(-10, 10, 2)), float(rng.uniform(0, 7)))
        fl = free_length(s, g, None, grid=12)
        assert fl >= s.distance_to(g) * (1 - 1e-12)
    # straight flight: the chord exactly (up to the solver's resolution)
    assert free_length(Pose(0, 0, 0), Pose(25, 0, 0), 0.01) == pytest.approx(25.0, rel=1e-9)


@pytest.mark.parametrize(
    "start, goal, kappa_max",
    [(Pose(0, 0, 0), Pose(10, 0, math.pi / 2), 1e-3),  # a quarter turn needs >= 1571 m at kappa 1e-3
     (Pose(0, 0, 0), Pose(0, 10, math.pi), 5e-3)],  # a U-turn needs >= 628 m at kappa 5e-3
    ids=["quarter-turn", "u-turn"],
)
def test_free_length_inf_when_no_quintic_obeys_the_bound(start, goal, kappa_max):
    assert brute_free_length(start, goal, kappa_max) == math.inf
    assert free_length(start, goal, kappa_max) == math.inf
    # the turn forbids it: total turning / kappa_max exceeds any curve in k_range
    longest = max(float(_core.poses_batch([_pose_row(start)], [_pose_row(goal)], [12 * 10.0], [12 * 10.0],
                                          select=b).length[0]) for b in range(4))
    assert longest < (math.pi / 2) / kappa_max
    r = plan_curvature(start, goal, (), kappa_max, 0.0)
    assert not r.feasible and r.reason


# ---------------------------------------------------------------------------
# max_length_ratio
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("ratio", [1.02, 1.25, 2.0])
@pytest.mark.parametrize("objective", ["energy", "length"])
@pytest.mark.parametrize("kappa_max", [0.35, 0.5])
def test_max_length_ratio_caps_the_length(ratio, objective, kappa_max):
    r = plan_curvature(PAPER_START, PAPER_GOAL, [PAPER_OBST], kappa_max, 1.0, objective=objective,
                       max_length_ratio=ratio)
    fl = free_length(PAPER_START, PAPER_GOAL, kappa_max)
    if r.feasible:
        assert r.length <= ratio * fl * (1 + 1e-9)
        verify_single_quintic(r, PAPER_START, PAPER_GOAL, [PAPER_OBST], kappa_max, 1.0)
    else:
        assert "length <=" in r.reason, r.reason
    uncapped = plan_curvature(PAPER_START, PAPER_GOAL, [PAPER_OBST], kappa_max, 1.0, objective=objective)
    if objective == "energy":
        # the least-energy curve is a long loop: the cap must change the answer
        assert uncapped.length > 2.0 * fl
        assert r.length < uncapped.length


@pytest.mark.parametrize("name", [n for n, s in SCENES.items() if s.get("max_length_ratio")])
def test_max_length_ratio_on_scenes(name):
    s = SCENES[name]
    r, _, _ = scene_outcome(name)
    if r.feasible:
        fl = free_length(s["start"], s["goal"], s["kappa_max"])
        assert r.length <= s["max_length_ratio"] * fl * (1 + 1e-9)


# ---------------------------------------------------------------------------
# Not a grid artefact: the paper's scene at kappa_max = 0.35
# ---------------------------------------------------------------------------
def test_paper_scene_k035_is_feasible_not_a_grid_artefact():
    """The issue measured a feasible 37.5 m curve at k0 = 4.74 chord, k1 =
    1.18 chord (branch 0). The paper's symmetric scalings all hit the
    obstacle; a solver limited to them, or to a coarse grid without
    refinement of a narrow band, would report infeasible."""
    chord = PAPER_START.distance_to(PAPER_GOAL)
    issue = PHQuintic.from_poses(PAPER_START, PAPER_GOAL, 4.74 * chord, 1.18 * chord, select=0)
    assert issue.length == pytest.approx(37.5, abs=0.1)
    fake = PlanResult(phfast.PHPath([issue]), True, None, "issue", phfast.classify(PAPER_START, PAPER_GOAL),
                      length=issue.length, max_curvature=issue.max_curvature)
    verify_single_quintic(fake, PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0)

    for objective in ("energy", "length"):
        r = plan_curvature(PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0, objective=objective)
        assert r.feasible, r.reason
        verify_single_quintic(r, PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0)
        # every symmetric scaling (the paper's curvature manipulation) fails
        assert r.stages and not any(phfast.check_path(p, [PAPER_OBST], 0.35, 1.0)[0] for p in r.stages)
    # shortest: no longer than the issue's curve
    r = plan_curvature(PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0, objective="length")
    assert r.length <= issue.length * (1 + 1e-9)
    # short curves only (cap 1.25 x free length): still feasible
    r = plan_curvature(PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0, max_length_ratio=1.25)
    assert r.feasible, r.reason
    assert r.length <= 1.25 * free_length(PAPER_START, PAPER_GOAL, 0.35) * (1 + 1e-9)
    verify_single_quintic(r, PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0)
    # and via plan()
    r = phfast.plan(PAPER_START, PAPER_GOAL, [PAPER_OBST], 0.35, 1.0, method="curvature")
    assert r.feasible, r.reason
