#!/usr/bin/env python3
"""Prints the FMU's variables as a Markdown table, read from modelDescription.xml.

    python3 scripts/variables_table.py [MODEL_DESCRIPTION] > table.md
    python3 scripts/variables_table.py --update-docs

The variables table of docs/model.md is this script's output, pasted between the markers
<!-- variables-table:begin --> and <!-- variables-table:end --> (--update-docs does the
pasting; tests/python/test_fmu_package.py fails when that copy is stale).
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


DOC = ROOT / "docs" / "model.md"


def doc_with_table(doc: str, table: str) -> str:
    """`doc` with the text between the markers replaced by `table`."""
    i, j = doc.find(BEGIN), doc.find(END)
    if i < 0 or j < i:
        raise ValueError(f"{DOC.name} has no {BEGIN} ... {END} section")
    return doc[: i + len(BEGIN)] + "\n" + table + doc[j:]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="variables_table.py",
        description="Prints the FMU's variables as a Markdown table read from "
                    "modelDescription.xml, or pastes it into docs/model.md between the markers "
                    f"{BEGIN} and {END}.")
    default = ROOT / "modelDescription" / "modelDescription.xml"
    ap.add_argument("model_description", nargs="?", type=Path, default=default,
                    metavar="MODEL_DESCRIPTION",
                    help=f"the modelDescription.xml to read (default: {default.relative_to(ROOT)})")
    ap.add_argument("--update-docs", action="store_true",
                    help="replace the table in docs/model.md instead of printing it")
    args = ap.parse_args(argv[1:])
    if not args.model_description.is_file():
        print(f"variables_table.py: error: {args.model_description} not found", file=sys.stderr)
        return 2
    table = markdown_table(md_variables.read(args.model_description))
    if args.update_docs:
        DOC.write_text(doc_with_table(DOC.read_text(encoding="utf-8"), table), encoding="utf-8")
        print(f"variables_table: updated {DOC}")
    else:
        sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
