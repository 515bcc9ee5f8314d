"""Where ``place_box`` puts the held box: its drop spot, or back in storage.

Apart from the skill (which needs pybullet) so the tree's node declarations can name
the type without loading the physics: ``agr validate`` never imports pybullet.
"""

from __future__ import annotations

from typing import Literal

Destination = Literal["inventory", "storage"]
"""``inventory``: the part's drop spot on the inventory table (a delivery); ``storage``:
the box's own place in storage (a box that could not be delivered goes back)."""
