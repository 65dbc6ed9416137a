"""The paper's claims, each measured under both definitions of feasible
(:mod:`.methods`) and given a verdict: ``agree``, ``partly`` or
``disagree``, with the numbers behind it and the rule that decided.

1. *Curvature manipulation gives an unacceptable bending energy or an
   unflyable path; imposing the constraints increases its length
   tremendously* (the paper's scene and the placements).
2. *The proposed path obeys the curvature bound with much lower bending
   energy and a near-optimal length.*
3. *The baseline fails outside a narrow band of first-quadrant headings
   (start 40-60 deg, goal 30-55 deg); the proposed method works for all
   angles.*
4. The premise of the case table: *the safe cases (a, b, e, f) can be
   handled by curvature manipulation, the unsafe ones cannot.*

Thresholds (stated so a reader can disagree with them, not hidden): "much
lower" energy is at most half; "near-optimal" length is within 10 % of
``L_free``; "tremendous" length is at least twice ``L_free``; "fails" and
"works" are at most 10 % and at least 90 % feasible; "for all angles" is
100 %.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..cases import SAFE_CASES
from ..planning import PlanResult
from .methods import CAP_RATIO, capped_ok
from .sweeps import PAPER_BAND, SweepResult, band_mask

__all__ = ["DEFINITIONS", "claim1", "claim2", "claim_rows", "band_row", "case_premise_row", "like_with_like"]

DEFINITIONS = {"any": "any length", "capped": f"L <= {CAP_RATIO} L_free"}
MUCH_LOWER, NEAR_OPTIMAL, TREMENDOUS, WORKS, FAILS = 0.5, 1.10, 2.0, 0.9, 0.1

Results = Mapping[str, tuple[PlanResult, float]]


def _ok(r: PlanResult, definition: str, l_free: float) -> bool:
    return r.feasible if definition == "any" else capped_ok(r, l_free)


def claim1(base: PlanResult, definition: str, l_free: float) -> tuple[str, str]:
    """The baseline on one scene: its verdict and the numbers."""
    if not _ok(base, definition, l_free):
        return "agree", f"no feasible single quintic ({base.reason or 'too long'})"
    ratio = base.length / l_free
    nums = f"feasible: L = {base.length:.4g} m = {ratio:.3g} L_free, E = {base.bending_energy:.4g} 1/m"
    return ("partly" if ratio >= TREMENDOUS else "disagree"), nums


def claim2(prop: PlanResult, base: PlanResult, definition: str, l_free: float) -> tuple[str, str]:
    """A waypoint rule against the baseline's returned path on one scene."""
    if not _ok(prop, definition, l_free):
        return "disagree", f"no feasible path ({prop.reason or 'too long'})"
    e_ratio = prop.bending_energy / base.bending_energy if base.bending_energy > 0 else math.inf
    l_ratio = prop.length / l_free
    good = (e_ratio <= MUCH_LOWER) + (l_ratio <= NEAR_OPTIMAL)
    nums = f"E = {prop.bending_energy:.4g} 1/m = {e_ratio:.3g} x baseline's; L = {prop.length:.4g} m = {l_ratio:.3g} L_free"
    return ("agree" if good == 2 else "partly"), nums


def claim_rows(
    results: Results,
    l_free: float,
    proposed: list[str],
    shortest: str = "baseline, shortest",
    least_energy: Mapping[str, str] | None = None,
) -> list[dict[str, Any]]:
    """Claims 1 and 2 on one scene, both definitions. Claim 1 judges the
    *shortest* feasible baseline (the fair test of "its length increases
    tremendously"); claim 2 compares each proposed rule's energy with the
    *least-energy* baseline under the same definition (its returned path,
    the least-bent clearing curve, when none is feasible)."""
    least_energy = least_energy or {"any": "baseline, least energy", "capped": f"baseline, least energy, L <= {CAP_RATIO} L_free"}
    rows = []
    for d, dname in DEFINITIONS.items():
        v, nums = claim1(results[shortest][0], d, l_free)
        rows.append({"claim": "1: baseline unacceptable", "feasible if": dname, "method": shortest, "verdict": v, "numbers": nums})
        base = results[least_energy[d]][0]
        for label in proposed:
            v, nums = claim2(results[label][0], base, d, l_free)
            rows.append({"claim": "2: proposed much better", "feasible if": dname, "method": label, "verdict": v, "numbers": nums})
    return rows


def band_row(
    res: SweepResult,
    definition: str,
    baseline: str = "baseline",
    proposed: tuple[str, ...] = ("paper rule", "waypoint, auto rule"),
) -> dict[str, Any]:
    """Claim 3 on a first-quadrant sweep under one definition."""
    inside = band_mask(res)
    (s0, s1), (g0, g1) = PAPER_BAND
    s, g = np.meshgrid(res.start_deg, res.goal_deg, indexing="ij")
    above = ~inside & ((s > s1) | (g > g1))
    below = ~inside & ((s < s0) | (g < g0))
    ok = res.ok(baseline, definition)

    def frac(mask: np.ndarray) -> float:
        return float(ok[mask].mean()) if mask.any() else math.nan

    f_in, f_out = frac(inside), frac(~inside)
    if f_in >= WORKS and f_out <= FAILS:
        verdict = "agree"
    elif f_in >= WORKS and f_out <= f_in - 0.2:
        verdict = "partly"
    else:
        verdict = "disagree"
    row: dict[str, Any] = {
        "feasible if": DEFINITIONS[definition],
        "baseline inside band": f_in,
        "outside": f_out,
        "above band": frac(above),
        "below band": frac(below),
        "band verdict": verdict,
    }
    for p in proposed:
        f = float(res.ok(p, definition).mean())
        row[f"{p}: all angles"] = f
        row[f"{p} verdict"] = "agree" if f == 1.0 else ("partly" if f >= WORKS else "disagree")
    return row


def case_premise_row(res: SweepResult, definition: str, baseline: str = "baseline") -> dict[str, Any]:
    """Claim 4 on a full-circle sweep: the baseline's feasible fraction in
    the safe and in the unsafe cases, and per case letter."""
    letters = np.char.rstrip(res.case, "'")
    safe = np.isin(letters, list(SAFE_CASES))
    ok = res.ok(baseline, definition)
    f_safe = float(ok[safe].mean()) if safe.any() else math.nan
    f_unsafe = float(ok[~safe].mean()) if (~safe).any() else math.nan
    if f_safe >= WORKS and f_unsafe <= FAILS:
        verdict = "agree"
    elif f_safe >= f_unsafe + 0.2:
        verdict = "partly"
    else:
        verdict = "disagree"
    row: dict[str, Any] = {"feasible if": DEFINITIONS[definition], "safe cases": f_safe, "unsafe cases": f_unsafe, "verdict": verdict}
    for letter in "abcdefghij":
        m = letters == letter
        row[letter] = float(ok[m].mean()) if m.any() else math.nan
    return row


def like_with_like(res: SweepResult, a: str, b: str, definition: str) -> dict[str, Any]:
    """Mean and worst length of two methods over the pairs where both are
    feasible (like with like)."""
    both = res.ok(a, definition) & res.ok(b, definition)
    row: dict[str, Any] = {"feasible if": DEFINITIONS[definition], "pairs both feasible": int(both.sum())}
    for m in (a, b):
        ln = res.length[m][both]
        row[f"{m} mean L (m)"] = float(ln.mean()) if ln.size else math.nan
        row[f"{m} worst L (m)"] = float(ln.max()) if ln.size else math.nan
    return row

