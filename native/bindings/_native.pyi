"""Type stubs of agr._native (the pybind11 module built from native/)."""

from typing import Any

MAX_PARTS: int
MAX_TYPES: int
PERCEIVE: int
INSPECT_TYPE: int
INSPECT_INVENTORY: int
FIRST_BRING: int
BRING_FAILED: int
BRING_DELIVERED: int
BRING_LOST: int

def limits() -> dict[str, tuple[float, float, bool, bool, bool]]: ...

class Rng:
    def __init__(self, seed: int) -> None: ...
    def uniform(self) -> float: ...
    def below(self, n: int) -> int: ...
    def fork(self) -> int: ...

class Rewards:
    perceive: float
    inspect_type: float
    inspect_type_ambiguous: float
    inspect_inventory: float
    bring_failed: float
    bring_uninformed: float
    bring_needed: float
    bring_anticipated: float
    bring_unused: float
    assemble_ok: float
    assemble_failed: float
    complete: float
    def __init__(self) -> None: ...

class Shaping:
    weight: float
    goal: float
    not_goal: float
    uncertain: float
    done_bonus: float
    needed_bonus: float
    def __init__(self) -> None: ...

class Timing:
    pace: float
    perceive: float
    inspect_type: float
    inspect_inventory: float
    bring: float
    def __init__(self) -> None: ...

class Profile:
    ecmr2025: Profile
    assist: Profile
    name: str

RULES: dict[str, str]

class Rules:
    """The model's named rule switches; a profile is a preset of them."""

    certain_unreliable: bool
    clamp_assembled: bool
    delivery_zeroes_empty: bool
    completion_paid_twice: bool
    published_delta: bool
    reward_aware_rollouts: bool
    own_effect_rollouts: bool
    dead_end_rollouts: bool
    stalled_rollouts: bool
    recent_assembled_evidence: bool
    evidence_moves: bool
    explain_last_observation: bool
    timed_steps: bool
    finite_storage: bool
    consistent_types: bool
    type_guesses_by_world: bool
    blind_guided_rollouts: bool
    def __init__(self) -> None: ...
    @staticmethod
    def preset(profile: Profile) -> Rules: ...
    def copy(self) -> Rules: ...
    def as_dict(self) -> dict[str, bool]: ...

class HotelDescription:
    profile: Profile
    rules: Rules
    part_names: list[str]
    type_names: list[str]
    types: list[list[int]]
    accuracy: float
    expertise: float
    pause: float
    bring_success: float
    bring_lost: float
    discount: float
    horizon: int
    entropy_threshold: float
    assembled_floor: float
    rewards: Rewards
    shaping: Shaping
    timing: Timing
    storage_parts: list[int]
    def __init__(self) -> None: ...

class AgrState:
    assembled: int
    available: int
    needed: int
    stocked: int
    type: int
    complete: bool
    type_assumed: bool
    activity: str
    result: str
    object: int
    def __init__(self) -> None: ...
    def copy(self) -> AgrState: ...

class AgrModel:
    num_parts: int
    @property
    def timed(self) -> bool: ...
    num_types: int
    num_actions: int
    specific_mask: int
    def discount(self, action: int) -> float: ...
    def __init__(self, description: HotelDescription) -> None: ...
    def type_mask(self, type: int) -> int: ...
    def sample_initial(self, rng: Rng) -> AgrState: ...
    def step(self, state: AgrState, action: int, rng: Rng) -> tuple[int, float, bool]: ...
    def observe(self, state: AgrState, action: int, observation: int) -> None: ...
    def local_move(
        self, state: AgrState, last_action: int, last_observation: int, rng: Rng
    ) -> bool: ...
    def may_explain(self, state: AgrState, last_action: int, last_observation: int) -> bool: ...
    def legal_actions(self, state: AgrState) -> int: ...
    def encode(self, mask: int) -> int: ...
    def decode(self, observation: int) -> int: ...
    def bring_reward(self, state: AgrState, part: int) -> float: ...
    def set_type_posterior(self, state: AgrState, p_type: list[float]) -> None: ...
    def potential(self, state: AgrState) -> float: ...
    def shaping_delta(self, before: AgrState, after: AgrState, action: int) -> float: ...
    def with_rules(self, rules: Rules) -> AgrModel: ...
    def guided_action(self, state: AgrState, rng: Rng) -> int: ...
    def omniscient_action(self, world: AgrState) -> int: ...
    def dead_end(self, state: AgrState) -> bool: ...
    def dead_end_return(self, state: AgrState, steps: int, shaped: bool, rng: Rng) -> float: ...
    def stalled(self, state: AgrState) -> bool: ...
    def stalled_return(self, state: AgrState, steps: int, shaped: bool, rng: Rng) -> float: ...
    def rollout_trials(self, state: AgrState, rng: Rng) -> list[tuple[int, float]]: ...
    def rollout_action(self, state: AgrState, rng: Rng) -> int: ...
    def delivery_bound(self, state: AgrState) -> float: ...
    def worker_choice(self, state: AgrState, rng: Rng) -> tuple[str, int]: ...
    def rollout_score(
        self, before: AgrState, after: AgrState, action: int, reward: float
    ) -> float: ...
    @property
    def rules(self) -> Rules: ...
    def entropy_reliable(self, p: float) -> bool: ...
    def estimates(self, state: AgrState) -> dict[str, Any]: ...
    def consistent_types(self, assembled: int) -> int: ...
    def type_informative(self, assembled: int) -> bool: ...
    def observation_likelihood(self, state: AgrState, action: int, observation: int) -> float: ...

class SearchParams:
    exploration: float
    max_depth: int
    expand_count: int
    shaping: bool
    pgs_rollouts: bool
    ire: bool
    transforms: int
    transform_attempts: int
    threads: int
    reuse: bool
    root_halving: bool
    guided_rollouts: bool
    min_particles: int
    max_backup: int
    def __init__(self) -> None: ...

