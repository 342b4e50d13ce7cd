"""Flow functions for tests of ``fluid.flow.kind: function``."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def swirl(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """u = (-y, x, 0) * (1 + t): a solid-body swirl that speeds up in time (m/s)."""
    return np.stack([-x[:, 1], x[:, 0], np.zeros(len(x))], axis=1) * (1 + t)


def wrong_shape(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """A broken flow function: one value per point."""
    return np.zeros(len(x))
