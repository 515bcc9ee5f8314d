"""The ``bayes-rage`` planner: RAGE's native search from the exact Bayesian belief.

Why it exists (README, "Decision quality"): RAGE's particle belief is refilled by
local moves that weigh a changed fact only against the particle's own recorded
answers, so a single contradicting INSPECT_TYPE answer could flip the type against a
mounted part that only the true type uses, and a wrong-type delivery followed. This
planner keeps the exact posterior over the hidden world (``agr._native.ExactBelief``,
the model's own transition enumerated and its observation likelihood applied) and
draws every decision's root states from it; the search is RAGE's, in C++, with three
changes aimed at the wasted deliveries (README, "Decision quality"):

- ``root="halving"``: sequential halving over the root actions instead of UCB1, so
  the first-explored action cannot outgrow the others (``"ucb"``: RAGE's rule);
- ``guided=True``: rollouts act as a robot that knows the sampled world would (bring
  the true type's missing parts after the looks that make a delivery informed),
  instead of RAGE's greedy one-step trials;
- ``max_backup=16``: a node below the root passes up its best value among the actions
  tried at least 16 times, not the mean of every explored return (UCB tries every
  action of every new node, and a look opens many nodes, so a look's mean was dragged
  down by the deliveries tried below it; 0: RAGE's mean backup). At 1 (the first
  version) the best of single-sample values was biased upward, most where a look had
  opened many young nodes, and bayes-rage looked on while the worker waited.

Three more, after judging on the whole suite (README, "Decision quality"):

- ``shaping=False``: no RAGE potential shaping in the search. A delivery resets its
  container's P(empty) to an unreliable value (a published quirk), so the shaping term
  charges every delivery until the next inventory look; with guided rollouts the
  shaping is not needed to find deliveries, and with it bayes-rage kept looking while
  the worker waited for a part it knew to be missing.
- ``exploration=5``: UCB's constant below the root, scaled to the unshaped returns
  (RAGE's 30 suits values ten times larger under shaping weight 10; at 30 the subtrees
  were near-uniform and their returns a random policy's, with its useless deliveries).
- ``informed="world"``: the root states' running type estimate is the exact
  posterior (``AgrModel.set_type_posterior``), a type-specific delivery is judged by
  the sampled world's type (rule ``type_guesses_by_world``: a right guess earns what a
  sure delivery earns, a wrong one costs ``bring_unused`` as before, and the exact
  belief weighs the worlds), and the guided rollouts do not read that type (rule
  ``blind_guided_rollouts``). Before, a guess cost −10 even when right and the
  rollouts brought the part the worker waited for by reading the hidden type, so
  "look, then the rollout brings the right part" beat every delivery until the
  belief was sure (P ≥ 0.89): where every part that tells the types apart is missing
  bayes-rage looked while the worker waited, 47 s longer than the omniscient robot.
  ``"posterior"`` keeps the published rewards with the posterior as the type estimate
  (the rewards call a delivery informed once the belief is sure of the type);
  ``"answers"`` (the published estimate) counts INSPECT_TYPE answers only.

And two root rules read from the exact posterior (``doubt``, README, "Decision
quality"; timed models only, where a look is ~2 s and a delivery ~49 s):

- no delivery whose part is more than ``doubt`` likely to be on the hotel or the table
  already: a look settles it first. The belief is right to doubt (the model's worker
  may take a part between two looks), and the search cannot tell a 1 % waste from its
  own noise, so it brought such parts in 2 of 20 runs with nothing missing;
- when a delivery is useful with probability ≥ 1 − ``doubt``, bring one of those and do
  not look: no reading can change what it is worth, while the search's value of a look
  is biased upward (the best of many young observation nodes), and it kept looking for
  10–15 s while the worker waited for that part.

The exact belief holds every world of up to 16 parts and 8 types: an inventory bit
nothing has read yet stays an unresolved fair coin instead of one copy of the world
per inventory set (README, "Decision quality"). The planner caps its support at 2^17
worlds, enough for the workshop's whole episode (the mass the cap drops is in the
diagnostics, ``belief_pruned_mass``); once an update drops more than 1e-4 it goes on
with RAGE's particles, drawn from the capped belief, until the next episode. With more
parts, or ``exact=False``, it keeps RAGE's particle belief from the start; either way
its diagnostics say so (``belief``: ``"particles"``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any, ClassVar, Literal

from agr import _native
from agr.plugins.api import BeliefSummary, Budget, Decision
from agr.plugins.pomdp import Action, Problem

from .native import NativePlanner

RootRule = Literal["ucb", "halving"]
TypeEvidence = Literal["answers", "posterior", "world"]


class BayesRagePlanner(NativePlanner):
    """RAGE over root states drawn from the exact belief (particles when too large)."""

    name: ClassVar[str] = "bayes-rage"
    shaping: ClassVar[bool] = True

    def __init__(
        self,
        *,
        exploration: float = 5.0,
        root: RootRule = "halving",
        exact: bool = True,
        guided: bool = True,
        max_backup: int = 16,
        shaping: bool = False,
        informed: TypeEvidence = "world",
        doubt: float = 0.005,
    ) -> None:
        super().__init__(exploration=exploration)
        if root not in ("ucb", "halving"):
            raise ValueError(f"root: expected 'ucb' or 'halving', got {root!r}")
        if max_backup < 0:
            raise ValueError(f"max_backup: must be >= 0, got {max_backup}")
        if informed not in ("answers", "posterior", "world"):
            raise ValueError(
                f"informed: expected 'answers', 'posterior' or 'world', got {informed!r}"
            )
        if not 0.0 <= doubt < 0.5:
            raise ValueError(f"doubt: must lie in [0, 0.5), got {doubt}")
        self.params.root_halving = root == "halving"
        self.params.guided_rollouts = guided
        self.params.max_backup = max_backup
        self.params.shaping = shaping
        self.root: RootRule = root
        self.exact = exact
        self.informed: TypeEvidence = informed
        self.doubt = doubt
        self._planner: _native.BeliefPlanner | None = None
        self._model: _native.AgrModel | None = None

    @property
    def belief_planner(self) -> _native.BeliefPlanner:
        if self._planner is None:
            raise RuntimeError("reset() first")
        return self._planner

    def planning_model(self, model: _native.AgrModel) -> _native.AgrModel:
        """The model this planner searches: the problem's, with rules
        ``type_guesses_by_world`` and ``blind_guided_rollouts`` on when
        ``informed="world"`` on a timed model (the planner's objective and rollout
        policy; the belief follows the same dynamics and observations either way)."""
        if self.informed != "world" or not model.timed:
            # Untimed (the published experiment) the published objective stays: it is
            # what `agr bench figure` scores, and a look costs a step like a delivery.
            return model
        rules = model.rules
        rules.type_guesses_by_world = True
        rules.blind_guided_rollouts = True
        return model.with_rules(rules)

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        guided = self.params.guided_rollouts
        if problem.hotel.model.accuracy <= 0.5:
            # A sensor at α = 0.5 tells nothing: no look makes an estimate reliable, so
            # guided rollouts (which look until one is) never deliver and every root
            # action was judged by rollouts that only look. RAGE's greedy rollouts here.
            self.params.guided_rollouts = False
        model = self._model = self.planning_model(problem.model)  # the search refers to it
        try:  # the planner keeps its own copy of the parameters
            self._planner = _native.BeliefPlanner(
                model,
                self.params,
                seed,
                self.exact,
                posterior_type=self.informed != "answers",
            )
        finally:
            self.params.guided_rollouts = guided
        self._planner.doubt = self.doubt
        self._planner.reset(particles)

    def _plan(self, budget: Budget) -> Decision:
        planner = self.belief_planner
        planner.set_threads(budget.threads or 0)
        with self._guard:
            self._planning = True
        try:
            raw = planner.plan(budget.simulations or 0, budget.time_limit or 0.0)
        finally:
            with self._guard:
                self._planning = False
        decision = self._decision(raw)
        return replace(decision, extra={**decision.extra, **self._belief_stats()})

    def stop(self) -> None:
        """End a plan in progress after its current simulation (the belief is untouched)."""
        with self._guard:
            planning = self._planning
        if planning and self._planner is not None:
            self._planner.stop()
        super().stop()

    def _belief_stats(self) -> dict[str, Any]:
        raw = self.belief_planner.belief()
        if "exact" not in raw:
            return {"belief": "particles"}
        exact: Mapping[str, Any] = raw["exact"]
        return {
            "belief": "exact",
            "belief_states": int(exact["states"]),
            "belief_pruned_mass": float(exact["pruned_mass"]),
            "belief_unexplained": int(exact["unexplained"]),
        }

    def _update(self, action: int, observation: int) -> None:
        self.belief_planner.update(action, observation)

    def _elapse(self, action: Action) -> bool:
        # The exact belief ages by the look's time; RAGE's particles cannot (False).
        return self.belief_planner.elapse(action.id)

    def _belief(self) -> BeliefSummary:
        return self.problem.summary_from_native(self.belief_planner.belief())

    @property
    def out_of_particles(self) -> bool:
        return self._planner is not None and self._planner.out_of_particles
