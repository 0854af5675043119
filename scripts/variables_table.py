#!/usr/bin/env python3
"""Prints the FMU's variables as a Markdown table, read from modelDescription.xml.

    python3 scripts/variables_table.py [path/to/modelDescription.xml] > table.md
    python3 scripts/variables_table.py --update-readme

The README's variables table is this script's output, pasted between the markers
<!-- variables-table:begin --> and <!-- variables-table:end --> (--update-readme does the
pasting; tests/python/test_fmu_package.py fails when the README's copy is stale).
Standard library only.
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import md_variables  # noqa: E402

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
    args = [a for a in argv[1:] if a != "--update-readme"]
    path = Path(args[0]) if args else ROOT / "modelDescription" / "modelDescription.xml"
    table = markdown_table(md_variables.read(path))
    if "--update-readme" in argv:
        readme = ROOT / "README.md"
        readme.write_text(readme_with_table(readme.read_text(encoding="utf-8"), table),
                          encoding="utf-8")
        print(f"variables_table: updated {readme}")
    else:
        sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
