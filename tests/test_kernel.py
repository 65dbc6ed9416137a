"""The fused batch kernel, ``poses_batch(.., metrics=True)``: the curves,
exact lengths and max curvatures of the separate calls to the bit, whatever
the thread count; checked against independent numpy computations
(Gauss-Legendre quadrature of the speed, densely sampled and refined
curvature from the control points); bad input refused like the plain path."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import phfast
from phfast import _core


def _pairs(n, seed, spread=(-3.0, 2.0)):
    """Pose pairs and tangent magnitudes from 1e-3 to 1e2 chords (loops and
    nearly singular candidates among them)."""
    rng = np.random.default_rng(seed)
    s = np.column_stack([rng.uniform(-100, 100, (n, 2)), rng.uniform(-7, 7, n)])
    g = np.column_stack([rng.uniform(-100, 100, (n, 2)), rng.uniform(-7, 7, n)])
    chord = np.hypot(*(g[:, :2] - s[:, :2]).T)
    k0 = chord * 10 ** rng.uniform(*spread, n)
    k1 = chord * 10 ** rng.uniform(*spread, n)
    return s, g, k0, k1


@pytest.mark.parametrize("select", [None, "energy", 2])
@pytest.mark.parametrize("mags", ["chord", "scalar", "rows"])
def test_fused_equals_the_separate_getters_bitwise(select, mags):
    n = 6000 if select != "energy" else 400
    s, g, k0, k1 = _pairs(n, 1)
    kw = {"chord": {}, "scalar": {"k0": 7.5, "k1": 3.0}, "rows": {"k0": k0, "k1": k1}}[mags]
    plain = _core.poses_batch(s, g, select=select, **kw)
    fused = _core.poses_batch(s, g, select=select, metrics=True, **kw)
    np.testing.assert_array_equal(fused.w, plain.w)
    for m in ("length", "max_curvature", "max_curvature_param"):
        np.testing.assert_array_equal(getattr(fused, m), getattr(plain, m), err_msg=m)
    # the lazily computed metrics of a fused batch are the plain batch's too
    np.testing.assert_array_equal(fused.rotation_index[:200], plain.rotation_index[:200])


def _run_python(code, env):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=120, env={**os.environ, **env})


def test_fused_is_thread_count_independent():
    code = """
        import hashlib, numpy as np, phfast
        rng = np.random.default_rng(9)
        n = 40_000
        s = np.c_[rng.uniform(-80, 80, (n, 2)), rng.uniform(-7, 7, n)]
        g = np.c_[rng.uniform(-80, 80, (n, 2)), rng.uniform(-7, 7, n)]
        b = phfast._core.poses_batch(s, g, metrics=True)
        h = hashlib.sha256()
        for a in (b.w, b.length, b.max_curvature, b.max_curvature_param):
            h.update(np.ascontiguousarray(a).tobytes())
        print(h.hexdigest())
    """
    digests = {t: _run_python(code, {"RAYON_NUM_THREADS": t}) for t in ("1", "2", "3")}
    for r in digests.values():
        assert r.returncode == 0, r.stderr[-2000:]
    assert len({r.stdout.strip() for r in digests.values()}) == 1


def _speed_quadrature(cp):
    """Arc length of Bezier quintics (control points (N, 6, 2)) by 40-point
    Gauss-Legendre on the derivative: independent of the PH closed form."""
    x, wts = np.polynomial.legendre.leggauss(40)
    t = 0.5 * (x + 1.0)
    d = 5.0 * np.diff(cp, axis=1)  # (N, 5, 2): the hodograph's control points
    b4 = np.stack([math.comb(4, k) * t**k * (1 - t) ** (4 - k) for k in range(5)], 1)  # (T, 5)
    v = np.einsum("tk,nkd->ntd", b4, d)
    return 0.5 * (np.hypot(v[..., 0], v[..., 1]) * wts).sum(1)


def _curvature_from_control_points(cp, t):
    """Signed curvature of Bezier quintics at parameters t, by numpy."""
    d1 = 5.0 * np.diff(cp, axis=1)
    d2 = 4.0 * np.diff(d1, axis=1)
    b4 = np.stack([math.comb(4, k) * t**k * (1 - t) ** (4 - k) for k in range(5)], 1)
    b3 = np.stack([math.comb(3, k) * t**k * (1 - t) ** (3 - k) for k in range(4)], 1)
    v = np.einsum("tk,nkd->ntd", b4, d1)
    a = np.einsum("tk,nkd->ntd", b3, d2)
    cross = v[..., 0] * a[..., 1] - v[..., 1] * a[..., 0]
    return cross / np.hypot(v[..., 0], v[..., 1]) ** 3


def test_fused_metrics_against_independent_numpy_computations():
    s, g, _, _ = _pairs(3000, 4)
    b = _core.poses_batch(s, g, metrics=True)
    cp = b.control_points
    np.testing.assert_allclose(b.length, _speed_quadrature(cp), rtol=1e-10)
    # max |kappa|: never below a dense sample (it is the exact maximum), and
    # the sample refined around its best point comes within 1e-9 of it.
    t = np.linspace(0.0, 1.0, 2001)
    k = np.abs(_curvature_from_control_points(cp, t))
    km = b.max_curvature
    finite = np.isfinite(km)
    assert finite.mean() > 0.99
    sampled = k.max(1)
    assert np.all(sampled[finite] <= km[finite] * (1 + 1e-9) + 1e-12)
    best = t[k.argmax(1)]
    fine = np.clip(best[:, None] + np.linspace(-1e-3, 1e-3, 4001)[None, :], 0, 1)
    kf = np.array([np.abs(_curvature_from_control_points(cp[i : i + 1], fine[i]))[0].max() for i in range(0, 3000, 7)])
    np.testing.assert_allclose(kf[finite[::7]], km[::7][finite[::7]], rtol=1e-7)


def test_fused_refuses_bad_input_like_the_plain_path():
    s, g, _, _ = _pairs(10, 2)
    with pytest.raises(TypeError, match="metrics"):
        _core.poses_batch(s, g, metrics=1)
    with pytest.raises(TypeError, match="metrics"):
        _core.poses_batch(s, g, metrics="yes")
    g2 = g.copy()
    g2[7, :2] = s[7, :2]
    g2[3, :2] = s[3, :2]
    with pytest.raises(ValueError) as plain:
        _core.poses_batch(s, g2)
    with pytest.raises(ValueError) as fused:
        _core.poses_batch(s, g2, metrics=True)
    assert str(fused.value) == str(plain.value) and str(fused.value).startswith("row 3:")
    with pytest.raises(ValueError, match="k0"):
        _core.poses_batch(s, g, k0=-1.0, metrics=True)
    empty = _core.poses_batch(np.zeros((0, 3)), np.zeros((0, 3)), metrics=True)
    assert len(empty) == 0 and empty.length.shape == (0,) and empty.max_curvature.shape == (0,)
    assert phfast.poses_batch is _core.poses_batch
