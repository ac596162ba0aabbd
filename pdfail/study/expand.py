"""A study file expanded into a flat list of runs: criteria x cases x (delta, m), validated once.

A study names its cases (by name, file or inline), its criteria (each with a label and parameters) and
its resolution sweeps; :func:`expand_study` checks everything that can be checked without running (case
files, criterion names and parameters, overridden discretisations, reference paths) and returns a
:class:`Study` whose ``runs`` are picklable :class:`RunSpec` objects. SI units, as in case files.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..analysis.run_analysis import ANALYSIS_VERSION
from ..config.case_file import CaseCfg, CriterionCfg, JitterCfg, load_observable
from ..config.reading import format_validation_error, read_yaml, validate_mapping
from ..config.study_file import LABEL_PATTERN, BandCfg, CaseEntry, CriterionEntry, StudyCfg
from ..criteria.registry import load_criteria
from ..errors import ConfigError, UnknownCriterion
from ..execution.build import check_solver
from ..execution.rotate import rotate_case, rotate_reference
from ..io.catalogue import resolve
from ..io.provenance import config_hash
from .calibration_plan import plan_calibration
from .case_entries import case_at, case_reference, default_case_dirs, dry_bind, resolve_case, with_load_observable
from .specs import RunSpec, Study, StudyCase, reference_label


def _points(sweeps: list, base: tuple[float, float], include_base: bool) -> list[tuple[float, float, str]]:
    pts: list[tuple[float, float, str]] = [(base[0], base[1], "base")] if include_base else []
    for s in sweeps:
        if s.type == "delta":
            hs = s.horizon if s.horizon is not None else [f * base[0] for f in s.scale]
            pts += [(h, s.m or base[1], "delta") for h in hs]
        elif s.type == "m":
            pts += [(s.horizon or base[0], m, "m") for m in s.m]
        elif s.type == "delta_m":
            pts += [(h, m, "delta_m") for h, m in s.levels]
        else:
            pts += [(p.horizon, p.m, "explicit") for p in s.points]
    merged: dict[tuple[float, float], tuple[float, float, list[str]]] = {}
    for h, m, tag in pts:
        key = (round(h, 12), round(m, 9))
        if key not in merged:
            merged[key] = (h, m, [])
        if tag not in merged[key][2]:
            merged[key][2].append(tag)
    return [(h, m, ";".join(tags)) for h, m, tags in merged.values()]


MAX_RUN_ID_BYTES = 200  # a run's folder name: under the 255 bytes most file systems allow


def run_id(case: str, label: str, horizon: float, m: float) -> str:
    """``<case>__<label>__d<delta in mm>_m<m>``, e.g. ``dlsp_a30__mnsc__d4mm_m4``."""
    return f"{case}__{label}__d{horizon * 1e3:.6g}mm_m{m:.6g}"


def _analysis_hash(reference: Any, threshold: float, sc: StudyCase | None = None) -> str:
    ref = None
    if reference is not None:
        pts = getattr(reference, "points_mm", None)
        fd = getattr(reference, "force_displacement", None)
        ref = {
            "kind": reference_label(reference),
            "kink": getattr(reference, "kink_angle_deg", None),
            "points": None if pts is None else [[float(a) for a in p] for p in pts],
            "peak_force_N": None if fd is None else fd.peak_force_N,
            "notch": getattr(reference, "notch_direction_deg", None),
            "specimens": {k: v.tolist() for k, v in getattr(reference, "specimens", {}).items()},
            "initiation": getattr(reference, "initiation_angles_deg", {}),
        }
    extra = {} if sc is None else {"load": sc.load, "analysis_time": sc.analysis_time}
    return config_hash({"threshold": threshold, "reference": ref, "analysis_version": ANALYSIS_VERSION, **extra})


def parse_study(data: Any, *, file: str) -> StudyCfg:
    return validate_mapping(StudyCfg, data, file=file, what="study file")


def _criteria(cfg: StudyCfg, registry: dict, file: str) -> list[tuple[CriterionEntry, str]]:
    """(entry, unique label) of every criterion; unknown names and bad params are errors naming the entry."""
    crits: list[tuple[CriterionEntry, str]] = []
    for j, ce in enumerate(cfg.criteria):
        if ce.name not in registry:
            missing = (
                registry.missing(ce.name) if hasattr(registry, "missing") else UnknownCriterion(ce.name, list(registry))
            )
            raise ConfigError(str(missing), file=file, field=f"criteria.{j}.name")
        registry[ce.name].parse_params(ce.params, file=file, field=f"criteria.{j}.params")
        label = ce.label or ce.name
        if label in (lab for _, lab in crits):
            raise ConfigError(
                f"duplicate criterion label {label!r}: give each entry its own label",
                file=file,
                field=f"criteria.{j}.label",
            )
        crits.append((ce, label))
    return crits


def _case_runs(study: StudyCfg, sc: StudyCase, i: int, points: list, crits, registry, file: str) -> list[RunSpec]:
    """The runs of one case: its resolutions ``points`` ((delta, m, sweep tag)) x the study's criteria, each
    resolved and dry-bound."""
    runs: list[RunSpec] = []
    ahash = _analysis_hash(sc.reference, study.outputs.threshold, sc)
    for h, m, tag in points:
        for j, (ce, clabel) in enumerate(crits):
            criterion = CriterionCfg(name=ce.name, params=ce.params)
            try:
                rcfg = case_at(sc.cfg, sc.shape, h, m, criterion, file=sc.file)
            except ConfigError as exc:
                raise ConfigError(f"{exc} (cases.{i} at horizon {h:g} m, m {m:g})", file=file) from None
            dry_bind(registry[ce.name], ce.params, rcfg, file, f"criteria.{j}", sc.label)
            runs.append(
                RunSpec(
                    run_id=run_id(sc.label, clabel, h, m),
                    study=study.name,
                    case=sc.label,
                    criterion=ce.name,
                    label=clabel,
                    sweep=tag,
                    horizon=h,
                    m=m,
                    dx=rcfg.discretization.spacing,
                    cfg=rcfg,
                    case_file=sc.file,
                    config_hash=config_hash(rcfg.model_dump(mode="json")),
                    reference=sc.reference,
                    threshold=study.outputs.threshold,
                    analysis_hash=ahash,
                    load=sc.load,
                    analysis_time=sc.analysis_time,
                    rotation_deg=sc.rotation_deg,
                    band_of=sc.band_of,
                    band_member=sc.band_member,
                )
            )
    return runs


def comparison_point(points: list[tuple[float, float, str]]) -> list[tuple[float, float, str]]:
    """The resolution a case is compared at (as :func:`pdfail.report.tables.comparison_rows` picks it): its own
    (delta, m), else the finest (smallest dx, then largest m); [] without a point."""
    base = [p for p in points if "base" in p[2].split(";")]
    if base or not points:
        return base
    return [min(points, key=lambda p: (round(p[0] / p[1], 15), -p[1]))]


def _center(sc: StudyCase, center) -> tuple[float, float]:
    """A rotation's centre: the one given, else the centre of the body's bounding box."""
    if center is not None:
        return (float(center[0]), float(center[1]))
    x0, y0, x1, y1 = sc.shape.outline().bounds
    return (0.5 * (x0 + x1), 0.5 * (y0 + y1))


def _member(sc: StudyCase, suffix: str, what: str, cfg, reference) -> StudyCase:
    """A band member of the nominal case ``sc``: a case of its own labelled ``<label>+<suffix>``."""
    member = StudyCase(f"{sc.label}+{suffix}", cfg, sc.file, reference, sc.base, sc.load, sc.analysis_time)
    member.rotation_deg, member.band_of, member.band_member = sc.rotation_deg, sc.label, what
    return member


def band_members(sc: StudyCase, band: BandCfg, file: str) -> list[StudyCase]:
    """The band of the nominal case ``sc`` (docs/formats.md, band), one perturbation at a time: the specimen
    turned by each non-zero angle (``+r<angle>``), its nodes jittered with each seed (``+j<seed>``), and each
    solver unlike its own (``+<type>``); an input a member cannot take is an error naming the band's field."""
    out: list[StudyCase] = []
    center = _center(sc, band.center)
    for a in band.rotations_deg:
        if a == 0:
            continue
        try:
            cfg = rotate_case(sc.cfg, a, center, file=sc.file)
        except ConfigError as exc:
            raise ConfigError(f"{exc} (rotation {a:g} deg)", file=file, field="band.rotations_deg") from None
        member = _member(sc, f"r{a:g}", f"rotation {a:g} deg", cfg, rotate_reference(sc.reference, a, center))
        member.rotation_deg = float(a)
        out.append(member)
    if band.jitter is not None:
        amp = band.jitter.amplitude
        for seed in band.jitter.seeds:
            disc = sc.cfg.discretization.model_copy(update={"jitter": JitterCfg(amplitude=amp, seed=seed)})
            cfg = sc.cfg.model_copy(update={"discretization": disc})
            out.append(_member(sc, f"j{seed}", f"jitter {amp:g} seed {seed}", cfg, sc.reference))
    for k, solver in enumerate(band.solvers):
        if solver == sc.cfg.solver:
            continue
        data = {**sc.cfg.model_dump(mode="json"), "solver": solver.model_dump(mode="json")}
        if solver.type != "explicit":
            data["damping"] = 0.0  # the explicit solver's mass damping: another solver chooses its own
        try:
            cfg = CaseCfg.model_validate(data)
            check_solver(cfg, file=sc.file)
        except ValidationError as exc:
            where, msg = format_validation_error(exc, data)
            raise ConfigError(
                f"case {sc.label!r} with this solver: {where}: {msg}", file=file, field=f"band.solvers.{k}"
            ) from None
        except ConfigError as exc:
            raise ConfigError(
                f"{exc} (case {sc.label!r} with this solver)", file=file, field=f"band.solvers.{k}"
            ) from None
        out.append(_member(sc, solver.type, f"solver {solver.type}", cfg, sc.reference))
    return out


