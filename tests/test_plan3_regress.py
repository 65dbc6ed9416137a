"""plan3 does not get worse with the decision query: the paths of a set of
scenes are as long as (or shorter than) main's before the change (lengths
computed with main's build at 61453c1 and kept here), each re-verified
independently; and ``best_pieces`` picks exactly the pieces of a reference
written here the old way (every grid point's exact certified clearance by
``clearance3_matrix``, the rule of ``clear_mask``, climb by ``climb_mask``,
the shortest that passes)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from phfast import Box, Cylinder, Pose3, Sphere, plan3, spatial_poses_batch
from phfast.obstacles3 import clearance3_matrix
from phfast.planning.verify import clear_mask, climb_mask, kappa_mask
from phfast.planning3.candidates import candidates
from phfast.planning3.result import Bounds3
from phfast.planning3.segments import K_GRID, best_pieces
from test_plan3 import G, S, verified, wall

#: name -> (plan3 arguments, keywords, main's length in m, main's waypoint count)
SCENES = {
    "bench": ((S, G, [wall(8, 15)], 0.2, 1.0), {"gamma_max": 0.5}, 61.24841449448061, 1),
    "sphere": ((S, G, [Sphere((30, 0, 11), 5)], 0.2, 1.0), {"gamma_max": math.radians(35)}, 61.46592367896372, 1),
    "cylinder": ((S, G, [Cylinder((30, 1), 4, 0, 14, rounding=0.5)], 0.2, 1.0), {"gamma_max": math.radians(35)},
                 60.865920977647235, 1),
    "box": ((S, G, [Box((30, 0, 8), (6, 10, 20), yaw=0.4)], 0.2, 1.0), {"gamma_max": math.radians(35)},
            61.8374351541225, 1),
    "two": ((S, Pose3(80, 0, 12, 0, 0), [wall(400, 15), Sphere((50, 0, 14), 3)], 0.2, 1.0),
            {"gamma_max": math.radians(30)}, 81.88488311379697, 2),
    "torsion": ((S, Pose3(60, 8, 12, 0.2, 0.05), [Sphere((30, 2, 11), 5)], 0.2, 1.0), {}, 61.30361862659944, 1),
    "around": ((S, G, [wall(8, 400)], 0.2, 1.0), {"gamma_max": math.radians(30)}, 63.66467070409662, 1),
    "km": ((Pose3(0, 0, 1e5, 0, 0), Pose3(6e5, 0, 1.2e5, 0, 0), [wall(8, 15, 1e4)], 0.2e-4, 1e4), {"gamma_max": 0.5},
           612484.144944806, 1),
    "mm": ((Pose3(0, 0, 1e-2, 0, 0), Pose3(6e-2, 0, 1.2e-2, 0, 0), [wall(8, 15, 1e-3)], 200.0, 1e-3),
           {"gamma_max": 0.5}, 0.061248414494480596, 1),
    "d_safe_0": ((S, G, [wall(8, 15)], 0.2, 0.0), {"gamma_max": 0.5}, 60.78100998112545, 1),
    "three": ((S, Pose3(90, 5, 14, 0.1, 0), [Sphere((20, 0, 10), 3), Box((45, 2, 10), (4, 6, 12), yaw=0.3),
                                              Cylinder((70, 3), 3, 0, 16)], 0.25, 1.5), {"gamma_max": 0.6},
              91.12419422474326, 3),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_paths_are_no_longer_than_before(name: str) -> None:
    args, kw, before, waypoints = SCENES[name]
    r = plan3(*args, **kw)
    verified(r, args[2], args[3], args[4], kw.get("tau_max"), kw.get("gamma_max"))
    assert r.method == "waypoint" and len(r.waypoints) == waypoints
    assert r.length <= before * (1 + 1e-12), (r.length, before)  # the same path (bit for bit at 61453c1) or shorter


def reference_pieces(pairs, obstacles, bounds: Bounds3, angles: str) -> list[tuple[float, float, float] | None]:
    """The shortest (k0, k1, length) over the grid by the exact clearance, the old way."""
    out: list[tuple[float, float, float] | None] = []
    for a, b in pairs:
        chord = math.dist(a.position, b.position)
        best = None
        for f0 in K_GRID:
            for f1 in K_GRID:
                cur = spatial_poses_batch(np.array([[*a.position, a.heading, a.pitch]]),
                                          np.array([[*b.position, b.heading, b.pitch]]),
                                          k0=f0 * chord, k1=f1 * chord, angles=angles)
                ok = kappa_mask(cur.max_curvature, bounds.kappa_max)[0]
                if obstacles:
                    c = clearance3_matrix(cur.control_points, obstacles).min(axis=1)
                    ok = ok and clear_mask(c, bounds.d_safe, 1.0)[0]
                if ok and bounds.gamma_max is not None:
                    ok = climb_mask(np.array([cur[0].max_climb_angle]), bounds.gamma_max)[0]
                if ok and (best is None or cur.length[0] < best[2]):
                    best = (f0 * chord, f1 * chord, float(cur.length[0]))
        out.append(best)
    return out


@pytest.mark.parametrize("name", ["bench", "sphere", "box", "three"])
def test_best_pieces_equals_the_exact_reference(name: str) -> None:
    args, kw, _, _ = SCENES[name]
    s, g, obstacles, kappa, d_safe = args
    bounds = Bounds3(kappa, d_safe, None, kw.get("gamma_max"))
    pairs = [(s, g)] + [pair for c in candidates(s, g, obstacles[0], d_safe, bounds.gamma_max)
                        for pair in ((s, c.pose), (c.pose, g))]  # the direct pair: blocked (the plans insert)
    got = best_pieces(pairs, obstacles, bounds, "cubic")
    want = reference_pieces(pairs, obstacles, bounds, "cubic")
    assert sum(w is None for w in want) > 0 and sum(w is not None for w in want) > 0  # both outcomes
    for k, (p, w) in enumerate(zip(got, want)):
        if w is None:
            assert p is None, k
        else:
            assert p is not None, k
            assert p.k0 == pytest.approx(w[0], rel=1e-12) and p.k1 == pytest.approx(w[1], rel=1e-12), k
            assert p.length == pytest.approx(w[2], rel=1e-9), k
