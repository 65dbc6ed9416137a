"""Type stubs of the Rust extension ``phfast._core``.

Units everywhere: metres (m) for lengths and coordinates, radians for angles,
1/m for curvature and bending energy. Curve parameters ``t`` lie in [0, 1].
"""

from collections.abc import Iterator, Sequence
from typing import Any, Literal, SupportsFloat, overload

import numpy as np
import numpy.typing as npt

from .flight.setpoints import Setpoints
from .flight.timelaw import SpeedLimits, SpeedProfile

_Real = SupportsFloat
_Point = Sequence[float] | npt.NDArray[np.floating] | complex
_Select = Literal["rotation", "energy"] | int  # int: fixed branch 0..3 of hermite_all
_F64 = npt.NDArray[np.float64]

PARALLEL_THRESHOLD: int

class Pose:
    """A planar pose; heading normalised to [0, 2*pi)."""

    def __init__(self, x: _Real, y: _Real, heading: _Real) -> None: ...
    @staticmethod
    def from_degrees(x: _Real, y: _Real, heading_deg: _Real) -> Pose: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def heading(self) -> float:
        """Heading in radians, in [0, 2*pi)."""
    @property
    def heading_degrees(self) -> float: ...
    @property
    def position(self) -> tuple[float, float]: ...
    @property
    def direction(self) -> tuple[float, float]:
        """Unit vector of the heading."""
    def distance_to(self, other: Pose | Sequence[float]) -> float: ...
    def __iter__(self) -> Iterator[float]: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class PHQuintic:
    """A planar PH quintic r(t), t in [0, 1], with r'(t) = w(t)**2."""

    def __init__(self, p0: _Point, w: Sequence[complex] | npt.NDArray[np.complexfloating]) -> None: ...
    @staticmethod
    def hermite(p0: _Point, p5: _Point, d0: _Point, d1: _Point, select: _Select | None = None) -> PHQuintic: ...
    @staticmethod
    def hermite_all(p0: _Point, p5: _Point, d0: _Point, d1: _Point) -> list[PHQuintic]: ...
    @staticmethod
    def from_poses(
        start: Pose | Sequence[float],
        goal: Pose | Sequence[float],
        k0: _Real | None = None,
        k1: _Real | None = None,
        select: _Select | None = None,
    ) -> PHQuintic: ...
    @property
    def p0(self) -> tuple[float, float]: ...
    @property
    def w(self) -> npt.NDArray[np.complex128]:
        """Generator coefficients (3,) complex128."""
    @property
    def control_points(self) -> _F64:
        """(6, 2) control points (m)."""
    @property
    def length(self) -> float:
        """Exact arc length (m)."""
    @property
    def bending_energy(self) -> float:
        """Integral of kappa^2 ds (1/m), relative accuracy 1e-13."""
    @property
    def bending_energy_error(self) -> float: ...
    @property
    def max_curvature(self) -> float:
        """Exact max |kappa| over [0, 1] (1/m)."""
    @property
    def max_curvature_param(self) -> float: ...
    @property
    def max_curvature_rate(self) -> float:
        """Exact max |dkappa/ds| over [0, 1] (1/m^2): the ends and the real
        roots of the derivative of its numerator over denominator. Infinite
        for a curve through a stationary point (0 if straight). At speed V
        (m/s) the bank-angle rate is about (V**3 / g) * dkappa/ds rad/s
        (small bank angles, g = 9.81 m/s^2)."""
    @property
    def max_curvature_rate_param(self) -> float:
        """A parameter t where |dkappa/ds| reaches max_curvature_rate."""
    @property
    def rotation_index(self) -> float:
        """(1/2pi) * integral |kappa| ds."""
    @property
    def total_turning(self) -> float:
        """Integral kappa ds (radians, positive = left)."""
    @property
    def is_regular(self) -> bool: ...
    @property
    def start(self) -> Pose: ...
    @property
    def end(self) -> Pose: ...
    @overload
    def point(self, t: float) -> _F64: ...
    @overload
    def point(self, t: npt.ArrayLike) -> _F64: ...
    def derivative(self, t: float | npt.ArrayLike, order: int = 1) -> _F64: ...
    def tangent(self, t: float | npt.ArrayLike) -> _F64: ...
    def normal(self, t: float | npt.ArrayLike) -> _F64: ...
    @overload
    def curvature(self, t: float) -> float: ...
    @overload
    def curvature(self, t: npt.ArrayLike) -> _F64: ...
    @overload
    def curvature_rate(self, t: float) -> float:
        """Signed dkappa/ds at t (1/m^2; positive where the curvature grows
        along the curve; inf at a stationary point)."""
    @overload
    def curvature_rate(self, t: npt.ArrayLike) -> _F64: ...
    @overload
    def speed(self, t: float) -> float: ...
    @overload
    def speed(self, t: npt.ArrayLike) -> _F64: ...
    @overload
    def arc_length(self, t: float) -> float: ...
    @overload
    def arc_length(self, t: npt.ArrayLike) -> _F64: ...
    @overload
    def param_at_length(self, s: float) -> float: ...
    @overload
    def param_at_length(self, s: npt.ArrayLike) -> _F64: ...
    def sample(self, n: int, uniform: Literal["arc", "param"] = "arc") -> _F64: ...
    def reversed(self) -> PHQuintic: ...
    def sub_curve(self, t0: _Real, t1: _Real) -> PHQuintic: ...
    def clearance(self, obstacle: object) -> Clearance: ...
    def first_contact(self, obstacle: object, margin: _Real | None = None) -> tuple[float, tuple[float, float]] | None: ...
    def offset(self, d: _Real) -> RationalOffset: ...
    # Arc-length queries (s in m, 0 <= s <= length), the naming shared with PHPath.
    def point_at_length(self, s: float | npt.ArrayLike) -> _F64: ...
    def __call__(self, s: float | npt.ArrayLike) -> _F64:
        """point_at_length(s): (2,) for a float, s.shape + (2,) for an array."""
    def tangent_at_length(self, s: float | npt.ArrayLike) -> _F64: ...
    @overload
    def heading_at_length(self, s: float) -> float:
        """Heading (rad, in [0, 2*pi)) of the tangent at arc length s (m)."""
    @overload
    def heading_at_length(self, s: npt.ArrayLike) -> _F64: ...
    @overload
    def curvature_at_length(self, s: float) -> float: ...
    @overload
    def curvature_at_length(self, s: npt.ArrayLike) -> _F64: ...
    @overload
    def curvature_rate_at_length(self, s: float) -> float: ...
    @overload
    def curvature_rate_at_length(self, s: npt.ArrayLike) -> _F64: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """GeoJSON-like LineString (local metres) of to_shapely()."""
    def to_shapely(self, tolerance: _Real | None = None) -> Any:
        """shapely LineString of the certified polyline within tolerance (m;
        default 1e-3 x length)."""
    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draws the curve (matplotlib Line2D keywords); returns the Axes."""
    def setpoints(
        self,
        rate_hz: _Real,
        *,
        speed: _Real | None = None,
        profile: SpeedProfile | None = None,
        limits: SpeedLimits | None = None,
        interpolator: str = "exact",
    ) -> Setpoints:
        """Time-stamped setpoints at ``rate_hz`` (Hz): ``phfast.flight.setpoints``."""
    def __eq__(self, other: object) -> bool: ...

class QuinticBatch:
    """N PH quintics with array-valued, cached metrics."""

    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> PHQuintic: ...
    @property
    def length(self) -> _F64: ...
    @property
    def bending_energy(self) -> _F64: ...
    @property
    def max_curvature(self) -> _F64: ...
    @property
    def max_curvature_param(self) -> _F64: ...
    @property
    def max_curvature_rate(self) -> _F64:
        """Exact max |dkappa/ds| per curve, (N,) (1/m^2)."""
    @property
    def max_curvature_rate_param(self) -> _F64: ...
    @property
    def rotation_index(self) -> _F64: ...
    @property
    def control_points(self) -> _F64:
        """(N, 6, 2) control points (m)."""
    @property
    def w(self) -> npt.NDArray[np.complex128]: ...
    def point(self, t: float | npt.ArrayLike) -> _F64:
        """(N, M, 2) for t of shape (M,); (N, 2) for a float."""
    def to_list(self) -> list[PHQuintic]: ...
    def __eq__(self, other: object) -> bool: ...
    def take(self, indices: npt.ArrayLike) -> QuinticBatch: ...
    @staticmethod
    def _from_generators(generators: npt.ArrayLike) -> QuinticBatch:
        """The batch of the rows (x0, y0, Re w0, Im w0, Re w1, Im w1, Re w2,
        Im w2) of an (N, 8) array: how a batch unpickles."""
        ...

def hermite_batch(
    p0: npt.ArrayLike, p5: npt.ArrayLike, d0: npt.ArrayLike, d1: npt.ArrayLike, select: _Select | None = None
) -> QuinticBatch: ...
def poses_batch(
    starts: npt.ArrayLike,
    goals: npt.ArrayLike,
    k0: float | npt.ArrayLike | None = None,
    k1: float | npt.ArrayLike | None = None,
    select: _Select | None = None,
    metrics: bool | None = None,
) -> QuinticBatch:
    """The good PH quintic of every pose pair (rows ``x, y, heading``: m, m,
    radians). ``metrics=True`` also computes the exact lengths (m) and max
    curvatures (1/m) in the same pass (bitwise what the getters give)."""
def g2_chains(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    waypoints: npt.ArrayLike,
    magnitudes: npt.ArrayLike,
    start_curvature: _Real | None = None,
) -> tuple[_F64, _F64, npt.NDArray[np.bool_]]:
    """Tunes each chain start -> W_i -> goal for equal curvature on both sides
    of its waypoint. ``waypoints``: (M, 3) poses (x, y, heading) (m, m, rad);
    ``magnitudes``: (M, 4) tangent magnitudes (k0, k_w-, k_w+, k1) (m per
    unit parameter, > 0). One magnitude at the join is tuned (by at most a
    factor 16), or failing that the waypoint's heading (by at most 60
    degrees), so that ``PHQuintic.from_poses`` on both sides has the same
    curvature at W to 1e-12 of the curvature scale; with ``start_curvature``
    (1/m) also that curvature at ``start`` (its magnitude tuned). Returns
    ``(headings (M,) rad, magnitudes (M, 4) m, ok (M,))``; rows not ``ok``
    keep their input."""
    ...

def hold_start_curvature(
    start: Pose | Sequence[float], goal: Pose | Sequence[float], k0: _Real, k1: _Real, target: _Real
) -> tuple[float, float] | None:
    """The tangent magnitudes ``(k0, k1)`` (m) of the quintic start -> goal
    that starts with signed curvature ``target`` (1/m): its start magnitude
    tuned, or, when none reaches it (its sign is the geometry's; a straight
    start, 0, is reached by none), its end magnitude solved for in closed
    form; each within a factor 16, the curve the one ``PHQuintic.from_poses``
    returns. None when neither exists."""
    ...

def pose_pair_grid_scores(
    start: Pose | Sequence[float],
    goal: Pose | Sequence[float],
    k0: npt.ArrayLike,
    k1: npt.ArrayLike,
    obstacles: Sequence[object],
    kappa_cap: _Real | None = None,
    length_cap: _Real | None = None,
    cutoff: _Real | None = None,
    branches: npt.ArrayLike | None = None,
    row_length_caps: npt.ArrayLike | None = None,
) -> tuple[_F64, _F64, _F64]:
    """Staged scores of the curves start -> goal with tangent magnitudes
    (k0[i], k1[i]) (m, 1-D arrays of N finite values > 0) on each Hermite
    branch b = 0..3 (``poses_batch(.., select=b)``), in one GIL-free call:
    ``(length, max_curvature, clearance)``, float64 arrays of shape (4, N)
    (m, 1/m, m), row b = branch b. ``length`` is always exact.
    ``max_curvature`` is exact where length <= length_cap, inf elsewhere;
    but where the closed-form end curvature max(|kappa(0)|, |kappa(1)|)
    exceeds kappa_cap, that value (a lower bound, > kappa_cap) is reported
    instead. ``clearance`` (over ``obstacles``, as ``min_clearance(..,
    cutoff)[0]``: exact up to ``cutoff`` m, possibly a lower bound above it)
    is computed only where max_curvature <= kappa_cap and length <=
    length_cap; inf elsewhere and without obstacles. Caps (1/m, m): None or
    inf = no bound; caps and cutoff must be >= 0. ``branches`` (N,) of
    0..3: only that branch of each candidate is scored, the other rows of
    its column are inf. ``row_length_caps`` (N,) (m, >= 0 or inf): candidate
    i is capped at min(length_cap, row_length_caps[i])."""

# --------------------------------------------------------------------------
# Obstacles, paths, clearance and separation
# --------------------------------------------------------------------------

class Shape:
    """Core obstacle shape behind phfast.Circle / Rectangle / Polygon."""

    @staticmethod
    def circle(center: _Point, radius: _Real) -> Shape: ...
    @staticmethod
    def polygon(vertices: npt.ArrayLike) -> Shape: ...
    @staticmethod
    def rectangle(center: _Point, width: _Real, height: _Real, angle: _Real) -> Shape: ...
    def inflated(self, d: _Real) -> Shape: ...
    def enclosing_circle(self) -> tuple[tuple[float, float], float]: ...
    def distance_to_point(self, p: _Point) -> float: ...
    @property
    def bounds(self) -> tuple[float, float, float, float]: ...
    @property
    def vertices(self) -> _F64 | None: ...
    @property
    def rounding(self) -> float: ...

class Clearance:
    """distance (m, 0 on contact), t, point, intersects; segment and s on paths."""

    distance: float
    t: float
    point: tuple[float, float]
    intersects: bool
    segment: int
    s: float
    @staticmethod
    def _from_fields(
        distance: float, t: float, point: tuple[float, float], intersects: bool, segment: int, s: float
    ) -> Clearance: ...

class Separation:
    distance: float
    s_a: float
    s_b: float
    point_a: tuple[float, float]
    point_b: tuple[float, float]
    certified: bool
    @staticmethod
    def _from_fields(
        distance: float, s_a: float, s_b: float, point_a: tuple[float, float], point_b: tuple[float, float],
        certified: bool,
    ) -> Separation: ...

class TimedSeparation:
    distance: float
    time: float
    point_a: tuple[float, float]
    point_b: tuple[float, float]
    certified: bool
    @staticmethod
    def _from_fields(
        distance: float, time: float, point_a: tuple[float, float], point_b: tuple[float, float], certified: bool
    ) -> TimedSeparation: ...

class MovingClearance:
    distance: float
    time: float
    point: tuple[float, float]
    intersects: bool
    certified: bool
    @staticmethod
    def _from_fields(
        distance: float, time: float, point: tuple[float, float], intersects: bool, certified: bool
    ) -> MovingClearance: ...

class RationalOffset:
    """Exact offset of a PH quintic: a rational Bezier curve of degree 9."""

    @property
    def distance(self) -> float: ...
    @property
    def weights(self) -> _F64: ...
    @property
    def points(self) -> _F64: ...
    def point(self, t: float | npt.ArrayLike) -> _F64: ...
    @staticmethod
    def _from_fields(
        distance: float, weights: Sequence[float], points: Sequence[tuple[float, float]]
    ) -> RationalOffset: ...

class PHPath:
    """A G1 chain of PH quintics, parameterised by arc length s (m)."""

    def __init__(self, segments: Sequence[PHQuintic]) -> None: ...
    @staticmethod
    def through_poses(poses: Sequence[Pose | Sequence[float]], k: _Real | None = None) -> PHPath: ...
    @property
    def segments(self) -> list[PHQuintic]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> PHQuintic: ...
    @property
    def length(self) -> float: ...
    @property
    def bending_energy(self) -> float: ...
    @property
    def max_curvature(self) -> float: ...
    @property
    def max_curvature_rate(self) -> float:
        """Exact max |dkappa/ds| over all segments (1/m^2)."""
    @property
    def join_defects(self) -> tuple[float, float]: ...
    @property
    def start(self) -> Pose: ...
    @property
    def end(self) -> Pose: ...
    @property
    def breakpoints(self) -> _F64: ...
    def point_at_length(self, s: float | npt.ArrayLike) -> _F64: ...
    def tangent_at_length(self, s: float | npt.ArrayLike) -> _F64: ...
    def curvature_at_length(self, s: float | npt.ArrayLike) -> float | _F64: ...
    def curvature_rate_at_length(self, s: float | npt.ArrayLike) -> float | _F64:
        """Signed dkappa/ds (1/m^2) at arc length s (m)."""
    def locate(self, s: _Real) -> tuple[int, float]: ...
    def sample(self, n: int) -> _F64: ...
    def clearance(self, obstacle: object) -> Clearance: ...
    def min_clearance(self, obstacles: Sequence[object]) -> tuple[float, int]: ...
    def first_contact(self, obstacle: object, margin: _Real | None = None) -> tuple[int, float, float, tuple[float, float]] | None: ...
    def sub_path(self, s0: _Real, s1: _Real) -> PHPath: ...
    def __call__(self, s: float | npt.ArrayLike) -> _F64:
        """point_at_length(s): (2,) for a float, s.shape + (2,) for an array."""
    @overload
    def heading_at_length(self, s: float) -> float:
        """Heading (rad, in [0, 2*pi)) of the tangent at arc length s (m)."""
    @overload
    def heading_at_length(self, s: npt.ArrayLike) -> _F64: ...
    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """GeoJSON-like LineString (local metres) of to_shapely()."""
    def to_shapely(self, tolerance: _Real | None = None) -> Any:
        """shapely LineString of the certified polyline within tolerance (m;
        default 1e-3 x length)."""
    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draws the path (matplotlib Line2D keywords); returns the Axes."""
    def setpoints(
        self,
        rate_hz: _Real,
        *,
        speed: _Real | None = None,
        profile: SpeedProfile | None = None,
        limits: SpeedLimits | None = None,
        interpolator: str = "exact",
    ) -> Setpoints:
        """Time-stamped setpoints at ``rate_hz`` (Hz): ``phfast.flight.setpoints``."""
    def __eq__(self, other: object) -> bool: ...

