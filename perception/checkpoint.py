"""Shipped CNN weights: where they live, how they are saved, checked and loaded.

Weights are trained per hotel (the classes are its parts), saved as
``perception/weights/cnn-<world>.pt`` with the part names and colours they were
trained for. :func:`find_weights` picks the file matching a hotel; :func:`load_net`
turns every way a file can be wrong (missing, truncated, another format, another
hotel) into a :class:`WeightsError` that names the file and how to regenerate it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch

from agr.worlds.hotel import HotelSpec
from agr.worlds.yamlio import ConfigError, Location

from .model import PATCH, PlaceNet

WEIGHTS_DIR = Path(__file__).with_name("weights")
FORMAT = "agr-placenet/1"


class WeightsError(ConfigError):
    """A weights file is missing, unreadable or does not fit the hotel."""

    def __init__(self, path: Path, message: str, hint: str | None = None) -> None:
        self.path = path
        super().__init__(
            message,
            location=Location(str(path), 1, 1),
            hint=hint or "regenerate it with 'agr perception train --world WORLD.yaml'",
        )


@dataclass(frozen=True)
class NetInfo:
    """What a weights file says about itself."""

    parts: list[str]
    colours: list[list[float]]
    width: int
    train: dict[str, Any]


def weights_path(world: str) -> Path:
    """The shipped weights file of a world (by the world file's stem)."""
    return WEIGHTS_DIR / f"cnn-{world}.pt"


def _fits(info: dict[str, Any], hotel: HotelSpec) -> bool:
    return bool(info.get("parts") == hotel.part_names)


def save_net(
    path: Path, net: PlaceNet, hotel: HotelSpec, width: int, train: dict[str, Any]
) -> None:
    """Write weights plus the hotel they belong to."""
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().clone() for k, v in net.state_dict().items()}
    blob = {
        "format": FORMAT,
        "patch": PATCH,
        "parts": hotel.part_names,
        "colours": [list(p.colour) for p in hotel.parts],
        "width": width,
        "train": train,
        "state": state,
    }
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(blob, tmp)
    tmp.replace(path)


def _read(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise WeightsError(path, "CNN weights file not found")
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a corrupt archive
        raise WeightsError(
            path, f"CNN weights file is unreadable or corrupt ({type(exc).__name__})"
        ) from None
    if not isinstance(blob, dict) or blob.get("format") != FORMAT:
        raise WeightsError(path, f"not an agr-assist weights file (want format '{FORMAT}')")
    if blob.get("patch") != PATCH:
        raise WeightsError(
            path, f"weights are for {blob.get('patch')}px crops, this code uses {PATCH}px"
        )
    return blob


def find_weights(hotel: HotelSpec, directory: Path = WEIGHTS_DIR) -> Path:
    """The weights file in ``directory`` trained for this hotel's parts."""
    candidates = sorted(directory.glob("cnn-*.pt"))
    for path in candidates:
        try:
            blob = _read(path)
        except WeightsError:
            continue
        if _fits(blob, hotel):
            return path
    raise WeightsError(
        directory / "cnn-<world>.pt",
        f"no CNN weights for a hotel with parts {', '.join(hotel.part_names)} "
        f"({len(candidates)} weights file(s) in {directory})",
    )


def load_net(path: Path, hotel: HotelSpec) -> tuple[PlaceNet, NetInfo]:
    """Load and check weights for ``hotel``; every problem is a :class:`WeightsError`."""
    blob = _read(path)
    if not _fits(blob, hotel):
        raise WeightsError(
            path,
            f"weights were trained for parts {blob.get('parts')}, the hotel has {hotel.part_names}",
        )
    width = int(blob.get("width", 16))
    net = PlaceNet(len(hotel.part_names) + 1, width)
    try:
        net.load_state_dict(blob["state"])
    except (KeyError, RuntimeError) as exc:
        raise WeightsError(path, f"weights do not fit the network: {str(exc)[:200]}") from None
    info = NetInfo(
        list(blob["parts"]), list(blob.get("colours", [])), width, dict(blob.get("train", {}))
    )
    return net.eval(), info
