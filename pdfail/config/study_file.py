"""The study file (YAML): cases x criteria x (delta, m) sweeps, as strict pydantic models. SI units.

Expansion into runs (case files resolved, criteria checked) is :mod:`pdfail.study.expand`.
"""

from __future__ import annotations

import itertools
from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, field_validator, model_validator

from ..model.discretization import MAX_JITTER
from .case_file import LoadObservableCfg, SolverCfg
from .reading import Strict
from .types import Finite, Flag, NonNegativeCount, PositiveCount, PositiveFinite, Vec2

#: Labels of cases and criteria (folder and table names).
LABEL_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$"

#: Metrics a study can rank criteria by (lower is better; kink angle errors are compared in magnitude).
RANK_METRICS = ("mean_deviation_mm", "hausdorff_mm", "kink_angle_error_deg")


class TheoryRefCfg(Strict):
    """A straight theory path from ``start_mm`` at ``angle_deg`` (e.g. a kink-angle prediction)."""

    start_mm: Vec2 = Field(description="start of the line (the crack tip) [x, y] in the case frame, mm")
    angle_deg: Finite = Field(description="direction, degrees counter-clockwise from +x in the case frame")
    length_mm: PositiveFinite = Field(description="length of the line, mm (the simulated path is compared over it)")
    source: str = Field(min_length=1, description="where the angle comes from (citation)")
    estimate: Flag = Field(False, description="true: an estimate, not a published value (labelled '(estimate)')")


class TimeOverride(Strict):
    """Replaces keys of the case's ``time`` (end_time replaces steps and the reverse)."""

    end_time: PositiveFinite | None = Field(None, description="simulated time, s")
    steps: PositiveCount | None = Field(None, description="number of time steps")
    dt: PositiveFinite | None = Field(None, description="time step, s")
    safety: Finite | None = Field(None, gt=0.0, le=1.0, description="factor (0, 1] on the stable time step")


class ResolutionOverride(Strict):
    """Replaces the case's base resolution (m replaces dx and the reverse)."""

    horizon: PositiveFinite | None = Field(None, description="horizon delta, m")
    m: PositiveFinite | None = Field(None, description="m-ratio delta/dx, dimensionless")
    dx: PositiveFinite | None = Field(None, description="grid spacing, m")


def _reference_kind(value: Any) -> str:
    if isinstance(value, dict):
        return "theory"
    if isinstance(value, bool):
        return "none"
    return "file"


#: A reference YAML path or name, an inline theory line, or false (no reference).
ReferenceEntry = Annotated[
    Annotated[str, Tag("file")] | Annotated[TheoryRefCfg, Tag("theory")] | Annotated[Literal[False], Tag("none")],
    Discriminator(_reference_kind),
]


class CaseEntry(Strict):
    """One case: exactly one of ``case`` (a name in the case folders), ``file`` or ``inline``."""

    case: str | None = Field(None, description="a case name, found as <name>.yaml in the case folders")
    file: str | None = Field(None, description="a case file, relative to the study file's folder")
    inline: dict[str, Any] | None = Field(None, description="a whole case (the keys of a case file)")
    label: str | None = Field(None, pattern=LABEL_PATTERN, description="folder/table name (default: the case name)")
    reference: ReferenceEntry | None = Field(
        None,
        description="reference YAML path (relative to the study file) or a reference's name (the study's "
        "references/ folder, then the shipped ones: pdfail references), an inline theory line, or false; "
        "default: references/<case name>.yaml or references/<case name>_*.yaml",
    )
    time: TimeOverride | None = Field(None, description="overrides of the case's time keys")
    discretization: ResolutionOverride | None = Field(None, description="the case's base (delta, m)")
    sweeps: list[SweepCfg] | None = Field(None, description="replaces the study-level sweeps for this case")
    load: LoadObservableCfg | None = Field(
        None,
        description=(
            "set and component of the load-displacement curve (peak_force_N); replaces the case's output.load"
        ),
    )
    analysis_time: PositiveFinite | None = Field(
        None, description=("s; the crack path is analysed at the damage snapshot nearest this time instead of the end")
    )

    @model_validator(mode="after")
    def _one_source(self):
        if sum(x is not None for x in (self.case, self.file, self.inline)) != 1:
            raise ValueError("give exactly one of case, file and inline")
        return self


