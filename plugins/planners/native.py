"""The native planners: ``pomcp`` and ``rage`` (spec §7, §8), searched in C++.

Both wrap :class:`agr._native.AgrPlanner`; the search runs without the GIL, so a
caller may plan on a worker thread while the behaviour tree keeps ticking. A decision
searches on ``Budget.threads`` cores (every core when None) with root-parallel trees,
deterministic for a seed and a thread count, and keeps the subtree of the action taken
and the observation received for the next decision (``reuse``).
"""

from __future__ import annotations

import threading
from typing import Any, ClassVar

from agr import _native
from agr.plugins.api import ActionValue, BeliefSummary, Budget, Decision, PlannerBase
from agr.plugins.pomdp import Problem

MIN_PARTICLES = 64
"""The robot's particle floor: reinvigoration refills a thinner next belief up to it."""


class NativePlanner(PlannerBase):
    """POMCP over the AGR-POMDP, configured by :class:`agr._native.SearchParams`."""

    name: ClassVar[str] = "pomcp"
    shaping: ClassVar[bool] = False

    def __init__(self, *, ire: bool = False, exploration: float = 30.0, reuse: bool = True) -> None:
        super().__init__()
        self.params = _native.SearchParams()
        self.params.exploration = exploration
        self.params.reuse = reuse
        # A live run's belief must last for hundreds of decisions (SearchParams docs).
        self.params.min_particles = MIN_PARTICLES
        self.params.threads = 0
        self.params.shaping = self.shaping
        self.params.pgs_rollouts = self.shaping
        self.params.ire = ire
        self._native: _native.AgrPlanner | None = None
        self._guard = threading.Lock()
        self._planning = False

    @property
    def native(self) -> _native.AgrPlanner:
        if self._native is None:
            raise RuntimeError("reset() first")
        return self._native

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self._native = _native.AgrPlanner(problem.model, self.params, seed)
        self._native.reset(particles)

    def _plan(self, budget: Budget) -> Decision:
        native = self.native
        native.set_threads(budget.threads or 0)
        with self._guard:
            self._planning = True
        try:
            raw = native.plan(budget.simulations or 0, budget.time_limit or 0.0)
        finally:
            with self._guard:
                self._planning = False
        return self._decision(raw)

    def stop(self) -> None:
        """End a plan in progress after its current simulation (the belief is untouched)."""
        super().stop()
        with self._guard:
            if self._planning and self._native is not None:
                self._native.stop()

    def _decision(self, raw: dict[str, Any]) -> Decision:
        problem = self.problem
        action = int(raw["action"])
        fallback = (
            "out of particles: acting uniformly at random" if raw["random_fallback"] else None
        )
        actions = tuple(
            ActionValue(
                int(a["action"]), problem.action_name(int(a["action"])), a["visits"], a["value"]
            )
            for a in raw["actions"]
        )
        extra: dict[str, Any] = {}
        if raw.get("stopped"):
            extra["stopped"] = True
        reused = int(raw["reused_visits"])
        extra["threads"] = int(raw["threads"])
        extra["reused_fraction"] = reused / (reused + int(raw["simulations"]) or 1)
        relevance = raw.get("relevance") or []
        if self.params.ire and len(relevance) == len(problem.hotel.part_names):
            # (none when the search did not run: the out-of-particles fallback)
            extra["relevance"] = dict(zip(problem.hotel.part_names, relevance, strict=True))
        return Decision(
            action=action,
            name=problem.action_name(action),
            simulations=int(raw["simulations"]),
            seconds=float(raw["seconds"]),
            particles=int(raw["particles"]),
            tree_nodes=int(raw["tree_nodes"]),
            max_depth=int(raw["max_tree_depth"]),
            fallback=fallback,
            actions=actions,
            extra=extra,
        )

    def _update(self, action: int, observation: int) -> None:
        self.native.update(action, observation)

    def _belief(self) -> BeliefSummary:
        return self.problem.summary_from_native(_native.agr_belief(self.native))

    @property
    def out_of_particles(self) -> bool:
        return self._native is not None and self._native.out_of_particles


class PomcpPlanner(NativePlanner):
    """POMCP: UCB1 tree search with uniformly random rollouts and particle beliefs."""

    name: ClassVar[str] = "pomcp"
    shaping: ClassVar[bool] = False


class RagePlanner(NativePlanner):
    """RAGE: POMCP with potential-based goal shaping and goal-driven rollouts."""

    name: ClassVar[str] = "rage"
    shaping: ClassVar[bool] = True
