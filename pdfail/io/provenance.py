"""What a manifest records to make a run reproducible: package versions and the hash of the resolved config."""

from __future__ import annotations

import hashlib
import json
import platform
from importlib import metadata
from typing import Any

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
