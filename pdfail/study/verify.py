"""What ``--resume`` checks before it keeps a finished run: its result.npz loads, holds the arrays a result
always holds, and describes the manifest's nodes. A truncated or damaged file means the run is run again."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

#: Arrays every result.npz holds (older files lack the node-grid arrays, which are not required).
REQUIRED_ARRAYS = ("x", "u", "v", "damage", "time", "snap_time", "snap_damage")


def result_problem(run_dir: Path, manifest: dict[str, Any]) -> str | None:
    """None when ``run_dir/result.npz`` is a complete result of the run ``manifest`` describes, else the reason.

    Every array is read in full, so a damaged member fails its zip CRC check here."""
    path = run_dir / "result.npz"
    if not path.is_file():
        return "no result.npz"
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in REQUIRED_ARRAYS if k not in z.files]
            if missing:
                return f"result.npz lacks {', '.join(missing)}"
            arrays = {k: z[k] for k in z.files}
    except Exception as exc:  # noqa: BLE001 - zipfile, zlib and numpy raise many kinds on a damaged file
        return f"result.npz cannot be read ({type(exc).__name__})"
    nodes = manifest.get("nodes")
    if arrays["x"].ndim != 2 or (isinstance(nodes, int) and len(arrays["x"]) != nodes):
        return f"result.npz holds {len(arrays['x'])} nodes, the manifest {nodes}"
    return None
