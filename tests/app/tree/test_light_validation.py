"""Loading and validating the shipped tree never imports the physics.

pybullet prints a banner ("pybullet build time: …") on stderr when it is imported, so a
tree node module that imports a skill puts that line ahead of every error that
``agr validate`` prints (``agr bench hostile`` caught it: the one clear line must be
the first line). The node declarations name the robot's types from pybullet-free
modules (e.g. ``agr.robot.destination``).
"""

from __future__ import annotations

import subprocess
import sys

from agr.app.tree.loader import trees_root


def test_loading_every_node_of_the_shipped_tree_leaves_pybullet_unimported() -> None:
    code = (
        "import sys\n"
        "from agr.app.tree.loader import load_tree\n"
        f"tree = load_tree({str(trees_root() / 'assist.yaml')!r})\n"
        "assert len(tree.nodes()) > 30\n"
        "print('pybullet' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False", done.stderr
    assert "pybullet build time" not in done.stderr
