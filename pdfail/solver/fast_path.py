"""Strips of regular nodes: which nodes may take the structured-grid fast path (:mod:`pdfail.solver.kernels.grid`).

Nodes are numbered row-major on the grid, so away from holes and cracks consecutive nodes of a grid row have
the same family *shape*: the same stencil entries, in the same order, with neighbour ``i + D[q]`` for the
q-th bond. Interior nodes all share the full stencil; the nodes of a band along the top or bottom edge share
a partial one. A *strip* is up to :data:`STRIP_LENGTH` consecutive nodes with one shape (a *pattern*: row length,
stencil ids, offsets) whose bonds are all intact and (with surface correction) all carry the reference
node's factor. When nodes of a strip lose bonds they go through the CSR kernels, which handle any family, and
so do the strip's intact spans shorter than :data:`MIN_STRIP`; its longer intact spans stay strips
(:meth:`Strips.bonds_changed`). Both paths compute the same float64 expressions.
"""

from __future__ import annotations

import itertools

import numba as nb
import numpy as np

from ..model.bond_index import bonds_of, ranks
from ..model.lps import Model
from .kernels.arguments import StripTables

#: nodes per strip: short enough that a breaking bond sends few nodes to the slow path, long enough to vectorise
STRIP_LENGTH = 64
#: shortest span of a strip that stays on the fast path when other nodes of the strip lose bonds
MIN_STRIP = 8


#: rows per chunk of the per-bond comparisons of :func:`_classify`: its temporaries (about 30 B a bond of the
#: chunk) stay a few MB, below the model's own arrays, whatever its size
CHUNK_ROWS = 4096


def _row_flags(row_ptr, col, sid, alive, scf, use_scf, scf_ref):
    """(ok, same_next) per node: ``ok`` = a non-empty row whose bonds are all intact (and carry ``scf_ref``
    with surface correction); ``same_next[i]`` = row i + 1 has row i's stencil ids and neighbour offsets
    (col - node). Numpy over chunks of rows, so nothing is compiled."""
    n = len(row_ptr) - 1
    L = np.diff(row_ptr)
    ok = L > 0
    same = np.zeros(n, bool)
    same[:-1] = L[:-1] == L[1:]
    for r0 in range(0, n, CHUNK_ROWS):
        r1 = min(n, r0 + CHUNK_ROWS)
        a, b = int(row_ptr[r0]), int(row_ptr[r1])
        if a == b:
            continue
        rows = np.repeat(np.arange(r0, r1, dtype=np.int32), L[r0:r1])
        bad = alive[a:b] == 0
        if use_scf:
            bad |= scf[a:b] != scf_ref
        ok[rows[bad]] = False
        # bond k of row i against bond k + L_i: the same position of row i + 1 when the rows are equally long
        cand = same[rows]
        kk = np.flatnonzero(cand) + a
        ii = rows[cand]
        kn = kk + L[ii]
        differ = (sid[kk] != sid[kn]) | (col[kn].astype(np.int64) != col[kk].astype(np.int64) + 1)
        same[ii[differ]] = False
    return ok, same


def _classify(row_ptr, col, sid, alive, scf, use_scf, scf_ref, S, strip_length, gy):
    """(strip start, length, pattern; pattern tables: row length, stencil ids, offsets; node -> strip).

    A *chain* is a run of consecutive nodes, each intact and with the next one's grid row and row shape; a chain
    is cut into strips of at most ``strip_length`` nodes, all with the pattern of the chain's first row. A node
    with no such neighbour starts no strip, so the lone nodes of a left or right boundary band do not use up
    patterns. The last pattern is reused when it fits (the interior after a band row, say)."""
    n = len(row_ptr) - 1
    ok, same = _row_flags(row_ptr, col, sid, alive, scf, use_scf, scf_ref)
    link = np.zeros(n, bool)  # node i and node i + 1 belong to one chain
    link[:-1] = ok[:-1] & ok[1:] & same[:-1] & (gy[:-1] == gy[1:])
    first = np.flatnonzero(link & ~np.concatenate(([False], link[:-1])))
    last = np.flatnonzero(link & ~np.concatenate((link[1:], [False]))) + 1
    NS, SID, D = [], [], []
    starts, lengths, patterns = [], [], []
    for i0, i1 in zip(first.tolist(), last.tolist(), strict=True):
        a, b = int(row_ptr[i0]), int(row_ptr[i0 + 1])
        ids = sid[a:b].astype(np.int64)
        offs = col[a:b].astype(np.int64) - i0
        known = (
            NS and NS[-1] == b - a and np.array_equal(SID[-1][: b - a], ids) and np.array_equal(D[-1][: b - a], offs)
        )
        if not known:
            NS.append(b - a)
            SID.append(np.zeros(S, np.int64))
            D.append(np.zeros(S, np.int64))
            SID[-1][: b - a] = ids
            D[-1][: b - a] = offs
        s = np.arange(i0, i1 + 1, strip_length)
        starts.append(s)
        lengths.append(np.minimum(strip_length, i1 + 1 - s))
        patterns.append(np.full(len(s), len(NS) - 1, np.int64))
    start = np.concatenate(starts).astype(np.int64) if starts else np.zeros(0, np.int64)
    length = np.concatenate(lengths).astype(np.int64) if lengths else np.zeros(0, np.int64)
    pattern = np.concatenate(patterns) if patterns else np.zeros(0, np.int64)
    node_strip = np.full(n, -1, np.int32)
    if len(start):
        node_strip[np.repeat(start, length) + ranks(length)] = np.repeat(np.arange(len(start), dtype=np.int32), length)
    if not NS:  # the kernels index pattern 0 even when no strip uses it
        NS, SID, D = [0], [np.zeros(S, np.int64)], [np.zeros(S, np.int64)]
    return start, length, pattern, np.array(NS, np.int64), np.array(SID), np.array(D), node_strip