def resolve_threads(requested: int) -> int: ...

class AgrPlanner:
    out_of_particles: bool
    particle_count: int
    root_visits: int
    threads: int
    def set_particles(self, state: AgrState, count: int) -> None: ...
    def particles(self) -> list[AgrState]: ...
    def set_active_parts(self, parts: int) -> None: ...
    def __init__(self, model: AgrModel, params: SearchParams, seed: int) -> None: ...
    def reset(self, particles: int) -> None: ...
    def plan(self, simulations: int = 0, time_limit: float = 0.0) -> dict[str, Any]: ...
    def update(self, action: int, observation: int) -> bool: ...
    def stop(self) -> None: ...
    def set_threads(self, threads: int) -> None: ...

class RockState:
    x: int
    y: int
    valuable: int
    collected: int
    def __init__(self) -> None: ...
    def copy(self) -> RockState: ...

class RockSample:
    num_actions: int
    num_rocks: int
    def discount(self, action: int) -> float: ...
    def sample_initial(self, rng: Rng) -> RockState: ...
    def step(self, state: RockState, action: int, rng: Rng) -> tuple[int, float, bool]: ...
    def __init__(
        self,
        size: int = 7,
        rocks: int = 8,
        half_efficiency_distance: float = 20.0,
        layout_seed: int = 0,
    ) -> None: ...

class RockSamplePlanner:
    out_of_particles: bool
    particle_count: int
    root_visits: int
    threads: int
    def set_particles(self, state: RockState, count: int) -> None: ...
    def particles(self) -> list[RockState]: ...
    def __init__(self, model: RockSample, params: SearchParams, seed: int) -> None: ...
    def reset(self, particles: int) -> None: ...
    def plan(self, simulations: int = 0, time_limit: float = 0.0) -> dict[str, Any]: ...
    def update(self, action: int, observation: int) -> bool: ...
    def stop(self) -> None: ...
    def set_threads(self, threads: int) -> None: ...

# (type, assembled, available, needed, activity, object, result, complete, known, flip):
# the available bits outside known are fair coins, and exactly one bit of a non-empty
# flip set differs from available (the lazy exact belief).
World = tuple[int, int, int, int, str, int, str, bool, int, int]
# A world given to ExactBelief.transition: without known, every bit is known.
WorldIn = (
    World
    | tuple[int, int, int, int, str, int, str, bool, int]
    | tuple[int, int, int, int, str, int, str, bool]
)

class ExactBelief:
    p_type: list[float]
    p_assembled: list[float]
    p_empty: list[float]
    p_needed: list[float]
    p_complete: float
    stats: dict[str, Any]
    def __init__(
        self,
        model: AgrModel,
        max_states: int = ...,
        floor: float = ...,
        lazy_inventory: bool = True,
    ) -> None: ...
    @staticmethod
    def supported(model: AgrModel) -> bool: ...
    def reset(self) -> None: ...
    def update(self, action: int, observation: int) -> bool: ...
    def elapse(self, action: int) -> bool: ...
    def __len__(self) -> int: ...
    lazy_inventory: bool
    def support(self) -> list[tuple[World, float]]: ...
    def sample(self, count: int, rng: Rng) -> list[AgrState]: ...
    def transition(
        self, world: WorldIn, action: int, observation: int = 0, weigh: bool = False
    ) -> list[tuple[World, float]]: ...

class BeliefPlanner:
    exact: bool
    fell_back: bool
    out_of_particles: bool
    doubt: float
    def __init__(
        self,
        model: AgrModel,
        params: SearchParams,
        seed: int,
        exact: bool = True,
        posterior_type: bool = False,
        max_states: int = 131072,
    ) -> None: ...
    def reset(self, particles: int) -> None: ...
    def plan(self, simulations: int = 0, time_limit: float = 0.0) -> dict[str, Any]: ...
    def update(self, action: int, observation: int) -> bool: ...
    def elapse(self, action: int) -> bool: ...
    def belief(self) -> dict[str, Any]: ...
    def stop(self) -> None: ...
    def set_threads(self, threads: int) -> None: ...
    def support(self) -> list[tuple[World, float]]: ...
    def root_rules(self) -> dict[str, Any]: ...

def run_quality_episodes(
    model: AgrModel,
    params: SearchParams,
    exact: bool,
    simulations: int,
    seeds: list[int],
    max_steps: int,
    type: int = -1,
    available: int = -1,
    omniscient: bool = False,
    posterior_type: bool = False,
    environment: AgrModel | None = None,
    doubt: float = 0.0,
) -> list[dict[str, Any]]: ...
def agr_belief(planner: AgrPlanner) -> dict[str, Any]: ...
def summarise_particles(model: AgrModel, particles: list[AgrState]) -> dict[str, Any]: ...
def filter_particles(
    model: AgrModel,
    particles: list[AgrState],
    action: int,
    observation: int,
    wanted: int,
    attempts: int,
    rng: Rng,
) -> list[AgrState]: ...
def run_agr_episodes(
    model: AgrModel,
    params: SearchParams,
    simulations: int,
    time_limit: float,
    seeds: list[int],
    max_steps: int,
) -> list[dict[str, Any]]: ...
def run_rocksample_episodes(
    model: RockSample,
    params: SearchParams,
    simulations: int,
    time_limit: float,
    seeds: list[int],
    max_steps: int,
) -> list[dict[str, Any]]: ...
def evaluate_fixed_policy(
    model: AgrModel,
    policy: str,
    episodes: int,
    seed: int,
    max_steps: int = 100,
    shaped: bool = False,
) -> dict[str, Any]: ...
