"""Result files: atomic writes of result.npz and manifest.json, package versions, config hashes."""
from __future__ import annotations

import hashlib
import json
import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

PACKAGES = ("pdfail", "numpy", "scipy", "numba", "pluggy", "pydantic", "pandas", "matplotlib", "shapely")


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for p in PACKAGES:
        try:
            out[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            out[p] = "not installed"
    return out


def config_hash(resolved: dict[str, Any]) -> str:
    """sha256 of the canonical JSON of a resolved configuration."""
    blob = json.dumps(resolved, sort_keys=True, default=str, separators=(",", ":")).encode()
    return hashlib.sha256(blob).hexdigest()


def _atomic(path: Path, write) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json(path: str | Path, data: Any) -> None:
    _atomic(Path(path), lambda fh: fh.write((json.dumps(data, indent=2, default=str) + "\n").encode()))


def write_npz(path: str | Path, **arrays: np.ndarray) -> None:
    _atomic(Path(path), lambda fh: np.savez_compressed(fh, **arrays))


def write_text(path: str | Path, text: str) -> None:
    _atomic(Path(path), lambda fh: fh.write(text.encode()))


def read_json(path: str | Path) -> Any:
    return json.loads(Path(path).read_text())
