"""``phfast plan FILE.toml`` for a 3-D scenario (:mod:`phfast.scenario3`):
the summary with the 3-D metrics, ``--json`` (the spatial control points),
``--plot`` (the 3-D figure) and ``--export FMT FILE`` (every format of
:mod:`phfast.cli_export`; the missions fly the path's own z)."""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable
from typing import Any

from .flight.export import json_text, write_text
from .planning3 import PlanResult3
from .scenario3 import Scenario3

__all__ = ["cmd_plan3", "summary_text3", "plan_data3", "PLAN3_UNITS"]

#: Units of ``phfast plan --json`` for a 3-D scenario.
PLAN3_UNITS = {"length": "m", "bending_energy": "1/m", "max_curvature": "1/m", "max_torsion": "1/m",
               "max_climb_angle": "rad", "min_clearance": "m", "curvature_jump": "1/m",
               "waypoints": "[x m, y m, z m, heading rad, pitch rad]", "control_points": "[x, y, z] m, 6 per segment",
               "time_ms": "ms"}


def _fmt(v: float | None, unit: str = "", digits: int = 6) -> str:
    if v is None or math.isnan(v):
        return "-"
    if math.isinf(v):
        return "inf" + (f" {unit}" if unit else "")
    return f"{v:.{digits}g}" + (f" {unit}" if unit else "")


def _bound(v: float | None, unit: str) -> str:
    return "none" if v is None else f"{v:g} {unit}"


def summary_text3(sc: Scenario3, src: str, requested: str, r: PlanResult3, seconds: float) -> str:
    """The printed summary of a 3-D plan (m, degrees, 1/m)."""

    def pose(p: Any) -> str:
        return (f"({p.x:g}, {p.y:g}, {p.z:g}) heading {math.degrees(p.heading):g} deg, "
                f"pitch {math.degrees(p.pitch):g} deg")

    gmax = None if sc.gamma_max is None else math.degrees(sc.gamma_max)
    lines = [
        f"scenario    {sc.name} ({src}, 3-D)",
        f"start       {pose(sc.start)}",
        f"goal        {pose(sc.goal)}",
        f"limits      kappa_max {_bound(sc.kappa_max, '1/m')}, tau_max {_bound(sc.tau_max, '1/m')}, "
        f"gamma_max {_bound(gmax, 'deg')}, d_safe {sc.d_safe:g} m, {len(sc.obstacles)} obstacle(s)",
        f"method      {r.method}" + (f" (chosen by {requested})" if requested != r.method else "")
        + (f", rule {r.rule}" if r.rule else ""),
        f"feasible    {'yes' if r.feasible else 'NO'}",
        f"reason      {r.reason or '-'}",
    ]
    wps = "; ".join(f"({w.x:.4g}, {w.y:.4g}, {w.z:.4g}, {math.degrees(w.heading):.4g} deg, "
                    f"{math.degrees(w.pitch):.4g} deg)" for w in r.waypoints)
    lines.append(f"waypoints   {len(r.waypoints)}" + (f": {wps}" if wps else ""))
    climb = None if math.isnan(r.max_climb_angle) else math.degrees(r.max_climb_angle)
    lines += [
        f"length      {_fmt(r.length, 'm')}",
        f"energy      {_fmt(r.bending_energy, '1/m')}  (bending energy, integral of kappa^2 ds)",
        f"max curv.   {_fmt(r.max_curvature, '1/m')}",
        f"max torsion {_fmt(r.max_torsion, '1/m')}",
        f"max climb   {_fmt(climb, 'deg')}",
        f"clearance   {_fmt(r.min_clearance, 'm')}  (d_safe {sc.d_safe:g})",
        f"curv. jump  {_fmt(r.curvature_jump, '1/m')}  (largest change of |kappa| at a waypoint, G1 joins)",
        f"iterations  {r.iterations}",
        f"time        {seconds * 1e3:.1f} ms",
    ]
    return "\n".join(lines)


def plan_data3(r: PlanResult3, *, scenario: str, source: str, requested: str, seconds: float) -> dict[str, Any]:
    """The JSON of one 3-D plan: names, ``r.summary()``, the time (ms), the
    spatial control points (``(6, 3)`` per segment, m) and the units."""
    data: dict[str, Any] = {"scenario": scenario, "source": source, "requested_method": requested, "dimensions": 3}
    data.update(r.summary())
    data["time_ms"] = seconds * 1e3
    data["control_points"] = [] if r.path is None else [s.control_points.tolist() for s in r.path.segments]
    data["units"] = PLAN3_UNITS
    return data


def cmd_plan3(args: argparse.Namespace, sc: Scenario3, plotting: Any, out: Callable[[str], None],
              note: Callable[[str], None], req: Any = None) -> int:
    """Plans ``sc``, prints the summary, writes ``--json`` / ``--plot`` and
    the exports of ``req`` (a checked :class:`phfast.cli_export.ExportRequest`:
    every argument was refused or accepted before planning)."""
    requested = args.method or sc.method
    t0 = time.perf_counter()
    r = sc.plan(requested)
    dt = time.perf_counter() - t0
    out(summary_text3(sc, args.scenario, requested, r, dt))
    data = plan_data3(r, scenario=sc.name, source=str(args.scenario), requested=requested, seconds=dt)
    if args.json:
        write_text(json_text(data), args.json)
        out(f"json        {args.json}")
    if req is not None and req.exports:
        from .cli_common import _write_exports
        from .cli_export import write_plan3_exports

        _write_exports(write_plan3_exports, req, sc, r, data)
    if plotting is not None:
        from .plots.plan3_fig import plot_plan3

        title = f"{sc.name}: {r.method}, {'feasible' if r.feasible else 'infeasible'}"
        plot_plan3(r, list(sc.obstacles), args.plot, title=title)
        out(f"plot        {args.plot}")
    if not r.feasible:
        note(f"no feasible path: {r.reason or 'unknown reason'} (the best attempt is reported above)")
    return 0
