"""The plugin author guide's example package works as written (docs/plugin-authors.md).

The package is built from the guide's own code blocks in a temporary folder, made visible to
importlib.metadata with a hand-written ``*.dist-info`` (METADATA + entry_points.txt, as pip would
install it), then used through the real CLI and the conformance kit in subprocesses.
"""
import json
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "plugin-authors.md"
BIN = Path(sys.executable).parent


def blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", GUIDE.read_text(), re.S)


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    root = tmp_path_factory.mktemp("site")
    pyproject = tomllib.loads(blocks("toml")[0])
    module_src = blocks("python")[0]
    proj = pyproject["project"]
    (root / "pdfail_rankine.py").write_text(module_src)
    info = root / f"{proj['name'].replace('-', '_')}-{proj['version']}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {proj['name']}\nVersion: {proj['version']}\n")
    eps = "".join(f"{k} = {v}\n" for k, v in proj["entry-points"]["pdfail"].items())
    (info / "entry_points.txt").write_text(f"[pdfail]\n{eps}")
    env = {**os.environ, "PYTHONPATH": str(root), "NUMBA_NUM_THREADS": "1"}
    env.pop("PDFAIL_DISABLE_PLUGINS", None)
    return root, env, len(blocks("toml")[0].splitlines()) + len(module_src.splitlines())


def run(args, env, cwd):
    return subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True, timeout=300)


def test_the_example_package_is_under_40_lines(package):
    assert package[2] < 40


def test_pdfail_criteria_lists_the_plugin(package):
    root, env, _ = package
    r = run([str(BIN / "pdfail"), "criteria", "--json"], env, root)
    assert r.returncode == 0, r.stderr
    found = {c["name"]: c for c in json.loads(r.stdout)}
    assert found["node_rankine"]["module"] == "pdfail_rankine"
    assert "sigma_t" in found["node_rankine"]["params"]["properties"]
    assert {"mnsc", "energy", "tresca", "mises", "critical_stretch"} <= set(found)


def test_a_tiny_case_runs_with_the_plugin(package):
    root, env, _ = package
    crit_line = next(b for b in blocks("yaml") if b.startswith("criterion:")).strip()
    case = f"""name: rankine_tiny
material: {{E: 2.94e9, nu: 0.3, rho: 1190}}
thickness: 0.005
body: {{type: rectangle, min: [0, 0], max: [0.02, 0.02]}}
discretization: {{horizon: 0.003, m: 3}}
node_sets:
  top: {{type: box, min: [0, 0.019], max: [0.02, 0.02]}}
  bottom: {{type: box, min: [0, 0], max: [0.02, 0.001]}}
precracks: [{{start: [0, 0.01], end: [0.006, 0.01]}}]
boundary_conditions:
  - {{type: velocity, set: top, component: y, value: 2.0}}
  - {{type: velocity, set: bottom, component: y, value: -2.0}}
time: {{steps: 300}}
{crit_line}
output: {{snapshots: 2}}
"""
    (root / "case.yaml").write_text(case)
    r = run([str(BIN / "pdfail"), "run", "case.yaml", "--out", "out"], env, root)
    assert r.returncode == 0, r.stderr
    manifest = json.loads((root / "out" / "manifest.json").read_text())
    assert manifest["criterion"] == "node_rankine" and manifest["status"] == "ok"
    assert manifest["broken_pairs"] > 0 and manifest["stress_invalid_nodes"] is not None


def test_the_conformance_kit_runs_on_the_plugin(package):
    root, env, _ = package
    (root / "test_conformance.py").write_text(blocks("python")[1])
    r = run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_conformance.py"], env, root)
    assert r.returncode == 0, r.stdout[-2000:]
    assert re.search(r"\b7 passed\b", r.stdout), r.stdout[-500:]
