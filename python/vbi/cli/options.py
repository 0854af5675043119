"""Option types, help formatting and the parser class shared by every subcommand."""
from __future__ import annotations

import argparse
import math
import re
import sys

from ..errors import did_you_mean

FMU_HELP = ("the FMU (default: $VBI_FMU, else dist/VehicleBridge.fmu of the checkout, which "
            "`python3 scripts/build_fmu.py` builds)")


# --- option types: argparse turns their ArgumentTypeError into a one-line usage error ---------
def finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return x


def finite_list(text: str) -> list[float]:
    items = [s for s in text.split(",") if s.strip()]
    if not items:
        raise argparse.ArgumentTypeError(f"{text!r}: give comma-separated numbers, e.g. 20,30,40")
    return [finite(s) for s in items]


def int_list(text: str) -> list[int]:
    out = []
    for s in (s.strip() for s in text.split(",") if s.strip()):
        try:
            out.append(int(s))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{s!r} is not an integer") from None
    if not out:
        raise argparse.ArgumentTypeError(f"{text!r}: give comma-separated integers, e.g. 1,2,3")
    return out


def positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} must be >= 1")
    return n


def stop_error(err: float, digits: int = 3) -> str:
    """A stop error in the unit that reads: mm below 1 m, m above; one that rounds to 0 in
    that unit has no sign (not '-0.000 mm')."""
    value, unit = (err * 1e3, "mm") if abs(err) < 1.0 else (err, "m")
    if round(value, digits) == 0.0:
        return f"{0.0:.{digits}f} {unit}"
    return f"{value:+.{digits}f} {unit}"


def setting(text: str) -> tuple[str, object]:
    """--set NAME=VALUE: VALUE read as a TOML value (3, 2.5, true, "text"), else as text."""
    import tomllib

    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: give NAME=VALUE, e.g. vehicle.m3=2e4")
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()
    return name.strip(), parsed


def add_start_value_options(parser) -> None:
    """--scenario FILE (its [parameters]) and --set NAME=VALUE (repeatable, after the file)."""
    parser.add_argument("--scenario", metavar="FILE", default=None,
                        help="take the FMU start values of this scenario file's [parameters]")
    parser.add_argument("--set", dest="settings", metavar="NAME=VALUE", type=setting,
                        action="append", default=[],
                        help="an FMU start value, e.g. --set vehicle.m3=2e4 (repeatable; over "
                             "the scenario file's)")


def start_values(args, model, command_sets: tuple[str, ...] = ()) -> dict:
    """The start values of --scenario and --set, checked against the FMU; a variable that
    the command sets itself (`command_sets`, from its own options) is refused."""
    import tomllib
    from pathlib import Path

    from ..errors import UserError
    from ..scenario.loading import profile_next_to

    values: dict = {}
    if getattr(args, "scenario", None):
        path = Path(args.scenario)
        if not path.is_file():
            raise UserError(f"--scenario {path}: not found")
        try:
            d = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as e:
            raise UserError(f"--scenario {path}: not valid TOML: {e}") from None
        values = profile_next_to(path, dict(d.get("parameters", {})))
        values = model.check_start_values(values, f"{path}: [parameters]")
    given = dict(getattr(args, "settings", []))
    for name in given:
        if name in command_sets:
            raise UserError(f"--set {name}: this command sets it from its own option "
                            f"(--{name.split('.')[-1]})")
    values.update(model.check_start_values(given, "--set"))
    for name in command_sets:
        values.pop(name, None)
    return values


def warn(command: str, message: str) -> None:
    print(f"vbi {command}: warning: {message}", file=sys.stderr)


# --- help and usage errors ------------------------------------------------------------------
class Formatter(argparse.HelpFormatter):
    """Wrapped texts; an option's default appended when it has one worth showing."""

    def _get_help_string(self, action):
        h = action.help or ""
        if ("default" not in h and action.default not in (None, False, argparse.SUPPRESS)
                and action.option_strings):
            d = action.default
            d = ",".join(f"{x:g}" if isinstance(x, float) else str(x) for x in d) \
                if isinstance(d, list) else (f"{d:g}" if isinstance(d, float) else d)
            h += f" (default: {d})"
        return h


class TopFormatter(Formatter, argparse.RawDescriptionHelpFormatter):
    """The top level keeps its example lines as written."""


# a negative number with an exponent (-1e-6) is a value, not an option (argparse's own
# pattern knows only -1 and -1.5)
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class Parser(argparse.ArgumentParser):
    """A usage error in one line (the full usage is one --help away), exit status 2; an
    unknown option gets the closest option of its command as a suggestion."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def parse_known_args(self, args=None, namespace=None):
        self._argv = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(args, namespace)

    def _command_parser(self):
        """The parser of the subcommand named in the arguments (the deepest), else self."""
        parser = self
        for tok in getattr(self, "_argv", []):
            subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
            if subs and tok in subs[0].choices:
                parser = subs[0].choices[tok]
        return parser

    def error(self, message):
        prog = self.prog
        if message.startswith("unrecognized arguments:"):
            command = self._command_parser()
            prog = command.prog
            options = [o for a in command._actions for o in a.option_strings]
            for tok in message.split(":", 1)[1].split():
                if tok.startswith("--"):
                    # short names differ in few letters: --out is not a slip for --fmu
                    message += did_you_mean(tok.split("=")[0], options, cutoff=0.7)
                    break
        self.exit(2, f"{prog}: error: {message} (see {prog} --help)\n")


def common_parents() -> dict[str, Parser]:
    """Option groups that several subcommands share: `common` (--fmu, --debug), `quiet`."""
    common = Parser(add_help=False)
    common.add_argument("--fmu", metavar="FMU", default=None, help=FMU_HELP)
    common.add_argument("--debug", action="store_true",
                        help="show the traceback of an error instead of the short message")
    quiet = Parser(add_help=False)
    quiet.add_argument("--quiet", action="store_true",
                       help="no progress bar (there is none either when stderr is not a terminal)")
    return {"common": common, "quiet": quiet}


def plots_wanted(args, command: str) -> bool:
    """Whether to draw the plots: not with --no-plots, and not without matplotlib (the plots
    extra), which is said in one line; the tables are written either way."""
    from ..extras import missing
    if getattr(args, "no_plots", False):
        return False
    if missing("matplotlib"):
        warn(command, "no plots: matplotlib is not installed (pip install "
                      "'vehicle-bridge[plots]'); the CSV and JSON are written")
        return False
    return True


def model_of(args):
    """The FMU of --fmu (or its default) as a vbi.fmu.Model."""
    from ..fmu import Model
    from ..paths import fmu_path
    return Model(fmu_path(args.fmu))
