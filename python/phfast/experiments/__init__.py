"""The paper's experiment, its claims measured, and heading sweeps.

* :mod:`.scenes` — :class:`Scenario`, the paper's scene, placements;
* :mod:`.methods` — the methods compared and their table, the two
  definitions of feasible;
* :mod:`.sweeps` — sweeps over heading pairs;
* :mod:`.claims` — the claims' verdicts; :mod:`.sensitivity` — their
  dependence on kappa_max and d_safe;
* :mod:`.paper` — ``run_paper`` (``phfast paper``); :mod:`.report` —
  ``report.md``; :mod:`.tables` — Markdown and CSV;
* :mod:`.swarm_study` — Monte-Carlo studies of swarms;
* :mod:`.cluster` — where studies run: local processes or a Dask cluster.
"""

from .continuity import continuity_study
from .methods import CAP_RATIO, METHODS, PAPER_RULE, capped_ok, method_table, run_methods
from .paper import run_paper
from .scenes import PAPER_OBSTACLE, Scenario, paper_scenario, placements
from .sensitivity import D_SAFES, KAPPAS, sensitivity
from .sweeps import PAPER_BAND, PAPER_METHOD, SWEEP_METHODS, SweepResult, band_mask, sweep
from .swarm_study import SwarmRun, swarm_study
from .tables import markdown_table, write_csv

__all__ = [
    "CAP_RATIO",
    "D_SAFES",
    "KAPPAS",
    "METHODS",
    "PAPER_BAND",
    "PAPER_METHOD",
    "PAPER_OBSTACLE",
    "PAPER_RULE",
    "SWEEP_METHODS",
    "Scenario",
    "SwarmRun",
    "SweepResult",
    "band_mask",
    "capped_ok",
    "continuity_study",
    "markdown_table",
    "method_table",
    "paper_scenario",
    "placements",
    "run_methods",
    "run_paper",
    "sensitivity",
    "swarm_study",
    "sweep",
    "write_csv",
]