def ph_spline(
    points: npt.ArrayLike,
    start_tangent: _Point | None = None,
    end_tangent: _Point | None = None,
    closed: bool = False,
) -> PHPath:
    """The C2 PH quintic spline through ``points`` (``(n, 2)``, m): one PH
    quintic per pair of consecutive points, with continuous position, tangent
    and curvature at every node (Albrecht & Farouki 1996; Farouki, Kuspa,
    Manni & Sestini 2001).

    Segments are parameterised by ``t`` in [0, 1] each (uniform knots).
    ``start_tangent`` / ``end_tangent`` are the derivatives ``r'(0)`` of the
    first segment and ``r'(1)`` of the last, in m per unit parameter (not
    normalised: for a unit heading ``u`` pass e.g. ``u * chord``); None frees
    that end, which then gets a *cubic end span* (the end segment is a PH
    cubic, as in Farouki & Dong's ACM TOMS Algorithm 952). ``closed=True``:
    periodic through the points and back to the first (a repeated first point
    at the end is dropped); at least 3 distinct points, no end tangents.

    The good solution is the limit of Newton's iteration from the ordinary
    C2 cubic spline through the same points (same end conditions), returned
    only if every segment is regular, meets its points within 1e-12 of the
    data's scale and turns less than pi more than the cubic spline's segment
    (no extra loop); otherwise ``InvalidInputError`` ("no regular C2 PH
    spline found ..."). Bad input (fewer than 2 points, repeated consecutive
    points, NaN/inf, wrong shape) raises ``InvalidInputError`` or
    ``TypeError`` naming the argument. At most 10**6 points."""

