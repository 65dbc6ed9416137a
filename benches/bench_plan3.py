"""Spatial PH quintics and plan3 against a numpy implementation, in one run.

    python benches/bench_plan3.py [--n 20000] [--repeat 2000]

Items: one call (``SpatialPHQuintic.from_poses`` + length + exact max
curvature + exact max torsion), the batch (``spatial_poses_batch``, the same
metrics), and a 3-D plan with one obstacle (``plan3``). The numpy reference
builds the same interpolant (given free angles ``(0, 0)``: the quaternion
Hermite construction of ``rust/phfast-core/src/spatial/hermite3.rs``,
vectorised over curves), its closed-form length, and the maxima by sampling
200 parameters (not exact: numpy has no root solver here, so the reference
does less work than phfast). The reference's control points are checked
against phfast's before timing. Times are medians; the machine is shared.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import phfast
from phfast import Pose3, Prism, SpatialPHQuintic, plan3, spatial_poses_batch

ANGLES = (0.0, 0.0)
#: The plan's length (m) before the clearance decision query (main at 61453c1): it must not grow.
PLAN_LENGTH = 61.24841449448061


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternion products of (..., 4) arrays (w, x, y, z)."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def conj(a: np.ndarray) -> np.ndarray:
    return a * np.array([1.0, -1.0, -1.0, -1.0])


I = np.array([0.0, 1.0, 0.0, 0.0])
_T = np.linspace(0, 1, 200)
#: Bernstein bases of degrees 2-4 at 200 parameters, built once.
_BASIS = {n: np.array([math.comb(n, i) * _T**i * (1 - _T) ** (n - i) for i in range(n + 1)]) for n in (2, 3, 4)}


def section(d: np.ndarray) -> np.ndarray:
    """Q(d) = sqrt|d| e^{k psi/2} e^{-j theta/2}, psi, theta the heading and pitch of d (N, 3)."""
    r = np.linalg.norm(d, axis=1)
    psi = np.arctan2(d[:, 1], d[:, 0])
    theta = np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1]))
    ek = np.stack([np.cos(psi / 2), 0 * psi, 0 * psi, np.sin(psi / 2)], axis=-1)
    ej = np.stack([np.cos(theta / 2), 0 * psi, -np.sin(theta / 2), 0 * psi], axis=-1)
    return np.sqrt(r)[:, None] * qmul(ek, ej)


def numpy_curves(starts: np.ndarray, goals: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Control points (N, 6, 3), length, sampled max |kappa| and |tau| of
    the interpolants with chord magnitudes and free angles (0, 0)."""
    p0, p5 = starts[:, :3], goals[:, :3]
    chord = np.linalg.norm(p5 - p0, axis=1)

    def direction(rows: np.ndarray) -> np.ndarray:
        h, p = rows[:, 3], rows[:, 4]
        return np.stack([np.cos(p) * np.cos(h), np.cos(p) * np.sin(h), np.sin(p)], axis=-1)

    d0, d1 = direction(starts) * chord[:, None], direction(goals) * chord[:, None]
    a0, a2 = section(d0), section(d1)  # e^{i 0} = 1
    x = qmul(qmul(a0, I), conj(a2))[:, 1:]
    c = 120 * (p5 - p0) - 15 * (d0 + d1) + 10 * x
    a1 = (section(c) - 3 * a0 - 3 * a2) / 4

    def h(a: np.ndarray, b: np.ndarray) -> np.ndarray:  # sym(a i b*)
        return (qmul(qmul(a, I), conj(b)) + qmul(qmul(b, I), conj(a)))[:, 1:] / 2

    # Bernstein coefficients of the hodograph A i A* (degree 4)
    hod = [h(a0, a0), h(a0, a1), (2 * h(a0, a2) + 4 * h(a1, a1)) / 6, h(a1, a2), h(a2, a2)]
    cp = np.empty((len(p0), 6, 3))
    cp[:, 0] = p0
    for k in range(5):
        cp[:, k + 1] = cp[:, k] + hod[k] / 5
    sig = [np.sum(a0 * a0, 1), np.sum(a0 * a1, 1), (np.sum(a0 * a2, 1) + 2 * np.sum(a1 * a1, 1)) / 3,
           np.sum(a1 * a2, 1), np.sum(a2 * a2, 1)]
    length = sum(sig) / 5
    d1c, d2c, d3c = 5 * np.diff(cp, axis=1), 20 * np.diff(cp, 2, axis=1), 60 * np.diff(cp, 3, axis=1)
    r1 = np.einsum("it,nic->ntc", _BASIS[4], d1c)
    r2 = np.einsum("it,nic->ntc", _BASIS[3], d2c)
    r3 = np.einsum("it,nic->ntc", _BASIS[2], d3c)
    cr = np.cross(r1, r2)
    c2 = np.einsum("ntc,ntc->nt", cr, cr)
    kappa = np.sqrt(c2) / np.linalg.norm(r1, axis=2) ** 3
    tau = np.abs(np.einsum("ntc,ntc->nt", cr, r3)) / np.maximum(c2, 1e-300)
    return cp, length, kappa.max(1), tau.max(1)


