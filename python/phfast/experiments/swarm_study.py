"""Monte-Carlo studies of swarms: many scenes (or seeds of one), each planned
cooperatively and optionally flown, as independent tasks on any
``concurrent.futures.Executor`` (a local process pool, a Dask cluster).
The plans and flights do not depend on where they ran."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import args as v
from ..swarm import SwarmPlan, SwarmScenario, Timeline, plan_swarm, simulate
from .cluster import check_where, task_map

__all__ = ["SwarmRun", "swarm_study"]


@dataclass(frozen=True)
class SwarmRun:
    """One scene of a study: its ``name``, the cooperative ``plan``, the
    ``flight`` (None when not flown or the plan is infeasible) and the wall
    time (s) of each (the only fields that depend on where it ran)."""

    name: str
    plan: SwarmPlan
    flight: Timeline | None
    plan_seconds: float
    flight_seconds: float

    @property
    def flown_feasibly(self) -> bool:
        return self.flight is not None and self.flight.feasible

    def summary(self) -> dict[str, Any]:
        """Scalars for a table: the plan's verdict, arrival time (s), min
        separation (m), mean vehicle length (m), the flight's verdict, its
        arrival spread (s), min separation and clearance (m), re-plans."""
        p, f = self.plan, self.flight
        row: dict[str, Any] = {
            "scene": self.name,
            "vehicles": p.scenario.n,
            "plan feasible": p.feasible,
            "arrival_time_s": p.arrival_time,
            "min_separation_m": p.min_separation,
            "mean_length_m": float(np.mean([veh.length for veh in p.vehicles])) if p.vehicles else float("nan"),
            "flown": f is not None,
            "flight feasible": bool(f is not None and f.feasible),
            "arrival_spread_s": f.arrival_spread if f is not None else float("nan"),
            "flight_min_separation_m": f.min_separation if f is not None else float("nan"),
            "flight_min_clearance_m": f.min_clearance if f is not None else float("nan"),
            "replans": sum(e.kind == "replanned" for e in f.events) if f is not None else 0,
            "reason": (f.reason if f is not None and not f.feasible else p.reason) or "",
        }
        return row


def _run(name: str, sc: SwarmScenario, fly: bool, dt: float, keep_lanes: bool) -> SwarmRun:
    """One scene (a worker's task)."""
    t0 = time.perf_counter()
    plan = plan_swarm(sc, keep_lanes=keep_lanes)
    t1 = time.perf_counter()
    flight = simulate(plan, dt=dt) if fly and plan.feasible else None
    return SwarmRun(name, plan, flight, t1 - t0, time.perf_counter() - t1 if flight is not None else 0.0)


def _scenes(scenes: Any) -> list[tuple[str, SwarmScenario]]:
    if isinstance(scenes, (str, bytes, SwarmScenario)) or not isinstance(scenes, Sequence) or not scenes:
        raise TypeError(f"scenes must be a non-empty sequence of SwarmScenario or (name, SwarmScenario), got "
                        f"{v.describe(scenes)}")
    out = []
    for i, item in enumerate(scenes):
        if isinstance(item, SwarmScenario):
            out.append((item.name, item))
        elif isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str) and isinstance(item[1], SwarmScenario):
            out.append(item)
        else:
            raise TypeError(f"scenes[{i}] must be a SwarmScenario or (name, SwarmScenario), got {v.describe(item)}")
    return out


def swarm_study(
    scenes: Sequence[SwarmScenario] | Sequence[tuple[str, SwarmScenario]],
    fly: bool = False,
    dt: float = 0.05,
    keep_lanes: bool = True,
    progress: Callable[[int, int], None] | None = None,
    workers: int = 1,
    executor: Executor | None = None,
) -> list[SwarmRun]:
    """Plans every scene (:func:`~phfast.swarm.plan_swarm`, ``keep_lanes``
    passed on) and, with ``fly``, flies each feasible plan
    (:func:`~phfast.swarm.simulate`, samples every ``dt`` s): one
    :class:`SwarmRun` per scene, in the order given. Scenes run on
    ``executor`` (any ``concurrent.futures.Executor``) if given, else on
    ``workers`` spawned processes, else (``workers=1``, the default) in this
    process; the plans and flights are the same wherever they ran."""
    items = _scenes(scenes)
    fly = v.check_flag(fly, "fly")
    keep_lanes = v.check_flag(keep_lanes, "keep_lanes")
    dt = v.real(dt, "dt", lo=0.0, lo_open=True, unit="s")
    v.check_callable(progress, "progress")
    workers = check_where(workers, executor)
    out: list[SwarmRun] = []
    with task_map(workers, executor, len(items)) as run:
        n = len(items)
        for r in run(_run, [k for k, _ in items], [s for _, s in items], [fly] * n, [dt] * n, [keep_lanes] * n):
            out.append(r)
            if progress is not None:
                progress(len(out), n)
    return out