def clearance_matrix(curves: QuinticBatch | Sequence[PHQuintic] | PHQuintic, obstacles: Sequence[object], cutoff: _Real | None = None) -> _F64: ...
def min_clearance(
    curves: QuinticBatch | Sequence[PHQuintic] | PHQuintic, obstacles: Sequence[object], cutoff: _Real | None = None
) -> tuple[_F64, npt.NDArray[np.int64]]: ...
def path_distance(a: PHPath | PHQuintic, b: PHPath | PHQuintic, tol: _Real | None = None) -> Separation: ...
def timed_separation(
    a: PHPath | PHQuintic,
    speed_a: _Real,
    b: PHPath | PHQuintic,
    speed_b: _Real,
    s0_a: _Real | None = None,
    s0_b: _Real | None = None,
    tol: _Real | None = None,
) -> TimedSeparation: ...
@overload
def separation_matrix(
    paths: Sequence[PHPath | PHQuintic], speeds: npt.ArrayLike, tol: _Real | None = None, cutoff: _Real | None = None,
    return_certified: Literal[False] = False,
) -> _F64:
    """(n, n) certified closest approach (m) of every pair flying at constant
    ``speeds`` (m/s) from the same start time, inf on the diagonal. With
    ``cutoff`` (m), only pairs that may come within it at the same time get
    the certified search (a sweep over space-time boxes finds them, without
    visiting every pair); the others get a lower bound above the cutoff:
    their control-point boxes' distance when that is above it, else the
    smallest float above the cutoff. Pairs within the cutoff get exactly
    the values computed without it: a broad phase for checks against a
    separation distance. With ``return_certified``,
    also an (n, n) bool array, False where the search's node budget ran out
    (the distance is then the closest approach found, an upper bound)."""
