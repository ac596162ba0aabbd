"""The calibration stage of a study (``calibrate:``): each criterion's declared strength fitted on a mode-I case.

For every criterion of the study that declares a strength (``FailureCriterion.strength``), every ``calibrate:``
entry (one, or one per material, each naming its cases: :mod:`pdfail.study.calibration_plan`) and every
(delta, m) its cases run at, the strength is fitted by :func:`pdfail.study.strength_fit.fit_strength` so that the
calibration case's observable — the peak force of a node set along a component (history.csv,
:mod:`pdfail.analysis.load_displacement`) or the initiation time (the first row of history.csv with more broken
pairs than the first) — matches the target. A peak-force run ends once its force has fallen after the peak
(``time.stop.after_peak_drop``, :func:`fitting_case`). Each evaluation is a normal run folder,
``<out>/calibration/[<calibration case>/]<criterion label>/d<delta mm>mm_m<m>/run<k>`` (the case's folder
only with a list of entries); ``--resume`` reuses a finished one whose config hash matches, and the fit's DCB
measurement (``dcb.json`` in its folder) when it was made for the same case, criterion, parameters and
resolution. The fits go to ``calibration.csv``, report.md and every study run's manifest (``calibration``),
and every run of the study uses its criterion's fitted strength at its resolution, carried
from the calibration case to the run's case (``FailureCriterion.carry_strength``: the energy criterion keeps
the fracture energy its w_c stands for across thicknesses) and set by ``FailureCriterion.with_strength``. Fits
that differ only in their criterion's strength (two labels of one criterion) are one fit, run once. A
criterion that declares no strength runs uncalibrated.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.load_displacement import peak, run_curve
from ..config.case_file import CaseCfg, LoadObservableCfg, StopCfg, load_observable
from ..config.study_file import TARGET_UNITS
from ..criteria.registry import load_criteria
from ..errors import PdfailError
from ..execution.dcb import case_dcb
from ..execution.run import run_case
from ..io.atomic import read_json, write_json, write_text
from ..io.provenance import config_hash
from .calibration_plan import case_calibration, specimen_of
from .case_entries import case_context
from .specs import CALIBRATION_COLUMNS, CalibrationJob, RunSpec, Study
from .strength_fit import Unreached, fit_strength
from .worker import one_line, set_threads

__all__ = [
    "CALIBRATION_COLUMNS",
    "CalibrationJob",
    "apply_calibration",
    "calibrate_job",
    "calibrate_study",
    "fitting_case",
]


def _with_params(cfg: CaseCfg, params: dict[str, Any]) -> CaseCfg:
    """The case with its criterion's parameters replaced (the criterion's own check of them is the caller's)."""
    assert cfg.criterion is not None  # a study's runs and fits always have a criterion
    return cfg.model_copy(update={"criterion": cfg.criterion.model_copy(update={"params": params})})


# ---------------------------------------------------------------- one fit (in a worker)
def fitting_case(cfg: CaseCfg, job: CalibrationJob) -> CaseCfg:
    """A calibration run's case: for a peak force, its load observable is the fit's and ``after_peak_drop``
    ends it once the force has fallen below ``drop_fraction`` (0.5 unless the case's stop block says) of its
    peak with more bonds broken than at the peak: only the peak is observed."""
    if job.observable != "peak_force":
        return cfg
    assert job.load is not None  # planned with the peak force's set and component
    if load_observable(cfg) != job.load:
        load = LoadObservableCfg(set=job.load[0], component=job.load[1])
        cfg = cfg.model_copy(update={"output": cfg.output.model_copy(update={"load": load})})
    stop = cfg.time.stop
    stop = StopCfg(after_peak_drop=True) if stop is None else stop.model_copy(update={"after_peak_drop": True})
    return cfg.model_copy(update={"time": cfg.time.model_copy(update={"stop": stop})})


def observe(run_dir: Path, job: CalibrationJob) -> float:
    """The observable of one finished calibration run, SI; +inf for an initiation time when nothing broke, and
    an :class:`Unreached` peak force when the force was largest at the last row (still rising: not failed)."""
    hist = pd.read_csv(run_dir / "history.csv")
    if job.observable == "peak_force":
        assert job.load is not None
        d, force = run_curve(hist, *job.load)
        top = peak(d, force)[0]
        return Unreached(top) if len(force) and abs(force[-1]) == top else top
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
    set_threads(threads)
    cls = load_criteria()[job.criterion]
    folder = Path(out) / job.folder
    reused: list[bool] = []

    def evaluate(value: float) -> float:
        cfg = fitting_case(_with_params(job.cfg, cls.with_strength(job.params, value)), job)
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
            evaluate,
            job.initial,
            job.target,
            factor=job.factor,
            tolerance=job.tolerance,
            max_runs=job.max_runs,
            exponent=job.exponent,
        )
    except Exception as exc:  # noqa: BLE001 - a failing calibration is a row, not a lost study
        return job.row(runs=len(reused), note=f"failed: {one_line(exc)}")
    scale = TARGET_UNITS[job.observable][job.unit]
    return job.row(
        value=fit.value,
        achieved=fit.achieved / scale,
        rel_error=fit.achieved / job.target - 1.0,
        runs=fit.runs,
        converged=fit.converged,
        g_eff_ratio=_dcb_ratio(job, cls.with_strength(job.params, fit.value), folder, resume),
        note="; ".join(filter(None, [fit.note, f"{sum(reused)} runs reused" if any(reused) else ""])),
    )


