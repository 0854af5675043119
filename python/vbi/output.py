"""Tables the tools write: a CSV (a header row of names, then numbers at full precision) and a
sidecar JSON next to it (<name>.json) with every column's unit and the run's settings, so a
CSV read later still says what its numbers are."""
from __future__ import annotations

import csv
import datetime
import json
import math
from pathlib import Path

import numpy as np

from . import __version__


def _plain(x):
    """JSON-safe copy: paths and numpy scalars to plain values, non-finite floats to None."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, Path):
        return str(x)
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def sidecar(path: Path) -> Path:
    return Path(path).with_suffix(".json")


def write_table(path: Path, names: list[str], data, units: dict, settings: dict) -> Path:
    """Writes the CSV `path` and its sidecar JSON; returns the JSON's path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in data:
            w.writerow([v if isinstance(v, str) else repr(float(v)) for v in row])
    meta = {
        "table": path.name,
        "columns": [{"name": n, "unit": units.get(n, "")} for n in names],
        "settings": _plain(settings),
        "written_by": f"vbi {__version__}",
        "written_at": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    js = sidecar(path)
    js.write_text(json.dumps(meta, indent=1) + "\n")
    return js
