"""A flow module that leaves a mark when it is imported: tests that a config alone imports
nothing (``DYNSWIM_TEST_FLOW_MARKER`` names the file it writes)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

MARKER = os.environ.get("DYNSWIM_TEST_FLOW_MARKER")
if MARKER:
    Path(MARKER).write_text("imported\n", encoding="utf-8")


def still(x: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """Still water (m/s)."""
    return np.zeros(x.shape)
