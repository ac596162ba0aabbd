"""Case-file shapes and node-set selectors (validated config objects) as geometry: bodies and node masks."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import geometry as g


def make_shape(cfg: Any) -> g.Shape:
    """The geometry of a ``body`` (or any shape) entry of a case file."""
    t = cfg.type
    if t == "rectangle":
        return g.Rectangle(cfg.min[0], cfg.min[1], cfg.max[0], cfg.max[1])
    if t == "circle":
        return g.Circle(cfg.center[0], cfg.center[1], cfg.radius)
    if t == "half_disc":
        return g.HalfDisc(cfg.center[0], cfg.center[1], cfg.radius, cfg.angle_deg)
    if t == "polygon":
        return g.Polygon(tuple(map(tuple, cfg.points)))
    if t == "union":
        return g.Union(tuple(make_shape(p) for p in cfg.parts))
    if t == "difference":
        return g.Difference(make_shape(cfg.base), tuple(make_shape(p) for p in cfg.minus))
    raise AssertionError(t)


def node_set_mask(cfg: Any, x: np.ndarray) -> np.ndarray:
    """Nodes (rows of x) selected by a ``node_sets`` entry of a case file."""
    t = cfg.type
    px, py = x[:, 0], x[:, 1]
    if t == "box":
        return g.Rectangle(cfg.min[0], cfg.min[1], cfg.max[0], cfg.max[1]).contains(px, py)
    if t == "circle":
        return g.Circle(cfg.center[0], cfg.center[1], cfg.radius).contains(px, py)
    if t == "polygon":
        return g.Polygon(tuple(map(tuple, cfg.points))).contains(px, py)
    if t == "nearest":
        return g.nearest_mask(cfg.point[0], cfg.point[1], cfg.k, px, py)
    raise AssertionError(t)
