#!/usr/bin/env python3
"""Prints the FMU's variables as a Markdown table, read from modelDescription.xml.

    python3 scripts/variables_table.py [MODEL_DESCRIPTION] > table.md
    python3 scripts/variables_table.py --update-readme

The README's variables table is this script's output, pasted between the markers
<!-- variables-table:begin --> and <!-- variables-table:end --> (--update-readme does the
pasting; tests/python/test_fmu_package.py fails when the README's copy is stale).
Standard library only.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import md_variables  # next to this script: a script's folder is on the import path

ROOT = Path(__file__).resolve().parent.parent


def cell(text: str) -> str:
    """Escapes a table cell: pipes and line breaks would break the Markdown row."""
    return " ".join(text.replace("|", "\\|").split())


def markdown_table(info: md_variables.ModelInfo) -> str:
    rows = ["| name | causality | variability | type | start | unit | description |",
            "|---|---|---|---|---|---|---|"]
    for v in md_variables.grouped(info.variables):
        rows.append(
            "| " + " | ".join(cell(x) for x in (f"`{v.name}`", v.causality, v.variability, v.type,
                                                 v.start, v.unit, v.description)) + " |"
        )
    return "\n".join(rows) + "\n"


BEGIN = "<!-- variables-table:begin -->"
END = "<!-- variables-table:end -->"


def readme_with_table(readme: str, table: str) -> str:
    """`readme` with the text between the markers replaced by `table`."""
    i, j = readme.find(BEGIN), readme.find(END)
    if i < 0 or j < i:
        raise ValueError(f"README.md has no {BEGIN} ... {END} section")
    return readme[: i + len(BEGIN)] + "\n" + table + readme[j:]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="variables_table.py",
        description="Prints the FMU's variables as a Markdown table read from "
                    "modelDescription.xml, or pastes it into README.md between the markers "
                    f"{BEGIN} and {END}.")
    default = ROOT / "modelDescription" / "modelDescription.xml"
    ap.add_argument("model_description", nargs="?", type=Path, default=default,
                    metavar="MODEL_DESCRIPTION",
                    help=f"the modelDescription.xml to read (default: {default.relative_to(ROOT)})")
    ap.add_argument("--update-readme", action="store_true",
                    help="replace the table in README.md instead of printing it")
    args = ap.parse_args(argv[1:])
    if not args.model_description.is_file():
        print(f"variables_table.py: error: {args.model_description} not found", file=sys.stderr)
        return 2
    table = markdown_table(md_variables.read(args.model_description))
    if args.update_readme:
        readme = ROOT / "README.md"
        readme.write_text(readme_with_table(readme.read_text(encoding="utf-8"), table),
                          encoding="utf-8")
        print(f"variables_table: updated {readme}")
    else:
        sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
