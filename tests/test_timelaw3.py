"""The time-optimal speed law of spatial paths (flight/cells3.py, the
spatial branch of flight/timelaw.py) and the setpoints it gives.

Independent references: the cells' max |kappa| against dense sampling of
the sub-curve with golden-section refinement (our own Bezier curvature,
flight3_ref.frenet) and against SpatialPHQuintic(...).max_curvature built
one by one; the law's limits at every setpoint and on a dense re-sampling
of every segment (our own curvature, our own quadrature of s(t) from
timelaw_ref); |dV/dt| by finite differences; planar data (z constant,
pitch 0) against the planar law of the planar path.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from flight3_ref import bezier, frenet, locate, param_at_length, pose3, spatial_paths
from timelaw_ref import own_length_at, own_speed

import phfast
from phfast._core import SpatialPHPath, SpatialPHQuintic
from phfast.flight import SpeedLimits, SpeedProfile, setpoints, speed_profile
from phfast.flight.cells3 import bezier_points, cell_max_curvature3, max_curvature_param3, sub_generators3
from phfast.flight.spatial import Setpoints3, spatial_setpoints

PATHS = spatial_paths()
GOLD = (math.sqrt(5) - 1) / 2


def _own_kappa(cp: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.asarray(frenet(cp, np.asarray(t, dtype=float))["curvature"], dtype=float)


def dense_max_kappa(cp: np.ndarray, t0: float, t1: float, n: int = 2001) -> float:
    """max |kappa| on [t0, t1]: dense sampling, then golden-section search
    on the bracket around the best sample (our own curvature)."""
    t = np.linspace(t0, t1, n)
    k = _own_kappa(cp, t)
    i = int(np.argmax(k))
    best = float(k[i])
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, n - 1)]
    for _ in range(80):
        a, b = hi - GOLD * (hi - lo), lo + GOLD * (hi - lo)
        ka, kb = _own_kappa(cp, np.array([a, b]))
        best = max(best, float(ka), float(kb))
        if ka >= kb:
            hi = b
        else:
            lo = a
    return best


def _cells(path: SpatialPHPath, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per segment: the whole segment, random pieces, a tiny and a short end piece."""
    idx, t0, t1 = [], [], []
    for j in range(len(path.segments)):
        a = np.sort(rng.uniform(0, 1, (6, 2)), axis=1)
        pieces = [(0.0, 1.0), (0.0, 0.5), (0.5, 1.0), (0.3, 0.3 + 1e-4), (0.999, 1.0), *map(tuple, a)]
        for lo, hi in pieces:
            idx.append(j)
            t0.append(lo)
            t1.append(hi)
    return np.array(idx), np.array(t0), np.array(t1)


@pytest.mark.parametrize("name", sorted(PATHS))
def test_cell_max_curvature_against_dense_sampling_and_one_by_one(name: str) -> None:
    path = PATHS[name]
    rng = np.random.default_rng(14)
    idx, t0, t1 = _cells(path, rng)
    segs = path.segments
    a = np.array([q.a for q in segs])[idx]
    cp = np.array([q.control_points for q in segs])[idx]
    got = cell_max_curvature3(a, cp, t0, t1)  # one batch call for all cells
    subs = sub_generators3(a, t0, t1)
    p0s = bezier_points(cp, t0)
    interior = 0
    for i in range(len(idx)):
        q = segs[idx[i]]
        ref = dense_max_kappa(q.control_points, t0[i], t1[i])
        assert got[i] == pytest.approx(ref, rel=1e-7), (i, t0[i], t1[i])
        assert got[i] >= ref * (1 - 1e-9)  # never below the curve's own maximum
        ends = max(_own_kappa(q.control_points, np.array([t0[i], t1[i]])))
        interior += ref > ends * (1 + 1e-6)
        one = SpatialPHQuintic(tuple(p0s[i]), subs[i])  # the same piece built alone
        assert one.max_curvature == pytest.approx(got[i], rel=1e-13)
        u = np.linspace(0.0, 1.0, 11)  # and it is the piece of the curve
        scale = max(1.0, q.length)
        np.testing.assert_allclose(one.point(u), q.point(t0[i] + (t1[i] - t0[i]) * u), atol=1e-10 * scale)
        assert one.length == pytest.approx(q.arc_length(t1[i]) - q.arc_length(t0[i]), rel=1e-9, abs=1e-12 * scale)
    if name in ("tight", "many", "hairpin", "climb_over"):
        assert interior > 0  # the maximum is inside some cell: an end-point rule would fail above


