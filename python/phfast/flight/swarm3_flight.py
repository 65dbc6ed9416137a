"""The flight output of a 3-D swarm (:class:`phfast.swarm3.SwarmPlan3`):
every vehicle's setpoints on one time base, and the files of every vehicle.

Vehicle ``i`` flies its path (length ``L_i`` m) at its constant speed
``v_i = L_i / T`` (m/s) from ``t = 0`` to the common arrival time ``T``
(s): at time ``t`` it is at ``point_at_length(v_i t)``, at its goal at
``T``. The files (:func:`write_swarm3`) are those of the existing 3-D
exports: the CSV of the stacked setpoints (a ``vehicle`` column), one
GeoJSON FeatureCollection with one 3-D LineString per vehicle
(:func:`phfast.flight.export3.to_geojson3`), and with an origin one
QGroundControl plan and one ``QGC WPL 110`` mission per vehicle
(:mod:`phfast.flight.mission`, at the path's own altitude).
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import args
from .._core import SpatialPHPath
from ..errors import InvalidInputError
from ..obstacles3 import Obstacle3
from ..swarm3.plan import SwarmPlan3
from .export import write_csv
from .export3 import write_geojson3
from .geo import Origin
from .interpolator import MAX_SETPOINTS, time_grid
from .mission import write_qgc_plan, write_wpl
from .spatial import COLUMNS3, Setpoints3, setpoints_at

__all__ = ["ARRIVAL_RTOL", "swarm_paths3", "swarm_setpoints3", "write_swarm3"]

#: Relative agreement of each vehicle's L_i / v_i with the plan's arrival time.
ARRIVAL_RTOL = 1e-9


def swarm_paths3(plan: SwarmPlan3) -> list[SpatialPHPath]:
    """The vehicles' paths of a feasible ``plan``, checked: refused
    (ValueError naming ``plan``) when infeasible, without a finite arrival
    time (s) or with a vehicle whose ``L_i / v_i`` differs from it by more
    than :data:`ARRIVAL_RTOL`."""
    if not isinstance(plan, SwarmPlan3):
        raise TypeError(f"plan must be a SwarmPlan3, got {args.describe(plan)}")
    if not plan.feasible:
        raise InvalidInputError(f"plan is infeasible ({plan.reason}): no flight output")
    arrival = plan.arrival_time
    if not (math.isfinite(arrival) and arrival > 0) or not plan.results or len(plan.speeds) != len(plan.results):
        raise InvalidInputError(f"plan has no vehicles, no speed per vehicle or no finite arrival time "
                                f"(got {arrival!r} s)")
    paths = []
    for i, (r, v) in enumerate(zip(plan.results, plan.speeds)):
        if r.path is None or not v > 0:
            raise InvalidInputError(f"plan: vehicle {i} has no path or no speed > 0")
        if abs(r.path.length / v - arrival) > ARRIVAL_RTOL * arrival:
            raise InvalidInputError(f"plan: vehicle {i} arrives at {r.path.length / v!r} s, not at the plan's "
                                    f"arrival time {arrival!r} s")
        paths.append(r.path)
    return paths


def swarm_setpoints3(plan: SwarmPlan3, rate_hz: float) -> Setpoints3:
    """Every vehicle of a feasible ``plan`` at its constant speed (m/s) on
    ONE time base ``time_grid(plan.arrival_time, rate_hz)`` (s; all depart
    at t = 0 and arrive together), stacked vehicle by vehicle (``vehicle`` =
    index). Refusals of :func:`swarm_paths3`; more than ``MAX_SETPOINTS``
    samples in all (ValueError naming ``rate_hz``) before allocating."""
    paths = swarm_paths3(plan)
    rate = args.real(rate_hz, "rate_hz", lo=0.0, lo_open=True, unit="Hz")
    arrival = plan.arrival_time
    n = math.floor(arrival * rate) + 2 if math.isfinite(arrival * rate) else math.inf
    args.check_size(n * len(paths), "rate_hz", MAX_SETPOINTS, "setpoints (all vehicles)")
    t = time_grid(arrival, rate)
    parts = []
    for i, (p, v) in enumerate(zip(paths, plan.speeds)):  # per vehicle, vectorised inside
        s = np.minimum(t * v, p.length)
        s[-1] = p.length  # everyone at its goal at the arrival time
        parts.append(setpoints_at(p, t, s, np.full(len(t), float(v)), vehicle=i))
    return Setpoints3(**{c: np.concatenate([getattr(sp, c) for sp in parts]) for c in COLUMNS3})


def _text(write: Callable[..., None], *a: Any, **kw: Any) -> str:
    buf = io.StringIO()
    write(*a, buf, **kw)
    return buf.getvalue()


def write_swarm3(plan: SwarmPlan3, directory: str | Path, *, rate_hz: float, tolerance: float,
                 origin: Origin | Sequence[float] | None = None, obstacles: Sequence[Obstacle3] = (),
                 stem: str = "swarm") -> list[Path]:
    """Writes the flight output of a feasible ``plan`` into ``directory``
    (an existing folder) and returns the files written, in order:
    ``{stem}.csv`` (:func:`swarm_setpoints3` at ``rate_hz`` Hz),
    ``{stem}.geojson`` (one 3-D LineString per vehicle at ``tolerance`` m,
    properties ``speed_mps`` and ``arrival_time_s``, and the
    ``obstacles``; local metres, or WGS84 with ``origin`` ``(lat, lon[,
    alt])``), and with an origin ``{stem}_uav{i}.plan`` and
    ``{stem}_uav{i}.waypoints`` per vehicle ``i``. Every file is made in
    memory first: a bad argument (ValueError / TypeError naming it) writes
    nothing."""
    paths = swarm_paths3(plan)
    folder = Path(directory)
    if not folder.is_dir():
        raise InvalidInputError(f"directory must be an existing folder, got {str(directory)!r}")
    if not isinstance(stem, str) or not stem or Path(stem).name != stem:
        raise InvalidInputError(f"stem must be a plain file name stem, got {stem!r}")
    props = [{"speed_mps": v, "arrival_time_s": plan.arrival_time} for v in plan.speeds]
    out = [(f"{stem}.csv", _text(write_csv, swarm_setpoints3(plan, rate_hz))),
           (f"{stem}.geojson", _text(write_geojson3, paths, tolerance=tolerance, origin=origin, properties=props,
                                     obstacles=list(obstacles)))]
    if origin is not None:
        for i, (p, v) in enumerate(zip(paths, plan.speeds)):
            out.append((f"{stem}_uav{i}.plan", _text(write_qgc_plan, p, origin=origin, tolerance=tolerance, speed=v)))
            out.append((f"{stem}_uav{i}.waypoints", _text(write_wpl, p, origin=origin, tolerance=tolerance)))
    written = []
    for name, text in out:
        f = folder / name
        f.write_text(text, encoding="utf-8")
        written.append(f)
    return written