def _dcb_ratio(job: CalibrationJob, params: dict[str, Any], folder: Path, resume: bool) -> float:
    """G_eff/G0 of the fitted strength ``params`` on the DCB of the fit's case
    (:func:`pdfail.execution.dcb.case_dcb`), kept in the fit's folder as ``dcb.json``; ``--resume`` reuses one
    measured for the same case, criterion, parameters and resolution, as it reuses the fit's runs."""
    key = config_hash(
        {
            "case": job.cfg.model_dump(mode="json"),
            "criterion": job.criterion,
            "params": params,
            "horizon": job.horizon,
            "m": job.m,
        }
    )
    path = folder / "dcb.json"
    if resume:
        try:
            kept = read_json(path)
        except (OSError, ValueError):
            kept = None
        if isinstance(kept, dict) and kept.get("key") == key and "g_eff" in kept:
            return math.nan if kept["g_eff"] is None else float(kept["g_eff"])
    res = case_dcb(job.cfg, job.criterion, params, job.horizon, job.m)
    with contextlib.suppress(OSError):  # not kept (a full disk): measured again on the next resume
        folder.mkdir(parents=True, exist_ok=True)
        write_json(
            path, {"key": key, "g_eff": res.g_eff, "g_ledger": res.g_ledger, "growth_m": res.growth, "note": res.note}
        )
    return res.g_eff


# ---------------------------------------------------------------- the stage (in the parent)
def write_calibration_csv(out: Path, rows: list[dict[str, Any]]) -> None:
    write_text(out / "calibration.csv", pd.DataFrame(rows, columns=list(CALIBRATION_COLUMNS)).to_csv(index=False))


def _fit_key(job: CalibrationJob) -> tuple[Any, ...]:
    """What a fit's outcome depends on: its case with the criterion's parameters but the strength, its
    observable and its search (not the label, nor the first guess)."""
    params = {k: v for k, v in job.params.items() if k != job.strength}
    case = config_hash(_with_params(job.cfg, params).model_dump(mode="json"))
    return case, job.case_name, job.observable, job.load, job.target, job.factor, job.tolerance, job.max_runs


def calibrate_study(study: Study, out: Path, ex, resume: bool, say: Callable[[str], None]) -> Study:
    """Run every fit (in parallel on ``ex``), write calibration.csv and return the study with calibrated runs."""
    rows = {
        j.key: j.row(note="uncalibrated: the criterion declares no strength" if j.strength is None else "pending")
        for j in study.calibration
    }
    fits: dict[tuple[Any, ...], CalibrationJob] = {}
    shared: list[tuple[CalibrationJob, CalibrationJob]] = []  # (a fit, the one it is) for labels of one fit
    for j in study.calibration:
        if j.strength is not None:
            first = fits.setdefault(_fit_key(j), j)
            if first is not j:
                shared.append((j, first))
    todo = list(fits.values())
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
    for j, first in shared:
        note = f"the fit of {first.label} (the same criterion and parameters but the strength): no runs of its own"
        rows[j.key] = {**rows[first.key], "criterion": j.label, "runs": 0, "note": note}
    write_calibration_csv(out, list(rows.values()))
    return apply_calibration(study, list(rows.values()))


def apply_calibration(study: Study, rows: list[dict[str, Any]]) -> Study:
    """The study with each run's criterion strength set to its fit at the run's resolution, carried from the
    calibration case to the run's case (``FailureCriterion.carry_strength``; a run whose fit failed keeps its
    parameters), and the fit in its manifest: ``value`` as fitted, ``carried_value`` as the run uses it."""
    registry = load_criteria()
    fits = {
        (r["calibration_case"], r["criterion"], round(r["horizon_mm"] * 1e-3, 12), round(r["m"], 9)): r for r in rows
    }
    jobs = {j.key: j for j in study.calibration}
    owner = case_calibration(study)
    names = {j.entry: j.case_name for j in study.calibration}
    runs: list[RunSpec] = []
    for spec in study.runs:
        name = names.get(owner.get(specimen_of(study, spec.case), -1), "")
        key = (name, spec.label, round(spec.horizon, 12), round(spec.m, 9))
        fit = fits.get(key)
        if fit is None:
            runs.append(spec)
            continue
        cfg, carried = spec.cfg, fit["value"]
        if fit["strength"] and math.isfinite(fit["value"]):
            assert cfg.criterion is not None  # a study's runs always have a criterion
            cls = registry[spec.criterion]
            carried = cls.carry_strength(fit["value"], case_context(jobs[key].cfg), case_context(cfg))
            cfg = _with_params(cfg, cls.with_strength(cfg.criterion.params, carried))
        keep = tuple(c for c in CALIBRATION_COLUMNS if c not in ("criterion", "name", "horizon_mm", "m", "rel_error"))
        runs.append(
            replace(
                spec,
                cfg=cfg,
                config_hash=config_hash(cfg.model_dump(mode="json")),
                extra_manifest={
                    **spec.extra_manifest,
                    "calibration": {**{k: fit[k] for k in keep}, "carried_value": carried},
                },
            )
        )
    return replace(study, runs=runs, calibration_rows=rows)
