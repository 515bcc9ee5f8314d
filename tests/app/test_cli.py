"""The command line starts fast: building the parser loads no simulator or learner."""

from __future__ import annotations

import subprocess
import sys


def test_cli_start_up_imports_nothing_heavy() -> None:
    probe = (
        "import sys; from agr.app.cli import build_parser; build_parser(); "
        "print(','.join(m for m in ('pybullet', 'torch', 'viser', 'cv2', 'ompl') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