def median_time(fn, repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000, help="curves in the batch (default %(default)s)")
    ap.add_argument("--repeat", type=int, default=2000, help="single calls timed (default %(default)s)")
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    starts = np.column_stack([rng.uniform(-50, 50, (a.n, 3)), rng.uniform(0, 2 * np.pi, a.n),
                              rng.uniform(-0.4, 0.4, a.n)])
    goals = np.column_stack([rng.uniform(-50, 50, (a.n, 3)), rng.uniform(0, 2 * np.pi, a.n),
                             rng.uniform(-0.4, 0.4, a.n)])
    batch = spatial_poses_batch(starts, goals, angles=ANGLES)
    cp, length, _, _ = numpy_curves(starts, goals)
    err = float(np.abs(cp - batch.control_points).max() / np.abs(cp).max())
    assert err < 1e-9, f"numpy reference differs from phfast by {err:g} (relative)"
    assert np.allclose(length, batch.length, rtol=1e-10)
    s0, g0 = Pose3(*starts[0]), Pose3(*goals[0])

    def one() -> None:
        c = SpatialPHQuintic.from_poses(s0, g0, angles=ANGLES)
        c.length, c.max_curvature, c.max_torsion

    one1 = starts[:1], goals[:1]
    t_one = median_time(one, a.repeat)
    t_one_np = median_time(lambda: numpy_curves(*one1), a.repeat)

    def full_batch() -> None:
        b = spatial_poses_batch(starts, goals, angles=ANGLES)
        b.length, b.max_curvature, b.max_torsion

    t_batch = median_time(full_batch, 3)
    t_batch_np = median_time(lambda: numpy_curves(starts, goals), 3)
    s, g = Pose3(0, 0, 10, 0, 0), Pose3(60, 0, 12, 0, 0)
    wall = Prism([(25, -8), (35, -8), (35, 8), (25, 8)], 0, 15)
    t_plan = median_time(lambda: plan3(s, g, [wall], 0.2, 1.0, gamma_max=0.5), 20)
    r = plan3(s, g, [wall], 0.2, 1.0, gamma_max=0.5)
    assert r.feasible and r.length <= PLAN_LENGTH * (1 + 1e-12), f"the plan grew: {r.length!r} m > {PLAN_LENGTH!r} m"
    print(f"phfast {phfast.__version__ if hasattr(phfast, '__version__') else ''}; numpy reference max relative "
          f"control-point difference {err:.2g}")
    print("| item | phfast | numpy (sampled maxima) | ratio |\n|---|---:|---:|---:|")
    print(f"| one call: from_poses + length + max kappa + max torsion | {t_one * 1e6:.1f} µs | "
          f"{t_one_np * 1e6:.1f} µs | {t_one_np / t_one:.1f}x |")
    print(f"| batch of {a.n}: same metrics | {t_batch / a.n * 1e6:.2f} µs/curve | {t_batch_np / a.n * 1e6:.2f} "
          f"µs/curve | {t_batch_np / t_batch:.1f}x |")
    print(f"| plan3, one prism (over it), {r.length:.4f} m | {t_plan * 1e3:.2f} ms | - | |")


if __name__ == "__main__":
    main()
