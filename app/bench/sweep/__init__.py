"""Sweep infrastructure of the ``agr bench`` sweeps (figure, scenario, faults, suite).

A sweep is a list of small, seeded :class:`WorkItem` run by a backend — ``local``
(a watched process pool, the default) or ``ray`` (Ray tasks on a local instance or a
cluster) — with per-item timeouts, retries of items whose worker died, a journal
(``chunks.jsonl``) that ``--resume`` continues from, and progress on stderr. A failed
item is reported by its key and parameters; the sweep finishes the rest.

This package defines no ``NAME``: it is not a benchmark itself.
"""

from __future__ import annotations

from .backend import Limits
from .engine import SweepOptions, SweepReport, run_sweep
from .items import Outcome, WorkItem
from .options import UsageError, add_sweep_arguments, parse_list, sweep_options

__all__ = [
    "Limits",
    "Outcome",
    "SweepOptions",
    "SweepReport",
    "UsageError",
    "WorkItem",
    "add_sweep_arguments",
    "parse_list",
    "run_sweep",
    "sweep_options",
]
