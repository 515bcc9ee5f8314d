"""Scenario files: which world, tree, planner, perception, hotel type and seed a run uses.

::

    scenario: archetypal
    world: ../workshop.yaml            # a path (relative to this file) or a built-in name
    tree: assist                       # a path, or a tree shipped in trees/
    planner: {name: rage, simulations: 65536, time_limit: 1.0}
    perception: {plugin: oracle}       # accuracy: calibrated α unless given
    hotel_type: A
    inventory: [red, purple, magenta, orange, bright_green]
    seed: 1
    faults: false                      # true: the world's fault injection is on
    limits: {sim_seconds: 1200}

Scenario files live in ``worlds/scenarios/``; ``agr validate`` checks them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from agr.plugins.api import PERCEPTION_GROUP, PLANNER_GROUP
from agr.worlds import paths
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import world_from_document
from agr.worlds.schema import build, spec
from agr.worlds.world import MAX_SEED, World
from agr.worlds.yamlio import (
    Collector,
    ConfigError,
    Document,
    Path_,
    did_you_mean,
    load_yaml,
    parse_yaml,
    read_text,
)

from .checks import check_plugin_name, check_world
from .tree.loader import load_tree, trees_root

MAX_CHARGE_S = 3600.0
"""The longest fixed planning charge of one decision (simulated seconds)."""
MAX_SIM_SECONDS = 1e6
"""The longest run (simulated seconds, about eleven days)."""


@dataclass(frozen=True)
class PlannerChoice:
    """The planner and its budget (override the tree's agr_decision parameters)."""

    name: str | None = spec("planner plugin name", default=None)
    simulations: int | None = spec(
        "simulations per decision", default=None, limit="planner.simulations"
    )
    time_limit: float | None = spec(
        "seconds per decision", default=None, limit="planner.time_limit"
    )
    threads: int | None = spec(
        "cores a decision's search may use (0: all)", default=None, limit="planner.threads"
    )
    charge: float | None = spec(
        "simulated seconds per decision instead of the measured planning time",
        default=None,
        ge=0,
        le=MAX_CHARGE_S,
    )


@dataclass(frozen=True)
class PerceptionChoice:
    """The perception plugin and the sensor accuracy the planner assumes."""

    plugin: str = spec("perception plugin (oracle, hsv, cnn, ...)", default="oracle")
    accuracy: float | None = spec(
        "α for the POMDP (and the oracle's noise); default: the plugin's calibrated α, "
        "else the world's",
        default=None,
        ge=0.5,
        le=1.0,
    )


@dataclass(frozen=True)
class Limits:
    """When a run stops without a completed hotel."""

    sim_seconds: float = spec(
        "simulated seconds before the run gives up", default=1800.0, gt=0, le=MAX_SIM_SECONDS
    )


@dataclass(frozen=True)
class ScenarioSpec:
    """One assistance run."""

    scenario: str = spec("name of the scenario")
    world: str = spec("world file (relative to this file) or built-in world name")
    hotel_type: str = spec("the type the worker builds")
    tree: str = spec("tree file (relative to this file) or a tree in trees/", default="assist")
    planner: PlannerChoice = spec("planner overrides", default_factory=PlannerChoice)
    perception: PerceptionChoice = spec("perception", default_factory=PerceptionChoice)
    inventory: list[str] | None = spec("parts on the inventory table at the start", default=None)
    seed: int = spec(
        "the run seed: every random source derives from it", default=1, ge=0, le=MAX_SEED
    )
    faults: bool = spec("inject the world's faults", default=False)
    tick_hz: float = spec("behaviour tree ticks per simulated second", default=10.0, gt=0, le=200)
    pose_hz: float = spec(
        "pose updates per simulated second (dashboard)", default=10.0, gt=0, le=200
    )
    limits: Limits = spec("stop conditions", default_factory=Limits)
    paths: list[str] = spec(
        "more folders (relative to this file) that world, tree and include files may come from",
        default_factory=list,
    )


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario: its spec, the world it runs in (inventory applied), its files."""

    spec: ScenarioSpec
    world: World
    world_path: Path
    tree_path: Path
    file: Path
    folders: tuple[Path, ...] = ()
    """Folders the scenario allows besides the defaults (its ``paths:``)."""


def scenario_from_document(doc: Document, path: Path_ = ()) -> Scenario:
    """Validate a parsed scenario file and load its world.

    Every check that does not depend on another failing one runs, so a user fixing a
    scenario sees all of its errors at once: the world's, the tree's, the plugin names
    and the hotel type and inventory against the world (when the world loaded).
    """
    s = build(ScenarioSpec, doc, path)
    file = Path(doc.file)
    folders = tuple((file.parent / p).resolve() for p in s.paths)
    for i, folder in enumerate(folders):
        if not folder.is_dir():
            raise doc.error((*path, "paths", i), f"'{s.paths[i]}' is not a folder")
    problems = Collector()
    loaded: tuple[World, Path] | None = None
    with problems.check():
        loaded = _load_world(doc, path, s, file, folders)
    tree_path: Path | None = None
    with problems.check():
        found = paths.resolve_reference(s.tree, file, [trees_root()], folders)
        if isinstance(found, paths.Refusal):
            raise doc.error((*path, "tree"), f"tree {found.message}", found.hint)
        tree_path = found
    if s.planner.name is not None:
        with problems.check():
            check_plugin_name(doc, (*path, "planner", "name"), PLANNER_GROUP, s.planner.name)
    with problems.check():
        where = (*path, "perception", "plugin") if "perception" in _mapping(doc, path) else path
        check_plugin_name(doc, where, PERCEPTION_GROUP, s.perception.plugin)
    if tree_path is not None:
        with problems.check():
            load_tree(tree_path, folders=folders)  # every check a run's tree load makes
    if loaded is not None:
        hotel, world_name = loaded[0].hotel, loaded[1].name
        if s.hotel_type not in hotel.types:
            with problems.check():
                raise doc.error(
                    (*path, "hotel_type"),
                    f"unknown hotel type '{s.hotel_type}'",
                    did_you_mean(s.hotel_type, hotel.types)
                    or f"types of {world_name}: {', '.join(hotel.types)}",
                )
        for i, part in enumerate(s.inventory or ()):
            if part not in hotel.part_names:
                with problems.check():
                    raise doc.error(
                        (*path, "inventory", i),
                        f"unknown part '{part}'",
                        did_you_mean(part, hotel.part_names)
                        or f"parts: {', '.join(hotel.part_names)}",
                    )
    problems.raise_any()
    assert loaded is not None and tree_path is not None  # else raise_any raised
    world, world_path = loaded
    if s.inventory is not None:
        world = dataclasses.replace(
            world, inventory=dataclasses.replace(world.inventory, parts=list(s.inventory))
        )
    return Scenario(s, world, world_path, tree_path, file, folders)


def _load_world(
    doc: Document, path: Path_, s: ScenarioSpec, file: Path, folders: tuple[Path, ...]
) -> tuple[World, Path]:
    """The scenario's world, read and checked, and where it was found."""
    found = paths.resolve_reference(s.world, file, [paths.worlds_root()], folders)
    if isinstance(found, paths.Refusal):
        raise doc.error((*path, "world"), f"world {found.message}", found.hint)
    try:
        text = read_text(found)
    except ConfigError as exc:  # too big, binary, unreadable: say so at the reference
        raise doc.error((*path, "world"), f"world '{s.world}': {exc.message}", exc.hint) from None
    world_doc = parse_yaml(text, str(found))
    world = world_from_document(world_doc)
    check_world(world, world_doc)
    return world, found


def _mapping(doc: Document, path: Path_) -> dict[str, object]:
    value = doc.sub(path).data if path else doc.data
    return value if isinstance(value, dict) else {}


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario file."""
    return scenario_from_document(load_yaml(path))


def builtin_scenario(name: str) -> Path:
    """Path of a scenario shipped in ``worlds/scenarios/``."""
    return builtin_world("workshop").parent / "scenarios" / f"{name}.yaml"
