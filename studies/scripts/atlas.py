"""The results atlas: docs/results.md and the data it is made from (docs/data/atlas/*.csv, docs/figures/atlas__*),
from the outputs of the studies it names.

    pdfail study studies/atlas.yaml --out results/atlas
    pdfail study studies/atlas_secc.yaml --out results/atlas_secc
    pdfail study studies/atlas_solver.yaml --out results/atlas_solver
    pdfail study studies/convergence_dm.yaml --out results/convergence_dm
    python studies/scripts/atlas.py results/atlas results/atlas_secc results/atlas_solver \\
        results/convergence_dm --wall atlas=S --wall atlas_secc=S ... --load atlas=L ...
    python studies/scripts/atlas.py --render     # docs/results.md again from docs/data/atlas alone

``--wall`` gives a study's wall time in seconds as measured around its command (``/usr/bin/time -f %e``),
``--load`` the load average during it: neither is in a study's own CSVs. Every number on the page is formatted
by :meth:`Page.num` from those CSVs; tests/report/test_atlas_page.py renders the page again, checks that it equals
docs/results.md and that each number in it is one the data gave.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
import sys
from pathlib import Path

import pandas as pd

from pdfail.analysis.bands import (
    METRICS,
    NOT_DISCRIMINATED,
    band_frame,
    family_frame,
    verdict,
    verdict_frame,
)

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "docs" / "data" / "atlas"
PAGE = ROOT / "docs" / "results.md"
FIGURES_DIR = ROOT / "docs" / "figures"
STUDIES = ("atlas", "atlas_secc", "atlas_solver", "convergence_dm")
#: The studies whose cases the families rank (each with its band); atlas_solver widens their bands.
RANKED = ("atlas", "atlas_secc")

#: summary.csv columns kept in runs.csv.
RUN_COLUMNS = (
    "study", "run_id", "case", "label", "criterion", "band_of", "band_member", "rotation_deg", "horizon_mm", "m",
    "dx_mm", "nodes", "steps", "wall_s", "status", "stop_reason", "reference_kind", "mean_deviation_mm",
    "hausdorff_mm", "kink_angle_deg", "reference_kink_angle_deg", "kink_angle_error_deg", "initiation_angle_deg",
    "initiation_angle_error_deg", "peak_force_N", "crack_length_mm", "n_branch_points", "branch_angle_deg",
)  # fmt: skip
CALIBRATION_KEEP = (
    "calibration_case", "name", "criterion", "horizon_mm", "m", "strength", "value", "target", "achieved", "runs",
    "converged", "g_eff_ratio",
)  # fmt: skip

#: The benchmark families of the verdict: (title, cases, metric that ranks, what the reference is).
FAMILIES = (
    ("SCB", ("scb_pmma_b10", "scb_pmma_b20", "scb_pmma_b30", "scb_pmma_b40", "scb_pmma_b50"), "mean_deviation_mm"),
    ("SECC", ("secc_pmma_a15", "secc_pmma_a30", "secc_pmma_a60"), "mean_deviation_mm"),
    ("mode-I null tests", ("scb_pmma_b00", "secc_pmma_a00", "dlsp_a00"), "mean_deviation_mm"),
    ("DLSP", ("dlsp_a30", "dlsp_a45", "dlsp_a62p5"), "mean_deviation_mm"),
    ("Kalthoff–Winkler", ("kalthoff_winkler",), "kink_angle_error_deg"),
)
#: Rows shown in a family's table besides its own cases (not in its family mean).
EXTRA_ROWS = {"SCB": ("scb_pmma_b30_gcrack",)}
GLASS = "glass_branching_12mpa"
CRITERIA = ("critical_stretch", "energy", "mnsc", "tresca", "mises")
#: Figures copied from the atlas studies (study, case, figure name).
FIGURES = (
    ("atlas", "scb_pmma_b30", "overlay"),
    ("atlas", "scb_pmma_b30", "load_displacement"),
    ("atlas_secc", "secc_pmma_a30", "overlay"),
    ("atlas", "dlsp_a30", "overlay"),
    ("atlas", "dlsp_a00", "overlay"),
    ("atlas", "kalthoff_winkler", "overlay"),
)
MAX_FIGURE_BYTES = 300_000
#: Numbers the page's prose states that are not data: the machine, the G_eff flag, the paper's figure numbers.
CONSTANTS = {
    "2": "cores",
    "24": "GiB of memory",
    "10": "the G_eff flag, percent (pdfail.report.tables)",
    **dict.fromkeys(("6", "7", "8", "13", "16", "17"), "a figure number of the paper (Dipasquale et al.)"),
}


def fail(msg: str) -> None:
    """A one-line error and exit code 2 (bad input)."""
    print(f"atlas.py: error: {msg}", file=sys.stderr)
    raise SystemExit(2)


class Page:
    """The page's lines and every number formatted into them."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.numbers: set[str] = set()

    def num(self, x: float, spec: str = ".2f", signed: bool = False) -> str:
        """``x`` formatted (a minus sign as "−"), recorded as a number of the data; "–" for NaN."""
        if x is None or not math.isfinite(float(x)):
            return "–"
        s = format(float(x), ("+" if signed else "") + spec).replace("-", "−")
        self.numbers.add(s.lstrip("+"))
        return s

    def raw(self, text: str) -> str:
        """Free text from the data (e.g. compute.csv's load), its numbers recorded as the data's."""
        self.numbers.update(t.lstrip("+") for t in re.findall(r"[−+-]?\d+(?:\.\d+)?", text))
        return text

    def add(self, *lines: str) -> None:
        self.lines += lines

    def table(self, header: list[str], rows: list[list[str]]) -> None:
        self.add("| " + " | ".join(header) + " |", "|" + " --- |" * len(header))
        self.add(*("| " + " | ".join(r) + " |" for r in rows))
        self.add("")

    def text(self) -> str:
        return "\n".join(self.lines).rstrip() + "\n"


