"""docs/results.md is the atlas page that studies/scripts/atlas.py renders from docs/data/atlas/*.csv: rendered
again it is the same text, every number in it is one the data gave, the bands and verdicts in the data follow
from its runs, every row that ranks criteria shows a band, and its figures are the script's."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pdfail.analysis.bands import family_frame, verdict_frame
from tests.helpers import study_script

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "results.md"
DATA = ROOT / "docs" / "data" / "atlas"
NUMBER = re.compile(r"(?<![\w.])[−+-]?\d+(?:\.\d+)?(?:e[+-]?\d+)?(?![\w])")


@pytest.fixture(scope="module")
def mod():
    return study_script("atlas")


@pytest.fixture(scope="module")
def page(mod):
    return mod.render(DATA)


def _prose(text: str) -> str:
    """The page without fenced code, inline code, link targets and the generator's comment."""
    text = re.sub(r"```.*?```", " ", text, flags=re.S)
    text = re.sub(r"`[^`]*`", " ", text)
    text = re.sub(r"\]\([^)]*\)", "] ", text)
    return re.sub(r"<!--.*?-->", " ", text, flags=re.S)


def test_results_md_is_the_page_rendered_from_its_data(page):
    assert PAGE.read_text() == page.text(), "docs/results.md is stale: run studies/scripts/atlas.py --render"


def test_every_number_on_the_page_came_from_the_data(mod, page):
    tokens = [t.lstrip("+") for t in NUMBER.findall(_prose(PAGE.read_text()))]
    assert len(tokens) > 200  # the page is mostly numbers
    stray = sorted({t for t in tokens if t not in page.numbers and t not in mod.CONSTANTS})
    assert not stray, f"numbers on the page the data did not give: {stray[:20]}"


def test_the_bands_verdicts_and_families_follow_from_the_runs(mod):
    runs = pd.read_csv(DATA / "runs.csv")
    bands = mod.ranked_bands({s: runs[runs["study"] == s] for s in mod.STUDIES})
    saved = pd.read_csv(DATA / "bands.csv")
    assert len(bands) == len(saved) > 0
    for col in ("value", "band", "band_rotation", "band_jitter", "band_solver"):
        a, b = bands[col].to_numpy(float), saved[col].to_numpy(float)
        assert np.allclose(a, b, rtol=1e-12, atol=0, equal_nan=True), col
    verdicts = verdict_frame(saved)
    assert list(verdicts["verdict"]) == list(pd.read_csv(DATA / "verdicts.csv")["verdict"])
    fams = pd.concat([family_frame(saved, {t: list(c)}, m) for t, c, m in mod.FAMILIES], ignore_index=True)
    assert list(fams["verdict"]) == list(pd.read_csv(DATA / "families.csv")["verdict"])


def test_the_atlas_covers_the_experiments_with_five_criteria_and_a_band_each(mod):
    runs = pd.read_csv(DATA / "runs.csv")
    atlas = runs[runs["study"].isin(mod.RANKED)]
    experiments = [c for _, cases, _ in mod.FAMILIES[:3] for c in cases if not c.startswith("dlsp")]
    bands = pd.read_csv(DATA / "bands.csv")
    for case in experiments:
        assert set(atlas.loc[atlas["case"] == case, "label"]) == set(mod.CRITERIA)
        kinds = set(atlas.loc[atlas["band_of"] == case, "band_member"].str.split(" ").str[0])
        assert kinds == {"rotation", "jitter"}
        got = bands[(bands["case"] == case) & (bands["metric"] == "mean_deviation_mm")]
        assert set(got["criterion"]) == set(mod.CRITERIA)
    rotations = set(atlas["rotation_deg"].dropna())
    assert len(rotations) >= 3 and all(0 <= a <= 45 for a in rotations)


def _section_tables(text: str, titles: list[str]) -> list[str]:
    rows: list[str] = []
    for part in re.split(r"(?m)^## ", text)[1:]:
        title = part.splitlines()[0].strip()
        if title in titles:
            rows += [ln for ln in part.splitlines() if ln.startswith("| ") and not ln.startswith("| case")
                     and not ln.startswith("| family") and not ln.startswith("| ---")]  # fmt: skip
    return rows


def test_every_row_that_ranks_criteria_shows_its_band(mod):
    titles = [t for t, _, _ in mod.FAMILIES] + ["Verdict"]
    rows = _section_tables(PAGE.read_text(), titles)
    assert len(rows) >= sum(len(c) for _, c, _ in mod.FAMILIES)
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")][1:-1]  # the criteria's cells
        assert len(cells) == len(mod.CRITERIA)
        assert all("±" in c or c == "–" for c in cells), row


def test_every_figure_is_committed_small_and_made_by_the_script(mod):
    linked = set(re.findall(r"\]\(figures/([^)]+\.png)\)", PAGE.read_text()))
    made = {mod.figure_name(c, f) for _, c, f in mod.FIGURES}
    committed = {p.name for p in (ROOT / "docs" / "figures").glob("*.png")}
    assert linked <= made == committed
    for name in committed:
        assert (ROOT / "docs" / "figures" / name).stat().st_size < mod.MAX_FIGURE_BYTES


def test_the_page_names_the_studies_it_is_made_from(mod):
    text = PAGE.read_text()
    for study in mod.STUDIES:
        assert f"pdfail study studies/{study}.yaml" in text and (ROOT / "studies" / f"{study}.yaml").is_file()
    compute = pd.read_csv(DATA / "compute.csv")
    assert set(compute["study"]) <= set(mod.STUDIES) and all(math.isfinite(w) for w in compute["wall_s"])


def test_a_missing_study_folder_is_one_line_exit_2_and_writes_nothing(mod, tmp_path, capsys):
    before = {p.name: p.stat().st_mtime_ns for p in DATA.iterdir()}
    with pytest.raises(SystemExit) as exc:
        mod.main([str(tmp_path / "nowhere"), *(str(tmp_path / s) for s in mod.STUDIES[1:])])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "nowhere" in err and "summary.csv" in err
    assert {p.name: p.stat().st_mtime_ns for p in DATA.iterdir()} == before
    with pytest.raises(SystemExit) as exc:
        mod.main([*(str(tmp_path / s) for s in mod.STUDIES), "--wall", "atlas=fast"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:  # one folder of four
        mod.main([str(tmp_path)])
    assert exc.value.code == 2 and "4 output folders" in capsys.readouterr().err