def _rotations(sc: StudyCase, sweeps: list, file: str, where: str) -> list[StudyCase]:
    """The case at every angle of its rotation sweep (itself when it has none), labelled ``<label>_r<angle>``."""
    rot = [k for k, s in enumerate(sweeps) if s.type == "rotation"]
    if not rot:
        return [sc]
    if len(rot) > 1:
        raise ConfigError("give at most one rotation sweep per case", file=file, field=f"{where}.{rot[1]}")
    sweep = sweeps[rot[0]]
    center = _center(sc, sweep.center)
    out = []
    for a in sweep.angles_deg:
        try:
            cfg = rotate_case(sc.cfg, a, center, file=sc.file)
        except ConfigError as exc:
            raise ConfigError(f"{exc} (rotation {a:g} deg)", file=file, field=f"{where}.{rot[0]}") from None
        label = sc.label if a == 0 else f"{sc.label}_r{a:g}"
        out.append(
            StudyCase(
                label,
                cfg,
                sc.file,
                rotate_reference(sc.reference, a, center),
                sc.base,
                sc.load,
                sc.analysis_time,
                sc.label,
                float(a),
            )
        )
    return out


def _check_run_id(spec: RunSpec, runs: list[RunSpec], file: str, field: str) -> None:
    """A run id names a folder: short enough for one, and not another run's."""
    if len(spec.run_id.encode()) > MAX_RUN_ID_BYTES:  # a folder name: at most 255 bytes on most systems
        raise ConfigError(
            f"the run id {spec.run_id[:40]!r}... is {len(spec.run_id.encode())} bytes, over the "
            f"{MAX_RUN_ID_BYTES} of a folder name: give the case and the criteria shorter labels",
            file=file,
            field=field,
        )
    if any(r.run_id == spec.run_id for r in runs):
        raise ConfigError(
            f"two runs share the id {spec.run_id!r}: resolutions differ beyond 6 digits", file=file, field=field
        )


