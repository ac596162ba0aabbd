"""The case file (YAML): strict pydantic models, validated once at the edge. SI units throughout.

Every model forbids unknown keys; values use the strict types of :mod:`pdfail.config.types` (no booleans or
strings as numbers, every float finite); errors become one-line ``file: field.path: message`` errors. Every
field carries a description (with its unit): ``pdfail schema case`` prints the JSON Schema, docs/formats.md
documents each key.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, SerializerFunctionWrapHandler, ValidationError, model_serializer, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from ..errors import ConfigError
from ..model.discretization import MAX_JITTER
from ..model.materials import Material
from .geometry_file import (
    NodeSetCfg,
    SegmentCfg,
    ShapeCfg,
)
from .reading import Strict, field_error, format_validation_error, read_yaml, validate_mapping
from .types import (
    Finite,
    Flag,
    Line,
    Name,
    NonNegativeCount,
    NonNegativeFinite,
    PositiveCount,
    PositiveFinite,
    Vec2,
)

#: Smallest and largest thickness accepted (m): beyond them node volumes under- or overflow in double precision.
THICKNESS_RANGE = (1e-9, 1e3)
#: Largest Young's modulus accepted (Pa; diamond is about 1.2e12).
E_MAX = 1e14
#: Poisson's ratios accepted: NU_MIN <= nu < 0.5 in plane stress, NU_MIN <= nu <= NU_MAX_PLANE_STRAIN in plane
#: strain. Within them the stable step of Model.stable_dt (a bond-based estimate, independent of nu) is below
#: 2/omega_max of the LPS model by 7 % or more for every m >= 1 and influence function (measured with the
#: largest eigenvalue of the force operator, docs/formats.md "material"); outside them it is not (at nu = -0.5
#: or, in plane strain, nu = 0.45 the estimate is up to 5 % too large, at nu = 0.4999999 about 500 times).
NU_MIN = -0.1
NU_MAX_PLANE_STRAIN = 0.4
#: Most time steps (explicit solver) or load steps (adr solver) a run may take.
MAX_STEPS = 100_000_000


# ---------------------------------------------------------------- material
class MaterialCfg(Strict):
    """Isotropic linear elastic material with optional strengths (the criteria's defaults)."""

    E: PositiveFinite = Field(le=E_MAX, description="Young's modulus, Pa")
    nu: Finite = Field(
        ge=NU_MIN,
        lt=0.5,
        description=f"Poisson's ratio, dimensionless: {NU_MIN} <= nu < 0.5 in plane stress, "
        f"<= {NU_MAX_PLANE_STRAIN} in plane strain (where the stable time step estimate holds)",
    )
    rho: PositiveFinite = Field(description="mass density, kg/m^3")
    plane: Literal["stress", "strain"] = Field("stress", description="2D idealisation: plane stress or plane strain")
    G0: PositiveFinite | None = Field(
        None, description="mode-I fracture energy, J/m^2 (default of critical_stretch and energy)"
    )
    sigma_t: PositiveFinite | None = Field(
        None, description="tensile strength, Pa (default of mnsc, mises; tresca uses sigma_t/2)"
    )
    sigma_c: PositiveFinite | None = Field(
        None, description="compressive strength (magnitude), Pa (mnsc's compressive check)"
    )

    @model_validator(mode="after")
    def _nu_of_plane(self):
        if self.plane == "strain" and self.nu > NU_MAX_PLANE_STRAIN:
            raise field_error(
                "MaterialCfg",
                "nu",
                f"must be at most {NU_MAX_PLANE_STRAIN} in plane strain, not {self.nu!r}: above it the LPS bulk "
                "stiffness outgrows the stable time step estimate (docs/formats.md)",
                self.nu,
            )
        return self

    def to_material(self) -> Material:
        return Material(self.E, self.nu, self.rho, self.plane, self.G0, self.sigma_t, self.sigma_c)


# ---------------------------------------------------------------- discretisation
class JitterCfg(Strict):
    """Nodes moved off the grid by a random vector each (pdfail.model.discretization.jitter_nodes)."""

    amplitude: NonNegativeFinite = Field(
        lt=MAX_JITTER,
        description="largest displacement of a node from its cell centre, a fraction of dx in [0, 0.5) "
        "(uniform over the disc of that radius; 0: the grid)",
    )
    seed: NonNegativeCount = Field(0, description="seed of the random displacements (the same seed, the same nodes)")


class DiscretizationCfg(Strict):
    """The uniform grid and the horizon."""

    horizon: PositiveFinite = Field(description="horizon delta, m")
    m: Finite | None = Field(None, description="m-ratio delta/dx, dimensionless (give m or dx)")
    dx: Finite | None = Field(None, description="grid spacing, m (give m or dx)")
    influence: Literal["one", "inverse_length"] = Field(
        "one", description="influence function omega(|xi|): 1, or delta/|xi|"
    )
    volume_correction: Literal["none", "partial_area"] = Field(
        "partial_area", description="partial-area volume of the bonds near the horizon's edge, or none"
    )
    surface_correction: Flag = Field(False, description="scale bond stiffness near free surfaces (true/false)")
    jitter: JitterCfg | None = Field(
        None, description="move each node off its cell centre by a random vector (none: nodes on the grid)"
    )

    @model_serializer(mode="wrap")
    def _without_absent_jitter(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """No ``jitter`` key without jitter: resolved configs and config hashes stay as before the key existed."""
        data = handler(self)
        if self.jitter is None and isinstance(data, dict):
            data.pop("jitter", None)
        return data

    @model_validator(mode="after")
    def _one_of(self):
        if (self.m is None) == (self.dx is None):
            raise ValueError("give exactly one of m and dx")
        if self.dx is not None and not self.dx > 0:
            raise ValueError("dx must be > 0")
        if self.m is not None and not self.m > 0:
            raise ValueError("m must be > 0")
        if self.spacing > self.horizon * (1 + 1e-12):
            raise ValueError(f"horizon {self.horizon} is smaller than dx {self.spacing}: m-ratio must be >= 1")
        return self

    @property
    def spacing(self) -> float:
        if self.dx is not None:
            return self.dx
        assert self.m is not None  # the validator requires exactly one of m and dx
        return self.horizon / self.m

    @property
    def m_ratio(self) -> float:
        return self.horizon / self.spacing

    def at(self, horizon: float, m: float, *, file: str | None = None) -> DiscretizationCfg:
        """This discretisation at horizon ``horizon`` and m-ratio ``m`` (dx follows), validated; an error names
        the field under ``discretization``, as :func:`parse_case` would."""
        data = {**self.model_dump(mode="json"), "horizon": horizon, "m": m, "dx": None}
        try:
            return DiscretizationCfg.model_validate(data)
        except ValidationError as exc:
            field, msg = format_validation_error(exc, data)
            raise ConfigError(msg, file=file, field=".".join(filter(None, ("discretization", field)))) from None


# ---------------------------------------------------------------- loads and supports
class TimeFunctionCfg(Strict):
    """f(t), the factor of a prescribed value: constant 1, a linear ramp to 1, or a table."""

    type: Literal["constant", "ramp", "table"] = Field(
        "constant", description="constant (f = 1), ramp (f = min(t/t_ramp, 1)) or table (piecewise linear)"
    )
    t_ramp: PositiveFinite | None = Field(None, description="ramp duration, s (type ramp)")
    points: list[Vec2] | None = Field(
        None,
        description="[[t, f], ...] with increasing t, s and dimensionless (type table; held constant beyond its ends)",
    )

    @model_validator(mode="after")
    def _complete(self):
        if self.type == "ramp" and self.t_ramp is None:
            raise ValueError("a ramp needs t_ramp")
        if self.type == "table":
            if not self.points or len(self.points) < 2:
                raise ValueError("a table needs at least 2 points [t, f]")
            ts = [p[0] for p in self.points]
            if any(b <= a for a, b in itertools.pairwise(ts)):
                raise ValueError("table times must increase")
        return self


Component = Literal["x", "y", "both"]


def _check_direction(cfg):
    if cfg.component == "along":
        if cfg.direction_deg is None:
            raise ValueError("component: along needs direction_deg (the direction of the prescribed component)")
    elif cfg.direction_deg is not None and cfg.component != "both":
        raise ValueError(
            "direction_deg needs component: both (it sets value cos, value sin on x and y) or, on a boundary "
            "condition, component: along"
        )
    return cfg


class TimedSetCfg(Strict):
    """A value on one component of a node set, scaled by a time function (base of prescribed motions and loads)."""

    set: str = Field(description="name of a node set (node_sets)")
    component: Component = Field(description="x, y or both")
    direction_deg: Finite | None = Field(
        None,
        description="with component both: the vector value (cos, sin) of "
        "this direction, degrees counter-clockwise from +x "
        "(default: value on each component)",
    )
    function: TimeFunctionCfg = Field(TimeFunctionCfg(), description="time function f(t) (default: constant 1)")

    _direction = model_validator(mode="after")(_check_direction)


class MotionBC(TimedSetCfg):
    """Prescribed velocity or displacement of a component of a node set."""

    type: Literal["velocity", "displacement"] = Field(description="what is prescribed")
    component: Literal["x", "y", "both", "along"] = Field(  # type: ignore[assignment]  # a motion also goes along
        description="x, y, both, or along: the component along direction_deg alone (the perpendicular one free)"
    )
    value: Finite = Field(description="m/s (velocity) or m (displacement), times function(t)")


class FixedBC(Strict):
    """Both displacement components of a node set held at zero."""

    type: Literal["fixed"] = Field(description="boundary condition kind")
    set: str = Field(description="name of a node set (node_sets)")


class RollerBC(Strict):
    """One displacement component of a node set held at zero (x, y, or along any direction), the other free."""

    type: Literal["roller"] = Field(description="boundary condition kind")
    set: str = Field(description="name of a node set (node_sets)")
    component: Literal["x", "y", "along"] = Field(
        description="the constrained component: x, y, or along direction_deg (the support's normal)"
    )
    direction_deg: Finite | None = Field(
        None, description="with component along: the constrained direction, degrees counter-clockwise from +x"
    )

    _direction = model_validator(mode="after")(_check_direction)

    @model_serializer(mode="wrap")
    def _without_absent_direction(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """No ``direction_deg`` key on x or y: resolved configs and config hashes stay as before the key existed."""
        data = handler(self)
        if self.direction_deg is None and isinstance(data, dict):
            data.pop("direction_deg", None)
        return data


BoundaryConditionCfg = Annotated[MotionBC | FixedBC | RollerBC, Field(discriminator="type")]


class BodyForceLoad(TimedSetCfg):
    """A body-force density on a node set."""

    type: Literal["body_force"] = Field(description="load kind")
    value: Finite = Field(description="body-force density, N/m^3, times function(t)")


class TractionLoad(TimedSetCfg):
    """An edge traction carried by the nodes of a set (b = t / (layers dx))."""

    type: Literal["traction"] = Field(description="load kind")
    value: Finite = Field(description="traction on the edge carried by the set, Pa, times function(t)")
    layers: PositiveCount = Field(1, description="rows of nodes in the set that share the traction")


LoadCfg = Annotated[BodyForceLoad | TractionLoad, Field(discriminator="type")]


class InitialVelocityCfg(Strict):
    """A velocity given to a node set at t = 0."""

    type: Literal["velocity"] = Field("velocity", description="initial condition kind")
    set: str = Field(description="name of a node set (node_sets)")
    component: Component = Field(description="x, y or both")
    value: Finite = Field(description="initial velocity, m/s")
    direction_deg: Finite | None = Field(
        None,
        description="with component both: the velocity value (cos, sin) of "
        "this direction, degrees counter-clockwise from +x",
    )

    _direction = model_validator(mode="after")(_check_direction)


# ---------------------------------------------------------------- run control
class StopCfg(Strict):
    """Rules that end a run before ``end_time`` once the fracture is over, checked at the history.csv rows (the
    end time stays an upper bound; pdfail.execution.stop_rule)."""

    after_peak_quiet: PositiveFinite | None = Field(
        None,
        description="stop when no bond has broken for this long after the peak of the load observable's force and "
        "the force has dropped below drop_fraction x its peak, s",
    )
    drop_fraction: Finite = Field(
        0.5,
        gt=0.0,
        lt=1.0,
        description="with after_peak_quiet or after_peak_drop: the force must be below this fraction of its peak, "
        "dimensionless",
    )
    after_peak_drop: Flag = Field(
        False,
        description="stop as soon as the load observable's force has dropped below drop_fraction x its peak with "
        "more bonds broken than at the peak (a running crack; true/false)",
    )
    crack_reaches_boundary: Flag = Field(
        False,
        description="stop when the damaged zone (damage >= 0.35) connected to a pre-crack reaches a node within "
        "one dx of the body's outline away from the pre-cracks (true/false)",
    )
    crack_quiet: PositiveFinite | None = Field(
        None,
        description="stop when a crack has grown from a pre-crack and the damaged zone (damage >= 0.35) "
        "connected to a pre-crack has not grown for this long since the later of the force's peak and its last "
        "growth (an arrested crack; damage elsewhere does not count), s",
    )
    every_tip_reaches_boundary: Flag = Field(
        False,
        description="stop when the damaged zone grown from every pre-crack tip inside the body reaches a node "
        "within one dx of the outline or next to a no_fail node, away from the pre-cracks "
        "(true/false)",
    )

    @model_validator(mode="after")
    def _some_rule(self):
        rules = (self.after_peak_quiet, self.crack_quiet)
        flags = (self.after_peak_drop, self.crack_reaches_boundary, self.every_tip_reaches_boundary)
        if all(r is None for r in rules) and not any(flags):
            raise ValueError(
                "give after_peak_quiet, after_peak_drop: true, crack_reaches_boundary: true, crack_quiet or "
                "every_tip_reaches_boundary: true (or leave stop out)"
            )
        if self.after_peak_quiet is None and not self.after_peak_drop and "drop_fraction" in self.model_fields_set:
            raise field_error(
                "StopCfg", "drop_fraction", "needs after_peak_quiet or after_peak_drop", self.drop_fraction
            )
        return self

    @model_serializer(mode="wrap")
    def _without_absent_drop(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """No ``after_peak_drop``, ``crack_quiet`` or ``every_tip_reaches_boundary`` key when it is off (a stop
        block's resolved config and config hash stay as before the rule existed), and no ``drop_fraction`` when no
        rule reads it (the dump parses again)."""
        data = handler(self)
        if isinstance(data, dict) and self.crack_quiet is None:
            data.pop("crack_quiet", None)
        if isinstance(data, dict) and not self.every_tip_reaches_boundary:
            data.pop("every_tip_reaches_boundary", None)
        if isinstance(data, dict) and not self.after_peak_drop:
            data.pop("after_peak_drop", None)
            if self.after_peak_quiet is None:
                data.pop("drop_fraction", None)
        return data


class TimeCfg(Strict):
    """Run length and time step (explicit velocity Verlet)."""

    end_time: PositiveFinite | None = Field(None, description="simulated time, s (give end_time or steps)")
    steps: PositiveCount | None = Field(
        None, le=MAX_STEPS, description=f"number of time steps, at most {MAX_STEPS:,} (give end_time or steps)"
    )
    dt: PositiveFinite | None = Field(None, description="time step, s; default: safety x the stable estimate")
    safety: Finite = Field(0.8, gt=0.0, le=1.0, description="factor (0, 1] on the stable time step estimate")
    allow_unstable_dt: Flag = Field(False, description="accept a dt above the stable estimate (true/false)")
    stop: StopCfg | None = Field(
        None, description="end the run early once the fracture is over (none: run to end_time or steps)"
    )

    @model_validator(mode="after")
    def _one_of(self):
        if (self.end_time is None) == (self.steps is None):
            raise ValueError("give exactly one of end_time and steps")
        return self

    @model_serializer(mode="wrap")
    def _without_absent_stop(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """No ``stop`` key when there is no stop block: a case's resolved config and config hash stay as
        before the block existed (run folders continue and match)."""
        data = handler(self)
        if self.stop is None and isinstance(data, dict):
            data.pop("stop", None)
        return data

    def step_count(self, dt: float) -> int:
        """``steps``, or the steps of size dt that reach ``end_time``."""
        if self.steps is not None:
            return self.steps
        assert self.end_time is not None  # the validator requires exactly one of end_time and steps
        return max(1, math.ceil(self.end_time / dt - 1e-9))


class CriterionCfg(Strict):
    """The failure criterion of the run (``pdfail criteria`` lists them with their parameters)."""

    name: str = Field(description="registered criterion name, e.g. critical_stretch, mnsc")
    params: dict[str, Any] = Field(
        default_factory=dict, description="the criterion's parameters (its own schema: pdfail criteria --json)"
    )


class LoadObservableCfg(Strict):
    """The load-displacement curve of a run: force and mean displacement of one node set along one axis."""

    set: str = Field(description="node set (its force and mean displacement in history.csv)")
    component: Literal["x", "y"] = Field(description="the axis of the force and the displacement")


class OutputCfg(Strict):
    """What the run folder keeps besides the final state."""

    snapshots: PositiveCount = Field(10, description="damage snapshots kept in result.npz (evenly spaced in steps)")
    fields: list[Literal["stress"]] = Field(default_factory=list, description="extra fields computed and saved: stress")
    checkpoint_every: PositiveCount | None = Field(
        None,
        description="write checkpoint.npz every this many steps (explicit solver) or converged load steps "
        "(adr solver), for pdfail run --restart; none: no checkpoint (docs/quasi-static.md)",
    )
    # history, load-displacement and ParaView output (docs/outputs.md)
    history: list[str] = Field(
        default_factory=list,
        description=("extra node sets in history.csv (sets with a boundary condition or a load are always there)"),
    )
    history_every: PositiveCount | None = Field(
        None, description=("steps between history.csv rows; default max(50, steps / 5000)")
    )
    load: LoadObservableCfg | None = Field(
        None,
        description=(
            "the set and component of the load-displacement curve (peak force in studies); default: the first "
            "boundary condition with a non-zero prescribed motion"
        ),
    )
    vtu: Flag | PositiveCount = Field(
        False,
        description=("ParaView output (vtu/ folder, result.pvd): true = a frame at every snapshot, N = at every N-th"),
    )


# ---------------------------------------------------------------- solver (docs/quasi-static.md)
class ExplicitSolverCfg(Strict):
    """Velocity-Verlet time integration of the dynamic problem (the default)."""

    type: Literal["explicit"] = Field("explicit", description="explicit dynamics over time.end_time (or steps)")


class ADRSolverCfg(Strict):
    """Quasi-static loading by adaptive dynamic relaxation (Kilic & Madenci 2010; pdfail.solver.relaxation)."""

    type: Literal["adr"] = Field(description="adaptive dynamic relaxation, displacement-controlled load steps")
    load_steps: PositiveCount = Field(
        le=MAX_STEPS,
        description="load steps N (dimensionless): step k holds the boundary motion of time k end_time / N",
    )
    tolerance: PositiveFinite = Field(
        1e-4,
        lt=1.0,
        description="converged when ||L + b|| over the free degrees of freedom <= tolerance x "
        "||external forces and reactions|| (dimensionless)",
    )
    max_iterations: PositiveCount = Field(
        100_000, description="ADR iterations allowed per equilibrium solve (dimensionless); more is an error"
    )
    max_reequilibrations: PositiveCount = Field(
        50, description="times one load step may break bonds and re-equilibrate (dimensionless)"
    )


SolverCfg = Annotated[ExplicitSolverCfg | ADRSolverCfg, Field(discriminator="type")]


class CaseCfg(Strict):
    """One simulation: body, material, grid, pre-cracks, loading, run length and criterion."""

    name: Name = Field(description="case name (table label): 1 to 200 printable characters (docs/formats.md)")
    description: Line = Field("", description="one line of printable text shown in listings")
    material: MaterialCfg = Field(description="the material")
    thickness: PositiveFinite = Field(
        ge=THICKNESS_RANGE[0], le=THICKNESS_RANGE[1], description="out-of-plane thickness h, m (node volume dx^2 h)"
    )
    body: ShapeCfg = Field(description="the body's shape (rectangle, circle, half_disc, polygon, union, difference)")
    discretization: DiscretizationCfg = Field(description="grid spacing and horizon")
    node_sets: dict[Name, NodeSetCfg] = Field(
        default_factory=dict, description="named node selections used by conditions and loads"
    )
    precracks: list[SegmentCfg] = Field(default_factory=list, description="straight pre-cracks (bonds cut at t = 0)")
    boundary_conditions: list[BoundaryConditionCfg] = Field(
        default_factory=list, description="prescribed motions and supports"
    )
    loads: list[LoadCfg] = Field(default_factory=list, description="body forces and edge tractions")
    initial_conditions: list[InitialVelocityCfg] = Field(default_factory=list, description="initial velocities")
    no_fail: list[str] = Field(
        default_factory=list, description="node sets whose bonds never break (grips, supports, load points)"
    )
    damping: NonNegativeFinite = Field(0.0, description="mass-proportional damping coefficient, 1/s")
    time: TimeCfg = Field(description="run length and time step")
    criterion: CriterionCfg | None = Field(None, description="failure criterion (none: elastic run)")
    output: OutputCfg = Field(OutputCfg(), description="snapshots and extra fields")
    solver: SolverCfg = Field(ExplicitSolverCfg(), description="explicit dynamics (default) or quasi-static adr")

    @model_validator(mode="after")
    def _stop_needs(self):
        stop = self.time.stop
        for key in ("after_peak_quiet", "after_peak_drop", "crack_quiet"):
            value = None if stop is None else getattr(stop, key)
            if value not in (None, False) and load_observable(self) is None:
                raise _stop_error(
                    key, "needs a load observable (output.load, a prescribed motion or a load on x or y)", value
                )
        for key in ("crack_reaches_boundary", "crack_quiet", "every_tip_reaches_boundary"):
            value = None if stop is None else getattr(stop, key)
            if value not in (None, False) and not self.precracks:
                raise _stop_error(key, "needs a pre-crack", value)
        return self


def _stop_error(key: str, message: str, value: Any) -> ValidationError:
    """A ValidationError naming ``time.stop.<key>`` (raised by a validator of the whole case)."""
    detail = InitErrorDetails(
        type=PydanticCustomError("value_error", "{message}", {"message": message}),
        loc=("time", "stop", key),
        input=value,
    )
    return ValidationError.from_exception_data("CaseCfg", [detail])


def parse_case(data: Any, *, file: str | None = None) -> CaseCfg:
    return validate_mapping(CaseCfg, data, file=file, what="case file")


def read_case_file(path: str | Path) -> CaseCfg:
    """Read and validate a case file; errors name the file and field."""
    return parse_case(read_yaml(path), file=str(path))


def load_observable(cfg: CaseCfg) -> tuple[str, str] | None:
    """(set, component) of a case's load-displacement curve: ``output.load``, else the first boundary condition
    with a non-zero prescribed motion on x or y, else the first load on x or y, else None."""
    if cfg.output.load is not None:
        return cfg.output.load.set, cfg.output.load.component
    for bc in cfg.boundary_conditions:
        if bc.type in ("velocity", "displacement") and bc.value != 0 and bc.component in ("x", "y"):
            return bc.set, bc.component
    for ld in cfg.loads:
        if ld.component in ("x", "y"):
            return ld.set, ld.component
    return None