class CriterionEntry(Strict):
    """A criterion compared in the study, with its parameters (the same for every case)."""

    name: str = Field(description="registered criterion name (pdfail criteria)")
    label: str | None = Field(None, pattern=LABEL_PATTERN, description="unique label (default: the name)")
    params: dict[str, Any] = Field(
        default_factory=dict, description="the criterion's parameters, applied to every case of the study"
    )


class DeltaSweep(Strict):
    """delta-convergence at fixed m: absolute horizons, or factors of the case's horizon."""

    type: Literal["delta"] = Field(description="sweep kind")
    horizon: list[PositiveFinite] | None = Field(None, min_length=1, description="horizons delta, m")
    scale: list[PositiveFinite] | None = Field(
        None, min_length=1, description="factors on the case's horizon, dimensionless"
    )
    m: PositiveFinite | None = Field(None, description="fixed m-ratio (default: the case's)")

    @model_validator(mode="after")
    def _one_of(self):
        if (self.horizon is None) == (self.scale is None):
            raise ValueError("give exactly one of horizon and scale")
        return self


class MSweep(Strict):
    """m-convergence at fixed delta."""

    type: Literal["m"] = Field(description="sweep kind")
    m: list[PositiveFinite] = Field(min_length=1, description="m-ratios delta/dx, dimensionless")
    horizon: PositiveFinite | None = Field(None, description="fixed delta, m (default: the case's)")


#: Fewest levels of a delta_m sweep: three give an observed order of convergence.
MIN_DELTA_M_LEVELS = 3


class DeltaMSweep(Strict):
    """Refinement of delta and m together: dx = delta / m falls from level to level (docs/metrics.md)."""

    type: Literal["delta_m"] = Field(description="sweep kind")
    levels: list[tuple[PositiveFinite, PositiveFinite]] = Field(
        description="[delta (m), m] per level, coarse to fine: at least 3, delta strictly falling, m strictly rising",
        json_schema_extra={"minItems": MIN_DELTA_M_LEVELS},
    )

    @field_validator("levels")
    @classmethod
    def _refining(cls, v: list[tuple[float, float]]) -> list[tuple[float, float]]:
        if len(v) < MIN_DELTA_M_LEVELS:
            raise ValueError(f"give at least {MIN_DELTA_M_LEVELS} levels (an observed order needs three), not {len(v)}")
        for k, ((h0, m0), (h1, m1)) in enumerate(itertools.pairwise(v), start=1):
            if not h1 < h0:
                raise ValueError(f"delta must fall strictly from level to level (levels.{k}: {h1:g} m after {h0:g} m)")
            if not m1 > m0:
                raise ValueError(f"m must rise strictly from level to level (levels.{k}: {m1:g} after {m0:g})")
        return v


class ResolutionPoint(Strict):
    """One (delta, m) pair."""

    horizon: PositiveFinite = Field(description="horizon delta, m")
    m: PositiveFinite = Field(description="m-ratio delta/dx, dimensionless")


class ExplicitSweep(Strict):
    """A list of (delta, m) pairs."""

    type: Literal["explicit"] = Field(description="sweep kind")
    points: list[ResolutionPoint] = Field(min_length=1, description="the (horizon, m) pairs")


class RotationSweep(Strict):
    """The specimen turned inside the lattice: every case of the sweep is run at each angle (docs/formats.md)."""

    type: Literal["rotation"] = Field(description="sweep kind")
    angles_deg: list[Finite] = Field(
        min_length=1, description="rotations of the specimen, degrees counter-clockwise (0 = the case as written)"
    )
    center: Vec2 | None = Field(
        None, description="centre of rotation [x, y], m (default: the centre of the body's bounding box)"
    )

    @field_validator("angles_deg")
    @classmethod
    def _distinct(cls, v: list[float]) -> list[float]:
        if len({round(a % 360.0, 9) for a in v}) != len(v):
            raise ValueError("repeats an angle (modulo 360)")
        return v


SweepCfg = Annotated[DeltaSweep | MSweep | DeltaMSweep | ExplicitSweep | RotationSweep, Field(discriminator="type")]
CaseEntry.model_rebuild()


