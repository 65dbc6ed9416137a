"""phfast quickstart: a PH quintic between two poses, its exact metrics, and a batch.

Run: python examples/quickstart.py
"""

import numpy as np

import phfast

start = phfast.Pose.from_degrees(14.0, 6.0, 60.0)  # x, y in metres, heading in degrees
goal = phfast.Pose.from_degrees(17.0, 40.0, 60.0)

curve = phfast.PHQuintic.from_poses(start, goal)  # tangent magnitudes default to the chord
print(curve)
print(f"length          {curve.length:.9f} m (exact)")
print(f"max |curvature| {curve.max_curvature:.9f} 1/m at t = {curve.max_curvature_param:.6f} (exact)")
print(f"bending energy  {curve.bending_energy:.9f} 1/m")
print(f"rotation index  {curve.rotation_index:.9f}")
print("control points (m):")
print(curve.control_points)
print("midpoint:", curve.point(0.5), " curvature there:", curve.curvature(0.5))

# A batch: 100 000 random pose pairs solved in one call, GIL released, rayon on all cores.
rng = np.random.default_rng(0)
n = 100_000
starts = np.column_stack([rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 2 * np.pi, n)])
goals = np.column_stack([rng.uniform(-50, 50, (n, 2)), rng.uniform(0, 2 * np.pi, n)])
batch = phfast.poses_batch(starts, goals)
print(f"batch of {len(batch)}: mean length {batch.length.mean():.3f} m, "
      f"median max curvature {np.median(batch.max_curvature):.4f} 1/m")
print("points on the first 3 curves at t = 0, 0.5, 1:", batch.point([0.0, 0.5, 1.0])[:3].shape)