def _limits(path: SpatialPHPath, kind: str) -> SpeedLimits:
    """Limits scaled to the path: the lateral limit binds at the tightest turn."""
    v = 20.0 if path.length > 1 else 0.05
    lat = 0.25 * v * v * path.max_curvature
    along = v * v / path.length
    if kind == "lat":
        return SpeedLimits(0.0, v, a_lat_max=lat)
    if kind == "bank":
        return SpeedLimits(0.0, v, bank_max=math.atan(lat / phfast.flight.G0), a_long_max=along)
    return SpeedLimits(0.0, v, a_lat_max=lat, a_long_max=along)


def _dense(path: SpatialPHPath, n: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    """Arc lengths (core) and our own |kappa| on a dense grid of every segment."""
    ss, ks = [], []
    t = np.linspace(0.0, 1.0, n)
    off = 0.0
    for q in path.segments:
        ss.append(off + np.asarray(q.arc_length(t), dtype=float))
        ks.append(_own_kappa(q.control_points, t))
        off += q.length
    return np.minimum(np.concatenate(ss), path.length), np.concatenate(ks)


def check_spatial_setpoints(path: SpatialPHPath, sp: Setpoints3, prof: SpeedProfile, lim: SpeedLimits,
                            rate: float) -> None:
    L = path.length
    assert sp.t[0] == 0.0 and sp.t[-1] == prof.duration and sp.s[-1] == L
    n = len(sp) - 1
    np.testing.assert_array_equal(sp.t[:-1], np.arange(n) / rate)
    s_own = own_length_at(prof, sp.t)  # our own quadrature of dt = ds / V
    assert np.max(np.abs(sp.s - s_own)) <= 1e-9 * L
    pos = np.column_stack([sp.x, sp.y, sp.z])
    np.testing.assert_array_equal(pos, path.point_at_length(sp.s))
    seg, _, local = locate(path, sp.s)
    for j, q in enumerate(path.segments):  # the positions by our own arc-length inverse
        m = seg == j
        cp = q.control_points
        np.testing.assert_allclose(pos[m], bezier(cp, param_at_length(cp, np.minimum(local[m], q.length))),
                                   atol=1e-9 * max(1.0, L))
    np.testing.assert_allclose(sp.speed, own_speed(prof, s_own), rtol=1e-9)
    assert np.all(sp.speed >= lim.v_min * (1 - 1e-12)) and np.all(sp.speed <= lim.v_max * (1 + 1e-12))
    lat = lim.lateral
    assert lat is not None
    assert np.max(sp.speed ** 2 * sp.curvature) <= lat * (1 + 1e-12)
    s_d, k_d = _dense(path)
    a_d = own_speed(prof, s_d) ** 2 * k_d
    assert np.max(a_d) <= lat * (1 + 1e-12)
    assert np.max(a_d) <= prof.max_lateral_accel * (1 + 1e-12)
    assert np.max(a_d) >= 0.9 * lat  # the lateral limit binds: the law is not needlessly slow
    if lim.a_long_max is not None:
        dt = np.diff(sp.t)
        big = dt > 1e-6 / rate
        fd = np.abs(np.diff(sp.speed))[big] / dt[big]
        assert np.max(fd) <= lim.a_long_max * (1 + 1e-9) + 1e-12 * lim.v_max / np.min(dt[big])
        assert np.all(np.abs(prof.accel) <= lim.a_long_max * (1 + 1e-9))


@pytest.mark.parametrize("kind", ["lat", "bank", "both"])
@pytest.mark.parametrize("name", sorted(PATHS))
def test_spatial_law_holds_its_limits_at_setpoints_and_densely(name: str, kind: str) -> None:
    path = PATHS[name]
    lim = _limits(path, kind)
    prof = speed_profile(path, lim)
    rate = 200.0 / prof.duration  # about 200 setpoints on every scale
    sp = setpoints(path, rate, limits=lim)
    assert isinstance(sp, Setpoints3) and sp.t[-1] == prof.duration
    check_spatial_setpoints(path, sp, prof, lim, rate)
    again = spatial_setpoints(path, rate, profile=prof)
    np.testing.assert_array_equal(again.as_array(), sp.as_array())


def _planar_pair(poses: list[tuple[float, float, float]], z: float) -> tuple[phfast.PHPath, SpatialPHPath]:
    planar = phfast.PHPath.through_poses(poses)
    spatial = SpatialPHPath.through_poses([(x, y, z, h, 0.0) for x, y, h in poses])
    return planar, spatial


PLANAR = {
    "s_turns": [(0.0, 0.0, 0.0), (30.0, 10.0, 1.2), (45.0, 40.0, 2.9), (20.0, 60.0, -2.5), (0.0, 50.0, -1.0)],
    "hairpin": [(0.0, 0.0, 0.0), (5.0, 8.0, math.pi)],
    "long": [(0.0, 0.0, 0.3), (3e4, 1e4, -0.4)],
}


@pytest.mark.parametrize("kind", ["lat", "both"])
@pytest.mark.parametrize("name", sorted(PLANAR))
def test_planar_data_give_the_planar_law(name: str, kind: str) -> None:
    planar, spatial = _planar_pair(PLANAR[name], 120.0)
    for a, b in zip(planar.segments, spatial.segments):  # the same curves
        assert b.max_curvature == pytest.approx(a.max_curvature, rel=1e-12)
    lim = _limits(spatial, kind)
    p2, p3 = speed_profile(planar, lim, v_start=0.0), speed_profile(spatial, lim, v_start=0.0)
    assert len(p2.s) == len(p3.s)
    L, T = planar.length, p2.duration
    np.testing.assert_allclose(p3.s, p2.s, rtol=0, atol=1e-9 * L)
    np.testing.assert_allclose(p3.v, p2.v, rtol=0, atol=1e-9 * lim.v_max)
    np.testing.assert_allclose(p3.t, p2.t, rtol=0, atol=1e-9 * T)
    np.testing.assert_allclose(p3.kappa_max, p2.kappa_max, rtol=1e-9)
    rate = 100.0 / T
    s2, s3 = setpoints(planar, rate, profile=p2), setpoints(spatial, rate, profile=p3)
    n = min(len(s2), len(s3))
    assert abs(len(s2) - len(s3)) <= 1
    np.testing.assert_allclose(np.column_stack([s3.x, s3.y])[:n], np.column_stack([s2.x, s2.y])[:n],
                               atol=1e-9 * L)
    assert np.all(s3.z == 120.0) and np.all(np.abs(s3.climb_angle) <= 1e-12)


def test_tight_turn_below_v_min_is_refused_naming_place_and_bound() -> None:
    path = PATHS["tight"]
    k = path.max_curvature
    lat = 5.0
    need = math.sqrt(lat / k)
    lim = SpeedLimits(need * 1.5, 40.0, a_lat_max=lat)
    with pytest.raises(ValueError, match="limits") as e:
        speed_profile(path, lim)
    msg = str(e.value)
    m = re.search(r"at s = (\S+) m \(segment (\d+), \|kappa\| = (\S+) 1/m\).*speed <= (\S+) m/s, below v_min", msg)
    assert m is not None, msg
    s, j, kk, bound = float(m[1]), int(m[2]), float(m[3]), float(m[4])
    first = next(i for i, p in enumerate(path.segments) if math.sqrt(lat / p.max_curvature) < lim.v_min)
    assert j == first  # the first place along the path that is too tight
    q = path.segments[j]
    k, need = q.max_curvature, math.sqrt(lat / q.max_curvature)
    assert kk == pytest.approx(k, rel=1e-5) and bound == pytest.approx(need, rel=1e-5)
    # the place named is where the curve is that tight (our own curvature there)
    off = sum(p.length for p in path.segments[:j])
    t = float(param_at_length(q.control_points, np.array(s - off)))
    assert float(_own_kappa(q.control_points, np.array([t]))[0]) == pytest.approx(k, rel=1e-4)
    tt = max_curvature_param3(q)
    assert q.curvature(tt) == pytest.approx(q.max_curvature, rel=1e-9)
    with pytest.raises(ValueError, match="limits"):
        setpoints(path, 10.0, limits=lim)


def test_stationary_point_and_bad_arguments_are_refused() -> None:
    cusp = SpatialPHQuintic((0.0, 0.0, 0.0), np.array([[1.0, 0, 0, 0], [0, 0, 0, 0], [-1.0, 0, 0, 0]]))
    with pytest.raises(ValueError, match="path"):
        speed_profile(cusp, SpeedLimits(0.0, 10.0))
    path = PATHS["tight"]
    with pytest.raises(TypeError, match="limits"):
        speed_profile(path, (0.0, 10.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path"):
        speed_profile("path", SpeedLimits(0.0, 10.0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="v_start"):
        speed_profile(path, SpeedLimits(0.0, 10.0), v_start=11.0)
    other = speed_profile(PATHS["many"], SpeedLimits(0.0, 10.0))
    with pytest.raises(ValueError, match="profile"):
        spatial_setpoints(path, 10.0, profile=other)
    with pytest.raises(TypeError, match="profile"):
        spatial_setpoints(path, 10.0, profile=3.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="rate_hz"):
        setpoints(path, 1e12, limits=SpeedLimits(0.0, 10.0))  # refused before the cells


def test_a_spatial_quintic_law_is_its_one_segment_path_law() -> None:
    q = SpatialPHQuintic.from_poses(pose3(0, 0, 10, 0, 0), pose3(50, 20, 30, 150, 10))
    lim = SpeedLimits(0.0, 25.0, a_lat_max=4.0, a_long_max=2.0)
    a, b = speed_profile(q, lim), speed_profile(SpatialPHPath([q]), lim)
    np.testing.assert_array_equal(a.s, b.s)
    np.testing.assert_array_equal(a.v, b.v)
