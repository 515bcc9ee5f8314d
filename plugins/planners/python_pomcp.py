"""``python-pomcp``: POMCP written plainly in Python, the worked example for plugin authors.

It searches the same generative model as the native planners (``problem.model.step``
through the bindings) and follows the same rules (spec §7): UCB1 with untried actions
first, an observation child created on the second visit of its action, particles kept
at depth 1 for the next belief, reinvigoration by local moves, and a random fallback
when the belief runs out. Like the native search it only takes the model's legal
actions (``problem.legal_mask``: under the workshop's finite storage a delivery needs
its box), in the tree, in rollouts and in the final choice; and it ends a plan early
when the caller asks it to stop. It is ~100× slower than ``pomcp``: read it, don't race
it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import ClassVar

from agr import _native
from agr.plugins.api import ActionValue, BeliefSummary, Budget, Decision, PlannerBase
from agr.plugins.pomdp import Problem

EXPLORATION = 30.0
MAX_DEPTH = 458


@dataclass
class ActionNode:
    """Statistics of taking one action from a history, and its observation children."""

    visits: int = 0
    value: float = 0.0
    children: dict[int, HistoryNode] = field(default_factory=dict)


@dataclass
class HistoryNode:
    """A history in the search tree: its visit count, actions and (at depth 1) particles."""

    num_actions: int
    legal: int = -1
    """The actions allowed here, as a bit mask (from the state that reached the node)."""
    visits: int = 0
    actions: list[ActionNode] = field(default_factory=list)
    particles: list[_native.AgrState] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.actions = [ActionNode() for _ in range(self.num_actions)]


class PythonPomcpPlanner(PlannerBase):
    """POMCP in pure Python over the native AGR-POMDP model."""

    name: ClassVar[str] = "python-pomcp"

    def __init__(self) -> None:
        super().__init__()
        self._rng = _native.Rng(0)
        self._particles: list[_native.AgrState] = []
        self._root: HistoryNode | None = None
        self._last_simulations = 1
        self._last_state = _native.AgrState()

    # --- lifecycle -------------------------------------------------------------
    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self._rng = _native.Rng(seed)
        self._particles = [problem.model.sample_initial(self._rng) for _ in range(particles)]
        self._root = HistoryNode(problem.num_actions)
        self._last_simulations = particles
        self._last_state = self._particles[0]

    def _plan(self, budget: Budget) -> Decision:
        problem = self.problem
        start = time.perf_counter()
        if not self._particles:
            action = self._rng.below(problem.num_actions)
            while problem.legal_mask(self._last_state) >> action & 1 == 0:
                action = self._rng.below(problem.num_actions)
            return Decision(
                action=action,
                name=problem.action_name(action),
                simulations=0,
                seconds=time.perf_counter() - start,
                particles=0,
                fallback="out of particles: acting uniformly at random",
            )
        self._last_state = self._particles[0]
        legal = problem.legal_mask(self._last_state)  # every particle agrees on the storage
        root = self._root = HistoryNode(problem.num_actions, legal)
        done = 0
        while budget.simulations is None or done < budget.simulations:
            if self.stop_requested and done:
                break
            if (
                budget.time_limit is not None
                and done
                and time.perf_counter() - start > budget.time_limit
            ):
                break
            state = self._particles[self._rng.below(len(self._particles))].copy()
            self._simulate(state, root, 0)
            done += 1
        self._last_simulations = done
        action = self._greedy(root)
        return Decision(
            action=action,
            name=problem.action_name(action),
            simulations=done,
            seconds=time.perf_counter() - start,
            particles=len(self._particles),
            actions=tuple(
                ActionValue(a, problem.action_name(a), q.visits, q.value)
                for a, q in enumerate(root.actions)
                if legal >> a & 1
            ),
        )

    def _update(self, action: int, observation: int) -> None:
        model = self.problem.model
        child = None
        if self._root is not None:
            child = self._root.actions[action].children.get(observation)
        following = list(child.particles) if child is not None else []
        if self._particles:
            for _ in range(max(1, self._last_simulations // 16)):
                for _attempt in range(1000):
                    state = self._particles[self._rng.below(len(self._particles))].copy()
                    model.step(state, action, self._rng)
                    if model.local_move(state, action, observation, self._rng):
                        following.append(state)
                        break
        # One state follows the real actions, so that without particles the random
        # fallback still knows the legal actions (a delivered box stays gone).
        anchor = (self._particles[0] if self._particles else self._last_state).copy()
        model.step(anchor, action, self._rng)
        self._particles = following
        self._last_state = following[0] if following else anchor
        self._root = HistoryNode(self.problem.num_actions)

    def _belief(self) -> BeliefSummary:
        return self.problem.summarise(self._particles)  # native; the prior when empty

    # --- search ----------------------------------------------------------------
    def _simulate(self, state: _native.AgrState, node: HistoryNode, depth: int) -> float:
        if depth >= MAX_DEPTH:
            return 0.0
        if depth == 1:
            node.particles.append(state.copy())
        action = self._ucb(node)
        model = self.problem.model
        observation, reward, terminal = model.step(state, action, self._rng)
        q = node.actions[action]
        child = q.children.get(observation)
        if child is None and not terminal and q.visits >= 1:  # expand on the second visit
            legal = self.problem.legal_mask(state)
            child = q.children[observation] = HistoryNode(self.problem.num_actions, legal)
        delayed = 0.0
        if not terminal:
            if child is not None:
                delayed = self._simulate(state, child, depth + 1)
            else:
                delayed = self._rollout(state, depth + 1)
        total = reward + model.discount(action) * delayed
        q.visits += 1
        q.value += (total - q.value) / q.visits
        node.visits += 1
        return total

    def _rollout(self, state: _native.AgrState, depth: int) -> float:
        model = self.problem.model
        total, discount = 0.0, 1.0
        while depth < MAX_DEPTH:
            legal = self.problem.legal_mask(state)
            action = self._rng.below(model.num_actions)
            while legal >> action & 1 == 0:  # uniformly among the legal actions
                action = self._rng.below(model.num_actions)
            _, reward, terminal = model.step(state, action, self._rng)
            total += discount * reward
            discount *= model.discount(action)
            depth += 1
            if terminal:
                break
        return total

    def _ucb(self, node: HistoryNode) -> int:
        log_n = math.log(node.visits) if node.visits else 0.0

        def score(q: ActionNode) -> float:
            if q.visits == 0:
                return math.inf
            return q.value + EXPLORATION * math.sqrt(log_n / q.visits)

        return self._argmax(node, [score(q) for q in node.actions])

    def _greedy(self, node: HistoryNode) -> int:
        return self._argmax(node, [q.value for q in node.actions])

    def _argmax(self, node: HistoryNode, scores: list[float]) -> int:
        """The legal action of ``node`` with the best score; ties break at random."""
        legal = [a for a in range(len(scores)) if node.legal >> a & 1]
        best = max(scores[a] for a in legal)
        ties = [a for a in legal if scores[a] == best]
        return ties[self._rng.below(len(ties))]
