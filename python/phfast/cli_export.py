"""``--export FMT FILE`` of ``phfast plan`` and ``phfast swarm``: the
arguments, their checks (all made before any planning: a refusal is exit 2
naming the argument, and no file is written), and the writing.

Formats (:data:`FORMATS`):

* ``csv``: timed setpoints (``phfast.flight.setpoints``) at ``--rate HZ``
  (default 10); ``phfast plan`` needs ``--speed M/S`` for them;
* ``geojson``: the paths (certified polylines at ``--tolerance M``, default
  0.1 m) and the obstacles; WGS84 ``[lon, lat, h]`` with ``--origin``,
  local metres without;
* ``qgc``: a QGroundControl ``.plan`` mission; ``wpl``: a "QGC WPL 110"
  mission; both need ``--origin LAT,LON[,ALT]`` (the home position) and use
  the scenario's ``altitude_m``. ``phfast swarm`` writes one mission per
  vehicle: ``FILE`` ``mission.plan`` becomes ``mission_uav0.plan``, ...;
* ``json``: the control-point JSON (``phfast plan --json``; for ``phfast
  swarm`` the content of ``swarm.json``).

For a 3-D scenario (``phfast plan`` on a scenario of :mod:`phfast.scenario3`)
the same formats: ``csv`` has ``z``, ``climb_angle`` and ``torsion`` columns
(:mod:`phfast.flight.spatial`), ``geojson`` has ``[x, y, z]`` or ``[lon,
lat, h]`` positions and the obstacles at their floors with their heights
(:mod:`phfast.flight.export3`), and the missions fly the path's own z (m
above home) at each waypoint, not an ``altitude_m``.

Missions are written for feasible plans only (an infeasible plan is
reported, and its missions are not written).
"""

from __future__ import annotations

import argparse
import importlib.util
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from .args import MAX_SPEED, MIN_SPEED
from .errors import InvalidInputError

__all__ = ["FORMATS", "DEFAULT_TOLERANCE", "DEFAULT_RATE", "ExportRequest", "add_export_args", "check_exports",
           "vehicle_file", "write_plan_exports", "write_plan3_exports", "write_swarm_exports"]

FORMATS = ("csv", "geojson", "qgc", "wpl", "json")
#: The chord tolerance of every exported waypoint list (m).
DEFAULT_TOLERANCE = 0.1
#: The setpoint rate of ``csv`` (Hz).
DEFAULT_RATE = 10.0
_NEEDS_ORIGIN = ("qgc", "wpl")
_MISSIONS = ("qgc", "wpl")


class ExportError(InvalidInputError):
    """A bad ``--export``, ``--origin``, ``--tolerance``, ``--rate`` or
    ``--speed`` (exit code 2)."""


@dataclass(frozen=True)
class ExportRequest:
    """The checked export arguments: ``(format, file)`` pairs, the origin
    (or None), the chord tolerance (m), the setpoint rate (Hz) and speed
    (m/s, or None)."""

    exports: tuple[tuple[str, Path], ...]
    origin: Any
    tolerance: float
    rate: float
    speed: float | None


def add_export_args(p: argparse.ArgumentParser, *, speed: bool) -> None:
    """Adds ``--export``, ``--origin``, ``--tolerance``, ``--rate`` (and
    ``--speed`` when ``speed``) to a subcommand's parser."""
    p.add_argument("--export", nargs=2, action="append", default=[], metavar=("FMT", "FILE"),
                   help=f"write FILE in format FMT, one of {', '.join(FORMATS)} (repeatable)")
    p.add_argument("--origin", metavar="LAT,LON[,ALT]",
                   help="WGS84 position (degrees, degrees, m) of the local (0, 0), x east, y north: the home of "
                   "qgc/wpl missions (needed there), optional for geojson (then [lon, lat] instead of metres); "
                   "needs pip install 'phfast[geo]'; a negative latitude as --origin=-33.9,151.2")
    p.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE, metavar="M",
                   help="chord tolerance of exported waypoints, m, > 0: the exact path and the polyline stay within "
                   "it of each other (default: %(default)s)")
    p.add_argument("--rate", type=float, default=DEFAULT_RATE, metavar="HZ",
                   help="setpoint rate of csv exports, Hz, > 0 (default: %(default)s)")
    if speed:
        p.add_argument("--speed", type=float, default=None, metavar="M/S",
                       help="flight speed for csv setpoints and the qgc cruise speed, m/s (a single plan has none)")


