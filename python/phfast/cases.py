"""The paper's case table (section 3) and intermediate headings (section 4.2).

Headings are normalised to [0, 2pi) and binned into half-open quadrants
Q1 = [0, pi/2), Q2 = [pi/2, pi), Q3 = [pi, 3pi/2), Q4 = [3pi/2, 2pi) (the
paper's closed intervals overlap at the boundaries; phfast's bins do not).

=====  ====================================  =======
case   start / final quadrant (either order)  verdict
=====  ====================================  =======
a      Q1, Q2                                safe
b      Q1, Q3                                safe
c      Q1, Q4                                unsafe
d      Q2, Q3                                unsafe
e      Q2, Q4                                safe
f      Q3, Q4                                safe
g-j    both in Q1, Q2, Q3, Q4                unsafe
=====  ====================================  =======

"Inverted" means the start quadrant is the larger one. Away from the
boundary headings pi/2 and 3pi/2 the rule reads: safe iff
``cos(theta_s) * cos(theta_f) < 0``. At those two headings the cosine is 0
and the half-open bins decide: 90 deg is in Q2, so (60, 90) is case a, safe,
where the cosine test would say unsafe (280 of the 5 184 pairs of a 5-degree
grid differ).

``mode="paper"`` classifies in the world frame, as the paper does (its
scenario flies roughly along +y). ``mode="chord"`` first rotates the frame so
that the chord from start to goal points along +y, which makes the verdict
independent of the world frame (safe iff ``sin(theta_s - phi) *
sin(theta_f - phi) < 0``, ``phi`` the chord direction, likewise away from
the bins' boundaries).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from . import args
from ._core import Pose
from .errors import InvalidInputError

__all__ = [
    "CASES",
    "SAFE_CASES",
    "CaseInfo",
    "classify",
    "frame_rotation",
    "intermediate_heading",
    "quadrant",
]

Mode = Literal["paper", "chord"]

TAU = 2.0 * math.pi
SAFE_CASES = frozenset("abef")
CASES = "abcdefghij"
_PAIR_TO_CASE = {
    (1, 2): "a",
    (1, 3): "b",
    (1, 4): "c",
    (2, 3): "d",
    (2, 4): "e",
    (3, 4): "f",
    (1, 1): "g",
    (2, 2): "h",
    (3, 3): "i",
    (4, 4): "j",
}
# Section 4.2: the intermediate heading is theta_s + sign * pi/2.
_TURN = {
    ("g", False): +1,
    ("i", False): +1,
    ("h", False): -1,
    ("j", False): -1,
    ("c", False): +1,
    ("c", True): -1,
    ("d", False): -1,
    ("d", True): +1,
}


def _normalise(a: float) -> float:
    r = math.fmod(a, TAU)
    if r < 0:
        r += TAU
    return 0.0 if r >= TAU else r


def quadrant(heading: float) -> int:
    """Quadrant 1-4 of a heading (radians), half-open bins starting at 0."""
    h = _normalise(args.real(heading, "heading"))
    return min(int(h // (math.pi / 2)) + 1, 4)


@dataclass(frozen=True)
class CaseInfo:
    """The case of a pose pair: letter a-j, whether inverted, the verdict,
    the two quadrants and the frame they were read in."""

    letter: str
    inverted: bool
    safe: bool
    start_quadrant: int
    goal_quadrant: int
    mode: str

    def __str__(self) -> str:
        inv = " inverted" if self.inverted else ""
        verdict = "safe" if self.safe else "unsafe"
        return f"case {self.letter}{inv} (Q{self.start_quadrant} -> Q{self.goal_quadrant}, {verdict}, {self.mode} frame)"


def frame_rotation(start: Pose | Sequence[float], goal: Pose | Sequence[float], mode: Mode = "paper") -> float:
    """The angle (radians) added to headings before they are binned: 0 in
    the paper's frame; ``pi/2 - phi`` in the chord frame."""
    start, goal = args.as_pose(start, "start"), args.as_pose(goal, "goal")
    args.check_choice(mode, "mode", ("paper", "chord"))
    if mode == "chord":
        _chord_frame_defined(start, goal)
    if mode == "paper":
        return 0.0
    if mode == "chord":
        phi = math.atan2(goal.y - start.y, goal.x - start.x)
        return math.pi / 2 - phi
    raise InvalidInputError(f"mode must be 'paper' or 'chord', got {mode!r}")


def _chord_frame_defined(start: Pose, goal: Pose) -> None:
    if start.distance_to(goal) == 0.0:
        raise InvalidInputError(f"start and goal positions coincide: the chord frame is undefined ({start.position})")


def classify(start: Pose | Sequence[float], goal: Pose | Sequence[float], mode: Mode = "paper") -> CaseInfo:
    """The paper's case of the pose pair ``start`` -> ``goal`` (each a
    ``Pose`` or ``(x, y, heading)``, radians) in the frame ``mode``."""
    start, goal = args.as_pose(start, "start"), args.as_pose(goal, "goal")
    args.check_choice(mode, "mode", ("paper", "chord"))
    if mode == "chord":
        _chord_frame_defined(start, goal)
    rot = frame_rotation(start, goal, mode)
    qs, qf = quadrant(start.heading + rot), quadrant(goal.heading + rot)
    letter = _PAIR_TO_CASE[(min(qs, qf), max(qs, qf))]
    return CaseInfo(letter, qs > qf, letter in SAFE_CASES, qs, qf, mode)


def intermediate_heading(start: Pose | Sequence[float], goal: Pose | Sequence[float], mode: Mode = "paper", case: CaseInfo | None = None) -> float | None:
    """Heading (radians, world frame, in [0, 2pi)) of the intermediate pose
    by section 4.2, or None for a safe case. The rule adds +-pi/2 to the
    start heading, which is the same in every frame. ``case``: the pair's
    case if already classified (in ``mode``), so it is not derived again."""
    start, goal = args.as_pose(start, "start"), args.as_pose(goal, "goal")
    if case is not None and not isinstance(case, CaseInfo):
        raise TypeError(f"case must be a CaseInfo or None, got {args.describe(case)}")
    info = case if case is not None and case.mode == mode else classify(start, goal, mode)
    if info.safe:
        return None
    inverted = info.inverted if info.letter in "cd" else False
    return _normalise(start.heading + _TURN[(info.letter, inverted)] * math.pi / 2)
