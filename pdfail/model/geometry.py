"""Body shapes, node-set regions and pre-crack segments in 2D (pure geometry, SI units).

Shapes answer ``contains(x, y)`` exactly (analytic tests, vectorised) and give a shapely outline for
checks and plots. Points on a boundary count as inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Point, box
from shapely.geometry import Polygon as ShapelyPolygon


class Shape:
    """A 2D region: ``contains`` is exact, ``outline`` a shapely geometry for checks and drawing."""

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def outline(self) -> shapely.Geometry:
        raise NotImplementedError

    def bounds(self) -> tuple[float, float, float, float]:
        return tuple(self.outline().bounds)


@dataclass(frozen=True)
class Rectangle(Shape):
    x0: float
    y0: float
    x1: float
    y1: float

    def contains(self, x, y):
        return (x >= self.x0) & (x <= self.x1) & (y >= self.y0) & (y <= self.y1)

    def outline(self):
        return box(self.x0, self.y0, self.x1, self.y1)

    def bounds(self):
        return (self.x0, self.y0, self.x1, self.y1)


@dataclass(frozen=True)
class Circle(Shape):
    cx: float
    cy: float
    r: float

    def contains(self, x, y):
        return (x - self.cx) ** 2 + (y - self.cy) ** 2 <= self.r**2

    def outline(self):
        return Point(self.cx, self.cy).buffer(self.r, quad_segs=128)

    def bounds(self):
        return (self.cx - self.r, self.cy - self.r, self.cx + self.r, self.cy + self.r)


@dataclass(frozen=True)
class HalfDisc(Shape):
    """The half of a disc on the side of the flat edge's normal at ``angle_deg`` (90 = upper half)."""

    cx: float
    cy: float
    r: float
    angle_deg: float = 90.0

    def _normal(self):
        a = math.radians(self.angle_deg)
        return math.cos(a), math.sin(a)

    def contains(self, x, y):
        nx, ny = self._normal()
        dx, dy = x - self.cx, y - self.cy
        return (dx * dx + dy * dy <= self.r**2) & (dx * nx + dy * ny >= 0.0)

    def outline(self):
        a0 = math.radians(self.angle_deg) - math.pi / 2
        t = np.linspace(a0, a0 + math.pi, 257)
        pts = np.column_stack([self.cx + self.r * np.cos(t), self.cy + self.r * np.sin(t)])
        return ShapelyPolygon(pts)


@dataclass(frozen=True)
class Polygon(Shape):
    points: tuple[tuple[float, float], ...]

    def contains(self, x, y):
        poly = self.outline()
        return shapely.intersects_xy(poly, np.asarray(x, float), np.asarray(y, float))

    def outline(self):
        return ShapelyPolygon(self.points)


@dataclass(frozen=True)
class Union(Shape):
    parts: tuple[Shape, ...]

    def contains(self, x, y):
        out = np.zeros(np.shape(x), bool)
        for p in self.parts:
            out |= p.contains(x, y)
        return out

    def outline(self):
        return shapely.union_all([p.outline() for p in self.parts])


@dataclass(frozen=True)
class Difference(Shape):
    base: Shape
    holes: tuple[Shape, ...] = field(default_factory=tuple)

    def contains(self, x, y):
        out = self.base.contains(x, y)
        for h in self.holes:
            # a node exactly on a hole's boundary is removed with the hole
            out &= ~h.contains(x, y)
        return out

    def outline(self):
        g = self.base.outline()
        for h in self.holes:
            g = g.difference(h.outline())
        return g

    def bounds(self):
        return self.base.bounds()


@dataclass(frozen=True)
class Segment:
    """A pre-crack: every bond whose segment intersects this one (touching included) is removed."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def length(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)


def region_mask(region: Shape, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Nodes inside a region shape (a node-set selector)."""
    return region.contains(x, y)


def nearest_mask(px: float, py: float, k: int, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The k nodes nearest to (px, py); ties broken by node index (stable)."""
    d2 = (x - px) ** 2 + (y - py) ** 2
    idx = np.argsort(d2, kind="stable")[: int(k)]
    out = np.zeros(x.shape, bool)
    out[idx] = True
    return out
