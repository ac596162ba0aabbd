"""The conformance kit for criterion plugins and its helpers, under their public name (docs/plugin-authors.md).

    from pdfail.testing import Case, CriterionConformance, Invalid

- :class:`CriterionConformance`, :class:`Case`, :class:`Invalid`: the pytest suite (:mod:`pdfail.criteria.conformance`);
- :func:`prescribed_run`, :func:`run_prescribed`, :func:`specimen`, :func:`displacement_field`, :data:`LOADINGS`,
  :class:`Recorder`: prescribed-displacement runs for an author's own tests (:mod:`pdfail.criteria.prescribed`);
- :func:`compare_implementations`: do two implementations break the same bonds (:mod:`pdfail.criteria.compare`).
"""

from .criteria.compare import Difference, compare_implementations
from .criteria.conformance import Case, CriterionConformance, Invalid, bare_material, bind_on, first_break
from .criteria.prescribed import (
    LOADINGS,
    MATERIAL,
    PrescribedMotion,
    Recorder,
    displacement_field,
    k_field,
    notch_tip,
    prescribed_run,
    run_prescribed,
    specimen,
)

__all__ = [
    "LOADINGS",
    "MATERIAL",
    "Case",
    "CriterionConformance",
    "Difference",
    "Invalid",
    "PrescribedMotion",
    "Recorder",
    "bare_material",
    "bind_on",
    "compare_implementations",
    "displacement_field",
    "first_break",
    "k_field",
    "notch_tip",
    "prescribed_run",
    "run_prescribed",
    "specimen",
]
