"""The dashboard in a real browser (Debian Chromium driven by Python playwright), following
the real runner on the short ``worlds/scenarios/quick.yaml`` live.

A page opened before the dashboard has caught up with the run says "starting…" until
it has. The page follows the run past two navigations and a delivery (tree status, belief plot,
path drawn); Pause, Resume and Next decision act on the simulation; a restart mid-run
writes a second run folder and both logs stay intact; the first folder replayed moves
the scene and the inspector to the moment a click on the timeline, the slider or a
click on a belief plot chose; nothing the server prints is a traceback. A screenshot is saved to
``tests/e2e/artifacts/dashboard.png``.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from agr.app import events as ev
from agr.app.bench.dashboard import CHROMIUM, CHROMIUM_ARGS
from agr.app.commands.dashboard import resolve_world
from agr.app.control import RunControl
from agr.app.dashboard.live import LiveRuns
from agr.app.dashboard.replay import load_replay
from agr.app.dashboard.server import Dashboard

pytestmark = [pytest.mark.browser, pytest.mark.slow]

LIVE_SPEED = 4.0
"""Simulated seconds per wall second of the live run the browser follows."""
QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
SCREENSHOT = ARTIFACTS / "dashboard.png"

if not CHROMIUM.exists():
    pytest.skip(
        "Debian Chromium is not installed at /usr/bin/chromium "
        "(apt-get install -y chromium); the browser test needs it",
        allow_module_level=True,
    )
sync_api = pytest.importorskip("playwright.sync_api", reason="python playwright is not installed")


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _until(
    check: Callable[[], bool],
    timeout: float = 60.0,
    what: str = "condition",
    why: Callable[[], str] | None = None,
) -> None:
    deadline = time.monotonic() + timeout
    while not check():
        if time.monotonic() > deadline:
            state = f" ({why()})" if why is not None else ""
            raise AssertionError(f"timed out waiting for {what}{state}")
        time.sleep(0.05)


@pytest.fixture
def browser(tmp_path: Path) -> Iterator[Any]:
    profile = tempfile.mkdtemp(prefix="chromium-", dir=tmp_path)
    with sync_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            profile,
            executable_path=str(CHROMIUM),
            headless=True,
            args=list(CHROMIUM_ARGS),
            viewport={"width": 1280, "height": 800},
        )
        try:
            yield context
        finally:
            context.close()


def _settled(dash: Dashboard) -> bool:
    """The page shows one moment: the cursor, the slider and the state agree, for a while."""
    from agr.app.dashboard.panels import cursor_text

    first = dash.state.t
    time.sleep(0.5)
    with dash._lock:
        t = dash.state.t
        return (
            t == first
            and dash._cursor.value == cursor_text(t)
            and abs(float(dash.slider.value) - t) < 0.11
        )


def _sim_time(page: Any) -> float:
    return float(page.locator(".agr-sim-time").first.inner_text())


def _diagnosis(runs: LiveRuns, bus: ev.EventBus) -> str:
    """What the runner was doing, for a timeout's message."""
    last = [type(e).__name__ for e in list(bus.history)[-5:]]
    return (
        f"runner alive {runs.alive}, runs finished {runs.finished}, failures {runs.failures}, "
        f"last events {last}"
    )


def _restart(page: Any, registered: Callable[[], bool]) -> None:
    """Open the "Next run" folder if it is closed and press its restart button.

    The folder toggles on a click, so it is clicked only while the button is hidden. A
    press that the loaded machine's websocket did not deliver within 20 s is repeated
    once (the server counts the restarts it received).
    """
    button = page.get_by_role("button", name="Restart with these settings", exact=True).first
    for _ in range(2):
        if not button.is_visible():
            page.get_by_text("Next run", exact=True).first.click()
        button.wait_for(state="visible", timeout=30_000)
        button.click()
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            if registered():
                return
            time.sleep(0.05)
    raise AssertionError("timed out waiting for the restart to reach the server (pressed twice)")


def _click_button(page: Any, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).first.click()


