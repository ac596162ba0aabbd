"""The calibration stage of a study (``calibrate:``): each criterion's declared strength fitted on one mode-I case.

For every criterion of the study that declares a strength (``FailureCriterion.strength``) and every (delta, m)
the study runs at, the strength is fitted by :func:`pdfail.study.strength_fit.fit_strength` so that the
calibration case's observable — the peak force of a node set along a component (history.csv,
:mod:`pdfail.analysis.load_displacement`) or the initiation time (the first row of history.csv with more broken
pairs than the first) — matches the target. Each evaluation is a normal run folder,
``<out>/calibration/<criterion label>/d<delta mm>mm_m<m>/run<k>``; ``--resume`` reuses a finished one whose
config hash matches. The fits go to ``calibration.csv``, report.md and every study run's manifest
(``calibration``), and every run of the study uses its criterion's fitted strength at its resolution
(``FailureCriterion.with_strength``). A criterion that declares no strength runs uncalibrated.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..config.case_file import parse_case
from ..config.study_file import TARGET_UNITS, CaseEntry
from ..errors import ConfigError, PdfailError
from ..io.files import read_json, write_text
from ..io.provenance import config_hash
from .case_entries import dry_bind, resolve_case
from .expand import RunSpec, Study

#: Columns of calibration.csv, in order.
CALIBRATION_COLUMNS = (
    "criterion",
    "name",
    "horizon_mm",
    "m",
    "strength",
    "value",
    "observable",
    "achieved",
    "target",
    "unit",
    "rel_error",
    "runs",
    "converged",
    "note",
    "source",
)


@dataclass
class CalibrationJob:
    """One fit: a criterion at one (delta, m) on the calibration case (picklable, sent to a worker)."""

    study: str
    label: str
    criterion: str
    strength: str | None  # None: the criterion declares no strength (not calibrated)
    params: dict[str, Any]
    horizon: float
    m: float
    case_data: dict[str, Any]  # the resolved case at (horizon, m) with this criterion
    case_file: str | None
    initial: float
    observable: str
    load: tuple[str, str] | None
    target: float  # SI (N or s)
    unit: str
    source: str
    factor: float
    tolerance: float
    max_runs: int

    @property
    def key(self) -> tuple[str, float, float]:
        return self.label, round(self.horizon, 12), round(self.m, 9)

    @property
    def folder(self) -> str:
        return f"calibration/{self.label}/d{self.horizon * 1e3:.6g}mm_m{self.m:.6g}"

    def row(self, **values: Any) -> dict[str, Any]:
        base = {
            "criterion": self.label,
            "name": self.criterion,
            "horizon_mm": self.horizon * 1e3,
            "m": self.m,
            "strength": self.strength or "",
            "value": math.nan,
            "observable": self.observable,
            "achieved": math.nan,
            "target": self.target / TARGET_UNITS[self.observable][self.unit],
            "unit": self.unit,
            "rel_error": math.nan,
            "runs": 0,
            "converged": False,
            "note": "",
            "source": self.source,
        }
        return {**base, **values}


# ---------------------------------------------------------------- planning (at load_study: no run started)
def _observable_set(cal, cfg, file: str) -> tuple[str, str] | None:
    from ..analysis.load_displacement import load_observable

    if cal.observable != "peak_force":
        return None
    obs = (cal.load.set, cal.load.component) if cal.load is not None else load_observable(cfg)
    if obs is None:
        raise ConfigError(
            "the calibration case has no load observable: give calibrate.load", file=file, field="calibrate.load"
        )
    if obs[0] not in cfg.node_sets:
        raise ConfigError(
            f"unknown node set {obs[0]!r}; defined: {', '.join(cfg.node_sets) or '(none)'}",
            file=file,
            field="calibrate.load.set" if cal.load is not None else "calibrate.case",
        )
    return obs


def _job(study: Study, ce, label: str, cls, base, h: float, m: float, obs, file: str) -> CalibrationJob:
    from ..case.limits import check_memory, check_time_scale
    from ..config.case_file import CriterionCfg

    cal = study.cfg.calibrate
    assert cal is not None  # planned only for a study with calibrate:
    ccfg, cfile = base
    disc = ccfg.discretization.model_copy(update={"horizon": h, "m": m, "dx": None})
    data = ccfg.model_copy(update={"discretization": disc, "criterion": CriterionCfg(name=ce.name, params=ce.params)})
    try:
        rcfg = parse_case(data.model_dump(mode="json"), file=cfile)
        check_time_scale(rcfg, file=cfile)
        check_memory(rcfg, file=cfile)
    except ConfigError as exc:
        raise ConfigError(f"{exc} (at horizon {h:g} m, m {m:g})", file=file, field="calibrate.case") from None
    initial: float | None = cal.initial.get(label)
    if cls.strength is not None and initial is None:
        crit = dry_bind(cls, ce.params, rcfg, file, "calibrate.case", "calibration case")
        initial = crit.resolved_strength
        if initial is None or not initial > 0:
            raise ConfigError(
                f"criterion {label!r} has no value of {cls.strength} on the calibration case: "
                f"give calibrate.initial.{label}",
                file=file,
                field="calibrate.initial",
            )
    if cls.strength is not None:
        cls.with_strength(ce.params, initial)
    return CalibrationJob(
        study.cfg.name,
        label,
        ce.name,
        cls.strength,
        dict(ce.params),
        h,
        m,
        rcfg.model_dump(mode="json"),
        cfile,
        float(initial or 0.0),
        cal.observable,
        obs,
        cal.target_si,
        cal.target.unit,
        cal.target.source,
        cal.factor,
        cal.tolerance,
        cal.max_runs,
    )


def plan_calibration(study: Study, crits: list, registry: Any, dirs: list[Path]) -> list[CalibrationJob]:
    """The fits of a study with ``calibrate:``: every criterion x every (delta, m) of its runs, checked."""
    cal = study.cfg.calibrate
    assert cal is not None
    file = str(study.path)
    for key in cal.initial:
        if key not in study.labels:
            raise ConfigError(
                f"{key!r} is not a criterion label of the study; labels: {', '.join(study.labels)}",
                file=file,
                field=f"calibrate.initial.{key}",
            )
    for ce, label in crits:
        if label in cal.initial and registry[ce.name].strength is None:
            raise ConfigError(
                f"criterion {ce.name!r} declares no strength to calibrate",
                file=file,
                field=f"calibrate.initial.{label}",
            )
    entry = CaseEntry(case=cal.case) if isinstance(cal.case, str) else cal.case
    base = resolve_case(entry, "calibrate.case", dirs, study.path.parent, file)
    obs = _observable_set(cal, base[0], file)
    points = sorted({(round(r.horizon, 12), round(r.m, 9)): (r.horizon, r.m) for r in study.runs}.values())
    return [_job(study, ce, label, registry[ce.name], base, h, m, obs, file) for ce, label in crits for h, m in points]


# ---------------------------------------------------------------- one fit (in a worker)
def observe(run_dir: Path, job: CalibrationJob) -> float:
    """The observable of one finished calibration run, SI; +inf for an initiation time when nothing broke."""
    import numpy as np
    import pandas as pd

    from ..analysis.load_displacement import peak, run_curve

    hist = pd.read_csv(run_dir / "history.csv")
    if job.observable == "peak_force":
        assert job.load is not None
        return peak(*run_curve(hist, *job.load))[0]
    broken = np.asarray(hist["broken_pairs"], float)
    grew = np.flatnonzero(broken > broken[0])
    return float(hist["time_s"].iloc[grew[0]]) if len(grew) else math.inf


def _reusable(run_dir: Path, chash: str) -> bool:
    try:
        man = read_json(run_dir / "manifest.json")
    except (OSError, ValueError):
        return False
    return man.get("config_hash") == chash and man.get("status") == "ok" and (run_dir / "history.csv").is_file()


def calibrate_job(job: CalibrationJob, out: str, resume: bool, threads: int | str | None = None) -> dict[str, Any]:
    """Fit one criterion at one resolution: a row of calibration.csv (never raises for a failing run)."""
    from ..case.run import run_case
    from ..criteria.registry import load_criteria
    from .runner import _one_line, _set_threads
    from .strength_fit import fit_strength

    _set_threads(threads)
    cls = load_criteria()[job.criterion]
    folder = Path(out) / job.folder
    reused: list[bool] = []

    def evaluate(value: float) -> float:
        data = copy.deepcopy(job.case_data)
        data["criterion"]["params"] = cls.with_strength(job.params, value)
        cfg = parse_case(data, file=job.case_file)
        chash = config_hash(cfg.model_dump(mode="json"))
        rdir = folder / f"run{len(reused):02d}"
        reused.append(resume and _reusable(rdir, chash))
        if not reused[-1]:
            extra = {
                "study": job.study,
                "calibration_run": {"criterion_label": job.label, "strength": job.strength, "value": value},
            }
            man = run_case(cfg, rdir, file=job.case_file, progress=False, extra_manifest=extra).manifest
            if man["status"] != "ok":
                raise PdfailError(f"calibration run {rdir.name} {man['status']}: {man.get('error', '')}")
        obs = observe(rdir, job)
        if math.isnan(obs):
            raise PdfailError(f"calibration run {rdir.name}: no {job.observable} in history.csv")
        return obs

    try:
        fit = fit_strength(
            evaluate, job.initial, job.target, factor=job.factor, tolerance=job.tolerance, max_runs=job.max_runs
        )
    except Exception as exc:  # noqa: BLE001 - a failing calibration is a row, not a lost study
        return job.row(runs=len(reused), note=f"failed: {_one_line(exc)}")
    scale = TARGET_UNITS[job.observable][job.unit]
    return job.row(
        value=fit.value,
        achieved=fit.achieved / scale,
        rel_error=fit.achieved / job.target - 1.0,
        runs=fit.runs,
        converged=fit.converged,
        note="; ".join(filter(None, [fit.note, f"{sum(reused)} runs reused" if any(reused) else ""])),
    )


# ---------------------------------------------------------------- the stage (in the parent)
def write_calibration_csv(out: Path, rows: list[dict[str, Any]]) -> None:
    import pandas as pd

    write_text(out / "calibration.csv", pd.DataFrame(rows, columns=list(CALIBRATION_COLUMNS)).to_csv(index=False))


def calibrate_study(study: Study, out: Path, ex, resume: bool, say: Callable[[str], None]) -> Study:
    """Run every fit (in parallel on ``ex``), write calibration.csv and return the study with calibrated runs."""
    rows = {
        j.key: j.row(note="uncalibrated: the criterion declares no strength" if j.strength is None else "pending")
        for j in study.calibration
    }
    todo = [j for j in study.calibration if j.strength is not None]
    if todo:
        ex.start(len(todo))
        say(f"{study.cfg.name}: calibration, {len(todo)} fits on {ex.name} executor ({ex.workers} workers)")
        try:
            futs = {ex.submit(calibrate_job, j, str(out), resume, key=j.folder.replace("/", "-")): j for j in todo}
            for fut in ex.as_completed(list(futs)):
                j = futs[fut]
                try:
                    rows[j.key] = fut.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker fails one fit
                    rows[j.key] = j.row(note=f"failed: {type(exc).__name__}: {exc}")
                r = rows[j.key]
                say(
                    f"calibration {j.label} at delta {j.horizon * 1e3:g} mm, m {j.m:g}: {j.strength} = "
                    f"{r['value']:.4g} ({r['achieved']:.4g} / {r['target']:.4g} {j.unit}, {r['runs']} runs"
                    f"{', converged' if r['converged'] else ', NOT converged'}{'; ' + r['note'] if r['note'] else ''})"
                )
                write_calibration_csv(out, list(rows.values()))
        except KeyboardInterrupt:
            ex.close(cancel=True)
            raise
        ex.close()
    write_calibration_csv(out, list(rows.values()))
    return apply_calibration(study, list(rows.values()))


def apply_calibration(study: Study, rows: list[dict[str, Any]]) -> Study:
    """The study with each run's criterion strength set to its fit at the run's resolution (a run whose fit
    failed keeps its parameters) and the fit in its manifest."""
    from ..criteria.registry import load_criteria

    registry = load_criteria()
    fits = {(r["criterion"], round(r["horizon_mm"] * 1e-3, 12), round(r["m"], 9)): r for r in rows}
    runs: list[RunSpec] = []
    for spec in study.runs:
        fit = fits.get((spec.label, round(spec.horizon, 12), round(spec.m, 9)))
        if fit is None:
            runs.append(spec)
            continue
        data = copy.deepcopy(spec.case_data)
        if fit["strength"] and math.isfinite(fit["value"]):
            data["criterion"]["params"] = registry[spec.criterion].with_strength(
                data["criterion"]["params"], fit["value"]
            )
            data = parse_case(data, file=spec.case_file).model_dump(mode="json")
        keep = ("strength", "value", "observable", "achieved", "target", "unit", "runs", "converged", "note", "source")
        runs.append(
            replace(
                spec,
                case_data=data,
                config_hash=config_hash(data),
                extra_manifest={**spec.extra_manifest, "calibration": {k: fit[k] for k in keep}},
            )
        )
    return replace(study, runs=runs, calibration_rows=rows)
