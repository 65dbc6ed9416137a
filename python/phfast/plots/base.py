"""Plumbing shared by every figure: the lazy matplotlib import, figures and
axes, colours, the method labels, the protocols of the data drawn, saving.

matplotlib is imported only inside functions: importing :mod:`phfast.plots`
works without it, :func:`available` says whether figures can be drawn and
:func:`require` raises an ImportError naming the ``plot`` extra. Figures are
``Figure`` objects with their own Agg canvas (pyplot's global state is never
touched), so they can be made from worker threads.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any, ParamSpec, Protocol, TypeVar

import numpy as np

from .._core import Pose
from ..errors import InvalidInputError

if TYPE_CHECKING:  # pragma: no cover
    from ..planning import PlanResult

__all__ = [
    "INSTALL_HINT",
    "Scene",
    "Sweep",
    "available",
    "require",
    "needs_matplotlib",
    "new_figure",
    "figure_format",
]

INSTALL_HINT = 'pip install "phfast[plot]"'

DPI = 120
START_COLOR = "tab:green"
GOAL_COLOR = "tab:red"
WAYPOINT_COLOR = "gold"  # drawn with a black edge
OBSTACLE_COLOR = "0.45"
SAFETY_COLOR = "tab:red"
FEASIBLE_COLOR = "#8fd18f"
INFEASIBLE_COLOR = "#e8a0a0"

# The labels of phfast.experiments.METHODS (the experiments package is not
# imported here: these are the keys of the ``results`` mappings drawn).
DIRECT = "direct PH quintic"
BASE_ENERGY = "baseline, least energy"
BASE_CAPPED_PREFIX = "baseline, least energy, L <="
BASE_SHORTEST = "baseline, shortest"
PAPER_RULE = "waypoint, paper rule (literal)"
EXTENDED = "waypoint, extended rule"
TANGENT = "waypoint, tangent rule"
SEARCH = "waypoint, search"
AUTO = "plan() default (auto)"
WAYPOINT_RULES = (PAPER_RULE, EXTENDED, TANGENT, SEARCH, AUTO)

#: Colours of the methods in every figure (labels of experiments.METHODS
#: and of the sweeps' columns).
METHOD_COLORS = {
    DIRECT: "0.35",
    BASE_ENERGY: "tab:olive",
    BASE_SHORTEST: "tab:purple",
    PAPER_RULE: "tab:orange",
    EXTENDED: "navy",
    TANGENT: "tab:blue",
    SEARCH: "tab:brown",
    AUTO: "tab:cyan",
}
_FALLBACK_COLORS = ("tab:blue", "tab:purple", "tab:brown", "tab:orange", "tab:pink", "tab:olive", "tab:cyan", "0.3")


class Scene(Protocol):
    """What the figures read of a scenario (``experiments.Scenario``)."""

    @property
    def start(self) -> Pose: ...
    @property
    def goal(self) -> Pose: ...
    @property
    def obstacles(self) -> Sequence[Any]: ...
    @property
    def kappa_max(self) -> float | None: ...
    @property
    def d_safe(self) -> float: ...


class Sweep(Protocol):
    """What the maps read of a heading sweep (``experiments.SweepResult``):
    arrays of shape ``(len(start_deg), len(goal_deg))`` per method label."""

    @property
    def start_deg(self) -> np.ndarray: ...
    @property
    def goal_deg(self) -> np.ndarray: ...
    @property
    def feasible(self) -> Mapping[str, np.ndarray]: ...
    @property
    def length(self) -> Mapping[str, np.ndarray]: ...
    @property
    def energy(self) -> Mapping[str, np.ndarray]: ...
    @property
    def case(self) -> np.ndarray: ...
    @property
    def l_free(self) -> np.ndarray: ...
    def ok(self, method: str, definition: str) -> np.ndarray: ...
    def capped(self, method: str) -> np.ndarray: ...


#: ``results`` mappings: method label -> PlanResult or (PlanResult, seconds).
Results = Mapping[str, Any]

P = ParamSpec("P")
R = TypeVar("R")


def available() -> bool:
    """Whether matplotlib can be imported (figures can be drawn)."""
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
    except ImportError:
        return False
    return True


def require() -> None:
    """Raises ImportError (naming the ``plot`` extra) without matplotlib."""
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
    except ImportError as e:
        raise ImportError(f"phfast.plots needs matplotlib, which cannot be imported: {INSTALL_HINT}") from e


def needs_matplotlib(fn: Callable[P, R]) -> Callable[P, R]:
    """Decorator: :func:`require` before the figure function runs."""

    @functools.wraps(fn)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        require()
        return fn(*args, **kwargs)

    return wrapper


def new_figure(figsize: tuple[float, float], **kw: Any) -> Any:
    """A Figure with an Agg canvas (no pyplot, no global backend switch);
    ``figsize`` (inches) each in (0, 1000]."""
    from .. import args

    w, h = args.as_point(figsize, "figsize", limit=1000.0, unit="in")
    if not (w > 0 and h > 0):
        raise InvalidInputError(f"figsize must be two sizes > 0 (inches), got {figsize!r}")
    figsize = (w, h)
    require()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained", **kw)
    FigureCanvasAgg(fig)
    return fig


def is_axes(obj: Any) -> bool:
    try:
        from matplotlib.axes import Axes
    except ImportError:  # pragma: no cover
        return False
    return isinstance(obj, Axes)


def is_figure(obj: Any) -> bool:
    try:
        from matplotlib.figure import FigureBase
    except ImportError:  # pragma: no cover
        return False
    return isinstance(obj, FigureBase)


def single(target: Any, figsize: tuple[float, float]) -> tuple[Any, Any]:
    """(figure to save or None, axes) for a one-panel function (a Figure
    given as target gets a new subplot)."""
    if is_axes(target):
        return None, target
    if is_figure(target):
        return None, target.add_subplot()
    figure_format(target, "target")  # a file matplotlib can write, checked before drawing
    fig = new_figure(figsize)
    return fig, fig.add_subplot()


def multi(target: Any, figsize: tuple[float, float]) -> tuple[Any, Any]:
    """(figure to save or None, figure to draw on) for a multi-panel function."""
    if is_figure(target):
        return None, target
    figure_format(target, "target")  # a file matplotlib can write, checked before drawing
    fig = new_figure(figsize)
    return fig, fig


def figure_format(target: Any, name: str = "path_or_file") -> str:
    """The image format of output file ``target`` (its extension, png when
    it has none), refused (an InvalidInputError naming ``name``) unless
    matplotlib can write it; a target that is not a file name is a TypeError."""
    if isinstance(target, bool) or not isinstance(target, (str, os.PathLike)):
        raise TypeError(f"{name} must be an output file name (str or os.PathLike), got {type(target).__name__} {target!r}")
    require()
    from matplotlib.backend_bases import FigureCanvasBase

    supported = FigureCanvasBase.get_supported_filetypes()
    ext = FsPath(target).suffix.lower().lstrip(".")
    if not str(target) or str(target).endswith(("/", os.sep)):
        raise InvalidInputError(f"{name} must be a file name, got {str(target)!r}")
    if not ext:
        return "png"
    if ext not in supported:
        raise InvalidInputError(
            f"{name}: cannot write a figure as {str(target)!r}: unsupported format {'.' + ext!r} "
            f"(supported: {', '.join(sorted(supported))})"
        )
    return ext


def save(fig: Any, target: Any) -> str | None:
    """Saves ``fig`` (if it was created here) to ``target``; its file name."""
    if fig is None:
        return None
    figure_format(target, "target")
    path = FsPath(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path.name


def color(label: str, i: int = 0) -> str:
    """The colour of a method label (a fallback cycle for unknown labels)."""
    if label.startswith(BASE_CAPPED_PREFIX):
        return "tab:pink"
    return METHOD_COLORS.get(label, _FALLBACK_COLORS[i % len(_FALLBACK_COLORS)])


def res(results: Results, label: str) -> PlanResult:
    """The PlanResult of ``label`` (values may be ``(result, seconds)``)."""
    r = results[label]
    return r[0] if isinstance(r, tuple) else r


def find_label(results: Results, *candidates: str) -> str | None:
    """The first of ``candidates`` in ``results``; a candidate ending in
    ``<=`` matches any label it begins (the capped baseline's ratio)."""
    for c in candidates:
        if c in results:
            return c
        if c.endswith("<="):
            hit = next((k for k in results if k.startswith(c)), None)
            if hit is not None:
                return hit
    return None


def case_str(c: Any) -> str:
    """A case as its letter, primed when inverted."""
    return c.letter + ("'" if c.inverted else "")


def pose_str(p: Pose) -> str:
    return f"({p.x:.3g} m, {p.y:.3g} m, {math.degrees(p.heading) % 360:.0f}°)"


def kappa_str(kappa_max: float | None) -> str:
    return "no bound" if kappa_max is None else f"κ_max = {kappa_max:g} 1/m"


def verdict_str(r: Any) -> str:
    """'feasible' or 'infeasible: <reason>' from a PlanResult."""
    return "feasible" if r.feasible else f"infeasible: {r.reason or 'no reason given'}"


def step_of(values: Sequence[float] | np.ndarray) -> float:
    d = np.diff(np.asarray(values, dtype=float))
    return float(d[0]) if d.size else math.nan


def wrap(text: str, width: int = 90) -> str:
    """``text`` wrapped at ``width`` characters (existing line breaks kept)."""
    import textwrap

    return "\n".join(textwrap.fill(line, width) if len(line) > width else line for line in text.split("\n"))