@nb.njit(cache=True)
def _update_open(which, strips, zlo, zhi):
    """For each listed strip r and each lower-half stencil position c: [zlo, zhi) is the smallest range of the
    strip's nodes whose neighbour through c is not a strip node (h = 0); empty (0, 0) when there is none. Only
    those lower pairs are evaluated from the strip's side (grid.*_pairs). ``strips``: a StripTables."""
    start, length, NS, SID, D, h = strips.start, strips.length, strips.NS, strips.SID, strips.D, strips.h
    for t in range(len(which)):
        r = which[t]
        P = strips.pattern[r]
        for c in range(NS[P]):
            lo = 0
            hi = 0
            if not strips.upper[SID[P, c]]:
                j0 = start[r] + D[P, c]
                lo = length[r]
                for u in range(length[r]):
                    if h[j0 + u] == 0.0:
                        lo = min(lo, u)
                        hi = u + 1
                if hi == 0:
                    lo = 0
            zlo[r, c] = lo
            zhi[r, c] = hi


class Strips:
    """The fast-path partition of a model's nodes and its state (which strips are still intact); ``tables`` groups
    the arrays as the grid kernels take them (the same arrays, updated in place)."""

    def __init__(self, model: Model, alive: np.ndarray, *, enabled: bool = True):
        self.model = model
        # a jittered model's nodes are off the grid (one stencil entry per bond, no two rows alike): no strip,
        # every node through the CSR kernels, without the pattern tables' (16, n_bonds) scratch
        self.enabled = enabled and not model.disc.jitter
        self.reset(alive)

    def reset(self, alive: np.ndarray) -> None:
        """Rebuild the partition from the bond flags ``alive`` (set-up, restarts, tests)."""
        d, m = self.model.disc, self.model
        S = len(d.stencil.length)
        n = d.n_nodes
        scf_ref = self._interior_scf()
        if self.enabled:
            (self.start, self.length, self.pattern, self.NS, self.SID, self.D, self.node_strip) = _classify(
                d.row_ptr,
                d.col,
                d.sid,
                alive,
                m.scf,
                m.use_scf,
                np.float32(scf_ref),
                S,
                STRIP_LENGTH,
                np.ascontiguousarray(d.grid[:, 1]),
            )
        else:
            self.start = np.zeros(0, np.int64)
            self.length = np.zeros(0, np.int64)
            self.pattern = np.zeros(0, np.int64)
            self.NS = np.zeros(1, np.int64)
            self.SID = np.zeros((1, S), np.int64)
            self.D = np.zeros((1, S), np.int64)
            self.node_strip = np.full(n, -1, np.int32)
        self.scf = scf_ref
        self.active = np.ones(len(self.start), np.uint8)
        self.slow = np.flatnonzero(self.node_strip < 0).astype(np.int64)
        # each pair once (grid.*_pairs): upper half of the stencil, strip-node flags, open lower pairs, bands
        off = d.stencil.offsets
        self.upper = ((off[:, 1] > 0) | ((off[:, 1] == 0) & (off[:, 0] > 0))).astype(np.uint8)
        self.h = (self.node_strip >= 0).astype(np.float64)
        self.zlo = np.zeros((len(self.start), S), np.int32)
        self.zhi = np.zeros((len(self.start), S), np.int32)
        self._group()
        _update_open(np.arange(len(self.start)), self.tables, self.zlo, self.zhi)

    def _group(self) -> None:
        """The band pointer (strips are sorted by start, so by grid row) and ``tables``, from the strip arrays."""
        d = self.model.disc
        R = max(1, int(d.stencil.radius))
        band = d.grid[self.start, 1].astype(np.int64) // R if len(self.start) else np.zeros(0, np.int64)
        n_bands = int(band[-1]) + 1 if len(band) else 0
        self.band_ptr = np.searchsorted(band, np.arange(n_bands + 1)).astype(np.int64)
        self.tables = StripTables(
            self.start,
            self.length,
            self.pattern,
            self.active,
            self.NS,
            self.SID,
            self.D,
            self.zlo,
            self.zhi,
            self.upper,
            self.h,
            self.band_ptr,
            self.scf,
        )

    def _interior_scf(self) -> float:
        """The interior surface-correction factor: that of the full-family node nearest the centre (1 without)."""
        d, m = self.model.disc, self.model
        if not m.use_scf:
            return 1.0
        full = np.flatnonzero(np.diff(d.row_ptr) == len(d.stencil.length))
        if not len(full):
            return 1.0
        centre = 0.5 * (d.x.min(axis=0) + d.x.max(axis=0))
        ref = full[np.argmin(((d.x[full] - centre) ** 2).sum(axis=1))]
        return float(m.scf[d.row_ptr[ref]])

    @property
    def fast_nodes(self) -> int:
        """Number of nodes currently on the fast path."""
        return self.model.disc.n_nodes - len(self.slow)

    def bonds_changed(self, nodes: np.ndarray) -> None:
        """Nodes that lost a bond leave the fast path. Their strips keep each span of at least :data:`MIN_STRIP`
        nodes that lost none (any span of a strip is a strip of the same pattern): the first stays the strip, the
        others become strips of their own; the rest of the strip leaves too. The result is the maximal intact
        spans whatever the order of the breaks, so a restart that replays them gets the same strips."""
        nodes = np.unique(nodes)
        strips = self.node_strip[nodes]
        nodes, strips = nodes[strips >= 0], strips[strips >= 0]
        live = self.active[strips] == 1
        nodes, strips = nodes[live], strips[live]
        if not len(strips):
            return
        moved, extra = [], []
        for r in np.unique(strips):
            out, more = self._split(int(r), nodes[strips == r])
            moved.append(out)
            extra += [(int(r), start, n) for start, n in more]
        if extra:
            self._insert(extra)
        left = np.concatenate(moved)
        self.slow = np.sort(np.concatenate([self.slow, left]))
        self.h[left] = 0.0
        d = self.model.disc  # strips that have a node that left as a neighbour now have lower pairs to evaluate
        bonds, _ = bonds_of(left, d.row_ptr)
        near = self.node_strip[d.col[bonds]]
        near = np.unique(near[near >= 0])
        near = near[self.active[near] == 1]
        _update_open(near.astype(np.int64), self.tables, self.zlo, self.zhi)  # one specialisation: int64 ids

    def _split(self, r: int, lost: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int]]]:
        """Strip r keeps its first span of at least MIN_STRIP nodes without a node of ``lost`` (sorted nodes of r),
        or is deactivated when there is none. Returns the nodes that leave the fast path (their node_strip becomes
        -1 when r stays active) and (start, length) of r's further such spans."""
        s, n = int(self.start[r]), int(self.length[r])
        edges = np.concatenate([[-1], lost - s, [n]])
        keep = [(s + int(a) + 1, int(b - a) - 1) for a, b in itertools.pairwise(edges) if b - a - 1 >= MIN_STRIP]
        nodes = np.arange(s, s + n)
        if not keep:
            self.active[r] = 0
            return nodes, []
        stays = np.zeros(n, bool)
        for a, m in keep:
            stays[a - s : a - s + m] = True
        left = nodes[~stays]
        self.node_strip[left] = -1
        self.start[r], self.length[r] = keep[0]
        return left, keep[1:]

    def _insert(self, extra: list[tuple[int, int, int]]) -> None:
        """New active strips (after strip r, start, length), each placed after r so that strips stay sorted by start;
        the other strips are renumbered in node_strip."""
        extra.sort()
        after = np.array([e[0] for e in extra], np.int64)
        pos = after + 1
        self.start = np.insert(self.start, pos, [e[1] for e in extra])
        self.length = np.insert(self.length, pos, [e[2] for e in extra])
        self.pattern = np.insert(self.pattern, pos, self.pattern[after])
        self.active = np.insert(self.active, pos, 1)
        self.zlo = np.insert(self.zlo, pos, 0, axis=0)
        self.zhi = np.insert(self.zhi, pos, 0, axis=0)
        old = self.node_strip >= 0
        self.node_strip[old] += np.searchsorted(pos, self.node_strip[old], side="right").astype(np.int32)
        for i, (_, start, n) in enumerate(extra):
            self.node_strip[start : start + n] = pos[i] + i  # np.insert put the i-th new strip there
        self._group()
