"""A representative run of phfast's Rust extension for valgrind memcheck
(.ci/run): every binding entry that allocates or runs in parallel, once.
Small sizes: memcheck runs about 50x slower than native."""

import numpy as np

import phfast
from phfast import _core

rng = np.random.default_rng(0)
n = 2000
s = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
g = np.c_[rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 6.3, n)]
b = _core.poses_batch(s, g)
_ = (b.length, b.bending_energy, b.max_curvature, b.rotation_index, b.control_points, b.point(np.linspace(0, 1, 5)))
obs = [phfast.Circle((0, 0), 3), phfast.Rectangle((10, 10), 4, 2, 0.3), phfast.Polygon([(20, 0), (25, 1), (22, 6)])]
_core.min_clearance(b, obs, 1.0)
c = phfast.PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
_ = (c.sample(100), c.offset(0.5).points, c.sub_curve(0.2, 0.7).max_curvature, c.clearance(obs[1]))
path = phfast.PHPath.through_poses([(0, 0, 0), (10, 5, 1), (20, 0, 0)])
_ = (path.sample(50), path.min_clearance(obs), path.curvature_at_length(np.linspace(0, path.length, 9)))
paths = [phfast.PHPath([b[i]]) for i in range(12)]
_core.separation_matrix(paths, np.full(12, 10.0), return_certified=True)
r = phfast.plan((14, 6, np.radians(60)), (17, 40, np.radians(60)), [phfast.Rectangle((15.5, 23), 8, 3)], 0.2, 1.0)
assert r.feasible
for bad in (lambda: c.sample(10**12), lambda: phfast.PHQuintic((0, 0), [1e200, 1, 1]), lambda: _core._panic_for_tests("memcheck")):
    try:
        bad()
    except (MemoryError, ValueError, phfast.errors.PhFastError):
        pass
print("memcheck workload done")
