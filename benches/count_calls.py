"""Driver for instruction counts (noise-free on a shared machine): runs one
workload K times, to be run under callgrind and compared with ``none``.

    RAYON_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=/dev/null \\
        python benches/count_calls.py MODE K

(instructions per call or point) = (Collected(MODE, K) - Collected(none, K)) / (K * items).
Modes and their items per repetition: ``pose``, ``tuple``, ``list``, ``array``,
``npf`` (tuple of numpy.float64): one ``PHQuintic.from_poses``; ``rows`` /
``rows_array``: ``poses_batch`` of 5 000 rows given as a list of tuples / an
ndarray; ``single``: ``PHQuintic.point`` at 100 000 parameters; ``batch``:
``QuinticBatch.point``, 1 000 curves x 200; ``sample``: ``PHQuintic.sample(100000,
"param")``; ``path``: ``PHPath.sample(10000)``.
"""

from __future__ import annotations

import sys

import numpy as np

import phfast

mode, k = sys.argv[1], int(sys.argv[2])
s, g = (14.0, 6.0, 1.0471975511965976), (17.0, 40.0, 1.0471975511965976)
pairs = {"pose": (phfast.Pose(*s), phfast.Pose(*g)), "tuple": (s, g), "list": (list(s), list(g)),
         "array": (np.array(s), np.array(g)), "npf": (tuple(map(np.float64, s)), tuple(map(np.float64, g)))}
rng = np.random.default_rng(7)
S = np.c_[rng.uniform(-100, 100, (5000, 2)), rng.uniform(0, 6.28, 5000)]
G = np.c_[rng.uniform(-100, 100, (5000, 2)), rng.uniform(0, 6.28, 5000)]
St, Gt = [tuple(r) for r in S.tolist()], [tuple(r) for r in G.tolist()]
c = phfast.PHQuintic.from_poses((0, 0, 0), (10, 5, 1))
t = np.linspace(0, 1, 100_000)
b = phfast.poses_batch(S[:1000], G[:1000])
t200 = np.linspace(0, 1, 200)
p = phfast.PHPath.through_poses([(0, 0, 0), (10, 5, 1), (20, 0, 0), (30, 3, 0.5)])
work = {
    "none": lambda: None,
    "rows": lambda: phfast.poses_batch(St, Gt),
    "rows_array": lambda: phfast.poses_batch(S, G),
    "single": lambda: c.point(t),
    "batch": lambda: b.point(t200),
    "sample": lambda: c.sample(100_000, "param"),
    "path": lambda: p.sample(10_000),
}
if mode in pairs:
    a, z = pairs[mode]
    fp = phfast.PHQuintic.from_poses
    for _ in range(k):
        fp(a, z)
else:
    fn = work[mode]
    for _ in range(k):
        fn()
