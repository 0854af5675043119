"""The `vbi` command: studies with the VehicleBridge FMU (vehicle-bridge interaction with braking
and acceleration, Ju & Lin 2007), in the style of FMPy's own command line.

One module per subcommand (its options, help and code); each has add(sub, parents) and run(args).
Mistakes in the input (a file, a key, an option, a value) are reported in one or two lines with
exit status 2 by vbi.cli.report; when the FMU refuses a value, its own message is shown as the
cause. --debug shows the traceback instead.
"""
from __future__ import annotations

import sys

from .. import __version__
from . import cases, controller, cosim, figures, simulate, sweep
from .options import Parser, TopFormatter, common_parents
from .report import run_reported

COMMANDS = (simulate, cases, sweep, figures, controller, cosim)


def build_parser() -> Parser:
    ap = Parser(
        prog="vbi", formatter_class=TopFormatter,
        description="Studies with the VehicleBridge FMU (FMI 2.0 Co-Simulation): scenarios,\n"
                    "the paper's cases and figures, parameter sweeps, braking controllers.\n"
                    "vbi COMMAND --help lists the options of each command.",
        epilog="examples:\n"
               "  vbi cases                                  list the paper's cases\n"
               "  vbi cases ex2_case3                        simulate one (fmpy.simulate_fmu)\n"
               "  vbi simulate scenarios/ex2_case3.toml      run a scenario file\n"
               "  vbi sweep --serial --v0 20,30 --decel 4    DAF table and heat maps\n"
               "  vbi controller stop --x-target 100 --v0 20\n"
               "  vbi cosim --step 0.01\n"
               "Outputs go under ./out/ unless --out says otherwise; every CSV has a sidecar\n"
               ".json with its units and settings. Exit status 2: a mistake in the input.")
    ap.add_argument("--version", action="version", version=f"vbi {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    parents = common_parents()
    for command in COMMANDS:
        command.add(sub, parents)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    name = args.command + (f" {args.mode}" if getattr(args, "mode", None) else "")
    return run_reported(args.func, args, name)


if __name__ == "__main__":
    sys.exit(main())
