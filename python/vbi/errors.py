"""Errors a user can act on, and the checks that raise them.

A `UserError` is a mistake in the input (a file, a key, an option, a value): the command line
prints its message in one or two lines and exits with status 2 (`--debug` shows the traceback).
Anything else that escapes is a bug and keeps its traceback.
"""
from __future__ import annotations

import difflib
import math


class UserError(Exception):
    """A bad input, with a message naming where it is, the value, and what is allowed."""


class InputWarning(UserWarning):
    """An input that runs but probably not as meant (a value outside the plausible range of its
    quantity, a setting that has no effect): the command line prints it in one line."""


def closest(word: str, allowed, cutoff: float = 0.6) -> str | None:
    """The closest of `allowed` to `word`: the same name in other case first, else the nearest
    by difflib (case-insensitive), else None."""
    by_lower = {a.lower(): a for a in allowed}
    if word.lower() in by_lower:
        return by_lower[word.lower()]
    close = difflib.get_close_matches(word.lower(), list(by_lower), n=1, cutoff=cutoff)
    return by_lower[close[0]] if close else None


def did_you_mean(word: str, allowed, cutoff: float = 0.6) -> str:
    """' (did you mean 'x'?)' for the closest of `allowed`, or ''."""
    c = closest(word, list(allowed), cutoff)
    return f" (did you mean {c!r}?)" if c is not None else ""


def check_keys(where: str, given, allowed, what: str = "key") -> None:
    """UserError for the first key of `given` that is not in `allowed`."""
    allowed = list(allowed)
    for k in given:
        if k not in allowed:
            raise UserError(f"{where}: unknown {what} {k!r}{did_you_mean(k, allowed)}; "
                            f"allowed: {', '.join(allowed)}")


def number(where: str, value, *, minimum=None, maximum=None, exclusive_min=False,
           exclusive_max=False) -> float:
    """`value` as a finite float (TOML int or float), within the given bounds, else UserError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UserError(f"{where} = {value!r}: needs a number")
    x = float(value)
    if not math.isfinite(x):
        raise UserError(f"{where} = {value!r}: needs a finite number")
    if minimum is not None and (x <= minimum if exclusive_min else x < minimum):
        raise UserError(f"{where} = {value!r}: must be {'>' if exclusive_min else '>='} {minimum:g}")
    if maximum is not None and (x >= maximum if exclusive_max else x > maximum):
        raise UserError(f"{where} = {value!r}: must be {'<' if exclusive_max else '<='} {maximum:g}")
    return x


def integer(where: str, value) -> int:
    """`value` as an int; a float (3.7, and 3.0 too: the type is part of the variable) is an
    error rather than silently truncated."""
    if isinstance(value, bool) or not isinstance(value, int):
        hint = f" (e.g. {math.floor(value)})" if isinstance(value, float) and math.isfinite(value) else ""
        raise UserError(f"{where} = {value!r}: needs an integer{hint}")
    return value
