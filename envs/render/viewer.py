"""The ``human`` window and the ``render()`` / ``close()`` of the Gymnasium and PettingZoo envs."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from dronesearch.envs.render.drawing import render_world, status_line

if TYPE_CHECKING:
    from dronesearch.envs.core import BatchedSearchWorld

_NON_INTERACTIVE = {"agg", "pdf", "ps", "svg", "pgf", "cairo", "template"}


class HumanViewer:
    """Shows frames in a matplotlib window without blocking (``render_mode="human"``).

    Under a non-interactive backend (Agg, as on a machine without a screen) the frame is drawn
    on the figure's canvas but nothing is shown and nothing waits, so scripts and tests run.
    """

    def __init__(self, fps: float, title: str = "drone search") -> None:
        self.fps = fps
        self.title = title
        self._fig: Any = None
        self._image: Any = None

    def show(self, frame: np.ndarray) -> None:
        """Display one (H, W, 3) frame and let the GUI event loop run for one frame period."""
        import matplotlib.pyplot as plt  # imported lazily: only human mode needs pyplot

        if self._fig is None or not plt.fignum_exists(self._fig.number):
            self._fig, ax = plt.subplots()  # a new figure per viewer, never a shared one
            if self._fig.canvas.manager is not None:
                self._fig.canvas.manager.set_window_title(self.title)
            ax.set_axis_off()
            self._image = ax.imshow(frame)
            self._fig.tight_layout()
        else:
            self._image.set_data(frame)
        if plt.get_backend().lower() in _NON_INTERACTIVE:
            self._fig.canvas.draw()
        else:
            plt.pause(1.0 / self.fps)

    def close(self) -> None:
        """Close the window, if one was opened."""
        if self._fig is not None:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._fig = None


class EnvRenderer:
    """``render()`` and ``close()`` of the env faces, for world 0 of a batched world.

    ``rgb_array`` returns the frame; ``human`` shows it in a ``HumanViewer`` window opened on
    first use; no mode renders nothing.
    """

    def __init__(
        self,
        mode: str | None,
        fps: float,
        title: str,
        scale_px_per_m: float | None = None,
        show_coverage: bool = False,
    ) -> None:
        self.mode, self.fps, self.title = mode, fps, title
        self.scale_px_per_m, self.show_coverage = scale_px_per_m, show_coverage
        self._viewer: HumanViewer | None = None

    def render(self, world: BatchedSearchWorld) -> np.ndarray | None:
        """A frame (``rgb_array``), a window update (``human``), or None without a mode."""
        if self.mode is None:
            return None
        frame = render_world(world, 0, self.scale_px_per_m, self.show_coverage, status_line(world))
        if self.mode == "rgb_array":
            return frame
        if self._viewer is None:
            self._viewer = HumanViewer(self.fps, self.title)
        self._viewer.show(frame)
        return None

    def close(self) -> None:
        """Close the human-mode window, if any."""
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