def _count(bus: ev.EventBus, kind: type[ev.Event], since: int = 0) -> int:
    return sum(1 for e in list(bus.history)[since:] if isinstance(e, kind))


def _navigations(bus: ev.EventBus) -> int:
    return sum(
        1
        for e in list(bus.history)
        if isinstance(e, ev.SkillFinished) and e.skill == "navigate" and e.outcome == "succeeded"
    )


def _deliveries(bus: ev.EventBus) -> int:
    return sum(
        1
        for e in list(bus.history)
        if isinstance(e, ev.TaskFinished) and e.task == "bring" and e.outcome == "succeeded"
    )


def test_a_real_run_live_in_a_browser_then_replayed(
    browser: Any, tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    # At a finite speed the short run is still going when the page pauses it, however
    # fast the machine (as fast as possible, it sometimes finished first).
    bus, control = ev.EventBus(), RunControl(LIVE_SPEED)
    runs = LiveRuns(QUICK, "quick", bus, control, out=tmp_path / "run")
    runs.start()
    try:
        _until(lambda: _count(bus, ev.RunStarted) > 0, what="the run to start")
        world = resolve_world(next(e for e in bus.history if isinstance(e, ev.RunStarted)).world)
        with Dashboard(world, port=_free_port(), control=control, light=True) as dash:
            # Opened before the page has caught up with the run, it says so.
            page = browser.new_page()
            page.goto(dash.url)
            page.wait_for_selector(".agr-starting", timeout=60_000)
            assert "starting…" in page.locator(".agr-starting").inner_text()
            dash.attach(bus)
            page.wait_for_selector(".agr-starting", state="detached", timeout=60_000)
            page.wait_for_selector("canvas", timeout=60_000)
            _until(lambda: len(dash.server.get_clients()) == 1, what="the page to connect")

            # The page follows the run: tree status, belief plot, a path, deliveries.
            page.wait_for_selector('svg.agr-tree g[data-status="RUNNING"]', timeout=60_000)
            drawn: list[bool] = []

            def followed() -> bool:
                if "/plan/path" in dash.server.scene._handle_from_node_name:
                    drawn.append(True)  # a base path is in the scene right now
                return _navigations(bus) >= 2 and _deliveries(bus) >= 1 and bool(drawn)

            _until(followed, 180, "two navigations, a drawn path and a delivery")
            page.get_by_role("tab", name="Log").click()
            page.wait_for_selector("text=/bring:\\w+ succeeded in/", timeout=30_000)
            page.get_by_role("tab", name="Belief").click()
            plot = page.locator('svg.agr-plot[data-plot="p_type"]').first
            _until(lambda: plot.locator("polyline").count() > 0, 30, "the belief plot")
            assert "P(A)" in page.locator("body").inner_text()

            # Pause stops the simulation clock and the page's; Next decision runs to the
            # next decision and pauses there; Resume goes on.
            _click_button(page, "Pause")
            _until(lambda: control.paused, what="pause")

            # The page shows the paused clock once its last update has arrived (on a
            # busy machine that took longer than half a second), and then it stays.
            def shown() -> bool:  # the clock as the page prints it, to 0.1 s
                return _sim_time(page) == round(dash._live.t, 1)

            _until(shown, 10, "the page to show the pause")
            t_paused, page_paused = dash._live.t, _sim_time(page)
            time.sleep(1.0)
            assert dash._live.t == t_paused and _sim_time(page) == page_paused
            assert "paused" in page.locator(".agr-status").inner_text()
            decided = _count(bus, ev.DecisionMade)
            _click_button(page, "Next decision")
            _until(lambda: _count(bus, ev.DecisionMade) > decided, what="the next decision")
            _until(lambda: control.paused, what="the pause at the decision")
            assert _count(bus, ev.DecisionMade) == decided + 1
            _click_button(page, "Resume")
            _until(lambda: dash._live.t > t_paused + 1.0, what="the clock to run again")
            # Paused again at once: the page's slower steps below (on a busy CI machine
            # the screenshot alone took long enough for the short run to end) must not
            # race the run's end before the restart.
            _click_button(page, "Pause")
            _until(lambda: control.paused, what="pause before the restart")
            page.get_by_role("tab", name="Inspector").click()
            assert page.locator(".agr-inspector").count() == 1

            # A screenshot for people to look at.
            for close in page.locator(".mantine-Notification-closeButton").all():
                close.click()
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            (ARTIFACTS / ".gitignore").write_text("*\n")
            page.screenshot(path=str(SCREENSHOT))
            assert SCREENSHOT.stat().st_size > 10_000

            # Restart mid-run (paused, so the short run cannot end first): a second
            # folder; the first run's log is intact and says it was stopped.
            assert _count(bus, ev.RunFinished) == 0, "the run ended before the restart"
            assert dash.controls is not None
            _restart(page, lambda: dash.controls is not None and dash.controls.restarts > 0)
            _until(
                lambda: len(runs.folders) == 2,
                120,
                "the second run",
                lambda: _diagnosis(runs, bus),
            )
            _until(lambda: _count(bus, ev.DecisionMade, 0) > 0 and dash._live.decisions, 60)
            page.close()
    finally:
        runs.stop()
    first = runs.folders[0]
    for folder in runs.folders:
        log = ev.read_log(folder / "events.jsonl")
        assert log.problems == [] and isinstance(log.events[-1], ev.RunFinished), folder

    # The first folder replayed: a click on the timeline, the slider and a click on a
    # belief plot each move the scene and the inspector to that moment.
    replay = load_replay(first)
    with Dashboard(world, port=_free_port(), replay=replay, light=True) as dash:
        page = browser.new_page()
        page.goto(dash.url)
        page.wait_for_selector("canvas", timeout=60_000)
        page.get_by_role("tab", name="Timeline").click()
        end = dash.state.t
        clicked = _click_at(page, dash, "svg.agr-timeline", 0.5, lambda t: t < end - 1.0)
        assert 0.0 < clicked < end
        _shows_the_moment(dash, replay, clicked)
        slider = page.get_by_role("slider").first
        slider.focus()
        page.keyboard.press("Home")
        _until(lambda: dash.state.t <= replay.start_time + 0.2, 30, "the slider to seek")
        page.get_by_role("tab", name="Belief").click()
        plot = 'svg.agr-plot[data-plot="p_type"]'
        clicked = _click_at(page, dash, plot, 0.8, lambda t: t > end / 2)
        assert end / 2 < clicked <= end
        _shows_the_moment(dash, replay, clicked)
        page.close()
    out, err = capfd.readouterr()
    assert "Traceback" not in out + err


def _click_at(
    page: Any, dash: Dashboard, selector: str, fraction: float, moved: Callable[[float], bool]
) -> float:
    """Click ``selector`` at ``fraction`` of its width; the time it settled on."""
    element = page.locator(selector).first
    element.wait_for(timeout=30_000)
    box = element.bounding_box()
    assert box is not None
    element.click(position={"x": box["width"] * fraction, "y": box["height"] / 2})
    _until(lambda: moved(dash.state.t), 30, f"the click on {selector} to seek")
    _until(lambda: _settled(dash), 30, "the seek to settle")
    return dash.state.t


def _shows_the_moment(dash: Dashboard, replay: Any, t: float) -> None:
    """The scene, the inspector and the slider all show the replay at ``t``."""
    with dash._lock:
        shown = tuple(dash.scene.bodies["robot"].position)
        decision = dash.state.decision
        inspector = dash._planner.content
    robot = replay.state_at(t).bodies["robot"]
    assert abs(shown[0] - robot[0]) < 1e-6 and abs(shown[1] - robot[1]) < 1e-6
    assert decision is not None and decision.t <= t
    assert decision == replay.state_at(t).decision
    assert f"#{decision.index}</b>" in inspector
    assert abs(float(dash.slider.value) - t) < 0.11  # the slider followed