# ---------------------------------------------------------------- extract: study folders -> docs/data/atlas
def _summary(folder: Path, study: str) -> pd.DataFrame:
    df = pd.read_csv(folder / "summary.csv")
    df["study"] = study
    keep = list(dict.fromkeys([*RUN_COLUMNS, *METRICS]))
    return df[[c for c in keep if c in df.columns]]


def combined_bands(atlas: pd.DataFrame, solver: pd.DataFrame | None) -> pd.DataFrame:
    """The atlas's bands, widened where the solver study has a member: band = the larger of the two (unknown
    when either is), band_solver from the solver study."""
    bands = band_frame(atlas)
    if solver is None or not len(solver):
        return bands
    sb = band_frame(solver).set_index(["case", "criterion", "metric"])
    for i, r in bands.iterrows():
        key = (r["case"], r["criterion"], r["metric"])
        if key not in sb.index:
            continue
        s = sb.loc[key]
        bands.at[i, "band_solver"] = s["band_solver"]
        bands.at[i, "members"] = int(r["members"]) + int(s["members"])
        both = (r["band"], s["band"])
        bands.at[i, "band"] = max(both) if all(math.isfinite(b) for b in both) else math.nan
        if math.isfinite(s["band"]) and (not math.isfinite(r["band"]) or s["band"] > r["band"]):
            bands.at[i, "widest"] = s["widest"]
    return bands


