"""The one error reporter of the `vbi` command: a mistake in the input becomes one or two
lines on stderr and exit status 2; --debug re-raises it with its traceback."""
from __future__ import annotations

import os
import sys
import warnings

from ..errors import InputWarning, UserError


def message(e: BaseException) -> str | None:
    """The short text of an error a user can act on, or None for a bug (kept as a traceback)."""
    from fmpy.fmi1 import FMICallException

    from ..fmu import FMUError

    if isinstance(e, UserError):
        return str(e)
    if isinstance(e, FMUError):
        cause = "; ".join(e.messages) or "(the FMU logged no message)"
        of = f" of {e.context}" if getattr(e, "context", "") else ""
        return (f"the FMU refused the settings{of} ({e.function} failed)\n"
                f"  cause: {cause}")
    if isinstance(e, FMICallException):  # a call inside fmpy.simulate_fmu (no log captured)
        return f"the FMU refused a call ({e}); --debug shows where"
    if isinstance(e, OSError):  # a file or folder that cannot be read or written
        return f"{e.strerror or e}: {e.filename or ''}"
    return None


def run_reported(func, args, name: str) -> int:
    """func(args), with every error a user can act on reported in short (see the module doc),
    and every InputWarning printed in one line as it is raised."""
    default = warnings.showwarning

    def show(message, category, *rest, **kw):
        if issubclass(category, InputWarning):
            print(f"vbi {name}: warning: {message}", file=sys.stderr)
        else:
            default(message, category, *rest, **kw)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", InputWarning)
            warnings.showwarning = show
            return func(args)
    except BrokenPipeError:  # output piped into head & co.: not an error of the input
        sys.stderr = open(os.devnull, "w")
        return 0
    except KeyboardInterrupt:
        print(f"vbi {name}: interrupted", file=sys.stderr)
        return 130
    except Exception as e:
        text = message(e)
        if text is None or getattr(args, "debug", False):
            raise
        print(f"vbi {name}: error: {text}", file=sys.stderr)
        return 2