def expand_study(path: str | Path, criteria: list[str] | None = None) -> Study:
    """Validate a study file (a path, or the name of a shipped study) and everything it refers to; expand it
    into runs (no run is started). ``criteria`` (registered names) replaces the study's criteria, each with
    its default parameters."""
    path = resolve(path, "study")
    file = str(path)
    cfg = parse_study(read_yaml(path), file=file)
    if criteria is not None:
        cfg = cfg.model_copy(update={"criteria": [CriterionEntry(name=n) for n in criteria]})
    study_dir = path.parent
    dirs = [(study_dir / d).resolve() for d in cfg.case_dirs] + default_case_dirs(study_dir)
    registry = load_criteria()
    crits = _criteria(cfg, registry, file)
    cases: dict[str, StudyCase] = {}
    runs: list[RunSpec] = []
    for i, raw in enumerate(cfg.cases):
        entry = CaseEntry(case=raw) if isinstance(raw, str) else raw
        ccfg, cfile = resolve_case(entry, f"cases.{i}", dirs, study_dir, file)
        label = entry.label or ccfg.name
        if not re.match(LABEL_PATTERN, label):
            raise ConfigError(
                f"case name {label!r} cannot name a folder: give a label", file=file, field=f"cases.{i}.label"
            )
        reference = case_reference(entry, ccfg, cfile, study_dir, file, i)
        ccfg = with_load_observable(ccfg, entry, reference, file, i)
        sweeps = entry.sweeps if entry.sweeps is not None else cfg.sweeps
        where = f"cases.{i}.sweeps" if entry.sweeps is not None else "sweeps"
        base = StudyCase(
            label,
            ccfg,
            cfile,
            reference,
            (ccfg.discretization.horizon, ccfg.discretization.m_ratio),
            load_observable(ccfg),
            entry.analysis_time,
        )
        resolution = [s for s in sweeps if s.type != "rotation"]
        dm = [k for k, s in enumerate(sweeps) if s.type == "delta_m"]
        if len(dm) > 1:  # the sweep is the refinement family (convergence.csv): one per case
            raise ConfigError("give at most one delta_m sweep per case", file=file, field=f"{where}.{dm[1]}")
        points = _points(resolution, base.base, cfg.base_resolution)
        members = band_members(base, cfg.band, file) if cfg.band is not None else []
        for sc in [*_rotations(base, sweeps, file, where), *members]:
            if sc.label in cases:
                raise ConfigError(
                    f"duplicate case {sc.label!r}: give each entry its own label", file=file, field=f"cases.{i}"
                )
            cases[sc.label] = sc
            # a band member runs at its nominal case's comparison resolution only
            at = comparison_point(points) if sc.band_of else points
            for spec in _case_runs(cfg, sc, i, at, crits, registry, file):
                _check_run_id(spec, runs, file, f"cases.{i}")
                runs.append(spec)
    if not runs:
        raise ConfigError("the study expands to zero runs (no case, no criterion, or no resolution)", file=file)
    study = Study(cfg, path, cases, [label for _, label in crits], runs)
    if cfg.calibrate is not None:
        study.calibration = plan_calibration(study, crits, registry, dirs)
    return study
