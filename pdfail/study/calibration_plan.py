"""Planning of a study's calibration stage (``calibrate:``), at load time, before any run starts.

Resolves each ``calibrate:`` entry (one mode-I case, or a list of entries each naming the study cases it
calibrates — one per material), checks it, and lists the fits: one :class:`CalibrationJob` per criterion and
(delta, m) at which that entry's cases run. Running them is :mod:`pdfail.study.calibration`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..config.case_file import CriterionCfg, load_observable
from ..config.study_file import CaseEntry
from ..errors import ConfigError
from ..model.geometry import Shape
from ..model.shapes import make_shape
from .case_entries import case_at, dry_bind, resolve_case
from .specs import CalibrationJob, Study


# ---------------------------------------------------------------- planning (at expand_study: no run started)
def _observable_set(cal, cfg, file: str, where: str) -> tuple[str, str] | None:
    if cal.observable != "peak_force":
        return None
    obs = (cal.load.set, cal.load.component) if cal.load is not None else load_observable(cfg)
    if obs is None:
        raise ConfigError(
            "the calibration case has no load observable: give calibrate.load", file=file, field=f"{where}.load"
        )
    if obs[0] not in cfg.node_sets:
        raise ConfigError(
            f"unknown node set {obs[0]!r}; defined: {', '.join(cfg.node_sets) or '(none)'}",
            file=file,
            field=f"{where}.load.set" if cal.load is not None else f"{where}.case",
        )
    return obs


@dataclass
class _Entry:
    """One ``calibrate:`` entry, resolved: its config, field path, case, observable set and folder group."""

    cal: Any  # CalibrateCfg
    where: str  # "calibrate" or "calibrate.<i>"
    base: tuple[Any, str | None]  # (CaseCfg, file) of the calibration case
    obs: tuple[str, str] | None
    group: str
    shape: Shape = field(init=False, repr=False)  # the calibration case's body, built once

    def __post_init__(self) -> None:
        self.shape = make_shape(self.base[0].body)


def _job(study: Study, e: _Entry, entry: int, ce, label: str, cls, h: float, m: float) -> CalibrationJob:
    cal, file = e.cal, str(study.path)
    ccfg, cfile = e.base
    try:
        rcfg = case_at(ccfg, e.shape, h, m, CriterionCfg(name=ce.name, params=ce.params), file=cfile)
    except ConfigError as exc:
        raise ConfigError(f"{exc} (at horizon {h:g} m, m {m:g})", file=file, field=f"{e.where}.case") from None
    initial: float | None = cal.initial.get(label)
    if cls.strength is not None and initial is None:
        crit = dry_bind(cls, ce.params, rcfg, file, f"{e.where}.case", "calibration case")
        initial = crit.resolved_strength
        if initial is None or not initial > 0:
            raise ConfigError(
                f"criterion {label!r} has no value of {cls.strength} on the calibration case: "
                f"give {e.where}.initial.{label}",
                file=file,
                field=f"{e.where}.initial",
            )
    if cls.strength is not None:
        cls.with_strength(ce.params, initial)
    return CalibrationJob(
        study=study.cfg.name,
        label=label,
        criterion=ce.name,
        strength=cls.strength,
        params=dict(ce.params),
        horizon=h,
        m=m,
        cfg=rcfg,
        case_file=cfile,
        initial=float(initial or 0.0),
        observable=cal.observable,
        load=e.obs,
        target=cal.target_si,
        unit=cal.target.unit,
        source=cal.target.source,
        factor=cal.factor,
        tolerance=cal.tolerance,
        max_runs=cal.max_runs,
        case_name=rcfg.name,
        group=e.group,
        entry=entry,
        exponent=float(cls.strength_exponent),
    )


def _check_labels(study: Study, cal, where: str, crits: list, registry: Any) -> None:
    file = str(study.path)
    for key in cal.initial:
        if key not in study.labels:
            raise ConfigError(
                f"{key!r} is not a criterion label of the study; labels: {', '.join(study.labels)}",
                file=file,
                field=f"{where}.initial.{key}",
            )
    for ce, label in crits:
        if label in cal.initial and registry[ce.name].strength is None:
            raise ConfigError(
                f"criterion {ce.name!r} declares no strength to calibrate", file=file, field=f"{where}.initial.{label}"
            )


def specimen_of(study: Study, case_label: str) -> str:
    """The study case a run's case label belongs to (a rotated copy belongs to its unrotated specimen, a band
    member to its nominal case's specimen: it runs with the nominal case's fitted strength)."""
    sc = study.cases.get(case_label)
    if sc is None:
        return case_label
    if sc.band_of:
        return specimen_of(study, sc.band_of)
    return sc.specimen or case_label


def case_calibration(study: Study) -> dict[str, int]:
    """Which ``calibrate:`` entry (index) calibrates each of the study's cases (labels); checked: every case
    named at most once, by a label of the study, and with a list every case named by one entry."""
    entries = study.cfg.calibrations
    listed = isinstance(study.cfg.calibrate, list)
    file = str(study.path)
    specimens = list(dict.fromkeys(specimen_of(study, c) for c in study.cases))
    owner: dict[str, int] = {}
    for i, cal in enumerate(entries):
        where = f"calibrate.{i}" if listed else "calibrate"
        for name in cal.cases if cal.cases is not None else ([] if listed else specimens):
            if name not in specimens:
                raise ConfigError(
                    f"{name!r} is not a case of the study; cases: {', '.join(specimens)}",
                    file=file,
                    field=f"{where}.cases",
                )
            if name in owner:
                raise ConfigError(
                    f"case {name!r} is already calibrated by calibrate.{owner[name]}", file=file, field=f"{where}.cases"
                )
            owner[name] = i
        if listed and cal.cases is None:
            raise ConfigError("give the cases this entry calibrates", file=file, field=f"{where}.cases")
    missing = [c for c in specimens if c not in owner]
    if listed and missing:
        raise ConfigError(
            f"case {missing[0]!r} has no calibration entry: add it to one entry's cases", file=file, field="calibrate"
        )
    return owner


def _entries(study: Study, dirs: list[Path]) -> list[_Entry]:
    listed = isinstance(study.cfg.calibrate, list)
    file = str(study.path)
    out: list[_Entry] = []
    for i, cal in enumerate(study.cfg.calibrations):
        where = f"calibrate.{i}" if listed else "calibrate"
        entry = CaseEntry(case=cal.case) if isinstance(cal.case, str) else cal.case
        base = resolve_case(entry, f"{where}.case", dirs, study.path.parent, file)
        name = base[0].name
        if listed and any(e.group == name for e in out):
            raise ConfigError(
                f"calibration case {name!r} is used by two entries: list their cases in one", file=file, field=where
            )
        out.append(_Entry(cal, where, base, _observable_set(cal, base[0], file, where), name if listed else ""))
    return out


def plan_calibration(study: Study, crits: list, registry: Any, dirs: list[Path]) -> list[CalibrationJob]:
    """The fits of a study with ``calibrate:``: per entry, every criterion x every (delta, m) of its cases' runs."""
    entries = _entries(study, dirs)
    for e in entries:
        _check_labels(study, e.cal, e.where, crits, registry)
    owner = case_calibration(study)
    jobs: list[CalibrationJob] = []
    for i, e in enumerate(entries):
        runs = [r for r in study.runs if owner.get(specimen_of(study, r.case)) == i]
        points = sorted({(round(r.horizon, 12), round(r.m, 9)): (r.horizon, r.m) for r in runs}.values())
        jobs += [_job(study, e, i, ce, label, registry[ce.name], h, m) for ce, label in crits for h, m in points]
    return jobs