class OutputsCfg(Strict):
    """Figures, the damage threshold of the crack path and the ranking of criteria."""

    overlay: Flag = Field(True, description="draw each case's paths over its reference (overlay.png)")
    damage_maps: Flag = Field(True, description="draw the final damage of each run")
    convergence: Flag = Field(True, description="draw metrics against delta and m when the study sweeps them")
    load_displacement: Flag = Field(True, description="<case>/load_displacement.png: every criterion's curve")
    damage_evolution: Flag = Field(True, description="runs/<run_id>/damage_evolution.png: a strip of snapshots")
    threshold: Finite = Field(
        0.35, gt=0.0, lt=1.0, description="damage level (0, 1) above which a node is on the crack path, dimensionless"
    )
    rank_by: list[Literal[RANK_METRICS]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["mean_deviation_mm", "hausdorff_mm", "kink_angle_error_deg"],
        min_length=1,
        description="metrics that rank the criteria: the first metric finite for some criterion picks the best",
    )
    dpi: PositiveCount = Field(100, description="resolution of the PNG figures, dots per inch")
    figsize_in: tuple[PositiveFinite, PositiveFinite] = Field(
        (8.0, 6.0), description="figure size [width, height], inches"
    )


def _case_kind(value: Any) -> str:
    return "name" if isinstance(value, str) else "entry"


#: A case name, or a mapping with case/file/inline and overrides.
CaseItem = Annotated[Annotated[str, Tag("name")] | Annotated[CaseEntry, Tag("entry")], Discriminator(_case_kind)]


#: Units of a calibration target, per observable, and their factor to SI (N, s).
TARGET_UNITS = {"peak_force": {"N": 1.0, "kN": 1e3}, "initiation_time": {"s": 1.0, "ms": 1e-3, "us": 1e-6}}


class CalibrationTargetCfg(Strict):
    """The value the observable must reach: a number, its unit and where it comes from."""

    value: PositiveFinite = Field(description="target value of the observable, in ``unit``")
    unit: Literal["N", "kN", "s", "ms", "us"] = Field(description="N or kN (peak_force); s, ms or us (initiation_time)")
    source: str = Field(min_length=1, description="where the target comes from (formula, K_Ic and citation)")


class CalibrateCfg(Strict):
    """Fit every criterion's declared strength, at each (delta, m) of the study, on one mode-I case."""

    case: CaseItem = Field(description="the calibration case: a name or a case entry (case/file/inline)")
    cases: list[str] | None = Field(
        None,
        min_length=1,
        description=(
            "the study's cases (labels) whose runs use this calibration (default: every case; required when "
            "calibrate is a list, one entry per material)"
        ),
    )
    observable: Literal["peak_force", "initiation_time"] = Field(
        description=(
            "peak_force: max |F| of a node set along a component (history.csv); initiation_time: time of the "
            "first broken bond (history.csv broken_pairs)"
        )
    )
    load: LoadObservableCfg | None = Field(
        None, description="set and component of the peak force (default: the case's load observable)"
    )
    target: CalibrationTargetCfg = Field(description="the target value, its unit and source")
    factor: Finite = Field(
        1.5,
        gt=1.0,
        le=100.0,
        description=(
            "the step on the strength (multiplied or divided by it) when a run gives no distance: no failure, a "
            "peak still rising at the end (at least this step), or more than e^5 off; dimensionless (> 1)"
        ),
    )
    initial: dict[str, PositiveFinite] = Field(
        default_factory=dict,
        description=(
            "first guess of the strength per criterion label (default: the criterion's own value on the case)"
        ),
    )
    tolerance: Finite = Field(0.02, gt=0.0, lt=1.0, description="relative tolerance on the observable, dimensionless")
    max_runs: PositiveCount = Field(12, le=100, description="most calibration runs per criterion and resolution")

    @model_validator(mode="after")
    def _unit_fits(self):
        units = TARGET_UNITS[self.observable]
        if self.target.unit not in units:
            raise ValueError(
                f"target.unit {self.target.unit!r} is not a unit of {self.observable} ({', '.join(units)})"
            )
        if self.load is not None and self.observable != "peak_force":
            raise ValueError("load is only for observable peak_force")
        return self

    @property
    def target_si(self) -> float:
        return self.target.value * TARGET_UNITS[self.observable][self.target.unit]