def ranked_bands(runs: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """bands.csv: the bands of every ranked study, each widened by the solver study's members."""
    parts = [combined_bands(runs[s], runs.get("atlas_solver")) for s in RANKED if s in runs]
    return pd.concat(parts, ignore_index=True)


def extract(
    folders: dict[str, Path], wall: dict[str, float], load: dict[str, str], dest: Path, figures: Path = FIGURES_DIR
) -> None:
    """Write runs.csv, calibration.csv, bands.csv, verdicts.csv, families.csv, convergence.csv and compute.csv
    into ``dest`` and copy the figures; refuse (exit 2) before writing anything when an input is missing."""
    for name, f in folders.items():
        if not (f / "summary.csv").is_file():
            fail(f"{f}: no summary.csv (the {name} study's output folder?)")
    for study, case, fig in FIGURES:
        src = folders[study] / case / f"{fig}.png"
        if not src.is_file():
            fail(f"{src}: missing figure")
        if src.stat().st_size >= MAX_FIGURE_BYTES:
            fail(f"{src}: {src.stat().st_size} bytes, the limit of a documentation figure is {MAX_FIGURE_BYTES}")
    runs = {name: _summary(f, name) for name, f in folders.items()}
    dest.mkdir(parents=True, exist_ok=True)
    pd.concat(runs.values(), ignore_index=True).to_csv(dest / "runs.csv", index=False)
    cal = pd.read_csv(folders["atlas"] / "calibration.csv")
    cal[[c for c in CALIBRATION_KEEP if c in cal.columns]].to_csv(dest / "calibration.csv", index=False)
    bands = ranked_bands(runs)
    bands.to_csv(dest / "bands.csv", index=False)
    verdict_frame(bands).to_csv(dest / "verdicts.csv", index=False)
    fams = [family_frame(bands, {t: list(c)}, metric) for t, c, metric in FAMILIES]
    pd.concat(fams, ignore_index=True).to_csv(dest / "families.csv", index=False)
    if (folders["convergence_dm"] / "convergence.csv").is_file():
        shutil.copyfile(folders["convergence_dm"] / "convergence.csv", dest / "convergence.csv")
    compute = []
    for name, f in folders.items():
        df = runs[name]
        c = pd.read_csv(f / "calibration.csv") if (f / "calibration.csv").is_file() else pd.DataFrame()
        plates = set(c["calibration_case"]) if len(c) else set()
        # a calibrate: list keeps each plate's runs in calibration/<plate>/, a single entry in calibration/
        dirs = [f / "calibration" / p for p in plates if (f / "calibration" / p).is_dir()] or [f / "calibration"]
        fit_wall = sum(
            float(json.loads(m.read_text()).get("wall_s") or 0.0) for d in dirs for m in d.rglob("manifest.json")
        )
        compute.append(
            {
                "study": name,
                "runs": len(df),
                "ok": int((df["status"] == "ok").sum()),
                "fits": len(c),
                "fit_runs": int(c["runs"].sum()) if len(c) else 0,
                "run_wall_s": float(df["wall_s"].sum()),
                "fit_wall_s": fit_wall,
                "wall_s": wall.get(name, math.nan),
                "load": load.get(name, ""),
            }
        )
    pd.DataFrame(compute).to_csv(dest / "compute.csv", index=False)
    figures.mkdir(parents=True, exist_ok=True)
    for old in figures.glob("*.png"):
        old.unlink()
    for study, case, fig in FIGURES:
        shutil.copyfile(folders[study] / case / f"{fig}.png", figures / figure_name(case, fig))


def figure_name(case: str, fig: str) -> str:
    return f"atlas__{case}__{fig}.png"


# ---------------------------------------------------------------- render: docs/data/atlas -> docs/results.md
class Data:
    """The atlas's CSVs."""

    def __init__(self, src: Path) -> None:
        self.runs = pd.read_csv(src / "runs.csv")
        self.cal = pd.read_csv(src / "calibration.csv")
        self.bands = pd.read_csv(src / "bands.csv")
        self.verdicts = pd.read_csv(src / "verdicts.csv")
        self.families = pd.read_csv(src / "families.csv")
        self.compute = pd.read_csv(src / "compute.csv")
        conv = src / "convergence.csv"
        self.convergence = pd.read_csv(conv) if conv.is_file() else None
        self.b = self.bands.set_index(["case", "criterion", "metric"])

    def nominal(self, case: str, label: str, study: str | None = None) -> pd.Series | None:
        """The nominal run of ``case`` and ``label`` in ``study`` (default: the ranked study that has it)."""
        r = self.runs
        where = r["study"].isin(RANKED) if study is None else r["study"] == study
        sel = r[where & (r["case"] == case) & (r["label"] == label) & r["band_of"].isna()]
        return sel.iloc[0] if len(sel) else None

    def band(self, case: str, label: str, metric: str) -> tuple[float, float]:
        key = (case, label, metric)
        if key not in self.b.index:
            return math.nan, math.nan
        row = self.b.loc[key]
        return float(row["value"]), float(row["band"])

    def case_verdict(self, case: str, metric: str) -> tuple[str, list[str]]:
        """The criterion better than every other on ``case`` (``metric``), or "" and the criteria not
        discriminated from the lowest."""
        vals = {c: self.band(case, c, metric) for c in CRITERIA}
        finite = {c: v for c, v in vals.items() if math.isfinite(v[0])}
        if not finite:
            return "", []
        best = min(finite, key=lambda c: abs(finite[c][0]))
        ties = [
            c for c in finite if c != best and verdict(*finite[best], *finite[c]) != 1
        ]  # fmt: skip
        return ("", [best, *ties]) if ties else (best, [])


def _row(frame: pd.DataFrame, column: str, value: str) -> pd.Series | None:
    """The first row of ``frame`` whose ``column`` is ``value`` (None without one)."""
    hit = frame[frame[column] == value]
    return hit.iloc[0] if len(hit) else None


def _name(label: str) -> str:
    return {"critical_stretch": "critical stretch", "mnsc": "MNSC", "mises": "von Mises", "tresca": "Tresca"}.get(
        label, label
    )


def _cell(p: Page, d: Data, case: str, label: str, metric: str, best: bool) -> str:
    v, b = d.band(case, label, metric)
    spec = ".1f" if metric.endswith("_deg") else ".2f"
    s = f"{p.num(abs(v) if metric.endswith('error_deg') else v, spec)} ± {p.num(b, spec)}"
    if best:
        s = f"**{s}**"
    if metric != "kink_angle_deg":
        k, kb = d.band(case, label, "kink_angle_deg")
        s += f" ({p.num(k, '.1f')} ± {p.num(kb, '.1f')}°)"
    run = d.nominal(case, label)
    if run is not None and run["stop_reason"] == "end_time":
        s += " †"
    return s


def _verdict_text(d: Data, case: str, metric: str) -> str:
    best, ties = d.case_verdict(case, metric)
    if best:
        return f"{_name(best)} better"
    return f"{NOT_DISCRIMINATED}: " + ", ".join(_name(c) for c in ties) if ties else "–"


def render(src: Path = DATA) -> Page:
    d = Data(src)
    p = Page()
    _head(p, d)
    _compute(p, d)
    _calibration(p, d)
    for title, cases, metric in FAMILIES:
        _family(p, d, title, cases, metric)
    _glass(p, d)
    _solver(p, d)
    _convergence(p, d)
    _claims(p, d)
    _verdicts(p, d)
    return p


def _head(p: Page, d: Data) -> None:
    members = []
    for study in (*RANKED, "atlas_solver"):
        mine = d.runs.loc[d.runs["study"] == study, "band_member"].dropna()
        kinds = ", ".join(f"*{p.raw(m)}*" for m in sorted(set(mine), key=str))
        if kinds:
            members.append(f"`{study}`: {kinds}")
    p.add(
        "# Results atlas: which failure criterion predicts the benchmarks' cracks",
        "",
        "<!-- Generated by studies/scripts/atlas.py from docs/data/atlas/*.csv: do not edit by hand. -->",
        "",
        "The five built-in criteria (critical stretch, critical bond energy, MNSC, Tresca, von Mises) on every case",
        "with an experimental crack path (SCB, SECC), the paper's DLSP benchmarks with their mode-I null test and",
        "Kalthoff–Winkler. Every criterion's strength is fitted on the LEFM peak load of a long-crack mode-I plate",
        "of the case's material ([calibration.md](calibration.md)), and every comparison carries a **noise band**:",
        "the largest change of the metric when only the discretisation changes. The band members, per study:",
        "",
        *(f"- {m}" for m in members),
        "",
        "One criterion is *better* than another only when the gap exceeds both bands; else *not discriminated*",
        "([metrics.md](metrics.md), docs/formats.md `band`). The SECC discs have one jitter seed and only two",
        "specimens a solver member (`studies/atlas_secc.yaml` and `studies/atlas_solver.yaml` say why).",
        "Regenerate with:",
        "",
        "```sh",
        "pdfail study studies/atlas.yaml --out results/atlas",
        "pdfail study studies/atlas_secc.yaml --out results/atlas_secc",
        "pdfail study studies/atlas_solver.yaml --out results/atlas_solver",
        "pdfail study studies/convergence_dm.yaml --out results/convergence_dm",
        "python studies/scripts/atlas.py results/atlas results/atlas_secc results/atlas_solver \\",
        "    results/convergence_dm --wall atlas=SECONDS ... --load atlas=TEXT ...",
        "```",
        "",
        "Cells give the nominal run's value ± its band, the kink angle ± band in brackets (degrees, in the",
        "specimen's frame); **bold** marks the lowest error; † marks a run that reached its end time instead of",
        "its stop rule; – is no value (no crack grew from the notch, or a member has none: the band is then",
        "unknown and nothing is discriminated from it). The data: `docs/data/atlas/` (runs.csv, bands.csv,",
        "verdicts.csv, families.csv).",
        "",
    )


def _compute(p: Page, d: Data) -> None:
    p.add("## Compute", "", "On the shared 2-core, 24 GiB x86_64 VM, local executor (2 workers × 1 numba thread):", "")
    rows = []
    for r in d.compute.itertuples():
        rows.append(
            [
                f"`{r.study}`",
                p.num(r.runs, ".0f"),
                p.num(r.ok, ".0f"),
                f"{p.num(r.fits, '.0f')} ({p.num(r.fit_runs, '.0f')} runs)",
                p.num(r.run_wall_s / 60, ".1f"),
                p.num(r.fit_wall_s / 60, ".1f"),
                p.num(r.wall_s / 60, ".1f"),
                p.raw(str(r.load)) if isinstance(r.load, str) else "–",
            ]
        )
    p.table(["study", "runs", "ok", "calibration fits", "runs' wall times, summed (min)",
             "calibration runs' wall times, summed (min)", "study wall time (min)", "load average; invocations"],
            rows)  # fmt: skip
    total_runs = int(d.compute["runs"].sum() + d.compute["fit_runs"].sum())
    total_wall = float(d.compute["wall_s"].sum())
    p.add(
        f"In all {p.num(total_runs, '.0f')} simulations (runs and calibration runs) in "
        f"{p.num(total_wall / 60, '.1f')} min of wall time (`/usr/bin/time -f %e` around each `pdfail study`",
        "invocation; a study stopped and resumed with `--resume` adds its invocations). The summed wall times are",
        "each run's own (one core each), what a rerun from scratch costs in core time.",
        "",
    )


def _calibration(p: Page, d: Data) -> None:
    p.add(
        "## Calibration",
        "",
        "Each criterion's strength fitted on its plate's LEFM peak load at each resolution the atlas runs",
        "(`calibration.csv`); G_eff/G0 is the dissipation of a free-running crack (DCB) with that strength,",
        "⚑ beyond 10 % off:",
        "",
    )
    rows = []
    for (plate, h, m), g in d.cal.groupby(["calibration_case", "horizon_mm", "m"], sort=False):
        cells = [f"`{plate}`, δ = {p.num(h, 'g')} mm, m = {p.num(m, 'g')}"]
        for label in CRITERIA:
            r = _row(g, "name", label)
            if r is None:
                cells.append("–")
                continue
            flag = " ⚑" if abs(r["g_eff_ratio"] - 1) > 0.10 else ""
            conv = "" if bool(r["converged"]) else " (not converged)"
            cells.append(
                f"{p.num(r['value'], '.4g')}; {p.num(r['runs'], '.0f')} runs; "
                f"G_eff {p.num(r['g_eff_ratio'], '.2f')}{flag}{conv}"
            )
        rows.append(cells)
    p.table(["plate, grid", *(_name(c) for c in CRITERIA)], rows)


def _family(p: Page, d: Data, title: str, cases: tuple[str, ...], metric: str) -> None:
    what = (
        "mean deviation from the reference path (mm)"
        if metric == "mean_deviation_mm"
        else ("kink angle error (degrees)")
    )
    p.add(f"## {title}", "", f"Ranked by the {what}:", "")
    rows = []
    for case in (*cases, *EXTRA_ROWS.get(title, ())):
        run = d.nominal(case, CRITERIA[0])
        kind = str(run["reference_kind"]) if run is not None and isinstance(run["reference_kind"], str) else "–"
        lows = {c: abs(d.band(case, c, metric)[0]) for c in CRITERIA}
        low = min((v for v in lows.values() if math.isfinite(v)), default=math.nan)
        rows.append(
            [f"`{case}` ({kind})"]
            + [_cell(p, d, case, c, metric, lows[c] == low) for c in CRITERIA]
            + [_verdict_text(d, case, metric)]
        )
    p.table(["case (reference)", *(_name(c) for c in CRITERIA), "verdict"], rows)
    nopath = []
    for c in CRITERIA:
        none = [k for k in cases if (r := d.nominal(k, c)) is not None and not math.isfinite(r[metric])]
        if none:
            nopath.append(f"{_name(c)} ({', '.join(f'`{k}`' for k in none)})")
    if nopath:
        p.add("Without a value, so not ranked there (no crack grew from the notch): " + "; ".join(nopath) + ".", "")
    stopped = d.runs[d.runs["study"].isin(RANKED) & (d.runs["case"].isin(cases) | d.runs["band_of"].isin(cases))]
    ends = int((stopped["stop_reason"] == "end_time").sum())
    p.add(f"Runs of these cases (band members included) that reached their end time: {p.num(ends, '.0f')} of "
          f"{p.num(len(stopped), '.0f')}.", "")  # fmt: skip
    for _, case, fig in FIGURES:
        if case in cases and fig == "overlay":
            p.add(f"![{case}](figures/{figure_name(case, fig)})", "")


def _glass(p: Page, d: Data) -> None:
    r = d.runs[d.runs["study"].isin(RANKED) & ((d.runs["case"] == GLASS) | (d.runs["band_of"] == GLASS))]
    p.add("## Glass", "")
    if not len(r):
        p.add(
            f"`{GLASS}` is not in the atlas (studies/atlas.yaml says why): its criteria are not compared here.",
            "",
        )
        return
    p.add(
        f"`{GLASS}`: no reference path ships, so the criteria are not ranked; branch points and branch angle of the",
        "nominal run, the band members' range in brackets:",
        "",
    )
    rows = []
    for label in CRITERIA:
        mine = r[r["label"] == label]
        nom = mine[mine["band_of"].isna()]
        mem = mine[mine["band_of"].notna()]
        if not len(nom):
            continue
        n = nom.iloc[0]

        def rng(col: str, spec: str, mem=mem) -> str:
            v = pd.to_numeric(mem[col], errors="coerce").dropna()
            return f"[{p.num(v.min(), spec)}–{p.num(v.max(), spec)}]" if len(v) else "[–]"

        rows.append(
            [
                _name(label),
                f"{p.num(n['n_branch_points'], '.0f')} {rng('n_branch_points', '.0f')}",
                f"{p.num(n['branch_angle_deg'], '.1f')} {rng('branch_angle_deg', '.1f')}",
                f"{p.num(n['crack_length_mm'], '.1f')} {rng('crack_length_mm', '.1f')}",
            ]
        )
    p.table(["criterion", "branch points", "branch angle (°)", "crack length (mm)"], rows)


def _solver(p: Page, d: Data) -> None:
    s = d.runs[d.runs["study"] == "atlas_solver"]
    if not len(s):
        return
    p.add(
        "## Solver band",
        "",
        "The same fitted criteria with the quasi-static solver (adr) beside the explicit run (`atlas_solver`):",
        "mean deviation (mm) and kink angle (°), explicit → adr; the atlas's bands above include this member.",
        "",
    )
    rows = []
    for case in dict.fromkeys(s.loc[s["band_of"].isna(), "case"]):
        for label in CRITERIA:
            e = d.nominal(case, label, "atlas_solver")
            a = s[(s["band_of"] == case) & (s["label"] == label)]
            if e is None or not len(a):
                continue
            a = a.iloc[0]
            rows.append(
                [
                    f"`{case}`",
                    _name(label),
                    f"{p.num(e['mean_deviation_mm'])} → {p.num(a['mean_deviation_mm'])}",
                    f"{p.num(e['kink_angle_deg'], '.1f')} → {p.num(a['kink_angle_deg'], '.1f')}",
                    f"{e['stop_reason']} / {a['stop_reason']}",
                ]
            )
    p.table(["case", "criterion", "mean deviation", "kink", "stopped by (explicit / adr)"], rows)


def _convergence(p: Page, d: Data) -> None:
    c = d.convergence
    p.add("## Convergence", "")
    if c is None or "family" not in c or not (c["family"] == "delta_m").any():
        p.add("No δm-family ran: this page makes no convergence statement.", "")
        return
    c = c[c["family"] == "delta_m"]
    p.add(
        "`studies/convergence_dm.yaml`: a δm-family (δ falling while m rises), each level's strength fitted again;",
        "per pair of successive levels the path change (mm and in fine grid spacings), the change of the kink and",
        "initiation angles, and the observed order from three levels ([metrics.md](metrics.md)):",
        "",
    )
    rows = []
    for r in c.itertuples():
        rows.append(
            [
                f"`{r.case}`",
                _name(str(r.label)),
                f"δ {p.num(r.coarse_horizon_mm, 'g')} mm, m {p.num(r.coarse_m, 'g')} → "
                f"δ {p.num(r.fine_horizon_mm, 'g')} mm, m {p.num(r.fine_m, 'g')}",
                p.num(r.fine_dx_mm, ".3f"),
                p.num(r.path_change_mm),
                p.num(getattr(r, "path_change_dx", math.nan)),
                p.num(r.kink_change_deg, ".1f"),
                p.num(getattr(r, "initiation_change_deg", math.nan), ".1f"),
                p.num(getattr(r, "observed_order", math.nan), ".2f"),
                "yes" if bool(r.converged) else ("no" if bool(r.finest_pair) else ""),
            ]
        )
    p.table(["case", "criterion", "levels", "fine dx (mm)", "path change (mm)", "(dx)", "kink change (°)",
             "initiation change (°)", "order", "converged"], rows)  # fmt: skip


#: A paper claim "A better than B" by the verdict between A and B (pdfail.analysis.bands.verdict).
CLAIM_STATUS = {1: "checked", -1: "refuted", 0: NOT_DISCRIMINATED}


def _pair(d: Data, case: str, a: str, b: str, metric: str = "mean_deviation_mm") -> str:
    return CLAIM_STATUS[verdict(*d.band(case, a, metric), *d.band(case, b, metric))]


def _claim(a: pd.Series, b: pd.Series) -> str:
    """The status of "a better than b" from two rows with ``value`` and ``band`` (families.csv)."""
    return CLAIM_STATUS[verdict(a["value"], a["band"], b["value"], b["band"])]


def _claims(p: Page, d: Data) -> None:
    p.add("## The paper's claims", "")
    rows = []
    for case in ("dlsp_a30", "dlsp_a45"):
        va, ba = d.band(case, "mnsc", "mean_deviation_mm")
        vb, bb = d.band(case, "critical_stretch", "mean_deviation_mm")
        run = d.nominal(case, "mnsc")
        kind = run["reference_kind"] if run is not None else "–"
        rows.append(
            [
                f"Fig. 8: MNSC predicts `{case}` better than critical stretch",
                _pair(d, case, "mnsc", "critical_stretch"),
                f"MNSC {p.num(va)} ± {p.num(ba)} mm, critical stretch {p.num(vb)} ± {p.num(bb)} mm against the "
                f"{kind} reference, δ = {p.num(run['horizon_mm'], 'g')} mm, m = {p.num(run['m'], 'g')}"
                if run is not None
                else "–",
            ]
        )
    conv = d.runs[(d.runs["study"] == "convergence_dm") & (d.runs["label"] == "mnsc") & d.runs["band_of"].isna()]
    conv = conv.assign(dx=conv["horizon_mm"] / conv["m"]).sort_values("dx", ascending=False)
    if len(conv) >= 2:
        case = str(conv["case"].iloc[0])
        coarse, fine = conv.iloc[0], conv.iloc[-1]
        _, band = d.band(case, "mnsc", "mean_deviation_mm")
        gap = float(coarse["mean_deviation_mm"]) - float(fine["mean_deviation_mm"])
        status = (
            NOT_DISCRIMINATED if not math.isfinite(band) or abs(gap) <= band else ("checked" if gap > 0 else "refuted")
        )
        levels = ", ".join(
            f"δ {p.num(r.horizon_mm, 'g')} mm m {p.num(r.m, 'g')}: {p.num(r.mean_deviation_mm)} mm"
            for r in conv.itertuples()
        )
        rows.append(
            [
                f"Figs. 6–7: refining δ and m brings MNSC's `{case}` crack closer to the reference",
                status,
                f"{levels} (`convergence_dm`); the atlas's band of this case, {p.num(band)} mm, is the noise",
            ]
        )
    rows.append(["Fig. 13: MNSC captures the PMMA beam's (e = 0.1) experimental crack better than critical stretch",
                 "not checkable", "no digitised experimental path of the beam ships with pdfail"])  # fmt: skip
    rows.append(["Figs. 16–17: on the concrete beam MNSC fits the experimental pattern better than critical stretch",
                 "not checkable", "no digitised experimental path of the beam ships with pdfail"])  # fmt: skip
    fam = d.families.set_index(["family", "criterion"])
    for title in ("SCB", "SECC"):
        if (title, "mnsc") not in fam.index or (title, "critical_stretch") not in fam.index:
            continue
        a, b = fam.loc[(title, "mnsc")], fam.loc[(title, "critical_stretch")]
        rows.append(
            [
                f"Conclusions: better than critical stretch on mixed-mode experiments ({title} family)",
                _claim(a, b),
                f"mean deviation over the family: MNSC {p.num(a['value'])} ± {p.num(a['band'])} mm, critical "
                f"stretch {p.num(b['value'])} ± {p.num(b['band'])} mm",
            ]
        )
    for title, cases, _ in FAMILIES[:2]:
        onset = family_frame(d.bands, {title: list(cases)}, "initiation_angle_error_deg").set_index("criterion")
        if not all(c in onset.index and math.isfinite(onset.loc[c, "value"]) for c in ("mnsc", "critical_stretch")):
            rows.append([f"Conclusions: captures the onset slope ({title})", "not checkable",
                         "the references give no initiation angle for every case"])  # fmt: skip
            continue
        a, b = onset.loc["mnsc"], onset.loc["critical_stretch"]
        rows.append(
            [
                f"Conclusions: captures the onset slope better than critical stretch ({title})",
                _claim(a, b),
                f"initiation angle error: MNSC {p.num(a['value'], '.1f')} ± {p.num(a['band'], '.1f')}°, critical "
                f"stretch {p.num(b['value'], '.1f')} ± {p.num(b['band'], '.1f')}°",
            ]
        )
    p.table(["claim", "status", "numbers"], rows)


def _verdicts(p: Page, d: Data) -> None:
    p.add(
        "## Verdict",
        "",
        "Per benchmark family: each criterion's mean error over the family's cases ± the mean of its bands; the",
        "lowest is *best* only when it beats every other criterion beyond both bands (`families.csv`); a criterion",
        "without a value on one of the family's cases (no crack from the notch) has no family value.",
        "",
    )
    rows = []
    for title, _, metric in FAMILIES:
        fam = d.families[d.families["family"] == title]
        if not len(fam):
            continue
        cells = []
        for label in CRITERIA:
            r = _row(fam, "criterion", label)
            if r is None:
                cells.append("–")
                continue
            s = f"{p.num(r['value'], '.1f' if metric.endswith('_deg') else '.2f')} ± "
            s += p.num(r["band"], ".1f" if metric.endswith("_deg") else ".2f")
            cells.append(f"**{s}**" if r["verdict"] == "best" else s)
        best = fam[fam["verdict"] == "best"]
        if len(best):
            out = f"{_name(best.iloc[0]['criterion'])} best"
        else:
            ties = fam[(fam["verdict"] == NOT_DISCRIMINATED) & fam["value"].notna()].sort_values("value")
            names = ", ".join(_name(c) for c in ties["criterion"])
            out = f"{NOT_DISCRIMINATED}: {names}" if names else "–"
        unit = "°" if metric.endswith("_deg") else "mm"
        rows.append([f"{title} ({unit})", *cells, out])
    p.table(["family", *(_name(c) for c in CRITERIA), "verdict"], rows)


# ---------------------------------------------------------------- command line
def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for it in items:
        name, sep, val = it.partition("=")
        if not sep or name not in STUDIES:
            fail(f"--{what} {it!r}: give STUDY=VALUE with STUDY one of {', '.join(STUDIES)}")
        out[name] = val
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="*", type=Path, help="output folders of " + ", ".join(STUDIES))
    ap.add_argument("--render", action="store_true", help="only render docs/results.md from docs/data/atlas")
    ap.add_argument("--wall", action="append", default=[], help="STUDY=SECONDS, the study's measured wall time")
    ap.add_argument("--load", action="append", default=[], help="STUDY=TEXT, the load average during it")
    args = ap.parse_args(argv)
    if not args.render:
        if len(args.folders) != len(STUDIES):
            fail(f"give the {len(STUDIES)} output folders of " + ", ".join(STUDIES) + ", in this order")
        try:
            wall = {k: float(v) for k, v in _pairs(args.wall, "wall").items()}
        except ValueError:
            fail("--wall: seconds must be a number")
        extract(dict(zip(STUDIES, args.folders, strict=True)), wall, _pairs(args.load, "load"), DATA)
    PAGE.write_text(render(DATA).text())
    print(f"wrote {PAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
