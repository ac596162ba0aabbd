"""pdfail: 2D ordinary state-based peridynamics (LPS) for comparing bond-failure criteria.

Public API for plugin authors: :data:`hookimpl`, :class:`FailureCriterion`, :class:`Fields`,
:class:`CriterionContext`, :func:`bonds_of`. For running: :func:`load_case`, :class:`Simulation`.
"""
from .criteria import FIELDS, CriterionContext, FailureCriterion, Fields, NoParams
from .discretization import bonds_of, source_nodes
from .errors import ConfigError, PdfailError, UnknownCriterion
from .hookspecs import hookimpl

__version__ = "0.1.0"

__all__ = [
    "FIELDS",
    "ConfigError",
    "CriterionContext",
    "FailureCriterion",
    "Fields",
    "NoParams",
    "PdfailError",
    "UnknownCriterion",
    "bonds_of",
    "hookimpl",
    "source_nodes",
    "__version__",
]
