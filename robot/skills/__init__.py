"""The robot's skills: navigate, pick a box, place it, look at a point, and bring a part.

Every skill is non-blocking: ``start()`` once, then ``step(now)`` after every physics
step with the simulation time, until it reports an :class:`~agr.robot.outcome.Outcome`.
"""

from .base import Skill, run_skill
from .bring import Bring
from .look import LookAt
from .navigate import NavigateTo
from .pick import PickBox
from .place import PlaceBox

__all__ = ["Bring", "LookAt", "NavigateTo", "PickBox", "PlaceBox", "Skill", "run_skill"]
