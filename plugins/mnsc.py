"""Maximum Normal Stress Criterion (MNSC), the paper's stress-tensor criterion (paper §3, eqs. 10-14).

Two stages every step, on the correspondence stress the solver computes from each node's intact bonds
(paper eqs. 10-13, REFERENCE §3):

1. a node is a *candidate* when sigma_1 >= sigma_t, or sigma_2 <= -sigma_c when a compressive strength is
   given (REFERENCE §4); nodes whose shape tensor is singular or ill-conditioned (``stress_valid == 0``)
   have no stress and are never candidates;
2. each intact bond x -> p of a candidate breaks when the normal stress on the plane normal to the bond,
   sigma_n(alpha) = sxx cos^2 a + syy sin^2 a + 2 sxy sin a cos a (paper eq. 14, REFERENCE §4), is >= sigma_t
   (or <= -sigma_c). alpha is the angle of the reference bond xi. The stress is the family node p's
   (``bond_stress: family``, the paper's choice), the source node's (``source``) or the mean of both
   (``mean``). A bond whose family node has no valid stress is not broken under ``family``; under ``mean``
   the source stress alone is used for it.

This module also holds :class:`TwoStageStressCriterion` and its compiled kernel, which the ``tresca`` and
``mises`` plugins reuse with their own node test and bond rule.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

import numba as nb
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from pdfail import FailureCriterion, Flag, PdfailError, PositiveFinite, hookimpl
from pdfail.criteria.containment import readonly
from pdfail.model.bond_index import bonds_of

# node tests / bond rules understood by the kernel
RULE_MNSC, RULE_TRESCA, RULE_MISES = 0, 1, 2
BOND_STRESS = {"family": 0, "source": 1, "mean": 2}
BondStress = Literal["family", "source", "mean"]


@nb.njit(cache=True, inline="always")
def _principal(a, b, c):
    """In-plane principal stresses (sigma_1 >= sigma_2) of (sxx, syy, sxy) (REFERENCE §4)."""
    m = 0.5 * (a + b)
    r = math.sqrt(0.25 * (a - b) * (a - b) + c * c)
    return m + r, m - r


@nb.njit(cache=True, inline="always")
def _node_measure(rule, a, b, c, nu_zz):
    """The node's equivalent stress for Tresca (tau_max) or Mises (sigma_vm) (REFERENCE §4).

    sigma_zz = nu_zz (sxx + syy): 0 in plane stress, nu in plane strain.
    """
    s1, s2 = _principal(a, b, c)
    s3 = nu_zz * (a + b)
    if rule == RULE_TRESCA:
        return 0.5 * max(abs(s1 - s2), abs(s1 - s3), abs(s2 - s3))
    return math.sqrt(0.5 * ((s1 - s2) ** 2 + (s2 - s3) ** 2 + (s3 - s1) ** 2))


@nb.njit(parallel=True, cache=True)
def two_stage_kernel(
    rule,
    mode,
    thr,
    thr_c,
    nu_zz,
    row_ptr,
    col,
    sid,
    alive,
    s_xi_x,
    s_xi_y,
    s_len,
    sxx,
    syy,
    sxy,
    valid,
    cand,
    mask,
    hits,
):
    """Stage 1 (node test) and stage 2 (bond rule) fused in one pass over nodes.

    ``cand`` holds last step's candidate flags on entry and this step's on exit: rows of last step's
    candidates are rewritten (cleared) and rows of this step's candidates filled, so the reused ``mask``
    never keeps a stale True; ``hits[i]`` says whether a rewritten row holds a marked bond. Returns the number of
    bonds marked. thr_c <= 0 disables compression.
    """
    n = len(row_ptr) - 1
    count = 0
    for i in nb.prange(n):
        a, b, c = sxx[i], syy[i], sxy[i]
        now = False
        if valid[i]:
            if rule == RULE_MNSC:
                s1, s2 = _principal(a, b, c)
                now = s1 >= thr or (thr_c > 0.0 and s2 <= -thr_c)
            else:
                now = _node_measure(rule, a, b, c, nu_zz) >= thr
        if not (now or cand[i]):
            continue
        cand[i] = 1 if now else 0
        row_hits = 0
        for k in range(row_ptr[i], row_ptr[i + 1]):
            hit = False
            if now and alive[k]:
                j = col[k]
                use = True
                if mode == 1:  # source
                    pa, pb, pc = a, b, c
                elif valid[j]:
                    if mode == 0:  # family
                        pa, pb, pc = sxx[j], syy[j], sxy[j]
                    else:  # mean
                        pa, pb, pc = 0.5 * (a + sxx[j]), 0.5 * (b + syy[j]), 0.5 * (c + sxy[j])
                elif mode == 2:
                    pa, pb, pc = a, b, c
                else:
                    use = False
                    pa = pb = pc = 0.0
                if use:
                    s = sid[k]
                    co = s_xi_x[s] / s_len[s]
                    si = s_xi_y[s] / s_len[s]
                    sn = pa * co * co + pb * si * si + 2.0 * pc * si * co
                    tau = (pb - pa) * si * co + pc * (co * co - si * si)
                    if rule == RULE_MNSC:
                        hit = sn >= thr or (thr_c > 0.0 and sn <= -thr_c)
                    elif rule == RULE_TRESCA:
                        hit = abs(tau) >= thr
                    else:
                        hit = sn * sn + 3.0 * tau * tau >= thr * thr
            mask[k] = hit
            if hit:
                row_hits += 1
        hits[i] = 1 if row_hits else 0
        count += row_hits
    return count


class TwoStageStressCriterion(FailureCriterion):
    """Node test on the correspondence stress, then a bond rule on the bonds of candidate nodes.

    Subclasses set ``rule`` (RULE_*), ``strength`` (the Params field of the node/bond threshold) and
    override ``strength_default(context)`` (its default from the material, or None; here material.sigma_t).
    """

    needs = frozenset({"stress"})
    rule: ClassVar[int] = RULE_MNSC
    strength: ClassVar[str | None] = "sigma_t"

    def strength_default(self, context) -> float | None:
        return context.material.sigma_t

    def resolve_compressive(self, material) -> float:
        """Compressive threshold (> 0) or 0 when compression is not checked."""
        return 0.0

    def bind(self, context):
        super().bind(context)
        mat = context.material
        thr = self.resolved_strength
        if thr is None:
            raise PdfailError(
                f"criterion {self.name!r}: parameter {self.strength} is required "
                f"(give params.{self.strength} or material.sigma_t)"
            )
        if not thr > 0:
            raise PdfailError(f"criterion {self.name!r}: parameter {self.strength} must be > 0, got {thr}")
        self.threshold = float(thr)
        self.threshold_c = float(self.resolve_compressive(mat))
        self.nu_zz = float(mat.nu) if mat.plane == "strain" else 0.0
        self.mode = BOND_STRESS[self.params.bond_stress]
        self._mask = np.zeros(context.n_bonds, bool)
        #: candidate flags (uint8 per node) of the last step, for diagnostics
        self.candidates = np.zeros(context.n_nodes, np.uint8)
        self._hits = np.zeros(context.n_nodes, np.uint8)  # rows with a marked bond, rewritten with the mask

    def propose(self, fields):
        st = fields.stencil
        sxx, syy, sxy = fields.stress
        # read-only views, as the solver passes them: one compiled kernel serves a run and a direct call alike
        ins = (fields.row_ptr, fields.col, fields.sid, fields.alive, st.xi_x, st.xi_y, st.length, sxx, syy, sxy)
        count = two_stage_kernel(
            self.rule,
            self.mode,
            self.threshold,
            self.threshold_c,
            self.nu_zz,
            *(readonly(a) for a in ins),
            readonly(fields.stress_valid),
            self.candidates,
            self._mask,
            self._hits,
        )
        if not count:
            return None
        ks = bonds_of(np.flatnonzero(self._hits), fields.row_ptr)[0]  # the rows that hold a marked bond
        return ks[self._mask[ks]]

    def state(self):
        """Last step's candidate flags and the reused mask (the kernel rewrites the candidates' rows)."""
        return {"candidates": self.candidates.copy(), "mask": self._mask.copy()}

    def restore(self, state):
        self.candidates[:] = state["candidates"]
        self._mask[:] = state["mask"]

    def describe(self):
        out = {**self.params.model_dump(), f"{self.strength}_resolved": getattr(self, "threshold", None)}
        if getattr(self, "threshold_c", 0.0):
            out["sigma_c_resolved"] = self.threshold_c
        return out


class MNSCParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    sigma_t: PositiveFinite | None = Field(None, description="tensile strength, Pa (default: material.sigma_t)")
    sigma_c: PositiveFinite | None = Field(
        None, description="compressive strength (magnitude), Pa (default: material.sigma_c; none: no compressive check)"
    )
    bond_stress: BondStress = Field(
        "family", description="stress used on a bond: the family node's (the paper's), the source node's, or their mean"
    )
    compression: Flag = Field(True, description="also break bonds by the compressive check (false: tension only)")


class MNSC(TwoStageStressCriterion):
    """Paper §3: candidate nodes by sigma_1 >= sigma_t (or sigma_2 <= -sigma_c), bonds by sigma_n (eq. 14).

    ``sigma_t``/``sigma_c`` default to the material's strengths; ``compression: false`` ignores sigma_c
    (the paper's tension-only runs).
    """

    name = "mnsc"
    summary = "paper's stress-tensor criterion: sigma_1 >= sigma_t at a node, then sigma_n along each bond (eq. 14)"
    Params = MNSCParams
    rule = RULE_MNSC
    strength = "sigma_t"

    def resolve_compressive(self, material):
        if not self.params.compression:
            return 0.0
        c = self.params.sigma_c if self.params.sigma_c is not None else material.sigma_c
        return float(c) if c else 0.0


@hookimpl
def pdfail_register_criteria(register):
    register(MNSC)
