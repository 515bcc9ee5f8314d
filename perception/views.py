"""Views over rendered scenes, for plugins (the view protocol of the plugin API).

:class:`SampleView` serves the frames of one synthetic sample and its ground truth;
it is what evaluation, training checks and tests hand to perception plugins.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .cameras import Frame
from .layout import Layout
from .synth import Sample


@dataclass
class SampleView:
    """Frames by camera name plus ground truth of one rendered scene."""

    sample: Sample
    places: Layout

    @property
    def layout(self) -> Layout:
        return self.places

    def frame(self, camera: str) -> Frame | None:
        return self.sample.frames.get(camera)

    def available_parts(self) -> frozenset[str]:
        return self.sample.truth.available

    def assembled_parts(self) -> frozenset[str]:
        return self.sample.truth.assembled

    def hotel_type(self) -> str:
        return self.sample.truth.hotel_type


@dataclass
class FramesView:
    """Just frames and a layout (no ground truth): what a real robot would provide."""

    frames: Mapping[str, Frame | None]
    places: Layout

    @property
    def layout(self) -> Layout:
        return self.places

    def frame(self, camera: str) -> Frame | None:
        return self.frames.get(camera)
