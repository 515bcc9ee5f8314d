"""Bad input: black, empty, missing or blind frames and bad weights never crash."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from agr.perception.cameras import CameraSpec, Frame
from agr.perception.checkpoint import WeightsError, find_weights, load_net
from agr.perception.observations import FAILED
from agr.perception.views import FramesView, SampleView
from agr.plugins.perception.cnn import CnnPerception
from agr.plugins.perception.hsv import HsvPerception
from agr.worlds.hotel import HotelSpec, PartSpec
from agr.worlds.yamlio import ConfigError


def _plugins(hotel: HotelSpec) -> list[HsvPerception | CnnPerception]:
    out: list[HsvPerception | CnnPerception] = [HsvPerception(), CnnPerception()]
    for plugin in out:
        plugin.setup(hotel, 0)
    return out


def _with(view: SampleView, camera: str, frame: object) -> FramesView:
    frames = dict(view.sample.frames)
    frames[camera] = frame  # type: ignore[assignment]
    return FramesView(frames, view.layout)


def test_black_frame(hotel: HotelSpec, nominal_views: list[SampleView]) -> None:
    view = nominal_views[0]
    good = view.sample.frames["inventory"]
    black = _with(view, "inventory", good.with_rgb(np.zeros_like(good.rgb)))
    for plugin in _plugins(hotel):
        obs = plugin.inspect_inventory(black)
        assert not obs.ok and obs.value == FAILED
        assert "black" in obs.reason and "inventory" in obs.reason
        assert plugin.perceive(black).ok  # the other camera still works


def test_missing_and_empty_frames(hotel: HotelSpec, nominal_views: list[SampleView]) -> None:
    view = nominal_views[0]
    good = view.sample.frames["workspace"]
    for plugin in _plugins(hotel):
        missing = plugin.perceive(_with(view, "workspace", None))
        assert not missing.ok and "no frame" in missing.reason
        empty = plugin.perceive(
            _with(view, "workspace", good.with_rgb(np.zeros((0, 0, 3), dtype=np.uint8)))
        )
        assert not empty.ok and "empty" in empty.reason
        flat = plugin.perceive(_with(view, "workspace", good.with_rgb(np.full_like(good.rgb, 90))))
        assert not flat.ok and "sees nothing" in flat.reason
        wrong = plugin.perceive(_with(view, "workspace", good.with_rgb(good.rgb[:, :, 0])))
        assert not wrong.ok and "malformed" in wrong.reason
        typed = plugin.inspect_type(_with(view, "workspace", None))
        assert not typed.ok and typed.value == FAILED


def test_camera_pointing_away(hotel: HotelSpec, nominal_views: list[SampleView]) -> None:
    view = nominal_views[0]
    good = view.sample.frames["inventory"]
    sky = CameraSpec("inventory", (1.6, 0.0, 1.3), (1.6, 0.0, 3.0), up=(0.0, 1.0, 0.0))
    away = _with(view, "inventory", replace(good, camera=sky))
    for plugin in _plugins(hotel):
        obs = plugin.inspect_inventory(away)
        assert not obs.ok and "sees none" in obs.reason


def test_occluding_body_in_front_of_a_place(
    hotel: HotelSpec, nominal_views: list[SampleView]
) -> None:
    view = nominal_views[0]
    good: Frame = view.sample.frames["inventory"]
    depth = good.depth.copy()
    depth[:, : good.rgb.shape[1] // 3] = 0.2  # a worker's body 20 cm from the lens
    blocked = _with(view, "inventory", replace(good, depth=depth))
    for plugin in _plugins(hotel):
        obs = plugin.inspect_inventory(blocked)
        assert not obs.ok and "hides" in obs.reason and "inventory/" in obs.reason


def test_bad_box_images(hotel: HotelSpec) -> None:
    for plugin in _plugins(hotel):
        assert not plugin.classify_box(None).ok
        assert "black" in plugin.classify_box(np.zeros((240, 320, 3), dtype=np.uint8)).reason
        assert not plugin.classify_box(np.zeros((0, 3), dtype=np.uint8)).ok


def test_missing_weights_file_is_named(hotel: HotelSpec, tmp_path: Path) -> None:
    path = tmp_path / "cnn-nothing.pt"
    plugin = CnnPerception(weights=path)
    with pytest.raises(WeightsError) as err:
        plugin.setup(hotel, 0)
    assert str(path) in str(err.value) and "not found" in str(err.value)
    assert "agr perception train" in str(err.value)
    assert isinstance(err.value, ConfigError)


def test_corrupt_weights_file_is_named(hotel: HotelSpec, tmp_path: Path) -> None:
    path = tmp_path / "cnn-broken.pt"
    path.write_bytes(b"\x80\x02not a torch archive at all")
    with pytest.raises(WeightsError, match="corrupt") as err:
        CnnPerception(weights=path).setup(hotel, 0)
    assert str(path) in str(err.value)
    shipped = find_weights(hotel)
    truncated = tmp_path / "cnn-truncated.pt"
    truncated.write_bytes(shipped.read_bytes()[:5000])
    with pytest.raises(WeightsError):
        load_net(truncated, hotel)


def test_weights_of_another_hotel_are_refused(hotel: HotelSpec) -> None:
    other = HotelSpec(
        parts=[PartSpec(name="a", colour=(1, 0, 0)), PartSpec(name="b", colour=(0, 1, 0))],
        types={"X": ["a"], "Y": ["b"]},
    )
    with pytest.raises(WeightsError, match="no CNN weights"):
        CnnPerception().setup(other, 0)
    with pytest.raises(WeightsError, match="trained for parts"):
        CnnPerception(weights=find_weights(hotel)).setup(other, 0)


def test_plugin_used_before_setup_says_so(nominal_views: list[SampleView]) -> None:
    with pytest.raises(RuntimeError, match="setup"):
        HsvPerception().perceive(nominal_views[0])
