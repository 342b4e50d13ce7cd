"""Panel geometry: each face of each box split into n x n panels, each with 2 x 2 Gauss points
(body frame), minus what jointed neighbours cover."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from controller.config.robot import Body
from controller.interfaces import F64, I64


@dataclass(frozen=True)
class Panels:
    """Panels of one or more boxes, grouped by body, ``count`` panels per body.

    Arrays have one row per panel: ``centers`` (m, body frame), ``normals`` (outward unit),
    ``areas`` (m²). ``body`` gives each panel's row in the list of boxes it was built from.
    """

    centers: F64
    normals: F64
    areas: F64
    body: I64
    count: int


GAUSS = 1.0 / np.sqrt(3.0)  # the 2-point Gauss-Legendre nodes on [-1, 1] are +-GAUSS


def _grid(
    size: tuple[float, float, float], center: tuple[float, float, float], n: int
) -> tuple[F64, F64, F64, F64]:
    """Quadrature points of the six faces of a box: each face split into n x n panels, each
    panel integrated by the 2 x 2 Gauss rule (exact for a cubic over the panel). Returns the
    points, their cells (the quarter panel around each point: its centre, m), normals and
    areas (m², the quarter panel's), one row each, body frame."""
    half = np.asarray(size, dtype=float) / 2
    c = np.asarray(center, dtype=float)
    mids = (np.arange(n) + 0.5) / n * 2 - 1  # panel centres in [-1, 1]
    offsets = ((-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0))
    points, cells, normals, areas = [], [], [], []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        area = (2 * half[u]) * (2 * half[v]) / (4 * n * n)
        for sign in (1.0, -1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            for a in mids:
                for b in mids:
                    for da, db in offsets:
                        p = c.copy()
                        p[axis] += sign * half[axis]
                        q = p.copy()
                        p[u] += (a + da * GAUSS / n) * half[u]
                        p[v] += (b + db * GAUSS / n) * half[v]
                        q[u] += (a + da * 0.5 / n) * half[u]
                        q[v] += (b + db * 0.5 / n) * half[v]
                        points.append(p)
                        cells.append(q)
                        normals.append(normal)
                        areas.append(area)
    return np.array(points), np.array(cells), np.array(normals), np.array(areas)


def box_panels(
    size: tuple[float, float, float], center: tuple[float, float, float], n: int
) -> Panels:
    """The quadrature points of the six faces of an axis-aligned box (see :func:`_grid`).

    Args:
        size: full extents along the body's x, y, z (m).
        center: box centre in the body frame (m).
        n: panels per face edge; each panel has 2 x 2 Gauss points.
    """
    points, _, normals, areas = _grid(size, center, n)
    k = len(areas)
    return Panels(points, normals, areas, np.zeros(k, dtype=np.int64), k)


SHIELD_TOLERANCE = 0.03  # m: gap across which a jointed neighbour's box still covers a face

Rect = tuple[float, float, float, float]  # u0, u1, v0, v1 (m)


def _overlap(a: Rect, b: Rect) -> Rect | None:
    """The intersection of two axis-aligned rectangles, or None."""
    r = (max(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), min(a[3], b[3]))
    return r if r[0] < r[1] and r[2] < r[3] else None


def _covered(panel: Rect, shields: list[Rect]) -> tuple[float, float, float]:
    """Area (m²) and first moments (m³, about u = v = 0) of the part of ``panel`` inside the
    union of ``shields``, exactly, by inclusion-exclusion over their intersections."""
    area = mu = mv = 0.0
    for k in range(1, len(shields) + 1):
        for subset in combinations(shields, k):
            r: Rect | None = panel
            for sh in subset:
                r = _overlap(r, sh) if r is not None else None
            if r is None:
                continue
            sign = 1.0 if k % 2 else -1.0
            a = (r[1] - r[0]) * (r[3] - r[2])
            area += sign * a
            mu += sign * a * 0.5 * (r[0] + r[1])
            mv += sign * a * 0.5 * (r[2] + r[3])
    return area, mu, mv


def robot_panels(bodies: tuple[Body, ...], n: int, shield_joined: bool = True) -> Panels:
    """Panels of every body's box, in body order.

    With ``shield_joined``, the part of a face that lies against the box of its parent or a
    child at the reference pose (the face's plane within the neighbour's extent along its
    normal, give or take :data:`SHIELD_TOLERANCE`) never meets the fluid: each panel keeps
    only its exposed area, exactly (rectangle overlaps, whatever ``n``), and a cut point moves
    to the exposed part's centroid, so the shielded area and its moment do not depend on the
    panel count.
    """
    grids = [_grid(b.size, b.center, n) for b in bodies]
    parts = [box_panels(b.size, b.center, n) for b in bodies]
    areas = [g[3].copy() for g in grids]
    centers = [g[0].copy() for g in grids]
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
            _shield(grids[i][1], grids[i][2], origin[i], np.asarray(b.size) / 2 / (2 * n),
                    [boxes[j] for j in neighbours], areas[i], centers[i])  # fmt: skip
    return Panels(
        np.concatenate(centers),
        np.concatenate([p.normals for p in parts]),
        np.concatenate(areas),
        np.repeat(np.arange(len(parts), dtype=np.int64), parts[0].count),
        parts[0].count,
    )


def _shield(
    cells: F64,
    normals: F64,
    origin: F64,
    half_panel: F64,
    neighbours: list[tuple[F64, F64]],
    areas: F64,
    centers: F64,
) -> None:
    """Cut from each cell of one box what its jointed neighbours cover (in place); a cut
    cell's point moves to the centroid of what is left."""
    for k in range(len(cells)):
        axis = int(np.argmax(np.abs(normals[k])))
        u, v = [a for a in range(3) if a != axis]
        c = origin + cells[k]
        shields: list[Rect] = []
        for center, half in neighbours:
            if abs(c[axis] - center[axis]) <= half[axis] + SHIELD_TOLERANCE:
                shields.append((center[u] - half[u], center[u] + half[u],
                                center[v] - half[v], center[v] + half[v]))  # fmt: skip
        if not shields:
            continue
        panel = (c[u] - half_panel[u], c[u] + half_panel[u],
                 c[v] - half_panel[v], c[v] + half_panel[v])  # fmt: skip
        cov, mu, mv = _covered(panel, shields)
        exposed = areas[k] - cov
        if exposed <= 1e-12 * areas[k]:
            areas[k] = 0.0
            continue
        if cov <= 0.0:
            continue
        centers[k, u] = (areas[k] * c[u] - mu) / exposed - origin[u]
        centers[k, v] = (areas[k] * c[v] - mv) / exposed - origin[v]
        areas[k] = exposed


def _reference_origins(bodies: tuple[Body, ...]) -> list[F64]:
    """World position of each body frame at the reference pose (all frames world-aligned)."""
    index = {b.name: i for i, b in enumerate(bodies)}
    origins: list[F64] = []
    for b in bodies:
        base = origins[index[b.parent]] if b.parent is not None else np.zeros(3)
        origins.append(base + np.asarray(b.anchor, dtype=float))
    return origins
