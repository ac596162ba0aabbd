"""Critical-stretch criterion: a bond breaks when its stretch s = e/|xi| exceeds s0 (paper eq. 6).

s0 is given, or derived from G0 with the 2D state-based LPS formula of Madenci & Oterkus (2014),
s0 = sqrt(G0 / [(6 mu/pi + 16 (K2 - 2 mu)/(9 pi^2)) delta]) with K2 the 2D bulk modulus
(``formula: lps``, the default, matching pdfail's LPS material), or the bond-based
s0 = sqrt(4 pi G0 / (9 E delta)) (plane stress; ``formula: bond_based``). REFERENCE §5.
"""
from __future__ import annotations

from typing import Literal

import numba as nb
import numpy as np
from pydantic import BaseModel, ConfigDict, PositiveFloat

from pdfail import FailureCriterion, PdfailError, hookimpl
from pdfail.materials import critical_stretch_bond_based, critical_stretch_lps


class CriticalStretchParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    s0: PositiveFloat | None = None
    G0: PositiveFloat | None = None
    formula: Literal["lps", "bond_based"] = "lps"
    tension_only: bool = True


@nb.njit(parallel=True, cache=True)
def _over(stretch, s0, tension_only, mask):
    """mask[k] = s > s0 (or |s| > s0); one parallel pass, returns the count (paper eq. 6)."""
    count = 0
    for k in nb.prange(len(stretch)):
        s = stretch[k]
        hit = s > s0 if tension_only else abs(s) > s0
        mask[k] = hit
        if hit:
            count += 1
    return count


class CriticalStretch(FailureCriterion):
    """Break a bond when s > s0 (or |s| > s0 with ``tension_only: false``)."""

    name = "critical_stretch"
    summary = "bond breaks when its stretch exceeds s0 (s0 given or from G0, LPS formula)"
    Params = CriticalStretchParams
    needs = frozenset({"stretch"})

    def bind(self, context):
        super().bind(context)
        p = self.params
        if p.s0 is not None:
            self.s0 = float(p.s0)
        else:
            G0 = p.G0 or context.material.G0
            if G0 is None:
                raise PdfailError("criterion 'critical_stretch': give params.s0, params.G0 or material.G0")
            mat = context.material
            if p.formula == "lps":
                self.s0 = critical_stretch_lps(mat.E, mat.nu, G0, context.horizon, mat.plane)
            else:
                self.s0 = critical_stretch_bond_based(mat.E, G0, context.horizon, mat.plane)
        self._mask = np.zeros(context.n_bonds, bool)

    def propose(self, fields):
        # broken bonds carry stretch 0, so they are never proposed again
        n = _over(fields.stretch, np.float32(self.s0), self.params.tension_only, self._mask)
        return self._mask if n else None

    def describe(self):
        return {**self.params.model_dump(), "s0_resolved": getattr(self, "s0", None)}


@hookimpl
def pdfail_register_criteria(register):
    register(CriticalStretch)