@overload
def separation_matrix(
    paths: Sequence[PHPath | PHQuintic], speeds: npt.ArrayLike, tol: _Real | None = None, cutoff: _Real | None = None,
    *, return_certified: Literal[True],
) -> tuple[_F64, npt.NDArray[np.bool_]]: ...
def moving_clearance(
    path: PHPath | PHQuintic, speed: _Real, obstacle: object, offsets: npt.ArrayLike, s0: _Real | None = None, tol: _Real | None = None
) -> MovingClearance: ...

#: The largest single array phfast allocates on request (bytes, 8 GiB):
#: larger requests raise MemoryError naming the argument, before allocating.
MAX_OUTPUT_BYTES: int

def _panic_for_tests(message: str) -> None:
    """Test hook: a Rust panic inside phfast's guard, raised as PhFastError."""
def _farouki_shah(
    path: PHPath, t: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, order: int
) -> tuple[npt.NDArray[np.int64], _F64]:
    """The Farouki-Shah recurrence (phfast.flight.interpolator): segment and
    parameter at each time t (s) from the law's v (m/s), a (m/s^2)."""

# --- spatial PH quintics (r'(t) = A(t) i A*(t), quaternion generator) ---------------------------
_Vec3 = Sequence[float] | npt.NDArray[np.floating]
_Angles = Literal["cubic", "energy", "equal"] | tuple[_Real, _Real]
_Params = _Real | npt.ArrayLike

