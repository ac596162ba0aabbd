"""docs/*.md's generated tables (studies/scripts/doc_tables.py): every block between
``<!-- generated: python studies/scripts/SCRIPT.py ARGS -->`` and ``<!-- end generated -->`` equals what its command
renders, in-process, from the CSVs under docs/data/; so no number in such a table can differ from its data."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.helpers import study_script

ROOT = Path(__file__).resolve().parents[2]
DOC_TABLES = study_script("doc_tables")
BLOCKS = [b for doc in DOC_TABLES.docs() for b in DOC_TABLES.blocks(doc)]

#: The blocks the docs rely on (doc: commands).
EXPECTED = {
    "calibration.md": {
        "python studies/scripts/calibration_table.py docs/data/criteria_calibrated",
        "python studies/scripts/g_eff_table.py --table docs/data/g_eff --pivot",
        "python studies/scripts/stop_table.py docs/data/fair_contest",
        "python studies/scripts/stop_table.py docs/data/criteria_calibrated --cases pmma_beam_e01,concrete_beam_offset,"
        "kalthoff_winkler",
        "python studies/scripts/stop_table.py docs/data/stop_check",
        "python studies/scripts/time_to_answer.py --table --out docs/data/time_to_answer --only fair_contest",
    },
}
#: Docs whose result numbers were audited: no machine-local paths in them.
AUDITED = ("validation.md", "calibration.md", "quasi-static.md", "metrics.md")


def test_the_expected_blocks_exist():
    found = {(b.doc.name, b.command) for b in BLOCKS}
    missing = {(doc, c) for doc, cmds in EXPECTED.items() for c in cmds} - found
    assert not missing, missing


@pytest.mark.parametrize("block", BLOCKS, ids=[f"{b.doc.name}:{' '.join(b.args)}" for b in BLOCKS])
def test_every_block_equals_its_command(block):
    assert block.body == DOC_TABLES.render(block), f"stale: run python studies/scripts/doc_tables.py ({block.command})"


@pytest.mark.parametrize("block", BLOCKS, ids=[f"{b.doc.name}:{' '.join(b.args)}" for b in BLOCKS])
def test_every_block_reads_data_kept_in_the_repository(block):
    folders = [a for a in block.args if not a.startswith("-") and "/" in a]
    assert folders, block.command
    for a in folders:
        assert a.startswith("docs/data/") and (ROOT / a).is_dir(), block.command
        assert not a.startswith("docs/data/atlas"), "docs/data/atlas belongs to studies/scripts/atlas.py"


def test_every_opening_marker_has_its_end():
    """Every opening marker in docs/*.md is matched by a block (a missing end marker would leave it unchecked)."""
    for doc in DOC_TABLES.docs():
        opened = len(re.findall(r"^<!-- generated: ", doc.read_text(), re.MULTILINE))
        assert opened == len(DOC_TABLES.blocks(doc)), doc.name


def test_refresh_rewrites_a_stale_block_and_leaves_the_rest(tmp_path):
    cmd = "python studies/scripts/stop_table.py docs/data/fair_contest"
    doc = tmp_path / "page.md"
    doc.write_text(f"# Page\n\nbefore\n<!-- generated: {cmd} -->\n\n| stale |\n\n<!-- end generated -->\nafter\n")
    (stale,) = DOC_TABLES.refresh(doc, check=True)
    assert "| stale |" in doc.read_text()  # check only compares
    DOC_TABLES.refresh(doc)
    text = doc.read_text()
    assert text.startswith("# Page\n\nbefore\n") and text.endswith("<!-- end generated -->\nafter\n")
    assert "| stale |" not in text and DOC_TABLES.refresh(doc) == []
    assert DOC_TABLES.blocks(doc)[0].body == DOC_TABLES.render(stale)


def test_the_command_prints_what_the_block_holds(capsys):
    """A block's command, run as a script, prints its body (what a reader who copies it sees)."""
    mod = study_script("calibration_table")
    assert mod.main([str(ROOT / "docs" / "data" / "criteria_calibrated")]) == 0
    (block,) = [b for b in BLOCKS if b.script == "calibration_table"]
    assert "\n" + capsys.readouterr().out + "\n" == block.body


def test_save_keeps_only_what_the_table_reads_and_renders_the_same(tmp_path):
    """--save from a data folder gives the same table (the study folder and the data folder share file names)."""
    for name, src in (("calibration_table", "docs/data/criteria_calibrated"), ("stop_table", "docs/data/fair_contest")):
        mod = study_script(name)
        dest = tmp_path / name
        assert mod.main([str(ROOT / src), "--save", str(dest)]) == 0
        assert mod.render([str(dest)]) == mod.render([str(ROOT / src)])


@pytest.mark.parametrize("name", AUDITED)
def test_audited_docs_name_no_machine_local_paths(name):
    text = (ROOT / "docs" / name).read_text()
    assert not re.search(r"/work/|/tmp/", text), name
