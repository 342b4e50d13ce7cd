"""Panel geometry: each face of each box split into n x n flat panels (body frame)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from controller.description import Body

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class Panels:
    """Panels of one or more boxes, grouped by body, ``count`` panels per body.

    Arrays have one row per panel: ``centers`` (m, body frame), ``normals`` (outward unit),
    ``areas`` (m²). ``body`` gives each panel's row in the list of boxes it was built from.
    """

    centers: F64
    normals: F64
    areas: F64
    body: NDArray[np.int64]
    count: int


def box_panels(
    size: tuple[float, float, float], center: tuple[float, float, float], n: int
) -> Panels:
    """Split the six faces of an axis-aligned box into ``n`` x ``n`` panels each.

    Args:
        size: full extents along the body's x, y, z (m).
        center: box centre in the body frame (m).
        n: panels per face edge.
    """
    half = np.asarray(size, dtype=float) / 2
    c = np.asarray(center, dtype=float)
    ticks = (np.arange(n) + 0.5) / n * 2 - 1  # panel centres in [-1, 1]
    centers, normals, areas = [], [], []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        area = (2 * half[u]) * (2 * half[v]) / (n * n)
        for sign in (1.0, -1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            for a in ticks:
                for b in ticks:
                    p = c.copy()
                    p[axis] += sign * half[axis]
                    p[u] += a * half[u]
                    p[v] += b * half[v]
                    centers.append(p)
                    normals.append(normal)
                    areas.append(area)
    k = len(areas)
    return Panels(
        np.array(centers), np.array(normals), np.array(areas), np.zeros(k, dtype=np.int64), k
    )


SHIELD_TOLERANCE = 0.03  # m: gap across which a jointed neighbour's box still covers a face


def robot_panels(bodies: tuple[Body, ...], n: int, shield_joined: bool = True) -> Panels:
    """Panels of every body's box, in body order.

    With ``shield_joined``, a panel whose centre lies inside the box of its parent or a child
    at the reference pose (within :data:`SHIELD_TOLERANCE` along the panel's normal, strictly
    across it) gets zero area: faces glued together at a joint never meet the fluid.
    """
    parts = [box_panels(b.size, b.center, n) for b in bodies]
    areas = [p.areas.copy() for p in parts]
    if shield_joined:
        origin = _reference_origins(bodies)
        index = {b.name: i for i, b in enumerate(bodies)}
        boxes = [
            (origin[i] + np.asarray(b.center), np.asarray(b.size) / 2) for i, b in enumerate(bodies)
        ]
        for i, b in enumerate(bodies):
            neighbours = [index[c.name] for c in bodies if c.parent == b.name]
            if b.parent is not None:
                neighbours.append(index[b.parent])
            world = origin[i] + parts[i].centers
            slack = SHIELD_TOLERANCE * np.abs(parts[i].normals)
            for j in neighbours:
                center, half = boxes[j]
                inside = np.all(np.abs(world - center) <= half + slack, axis=1)
                areas[i][inside] = 0.0
    return Panels(
        np.concatenate([p.centers for p in parts]),
        np.concatenate([p.normals for p in parts]),
        np.concatenate(areas),
        np.repeat(np.arange(len(parts), dtype=np.int64), parts[0].count),
        parts[0].count,
    )


def _reference_origins(bodies: tuple[Body, ...]) -> list[F64]:
    """World position of each body frame at the reference pose (all frames world-aligned)."""
    index = {b.name: i for i, b in enumerate(bodies)}
    origins: list[F64] = []
    for b in bodies:
        base = origins[index[b.parent]] if b.parent is not None else np.zeros(3)
        origins.append(base + np.asarray(b.anchor, dtype=float))
    return origins