class Pose3:
    """A spatial pose: (x, y, z) in m, heading in rad (from +x towards +y, in [0, 2*pi)),
    pitch (climb angle) in rad, strictly inside (-pi/2, pi/2)."""

    def __init__(self, x: _Real, y: _Real, z: _Real, heading: _Real, pitch: _Real) -> None: ...
    @staticmethod
    def from_degrees(x: _Real, y: _Real, z: _Real, heading_deg: _Real, pitch_deg: _Real) -> Pose3: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def z(self) -> float: ...
    @property
    def heading(self) -> float:
        """Heading (rad, in [0, 2*pi))."""
    @property
    def pitch(self) -> float:
        """Pitch (rad, in (-pi/2, pi/2))."""
    @property
    def position(self) -> tuple[float, float, float]: ...
    @property
    def direction(self) -> tuple[float, float, float]:
        """Unit direction (cos p cos h, cos p sin h, sin p)."""
    def __iter__(self) -> Iterator[float]: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

_Pose3 = Pose3 | Sequence[float] | npt.NDArray[np.floating]

class SpatialPHQuintic:
    """A spatial PH quintic r(t), t in [0, 1]: r'(t) = A(t) i A*(t), A quadratic (Bernstein
    coefficients ``a``, rows (w, x, y, z)). m, rad, 1/m. Free angles (phi0, phi2): A0 = Q(d0) e^{i phi0},
    A2 = Q(d1) e^{i phi2}. "cubic" (the default, cheap, closed form): planar data (equal z, pitch 0)
    give the planar PHQuintic.from_poses default curve, other data the interpolant closest to a PH
    cubic (least |A0 - 2 A1 + A2|, Farouki, Giannelli, Manni & Sestini 2008); "energy" minimises the
    bending energy over the angles (a search, about 2 000 times slower); "equal" takes
    phi0 = phi2 in {0, pi}."""

    def __init__(self, p0: _Vec3, a: npt.ArrayLike) -> None: ...
    @staticmethod
    def from_poses(
        start: _Pose3, goal: _Pose3, k0: _Real | None = None, k1: _Real | None = None, angles: _Angles | None = None
    ) -> SpatialPHQuintic:
        """Interpolant between poses; k0, k1 = |r'(0)|, |r'(1)| (m per unit t, default the chord)."""
    @staticmethod
    def hermite(p0: _Vec3, p5: _Vec3, d0: _Vec3, d1: _Vec3, angles: _Angles | None = None) -> SpatialPHQuintic: ...
    @staticmethod
    def _from_parts(p0: _Vec3, a: npt.ArrayLike, angles: tuple[float, float] | None = None) -> SpatialPHQuintic:
        """The curve of (p0, a), checked as the constructor, with its free angles (rad): unpickling."""
    @property
    def p0(self) -> tuple[float, float, float]: ...
    @property
    def a(self) -> _F64:
        """Generator coefficients, shape (3, 4), rows (w, x, y, z)."""
    @property
    def angles(self) -> tuple[float, float] | None:
        """The free angles (phi0, phi2) in rad, None for a curve built from coefficients."""
    @property
    def control_points(self) -> _F64:
        """Shape (6, 3), m."""
    @property
    def length(self) -> float:
        """Exact arc length (m)."""
    def point(self, t: _Params) -> _F64:
        """(3,) for a float, t.shape + (3,) for an array (m)."""
    def sample(self, n: int) -> _F64:
        """n points equally spaced in arc length, shape (n, 3) (m)."""
    @overload
    def curvature(self, t: _Real) -> float: ...
    @overload
    def curvature(self, t: npt.ArrayLike) -> _F64 | float: ...
    @overload
    def torsion(self, t: _Real) -> float: ...
    @overload
    def torsion(self, t: npt.ArrayLike) -> _F64 | float: ...
    @overload
    def climb_angle(self, t: _Real) -> float: ...
    @overload
    def climb_angle(self, t: npt.ArrayLike) -> _F64 | float: ...
    @overload
    def speed(self, t: _Real) -> float: ...
    @overload
    def speed(self, t: npt.ArrayLike) -> _F64 | float: ...
    @property
    def max_curvature(self) -> float:
        """Exact max |curvature| (1/m)."""
    @property
    def max_torsion(self) -> float:
        """Exact max |torsion| (1/m)."""
    @property
    def max_climb_angle(self) -> float:
        """Exact max |climb angle| (rad)."""
    @property
    def bending_energy(self) -> float:
        """Integral of curvature^2 ds (1/m)."""
    def climb_within(self, gamma_max: _Real) -> bool:
        """Exact check |climb angle| <= gamma_max (rad) on [0, 1]."""
    def frame(self, t: _Params, kind: Literal["rmf", "erf"] | None = None) -> _F64:
        """Rows (e1, e2, e3): (3, 3) or t.shape + (3, 3); rotation-minimising by default."""
    @overload
    def arc_length(self, t: _Real) -> float: ...
    @overload
    def arc_length(self, t: npt.ArrayLike) -> _F64 | float: ...
    @overload
    def param_at_length(self, s: _Real) -> float: ...
    @overload
    def param_at_length(self, s: npt.ArrayLike) -> _F64 | float: ...
    def point_at_length(self, s: _Params) -> _F64:
        """(3,) or s.shape + (3,) (m); s in [0, length] (m)."""
    def __call__(self, s: _Params) -> _F64: ...
    @property
    def start(self) -> Pose3: ...
    @property
    def end(self) -> Pose3: ...
    def __eq__(self, other: object) -> bool: ...

