"""The shipped catalogue by name: pdfail cases / studies, names wherever a path works, a study's case: as a
name or a path, and unknown names listing what exists (case files only)."""
from __future__ import annotations

import json

import pytest
import yaml

from pdfail.cli.main import main
from pdfail.errors import ConfigError
from pdfail.io.catalogue import catalogue_root, entries, file_kind, resolve
from pdfail.study.expand import expand_study
from tests.study.conftest import CASE, study_dict, write_study


def test_cases_and_studies_list_names_with_their_descriptions(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # from any folder
    assert main(["cases"]) == 0
    lines = capsys.readouterr().out.splitlines()
    scb = yaml.safe_load((catalogue_root() / "cases" / "scb_pmma_b30.yaml").read_text())
    assert any(ln.split()[0] == "scb_pmma_b30" and ln.endswith(scb["description"]) for ln in lines)
    names = [ln.split()[0] for ln in lines]
    assert "plate_mode1" in names and "quickstart" not in names and "published" not in names
    assert main(["studies"]) == 0
    studies = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines()}
    assert set(studies) == {"quickstart", "criteria", "paper", "dlsp_delta", "calibrated_scb", "lattice_dlsp",
                            "criteria_calibrated", "fracture_fine", "experiments", "fair_contest", "convergence_dm",
                            "atlas", "atlas_secc", "atlas_solver", "stop_check"}
    assert "Critical stretch vs the paper's MNSC" in studies["quickstart"]  # the folded description, one line
    assert main(["studies", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {d["name"] for d in data} == set(studies) and all(d["file"].endswith(".yaml") for d in data)


def test_file_kind_tells_cases_studies_and_references_apart():
    kinds = {e.name: e.kind for k in ("case", "study", "reference") for e in entries(k)}
    assert kinds["scb_pmma_b30"] == "case" and kinds["quickstart"] == "study"
    assert kinds["scb_pmma_b30_experiment"] == "reference"
    assert file_kind({"cases": [], "criteria": []}) == "study" and file_kind([1, 2]) is None


def test_a_path_works_wherever_a_name_does(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "quickstart.yaml").write_text("name: mine\n")  # a file name is a path, a bare name is shipped
    assert resolve("quickstart.yaml", "study").resolve() == tmp_path / "quickstart.yaml"
    assert resolve("quickstart", "study") == catalogue_root() / "quickstart.yaml"  # a name: the shipped one
    assert resolve("sub/none.yaml", "case").name == "none.yaml"  # a path: the reader reports it missing
    with pytest.raises(ConfigError, match=r"^scb_pmma_b31: no such file, and no shipped case of that name; "
                                          r"shipped cases: .*scb_pmma_b30"):
        resolve("scb_pmma_b31", "case")


def test_unknown_names_on_the_command_line_are_one_line_errors(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "scb_pmma_b31", "--out", "r"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "shipped cases:" in err and "quickstart" not in err
    assert main(["study", "quickstrat", "--out", "q"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and ("shipped studies: atlas, atlas_secc, atlas_solver, calibrated_scb, convergence_dm, criteria, criteria_calibrated, "
                                      "dlsp_delta, "
                                      "experiments, fair_contest, fracture_fine, lattice_dlsp, paper, quickstart, stop_check") in err
    assert not (tmp_path / "r").exists() and not (tmp_path / "q").exists()


def test_shipped_study_by_name_from_another_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["study", "quickstart", "--list"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2 and all(ln.startswith("scb_pmma_b30 ") for ln in lines)
    study = expand_study("quickstart")
    assert all(r.reference is not None and r.reference.kind == "experiment" for r in study.runs)


def test_study_case_accepts_a_path_and_keeps_relative_references(tmp_path):
    mine = tmp_path / "mine"
    (mine / "cases").mkdir(parents=True)
    (mine / "references").mkdir()
    (mine / "cases" / "plate.yaml").write_text(yaml.safe_dump({**CASE, "name": "my_plate"}))
    (mine / "references" / "my_plate.yaml").write_text(yaml.safe_dump(
        {"kind": "theory", "source": "line", "start_mm": [28, 24], "angle_deg": 5.0, "length_mm": 5}))
    study_dir = tmp_path / "studies"
    path = write_study(study_dir, study_dict(cases=[{"case": "../mine/cases/plate.yaml"}], sweeps=[]))
    st = expand_study(path)
    assert {r.case for r in st.runs} == {"my_plate"}
    assert st.cases["my_plate"].reference.kink_angle_deg == 5.0  # references/<case name>.yaml beside cases/
    assert st.cases["my_plate"].file == str(study_dir / "../mine/cases/plate.yaml")


def test_study_case_path_not_found_and_unknown_name_list_case_files_only(tmp_path):
    path = write_study(tmp_path, study_dict(cases=[{"case": "cases/nope.yaml"}]))
    with pytest.raises(ConfigError, match=r"case file 'cases/nope\.yaml' not found") as exc:
        expand_study(path)
    assert exc.value.field == "cases.0.case"
    (tmp_path / "other_study.yaml").write_text(yaml.safe_dump(study_dict(name="other")))
    path = write_study(tmp_path, study_dict(cases=["nope"]))
    with pytest.raises(ConfigError, match="unknown case 'nope'") as exc:
        expand_study(path)
    known = str(exc.value).split("known cases: ")[1].split(", ")
    assert "case" in known and "scb_pmma_b30" in known and "plate_mode1" in known  # the folder's and shipped
    assert not {"study", "other_study", "quickstart", "criteria", "paper", "published"} & set(known)