#: Default node jitter of a band, a fraction of dx: well below the 0.5 that keeps a node in its cell, so the
#: members perturb the lattice's directions without coarsening it (docs/formats.md, band).
BAND_JITTER = 0.1


class BandJitterCfg(Strict):
    """The band's jittered members: the nodes moved off the grid, one member per seed."""

    amplitude: PositiveFinite = Field(
        BAND_JITTER, lt=MAX_JITTER, description="largest displacement of a node, a fraction of dx in (0, 0.5)"
    )
    seeds: list[NonNegativeCount] = Field(
        default_factory=lambda: [1, 2, 3], min_length=1, description="one jittered member per seed"
    )

    @field_validator("seeds")
    @classmethod
    def _distinct(cls, v: list[int]) -> list[int]:
        if len(set(v)) != len(v):
            raise ValueError("repeats a seed")
        return v


class BandCfg(Strict):
    """Extra runs of every (case, criterion) that perturb only the discretisation: the spread of their metrics
    is the band a difference between criteria must exceed (docs/formats.md, band)."""

    rotations_deg: list[Finite] = Field(
        default_factory=lambda: [0.0, 15.0, 30.0],
        description="the specimen turned inside the lattice, degrees counter-clockwise in [0, 90) (0: the case "
        "itself; [0, 45] spans the square lattice's distinct orientations); [] for none",
    )
    center: Vec2 | None = Field(
        None, description="centre of rotation [x, y], m (default: the centre of the body's bounding box)"
    )
    jitter: BandJitterCfg | None = Field(
        BandJitterCfg(), description="the nodes moved off the grid, one member per seed (null: none)"
    )
    solvers: list[SolverCfg] = Field(
        default_factory=list,
        description="other solvers (case-file solver mappings, e.g. {type: adr, load_steps: 50}) for "
        "quasi-static cases: one member per entry unlike the case's own solver",
    )

    @field_validator("rotations_deg")
    @classmethod
    def _angles(cls, v: list[float]) -> list[float]:
        if any(not 0.0 <= a < 90.0 for a in v):
            raise ValueError("angles must be in [0, 90) degrees")
        if len({round(a, 9) for a in v}) != len(v):
            raise ValueError("repeats an angle")
        return v

    @field_validator("solvers")
    @classmethod
    def _one_per_type(cls, v: list[Any]) -> list[Any]:
        if len({s.type for s in v}) != len(v):
            raise ValueError("repeats a solver type")
        return v


class StudyCfg(Strict):
    """Cases x criteria x (delta, m): what runs, and what the report shows."""

    name: str = Field(pattern=LABEL_PATTERN, description="study name (letters, digits, _ . + -)")
    description: str = Field("", description="shown at the top of report.md")
    case_dirs: list[str] = Field(
        default_factory=list, description="extra folders searched for case names, relative to the study file"
    )
    cases: list[CaseItem] = Field(description="the cases: names, or mappings with case/file/inline")
    criteria: list[CriterionEntry] = Field(description="the criteria compared")
    base_resolution: Flag = Field(True, description="also run each case at its own (delta, m)")
    sweeps: list[SweepCfg] = Field(default_factory=list, description="resolution sweeps applied to every case")
    outputs: OutputsCfg = Field(OutputsCfg(), description="figures, threshold and ranking")
    calibrate: CalibrateCfg | list[CalibrateCfg] | None = Field(
        None,
        description=(
            "fit each criterion's strength on a mode-I case before the runs: one entry, or a list of entries "
            "each naming its cases (one mode-I case per material); default: no calibration"
        ),
    )
    band: BandCfg | None = Field(
        None,
        description="extra runs of every case and criterion on a turned or jittered lattice (or another "
        "solver), giving each metric a band (bands.csv, verdicts.csv); default: none",
    )

    @property
    def calibrations(self) -> list[CalibrateCfg]:
        """The calibration entries as a list (empty without ``calibrate:``)."""
        if self.calibrate is None:
            return []
        return self.calibrate if isinstance(self.calibrate, list) else [self.calibrate]