class SpatialQuinticBatch:
    """Curves between pose pairs with exact length (m), max |curvature| and max |torsion| (1/m)."""

    @property
    def length(self) -> _F64: ...
    @property
    def max_curvature(self) -> _F64: ...
    @property
    def max_torsion(self) -> _F64: ...
    @property
    def angles(self) -> _F64:
        """(N, 2) free angles (rad)."""
    @property
    def control_points(self) -> _F64:
        """(N, 6, 3) (m)."""
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> SpatialPHQuintic: ...
    def __eq__(self, other: object) -> bool: ...
    @staticmethod
    def _from_curves(p0: npt.ArrayLike, a: npt.ArrayLike, angles: npt.ArrayLike) -> SpatialQuinticBatch:
        """Rows p0 (N, 3) m, a (N, 3, 4), angles (N, 2) rad, each checked; metrics recomputed: unpickling."""

def spatial_poses_batch(
    starts: npt.ArrayLike,
    goals: npt.ArrayLike,
    k0: _Real | None = None,
    k1: _Real | None = None,
    angles: _Angles | None = None,
) -> SpatialQuinticBatch:
    """Rows (x, y, z, heading, pitch) in m and rad, shape (N, 5) each."""

class SpatialPHPath:
    """A chain of spatial PH quintics, each starting where the previous ends."""

    def __init__(self, segments: Sequence[SpatialPHQuintic]) -> None: ...
    @staticmethod
    def through_poses(poses: Sequence[_Pose3], angles: _Angles | None = None) -> SpatialPHPath:
        """G1 chain: segment k from poses[k] to poses[k+1], tangent magnitudes the chords."""
    @property
    def segments(self) -> list[SpatialPHQuintic]: ...
    def __len__(self) -> int: ...
    @property
    def length(self) -> float:
        """Total arc length (m)."""
    @property
    def max_curvature(self) -> float: ...
    @property
    def max_torsion(self) -> float: ...
    def point_at_length(self, s: _Params) -> _F64: ...
    @overload
    def curvature_at_length(self, s: _Real) -> float: ...
    @overload
    def curvature_at_length(self, s: npt.ArrayLike) -> _F64 | float: ...
    @property
    def start(self) -> Pose3: ...
    @property
    def end(self) -> Pose3: ...
    def __eq__(self, other: object) -> bool: ...

