"""The dashboard in a real browser (Debian Chromium driven by Python playwright).

Against the scripted producer (paced by ``RunControl.wait_turn`` like the runner): the
page loads with the robot and the parts in the scene, the tree panel shows the running
node, Pause stops the simulation clock and Resume restarts it, a reopened tab shows the
run so far, and a screenshot is saved to ``tests/e2e/artifacts/dashboard.png``.
"""

from __future__ import annotations

import re
import socket
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from agr.app.control import RunControl
from agr.app.dashboard.server import Dashboard
from agr.app.dashboard.synthetic import SyntheticRun
from agr.app.events import EventBus
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world

pytestmark = pytest.mark.browser

CHROMIUM = Path("/usr/bin/chromium")
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
SCREENSHOT = ARTIFACTS / "dashboard.png"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

if not CHROMIUM.exists():
    pytest.skip(
        "Debian Chromium is not installed at /usr/bin/chromium "
        "(apt-get install -y chromium); the browser test needs it",
        allow_module_level=True,
    )
sync_api = pytest.importorskip("playwright.sync_api", reason="python playwright is not installed")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _until(check: Callable[[], bool], timeout: float = 20.0, what: str = "condition") -> None:
    deadline = time.monotonic() + timeout
    while not check():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


class Live:
    """A dashboard following a synthetic run on a background thread."""

    def __init__(self, out_dir: Path) -> None:
        world = load_world(builtin_world("workshop"))
        self.bus = EventBus()
        self.control = RunControl(2.0)  # twice real time: the run lasts ~45 s
        # light: coarse robot meshes and no shadows; software WebGL on two shared cores
        # renders the full visual meshes at a few frames per second.
        self.dashboard = Dashboard(
            world, port=_free_port(), control=self.control, base_dir=out_dir, light=True
        )
        self.dashboard.attach(self.bus)
        self.producer = SyntheticRun(world, self.bus, self.control, seed=3, out_dir=out_dir)
        self.thread = threading.Thread(target=self.producer.run, daemon=True)
        self.thread.start()

    def close(self) -> None:
        self.control.stop()
        self.thread.join(5)
        self.dashboard.close()


@pytest.fixture
def live(tmp_path: Path) -> Iterator[Live]:
    run = Live(tmp_path)
    try:
        yield run
    finally:
        run.close()


@pytest.fixture
def browser(tmp_path: Path) -> Iterator[Any]:
    profile = tempfile.mkdtemp(prefix="chromium-", dir=tmp_path)
    with sync_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            profile,
            executable_path=str(CHROMIUM),
            headless=True,
            args=CHROMIUM_ARGS,
            viewport={"width": 1280, "height": 800},
        )
        try:
            yield context
        finally:
            context.close()


def _sim_time(page: Any) -> float:
    return float(page.locator(".agr-sim-time").first.inner_text())


def _click_button(page: Any, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).first.click()


def test_dashboard_in_a_real_browser(live: Live, browser: Any) -> None:
    dash = live.dashboard
    page = browser.new_page()
    page.goto(dash.url)

    # The scene: the robot (with its arm's links) and every part, server-side.
    page.wait_for_selector("canvas", timeout=30_000)
    nodes = dash.server.scene._handle_from_node_name
    assert "/robot" in nodes and any(n.startswith("/robot/") for n in nodes)
    assert all(f"/parts/{p}" in nodes for p in dash.world.hotel.part_names)
    _until(lambda: len(dash.server.get_clients()) == 1, what="the page to connect")

    # The tree panel shows the running node.
    page.wait_for_selector('svg.agr-tree g[data-status="RUNNING"]', timeout=30_000)
    running = page.locator('svg.agr-tree g[data-status="RUNNING"][data-active="1"]')
    assert running.count() >= 1
    names = {n.name for n in dash.state.nodes if n.id in dash.state.active_branch()}
    assert any(name in (running.first.text_content() or "") for name in names)

    # Pause stops the simulation clock (the producer's and the page's); Resume restarts it.
    _until(lambda: _sim_time(page) > 0.5, what="the clock to run")
    _click_button(page, "Pause")
    _until(lambda: live.control.paused, what="pause")
    time.sleep(0.3)
    t_paused, page_paused = live.producer.t, _sim_time(page)
    time.sleep(1.0)
    assert live.producer.t == t_paused
    assert _sim_time(page) == page_paused
    assert "paused" in page.locator(".agr-clock").inner_text()
    _click_button(page, "Resume")
    _until(lambda: live.producer.t > t_paused + 0.5, what="the clock to run again")
    _until(lambda: _sim_time(page) > page_paused, what="the page's clock to move")

    # A second tab, then closing and reopening one: it shows the run so far.
    other = browser.new_page()
    other.goto(dash.url)
    other.wait_for_selector("svg.agr-tree g[data-node]", timeout=30_000)
    page.close()
    page = browser.new_page()
    page.goto(dash.url)
    page.wait_for_selector("svg.agr-tree g[data-node]", timeout=30_000)
    page.get_by_role("tab", name="Timeline").click()
    page.wait_for_selector("svg.agr-timeline rect[data-kind]", timeout=10_000)
    bars = page.locator("svg.agr-timeline rect[data-kind]").count()
    assert bars >= len([s for s in dash.state.timeline.segments if s.start <= 20.0])
    page.get_by_role("tab", name="Belief").click()
    assert re.search(r"P\(A\) \d\.\d\d", page.locator("body").inner_text())

    # A screenshot for people to look at (the notification about software WebGL hidden).
    for close in page.locator(".mantine-Notification-closeButton").all():
        close.click()
    time.sleep(1.0)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / ".gitignore").write_text("*\n")
    page.screenshot(path=str(SCREENSHOT))
    assert SCREENSHOT.stat().st_size > 10_000
    other.close()
