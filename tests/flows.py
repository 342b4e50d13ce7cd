"""Flow functions for tests of ``fluid.flow.kind: function``."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def swirl(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """u = (-y, x, 0) * (1 + t): a solid-body swirl that speeds up in time (m/s)."""
    u: NDArray[np.float64] = np.stack([-x[:, 1], x[:, 0], np.zeros(len(x))], axis=1)
    return u * (1 + t)


def wrong_shape(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """A broken flow function: one value per point."""
    return np.zeros(len(x))


def raises(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """A broken flow function: it always raises."""
    raise RuntimeError("no flow today")


def strings(x: NDArray[np.float64], t: float) -> list[str]:
    """A broken flow function: words, not velocities."""
    return ["fast"] * len(x)


def two_points(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """A broken flow function: right only for two points (the twin has hundreds of panels)."""
    return np.zeros((2, 3))


def nan_flow(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """A broken flow function: NaN everywhere."""
    return np.full(x.shape, np.nan)


def fails_later(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """Still water until t = 0.02 s, then an exception: a fault in the middle of a run."""
    if t > 0.02:
        raise ValueError("the flow table ran out")
    return np.zeros(x.shape)
