"""The optional parts of the package (pyproject.toml's extras): a command that needs one says in
one line which extra to install, instead of a ModuleNotFoundError traceback."""
from __future__ import annotations

import importlib.util

from .errors import UserError

EXTRA_OF = {"matplotlib": "plots", "dask": "sweeps", "distributed": "sweeps",
            "pythonfmu": "controllers"}


def missing(module: str) -> bool:
    return importlib.util.find_spec(module) is None


def require(module: str, purpose: str, instead: str = "") -> None:
    """UserError naming the extra to install when `module` is not installed."""
    if missing(module):
        raise UserError(f"{purpose} needs {module}, which is not installed: pip install "
                        f"'vehicle-bridge[{EXTRA_OF[module]}]'{instead}")