class Shape3:
    """Core 3-D obstacle behind phfast.Sphere / Cylinder / Prism / Box (m, rad)."""

    @staticmethod
    def sphere(center: Sequence[float] | npt.NDArray[np.floating], radius: _Real) -> Shape3: ...
    @staticmethod
    def cylinder(center: Sequence[float] | npt.NDArray[np.floating], radius: _Real, z_min: _Real, z_max: _Real) -> Shape3: ...
    @staticmethod
    def prism(vertices: npt.ArrayLike, z_min: _Real, z_max: _Real) -> Shape3: ...
    @staticmethod
    def box(
        center: Sequence[float] | npt.NDArray[np.floating], size: Sequence[float] | npt.NDArray[np.floating], yaw: _Real | None = None
    ) -> Shape3: ...
    def inflated(self, d: _Real) -> Shape3: ...
    def distance_to_point(self, point: Sequence[float] | npt.NDArray[np.floating]) -> float: ...
    @property
    def bounds(self) -> tuple[float, float, float, float, float, float]: ...
    @property
    def kind(self) -> Literal["sphere", "cylinder", "prism", "box"]: ...
    @property
    def rounding(self) -> float: ...
    @property
    def vertices(self) -> _F64 | None: ...
    @staticmethod
    def _rebuild(kind: str, parts: tuple[Any, ...], rounding: _Real) -> Shape3:
        """The shape of kind ("sphere", "cylinder", "prism", "box") from its constructor's arguments, grown by
        rounding (m): unpickling."""

class Clearance3:
    """distance (m, 0 on contact), t (a crossing's first entry), point (x, y, z), intersects."""

    distance: float
    t: float
    point: tuple[float, float, float]
    intersects: bool
    @staticmethod
    def _from_fields(distance: float, t: float, point: tuple[float, float, float], intersects: bool) -> Clearance3: ...

def clearance3(control_points: npt.ArrayLike, shape: object) -> Clearance3:
    """Certified clearance of a (6, 3) control polygon's curve from a 3-D obstacle."""
def clearance3_lower_bound(control_points: npt.ArrayLike, shape: object) -> float: ...
def clearance3_matrix(control_points: npt.ArrayLike, shapes: Sequence[object], cutoff: _Real | None = None) -> _F64:
    """(N, K) clearances (m) of (N, 6, 3) control polygons' curves; inf beyond ``cutoff``."""
def clearance3_at_least(control_points: npt.ArrayLike, shapes: Sequence[object], threshold: _Real) -> npt.NDArray[np.bool_]:
    """(N,) whether each curve's clearance (m) from every shape is > 0 and >= ``threshold`` (m)."""