def _writable(path: Path, what: str) -> None:
    """Refuses a FILE that cannot be written, before any work."""
    if path.is_dir():
        raise ExportError(f"{what}: {path} is a directory, not a file")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise ExportError(f"{what}: the directory {parent} does not exist")
    if not parent.is_dir():
        raise ExportError(f"{what}: {parent} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ExportError(f"{what}: the directory {parent} is not writable")
    if path.exists() and not os.access(path, os.W_OK):
        raise ExportError(f"{what}: {path} is not writable")


def check_exports(ns: argparse.Namespace) -> ExportRequest:
    """Checks every export argument of a parsed command line; raises
    :class:`ExportError` naming the argument. Nothing is planned or
    written before this returns."""
    from .flight.geo import GEO_HINT, parse_origin

    exports: list[tuple[str, Path]] = []
    seen: dict[Path, str] = {}
    for fmt, file in ns.export or []:
        if fmt not in FORMATS:
            raise ExportError(f"--export: unknown format {fmt!r}; one of {', '.join(FORMATS)}")
        if not file:
            raise ExportError(f"--export {fmt}: FILE is empty")
        path = Path(file)
        _writable(path, f"--export {fmt}")
        key = Path(os.path.abspath(path))
        if key in seen:
            raise ExportError(f"--export {fmt}: {path} is also the file of --export {seen[key]}")
        seen[key] = fmt
        exports.append((fmt, path))
    tol = ns.tolerance
    if not (math.isfinite(tol) and tol > 0):
        raise ExportError(f"--tolerance must be a finite number of metres > 0, got {tol:g}")
    rate = ns.rate
    if not (math.isfinite(rate) and rate > 0):
        raise ExportError(f"--rate must be a finite number of Hz > 0, got {rate:g}")
    speed = getattr(ns, "speed", None)
    if speed is not None and not MIN_SPEED <= speed <= MAX_SPEED:
        raise ExportError(f"--speed must be in [{MIN_SPEED:g}, {MAX_SPEED:g}] m/s, got {speed:g}")
    origin = None
    if ns.origin is not None:
        try:
            origin = parse_origin(ns.origin, "--origin")
        except InvalidInputError as e:
            raise ExportError(str(e)) from None
    fmts = {f for f, _ in exports}
    for f in sorted(fmts & set(_NEEDS_ORIGIN)):
        if origin is None:
            raise ExportError(f"--export {f} needs --origin LAT,LON (the WGS84 home position)")
    if origin is not None and fmts & {"geojson", "qgc", "wpl"} and importlib.util.find_spec("pymap3d") is None:
        raise ExportError(f"--origin: WGS84 coordinates need pymap3d, the extra 'geo': {GEO_HINT}")
    if "csv" in fmts:
        if hasattr(ns, "speed") and speed is None:
            raise ExportError("--export csv needs --speed M/S for phfast plan (a single plan has no speed)")
    return ExportRequest(tuple(exports), origin, float(tol), float(rate), speed)


def vehicle_file(path: Path, index: int) -> Path:
    """The mission file of vehicle ``index`` for ``--export qgc/wpl FILE``
    of a swarm: ``mission.plan`` -> ``mission_uav0.plan``."""
    return path.with_name(f"{path.stem}_uav{index}{path.suffix}")


def _text(write: Callable[..., None], *a: Any, **kw: Any) -> str:
    """What ``write(*a, stream, **kw)`` writes, as a string."""
    buf = io.StringIO()
    write(*a, buf, **kw)
    return buf.getvalue()


def _write_all(outputs: list[tuple[str, Path, str]], say: Callable[[str], None], label: str) -> None:
    """Writes every composed export: all texts were built first, so a
    value refused while composing leaves no export file written."""
    for fmt, file, text in outputs:
        file.write_text(text, encoding="utf-8")
        say(label.format(fmt=fmt, file=file))


def write_plan_exports(req: ExportRequest, sc: Any, result: Any, data: dict[str, Any],
                       say: Callable[[str], None], note: Callable[[str], None]) -> None:
    """Writes the exports of one plan (``data``: its control-point JSON)."""
    _write_one_plan(req, sc, result, data, say, note, spatial=False)


def write_plan3_exports(req: ExportRequest, sc: Any, result: Any, data: dict[str, Any],
                        say: Callable[[str], None], note: Callable[[str], None]) -> None:
    """Writes the exports of one 3-D plan (``data``: its JSON, the spatial
    control points): missions fly the path's own z, not ``altitude_m``."""
    _write_one_plan(req, sc, result, data, say, note, spatial=True)


def _write_one_plan(req: ExportRequest, sc: Any, result: Any, data: dict[str, Any],
                    say: Callable[[str], None], note: Callable[[str], None], *, spatial: bool) -> None:
    from .flight.export import write_control_points_json, write_csv, write_geojson
    from .flight.export3 import write_geojson3
    from .flight.mission import write_qgc_plan, write_wpl
    from .flight.setpoints import setpoints

    geojson = write_geojson3 if spatial else write_geojson
    path = result.path
    out: list[tuple[str, Path, str]] = []
    for fmt, file in req.exports:
        if fmt == "json":
            out.append((fmt, file, _text(write_control_points_json, data)))
        elif path is None:
            note(f"--export {fmt}: no path was built; {file} is not written")
        elif fmt == "geojson":
            props = {"feasible": result.feasible, "method": result.method, "scenario": sc.name}
            out.append((fmt, file, _text(geojson, [path], tolerance=req.tolerance, origin=req.origin,
                                         properties=props, obstacles=list(sc.obstacles))))
        elif fmt == "csv":
            out.append((fmt, file, _text(write_csv, setpoints(path, req.rate, speed=req.speed))))
        elif not result.feasible:
            note(f"--export {fmt}: the plan is infeasible; no mission is written to {file}")
        else:
            kw: dict[str, Any] = {"origin": req.origin, "tolerance": req.tolerance}
            if not spatial:
                kw["altitude_m"] = sc.altitude_m
            if fmt == "qgc":
                out.append((fmt, file, _text(write_qgc_plan, path, speed=req.speed, **kw)))
            else:
                out.append((fmt, file, _text(write_wpl, path, **kw)))
    _write_all(out, say, "{fmt:<11} {file}")


def write_swarm_exports(req: ExportRequest, sc: Any, plan: Any, data: dict[str, Any],
                        say: Callable[[str], None], note: Callable[[str], None]) -> None:
    """Writes the exports of a swarm plan (its paths as planned before the
    flight; ``data``: the content of swarm.json)."""
    from .flight.export import write_control_points_json, write_csv, write_geojson
    from .flight.mission import write_qgc_plan, write_wpl
    from .flight.setpoints import swarm_setpoints

    paths = [v.path for v in plan.vehicles]
    out: list[tuple[str, Path, str]] = []
    for fmt, file in req.exports:
        if fmt == "json":
            out.append((fmt, file, _text(write_control_points_json, data)))
        elif fmt == "geojson":
            props = [{"feasible": plan.feasible, "speed_mps": v.speed, "arrival_time_s": v.arrival_time,
                      "scenario": sc.name} for v in plan.vehicles]
            out.append((fmt, file, _text(write_geojson, paths, tolerance=req.tolerance, origin=req.origin,
                                         properties=props, obstacles=list(sc.obstacles))))
        elif not plan.feasible:
            note(f"--export {fmt}: the plan is infeasible; {file} is not written")
        elif fmt == "csv":
            out.append((fmt, file, _text(write_csv, swarm_setpoints(plan, req.rate))))
        else:
            for v in plan.vehicles:
                kw = {"origin": req.origin, "altitude_m": sc.altitude_m, "tolerance": req.tolerance}
                if fmt == "qgc":
                    text = _text(write_qgc_plan, v.path, speed=v.speed, **kw)
                else:
                    text = _text(write_wpl, v.path, **kw)
                out.append((fmt, vehicle_file(file, v.index), text))
    _write_all(out, say, "  {fmt:<9} {file}")
