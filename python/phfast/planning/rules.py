"""Where the intermediate pose goes, and the rounds of the iterative process.

A rule proposes, round after round, candidate chains ``a -> W -> b``: a
waypoint pose ``W = (x, y, heading)`` and four tangent magnitudes (multiples
of each segment's chord for ``k0, k_W-, k_W+, k1``). The first round with a
feasible chain wins (:mod:`phfast.planning.waypoint`).

* ``"paper"`` — the paper, literally. W is section 4.1's point
  ``c + (r_d + d_safe) (cos xi, sin xi)`` on the enclosing circle pushed out
  by the safety distance (read as a radial margin), ``xi`` fixed by the side
  from which the path first meets that circle; the heading is section 4.2's
  table. The iterative process is Figure 16's *curvature manipulation of the
  two segments*: the tangent magnitudes only, in shells of growing spread
  around 1 over :data:`PAPER_LEVELS` (8 rounds, 4 096 combinations). W
  itself never moves. A safe case has no table heading: the paper handles
  it by curvature manipulation of the single quintic, so the rule proposes
  nothing there.
* ``"extended"`` — phfast's extension of that process: the same W, then the
  safety margin scaled (x1 to x4) and the waypoint turned around the circle
  (up to +-90 degrees), with seven magnitude patterns in every round.
* ``"tangent"`` — W where a heading is tangent to the safety circle, both
  sides, for two headings: the table's (none in a safe case) and the
  chord's, with the extended process's rounds. The chord's heading barely
  deflects a long leg past a small obstacle, where the table's swings it wide.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator

import numpy as np

from .._core import PHQuintic, Pose
from ..geometry import Circle, Obstacle

__all__ = ["PAPER_LEVELS", "approach_side", "paper_waypoint", "rounds"]

#: Tangent-magnitude levels of the paper rule's process, nearest to 1 first.
PAPER_LEVELS = (1.0, 2**-0.5, 2**0.5, 0.5, 2.0, 2**-1.5, 2**1.5, 4.0)

# The extended and tangent processes: magnitude patterns tried in every
# round, and the rounds' (margin factor, waypoint turn) in order.
_K_PATTERNS = np.array(
    [(1.0, 1.0, 1.0, 1.0), (0.7, 0.7, 0.7, 0.7), (1.4, 1.4, 1.4, 1.4), (1.0, 0.6, 0.6, 1.0),
     (1.0, 1.6, 1.6, 1.0), (0.5, 1.0, 1.0, 0.5), (2.0, 1.0, 1.0, 2.0)]
)
_MARGINS = (1.0, 1.25, 1.5, 2.0, 3.0, 4.0)
_TURNS = (0.0,) + tuple(s * math.radians(d) for d in (10, 20, 30, 45, 60, 90) for s in (1, -1))
_SCHEDULE = tuple((m, turn) for turn in _TURNS for m in _MARGINS)

_SIDE_XI = {"bottom": math.pi / 2, "right": math.pi, "top": 3 * math.pi / 2, "left": 0.0}


def approach_side(angle: float) -> str:
    """The side of the obstacle (seen from its centre, angle in radians) on
    which the path first meets the safety circle."""
    a = math.degrees(angle) % 360.0
    if 45.0 <= a < 135.0:
        return "top"
    if 135.0 <= a < 225.0:
        return "left"
    if 225.0 <= a < 315.0:
        return "bottom"
    return "right"


def _safety_radius(obstacle: Obstacle, d_safe: float, margin: float) -> tuple[tuple[float, float], float]:
    (cx, cy), rd = obstacle.enclosing_circle()
    return (cx, cy), rd + max(d_safe, 1e-9 * max(1.0, rd)) * margin


def paper_xi(a: Pose, b: Pose, obstacle: Obstacle, d_safe: float) -> float | None:
    """Section 4.1's angle ``xi`` (radians): pi/2 when the path a -> b first
    meets the safety circle from the bottom, pi from the right, 3pi/2 from
    the top, 0 from the left; None if it does not meet it."""
    (cx, cy), radius = _safety_radius(obstacle, d_safe, 1.0)
    seg = PHQuintic.from_poses(a, b)
    contact = seg.first_contact(Circle((cx, cy), radius)) or seg.first_contact(obstacle, d_safe)
    if contact is None:
        return None
    _, (px, py) = contact
    return _SIDE_XI[approach_side(math.atan2(py - cy, px - cx))]


def _on_circle(obstacle: Obstacle, d_safe: float, xi: float, margin: float, heading: float) -> tuple[float, float, float]:
    (cx, cy), radius = _safety_radius(obstacle, d_safe, margin)
    return (cx + radius * math.cos(xi), cy + radius * math.sin(xi), heading)


def paper_waypoint(a: Pose, b: Pose, obstacle: Obstacle, d_safe: float, heading: float | None) -> tuple[float, float, float] | None:
    """Section 4.1's waypoint ``(x, y, heading)`` with section 4.2's
    ``heading`` (None, a safe case: no waypoint)."""
    xi = paper_xi(a, b, obstacle, d_safe)
    if heading is None or xi is None:
        return None
    return _on_circle(obstacle, d_safe, xi, 1.0, heading)


def _travel_heading(a: Pose, b: Pose, xi: float) -> float:
    """The heading tangent to a circle at angle ``xi``, oriented along a -> b
    (the extended rule's heading in a safe case, which has no table heading)."""
    t1 = xi + math.pi / 2
    chord = math.atan2(b.y - a.y, b.x - a.x)
    return t1 if math.cos(t1 - chord) >= 0 else t1 - math.pi


def _tangent_waypoints(
    a: Pose, b: Pose, obstacle: Obstacle, d_safe: float, heading: float | None, margin: float, turn: float
) -> list[tuple[float, float, float]]:
    (cx, cy), radius = _safety_radius(obstacle, d_safe, margin)
    chord = math.atan2(b.y - a.y, b.x - a.x)
    # The table's heading, and the chord's: on a long chord past a small
    # obstacle the table's heading swings the path wide (20 % longer on a
    # 400 m transit), the chord's barely deflects it.
    headings = [chord] if heading is None or _same_angle(heading, chord) else [heading, chord]
    out = []
    for h in headings:
        for side in (+1.0, -1.0):
            # W = c + side * R * n, n the left normal of the heading: the
            # heading is tangent to the safety circle at W.
            xi = math.atan2(side * math.cos(h), -side * math.sin(h)) + turn
            out.append((cx + radius * math.cos(xi), cy + radius * math.sin(xi), h))
    return out


def _same_angle(p: float, q: float) -> bool:
    return abs(math.remainder(p - q, math.tau)) < 1e-12


def _paper_shells() -> Iterator[np.ndarray]:
    """Magnitude combinations (n, 4) whose largest level index is r, r = 0..7."""
    for r in range(len(PAPER_LEVELS)):
        idx = [c for c in itertools.product(range(r + 1), repeat=4) if max(c) == r]
        yield np.array(PAPER_LEVELS)[np.array(idx)]


_PAPER_SHELLS = tuple(_paper_shells())


def rounds(
    rule: str, a: Pose, b: Pose, obstacle: Obstacle, d_safe: float, heading: float | None
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """The rounds of ``rule``'s iterative process for a -> b around
    ``obstacle``: per round, waypoints (n, 3) and magnitudes (n, 4)."""
    if rule == "paper":
        wp = paper_waypoint(a, b, obstacle, d_safe, heading)
        if wp is None:
            return
        for shell in _PAPER_SHELLS:
            yield np.tile(wp, (len(shell), 1)), shell
        return
    xi0 = 0.0
    if rule == "extended":
        xi = paper_xi(a, b, obstacle, d_safe)
        if xi is None:
            return
        xi0 = xi
    for margin, turn in _SCHEDULE:
        if rule == "extended":
            h = heading if heading is not None else _travel_heading(a, b, xi0 + turn)
            wps = [_on_circle(obstacle, d_safe, xi0 + turn, margin, h)]
        else:
            wps = _tangent_waypoints(a, b, obstacle, d_safe, heading, margin, turn)
        if not wps:
            return
        yield np.repeat(np.array(wps, float), len(_K_PATTERNS), axis=0), np.tile(_K_PATTERNS, (len(wps), 1))
