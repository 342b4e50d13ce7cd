"""The primitive rotation layer (paper, section 4.2): the base stroke's matrix M plus the
sum of each turning variant's delta M_j^p = M_j - M, scaled by k_j in [0, 2]."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.interfaces import F64
from controller.steering.primitives import PRIMITIVES
from controller.stroke.pose_graph import PoseGraph

K_MAX = 2.0  # the largest scale of one primitive


@dataclass(frozen=True)
class RotationLayer:
    """Perturbs a pose graph's matrix by its rotation primitives.

    ``deltas[j]`` is M_j^p (states x joints, rad), zero for a primitive the pose file lacks.
    """

    base: F64
    deltas: F64
    lower: F64  # rad, per joint
    upper: F64
    available: tuple[str, ...]  # primitives the pose file defines

    @classmethod
    def from_graph(cls, graph: PoseGraph, lower: F64, upper: F64) -> RotationLayer:
        """Compute every M_j^p once, from the graph's turning variants."""
        deltas = np.zeros((len(PRIMITIVES), *graph.matrix.shape))
        for j, prim in enumerate(PRIMITIVES):
            if prim in graph.turns:
                deltas[j] = graph.turns[prim] - graph.matrix
        available = tuple(p for p in PRIMITIVES if p in graph.turns)
        return cls(graph.matrix, deltas, np.asarray(lower), np.asarray(upper), available)

    def matrix(self, k: F64) -> F64:
        """M + sum_j k_j M_j^p (rad), each k_j clipped to [0, 2], clamped to the limits."""
        kk = np.clip(np.asarray(k, dtype=float), 0.0, K_MAX)
        out: F64 = np.clip(
            self.base + np.tensordot(kk, self.deltas, axes=1), self.lower, self.upper
        )
        return out
