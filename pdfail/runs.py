"""Runs of regular nodes: which nodes may take the structured-grid fast path (:mod:`pdfail.grid_kernels`).

Nodes are numbered row-major on the grid, so far from boundaries, holes and cracks the neighbour of node i
for stencil entry s is node ``i + D[s]`` with the same offset table D for a whole stretch of consecutive
nodes. A node is *regular* when

- its family is the full stencil (its CSR row has one bond per stencil entry, in stencil order),
- its neighbours are ``i + D[s]`` for the offset table of the run it joins,
- all its bonds are intact, and (with surface correction) all carry the same factor as the reference node.

A *run* is up to :data:`RUN_LENGTH` consecutive regular nodes sharing one offset table. A run stays active
until one of its nodes loses a bond; from then on its nodes go through the CSR kernels, which handle any
family. Both paths compute the same float64 sums in the same stencil order.
"""
from __future__ import annotations

import numba as nb
import numpy as np

#: nodes per run: short enough that a breaking bond sends few nodes to the slow path, long enough to vectorise
RUN_LENGTH = 64
#: distinct offset tables kept (one per row segment of a non-rectangular body); beyond it nodes go slow
MAX_PATTERNS = 4096


@nb.njit(cache=True)
def _classify(row_ptr, col, alive, scf, use_scf, scf_ref, S, run_length, max_patterns):
    """Sequential scan: (run start, run length, run pattern, offset tables, node -> run) of the regular nodes."""
    n = len(row_ptr) - 1
    D = np.empty((max_patterns, S), np.int64)
    P = 0
    start = np.empty(n, np.int64)
    length = np.empty(n, np.int64)
    pattern = np.empty(n, np.int64)
    node_run = np.full(n, -1, np.int32)
    R = 0
    cur = -1  # current pattern
    last = -2  # last node added to run R - 1
    for i in range(n):
        a = row_ptr[i]
        if row_ptr[i + 1] - a != S:
            continue
        ok = True
        for s in range(S):
            if not alive[a + s] or (use_scf and scf[a + s] != scf_ref):
                ok = False
                break
        if not ok:
            continue
        same = cur >= 0
        if same:
            for s in range(S):
                if col[a + s] - i != D[cur, s]:
                    same = False
                    break
        if not same:
            if P == max_patterns:
                continue
            for s in range(S):
                D[P, s] = col[a + s] - i
            cur = P
            P += 1
        if R > 0 and last == i - 1 and pattern[R - 1] == cur and length[R - 1] < run_length:
            length[R - 1] += 1
        else:
            start[R] = i
            length[R] = 1
            pattern[R] = cur
            R += 1
        node_run[i] = R - 1
        last = i
    return start[:R].copy(), length[:R].copy(), pattern[:R].copy(), D[:max(P, 1)].copy(), node_run


class Runs:
    """The fast-path partition of a model's nodes and its state (which runs are still intact)."""

    def __init__(self, model, alive: np.ndarray, *, enabled: bool = True):
        self.model = model
        self.enabled = enabled
        self.reset(alive)

    def reset(self, alive: np.ndarray) -> None:
        """Rebuild the partition from the bond flags ``alive`` (set-up, restarts, tests)."""
        d, m = self.model.disc, self.model
        S = len(d.stencil.length)
        n = d.n_nodes
        full = np.flatnonzero(np.diff(d.row_ptr) == S) if self.enabled else np.zeros(0, np.int64)
        scf_ref = float(m.scf[d.row_ptr[full[len(full) // 2]]]) if (len(full) and m.use_scf) else 1.0
        if len(full):
            self.start, self.length, self.pattern, self.D, self.node_run = _classify(
                d.row_ptr, d.col, alive, m.scf, m.use_scf, np.float32(scf_ref), S, RUN_LENGTH, MAX_PATTERNS)
        else:
            self.start = np.zeros(0, np.int64)
            self.length = np.zeros(0, np.int64)
            self.pattern = np.zeros(0, np.int64)
            self.D = np.zeros((1, S), np.int64)
            self.node_run = np.full(n, -1, np.int32)
        self.scf = scf_ref
        self.active = np.ones(len(self.start), np.uint8)
        self.slow = np.flatnonzero(self.node_run < 0).astype(np.int64)

    @property
    def fast_nodes(self) -> int:
        """Number of nodes currently on the fast path."""
        return self.model.disc.n_nodes - len(self.slow)

    def bonds_changed(self, nodes: np.ndarray) -> None:
        """Nodes that lost a bond leave the fast path, with the rest of their run."""
        r = self.node_run[nodes]
        r = np.unique(r[r >= 0])
        r = r[self.active[r] == 1]
        if not len(r):
            return
        self.active[r] = 0
        moved = np.concatenate([np.arange(self.start[k], self.start[k] + self.length[k]) for k in r])
        self.slow = np.sort(np.concatenate([self.slow, moved]))
