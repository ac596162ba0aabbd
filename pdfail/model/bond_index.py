"""Index helpers over the CSR bond arrays (numpy only): the source node of each bond, the bonds of some nodes, the
slot layouts of values kept per directed bond or once per pair."""

from __future__ import annotations

import numpy as np


def source_nodes(row_ptr: np.ndarray) -> np.ndarray:
    """The source node of every directed bond (int32), from the CSR row pointer."""
    n = len(row_ptr) - 1
    return np.repeat(np.arange(n, dtype=np.int32), np.diff(row_ptr))


def sources_of(bonds: np.ndarray, row_ptr: np.ndarray) -> np.ndarray:
    """The source node of each of the bonds ``bonds`` (indices; int64 result): a binary search over the row
    pointer, for a few bonds where :func:`source_nodes` would expand every row."""
    return np.searchsorted(row_ptr, bonds, side="right") - 1


def bonds_of(nodes: np.ndarray, row_ptr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(bond indices, their source nodes) of the rows ``nodes``, vectorised over the CSR structure."""
    nodes = np.asarray(nodes, np.int64)
    starts, stops = row_ptr[nodes], row_ptr[nodes + 1]
    lens = stops - starts
    total = int(lens.sum())
    if total == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    offs = np.repeat(starts - np.concatenate([[0], np.cumsum(lens)[:-1]]), lens)
    return np.arange(total, dtype=np.int64) + offs, np.repeat(nodes, lens)


def pair_pointer(row_ptr: np.ndarray, col: np.ndarray) -> np.ndarray:
    """(n + 1) int64: the pair slots of node i are ptr[i] .. ptr[i + 1], one per bond of its row to a higher-numbered
    node (rows are sorted by neighbour, so the row's tail): every pair once, held by its lower-numbered node."""
    src = source_nodes(row_ptr)
    held = col > src
    ptr = np.zeros(len(row_ptr), np.int64)
    np.cumsum(np.bincount(src[held], minlength=len(row_ptr) - 1), out=ptr[1:])
    return ptr


def _layout(ptr: np.ndarray) -> np.ndarray:
    """The row-by-row slot layout of a slot pointer ``ptr`` (n + 1): node i's values at ptr[i] .. ptr[i + 1]."""
    layout = np.empty((4, len(ptr) - 1), np.int64)
    layout[0] = ptr[:-1]
    layout[1] = 1
    layout[2] = np.diff(ptr)
    layout[3] = -1
    return layout


def row_slots(row_ptr: np.ndarray) -> np.ndarray:
    """The slot layout (see :func:`pair_slots`) of values kept per directed bond: bond k at slot k."""
    return _layout(row_ptr)


def pair_slots(row_ptr: np.ndarray, col: np.ndarray, blocks: list[tuple[int, int]]) -> np.ndarray:
    """(4, n) int64 slot layout of values kept once per pair, by the lower-numbered node: the u-th of the H_i =
    layout[2, i] bonds of node i's row to higher-numbered nodes (the row's tail) is at slot layout[0, i] + u
    layout[1, i]. The slots of :func:`pair_pointer`, ordered row by row, except that each block (start, length) of
    consecutive nodes with one H (the initial fast-path strips) keeps its slots column-major (stride = its
    length), so that a strip's u-th pairs are contiguous; layout[3] is the node's block (-1: none)."""
    ptr = pair_pointer(row_ptr, col)
    layout = _layout(ptr)
    for b, (start, length) in enumerate(blocks):
        nodes = slice(start, start + length)
        if length > 1 and (layout[2, nodes] == layout[2, start]).all():
            layout[0, nodes] = ptr[start] + np.arange(length)
            layout[1, nodes] = length
            layout[3, nodes] = b
    return layout


def ranks(counts: np.ndarray) -> np.ndarray:
    """0, 1, ..., counts[r] - 1 for every r, concatenated: each item's place within its group."""
    return np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)


def slot_bonds(row_ptr: np.ndarray, layout: np.ndarray) -> np.ndarray:
    """The bond of each slot of a slot layout (int64): the inverse of the layout."""
    held = layout[2]
    slots = int(held.sum())
    nodes = np.repeat(np.arange(len(held)), held)
    u = ranks(held)
    out = np.empty(slots, np.int64)
    out[layout[0, nodes] + u * layout[1, nodes]] = row_ptr[nodes + 1] - held[nodes] + u
    return out
